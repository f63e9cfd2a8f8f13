"""Free-form deformation of points by a trivariate Bernstein lattice (Sederberg & Parry 1986).

A lattice is a parallelepiped X0 + s S + t T + u U, (s, t, u) in [0, 1]^3, carrying
(l+1)(m+1)(n+1) control points P_ijk, at rest X0 + (i/l) S + (j/m) T + (k/n) U. A point with
local coordinates (s, t, u) moves to

    X'(s, t, u) = Σ_i Σ_j Σ_k B_i^l(s) B_j^m(t) B_k^n(u) P_ijk        (Sederberg & Parry, eq. 2)

With the control points at rest this is the identity (linear precision of the Bernstein basis),
and an affine map of the control points moves every point by the same map (the weights sum to 1).
The normals of the deformed surface follow from the Jacobian J = ∂X'/∂X: n' ∝ J^{-T} n
(Sederberg & Parry, section 4; Barr 1984 for the normal rule).

Evaluation is separable: the three univariate bases are computed once per point, (l+1), (m+1),
(n+1) values, never a (l+1)(m+1)(n+1)-weight row per point; `ffd` runs the sum compiled
(ffd_kernel.py), `ffd_numpy` and the Jacobian as small matrix products.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bezier.curves import bernstein, bernstein_rows
from ..errors import GeometryError
from ..mesh import as_positions
from ..validate import all_finite, float_array, integer, number
from .ffd_kernel import tensor_sum


@dataclass(frozen=True, eq=False)  # arrays inside: identity equality and hash, never an elementwise ==
class Lattice:
    """The parallelepiped of an FFD: corner `origin` (3,), edge vectors `axes` (3, 3) as rows
    S, T, U, and `shape` (l, m, n) cells per axis, so (l+1, m+1, n+1) control points."""

    origin: np.ndarray
    axes: np.ndarray
    shape: tuple[int, int, int]

    def __post_init__(self):
        o = all_finite(float_array(self.origin, "origin"), "origin", 0)
        a = all_finite(float_array(self.axes, "axes"), "axes", 0)
        if o.shape != (3,):
            raise GeometryError(f"origin must have shape (3,), got {o.shape}")
        if a.shape != (3, 3):
            raise GeometryError(f"axes must have shape (3, 3) (rows S, T, U), got {a.shape}")
        vol = float(np.linalg.det(a))
        if not abs(vol) > 1e-12 * float(np.abs(a).max() or 1.0) ** 3:
            raise GeometryError("axes must span 3D (a lattice of non-zero volume), got a flat or empty box")
        shape = _shape(self.shape)
        object.__setattr__(self, "origin", o)
        object.__setattr__(self, "axes", a)
        object.__setattr__(self, "shape", shape)

    @classmethod
    def around(cls, points, shape=(4, 4, 4), margin: float = 0.05) -> "Lattice":
        """The axis-aligned lattice around `points` (V, 3), grown by `margin` times its diagonal
        on every side, so every point lies strictly inside and a flat mesh still gets a box."""
        p = as_positions(points, "points")
        if len(p) == 0:
            raise GeometryError("points must hold at least one point to put a lattice around")
        margin = number(margin, "margin")
        if margin < 0:
            raise GeometryError(f"margin must be >= 0, got {margin!r}")
        lo, hi = p.min(axis=0), p.max(axis=0)
        diag = float(np.linalg.norm(hi - lo)) or 1.0
        # a margin of the diagonal, not of each side: a flat side gets the same pad as the others
        pad = max(margin * diag, 1e-9 * diag)
        lo, hi = lo - pad, hi + pad
        return cls(lo, np.diag(hi - lo), shape)

    @property
    def size(self) -> np.ndarray:
        """(3,) lengths of S, T, U."""
        return np.linalg.norm(self.axes, axis=1)


def _shape(shape) -> tuple[int, int, int]:
    try:
        items = tuple(shape)
    except TypeError:
        raise GeometryError(f"lattice shape must be three cell counts (l, m, n), got {shape!r}") from None
    if len(items) != 3:
        raise GeometryError(f"lattice shape must be three cell counts (l, m, n), got {shape!r}")
    return tuple(integer(v, f"lattice shape[{k}]", 1, 32) for k, v in enumerate(items))


def control_points(lattice: Lattice) -> np.ndarray:
    """(l+1, m+1, n+1, 3) rest positions X0 + (i/l) S + (j/m) T + (k/n) U."""
    l, m, n = lattice.shape
    g = np.stack(np.meshgrid(np.linspace(0, 1, l + 1), np.linspace(0, 1, m + 1), np.linspace(0, 1, n + 1),
                             indexing="ij"), axis=-1)
    return lattice.origin + g @ lattice.axes


def local_coordinates(lattice: Lattice, points) -> np.ndarray:
    """(N, 3) (s, t, u) of `points` (N, 3): X = X0 + s S + t T + u U solved for (s, t, u);
    in [0, 1]^3 inside the lattice. The inverse of the 3x3 axes is Sederberg & Parry's
    cross-product formula s = (T × U)·(X − X0) / ((T × U)·S) for all three at once."""
    p = as_positions(points, "points")
    return (p - lattice.origin) @ np.linalg.inv(lattice.axes)


def _control(lattice: Lattice, control) -> np.ndarray:
    l, m, n = lattice.shape
    c = all_finite(float_array(control, "control"), "control")
    if c.shape != (l + 1, m + 1, n + 1, 3):
        raise GeometryError(f"control must have shape {(l + 1, m + 1, n + 1, 3)} for a lattice of shape "
                            f"{lattice.shape}, got {c.shape}")
    return c


def _bases(lattice: Lattice, stu: np.ndarray) -> list[np.ndarray]:
    """The three univariate bases as rows, (l+1, N), (m+1, N), (n+1, N)."""
    cols = np.ascontiguousarray(stu.T)
    return [bernstein_rows(d, cols[a]) for a, d in enumerate(lattice.shape)]


def _derivatives(lattice: Lattice, stu: np.ndarray) -> list[np.ndarray]:
    """The bases' derivatives as rows, from `bezier.curves.bernstein` (the Jacobian is not the
    hot path; its finite-difference test then also checks the rows against the owner)."""
    return [np.ascontiguousarray(bernstein(d, stu[:, a], 1).T) for a, d in enumerate(lattice.shape)]


def _tensor(bs: np.ndarray, bt: np.ndarray, bu: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Σ_ijk bs_i bt_j bu_k c_ijk for every point: (N, 3), from the bases as rows (d+1, N).

    (t, u) first: their outer product, ((m+1)(n+1), N), times the control points laid out as
    ((l+1)·3, (m+1)(n+1)) is one BLAS product; then the s basis, l+1 row updates. For a 5x5x5
    lattice that is 25 + 15 values per point, never a 125-weight row per point."""
    l1, m1, n1, _ = c.shape
    tu = (bt[:, None, :] * bu[None, :, :]).reshape(m1 * n1, -1)
    cj = c.transpose(0, 3, 1, 2).reshape(l1 * 3, m1 * n1)
    q = _product(cj, tu).reshape(l1, 3, -1)  # (i, xyz, N)
    out = q[0] * bs[0]
    for i in range(1, l1):  # the l+1 lattice layers, not the points
        out += q[i] * bs[i]
    return out.T


