"""Bézier curves of any degree, in any dimension: Bernstein basis, de Casteljau, hodograph, split, elevation.

A curve of degree n is its (n + 1, d) control points b_0..b_n on t in [0, 1]:
C(t) = sum_i B_i^n(t) b_i with the Bernstein polynomials
B_i^n(t) = C(n, i) t^i (1 - t)^(n - i). The methods are those of Farin,
"Curves and Surfaces for CAGD" (5th ed., 2002), chapters on the de Casteljau
algorithm and on the Bernstein form: derivatives and the hodograph,
subdivision, degree elevation.

Every function is vectorized over the parameter: t may be a scalar or any
array, and the result has shape t.shape + (d,).
"""

from __future__ import annotations

from math import comb

import numpy as np

from ..errors import GeometryError
from ..validate import all_finite, float_array, integer, number


def as_control_points(points, name: str = "points") -> np.ndarray:
    """Return `points` as an (n + 1, d) float64 array of finite values, or raise GeometryError."""
    p = float_array(points, name, "an (n + 1, d) array")
    if p.ndim != 2 or p.shape[0] < 1 or p.shape[1] < 1:
        raise GeometryError(f"{name} must have shape (n + 1, d) with n >= 0 and d >= 1, got {p.shape}")
    return all_finite(p, name)


def as_parameter(t, name: str = "t") -> np.ndarray:
    """Return `t` as a float64 array (any shape) of finite values, or raise GeometryError."""
    a = float_array(t, name, "a number or an array")
    if not np.isfinite(a).all():
        raise GeometryError(f"{name} must be finite, got a non-finite value")
    return a


def bernstein(n: int, t, derivative: int = 0) -> np.ndarray:
    """The Bernstein polynomials B_0^n..B_n^n at t (or their k-th derivative), shape t.shape + (n + 1,).

    Built by the triangular recurrence B_i^r = (1 - t) B_i^(r-1) + t B_(i-1)^(r-1)
    (Farin, Bernstein polynomials) rather than binomials times powers: every step is a convex
    combination, so the values stay in [0, 1] and sum to 1 up to rounding for
    any degree. A derivative uses d/dt B_i^r = r (B_(i-1)^(r-1) - B_i^(r-1)).
    """
    n = integer(n, "degree")
    k = integer(derivative, "derivative")
    t = as_parameter(t)
    if k > n:
        return np.zeros(t.shape + (n + 1,))
    s, tt = (1.0 - t)[..., None], t[..., None]
    b = np.ones(t.shape + (1,))
    for r in range(1, n - k + 1):
        nb = np.zeros(t.shape + (r + 1,))
        nb[..., :-1] = s * b
        nb[..., 1:] += tt * b
        b = nb
    for r in range(n - k + 1, n + 1):
        d = np.zeros(t.shape + (r + 1,))
        d[..., 1:] += b
        d[..., :-1] -= b
        b = r * d
    return b


def bernstein_rows(n: int, t: np.ndarray) -> np.ndarray:
    """(n+1, N) B_i^n(t) = C(n, i) t^i (1 − t)^(n−i) for a 1-D t, one row per i.

    The values of `bernstein(n, t).T` (a test holds them to 1e-14), in the layout a tensor sum
    over many points wants (free-form deformation) and at a fraction of the cost: `bernstein`
    builds an (N, r+1) array per degree step, and numpy's broadcasts over an inner axis of 2..5
    entries run ~10x slower per value than over rows of N (benchmarks/deform.py); here 3n row
    products. For t in [0, 1] the powers are products of numbers in [0, 1]: no cancellation, so
    this is as accurate as the recurrence there."""
    t = np.asarray(t, dtype=float)
    s = 1.0 - t
    tp = np.empty((n + 1, len(t)))
    sp = np.empty((n + 1, len(t)))
    tp[0] = 1.0
    sp[0] = 1.0
    for k in range(1, n + 1):  # the degree, not the points
        np.multiply(tp[k - 1], t, out=tp[k])
        np.multiply(sp[k - 1], s, out=sp[k])
    out = tp * sp[::-1]
    out *= np.array([comb(n, i) for i in range(n + 1)], dtype=float)[:, None]
    return out


def evaluate(points, t) -> np.ndarray:
    """C(t) by the Bernstein form: sum_i B_i^n(t) b_i. Shape t.shape + (d,)."""
    p = as_control_points(points)
    return bernstein(len(p) - 1, t) @ p


def evaluate_derivative(points, t, k: int = 1) -> np.ndarray:
    """The k-th derivative C^(k)(t) from the differentiated Bernstein basis. Shape t.shape + (d,)."""
    p = as_control_points(points)
    return bernstein(len(p) - 1, t, k) @ p


def de_casteljau(points, t) -> list[np.ndarray]:
    """Every level of the de Casteljau scheme at t (de Casteljau 1959; Farin).

    Level r (r = 0..n) has shape t.shape + (n + 1 - r, d): b_i^r = (1 - t) b_i^(r-1) + t b_(i+1)^(r-1).
    Level 0 is the control polygon, the inner levels are the construction
    polygons drawn at t, and level n holds the single point C(t).
    """
    p = as_control_points(points)
    t = as_parameter(t)
    s, tt = (1.0 - t)[..., None, None], t[..., None, None]
    levels = [np.broadcast_to(p, t.shape + p.shape).copy()]
    for _ in range(len(p) - 1):
        b = levels[-1]
        levels.append(s * b[..., :-1, :] + tt * b[..., 1:, :])
    return levels


def de_casteljau_point(points, t) -> np.ndarray:
    """C(t) as the last de Casteljau level. Shape t.shape + (d,)."""
    return de_casteljau(points, t)[-1][..., 0, :]


def hodograph(points, k: int = 1) -> np.ndarray:
    """Control points of the k-th derivative curve: n (b_(i+1) - b_i), applied k times (Farin).

    A degree-n curve gives n + 1 - k points; past the degree the derivative is the zero curve, one point.
    """
    p = as_control_points(points)
    k = integer(k, "k")
    for _ in range(k):
        n = len(p) - 1
        if n == 0:
            return np.zeros_like(p)
        p = n * np.diff(p, axis=0)
    return p


def split(points, t: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """Subdivide at t into the control points of C on [0, t] and on [t, 1] (Farin, subdivision).

    The left curve's points are the first point of each de Casteljau level, the
    right curve's the last point of each level in reverse; both share C(t).
    """
    t = number(t, "t")
    levels = de_casteljau(points, t)
    left = np.array([lv[0] for lv in levels])
    right = np.array([lv[-1] for lv in reversed(levels)])
    return left, right


def elevate(points, times: int = 1) -> np.ndarray:
    """Degree elevation, the same curve with one more control point per step (Farin; Forrest 1972).

    b'_i = (i / (n + 1)) b_(i-1) + (1 - i / (n + 1)) b_i, i = 0..n + 1.
    """
    p = as_control_points(points)
    for _ in range(integer(times, "times")):
        n = len(p) - 1
        a = (np.arange(1, n + 1) / (n + 1))[:, None]
        p = np.concatenate([p[:1], a * p[:-1] + (1.0 - a) * p[1:], p[-1:]])
    return p
