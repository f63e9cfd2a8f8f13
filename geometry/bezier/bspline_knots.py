"""Knot vectors of B-splines: uniform and open-uniform (clamped) vectors, their checks, the domain, spans.

A degree-p B-spline with N control points has N + p + 1 non-decreasing knots
u_0..u_(N+p) and is defined on the domain [u_p, u_N] (Piegl & Tiller, "The
NURBS Book", 2nd ed., ch. 2). A knot of multiplicity s lowers the continuity
there to C^(p-s); at most p + 1 equal knots make sense (p + 1 at an interior
knot already allows a jump), so more is refused.

Spans: t lies in span k when u_k <= t < u_(k+1) with the span non-empty; at
the right end of the domain t = u_N is given to the last non-empty span (the
left limit), so that an open-uniform curve ends on its last control point.
Every evaluator here (de Boor, the basis, knot insertion, patches) uses this
rule, the one scipy's `BSpline` uses too.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import float_array, integer

MAX_DEGREE = 7  # the curve scene's slider; higher degrees add nothing a course shows


def check_degree(degree, name: str = "degree") -> int:
    """`degree` as an int in 1..MAX_DEGREE, or GeometryError naming it."""
    return integer(degree, name, 1, MAX_DEGREE)


def _count(n_control, degree) -> tuple[int, int]:
    p = check_degree(degree)
    n = integer(n_control, "n_control", p + 1)
    return n, p


def uniform_knots(n_control: int, degree: int) -> np.ndarray:
    """0, 1, ..., n_control + degree: the uniform (unclamped) knot vector; domain [degree, n_control].

    Degree 0 is accepted here for the old callers that built step functions; the
    evaluators take degrees 1..7.
    """
    n = integer(n_control, "n_control", 1)
    p = integer(degree, "degree", 0)
    return np.arange(n + p + 1, dtype=np.float64)


def open_uniform_knots(n_control: int, degree: int) -> np.ndarray:
    """The clamped vector 0 (p + 1 times), 1, ..., N - p - 1, N - p (p + 1 times), domain [0, N - p].

    With p + 1 equal knots at each end the curve starts at the first control point
    and ends at the last, tangent to the control polygon there (Piegl & Tiller §2.2).
    """
    n, p = _count(n_control, degree)
    inner = np.arange(1, n - p, dtype=np.float64)
    return np.concatenate([np.zeros(p + 1), inner, np.full(p + 1, float(n - p))])


def check_knots(knots, n_control: int, degree: int, name: str = "knots") -> np.ndarray:
    """`knots` as a float64 (N + p + 1,) array if it is a valid knot vector, else GeometryError.

    Valid: finite, non-decreasing, N + p + 1 values, no value more than p + 1 times, and a
    non-empty domain [u_p, u_N]. The message names the first bad index.
    """
    n, p = _count(n_control, degree)
    u = float_array(knots, name, "a 1-D array")
    want = n + p + 1
    if u.ndim != 1 or len(u) != want:
        raise GeometryError(
            f"{name} must have N + p + 1 = {want} values for {n} control points of degree {p}, "
            f"got shape {u.shape}"
        )
    # one pass each for the valid case (every call of every evaluator comes here); the
    # diagnosis below runs only for a vector that fails: u_(i+p+1) > u_i means no value
    # repeats more than p + 1 times
    if np.isfinite(u).all() and (u[1:] >= u[:-1]).all() and (u[p + 1 :] > u[: -p - 1]).all() and u[p] < u[n]:
        return u
    bad = np.flatnonzero(~np.isfinite(u))
    if bad.size:
        raise GeometryError(f"{name}[{bad[0]}] = {u[bad[0]]} is not finite")
    down = np.flatnonzero(np.diff(u) < 0)
    if down.size:
        i = int(down[0]) + 1
        raise GeometryError(
            f"{name} must be non-decreasing: {name}[{i}] = {u[i]:g} < {name}[{i - 1}] = {u[i - 1]:g}"
        )
    # the run of equal values starting at index s: multiplicity = its length
    starts = np.flatnonzero(np.r_[True, u[1:] != u[:-1]])
    mult = np.diff(np.r_[starts, len(u)])
    over = np.flatnonzero(mult > p + 1)
    if over.size:
        s, m = int(starts[over[0]]), int(mult[over[0]])
        raise GeometryError(
            f"{name}[{s}..{s + m - 1}] = {u[s]:g} is a knot of multiplicity {m}; "
            f"degree {p} allows at most p + 1 = {p + 1}"
        )
    if not u[p] < u[n]:
        raise GeometryError(
            f"the domain [{name}[{p}], {name}[{n}]] = [{u[p]:g}, {u[n]:g}] is empty; "
            f"it needs {name}[{p}] < {name}[{n}]"
        )
    return u


def domain(knots, degree: int) -> tuple[float, float]:
    """(u_p, u_N): the parameter interval on which the B-spline is defined."""
    p = check_degree(degree)
    u = float_array(knots, "knots", "a 1-D array")
    n = len(u) - p - 1 if u.ndim == 1 else 0
    if n < p + 1:
        raise GeometryError(
            f"knots must be a 1-D array of at least 2 (p + 1) = {2 * p + 2} values for degree {p}, "
            f"got shape {u.shape}"
        )
    u = check_knots(u, n, p)
    return float(u[p]), float(u[n])


def check_in_domain(x: np.ndarray, u: np.ndarray, p: int, name: str = "t", knots: str = "knots") -> None:
    """GeometryError naming the first value of the flat parameters `x` outside [u_p, u_N]."""
    n = len(u) - p - 1
    lo, hi = u[p], u[n]
    if x.size == 0 or (x.min() >= lo and x.max() <= hi):  # two reductions: the common case is cheap
        return
    bad = np.flatnonzero((x < lo) | (x > hi))
    if bad.size:
        i = int(bad[0])
        where = f"{name}[{i}]" if x.size > 1 else name
        raise GeometryError(
            f"{where} = {x[i]:g} is outside the domain [{knots}[{p}], {knots}[{n}]] = [{lo:g}, {hi:g}]"
        )


def nonempty_spans(u: np.ndarray, p: int) -> np.ndarray:
    """Indices k in p..N-1 with u_k < u_(k+1): the spans of the domain that carry a polynomial piece."""
    n = len(u) - p - 1
    return np.flatnonzero(u[p:n] < u[p + 1 : n + 1]) + p


def find_spans(u: np.ndarray, p: int, x: np.ndarray, spans: np.ndarray | None = None) -> np.ndarray:
    """Span index k of each flat x (in the domain): u_k <= x < u_(k+1), the last span at x = u_N.

    A binary search over the starts of the non-empty spans only, so that a repeated
    knot never selects an empty span.
    """
    ks = nonempty_spans(u, p) if spans is None else spans
    j = np.searchsorted(u[ks], x, side="right") - 1
    np.clip(j, 0, len(ks) - 1, out=j)
    return ks[j]
