"""A plane through an implicit function: f sampled on it (the level-set view's colormap) and its
zero contour by marching squares (the 2D case of Lorensen & Cline 1987).

Planes are axis-aligned: 'x' (coordinates u, v = y, z), 'y' (z, x) or 'z' (x, y), each pair
right-handed with the plane's normal. Marching squares has one ambiguous case, a cell whose
diagonal corners agree (a saddle); it is decided by the cell's centre value, the mean of its
corners (the asymptotic decider's simple cousin), so the contour is a set of closed polylines
wherever it stays inside the slice. Segments run with the inside (f < 0) on their left, so
loops around inside regions are counter-clockwise in (u, v).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from ..validate import choice, integer, number
from .grid import padded_bounds
from .evaluate import evaluate
from .sdf import Node

PLANES = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}  # the plane's (u, v) axes

# corners of a cell, counter-clockwise: c0 (i, j), c1 (i+1, j), c2 (i+1, j+1), c3 (i, j+1); edges
# e0 = c0–c1, e1 = c1–c2, e2 = c3–c2, e3 = c0–c3
_CORNER = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
_EDGE = ((0, 1), (1, 2), (3, 2), (0, 3))


def _square_table():
    """Segments (as edge pairs, inside on the left) for the 16 codes, plus codes 16 and 17: the
    saddles 5 and 10 when the centre is inside (the inside corners then join across it)."""
    mid = np.array([(_CORNER[a] + _CORNER[b]) / 2 for a, b in _EDGE])
    table = np.zeros((18, 2, 2), dtype=np.int64)
    count = np.zeros(18, dtype=np.int64)
    for code in range(18):
        bits = {16: 5, 17: 10}.get(code, code)
        inside = [c for c in range(4) if (bits >> c) & 1]
        crossed = [e for e, (a, b) in enumerate(_EDGE) if ((bits >> a) & 1) != ((bits >> b) & 1)]
        if not crossed:
            continue
        if len(crossed) == 2:
            pairs = [tuple(crossed)]
        else:  # a saddle: cut off the corners of the disconnected kind, each with its two edges
            cut = [c for c in range(4) if (c in inside) == (code < 16)]
            pairs = [tuple(e for e in crossed if c in _EDGE[e]) for c in cut]
        for s, (ea, eb) in enumerate(pairs):
            shared = set(_EDGE[ea]) & set(_EDGE[eb])
            if shared:  # the segment cuts off one corner
                c = shared.pop()
                ref, sign = _CORNER[c], (1.0 if c in inside else -1.0)
            else:  # it splits the cell into two halves: the inside half holds the inside corners
                ref, sign = _CORNER[inside].mean(axis=0), 1.0
            d = mid[eb] - mid[ea]
            left = np.array([-d[1], d[0]])
            table[code, s] = (ea, eb) if sign * (left @ (ref - (mid[ea] + mid[eb]) / 2)) > 0 else (eb, ea)
        count[code] = len(pairs)
    return table, count


_SEG, _NSEG = _square_table()


def marching_squares(values, u, v) -> np.ndarray:
    """The zero contour of values (nu, nv) sampled at u (nu,) × v (nv,), as (S, 2, 2) segments
    [[u0, v0], [u1, v1]] with the inside (values < 0) on their left; endpoints that two cells
    share are the same floats, so the segments chain into polylines."""
    f = np.asarray(values, dtype=np.float64)
    u, v = np.asarray(u, dtype=np.float64), np.asarray(v, dtype=np.float64)
    if f.ndim != 2 or f.shape != (len(u), len(v)) or min(f.shape) < 2:
        raise GeometryError(f"values must have shape (len(u), len(v)) with each >= 2, got {f.shape}")
    nu, nv = f.shape
    inside = f < 0.0
    # every grid edge's crossing point, along u (nu-1, nv) then along v (nu, nv-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tu = f[:-1, :] / (f[:-1, :] - f[1:, :])
        tv = f[:, :-1] / (f[:, :-1] - f[:, 1:])
    pu = np.stack([u[:-1, None] + tu * np.diff(u)[:, None], np.broadcast_to(v, tu.shape)], axis=-1)
    pv = np.stack([np.broadcast_to(u[:, None], tv.shape), v[None, :-1] + tv * np.diff(v)[None, :]], axis=-1)
    points = np.concatenate([pu.reshape(-1, 2), pv.reshape(-1, 2)])
    code = (inside[:-1, :-1] * 1 + inside[1:, :-1] * 2 + inside[1:, 1:] * 4 + inside[:-1, 1:] * 8).ravel()
    centre_in = ((f[:-1, :-1] + f[1:, :-1] + f[1:, 1:] + f[:-1, 1:]) < 0.0).ravel()
    code = np.where(centre_in & (code == 5), 16, np.where(centre_in & (code == 10), 17, code))
    cells = np.flatnonzero(_NSEG[code] > 0)
    i, j = np.divmod(cells, nv - 1)
    # the point index of each cell edge: e0, e2 along u at rows j, j+1; e1, e3 along v at i+1, i
    off = (nu - 1) * nv
    edge_point = np.stack([i * nv + j, off + (i + 1) * (nv - 1) + j, i * nv + j + 1, off + i * (nv - 1) + j],
                          axis=1)
    n = _NSEG[code[cells]]
    owner = np.repeat(np.arange(cells.size), n)
    slot = np.arange(owner.size) - np.repeat(np.cumsum(n) - n, n)
    edges = _SEG[code[cells][owner], slot]  # (S, 2) edge numbers
    return points[edge_point[owner[:, None], edges]]


@dataclass(frozen=True)
class Slice:
    """f on an axis-aligned plane: values[i, j] at (u[i], v[j]) of the plane's (u, v) axes."""

    values: np.ndarray
    u: np.ndarray
    v: np.ndarray
    plane: str
    offset: float

    def to_world(self, uv: np.ndarray) -> np.ndarray:
        """(…, 2) plane coordinates as (…, 3) points."""
        out = np.empty(uv.shape[:-1] + (3,))
        a, b = PLANES[self.plane]
        out[..., a], out[..., b] = uv[..., 0], uv[..., 1]
        out[..., "xyz".index(self.plane)] = self.offset
        return out


