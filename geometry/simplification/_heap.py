"""The priority queue of the greedy collapse loops: a binary min-heap of vertices on flat
arrays, indexed (each vertex's position is kept, so its key is changed in place), compiled
with numba.

Measured on the 82k-face icosphere to 8,192 faces (QEM, 37k collapses): a lazy heap of edges
with version stamps popped 354k entries, a lazy heap of vertices (keyed by their cheapest
edge) 170k; this indexed heap pops one entry per collapse and moves about 3.7 keys, and the
whole QEM run went from about 250 to 200 ms (Melax's from 380 to 340) on a 2-core Xeon. A
radix heap (the keys are monotone) was no faster than the binary heap in a synthetic run of
the same traffic: its bucket lists are scattered in memory. Keeping the arity and the sift
rules keeps the order of equal keys, so the results are those of the earlier versions; (cost,
vertex) side by side and hole sifts made QEM's whole run about 7 % faster. A sift down requests
the grandchildren's slots (two cache lines) before comparing the children, so the next level's
miss overlaps this one's work: QEM's loop about 4 % faster (interleaved runs, CPU time), the
arrangement unchanged.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._prefetch import prefetch_row

# An indexed min-heap of vertices (one entry each, updated in place): no stale entries to pop.
# H[i] = (cost, vertex) of heap slot i, side by side so that a sift step's two children are one
# cache line, not two (the heap's misses were a good part of the loop's time); hpos[v]: where
# vertex v sits (-1: not queued); hstate[0]: size. The sifts move a hole and write the entry
# once at the end: the same arrangement as swapping at every level, with a third of the writes.


@njit(cache=True, inline="always")
def top(H):
    """(vertex, cost) of the cheapest queued entry."""
    return np.int64(H[0, 1]), H[0, 0]


@njit(cache=True, inline="always")
def _isift(H, hpos, size, i, c, v):
    # place (c, v) at slot i or where it belongs, moving the entries it passes
    while i > 0 and H[(i - 1) >> 1, 0] > c:  # up
        p = (i - 1) >> 1
        H[i, 0], H[i, 1] = H[p, 0], H[p, 1]
        hpos[np.int64(H[i, 1])] = i
        i = p
    while True:  # down
        child = 2 * i + 1
        if child >= size:
            break
        prefetch_row(H, 2 * child + 1)  # the grandchildren: the next level's slots
        if child + 1 < size and H[child + 1, 0] < H[child, 0]:
            child += 1
        if H[child, 0] >= c:
            break
        H[i, 0], H[i, 1] = H[child, 0], H[child, 1]
        hpos[np.int64(H[i, 1])] = i
        i = child
    H[i, 0], H[i, 1] = c, v
    hpos[v] = i


@njit(cache=True, inline="always")
def iheap_set(H, hpos, hstate, v, c):
    """Queue vertex v with cost c, or move it there if queued."""
    i = hpos[v]
    if i < 0:
        i = hstate[0]
        hstate[0] += 1
    _isift(H, hpos, hstate[0], i, c, v)


@njit(cache=True, inline="always")
def iheap_remove(H, hpos, hstate, v):
    """Take vertex v out of the queue (nothing when it is not queued)."""
    i = hpos[v]
    if i < 0:
        return
    last = hstate[0] - 1
    hstate[0] = last
    hpos[v] = -1
    if i != last:
        _isift(H, hpos, last, i, H[last, 0], np.int64(H[last, 1]))
