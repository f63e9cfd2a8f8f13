"""The `sweep` scene: a cross-section carried along a path by Frenet or rotation-minimizing frames
(geometry/sweep.py), one triangle strip per ring band, ear-clipped caps, the frames drawn as RGB
axes, and how far each frame turns about the tangent."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry.sweep import FRAMES, PATHS, SECTIONS, path, section, sweep, sweep_counts
from geometry.sweep_frames import frame_twist
from viewer.chart import Chart, Series
from viewer.params import param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, Source

MAX_FRAMES_SHOWN = 48  # at most this many frames drawn, evenly spaced, so the axes stay readable
AXIS_COLORS = ((0.90, 0.15, 0.10), (0.10, 0.70, 0.15), (0.15, 0.30, 0.95))  # T, N, B as x, y, z
AXIS_LABELS = ("T (tangent)", "N (normal)", "B (binormal)")


@dataclass(frozen=True)
class SweepParams:
    path: str = param("helix", choices=PATHS, help="The curve the section moves along")
    section: str = param("circle", choices=SECTIONS, help="The closed cross-section (the star is non-convex)")
    frames: str = param("rmf", choices=FRAMES,
                        help="Frenet frames (flip at an inflection) or rotation-minimizing frames (double reflection)")
    samples: int = param(128, min=2, max=1024, step=1, help="K: points along the path (one ring each)")
    section_points: int = param(32, min=3, max=1024, step=1, label="section points",
                                help="S: points on the circle section", visible_when={"section": "circle"})
    twist: float = param(0.0, min=-1080.0, max=1080.0, step=5.0, help="Turn of the last ring about the tangent, degrees")
    taper: float = param(1.0, min=0.05, max=4.0, step=0.05, help="Scale of the last ring (linear in arc length)")
    caps: bool = param(True, help="Close both ends with the section, triangulated by ear clipping")
    show_frames: bool = param(False, label="show frames", help="Draw the frames as short RGB lines: T red, N green, B blue")
    normals: str = param("smooth", choices=("smooth", "facet"),
                         help="Normals of the sampled surface (∂s × ∂k), or facet normals")


class SweepScene(Scene):
    name = "sweep"
    title = "Sweeps and extrusions: Frenet and rotation-minimizing frames"
    Params = SweepParams
    presets = {
        "helix": {"sweep": {"path": "helix", "section": "star", "frames": "rmf"}, "display": {"strip_colors": True}},
        "inflection-frenet": {"sweep": {"path": "inflection", "section": "star", "frames": "frenet", "samples": 64,
                                        "show_frames": True}},
        "inflection-rmf": {"sweep": {"path": "inflection", "section": "star", "frames": "rmf", "samples": 64,
                                     "show_frames": True}},
        "extrude-twist": {"sweep": {"path": "line", "section": "star", "samples": 40, "twist": 180.0, "taper": 0.5},
                          "display": {"strip_colors": True}},
    }

    def build(self, p: SweepParams) -> SceneGeometry:
        points, d1, d2 = path(p.path, p.samples)
        sec = section(p.section, p.section_points)
        result = sweep(sec, points, d1, d2, p.frames, p.twist, p.taper, p.caps)
        mesh, k, r, s = result.mesh, result.rings, result.ring_size, len(sec)
        counts = sweep_counts(k, s, p.caps, r - s)
        twist = np.degrees(frame_twist(result.frames))
        step = int(np.argmax(np.abs(twist)))
        # measured from the index buffers, shown beside the closed forms
        faces = sum(len(b) - 2 for b in mesh.strips) + len(result.caps)
        info = {
            "path / section": f"{p.path} ({k} samples) / {p.section} ({s} points, {r - s} sharp corners doubled)",
            "V": f"{len(mesh.positions)} = K·S'" + (" + 2S (cap copies)" if p.caps else "")
                 + f" = {k}·{r}" + (f" + 2·{s}" if p.caps else "") + ", S' = S + corners",
            "F": f"{faces} = 2S'(K − 1)" + (" + 2(S − 2)" if p.caps else "")
                 + f" = 2·{r}·{k - 1}" + (f" + 2·{s - 2}" if p.caps else "") + " (zero-area at sharp corners)",
            "strips": f"{len(mesh.strips)} (one per ring band)",
            "strip indices": mesh.strip_index_count,
            "frames": p.frames,
            "section twist / taper": f"{p.twist:g}° / {p.taper:g} at the last ring (linear in arc length)",
            "frame turn about T": f"max {abs(twist[step]):.2f}° per step (at sample {step}), total {twist.sum():.1f}°",
            "normals": "∂s × ∂k of the sampled surface" if p.normals == "smooth" else "facet: from screen-space derivatives",
        }
        if (len(mesh.positions), faces) != (counts["V"], counts["F"]):
            info["closed form"] = "MISMATCH"  # never expected: the tests hold the counts to the forms
        draws = [Draw("triangle_strip", strip) for strip in mesh.strips]
        if p.caps:
            draws.append(Draw("triangles", result.caps))
        lines = self._frame_lines(points, result.frames) if p.show_frames else []
        # with the frames, how far they have turned about T so far: a 180° step at the inflection
        # for Frenet, a line of slope τ on the helix, flat for RMF
        chart = None
        if p.show_frames:
            chart = Chart(f"{p.frames} frames: turn about T so far (°)", "path sample",
                          tuple(float(i) for i in range(k)),
                          (Series(p.frames, tuple(float(v) for v in np.cumsum(twist)), AXIS_COLORS[0]),))
        return SceneGeometry(mesh.positions, mesh.normals, draws, flat=p.normals == "facet", info=info, lines=lines,
                             chart=chart, source=Source(result.to_trimesh, name=f"sweep-{p.path}-{p.section}"))

    @staticmethod
    def _frame_lines(points: np.ndarray, frames: np.ndarray) -> list[Lines]:
        """T, N and B as segments from each shown sample, a tenth of the path's size long."""
        every = max(1, -(-len(points) // MAX_FRAMES_SHOWN))
        at = np.arange(0, len(points), every)
        length = 0.1 * max(float(np.ptp(points, axis=0).max()), 1e-6)
        out = []
        for axis, (color, label) in enumerate(zip(AXIS_COLORS, AXIS_LABELS)):
            seg = np.stack([points[at], points[at] + length * frames[at, axis]], axis=1).reshape(-1, 3)
            out.append(Lines(seg, "lines", color, 2.0, label=label))
        return out
