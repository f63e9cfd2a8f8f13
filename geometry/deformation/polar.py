"""The rotation of each 3x3 covariance in a stack, R = V U^T from S = U Σ V^T with the reflection
fix of Sorkine & Alexa 2007 (sec. 3): what `numpy.linalg.svd` gives, at a fraction of its cost.

numpy's batched SVD runs LAPACK once per 3x3 matrix, about 8 µs each: 80 ms for the 10k local
rotations of one ARAP iteration. Here the eigenvectors V of the symmetric S^T S come from
cyclic Jacobi rotations (Golub & Van Loan, sec. 8.5; the 3x3 form McAdams et al. 2011 vectorize),
run on all matrices at once on the six unique entries, so each step is a few elementwise array
operations. Then u_1 ∝ S v_1, u_2 ∝ S v_2 (made orthogonal to u_1) and u_3 = u_1 × u_2,
v_3 = v_1 × v_2: both frames are right-handed, so R = V U^T is a rotation and equals the SVD's
V diag(1, 1, det(U V^T)) U^T, the reflection fix, also where S has rank 2 (a flat one-ring,
σ_3 = 0). Matrices of rank below 2, where u_2 is undefined, go to `numpy.linalg.svd`.
"""

from __future__ import annotations

import numpy as np

_PAIRS = ((0, 1, 2), (0, 2, 1), (1, 2, 0))  # the plane (p, q) of each Jacobi rotation, and the third axis r


def rotations_svd(cov: np.ndarray) -> np.ndarray:
    """(V, 3, 3) R_i = V U^T by `numpy.linalg.svd`, U's column of the smallest singular value
    negated where det(V U^T) < 0 (the reference `rotations` is checked against)."""
    u, _, vt = np.linalg.svd(cov)
    r = np.matmul(vt.transpose(0, 2, 1), u.transpose(0, 2, 1))
    bad = np.linalg.det(r) < 0
    if bad.any():
        u = u[bad].copy()
        u[:, :, -1] *= -1
        r[bad] = np.matmul(vt[bad].transpose(0, 2, 1), u.transpose(0, 2, 1))
    return r


def _jacobi_eigenvectors(a: dict, sweeps: int = 8, tol: float = 1e-10) -> tuple[np.ndarray, list]:
    """Eigenvalues (3, V) and eigenvectors v[k][i] (component i of column k, each (V,)) of the
    symmetric matrices given by their entries a[(i, j)], i <= j, each (V,) (overwritten). A
    rotation in plane (p, q) zeroes a_pq (Numerical Recipes' tan form, stable for small
    angles); sweeps stop once every off-diagonal entry is below `tol` times the trace, 3 for
    ARAP's covariances (the convergence is quadratic: the next sweep would reach rounding level).
    An eigenvector then errs by about tol / (relative gap) and R = Σ v_k u_k^T less, since a
    small gap only mixes v_1 and v_2 within their plane, which u_1, u_2 follow.
    Every array is one entry over all matrices: contiguous rows."""
    n = len(a[(0, 0)])
    one, zero = np.ones(n), np.zeros(n)
    v = [[one if i == k else zero for i in range(3)] for k in range(3)]
    scale = np.abs(a[(0, 0)]) + np.abs(a[(1, 1)]) + np.abs(a[(2, 2)])
    # a floor from the largest matrix: one of rounding-level size (a vertex whose weights all but
    # cancel) must not keep every other matrix sweeping
    scale = np.maximum(scale, 1e-15 * (scale.max() if n else 0.0))
    for _ in range(sweeps):
        off = np.abs(a[(0, 1)]) + np.abs(a[(0, 2)]) + np.abs(a[(1, 2)])
        if not np.any(off > tol * scale):
            break
        for p, q, r in _PAIRS:
            apq = a[(p, q)]
            # t = tan θ = sign(τ) / (|τ| + √(1 + τ²)), τ = (a_qq − a_pp) / 2a_pq, written without
            # the division by a_pq: 2a_pq sign(d) / (|d| + √(d² + 4a_pq²)), d = a_qq − a_pp, which
            # is 0 where a_pq is, and the tiny term keeps 0/0 (a_pq = d = 0) at 0
            d = a[(q, q)] - a[(p, p)]
            two = apq + apq
            t = np.where(d < 0, -two, two)
            t /= np.abs(d) + np.hypot(d, two) + 1e-300
            c = 1.0 / np.sqrt(1.0 + t * t)
            s = t * c
            rp, rq = (r, p) if r < p else (p, r), (r, q) if r < q else (q, r)
            arp, arq = a[rp], a[rq]
            a[(p, p)] = a[(p, p)] - t * apq
            a[(q, q)] = a[(q, q)] + t * apq
            a[(p, q)] = zero
            a[rp], a[rq] = c * arp - s * arq, s * arp + c * arq
            vp, vq = v[p], v[q]
            v[p] = [c * x - s * y for x, y in zip(vp, vq)]
            v[q] = [s * x + c * y for x, y in zip(vp, vq)]
    return np.stack([a[(0, 0)], a[(1, 1)], a[(2, 2)]]), v


