"""The curve scene's B-spline kind (geometry/bezier/bspline*.py, nurbs.py): the knot vector of
`curve.knots`, the curve as its Bézier pieces (each knot inserted to multiplicity p, Boehm 1980)
evaluated on the GPU like every other kind, de Boor's construction at t, the knots marked on the
curve, and knot insertion as the panel's button (the curve does not change; its control polygon
gains a point).

With `curve.weights` the curve is a NURBS: everything runs in homogeneous coordinates
(w x, w y, w), so the pieces, the construction and an inserted knot are rational too.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from geometry.bezier.bspline import de_boor, de_boor_construction
from geometry.bezier.bspline_insert import bspline_to_bezier, insert_knot
from geometry.bezier.bspline_knots import check_knots, domain, open_uniform_knots, uniform_knots
from geometry.errors import GeometryError

KNOTS = ("uniform", "open-uniform", "custom")
INSERT = "insert knot at t"  # the panel's button (CurveScene.buttons)


def knot_vector(p) -> np.ndarray:
    """The knots `curve.knots` names for the scene's points and degree."""
    n = len(p.points)
    if n < p.degree + 1:
        raise GeometryError(f"curve.points: a degree-{p.degree} B-spline needs at least {p.degree + 1} control "
                            f"points, got {n}; add points or lower curve.degree")
    if p.knots == "uniform":
        return uniform_knots(n, p.degree)
    if p.knots == "open-uniform":
        return open_uniform_knots(n, p.degree)
    try:
        return check_knots(np.asarray(p.knot_values, np.float64), n, p.degree, "curve.knot_values")
    except GeometryError as exc:
        raise GeometryError(f"{exc} (knots=custom takes {n + p.degree + 1} values for {n} points of degree "
                            f"{p.degree})") from None


def homogeneous(p) -> np.ndarray:
    """(N, 3) (w x, w y, w): weights 1 without curve.weights."""
    points = np.asarray(p.points, np.float64).reshape(-1, 2)
    w = np.ones(len(points)) if not p.weights else np.asarray(p.weights, np.float64)
    if len(w) != len(points):
        raise GeometryError(f"curve.weights: {len(w)} weights for {len(points)} points; give one per point")
    if (w <= 0).any():
        raise GeometryError("curve.weights: a NURBS weight must be > 0 (points at infinity are for kind=rational)")
    return np.column_stack([points * w[:, None], w])


def pieces(p) -> list[tuple[np.ndarray, np.ndarray]]:
    """The Bézier pieces as (points (p+1, 2), weights (p+1,)), in the curve scene's piece form."""
    out = []
    for piece in bspline_to_bezier(homogeneous(p), knot_vector(p), p.degree):
        out.append((piece[:, :2] / piece[:, 2:], piece[:, 2].copy()))
    return out


def parameter(p, t: float) -> float:
    """The scene's t in [0, 1] as a parameter of the knot vector's domain."""
    lo, hi = domain(knot_vector(p), p.degree)
    return lo + (hi - lo) * t


def construction(p, t: float) -> list[np.ndarray]:
    """de Boor's levels at t (level r has p + 1 - r points), projected from homogeneous space."""
    levels = de_boor_construction(homogeneous(p), knot_vector(p), p.degree, parameter(p, t))
    return [lv[:, :2] / lv[:, 2:] for lv in levels]


def knot_points(p) -> np.ndarray:
    """The curve's points at the distinct knots of its domain (where the pieces meet)."""
    knots = knot_vector(p)
    lo, hi = domain(knots, p.degree)
    u = np.unique(knots[(knots >= lo) & (knots <= hi)])
    h = de_boor(homogeneous(p), knots, p.degree, u)
    return h[:, :2] / h[:, 2:]


def with_knot(p, t: float):
    """`p` with a knot inserted at t (Boehm): one more control point, the same curve; the knot
    vector becomes custom (it is no longer uniform)."""
    knots = knot_vector(p)
    control, new_knots = insert_knot(homogeneous(p), knots, p.degree, parameter(p, t))
    points = control[:, :2] / control[:, 2:]
    weights = tuple(float(round(w, 9)) for w in control[:, 2]) if p.weights else ()
    return dataclasses.replace(p, points=tuple(map(tuple, np.round(points, 9).tolist())), weights=weights,
                               knots="custom", knot_values=tuple(float(round(k, 9)) for k in new_knots))


def info(p) -> dict[str, str]:
    knots = knot_vector(p)
    inner = np.unique(knots[p.degree : len(knots) - p.degree])
    return {"degree": str(p.degree), "knots": " ".join(f"{k:g}" for k in knots),
            "Bézier pieces": str(max(len(inner) - 1, 0)),
            "continuity": f"C{p.degree - 1} at simple knots (C(p - m) at a knot of multiplicity m)"}
