"""The `revolve` scene: a profile curve rotated about the z axis, one triangle strip per ring and a
fan where the profile touches the axis (geometry/revolve.py), with the profile drawn beside it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry.normals import vertex_normals
from geometry.revolve import PROFILES, profile, revolve, revolve_counts
from viewer.params import param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, Source

PROFILE_COLOR = (0.85, 0.35, 0.10)
AXIS_COLOR = (0.30, 0.30, 0.36)


@dataclass(frozen=True)
class RevolveParams:
    profile: str = param("vase", choices=PROFILES, help="The profile (r, z) rotated about the z axis")
    segments: int = param(48, min=3, max=1024, step=1, help="n: angle steps around the axis")
    angle: float = param(360.0, min=1.0, max=360.0, step=1.0, help="Sweep angle in degrees; below 360 the surface stays open")
    samples: int = param(64, min=5, max=1024, step=1, help="K: points along the profile (one ring each)")
    normals: str = param("exact", choices=("exact", "vertex", "facet"),
                         help="Exact normals from the profile's derivative, averaged vertex normals, or facet normals")
    weighting: str = param("area", choices=("uniform", "area", "angle"), help="Face-normal weighting for vertex normals",
                           visible_when={"normals": "vertex"})
    show_profile: bool = param(True, label="show profile", help="Draw the profile in the plane x = 0 and the axis")


class RevolveScene(Scene):
    name = "revolve"
    title = "Surfaces of revolution: a profile turned about an axis"
    Params = RevolveParams
    presets = {
        "vase": {"revolve": {"profile": "vase", "segments": 48}, "display": {"strip_colors": True}},
        "torus": {"revolve": {"profile": "torus", "segments": 48, "samples": 33}},
        "sphere": {"revolve": {"profile": "sphere", "segments": 24, "samples": 13}, "display": {"strip_colors": True}},
        "terrain": {"revolve": {"profile": "terrain", "segments": 96, "samples": 129}},
        "half-vase": {"revolve": {"profile": "vase", "segments": 24, "angle": 180.0}, "display": {"wireframe": True}},
    }

    def build(self, p: RevolveParams) -> SceneGeometry:
        points, tangents = profile(p.profile, p.samples)
        mesh = revolve((points, tangents), p.segments, p.angle)
        k = len(points)
        scale = max(float(np.abs(points).max()), 1e-300)
        starts, ends = bool(points[0, 0] <= 1e-12 * scale), bool(points[-1, 0] <= 1e-12 * scale)
        closed = bool(np.abs(points[0] - points[-1]).max() <= 1e-12 * scale)  # as revolve decides
        counts = revolve_counts(k, p.segments, p.angle, int(starts) + int(ends), closed)
        cols = p.segments if p.angle >= 360.0 else p.segments + 1
        # measured from the index buffers (no strip here has a degenerate triangle), shown beside the forms
        tri_faces = sum(len(b) - 2 for b in mesh.strips) + sum(len(b) - 2 for b in mesh.fans)
        info = {
            "profile": f"{p.profile}: K = {k} samples" + (" (closed: the last repeats the first)" if closed else ""),
            "V": f"{len(mesh.positions)} = (K − P)·C + P = ({k - int(closed)} − {counts['fans']})·{cols} + {counts['fans']}",
            "F": f"{tri_faces} = 2n·strips + n·fans = 2·{p.segments}·{counts['strips']} + {p.segments}·{counts['fans']}",
            "strips / fans": f"{len(mesh.strips)} / {len(mesh.fans)} (one strip per ring band, a fan per pole)",
            "strip + fan indices": mesh.strip_index_count + mesh.fan_index_count,
            "list indices": 3 * tri_faces,
            "seam": "shared (360°)" if p.angle >= 360.0 else f"open at {p.angle:g}°",
        }
        measured = (len(mesh.positions), tri_faces, len(mesh.strips), len(mesh.fans))
        if measured != (counts["V"], counts["F"], counts["strips"], counts["fans"]):
            info["closed form"] = "MISMATCH"  # never expected: the tests hold the counts to the forms
        if p.normals == "vertex":
            tri = mesh.to_trimesh()
            normals = vertex_normals(tri.positions, tri.faces, weighting=p.weighting)
            info["normals"] = f"vertex: {p.weighting}-weighted average of face normals"
        else:
            normals = mesh.normals
            info["normals"] = ("exact: (z' cos φ, z' sin φ, −r') / |(r', z')|" if p.normals == "exact"
                               else "facet: from screen-space derivatives")
        # the sphere scene's order: the start pole's fan, the ring strips, the end pole's fan
        fans = list(mesh.fans)
        first = fans[:1] if starts else []
        last = fans[1:] if starts else fans
        draws = [Draw("triangle_fan", f) for f in first] + [Draw("triangle_strip", s) for s in mesh.strips]
        draws += [Draw("triangle_fan", f) for f in last]
        lines = self._overlays(points) if p.show_profile else []
        return SceneGeometry(mesh.positions, normals, draws, flat=p.normals == "facet", info=info, lines=lines,
                             source=Source(mesh.to_trimesh, name=f"revolve-{p.profile}"))

    @staticmethod
    def _overlays(points: np.ndarray) -> list[Lines]:
        """The profile at φ = 270° (the plane x = 0, y <= 0): where a partial turn's surface ends or
        is absent, so the curve that made the surface shows beside it; and the axis of rotation."""
        curve = np.column_stack([np.zeros(len(points)), -points[:, 0], points[:, 1]])
        lo, hi = float(points[:, 1].min()), float(points[:, 1].max())
        margin = 0.15 * max(hi - lo, 1e-6)
        axis = np.array([[0.0, 0.0, lo - margin], [0.0, 0.0, hi + margin]])
        return [Lines(curve, "line_strip", PROFILE_COLOR, 2.5, label="profile (r, z), in the plane x = 0"),
                Lines(axis, "lines", AXIS_COLOR, 1.2, label="axis of rotation")]
