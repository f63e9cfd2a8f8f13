"""Tensor-product B-spline patches: point, partial derivatives, normal, and bicubic grids as Bézier patches.

S(u, v) = sum_i sum_j N_(i,p_v)(v) N_(j,p_u)(u) P[i, j] (Piegl & Tiller, "The NURBS
Book", ch. 3.4), with the Bézier patches' conventions (`patches`): the control
grid is (m, n, d) row-major, u runs along a row (column index j, knots_u of
n + p_u + 1 values), v across the rows (row index i, knots_v of m + p_v + 1).

The basis values at a parameter are the p + 1 non-zero functions of its span,
by the triangular Cox–de Boor scheme (Piegl & Tiller A2.2); derivatives raise
the degree with N'_(i,r) = r / (u_(i+r) - u_i) N_(i,r-1) - r / (u_(i+r+1) - u_(i+1)) N_(i+1,r-1)
in the top rounds instead (A2.3).

A uniform bicubic B-spline patch over one span is a bicubic Bézier patch: the
uniform cubic's B-spline-to-Bézier matrix (`UNIFORM_CUBIC_TO_BEZIER`, the rows of
`bspline.uniform_cubic_to_bezier`) applied along u and along v, B = M P Mᵀ per
coordinate (Farin, "Curves and Surfaces for CAGD", B-spline surfaces). That is
what the viewer tessellates with the Bézier patch shaders.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import integer
from .bspline_knots import check_degree, check_in_domain, check_knots, find_spans, nonempty_spans
from .curves import as_parameter
from .patches import as_patch

# b0 = (d0 + 4 d1 + d2) / 6, b1 = (2 d1 + d2) / 3, b2 = (d1 + 2 d2) / 3, b3 = (d1 + 4 d2 + d3) / 6
UNIFORM_CUBIC_TO_BEZIER = np.array([[1, 4, 1, 0], [0, 4, 2, 0], [0, 2, 4, 0], [0, 1, 4, 1]]) / 6.0
# Where |∂u × ∂v| is this small relative to the bound on |∂u| |∂v| (`_degenerate_tolerance`), the
# normal is taken a little way inside: far below a real surface's value, far above rounding.
_DEGENERATE = 1e-10
_NUDGES = (1e-6, 1e-4, 1e-2, 0.1)


def local_basis(u: np.ndarray, p: int, x: np.ndarray, order: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(k (T,), values (T, p + 1)): the order-th derivative of N_(k-p..k, p) at flat x in span k.

    Degree 0 is the indicator of the span; each round r builds the r + 1 functions of
    degree r from the r of degree r - 1, as values (Cox–de Boor) for r <= p - order and as
    derivatives above. Zero denominators (repeated knots) give zero terms (0/0 := 0).
    """
    k = find_spans(u, p, x)
    b = np.ones((len(x), 1))
    if order > p:
        return k, np.zeros((len(x), p + 1))
    xc = x[:, None]
    for r in range(1, p + 1):
        i = k[:, None] + np.arange(-r, 1)  # the new functions N_(i,r), i = k-r..k
        d1, d2 = u[i + r] - u[i], u[i + r + 1] - u[i + 1]
        z = np.zeros(i.shape)
        if r <= p - order:
            w1 = np.divide(xc - u[i], d1, out=z.copy(), where=d1 > 0)
            w2 = np.divide(u[i + r + 1] - xc, d2, out=z, where=d2 > 0)
        else:
            w1 = np.divide(r, d1, out=z.copy(), where=d1 > 0)
            w2 = -np.divide(r, d2, out=z, where=d2 > 0)
        new = w2[:, :-1] * b  # N_(i+1,r-1) is the old function at the same position
        new = np.concatenate([new, np.zeros((len(x), 1))], axis=1)
        new[:, 1:] += w1[:, 1:] * b  # N_(i,r-1) is the old function one position left
        b = new
    return k, b


def _patch_args(control, knots_u, knots_v, degree_u, degree_v):
    c = as_patch(control)
    pu, pv = check_degree(degree_u, "degree_u"), check_degree(degree_v, "degree_v")
    m, n = c.shape[:2]
    if n < pu + 1 or m < pv + 1:
        raise GeometryError(
            f"a degree ({pu}, {pv}) patch needs at least {pv + 1} x {pu + 1} control points "
            f"(rows x columns), got {m} x {n}"
        )
    ku = check_knots(knots_u, n, pu, "knots_u")
    kv = check_knots(knots_v, m, pv, "knots_v")
    return c, ku, kv, pu, pv


def _flat_uv(u, v, ku, kv, pu, pv):
    u, v = np.broadcast_arrays(as_parameter(u, "u"), as_parameter(v, "v"))
    uf, vf = u.ravel(), v.ravel()
    check_in_domain(uf, ku, pu, "u", "knots_u")
    check_in_domain(vf, kv, pv, "v", "knots_v")
    return u.shape, uf, vf


def _eval(c, ku, kv, pu, pv, uf, vf, du, dv):
    k_u, bu = local_basis(ku, pu, uf, du)
    k_v, bv = local_basis(kv, pv, vf, dv)
    rows = k_v[:, None] + np.arange(-pv, 1)
    cols = k_u[:, None] + np.arange(-pu, 1)
    block = c[rows[:, :, None], cols[:, None, :]]  # (T, pv + 1, pu + 1, d)
    return np.einsum("ta,tb,tabd->td", bv, bu, block, optimize=True)


