"""The `curve` scene: a 2D Bézier editor — single curve of degree n, piecewise cubic with a
continuity mode, rational with per-point weights (the circle presets), or a B-spline / NURBS
(viewer/scenes/curve_bspline.py) — with the control polygon, convex hull, the de Casteljau (de
Boor) construction at t and the curve evaluated on the GPU."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from geometry.bezier import PiecewiseCubic, circle, de_casteljau, rational_de_casteljau, semicircle, to_homogeneous
from geometry.errors import GeometryError
from geometry.hull import convex_hull_2d
from viewer.params import Numbers, Points2D, param
from viewer.scenes import curve_bspline as bsp
from viewer.scenes.base import CURVE_MAX_POINTS, GpuCurve, Lines, Scene, SceneGeometry
from viewer.scenes.curve_bspline import KNOTS

POLYGON = (0.45, 0.46, 0.50)
HULL = (0.55, 0.75, 0.55)
LEVELS = ((0.85, 0.45, 0.10), (0.60, 0.25, 0.65), (0.15, 0.55, 0.55), (0.70, 0.60, 0.10))
POINT = (0.85, 0.12, 0.10)
INFINITE = (0.95, 0.65, 0.10)  # a control point at infinity (w = 0), drawn at its direction

DEFAULT_POINTS = ((-1.6, -0.6), (-1.0, 0.9), (0.1, 1.1), (0.6, -0.9), (1.6, 0.4))
PIECEWISE_POINTS = ((-2.0, 0.0), (-1.6, 1.0), (-0.8, 1.0), (-0.4, 0.0), (0.0, -1.0), (0.8, -1.0), (1.2, 0.0),
                    (1.6, 1.0), (2.2, 0.6), (2.4, -0.4))
PRESETS = ("custom", "semicircle", "circle", "circle-2")
# The 2D view frames the control points with this margin (a fraction of their box's size), and
# at least a box this big around their centre, so that a short segment is not blown up to fill
# the view. (The window keeps the view still while a point is dragged: see App._ensure_mesh.)
FRAME_MARGIN = 0.12
FRAME_MIN = np.array([1.2, 0.8])


@dataclass(frozen=True)
class CurveParams:
    kind: str = param("bezier", choices=("bezier", "piecewise", "rational", "bspline"),
                      help="One Bézier curve of degree n, a piecewise cubic, a rational curve with weights, or a "
                           "B-spline (de Boor; with weights a NURBS)")
    points: Points2D = param(DEFAULT_POINTS, min=-100.0, max=100.0, length=(1, 64),
                             help="Control points (drag them in the window); piecewise: 3k + 1 of them")
    weights: Numbers = param((), min=0.0, max=100.0, length=(0, 64),
                             help="Rational and B-spline (NURBS): one weight per point (empty: all 1; rational: 0 puts "
                                  "a point at infinity)", visible_when={"kind": ("rational", "bspline")})
    degree: int = param(3, min=1, max=7, step=1, help="B-spline: the degree p (p + 1 points per span)",
                        visible_when={"kind": "bspline"})
    knots: str = param("uniform", choices=KNOTS,
                       help="B-spline: uniform (0, 1, 2, ...), open-uniform (p + 1 equal knots at each end: the "
                            "curve starts and ends at the end points), or the knot values below",
                       visible_when={"kind": "bspline"})
    knot_values: Numbers = param((), min=-1000.0, max=1000.0, length=(0, 80),
                                 help="knots=custom: the knot vector, N + p + 1 non-decreasing values",
                                 visible_when={"kind": "bspline", "knots": "custom"})
    bezier_points: bool = param(False, label="Bézier points",
                                help="B-spline: the control points of its Bézier pieces (each knot inserted to "
                                     "multiplicity p); a uniform cubic's pieces meet C2",
                                visible_when={"kind": "bspline"})
    preset: str = param("custom", choices=PRESETS,
                        help="Rational presets: the course's semicircle (a point at infinity), the full circle "
                             "as four 90° arcs, or as two semicircles", visible_when={"kind": "rational"})
    continuity: str = param("C1", choices=("C0", "G1", "C1"), help="Piecewise: the condition at every joint",
                            visible_when={"kind": "piecewise"})
    t: float = param(0.5, min=0.0, max=1.0, step=0.01, help="Parameter of the de Casteljau construction")
    samples: int = param(64, min=1, max=256, step=1, help="Points the GPU evaluates; few show the polyline")
    construction: bool = param(True, help="Draw the de Casteljau construction at t")
    control_polygon: bool = param(True, help="Draw the control polygon",
                                  label="control polygon")
    hull: bool = param(False, help="Draw the convex hull of the control points")
    sample_points: bool = param(False, help="Mark the evaluated samples", label="sample points")


def _h(points: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """2D points -> homogeneous (w x, w y, 0, w) for the curve shader."""
    p3 = np.column_stack([points, np.zeros(len(points))])
    if weights is None:
        return np.column_stack([p3, np.ones(len(points))])
    return to_homogeneous(p3, weights)


CURVE_LABELS = {"bezier": "Bézier curve", "piecewise": "piecewise cubic", "rational": "rational curve",
                "bspline": "B-spline curve"}
KNOT_MARK = (0.10, 0.10, 0.10)
BEZIER_POINT = (0.20, 0.45, 0.85)


def _frame(points: np.ndarray, construction=()) -> np.ndarray:
    """The box the 2D view fits: the control points' box (a polynomial curve and its construction
    lie in their hull) with a margin, and no smaller than FRAME_MIN. A rational construction
    reaches towards points at infinity: its points are framed too, up to 3 box sizes out (as t
    nears such a point its construction runs off any view)."""
    finite = points[np.isfinite(points).all(axis=1)]
    lo, hi = finite.min(axis=0), finite.max(axis=0)
    if len(construction):
        extra = np.concatenate(construction)
        reach = 3.0 * np.maximum(hi - lo, FRAME_MIN).max()
        extra = extra[(np.abs(extra - (lo + hi) / 2) <= reach).all(axis=1)]
        if len(extra):
            lo, hi = np.minimum(lo, extra.min(axis=0)), np.maximum(hi, extra.max(axis=0))
    half = np.maximum((hi - lo) * (0.5 + FRAME_MARGIN), FRAME_MIN / 2)
    centre = (lo + hi) / 2
    return _lift(np.array([centre - half, centre + half]))


def _lift(points: np.ndarray) -> np.ndarray:
    return np.column_stack([points, np.zeros(len(points))])


class CurveScene(Scene):
    name = "curve"
    title = "Bézier and B-spline curves: de Casteljau, piecewise, rational, de Boor, NURBS"
    Params = CurveParams
    point_editing = True
    presets = {
        "construction": {},
        "few-samples": {"curve": {"samples": 4, "sample_points": True, "construction": False}},
        "piecewise": {"curve": {"kind": "piecewise", "points": PIECEWISE_POINTS, "t": 0.45}},
        "hull": {"curve": {"hull": True}},
        "circle": {"curve": {"kind": "rational", "preset": "circle", "construction": False}},
        "semicircle": {"curve": {"kind": "rational", "preset": "semicircle", "t": 0.3}},
        "bspline": {"curve": {"kind": "bspline", "points": PIECEWISE_POINTS, "t": 0.4}},
        "bspline-open": {"curve": {"kind": "bspline", "points": PIECEWISE_POINTS, "knots": "open-uniform",
                                   "bezier_points": True, "construction": False}},
        "nurbs-circle": {"curve": {"kind": "bspline", "degree": 2, "knots": "custom",
                                   "points": ((1.5, 0), (1.5, 1.5), (0, 1.5), (-1.5, 1.5), (-1.5, 0), (-1.5, -1.5),
                                              (0, -1.5), (1.5, -1.5), (1.5, 0)),
                                   "weights": (1, 0.7071067811865476, 1, 0.7071067811865476, 1, 0.7071067811865476,
                                               1, 0.7071067811865476, 1),
                                   "knot_values": (0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1)}},
    }

    def build(self, p: CurveParams) -> SceneGeometry:
        if p.kind == "bspline":
            return self._bspline(p)
        curves, lines, info = [], [], {"kind": p.kind, "samples per curve": p.samples}
        pieces = self._pieces(p)  # [(points (n+1, 2), weights or None)]
        polygon_points = np.concatenate([pts for pts, _ in pieces])
        for pts, w in pieces:
            curves.append(GpuCurve(_h(pts, w), p.samples, sample_points=p.sample_points, label=CURVE_LABELS[p.kind]))
            if p.control_polygon:
                lines.append(Lines(_lift(pts), "line_strip", POLYGON, 1.2, label="control polygon"))
        if p.hull and len(polygon_points) >= 3:
            finite = np.concatenate([pts if w is None else pts[w > 0] for pts, w in pieces])
            lines.append(Lines(_lift(finite[convex_hull_2d(finite)]), "line_loop", HULL, 1.5, label="convex hull"))
        construction = self._construction(pieces, p.t, info) if p.construction else []
        lines += construction
        for pts, w in pieces:
            infinite = np.zeros(len(pts), bool) if w is None else w == 0
            if (~infinite).any():
                lines.append(Lines(_lift(pts[~infinite]), "points", POINT, 8.0, label="control points"))
            if infinite.any():
                lines.append(Lines(_lift(pts[infinite]), "points", INFINITE, 9.0, label="point at infinity (w = 0)"))
        info["control points"] = len(polygon_points)
        info["degree"] = ", ".join(sorted({str(len(pts) - 1) for pts, _ in pieces}))
        return SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], info=info, lines=lines, curves=curves,
                             view_2d=True, frame=_frame(polygon_points, [ln.positions[:, :2] for ln in construction]))

    def _bspline(self, p: CurveParams) -> SceneGeometry:
        """de Boor's polygon and construction; the curve as its Bézier pieces on the GPU."""
        points = np.asarray(p.points, dtype=np.float64).reshape(-1, 2)
        pieces = bsp.pieces(p)
        info = {"kind": "bspline (NURBS)" if p.weights else "bspline", "samples per curve": p.samples,
                **bsp.info(p)}
        curves = [GpuCurve(_h(pts, w), p.samples, sample_points=p.sample_points, label=CURVE_LABELS["bspline"])
                  for pts, w in pieces]
        lines = [Lines(_lift(points), "line_strip", POLYGON, 1.2, label="control polygon")] if p.control_polygon else []
        if p.hull and len(points) >= 3:
            lines.append(Lines(_lift(points[convex_hull_2d(points)]), "line_loop", HULL, 1.5, label="convex hull"))
        if p.bezier_points:
            bez = np.concatenate([pts for pts, _ in pieces])
            lines.append(Lines(_lift(bez), "points", BEZIER_POINT, 6.0, label="Bézier points of the pieces"))
        lines.append(Lines(_lift(bsp.knot_points(p)), "points", KNOT_MARK, 5.0, label="knots on the curve"))
        construction = []
        if p.construction:
            levels = bsp.construction(p, p.t)
            construction = self._levels(levels, p.t, info, "de Boor construction")
        lines += construction
        lines.append(Lines(_lift(points), "points", POINT, 8.0, label="control points"))
        info["control points"] = len(points)
        return SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], info=info, lines=lines, curves=curves,
                             view_2d=True, frame=_frame(points, [ln.positions[:, :2] for ln in construction]))

    def _pieces(self, p: CurveParams):
        points = np.asarray(p.points, dtype=np.float64).reshape(-1, 2)
        if p.kind == "rational" and p.preset != "custom":
            if p.preset == "semicircle":
                return [semicircle(1.5)]
            return list(circle(1.5, arcs=4 if p.preset == "circle" else 2))
        if p.kind == "piecewise":
            if len(points) < 4 or (len(points) - 1) % 3:
                raise GeometryError(f"curve.points: a piecewise cubic needs 3k + 1 points (4, 7, 10, ...), got {len(points)}")
            curve = PiecewiseCubic(points, (p.continuity,) * ((len(points) - 1) // 3 - 1))
            return [(seg, None) for seg in curve.segments()]
        if len(points) > CURVE_MAX_POINTS:
            raise GeometryError(f"curve.points: one Bézier curve takes at most {CURVE_MAX_POINTS} points on the GPU "
                                f"(degree {CURVE_MAX_POINTS - 1}), got {len(points)}; use kind=piecewise for more")
        if p.kind == "rational":
            weights = np.ones(len(points)) if not p.weights else np.asarray(p.weights)
            if len(weights) != len(points):
                raise GeometryError(f"curve.weights: {len(weights)} weights for {len(points)} points; give one per point")
            return [(points, weights)]
        return [(points, None)]

    def _construction(self, pieces, t: float, info) -> list[Lines]:
        """The de Casteljau levels at t on the piece that holds t (piecewise: global t over all segments)."""
        k = min(int(t * len(pieces)), len(pieces) - 1)
        local = t * len(pieces) - k
        pts, w = pieces[k]
        if w is None:
            levels = de_casteljau(pts, local)
        else:
            h = rational_de_casteljau(pts, w, local)
            levels = [lv[..., :-1] / np.where(lv[..., -1:] == 0, np.nan, lv[..., -1:]) for lv in h]
        return self._levels(levels, t, info, "de Casteljau construction")

    @staticmethod
    def _levels(levels, t: float, info, label: str) -> list[Lines]:
        """A construction's levels after the control points, as polylines, and C(t)."""
        out = []
        for r, level in enumerate(levels[1:], start=1):
            level = level[np.isfinite(level).all(axis=1)]
            if len(level) >= 2:
                out.append(Lines(_lift(level), "line_strip", LEVELS[(r - 1) % len(LEVELS)], 1.3,
                                 label=label))  # one row for all levels
            elif len(level) == 1:
                out.append(Lines(_lift(level), "points", (0.05, 0.05, 0.05), 11.0, label=f"C(t), t = {t:g}"))
                info["C(t)"] = f"({level[0, 0]:.3f}, {level[0, 1]:.3f})"
        return out

    # -- editing in the window --------------------------------------------------------

    @staticmethod
    def buttons(p: CurveParams) -> tuple[str, ...]:
        return (bsp.INSERT,) if p.kind == "bspline" else ()

    @staticmethod
    def press(p: CurveParams, button: str) -> CurveParams:
        """The B-spline's "insert knot at t" (Boehm): the same curve, one more control point."""
        return bsp.with_knot(p, p.t) if button == bsp.INSERT and p.kind == "bspline" else p

    @staticmethod
    def handles(p: CurveParams) -> np.ndarray:
        """The draggable points (the control points of `points`; presets have none)."""
        if p.kind == "rational" and p.preset != "custom":
            return np.zeros((0, 2))
        return np.asarray(p.points, dtype=np.float64).reshape(-1, 2)

    @staticmethod
    def move_handle(p: CurveParams, index: int, xy) -> CurveParams:
        points = np.asarray(p.points, dtype=np.float64).reshape(-1, 2)
        if p.kind == "piecewise" and len(points) >= 4 and (len(points) - 1) % 3 == 0:
            curve = PiecewiseCubic(points, (p.continuity,) * ((len(points) - 1) // 3 - 1))
            points = np.asarray(curve.moved(index, xy).points)
        else:
            points = points.copy()
            points[index] = xy
        return dataclasses.replace(p, points=tuple(map(tuple, np.round(points, 6).tolist())))

    @staticmethod
    def add_point(p: CurveParams) -> CurveParams:
        """Append after the last point, continuing the last edge (piecewise: a whole segment)."""
        pts = np.asarray(p.points, dtype=np.float64).reshape(-1, 2)
        step = pts[-1] - pts[-2] if len(pts) >= 2 else np.array([0.5, 0.0])
        count = 3 if p.kind == "piecewise" else 1
        new = [pts[-1] + step * (i + 1) for i in range(count)]
        weights = p.weights + (1.0,) * count if p.weights else ()
        points = tuple(map(tuple, np.round(np.vstack([pts, new]), 6).tolist()))
        return dataclasses.replace(p, points=points, weights=weights, preset="custom", **_reknot(p))

    @staticmethod
    def remove_point(p: CurveParams) -> CurveParams:
        count = 3 if p.kind == "piecewise" else 1
        keep = max(len(p.points) - count, 4 if p.kind == "piecewise" else p.degree + 1 if p.kind == "bspline" else 1)
        return dataclasses.replace(p, points=p.points[:keep], weights=p.weights[:keep] if p.weights else (),
                                   **_reknot(p))


def _reknot(p: CurveParams) -> dict:
    """A point added or removed: custom knots no longer fit the count; open-uniform ones do."""
    return {"knots": "open-uniform", "knot_values": ()} if p.kind == "bspline" and p.knots == "custom" else {}
