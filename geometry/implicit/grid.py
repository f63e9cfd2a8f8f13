"""The sampling grid of a tree: a box around it with cubic cells, and f at every grid point
(shared by polygonize and the slices)."""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from .bounding import bounds as node_bounds
from .evaluate import evaluate
from .sdf import Node


def grid_points(lo, hi, resolution: int):
    """A grid of cubic cells over [lo, hi] with `resolution` samples along its longest side.

    Returns (origin, spacing, shape); the grid is centred on the box.
    """
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    h = float((hi - lo).max()) / (resolution - 1)
    shape = tuple(int(s) for s in np.maximum(np.ceil((hi - lo) / h - 1e-9).astype(int) + 1, 2))
    origin = (lo + hi) / 2 - h * (np.array(shape) - 1) / 2
    return origin, h, shape


def sample_grid(node: Node, origin, spacing: float, shape) -> np.ndarray:
    """f at origin + spacing · (i, j, k) for every grid index, as an array of `shape`."""
    axes = [origin[i] + spacing * np.arange(shape[i]) for i in range(3)]
    # coordinates stored axis by axis, handed over as the (N, 3) transpose: each column is then
    # contiguous, which the column-wise kernels run through about twice as fast
    p = np.empty((3,) + tuple(shape))
    p[0] = axes[0][:, None, None]
    p[1] = axes[1][None, :, None]
    p[2] = axes[2][None, None, :]
    return evaluate(node, p.reshape(3, -1).T).reshape(shape)


def padded_bounds(node: Node, bounds=None, pad: float = 0.05):
    """`bounds` as given, or the node's own box grown by `pad` of its size on each side."""
    if bounds is None:
        lo, hi = node_bounds(node)
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
            raise GeometryError("this tree is unbounded (a plane outside an intersection): pass bounds=(lo, hi)")
        if (hi <= lo).any():
            raise GeometryError("this tree is empty: its inside has no extent")
        size = float((hi - lo).max())
        return lo - pad * size, hi + pad * size
    try:
        lo, hi = (np.asarray(b, dtype=np.float64).reshape(3) for b in bounds)
    except (TypeError, ValueError):
        raise GeometryError(f"bounds must be (lo, hi), two points of 3 numbers, got {bounds!r}") from None
    if not (np.isfinite(lo).all() and np.isfinite(hi).all() and (hi > lo).all()):
        raise GeometryError(f"bounds must be finite with hi > lo on every axis, got {bounds!r}")
    return lo, hi
