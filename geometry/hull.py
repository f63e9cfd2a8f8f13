"""Convex hull of points in the plane: Andrew's monotone chain (Andrew 1979), O(n log n).

The sort is numpy's; the two chain passes are an inherent sequential scan over the sorted points
(each point pops the ones it makes non-convex), kept tight here and run on control polygons of at
most a few dozen points.
"""

from __future__ import annotations

import numpy as np

from .errors import GeometryError


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_hull_2d(points) -> np.ndarray:
    """Indices of the hull's vertices, counter-clockwise, without collinear points."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2:
        raise GeometryError(f"points must have shape (n, 2), got {p.shape}")
    if not np.isfinite(p).all():
        raise GeometryError("points must be finite")
    order = np.lexsort((p[:, 1], p[:, 0]))
    order = order[np.r_[True, np.any(np.diff(p[order], axis=0) != 0, axis=1)]]  # drop duplicates
    if len(order) <= 2:
        return order

    def chain(indices):
        out: list[int] = []
        for i in indices:
            while len(out) >= 2 and _cross(p[out[-2]], p[out[-1]], p[i]) <= 0:
                out.pop()
            out.append(int(i))
        return out

    lower, upper = chain(order), chain(order[::-1])
    return np.array(lower[:-1] + upper[:-1], dtype=np.int64)
