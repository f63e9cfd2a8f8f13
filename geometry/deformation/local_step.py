"""ARAP's local step compiled, one vertex at a time (Sorkine & Alexa 2007, eq. 5-9): the
covariance S_i = Σ_j w_ij e_ij e'_ij^T over the one-ring, its rotation R_i, then the global
step's right-hand side b_i = Σ_j (w_ij / 2)(R_i + R_j) e_ij and the spokes energy
Σ_j w_ij ‖e'_ij − R_i e_ij‖².

The rotation is polar.py's method, written for one matrix: cyclic Jacobi on S^T S for its
eigenvectors v_1, v_2 (the largest two), u_k ∝ S v_k made orthonormal, v_3 = v_1 × v_2,
u_3 = u_1 × u_2, R = Σ_k v_k u_k^T, a proper rotation (the reflection fix). The vectorized
numpy form (`ArapSolver.local_step_numpy`) is the reference the tests hold this to.

Why compiled: the numpy form gathers every edge's two rotations and streams a dozen (E,) and
(V,) arrays per entry, 8-9 ms per iteration on 10k vertices; here each one-ring is read once,
its 3x3 work stays in registers, and Jacobi stops per matrix, not when the slowest matrix of
the stack has converged (benchmarks/deform.py). Matrices of rank below 2 are flagged for
`polar.rotations_svd`, as in polar.py.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .polar import rotations_svd

SWEEPS, TOL = 8, 1e-10  # as polar.py's _jacobi_eigenvectors, applied per matrix


@njit(cache=True)
def _cross(x0, x1, x2, y0, y1, y2):
    return x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0


@njit(cache=True)
def _rotation(s, out, a, v, tol):
    """R = V U^T of the 3x3 `s` written into `out` (a, v: 3x3 scratch); False where S has rank
    below 2 (`out` then untouched). Sweeps stop when this matrix's off-diagonal is below `tol`
    times its trace: no stack-wide floor as in polar.py, where one rounding-level matrix would
    keep the whole stack sweeping; here it only costs its own (at most SWEEPS) sweeps."""
    for i in range(3):
        for j in range(3):
            a[i, j] = s[0, i] * s[0, j] + s[1, i] * s[1, j] + s[2, i] * s[2, j]
            v[i, j] = 1.0 if i == j else 0.0
    scale = abs(a[0, 0]) + abs(a[1, 1]) + abs(a[2, 2])
    for _ in range(SWEEPS):
        if not abs(a[0, 1]) + abs(a[0, 2]) + abs(a[1, 2]) > tol * scale:
            break
        for pq in range(3):  # the planes (0, 1), (0, 2), (1, 2), as polar.py's _PAIRS
            p = 0 if pq < 2 else 1
            q = 1 if pq == 0 else 2
            r = 3 - p - q
            apq = a[p, q]
            # tan θ without dividing by a_pq (polar.py says why)
            d = a[q, q] - a[p, p]
            two = apq + apq
            t = (-two if d < 0 else two) / (abs(d) + math.sqrt(d * d + two * two) + 1e-300)
            c = 1.0 / math.sqrt(1.0 + t * t)
            sn = t * c
            a[p, p] -= t * apq
            a[q, q] += t * apq
            a[p, q] = a[q, p] = 0.0
            arp, arq = a[r, p], a[r, q]
            a[r, p] = a[p, r] = c * arp - sn * arq
            a[r, q] = a[q, r] = sn * arp + c * arq
            for i in range(3):
                vp, vq = v[i, p], v[i, q]
                v[i, p] = c * vp - sn * vq
                v[i, q] = sn * vp + c * vq
    # the largest and the middle eigenvalue's columns, ties broken as np.argmax / np.argmin do
    big = 0
    small = 0
    for k in (1, 2):
        if a[k, k] > a[big, big]:
            big = k
        if a[k, k] < a[small, small]:
            small = k
    mid = 3 - big - small if big != small else (big + 1) % 3
    size = math.sqrt(max(a[big, big], 0.0)) + 1e-300
    v10, v11, v12 = v[0, big], v[1, big], v[2, big]
    v20, v21, v22 = v[0, mid], v[1, mid], v[2, mid]
    v30, v31, v32 = _cross(v10, v11, v12, v20, v21, v22)  # not the third column: it may mirror V
    u10 = s[0, 0] * v10 + s[0, 1] * v11 + s[0, 2] * v12
    u11 = s[1, 0] * v10 + s[1, 1] * v11 + s[1, 2] * v12
    u12 = s[2, 0] * v10 + s[2, 1] * v11 + s[2, 2] * v12
    n1 = math.sqrt(u10 * u10 + u11 * u11 + u12 * u12)
    if not n1 > 1e-10 * size:
        return False
    u10, u11, u12 = u10 / n1, u11 / n1, u12 / n1
    u20 = s[0, 0] * v20 + s[0, 1] * v21 + s[0, 2] * v22
    u21 = s[1, 0] * v20 + s[1, 1] * v21 + s[1, 2] * v22
    u22 = s[2, 0] * v20 + s[2, 1] * v21 + s[2, 2] * v22
    dot = u10 * u20 + u11 * u21 + u12 * u22
    u20, u21, u22 = u20 - dot * u10, u21 - dot * u11, u22 - dot * u12
    n2 = math.sqrt(u20 * u20 + u21 * u21 + u22 * u22)
    if not n2 > 1e-10 * size:
        return False
    u20, u21, u22 = u20 / n2, u21 / n2, u22 / n2
    u30, u31, u32 = _cross(u10, u11, u12, u20, u21, u22)
    vv = ((v10, v20, v30), (v11, v21, v31), (v12, v22, v32))
    uu = ((u10, u20, u30), (u11, u21, u31), (u12, u22, u32))
    for i in range(3):
        for j in range(3):
            out[i, j] = vv[i][0] * uu[j][0] + vv[i][1] * uu[j][1] + vv[i][2] * uu[j][2]
    return True


@njit(cache=True)
def rotations_of(ptr, nbr, we, positions, rot, ok):
    """R_i of every vertex from its one-ring: half-edges ptr[i]..ptr[i+1] to nbr carrying w e
    (H, 3); rot (V, 3, 3) and ok (V,) are written; returns the covariances (V, 3, 3)."""
    n = len(ptr) - 1
    covs = np.zeros((n, 3, 3))
    for i in range(n):
        cov = covs[i]
        x0, x1, x2 = positions[i, 0], positions[i, 1], positions[i, 2]
        for h in range(ptr[i], ptr[i + 1]):
            j = nbr[h]
            d0, d1, d2 = x0 - positions[j, 0], x1 - positions[j, 1], x2 - positions[j, 2]
            for k in range(3):
                w = we[h, k]
                cov[k, 0] += w * d0
                cov[k, 1] += w * d1
                cov[k, 2] += w * d2
    a = np.empty((3, 3))
    v = np.empty((3, 3))
    for i in range(n):
        ok[i] = _rotation(covs[i], rot[i], a, v, TOL)
    return covs


@njit(cache=True)
def rhs_and_energy(ptr, nbr, w, e, positions, rot, rhs):
    """b_i = Σ_j (w_ij / 2)(R_i + R_j) e_ij into rhs (V, 3); returns Σ_i Σ_j w_ij ‖e'_ij − R_i e_ij‖²."""
    n = len(ptr) - 1
    energy = 0.0
    for i in range(n):
        b0 = b1 = b2 = 0.0
        x0, x1, x2 = positions[i, 0], positions[i, 1], positions[i, 2]
        for h in range(ptr[i], ptr[i + 1]):
            j = nbr[h]
            e0, e1, e2 = e[h, 0], e[h, 1], e[h, 2]
            ri0 = rot[i, 0, 0] * e0 + rot[i, 0, 1] * e1 + rot[i, 0, 2] * e2
            ri1 = rot[i, 1, 0] * e0 + rot[i, 1, 1] * e1 + rot[i, 1, 2] * e2
            ri2 = rot[i, 2, 0] * e0 + rot[i, 2, 1] * e1 + rot[i, 2, 2] * e2
            rj0 = rot[j, 0, 0] * e0 + rot[j, 0, 1] * e1 + rot[j, 0, 2] * e2
            rj1 = rot[j, 1, 0] * e0 + rot[j, 1, 1] * e1 + rot[j, 1, 2] * e2
            rj2 = rot[j, 2, 0] * e0 + rot[j, 2, 1] * e1 + rot[j, 2, 2] * e2
            half = 0.5 * w[h]
            b0 += half * (ri0 + rj0)
            b1 += half * (ri1 + rj1)
            b2 += half * (ri2 + rj2)
            d0 = x0 - positions[j, 0] - ri0
            d1 = x1 - positions[j, 1] - ri1
            d2 = x2 - positions[j, 2] - ri2
            energy += w[h] * (d0 * d0 + d1 * d1 + d2 * d2)
        rhs[i, 0] = b0
        rhs[i, 1] = b1
        rhs[i, 2] = b2
    return energy


