"""Tensor-product Bézier patches of any degree: point, partial derivatives, twist and a robust normal.

Conventions (shared with the tessellation shaders and the BPT reader):

- A patch is an (m + 1, n + 1, d) control grid P[i, j], stored row-major as in
  the BPT file (point k of a patch is P[k // (n + 1), k % (n + 1)]).
- u runs along a row (column index j, degree n), v across the rows (row
  index i, degree m): S(u, v) = sum_i sum_j B_i^m(v) B_j^n(u) P[i, j], like an
  image indexed [row, column] = [v, u]. In GLSL: u = gl_TessCoord.x picks the
  column, v = gl_TessCoord.y the row, index = row * (n + 1) + column.
- The normal is ∂S/∂u × ∂S/∂v, normalized. For the teapot data this points outward.

Derivatives use the differentiated Bernstein basis (Farin, "Curves and
Surfaces for CAGD", tensor-product patches). Where ∂u × ∂v vanishes, as on
the teapot's collapsed lid and bottom rows, the normal is its limit from
inside the patch: if ∂u ≡ 0 along the row v = v0, then
∂u(u, v0 + h) = h ∂²S/∂u∂v + O(h²), so the normal is ±(∂²S/∂u∂v × ∂v), the
sign that of h pointing into the patch (and symmetrically for a collapsed
column). Where that vanishes too, the normal is taken a little way inside.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from ..validate import all_finite, float_array, integer
from .curves import as_parameter, bernstein

# |∂u × ∂v| below this times ((degree + 1) · control-net diagonal)^2 counts as zero:
# far below any real surface's value, far above the rounding left on a collapsed row.
DEGENERATE = 1e-10
# Steps (as fractions of the way to the patch centre) of the last-resort normal inside the patch.
_NUDGES = (1e-4, 1e-3, 1e-2, 1e-1, 0.5)
_FALLBACK_NORMAL = np.array([0.0, 0.0, 1.0])  # only for a patch collapsed to a point or a curve


def as_patch(control, name: str = "control") -> np.ndarray:
    """Return an (m + 1, n + 1, d) float64 control grid with m, n >= 1 and finite values, or raise."""
    c = float_array(control, name, "an (m + 1, n + 1, d) array")
    if c.ndim != 3 or c.shape[0] < 2 or c.shape[1] < 2 or c.shape[2] < 1:
        raise GeometryError(f"{name} must have shape (m + 1, n + 1, d) with degrees m, n >= 1, got {c.shape}")
    return all_finite(c, name)


def _eval(c: np.ndarray, pidx, u: np.ndarray, v: np.ndarray, du: int, dv: int) -> np.ndarray:
    """∂^(du+dv) S / ∂u^du ∂v^dv at flat (u, v); c is one grid (pidx None) or a batch indexed by pidx."""
    m, n = c.shape[-3] - 1, c.shape[-2] - 1
    bu, bv = bernstein(n, u, du), bernstein(m, v, dv)
    if pidx is None:
        return np.einsum("ki,kj,ijd->kd", bv, bu, c, optimize=True)
    return np.einsum("ki,kj,kijd->kd", bv, bu, c[pidx], optimize=True)


def degenerate_tolerance(c: np.ndarray) -> np.ndarray:
    """|∂u × ∂v| at or below this is degenerate: DEGENERATE · ((degree + 1) · control-net diagonal)^2.

    The convex hull property of the hodograph bounds |∂u| |∂v| by degree^2 · diagonal^2,
    so the test is relative to the patch's size. Scalar for one grid, (P,) for a batch.
    """
    diag = np.linalg.norm(np.ptp(c, axis=(-3, -2)), axis=-1)
    return DEGENERATE * (max(c.shape[-3], c.shape[-2]) * diag) ** 2


def _unit(n: np.ndarray) -> np.ndarray:
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def limit_normals(c, pidx, u, v, su, sv, tol) -> np.ndarray:
    """Unit normals at points where ∂u × ∂v is degenerate: its limit from inside the patch. Never NaN.

    c is one (m+1, n+1, 3) grid with pidx None, or a batch (P, m+1, n+1, 3) with a
    patch index per point; u, v (K,), su, sv (K, 3) and tol (scalar or (K,)) are per point.
    """
    tw = _eval(c, pidx, u, v, 1, 1)
    inward_u = np.where(u <= 0.5, 1.0, -1.0)[:, None]
    inward_v = np.where(v <= 0.5, 1.0, -1.0)[:, None]
    # the derivative that vanished is replaced by h times the twist, h pointing into the patch
    su_gone = (np.linalg.norm(su, axis=-1) <= np.linalg.norm(sv, axis=-1))[:, None]
    cand = np.where(su_gone, inward_v * np.cross(tw, sv), inward_u * np.cross(su, tw))
    tol = np.broadcast_to(tol, u.shape)
    still = ~(np.linalg.norm(cand, axis=-1) > tol)
    for eta in _NUDGES:  # both derivatives vanish, or the twist does: step towards the centre
        if not still.any():
            break
        k = np.flatnonzero(still)
        un, vn = u[k] + eta * (0.5 - u[k]), v[k] + eta * (0.5 - v[k])
        sub = None if pidx is None else pidx[k]
        nn = np.cross(_eval(c, sub, un, vn, 1, 0), _eval(c, sub, un, vn, 0, 1))
        ok = np.linalg.norm(nn, axis=-1) > tol[k]
        cand[k[ok]] = nn[ok]
        still[k[ok]] = False
    cand[still] = _FALLBACK_NORMAL
    return _unit(cand)


def robust_normals(c, u, v, su, sv) -> np.ndarray:
    """Unit ∂u × ∂v of one grid at flat (u, v), with `limit_normals` where it is degenerate."""
    n = np.cross(su, sv)
    tol = degenerate_tolerance(c)
    bad = np.flatnonzero(~(np.linalg.norm(n, axis=-1) > tol))
    if bad.size:
        n[bad] = limit_normals(c, None, u[bad], v[bad], su[bad], sv[bad], tol)
    return _unit(n)


def _flat(u, v):
    u, v = np.broadcast_arrays(as_parameter(u, "u"), as_parameter(v, "v"))
    return u.shape, u.ravel(), v.ravel()


def patch_derivative(control, u, v, du: int = 0, dv: int = 0) -> np.ndarray:
    """∂^(du+dv) S / ∂u^du ∂v^dv at (u, v) (broadcast together); shape + (d,). du = dv = 0 is the point."""
    c = as_patch(control)
    shape, uf, vf = _flat(u, v)
    out = _eval(c, None, uf, vf, integer(du, "du", 0), integer(dv, "dv", 0))
    return out.reshape(shape + (c.shape[2],))


def patch_point(control, u, v) -> np.ndarray:
    """S(u, v), shape broadcast(u, v).shape + (d,)."""
    return patch_derivative(control, u, v)


@dataclass(frozen=True, eq=False)
class PatchFrame:
    """Point, ∂u, ∂v, twist ∂²S/∂u∂v and unit normal at each (u, v)."""

    point: np.ndarray
    du: np.ndarray
    dv: np.ndarray
    twist: np.ndarray
    normal: np.ndarray


def patch_frame(control, u, v) -> PatchFrame:
    """Everything at (u, v) for a 3D patch; the normal is robust at collapsed edges (module docstring)."""
    c = as_patch(control)
    if c.shape[2] != 3:
        raise GeometryError(f"a normal needs a 3D patch, got points of dimension {c.shape[2]}")
    shape, uf, vf = _flat(u, v)
    p, su, sv, tw = (_eval(c, None, uf, vf, a, b) for a, b in ((0, 0), (1, 0), (0, 1), (1, 1)))
    nrm = robust_normals(c, uf, vf, su, sv)
    return PatchFrame(*(a.reshape(shape + (3,)) for a in (p, su, sv, tw, nrm)))


def patch_normal(control, u, v) -> np.ndarray:
    """Unit normal ∂u × ∂v / |∂u × ∂v| at (u, v), with the limit from inside where it vanishes."""
    return patch_frame(control, u, v).normal


def corner_twists(control) -> np.ndarray:
    """Twist vectors ∂²S/∂u∂v at the corners, (2, 2, d) indexed [v corner, u corner].

    Each is m n Δ_i Δ_j P of the corner's cell of the control net (Farin, tensor-product patches).
    """
    c = as_patch(control)
    m, n = c.shape[0] - 1, c.shape[1] - 1
    out = np.empty((2, 2, c.shape[2]))
    for a, i in enumerate((0, m - 1)):
        for b, j in enumerate((0, n - 1)):
            out[a, b] = m * n * (c[i + 1, j + 1] - c[i + 1, j] - c[i, j + 1] + c[i, j])
    return out