def slice_values(node: Node, plane: str = "z", offset: float = 0.0, resolution: int = 256,
                 bounds=None) -> Slice:
    """f on the plane `plane` = `offset`, `resolution` samples along the longer side of the
    bounds' rectangle (default: the tree's box with a margin)."""
    choice(plane, "implicit.slice_plane", tuple(PLANES))
    offset = number(offset, "implicit.slice_offset")
    resolution = integer(resolution, "implicit.slice_resolution", 2, 4096)
    lo, hi = padded_bounds(node, bounds)
    a, b = PLANES[plane]
    h = max(hi[a] - lo[a], hi[b] - lo[b]) / (resolution - 1)
    u = lo[a] + h * np.arange(int(np.ceil((hi[a] - lo[a]) / h - 1e-9)) + 1)
    v = lo[b] + h * np.arange(int(np.ceil((hi[b] - lo[b]) / h - 1e-9)) + 1)
    p = np.empty((len(u), len(v), 3))
    p[..., a], p[..., b] = u[:, None], v[None, :]
    p[..., "xyz".index(plane)] = offset
    values = evaluate(node, p.reshape(-1, 3)).reshape(len(u), len(v))
    return Slice(values, u, v, plane, offset)


def zero_contour(node: Node, plane: str = "z", offset: float = 0.0, resolution: int = 256,
                 bounds=None) -> np.ndarray:
    """The zero contour of the slice as (S, 2, 3) world-space segments, for the contour overlay."""
    s = slice_values(node, plane, offset, resolution, bounds)
    return s.to_world(marching_squares(s.values, s.u, s.v))