def rotations(cov: np.ndarray) -> np.ndarray:
    """(V, 3, 3) R_i = V U^T of each covariance S_i = U Σ V^T, a proper rotation (the reflection
    fix), equal to `rotations_svd` up to rounding."""
    cov = np.asarray(cov, dtype=float)
    return rotations_soa(np.ascontiguousarray(cov.transpose(1, 2, 0))).transpose(2, 0, 1)


def rotations_soa(m: np.ndarray) -> np.ndarray:
    """`rotations` with entry-major layout in and out: m[i, j] is entry ij of every matrix, (3, 3, V)."""
    # S^T S, six unique entries: (S^T S)_ij = Σ_k S_ki S_kj
    a = {(i, j): m[0, i] * m[0, j] + m[1, i] * m[1, j] + m[2, i] * m[2, j] for i in range(3) for j in range(i, 3)}
    lam, vec = _jacobi_eigenvectors(a)
    # the largest two eigenvalues' vectors, picked per matrix with selects, not a gather
    big = np.argmax(lam, axis=0)
    small = np.argmin(lam, axis=0)
    mid = 3 - big - small
    mid[big == small] = (big[big == small] + 1) % 3  # all three equal (S = 0 or a multiple of a rotation)

    def pick(k):
        return np.stack([np.where(k == 0, vec[0][i], np.where(k == 1, vec[1][i], vec[2][i])) for i in range(3)])

    v1, v2 = pick(big), pick(mid)
    v3 = _cross(v1, v2)  # not the remaining column: an odd permutation would mirror V

    def apply(x):  # S x for every matrix
        return np.stack([m[i, 0] * x[0] + m[i, 1] * x[1] + m[i, 2] * x[2] for i in range(3)])

    s1, s2 = apply(v1), apply(v2)
    n1 = np.sqrt((s1 * s1).sum(axis=0))
    size = np.sqrt(lam.max(axis=0).clip(0)) + 1e-300
    ok = n1 > 1e-10 * size
    u1 = s1 / np.where(ok, n1, 1.0)
    s2 -= (u1 * s2).sum(axis=0) * u1
    n2 = np.sqrt((s2 * s2).sum(axis=0))
    ok &= n2 > 1e-10 * size
    u2 = s2 / np.where(ok, n2, 1.0)
    u3 = _cross(u1, u2)
    r = np.empty((3, 3, m.shape[2]))
    for i in range(3):
        for j in range(3):
            r[i, j] = v1[i] * u1[j] + v2[i] * u2[j] + v3[i] * u3[j]
    if not ok.all():  # rank 0 or 1: the rotation is not unique; take the SVD's choice
        bad = np.flatnonzero(~ok)
        cov = m[:, :, bad].transpose(2, 0, 1)
        r[:, :, bad] = rotations_svd(cov).transpose(1, 2, 0)
    return r


def _cross(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x × y for entry-major (3, V) vectors (np.cross would move the axis to the end and back)."""
    return np.stack([x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]])
