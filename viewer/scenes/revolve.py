"""The `revolve` scene: a profile curve rotated about the z axis, one triangle strip per ring and a
fan where the profile touches the axis (geometry/revolve.py), with the profile drawn beside it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry.errors import GeometryError
from geometry.normals import vertex_normals
from geometry.revolve import PROFILES, profile, revolve, revolve_counts
from viewer.params import Numbers, Points2D, param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, Source

PROFILE_COLOR = (0.85, 0.35, 0.10)
# a goblet: from the axis at the foot, out, in at the stem, out to the cup's rim (r, z)
CURVE_POINTS = ((0.0, 0.0), (0.8, 0.0), (0.15, 0.2), (0.12, 0.9), (0.9, 1.1), (0.8, 1.9))
AXIS_COLOR = (0.30, 0.30, 0.36)


@dataclass(frozen=True)
class RevolveParams:
    profile: str = param("vase", choices=(*PROFILES, "curve"),
                         help="The profile (r, z) rotated about the z axis: a preset, or a curve of the curve "
                              "scene's kinds from the control points below")
    curve_kind: str = param("bspline", choices=("bezier", "piecewise", "rational", "bspline"), label="curve kind",
                            help="profile=curve: a Bézier curve, a piecewise cubic, a rational curve or a B-spline",
                            visible_when={"profile": "curve"})
    curve_points: Points2D = param(CURVE_POINTS, min=0.0, max=100.0, length=(2, 64), label="curve points",
                                   help="profile=curve: control points (r, z), r >= 0 (the axis is r = 0)",
                                   visible_when={"profile": "curve"})
    curve_weights: Numbers = param((), min=0.0, max=100.0, length=(0, 64), label="curve weights",
                                   help="profile=curve: weights of a rational curve or NURBS (empty: all 1)",
                                   visible_when={"profile": "curve"})
    curve_degree: int = param(3, min=1, max=7, step=1, label="curve degree",
                              help="profile=curve, curve kind bspline: the degree (open-uniform knots, so the "
                                   "profile starts and ends at its end points)",
                              visible_when={"profile": "curve"})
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
        # a B-spline profile as the curve scene draws it: the goblet
        "goblet": {"revolve": {"profile": "curve", "segments": 48, "samples": 96}},
    }

    def build(self, p: RevolveParams) -> SceneGeometry:
        points, tangents = curve_profile(p) if p.profile == "curve" else profile(p.profile, p.samples)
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


def curve_profile(p: RevolveParams) -> tuple[np.ndarray, np.ndarray]:
    """(points (K, 2), tangents (K, 2)) of the curve scene's curve of kind `curve_kind` through
    `curve_points` (its pieces: viewer/scenes/curve.py, the same construction), sampled evenly in
    each piece's parameter; tangents by central differences of the exact evaluation (h = 1e-6)."""
    from geometry.bezier import rational_evaluate
    from viewer.scenes.curve import CurveParams, CurveScene

    points = np.asarray(p.curve_points, dtype=np.float64).reshape(-1, 2)
    if (points[:, 0] < 0).any():
        raise GeometryError("revolve.curve_points: r (the first coordinate) must be >= 0: the axis is r = 0")
    curve = CurveParams(kind=p.curve_kind, points=p.curve_points, weights=p.curve_weights, degree=p.curve_degree,
                        knots="open-uniform")
    pieces = CurveScene()._pieces(curve) if p.curve_kind != "bspline" else _bspline_pieces(curve)
    per = max(2, -(-p.samples // len(pieces)))
    t = np.linspace(0.0, 1.0, per)
    h = 1e-6
    out_p, out_t = [], []
    for k, (pts, w) in enumerate(pieces):
        w = np.ones(len(pts)) if w is None else np.asarray(w, np.float64)
        if (w <= 0).any():
            raise GeometryError("revolve.curve_weights: a profile's weights must be > 0 (no points at infinity)")
        tk = t if k == 0 else t[1:]  # pieces share their joint: sample it once
        out_p.append(rational_evaluate(pts, w, tk))
        lo, hi = np.clip(tk - h, 0, 1), np.clip(tk + h, 0, 1)
        out_t.append((rational_evaluate(pts, w, hi) - rational_evaluate(pts, w, lo)) / (hi - lo)[:, None])
    return np.concatenate(out_p), np.concatenate(out_t)


def _bspline_pieces(curve):
    from viewer.scenes import curve_bspline

    return curve_bspline.pieces(curve)
