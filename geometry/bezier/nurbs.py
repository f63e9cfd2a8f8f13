"""NURBS curves: rational de Boor in homogeneous coordinates, and the exact circle.

Piegl & Tiller, "The NURBS Book", ch. 4 (rational B-splines) and §7.5 (the
nine-point quadratic circle). A NURBS with control points P_i and weights w_i
is the projection of the polynomial B-spline with points (w_i P_i, w_i) one
dimension up, so de Boor's algorithm runs unchanged on those and one division
at the end gives the point: every intermediate point of the triangle stays a
convex combination in homogeneous space, as in `rational.rational_de_casteljau`.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import float_array, positive
from .bspline import curve_args, de_boor, de_boor_construction


def check_weights(weights, n_control: int) -> np.ndarray:
    """`weights` as (N,) float64 if they are N finite positive numbers, else GeometryError.

    Zero weights (points at infinity, as `rational.semicircle` uses) are refused here: a NURBS
    is drawn from its projection at every t, and a zero weight at a clamped end makes that
    projection undefined.
    """
    w = float_array(weights, "weights", "a 1-D array")
    if w.shape != (n_control,):
        raise GeometryError(f"weights must be {n_control} numbers, one per control point, got shape {w.shape}")
    bad = np.flatnonzero(~(np.isfinite(w) & (w > 0)))
    if bad.size:
        raise GeometryError(f"weights[{bad[0]}] = {w[bad[0]]} must be a positive finite number")
    return w


def nurbs_homogeneous(control, weights) -> np.ndarray:
    """(N, d + 1) homogeneous control points (w_i P_i, w_i)."""
    c = float_array(control, "control", "an (N, d) array")
    w = check_weights(weights, len(c) if c.ndim == 2 else -1)
    return np.concatenate([c * w[:, None], w[:, None]], axis=1)


def nurbs_point(control, weights, knots, degree: int, t) -> np.ndarray:
    """Points of the NURBS curve at t, t.shape + (d,): de Boor on (w P, w), then divide by w."""
    c, _, p = curve_args(control, knots, degree)
    h = de_boor(nurbs_homogeneous(c, weights), knots, p, t)
    return h[..., :-1] / h[..., -1:]


def nurbs_construction(control, weights, knots, degree: int, t) -> list[np.ndarray]:
    """The rational de Boor construction at t, for drawing: `de_boor_construction` on (w P, w), each
    level projected, so level r is t.shape + (p + 1 - r, d) and level p holds the curve point."""
    c, _, p = curve_args(control, knots, degree)
    levels = de_boor_construction(nurbs_homogeneous(c, weights), knots, p, t)
    return [h[..., :-1] / h[..., -1:] for h in levels]


def nurbs_circle(radius: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """(control (9, 2), weights (9,), knots (12,), degree 2): the full circle, exactly (Piegl & Tiller Ex. 7.2).

    Four quarter arcs on the square's corners and edge midpoints, corner weights √2/2,
    the double interior knots at 1/4, 1/2, 3/4 making each quarter a rational Bézier arc.
    The parametrization is not by arc length (none rational is), but every point is on the circle.
    """
    r = positive(radius, "radius")
    s = np.sqrt(0.5)
    pts = r * np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], float)
    w = np.array([1, s, 1, s, 1, s, 1, s, 1])
    knots = np.array([0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1], float)
    return pts, w, knots, 2


__all__ = ["check_weights", "nurbs_circle", "nurbs_construction", "nurbs_homogeneous", "nurbs_point"]