def bspline_patch_derivative(control, knots_u, knots_v, degree_u: int, degree_v: int, u, v,
                             du: int = 0, dv: int = 0) -> np.ndarray:
    """∂^(du+dv) S / ∂u^du ∂v^dv at (u, v) (broadcast together), shape + (d,); du = dv = 0 is the point."""
    c, ku, kv, pu, pv = _patch_args(control, knots_u, knots_v, degree_u, degree_v)
    shape, uf, vf = _flat_uv(u, v, ku, kv, pu, pv)
    out = _eval(c, ku, kv, pu, pv, uf, vf, integer(du, "du"), integer(dv, "dv"))
    return out.reshape(shape + (c.shape[2],))


def bspline_patch_point(control, knots_u, knots_v, degree_u: int, degree_v: int, u, v) -> np.ndarray:
    """S(u, v), shape broadcast(u, v).shape + (d,)."""
    return bspline_patch_derivative(control, knots_u, knots_v, degree_u, degree_v, u, v)


def _degenerate_tolerance(c, ku, kv, pu, pv) -> float:
    """_DEGENERATE times a bound on |∂u| |∂v|: the derivative's control points are
    p (P_(j+1) - P_j) / (u_(j+p+1) - u_(j+1)), at most p · net diagonal / shortest span."""
    diag = float(np.linalg.norm(np.ptp(c, axis=(0, 1))))
    hu = np.diff(ku)[nonempty_spans(ku, pu)].min()
    hv = np.diff(kv)[nonempty_spans(kv, pv)].min()
    return _DEGENERATE * (pu * diag / hu) * (pv * diag / hv)


def bspline_patch_normal(control, knots_u, knots_v, degree_u: int, degree_v: int, u, v) -> np.ndarray:
    """Unit ∂u × ∂v at (u, v). Where it vanishes (a collapsed row of the net), the normal of a
    point moved a little towards the domain's centre, as `patches` does for Bézier patches."""
    c, ku, kv, pu, pv = _patch_args(control, knots_u, knots_v, degree_u, degree_v)
    if c.shape[2] != 3:
        raise GeometryError(f"a normal needs a 3D patch, got points of dimension {c.shape[2]}")
    shape, uf, vf = _flat_uv(u, v, ku, kv, pu, pv)

    tol = _degenerate_tolerance(c, ku, kv, pu, pv)

    def raw(a, b):
        nrm = np.cross(_eval(c, ku, kv, pu, pv, a, b, 1, 0), _eval(c, ku, kv, pu, pv, a, b, 0, 1))
        return nrm, np.linalg.norm(nrm, axis=1) > tol

    nrm, ok = raw(uf, vf)
    cu, cv = 0.5 * (ku[pu] + ku[-pu - 1]), 0.5 * (kv[pv] + kv[-pv - 1])
    for eta in _NUDGES:
        bad = np.flatnonzero(~ok)
        if not bad.size:
            break
        n2, ok2 = raw(uf[bad] + eta * (cu - uf[bad]), vf[bad] + eta * (cv - vf[bad]))
        nrm[bad[ok2]], ok[bad[ok2]] = n2[ok2], True
    nrm[~ok] = (0.0, 0.0, 1.0)  # a patch collapsed to a curve or a point has no normal
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    return nrm.reshape(shape + (3,))


def bspline_patch_to_bezier(control) -> np.ndarray:
    """The (4, 4, d) Bézier control points of a uniform bicubic B-spline patch's middle span.

    control is (4, 4, d); on `uniform_knots(4, 3)` in u and v its one span is [3, 4]², and
    Bézier (s, t) in [0, 1]² is B-spline (3 + s, 3 + t). B = M P Mᵀ (module docstring).
    """
    c = as_patch(control)
    if c.shape[:2] != (4, 4):
        raise GeometryError(f"a bicubic B-spline patch has 4 x 4 control points, got {c.shape[0]} x {c.shape[1]}")
    return np.einsum("ai,ijd,bj->abd", UNIFORM_CUBIC_TO_BEZIER, c, UNIFORM_CUBIC_TO_BEZIER)


def bspline_grid_to_bezier(control) -> np.ndarray:
    """All (m - 3)(n - 3) bicubic Bézier patches of a uniform bicubic B-spline grid (m, n, d), m, n >= 4.

    Patch a (n - 3) + b covers rows a..a+3 and columns b..b+3 of the net, i.e. B-spline
    parameters (u, v) in [3 + b, 4 + b] x [3 + a, 4 + a] on `uniform_knots`; (P, 4, 4, d).
    Neighbouring patches share their boundary curves and are C2 across them.
    """
    c = as_patch(control)
    m, n = c.shape[:2]
    if m < 4 or n < 4:
        raise GeometryError(f"a bicubic B-spline grid needs at least 4 x 4 control points, got {m} x {n}")
    win = np.lib.stride_tricks.sliding_window_view(c, (4, 4), axis=(0, 1))  # (m-3, n-3, d, 4, 4)
    out = np.einsum("ai,pqdij,bj->pqabd", UNIFORM_CUBIC_TO_BEZIER, win, UNIFORM_CUBIC_TO_BEZIER, optimize=True)
    return out.reshape(-1, 4, 4, c.shape[2])


__all__ = [
    "UNIFORM_CUBIC_TO_BEZIER",
    "bspline_grid_to_bezier",
    "bspline_patch_derivative",
    "bspline_patch_normal",
    "bspline_patch_point",
    "bspline_patch_to_bezier",
    "local_basis",
]
