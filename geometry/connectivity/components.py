"""Connected components of a graph given as edge arrays, by vectorized union-find."""

from __future__ import annotations

import numpy as np


def connected_components(n: int, a, b) -> tuple[int, np.ndarray]:
    """Components of the graph on nodes 0..n-1 with edges (a[i], b[i]): (count, labels 0..count-1).

    Vectorized union-find in the style of Shiloach & Vishkin (1982): each round hooks
    every root onto the smallest root it touches, then pointer jumping flattens the
    trees; the number of roots per component at least halves per round, so the loop
    runs O(log n) times, each pass over all edges at once. Labels are numbered in the
    order of each component's smallest node.
    """
    labels = root_labels(n, a, b)
    if n == 0:
        return 0, labels
    uniq, comp = np.unique(labels, return_inverse=True)
    return len(uniq), comp.reshape(-1)


def root_labels(n: int, a, b) -> np.ndarray:
    """(n,) for every node the smallest node of its component (the union-find roots).

    Works in int32 when the nodes fit (half the memory: this runs inside the subdivision
    schemes' checks, whose peak memory is measured) and returns int64."""
    dt = index_dtype(n)
    labels = np.arange(n, dtype=dt)
    a = np.asarray(a).ravel().astype(dt, copy=False)
    b = np.asarray(b).ravel().astype(dt, copy=False)
    while a.size:
        la, lb = labels[a], labels[b]
        live = la != lb
        if not live.any():
            break
        # an edge inside one tree stays inside it, so it can be dropped for good
        a, b, la, lb = a[live], b[live], la[live], lb[live]
        np.minimum.at(labels, np.maximum(la, lb), np.minimum(la, lb))
        while True:
            jumped = labels[labels]
            if np.array_equal(jumped, labels):
                break
            labels = jumped
    return labels.astype(np.int64, copy=False)


def index_dtype(n: int):
    """The smaller integer type that holds indices 0..n-1."""
    return np.int32 if n < 2**31 - 1 else np.int64
