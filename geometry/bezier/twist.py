"""Twist vectors of tensor-product Bézier patches and their parallelogram picture (the bicubic
patch slides; Farin, "Curves and Surfaces for CAGD", tensor-product patches).

The twist at a corner is the mixed partial ∂²S/∂u∂v there. From the control points, at the
corner b00 of an (m + 1, n + 1) grid (row index i with v and degree m, column j with u and
degree n, as patches.py),

    ∂²S/∂u∂v (0, 0) = m·n (b11 − b01 − b10 + b00)                    (9 (...) for a bicubic)

and at the other corners the same forward difference of the corner cell of the net
(patches.corner_twists):  m·n (b[1,n] − b[1,n−1] − b[0,n] + b[0,n−1]) at (u, v) = (1, 0),
m·n (b[m,1] − b[m,0] − b[m−1,1] + b[m−1,0]) at (0, 1), m·n (b[m,n] − b[m,n−1] − b[m−1,n] +
b[m−1,n−1]) at (1, 1).

Geometrically: name the corner cell from its corner, b00 the corner point, b10 and b01 its
neighbours along the two boundary curves, b11 the inner point. Without twist b11 would sit on
the parallelogram point P11 = b00 + (b10 − b00) + (b01 − b00); its deviation is

    b11 − P11 = s · twist / (m·n),   s = +1 at (0, 0) and (1, 1), −1 at (1, 0) and (0, 1)

(s is the sign of the corner's inward parameter directions: one of u, v runs backwards from
the corners on the anti-diagonal). Only b11 changes the twist at its corner: the other three
corners do not see it (for m, n >= 2).

Corners are listed in one order everywhere here: (row 0, col 0), (row 0, col n), (row m,
col 0), (row m, col n), i.e. (u, v) = (0, 0), (1, 0), (0, 1), (1, 1): corner_twists(c)
reshaped to (4, d). A batch of patches (..., m + 1, n + 1, d) gives (..., 4, ...) results.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import all_finite, float_array

CORNER_UV = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))
"""(u, v) of the four corners, in the order of every (4, ...) result here."""
CORNER_SIGNS = np.array([1.0, -1.0, -1.0, 1.0])
"""s of each corner: b11 − P11 = s · twist / (m·n)."""


def _grids(control) -> np.ndarray:
    c = float_array(control, "control", "an (m + 1, n + 1, d) array or a batch of them")
    if c.ndim < 3 or c.shape[-3] < 2 or c.shape[-2] < 2 or c.shape[-1] < 1:
        raise GeometryError(f"control must have shape (..., m + 1, n + 1, d) with degrees m, n >= 1, got {c.shape}")
    return all_finite(c, "control")


def corner_cells(control) -> np.ndarray:
    """(..., 4, 4, d): each corner's cell of the net named from that corner, [b00, b10, b11, b01]
    (b10 the neighbour along u, i.e. in the corner's row; b01 along v, in its column)."""
    c = _grids(control)
    m, n = c.shape[-3] - 1, c.shape[-2] - 1
    out = np.empty(c.shape[:-3] + (4, 4, c.shape[-1]))
    for k, (i, j, di, dj) in enumerate(((0, 0, 1, 1), (0, n, 1, -1), (m, 0, -1, 1), (m, n, -1, -1))):
        out[..., k, 0, :] = c[..., i, j, :]
        out[..., k, 1, :] = c[..., i, j + dj, :]
        out[..., k, 2, :] = c[..., i + di, j + dj, :]
        out[..., k, 3, :] = c[..., i + di, j, :]
    return out


def twists(control) -> np.ndarray:
    """(..., 4, d) ∂²S/∂u∂v at the four corners from the control points: m·n Δ_u Δ_v of the corner
    cells (the values of patches.corner_twists, in the corner order above, batches allowed)."""
    c = _grids(control)
    m, n = c.shape[-3] - 1, c.shape[-2] - 1
    cells = corner_cells(c)
    b00, b10, b11, b01 = (cells[..., k, :] for k in range(4))
    return (m * n) * CORNER_SIGNS[:, None] * (b11 - b01 - b10 + b00)


def twist_parallelograms(control) -> np.ndarray:
    """(..., 4, 4, d) each corner's parallelogram [b00, b10, P11, b01], P11 = b10 + b01 − b00: the
    dashed figure b11 would complete if the corner had no twist."""
    cells = corner_cells(control)
    out = cells.copy()
    out[..., 2, :] = cells[..., 1, :] + cells[..., 3, :] - cells[..., 0, :]
    return out


def twist_deviations(control) -> np.ndarray:
    """(..., 4, d) b11 − P11 at each corner, = CORNER_SIGNS · twist / (m·n)."""
    cells = corner_cells(control)
    return cells[..., 2, :] - (cells[..., 1, :] + cells[..., 3, :] - cells[..., 0, :])


__all__ = ["CORNER_SIGNS", "CORNER_UV", "corner_cells", "twist_deviations", "twist_parallelograms", "twists"]
