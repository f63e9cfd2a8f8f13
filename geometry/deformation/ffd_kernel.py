"""The FFD tensor sum X' = Σ_i Σ_j Σ_k B_i(s) B_j(t) B_k(u) P_ijk (Sederberg & Parry 1986, eq. 2)
compiled, for chunks of CHUNK points at a time.

For each chunk the local coordinates and the three Bernstein bases (C(d, i) t^i (1 − t)^(d−i), one
row per i over the chunk) are computed into small scratch rows, then the sum runs over the lattice
(i, j, k) outside and the chunk's points inside: each innermost loop is a contiguous row of
CHUNK multiply-adds with two control points' coordinates as constants (two per pass: the sums
are loaded and stored half as often, 10-20 % faster than one), which the compiler turns into
SIMD, and every row stays in the L1 cache. The numpy form (`ffd.ffd_numpy`) streams its
(25, N) products through memory and calls BLAS per 512 points; this is 1.5-2x faster at 100k
points on a 5x5x5 lattice (benchmarks/deform.py). fastmath lets the compiler contract the
multiply-adds: a reassociation of the same sum, within 1e-13 of the numpy form (tested).
"""

from __future__ import annotations

from math import comb

import numpy as np
from numba import njit

CHUNK = 256  # points per pass: 15 basis rows and 3 sums of 256 doubles, about 40 kB with the rest


@njit(cache=True, fastmath=True)
def _basis(t, binom, out, count, tp, sp):
    """out[i, q] = binom[i] t_q^i (1 − t_q)^(d−i), d = len(binom) − 1: powers of t upwards, of
    1 − t downwards, products of numbers in [0, 1] inside the lattice (no cancellation)."""
    d = len(binom) - 1
    for q in range(count):
        tp[q] = 1.0
        sp[q] = 1.0
    for i in range(d + 1):
        for q in range(count):
            out[i, q] = binom[i] * tp[q]
            tp[q] *= t[q]
    for i in range(d, -1, -1):
        for q in range(count):
            out[i, q] *= sp[q]
            sp[q] *= 1.0 - t[q]


@njit(cache=True, fastmath=True)
def _ffd(points, origin, inv_t, control, bin_s, bin_t, bin_u, out):
    n = points.shape[0]
    l1, m1, n1 = control.shape[0], control.shape[1], control.shape[2]
    stu = np.empty((3, CHUNK))
    bs, bt, bu = np.empty((l1, CHUNK)), np.empty((m1, CHUNK)), np.empty((n1, CHUNK))
    w = np.empty(CHUNK)
    acc = np.empty((3, CHUNK))
    tp, sp = np.empty(CHUNK), np.empty(CHUNK)
    for start in range(0, n, CHUNK):  # chunks of points, each through the whole chain
        count = min(CHUNK, n - start)
        for q in range(count):
            x0 = points[start + q, 0] - origin[0]
            x1 = points[start + q, 1] - origin[1]
            x2 = points[start + q, 2] - origin[2]
            for a in range(3):
                stu[a, q] = inv_t[a, 0] * x0 + inv_t[a, 1] * x1 + inv_t[a, 2] * x2
            acc[0, q] = acc[1, q] = acc[2, q] = 0.0
        _basis(stu[0], bin_s, bs, count, tp, sp)
        _basis(stu[1], bin_t, bt, count, tp, sp)
        _basis(stu[2], bin_u, bu, count, tp, sp)
        for i in range(l1):
            for j in range(m1):
                for q in range(count):
                    w[q] = bs[i, q] * bt[j, q]
                k = 0
                while k + 1 < n1:  # two lattice points per pass: half the sums' loads and stores
                    ax, ay, az = control[i, j, k, 0], control[i, j, k, 1], control[i, j, k, 2]
                    bx, by, bz = control[i, j, k + 1, 0], control[i, j, k + 1, 1], control[i, j, k + 1, 2]
                    for q in range(count):  # the SIMD loop
                        wa = w[q] * bu[k, q]
                        wb = w[q] * bu[k + 1, q]
                        acc[0, q] += wa * ax + wb * bx
                        acc[1, q] += wa * ay + wb * by
                        acc[2, q] += wa * az + wb * bz
                    k += 2
                if k < n1:
                    cx, cy, cz = control[i, j, k, 0], control[i, j, k, 1], control[i, j, k, 2]
                    for q in range(count):
                        wq = w[q] * bu[k, q]
                        acc[0, q] += wq * cx
                        acc[1, q] += wq * cy
                        acc[2, q] += wq * cz
        for q in range(count):
            out[start + q, 0] = acc[0, q]
            out[start + q, 1] = acc[1, q]
            out[start + q, 2] = acc[2, q]


def tensor_sum(points: np.ndarray, origin: np.ndarray, axes: np.ndarray, control: np.ndarray) -> np.ndarray:
    """(N, 3) X' of `points` (N, 3) for the lattice X0 + s S + t T + u U (origin, axes as rows)
    with control points (l+1, m+1, n+1, 3); the inputs already validated (ffd.ffd does that)."""
    bins = [np.array([comb(d - 1, i) for i in range(d)], dtype=np.float64) for d in control.shape[:3]]
    out = np.empty((len(points), 3))
    _ffd(np.ascontiguousarray(points, dtype=np.float64), origin, np.ascontiguousarray(np.linalg.inv(axes).T),
         np.ascontiguousarray(control, dtype=np.float64), *bins, out)
    return out