class OneRings:
    """The half-edges of a mesh grouped by their first vertex (CSR): for edge (a, b) of weight w
    and rest vector e = p_a − p_b, the half-edge a→b carries (w, e) and b→a (w, −e)."""

    def __init__(self, rest: np.ndarray, a: np.ndarray, b: np.ndarray, w: np.ndarray):
        n = len(rest)
        src = np.concatenate([a, b])
        order = np.argsort(src, kind="stable")
        self.nbr = np.concatenate([b, a])[order].astype(np.int64)
        src = src[order]
        self.ptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(src, minlength=n), out=self.ptr[1:])
        self.w = np.concatenate([w, w])[order]
        self.e = np.ascontiguousarray(rest[src] - rest[self.nbr])
        self.we = self.w[:, None] * self.e


@njit(cache=True)
def _rotations_stack(cov, rot, ok):
    a = np.empty((3, 3))
    v = np.empty((3, 3))
    for i in range(len(cov)):
        ok[i] = _rotation(cov[i], rot[i], a, v, TOL)


def rotations_compiled(cov: np.ndarray) -> np.ndarray:
    """(V, 3, 3) rotations of a stack of covariances by the compiled kernel the local step uses,
    rank-deficient ones by the SVD: `polar.rotations`, one matrix at a time."""
    cov = np.ascontiguousarray(cov, dtype=np.float64)
    rot = np.empty_like(cov)
    ok = np.empty(len(cov), dtype=np.bool_)
    _rotations_stack(cov, rot, ok)
    if not ok.all():
        rot[~ok] = rotations_svd(cov[~ok])
    return rot
