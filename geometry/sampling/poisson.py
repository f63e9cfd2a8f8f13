"""Poisson-disk samples by weighted sample elimination (Yuksel 2015, "Sample Elimination for
Generating Poisson Disk Sample Sets"): each candidate is weighted by its neighbours within 2 r_max,
w_ij = (1 − d̂_ij / 2r_max)^8 with d̂_ij = max(d_ij, r_min) (weight limiting, γ = 1.5, β = 0.65),
and the heaviest is eliminated and its neighbours' weights lowered until the target count remain.
r_max = √(A / (2√3 N)) is the radius of N disks packed hexagonally on the area A. The weights are
vectorized (cKDTree pairs); the greedy loop over an indexed max-heap is inherently sequential and
compiled with numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..validate import integer


def eliminate(points: np.ndarray, count: int, area: float) -> tuple[np.ndarray, np.ndarray]:
    """(kept indices (count,), their progressive rank) of the candidates `points` on a surface of
    `area` by weighted sample elimination (Yuksel 2015). The rank comes from the paper's progressive
    scheme: the kept set is halved by elimination again and again, each stage with the radius of
    its own target, and the samples a stage eliminates rank after those it keeps."""
    n = len(points)
    count = integer(count, "sample count", lo=1, hi=n)
    kept = np.sort(_elimination_order(points, count, area)[n - count:])
    rank = np.empty(count, dtype=np.int64)
    alive = np.arange(count)  # positions in kept
    while len(alive) > 1:
        m, t = len(alive), len(alive) // 2
        order = _elimination_order(points[kept[alive]], t, area)
        rank[alive[order[: m - t]]] = np.arange(m - 1, t - 1, -1)  # eliminated last: ranked first
        alive = alive[order[m - t:]]
    rank[alive] = 0
    return kept, rank


def _elimination_order(points: np.ndarray, target: int, area: float, alpha: float = 8.0, beta: float = 0.65,
                       gamma: float = 1.5) -> np.ndarray:
    """The order in which elimination towards `target` samples removes all of `points` (the last
    `target` are the kept); weights w_ij = (1 − d̂_ij / 2r_max)^α within 2 r_max, the paper's defaults."""
    from scipy.sparse import coo_matrix
    from scipy.spatial import cKDTree

    n = len(points)
    r_max = float(np.sqrt(area / (2 * np.sqrt(3) * target)))
    r_min = r_max * (1 - (target / n) ** gamma) * beta
    pairs = cKDTree(points).query_pairs(2 * r_max, output_type="ndarray")
    dist = np.linalg.norm(points[pairs[:, 0]] - points[pairs[:, 1]], axis=1)
    w = (1 - np.maximum(dist, r_min) / (2 * r_max)) ** alpha
    rows = np.concatenate([pairs[:, 0], pairs[:, 1]])
    cols = np.concatenate([pairs[:, 1], pairs[:, 0]])
    csr = coo_matrix((np.concatenate([w, w]), (rows, cols)), shape=(n, n)).tocsr()
    csr.sort_indices()
    return _eliminate(csr.indptr.astype(np.int64), csr.indices.astype(np.int64), csr.data, n)


@njit(cache=True)
def _eliminate(indptr, indices, data, n):
    """Greedy elimination of all n samples, the heaviest first, with an indexed binary max-heap
    (ties: the lower index first); returns the order of elimination."""
    weight = np.zeros(n)
    for i in range(n):
        for j in range(indptr[i], indptr[i + 1]):
            weight[i] += data[j]
    heap = np.arange(n)  # heap of sample ids
    where = np.arange(n)  # position of each id in heap
    alive = np.ones(n, dtype=np.bool_)
    size = n
    for s in range(n // 2 - 1, -1, -1):
        _sift_down(heap, where, weight, s, size)
    out = np.empty(n, dtype=np.int64)
    for step in range(n):
        i = heap[0]
        out[step] = i
        alive[i] = False
        size -= 1
        heap[0] = heap[size]
        where[heap[0]] = 0
        _sift_down(heap, where, weight, 0, size)
        for j in range(indptr[i], indptr[i + 1]):
            nb = indices[j]
            if alive[nb]:
                weight[nb] -= data[j]
                _sift_down(heap, where, weight, where[nb], size)  # weights only fall
    return out


@njit(cache=True)
def _above(weight, a, b):
    return weight[a] > weight[b] or (weight[a] == weight[b] and a < b)


@njit(cache=True)
def _sift_down(heap, where, weight, pos, size):
    while True:
        left = 2 * pos + 1
        if left >= size:
            return
        top = left
        if left + 1 < size and _above(weight, heap[left + 1], heap[left]):
            top = left + 1
        if not _above(weight, heap[top], heap[pos]):
            return
        a, b = heap[pos], heap[top]
        heap[pos], heap[top] = b, a
        where[b], where[a] = pos, top
        pos = top
