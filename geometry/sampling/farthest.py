"""Exact greedy farthest-point sampling (Euclidean) by the incremental distance-array method: each
step takes the argmax of the squared distance to the nearest chosen point, then lowers that array
by the new point. Three engines choose the same indices (ties: the lowest index, as np.argmax):
numpy (O(nk), vectorized per step), numba (the same O(nk) loop compiled) and "tree", the default:
the same updates, skipping the k-d tree nodes whose box is farther from the new point than their
largest distance (no point there can change), with each node's largest distance kept so that the
argmax is the root's (the pruning of QuickFPS, Han et al. 2023). The loops are inherently
sequential (each step needs the last), so they are compiled with numba (cache=True).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..errors import GeometryError
from ..validate import choice, integer

FPS_ENGINES = ("tree", "numba", "numpy")
_LEAF = 64  # points per k-d tree leaf (farthest, engine "tree"; 16, 32, 64 measured: 64 fastest)


def farthest_point_indices(points, k: int, start: int = 0, engine: str = "tree") -> np.ndarray:
    """(k,) indices of points (n, 3) chosen by exact greedy farthest-point sampling from `start`."""
    p = np.ascontiguousarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise GeometryError(f"farthest-point sampling needs points of shape (n, 3), n >= 1; got {p.shape}")
    k = integer(k, "sample count", lo=1, hi=len(p))
    start = integer(start, "start index", lo=0, hi=len(p) - 1)
    engine = choice(engine, "engine", FPS_ENGINES)
    if engine == "numpy":
        return _fps_numpy(p, k, start)
    if engine == "numba":
        return _fps_loop(p, k, start)
    q, lo, hi, child, first, last, perm = _kdtree(p, _LEAF)
    return _fps_tree(q, perm, k, int(np.flatnonzero(perm == start)[0]), lo, hi, child, first, last)


def _fps_numpy(p: np.ndarray, k: int, start: int) -> np.ndarray:
    x, y, z = (np.ascontiguousarray(p[:, j]) for j in range(3))
    out = np.empty(k, dtype=np.int64)
    d = np.full(len(p), np.inf)
    nd = np.empty(len(p))
    t = np.empty(len(p))
    i = start
    for step in range(k):
        out[step] = i
        np.subtract(x, x[i], out=nd)
        nd *= nd
        np.subtract(y, y[i], out=t)
        t *= t
        nd += t
        np.subtract(z, z[i], out=t)
        t *= t
        nd += t
        np.minimum(d, nd, out=d)
        i = int(np.argmax(d))
    return out


@njit(cache=True)
def _fps_loop(p, k, start):
    n = len(p)
    out = np.empty(k, dtype=np.int64)
    d = np.full(n, np.inf)
    i = start
    for step in range(k):
        out[step] = i
        qx, qy, qz = p[i, 0], p[i, 1], p[i, 2]
        best, arg = -1.0, 0
        for j in range(n):
            dx, dy, dz = p[j, 0] - qx, p[j, 1] - qy, p[j, 2] - qz
            v = dx * dx + dy * dy + dz * dz
            if v < d[j]:
                d[j] = v
            if d[j] > best:
                best, arg = d[j], j
        i = arg
    return out


@njit(cache=True)
def _kdtree(points, leaf):
    """A k-d tree by midpoint splits of each node's widest side: node boxes (lo, hi), children
    (-1 for a leaf), each node's points as the range first..last of q = points[perm] (rows are
    swapped in q itself as nodes split, so the loops read memory in order)."""
    n = len(points)
    q = points.copy()
    cap = 2 * (n // max(leaf // 2, 1)) + 8
    lo, hi = np.empty((cap, 3)), np.empty((cap, 3))
    child = np.full((cap, 2), -1, dtype=np.int64)
    first, last = np.empty(cap, dtype=np.int64), np.empty(cap, dtype=np.int64)
    perm = np.arange(n)
    first[0], last[0] = 0, n
    for c in range(3):
        lo[0, c], hi[0, c] = np.inf, -np.inf
    for j in range(n):
        for c in range(3):
            lo[0, c] = min(lo[0, c], q[j, c])
            hi[0, c] = max(hi[0, c], q[j, c])
    count, stack, top = 1, np.empty(cap, dtype=np.int64), 1
    stack[0] = 0
    while top:
        top -= 1
        node = stack[top]
        a, b = first[node], last[node]
        if b - a <= leaf or count + 2 > cap:
            continue
        axis = 0
        for c in range(1, 3):
            if hi[node, c] - lo[node, c] > hi[node, axis] - lo[node, axis]:
                axis = c
        mid = 0.5 * (lo[node, axis] + hi[node, axis])
        left, right = count, count + 1
        for c in range(3):
            lo[left, c], hi[left, c], lo[right, c], hi[right, c] = np.inf, -np.inf, np.inf, -np.inf
        i, j = a, b - 1
        while i <= j:  # partition rows a..b-1 about mid; a row's side's box grows as it gets its side
            if q[i, axis] < mid:
                for c in range(3):
                    lo[left, c] = min(lo[left, c], q[i, c])
                    hi[left, c] = max(hi[left, c], q[i, c])
                i += 1
            else:
                for c in range(3):
                    q[i, c], q[j, c] = q[j, c], q[i, c]
                    lo[right, c] = min(lo[right, c], q[j, c])
                    hi[right, c] = max(hi[right, c], q[j, c])
                perm[i], perm[j] = perm[j], perm[i]
                j -= 1
        if i == a or i == b:  # all on one side (equal points): a leaf
            continue
        first[left], last[left], first[right], last[right] = a, i, i, b
        child[node, 0], child[node, 1] = left, right
        stack[top], stack[top + 1] = left, right
        top += 2
        count += 2
    return q, lo[:count], hi[:count], child[:count], first[:count], last[:count], perm


@njit(cache=True)
def _better(v, a, w, b):
    # larger distance first; ties to the lower original index (np.argmax's first maximum)
    return v > w or (v == w and a < b)


@njit(cache=True)
def _fps_tree(q, perm, k, start, lo, hi, child, first, last):
    """FPS on q = points[perm]; node_max/node_arg keep each node's largest distance and where."""
    n, m = len(q), len(lo)
    d = np.full(n, np.inf)
    node_max = np.full(m, np.inf)
    node_arg = np.empty(m, dtype=np.int64)  # a position in q
    out = np.empty(k, dtype=np.int64)
    stack = np.empty(m, dtype=np.int64)
    visited = np.empty(m, dtype=np.int64)
    i = start
    for step in range(k):
        out[step] = perm[i]
        qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
        top, nv = 1, 0
        stack[0] = 0
        while top:
            top -= 1
            node = stack[top]
            # the squared distance from the new point to the node's box, lowered a little so
            # rounding never prunes a node that holds a point the update changes
            gx = max(lo[node, 0] - qx, 0.0, qx - hi[node, 0])
            gy = max(lo[node, 1] - qy, 0.0, qy - hi[node, 1])
            gz = max(lo[node, 2] - qz, 0.0, qz - hi[node, 2])
            if (gx * gx + gy * gy + gz * gz) * (1.0 - 1e-9) >= node_max[node]:
                continue
            visited[nv] = node
            nv += 1
            if child[node, 0] >= 0:
                stack[top] = child[node, 0]
                stack[top + 1] = child[node, 1]
                top += 2
                continue
            best, arg = -1.0, first[node]
            for j in range(first[node], last[node]):  # one pass: update, then the leaf's argmax
                dx, dy, dz = q[j, 0] - qx, q[j, 1] - qy, q[j, 2] - qz
                v = min(d[j], dx * dx + dy * dy + dz * dz)
                d[j] = v
                if v > best or (v == best and perm[j] < perm[arg]):  # ties: the lowest index
                    best, arg = v, j
            node_max[node], node_arg[node] = best, arg
        for t in range(nv - 1, -1, -1):  # children before parents: reverse of the visiting order
            node = visited[t]
            if child[node, 0] >= 0:
                a, b = child[node, 0], child[node, 1]
                if _better(node_max[a], perm[node_arg[a]], node_max[b], perm[node_arg[b]]):
                    node_max[node], node_arg[node] = node_max[a], node_arg[a]
                else:
                    node_max[node], node_arg[node] = node_max[b], node_arg[b]
        i = node_arg[0]
    return out
