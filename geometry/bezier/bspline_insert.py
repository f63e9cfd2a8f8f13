"""Knot insertion (Boehm 1980) and the Bézier pieces of any B-spline by inserting knots.

Boehm, "Inserting new knots into B-spline curves", CAD 12(4), 1980; Piegl &
Tiller, "The NURBS Book", §5.2 (A5.1) and §5.4 (decomposition into Bézier
segments). Inserting a knot changes the representation, never the curve: that
is what the curve scene's "insert knot" button shows, and what the tests check.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import integer, number
from .bspline import curve_args
from .bspline_knots import check_in_domain, find_spans, nonempty_spans


def _insert(c: np.ndarray, u: np.ndarray, p: int, ub: float) -> tuple[np.ndarray, np.ndarray]:
    """One Boehm step on checked arrays: N + 1 control points and N + p + 2 knots.

    With k the span of ub (u_k <= ub <= u_(k+1), non-empty), only d_(k-p+1)..d_k change:
    Q_i = (1 - a_i) d_(i-1) + a_i d_i with a_i = (ub - u_i) / (u_(i+p) - u_i); the
    denominators cover [u_k, u_(k+1)], so they are positive. At ub = u_N the last span
    is used: ub = u_(k+1) there, which the formula allows (a_(k-p+1) = 1).
    """
    k = int(find_spans(u, p, np.array([ub]))[0])
    i = np.arange(k - p + 1, k + 1)
    a = ((ub - u[i]) / (u[i + p] - u[i]))[:, None]
    new = (1.0 - a) * c[i - 1] + a * c[i]
    q = np.concatenate([c[: k - p + 1], new, c[k:]])
    return q, np.insert(u, k + 1, ub)


def insert_knot(control, knots, degree: int, u, times: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """(control', knots'): the same curve with the knot u inserted `times` times (Boehm 1980).

    u must lie in the domain [u_p, u_N], and its multiplicity afterwards may not exceed p + 1
    (at a clamped end it already is p + 1, so nothing can be inserted there).
    """
    c, kn, p = curve_args(control, knots, degree)
    ub = number(u, "u")
    times = integer(times, "times", 1)
    check_in_domain(np.array([ub]), kn, p, name="u")
    have = int(np.count_nonzero(kn == ub))
    if have + times > p + 1:
        raise GeometryError(
            f"u = {ub:g} already has multiplicity {have} in knots; inserting it {times} more "
            f"time(s) would exceed p + 1 = {p + 1}"
        )
    for _ in range(times):
        c, kn = _insert(c, kn, p, ub)
    return c, kn


def bspline_to_bezier(control, knots, degree: int) -> np.ndarray:
    """The Bézier control points of each non-empty span of the domain, (K, p + 1, d), in order.

    Every distinct knot value in [u_p, u_N] (the ends included, which matters for unclamped
    vectors) is inserted until its multiplicity is p (Boehm 1980; Piegl & Tiller §5.4).
    Then on each span [a, b] = [u_k, u_(k+1)] the knots u_(k-p+1)..u_k equal a and
    u_(k+1)..u_(k+p) equal b, the basis functions restricted to the span are the Bernstein
    polynomials of (t - a) / (b - a), and d_(k-p)..d_k are the piece's Bézier points.
    Any degree and any knots; for the uniform cubic it is `uniform_cubic_to_bezier`.
    """
    c, u, p = curve_args(control, knots, degree)
    n = len(c)
    values = np.unique(u[p : n + 1])
    for val in values:
        for _ in range(p - int(np.count_nonzero(u == val))):
            c, u = _insert(c, u, p, float(val))
    ks = nonempty_spans(u, p)
    return c[ks[:, None] + np.arange(-p, 1)]


__all__ = ["bspline_to_bezier", "insert_knot"]
