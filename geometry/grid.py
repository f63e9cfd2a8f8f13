"""Connectivity of a row-major grid of vertices: its triangles and its triangle strips.

Vertex (i, j), column i = 0..nx and row j = 0..ny, has index j (nx + 1) + i. Cell (i, j) with
corners a = (i, j), b = (i + 1, j), c = (i + 1, j + 1), d = (i, j + 1) is split along its a-c
diagonal into (a, b, c) and (a, c, d): counter-clockwise seen from +z when i runs along +x and
j along +y, or about ∂u × ∂v when i steps u and j steps v. The flat grid, the Bézier patch
tessellation and the terrain heightfield all use this layout.
"""

from __future__ import annotations

import numpy as np

from .validate import integer


def grid_triangles(nx: int, ny: int, *, paired: bool = True) -> np.ndarray:
    """(2 nx ny, 3) int64 CCW triangles of the nx x ny cells, cells in row-major order k = j nx + i.

    paired: cell k's triangles are 2k (a, b, c) and 2k + 1 (a, c, d). Otherwise all the
    (a, b, c) come first, then all the (a, c, d) (the order `primitives.grid` has always had).
    """
    nx, ny = integer(nx, "nx", 1), integer(ny, "ny", 1)
    a = (np.arange(ny, dtype=np.int64)[:, None] * (nx + 1) + np.arange(nx, dtype=np.int64)).ravel()
    b, c, d = a + 1, a + nx + 2, a + nx + 1
    halves = [np.stack([a, b, c], axis=1), np.stack([a, c, d], axis=1)]
    return np.stack(halves, axis=1 if paired else 0).reshape(-1, 3)


def grid_strips(nx: int, ny: int) -> np.ndarray:
    """(ny, 2 (nx + 1)) int64: row j of cells as one GL_TRIANGLE_STRIP d_0, a_0, d_1, a_1, ...

    (row j + 1 and row j alternating). Expanded as OpenGL 4.6 section 10.1.5 says, a strip
    gives the same triangles as `grid_triangles`, with the same winding.
    """
    nx, ny = integer(nx, "nx", 1), integer(ny, "ny", 1)
    v = np.arange((ny + 1) * (nx + 1), dtype=np.int64).reshape(ny + 1, nx + 1)
    return np.stack([v[1:], v[:-1]], axis=-1).reshape(ny, 2 * (nx + 1))
