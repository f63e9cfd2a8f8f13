"""B-spline curves by de Boor's algorithm, and the uniform cubic B-spline's piecewise Bézier form.

de Boor 1972, "On calculating with B-splines"; Piegl & Tiller, "The NURBS
Book", ch. 2-3; the B-spline-to-Bézier rules for uniform cubics (the "1/3,
2/3 and 1/6, 4/6, 1/6" construction) as in Farin, "Curves and Surfaces for
CAGD", B-spline curves. They are here to compare the two forms: the Bézier
pieces of a uniform cubic B-spline are C2, hence C1 at every joint.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import integer
from .curves import as_control_points, as_parameter


def uniform_knots(n_control: int, degree: int) -> np.ndarray:
    """0, 1, ..., n_control + degree: the uniform (unclamped) knot vector; domain [degree, n_control]."""
    n = integer(n_control, "n_control", 1)
    p = integer(degree, "degree", 0)
    return np.arange(n + p + 1, dtype=np.float64)


def de_boor(control, knots, degree: int, t) -> np.ndarray:
    """Points of the degree-p B-spline with `control` (N, d) and `knots` (N + p + 1,) at t, t.shape + (d,).

    t must lie in the domain [knots[p], knots[N]]. For each t, the span k with
    knots[k] <= t < knots[k+1] selects p + 1 control points, which p rounds of
    affine combinations reduce to the point (de Boor's triangular scheme).
    """
    c = as_control_points(control, "control")
    n_pts = len(c)
    p = integer(degree, "degree", 0, n_pts - 1)
    u = np.asarray(knots, dtype=np.float64)
    if u.shape != (n_pts + p + 1,) or not np.isfinite(u).all() or (np.diff(u) < 0).any():
        raise GeometryError(
            f"knots must be {n_pts + p + 1} finite non-decreasing numbers (N + p + 1), got {u.shape}"
        )
    lo, hi = u[p], u[n_pts]
    if not lo < hi:
        raise GeometryError(f"the domain [knots[{p}], knots[{n_pts}]] = [{lo}, {hi}] is empty")
    t = as_parameter(t)
    x = t.ravel()
    if ((x < lo) | (x > hi)).any():
        raise GeometryError(f"t must lie in the domain [{lo}, {hi}]")
    spans = np.flatnonzero(u[p:n_pts] < u[p + 1 : n_pts + 1]) + p
    k = np.clip(np.searchsorted(u, x, side="right") - 1, p, spans[-1])
    d = c[k[:, None] - p + np.arange(p + 1)]  # (T, p + 1, dim)
    for r in range(1, p + 1):
        for j in range(p, r - 1, -1):
            left, right = u[k - p + j], u[k + 1 + j - r]
            alpha = ((x - left) / (right - left))[:, None]
            d[:, j] = (1.0 - alpha) * d[:, j - 1] + alpha * d[:, j]
    return d[:, p].reshape(t.shape + (c.shape[1],))


def uniform_cubic_to_bezier(control) -> np.ndarray:
    """The uniform cubic B-spline with N >= 4 de Boor points as N - 3 Bézier segments, (3 (N - 3) + 1, d).

    Segment s (t in [3 + s, 4 + s] on the knots of `uniform_knots(N, 3)`) from d_s..d_(s+3):
    b1 = (2 d_(s+1) + d_(s+2)) / 3, b2 = (d_(s+1) + 2 d_(s+2)) / 3, and the joints
    b0 = (d_s + 4 d_(s+1) + d_(s+2)) / 6. The result is a `PiecewiseCubic`'s point list.
    """
    d = as_control_points(control, "control")
    if len(d) < 4:
        raise GeometryError(f"a cubic B-spline needs at least 4 control points, got {len(d)}")
    k = len(d) - 3
    out = np.empty((3 * k + 1, d.shape[1]))
    out[0::3] = (d[:-2] + 4.0 * d[1:-1] + d[2:]) / 6.0
    out[1::3] = (2.0 * d[1:-2] + d[2:-1]) / 3.0
    out[2::3] = (d[1:-2] + 2.0 * d[2:-1]) / 3.0
    return out
