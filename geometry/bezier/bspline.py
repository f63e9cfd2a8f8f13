"""B-spline curves: de Boor's algorithm (and its construction), the Cox–de Boor basis, uniform cubics as Bézier.

de Boor 1972, "On calculating with B-splines"; Cox 1972, "The numerical
evaluation of B-splines"; Piegl & Tiller, "The NURBS Book", ch. 2-3; the
B-spline-to-Bézier rules for uniform cubics (the "1/3, 2/3 and 1/6, 4/6, 1/6"
construction) as in Farin, "Curves and Surfaces for CAGD", B-spline curves.
Knot vectors and spans are in `bspline_knots`, knot insertion and the general
Bézier conversion in `bspline_insert`, NURBS in `nurbs`, patches in `bspline_patch`.

A curve is its control points (N, d), knots (N + p + 1,) and degree p in 1..7;
it is defined on the domain [u_p, u_N] (`domain`).
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from .bspline_knots import (
    check_degree,
    check_in_domain,
    check_knots,
    domain,
    find_spans,
    nonempty_spans,
    open_uniform_knots,
    uniform_knots,
)
from .curves import as_control_points, as_parameter

# Above this many samples per span coefficient, de_boor runs the triangle once per span on
# polynomials and evaluates those (Horner); below it, the triangle per sample is cheaper.
_POLY_SAMPLES_PER_COEFFICIENT = 2


def curve_args(control, knots, degree) -> tuple[np.ndarray, np.ndarray, int]:
    """Checked (control (N, d), knots (N + p + 1,), p), or GeometryError naming what is wrong."""
    c = as_control_points(control, "control")
    p = check_degree(degree)
    if len(c) < p + 1:
        raise GeometryError(
            f"a degree-{p} B-spline needs at least p + 1 = {p + 1} control points, got {len(c)}"
        )
    return c, check_knots(knots, len(c), p), p


def _flat_t(t, u, p):
    t = as_parameter(t)
    x = t.ravel()
    check_in_domain(x, u, p)
    return t, x


def _triangle(c, u, p, x, k, keep: bool = False):
    """de Boor's triangle for each x in span k, all samples at once: p rounds over (T, p + 1, d).

    Round r replaces d_j (j = r..p) by (1 - a) d_(j-1) + a d_j with
    a = (x - u_(k-p+j)) / (u_(k+1+j-r) - u_(k-p+j)); the denominators span at least
    [u_k, u_(k+1)], so they are never zero. With `keep`, every level is returned.
    """
    w = u[k[:, None] + np.arange(-p + 1, p + 1)]  # u_(k-p+1) .. u_(k+p), (T, 2p)
    d = c[k[:, None] + np.arange(-p, 1)]  # d_(k-p) .. d_k, (T, p + 1, dim)
    levels = [d.copy()] if keep else None
    xc = x[:, None]
    for r in range(1, p + 1):
        left, right = w[:, r - 1 : p], w[:, p : 2 * p - r + 1]
        a = ((xc - left) / (right - left))[..., None]
        prev = d[:, r - 1 : p]
        d[:, r:] = prev + a * (d[:, r:] - prev)  # all j of a round read the previous round
        if keep:
            levels.append(d[:, r:].copy())
    return levels if keep else d[:, p]


def span_polynomials(c: np.ndarray, u: np.ndarray, p: int, spans: np.ndarray):
    """Each span's piece as a polynomial: (mid (K,), width h (K,), coefficients (p + 1, d, K)).

    de Boor's triangle run once per span with polynomials in s = (x - mid) / h instead of
    numbers: a = a0 + a1 s is linear in s, so round r raises the degree by one. On the span
    |s| <= 1/2, where the centred power form of a degree-7 piece loses under 2^7 ulps.
    """
    k = spans
    mid, h = 0.5 * (u[k] + u[k + 1]), u[k + 1] - u[k]
    poly = np.zeros((len(k), p + 1, p + 1, c.shape[1]))  # [span, j, power of s, coordinate]
    poly[:, :, 0] = c[k[:, None] + np.arange(-p, 1)]
    # the knots of every (round r, point j) pair at once, rounds one after another:
    # left u_(k-p+j) and right u_(k+1+j-r), as offsets from k
    rr, jj = np.array([(r, j) for r in range(1, p + 1) for j in range(r, p + 1)]).T
    left, right = u[k[:, None] + (jj - p)], u[k[:, None] + (jj + 1 - rr)]
    a0 = (mid[:, None] - left) / (right - left)  # a = (x - left) / (right - left) = a0 + a1 s
    a1 = h[:, None] / (right - left)
    start = 0
    for r in range(1, p + 1):
        sl = slice(start, start + p + 1 - r)
        start = sl.stop
        prev = poly[:, r - 1 : p, :r]  # degree r - 1: only powers 0..r-1 are non-zero yet
        diff = poly[:, r:, :r] - prev
        poly[:, r:, :r] = prev + a0[:, sl, None, None] * diff
        poly[:, r:, 1 : r + 1] += a1[:, sl, None, None] * diff
    return mid, h, np.ascontiguousarray(poly[:, p].transpose(1, 2, 0))


def _horner(mid, h, coef, spans_start, x):
    """Evaluate the span polynomials at flat x: (T, d). One gather per power, coordinates flat."""
    n_coef, dim, n_spans = coef.shape
    j = np.searchsorted(spans_start, x, side="right") - 1
    np.clip(j, 0, n_spans - 1, out=j)
    s = x - np.take(mid, j, mode="clip")
    s *= np.take(1.0 / h, j, mode="clip")
    idx = j[None, :] + (n_spans * np.arange(dim))[:, None]  # (d, T) into each (d * K) table
    table = coef.reshape(n_coef, dim * n_spans)
    out = np.take(table[-1], idx, mode="clip")  # in range by construction; "raise" would buffer
    tmp = np.empty_like(out)
    for i in range(n_coef - 2, -1, -1):
        out *= s
        np.take(table[i], idx, out=tmp, mode="clip")
        out += tmp
    return np.ascontiguousarray(out.T)  # callers upload rows to the GPU: C order


def de_boor(control, knots, degree: int, t, *, method: str = "auto") -> np.ndarray:
    """Points of the degree-p B-spline with `control` (N, d) and `knots` (N + p + 1,) at t, t.shape + (d,).

    de Boor 1972: in the span k with u_k <= t < u_(k+1) (`find_spans`), p rounds of affine
    combinations reduce d_(k-p)..d_k to the point. Vectorized over t: spans by one binary
    search, then each round is one batched combination over (T, p + 1, d). For many samples
    (`method="auto"`; force with "triangle" or "polynomial") the same triangle is run once
    per span on polynomials in the local parameter (`span_polynomials`) and every sample
    evaluates its span's piece by Horner's rule: the same values up to rounding (the tests
    hold both to 1e-12 of scipy), for a cost per sample of p multiply-adds instead of
    p (p + 1) / 2 combinations. t must lie in [u_p, u_N]; at t = u_N the last span is used
    (the left limit), at an interior knot the span to its right.
    """
    if method not in ("auto", "triangle", "polynomial"):
        raise GeometryError(f"method must be one of auto, triangle, polynomial, got {method!r}")
    c, u, p = curve_args(control, knots, degree)
    t, x = _flat_t(t, u, p)
    ks = nonempty_spans(u, p)
    poly = method == "polynomial" or (
        method == "auto" and x.size > _POLY_SAMPLES_PER_COEFFICIENT * len(ks) * (p + 1)
    )
    if poly:
        mid, h, coef = span_polynomials(c, u, p, ks)
        out = _horner(mid, h, coef, u[ks], x)
    else:
        out = _triangle(c, u, p, x, find_spans(u, p, x, ks))
    return out.reshape(t.shape + (c.shape[1],))


def de_boor_construction(control, knots, degree: int, t) -> list[np.ndarray]:
    """Every level of de Boor's triangle at t, for drawing it: level r (r = 0..p) is t.shape + (p + 1 - r, d).

    Level 0 holds the p + 1 control points d_(k-p)..d_k that act on t's span, level r the
    points d_j^r (j = r..p) of round r, and level p the single point C(t): the B-spline
    counterpart of `de_casteljau` (de Boor 1972; Piegl & Tiller §3.2).
    """
    c, u, p = curve_args(control, knots, degree)
    t, x = _flat_t(t, u, p)
    levels = _triangle(c, u, p, x, find_spans(u, p, x), keep=True)
    return [lv.reshape(t.shape + lv.shape[1:]) for lv in levels]


def basis_functions(knots, degree: int, t) -> np.ndarray:
    """All N B-spline basis functions N_(i,p) at t, t.shape + (N,) (N = len(knots) - p - 1).

    The Cox–de Boor recursion (Cox 1972; de Boor 1972) on the whole knot vector, written
    out independently of `de_boor` so that each checks the other:
    N_(i,0) = 1 on [u_i, u_(i+1)), and
    N_(i,r) = (t - u_i) / (u_(i+r) - u_i) N_(i,r-1) + (u_(i+r+1) - t) / (u_(i+r+1) - u_(i+1)) N_(i+1,r-1),
    a term with a zero denominator being 0 (0/0 := 0). At t = u_N the last non-empty span of the
    domain counts as containing t, so the functions are continuous from the left there.
    """
    p = check_degree(degree)
    lo, hi = domain(knots, p)
    u = np.asarray(knots, dtype=np.float64)
    n = len(u) - p - 1
    t, x = _flat_t(t, u, p)
    xc = x[:, None]
    b = ((u[:-1] <= xc) & (xc < u[1:])).astype(np.float64)  # (T, N + p): degree 0
    end = x == hi
    if end.any():
        last = int(np.flatnonzero(u[:n] < hi)[-1])  # the last knot interval that ends at u_N
        b[end] = 0.0
        b[end, last] = 1.0
    for r in range(1, p + 1):
        m = len(u) - 1 - r  # functions of degree r
        ui, uir, ui1, uir1 = u[:m], u[r : r + m], u[1 : 1 + m], u[r + 1 : r + 1 + m]
        d1, d2 = uir - ui, uir1 - ui1
        w1 = np.divide(xc - ui, d1, out=np.zeros((len(x), m)), where=d1 > 0)
        w2 = np.divide(uir1 - xc, d2, out=np.zeros((len(x), m)), where=d2 > 0)
        b = w1 * b[:, :-1] + w2 * b[:, 1:]
    return b.reshape(t.shape + (n,))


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


__all__ = [
    "basis_functions",
    "check_knots",
    "curve_args",
    "de_boor",
    "de_boor_construction",
    "domain",
    "open_uniform_knots",
    "span_polynomials",
    "uniform_cubic_to_bezier",
    "uniform_knots",
]