SUB = 512  # points per BLAS call: below OpenBLAS's threading threshold for a (15, 25) factor


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for a small a (r, k) and a wide b (k, N), as a stack of (k, SUB) products.

    One wide product crosses OpenBLAS's threading threshold, and on oversubscribed cores its
    thread pool waits for descheduled workers: 3-9x slower under a load of 3 on 2 cores, equal
    when idle (benchmarks/deform.py). matmul over a stack calls BLAS once per SUB columns below
    the threshold, in C, with no Python loop."""
    n = b.shape[1]
    k = n // SUB
    out = np.empty((a.shape[0], n))
    if k:
        head = k * SUB
        np.matmul(a, b[:, :head].reshape(b.shape[0], k, SUB).transpose(1, 0, 2),
                  out=out[:, :head].reshape(a.shape[0], k, SUB).transpose(1, 0, 2))
    if n > k * SUB:
        out[:, k * SUB:] = a @ b[:, k * SUB:]
    return out


def ffd(lattice: Lattice, control, points) -> np.ndarray:
    """(N, 3) points moved by the lattice with control points `control` (l+1, m+1, n+1, 3)
    (Sederberg & Parry 1986, eq. 2). Points outside the lattice follow the same polynomial
    (extrapolated), so keep the lattice around the mesh (`Lattice.around`).

    Evaluated by the compiled chunked kernel of ffd_kernel.py; `ffd_numpy` is the same sum
    vectorized with numpy, the reference the kernel is tested against."""
    c = _control(lattice, control)
    p = as_positions(points, "points")
    return tensor_sum(p, lattice.origin, lattice.axes, c)


BLOCK = 8192  # points per pass: the (25, BLOCK) (t, u) products stay in a 2 MB L2 cache


def ffd_numpy(lattice: Lattice, control, points) -> np.ndarray:
    """`ffd` with numpy: in blocks of BLOCK points the whole chain (local coordinates, bases,
    tensor sum as one BLAS product per 512 points) runs on cache-resident rows, twice as fast
    at 100k points as one pass over all of them, and 1.5-2x slower than the compiled kernel
    (benchmarks/deform.py)."""
    c = _control(lattice, control)
    p = as_positions(points, "points")
    inv_t = np.linalg.inv(lattice.axes).T
    out = np.empty_like(p)
    for start in range(0, len(p), BLOCK):  # blocks of points, each one vectorized
        blk = p[start:start + BLOCK]
        stu = inv_t @ (blk - lattice.origin).T  # (3, B): (s, t, u) as rows, see local_coordinates
        out[start:start + BLOCK] = _tensor(*(bernstein_rows(d, stu[a]) for a, d in enumerate(lattice.shape)), c)
    return out


def ffd_jacobian(lattice: Lattice, control, points) -> np.ndarray:
    """(N, 3, 3) J[n, d, c] = ∂X'_d / ∂X_c at each point: the derivative of eq. 2 in (s, t, u)
    (one differentiated basis per column) times ∂(s, t, u)/∂X, the inverse of the axes."""
    c = _control(lattice, control)
    stu = local_coordinates(lattice, points)
    b = _bases(lattice, stu)
    d = _derivatives(lattice, stu)
    cols = [_tensor(d[0], b[1], b[2], c), _tensor(b[0], d[1], b[2], c), _tensor(b[0], b[1], d[2], c)]
    dstu = np.stack(cols, axis=-1)  # (N, 3 xyz', 3 stu)
    # stu = (X − X0) A^{-1}, so ∂stu_a/∂X_c = A^{-1}[c, a]
    return dstu @ np.linalg.inv(lattice.axes).T


def ffd_normals(lattice: Lattice, control, points, normals) -> np.ndarray:
    """(N, 3) unit normals of the deformed surface: n' ∝ J^{-T} n.

    Computed with the cofactor matrix cof(J) = det(J) J^{-T} (columns c1×c2, c2×c0, c0×c1 of J),
    which needs no inverse and stays defined where the lattice folds (det J = 0); its sign is the
    one of the deformed triangles' own cross products, so a mirroring lattice flips the normal
    just as it flips the faces' winding. A zero result is left zero."""
    n = as_positions(normals, "normals")
    j = ffd_jacobian(lattice, control, points)
    if len(n) != len(j):
        raise GeometryError(f"normals must have one row per point: {len(j)} points, got {len(n)} normals")
    c0, c1, c2 = j[:, :, 0], j[:, :, 1], j[:, :, 2]
    out = n[:, :1] * np.cross(c1, c2) + n[:, 1:2] * np.cross(c2, c0) + n[:, 2:] * np.cross(c0, c1)
    length = np.linalg.norm(out, axis=1, keepdims=True)
    np.divide(out, length, out=out, where=length > 0)
    return out
