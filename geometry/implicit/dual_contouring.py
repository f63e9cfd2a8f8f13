"""Dual contouring of an implicit surface (Ju, Losasso, Schaefer & Warren 2002): sharp CSG edges
and corners kept, where marching (marching_cubes.py) cuts them off.

Hermite data: on every grid edge with a sign change, the crossing point (f's root on the edge,
by bisection on the tree) and the surface normal there (the tree's gradient). Each cell that such an
edge touches gets one vertex, the minimizer of the quadric error function Σ (nᵢ·(x − pᵢ))² of
the planes through its crossings: at a box corner three planes meet in a point, on an edge two
in a line, on a smooth part one plane. The minimizer is taken by the truncated pseudo-inverse
around the crossings' mass point (Lindstrom 2000; as Ju et al. recommend): directions the planes
do not pin down (singular values below RANK_TOLERANCE of the largest) stay at the mass point, which
keeps flat and edge cells from vertices shooting off; the result is clamped to its cell. Each
sign-changing edge then gives the quad of the 4 cells around it, wound outward, split into two
triangles along its shorter diagonal.

Conventions as marching_cubes.py: f < 0 inside, f = 0 counts as outside, counter-clockwise seen
from outside. One vertex per cell: a cell the surface passes through twice (thin parts, closer
than a cell) gets one vertex for both, and the mesh may be non-manifold there (the method's known
limit, which Schaefer, Ju & Warren 2007 fix by splitting such vertices): use a grid fine enough.

Vectorized: the QEF sums are accumulated per cell with bincount, and all cells are solved at once
by a batched 3×3 eigendecomposition.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..validate import integer
from .evaluate import evaluate, gradient
from .grid import grid_points, padded_bounds, sample_grid
from .sdf import Node

# a direction counts when its singular value is this share of the largest (Ju et al.'s 0.1): the
# eigenvalues of AᵀA are the squares
RANK_TOLERANCE = 0.1
REFINE_STEPS = 10  # bisections of each crossing: to 1/1024 of a cell


def _crossings(f, axis):
    """Indices (E, 3) of the grid edges along `axis` with a sign change, and whether their low
    end is the inside one."""
    n = f.shape[axis]
    lo = np.take(f, np.arange(n - 1), axis=axis)
    hi = np.take(f, np.arange(1, n), axis=axis)
    change = (lo < 0) != (hi < 0)
    idx = np.argwhere(change)
    return idx, lo[change] < 0


def _refine(node, start, axis, h, inside_low, iterations: int = REFINE_STEPS):
    """Where f = 0 on each edge start + s h e_axis, s in [0, 1]: bisection on f itself, then the
    linear interpolation in the last bracket. The grid's linear interpolation is not enough: near
    a corner f is a distance to another face (its level sets are rounded), so the straight line
    between two samples crosses 0 short of the face, and the QEF would place the corner there."""
    a, b = np.zeros(len(start)), np.ones(len(start))
    p = start.copy()
    for _ in range(iterations):
        m = (a + b) / 2
        p[:, axis] = start[:, axis] + h * m
        low_side = (evaluate(node, p) < 0) == inside_low  # f(m) has the sign of the start
        a, b = np.where(low_side, m, a), np.where(low_side, b, m)
    p[:, axis] = start[:, axis] + h * a
    fa = evaluate(node, p)
    p[:, axis] = start[:, axis] + h * b
    fb = evaluate(node, p)
    return a + (b - a) * np.clip(fa / np.where(fa != fb, fa - fb, 1.0), 0.0, 1.0)


def dual_contour(node: Node, resolution: int = 64, bounds=None) -> TriMesh:
    """The surface of `node` by dual contouring on a grid of `resolution` samples along the
    longest side of `bounds` (default: the tree's box plus a margin)."""
    resolution = integer(resolution, "implicit.resolution", 4, 512)
    lo, hi = padded_bounds(node, bounds)
    origin, h, shape = grid_points(lo, hi, resolution)
    f = sample_grid(node, origin, h, shape)
    if not np.isfinite(f).all():
        raise GeometryError("the grid has values that are not finite")
    cells = np.array(shape) - 1

    points, normals, owners, quads = [], [], [], []
    for axis in range(3):
        idx, inside_low = _crossings(f, axis)
        if len(idx) == 0:
            continue
        p = origin + h * idx.astype(np.float64)
        p[:, axis] += h * _refine(node, p, axis, h, inside_low)
        g = gradient(node, p, h=1e-4 * h)
        g /= np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-300)
        b, c = (axis + 1) % 3, (axis + 2) % 3
        # the 4 cells around the edge, a ring in the (b, c) plane: its right-hand normal is +axis
        ring = []
        for db, dc in ((-1, -1), (0, -1), (0, 0), (-1, 0)):
            cell = idx.copy()
            cell[:, b] += db
            cell[:, c] += dc
            ring.append(cell)
        ring = np.stack(ring, axis=1)  # (E, 4, 3)
        ok = ((ring >= 0) & (ring < cells)).all(axis=(1, 2))  # edges on the grid's hull: no quad
        lin = np.ravel_multi_index(tuple(ring.reshape(-1, 3).T), tuple(cells), mode="clip").reshape(-1, 4)
        for k in range(4):
            keep = (ring[:, k] >= 0).all(axis=1) & (ring[:, k] < cells).all(axis=1)
            points.append(p[keep])
            normals.append(g[keep])
            owners.append(lin[keep, k])
        q = lin[ok]
        # outward: inside at the low end means the surface faces +axis, the ring's own normal
        q[~inside_low[ok]] = q[~inside_low[ok]][:, ::-1]
        quads.append(q)
    if not quads or sum(len(q) for q in quads) == 0:
        return TriMesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))

    points, normals, owners = np.concatenate(points), np.concatenate(normals), np.concatenate(owners)
    quads = np.concatenate(quads)
    active, owner = np.unique(owners, return_inverse=True)
    count = np.bincount(owner, minlength=len(active)).astype(np.float64)
    mass = np.stack([np.bincount(owner, points[:, i], len(active)) for i in range(3)], axis=1) / count[:, None]
    # QEF about the mass point m: Σ (n·(x − p))² = |A (x − m) − r|², r = n·(p − m)
    r = np.einsum("ij,ij->i", normals, points - mass[owner])
    ata = np.zeros((len(active), 3, 3))
    atb = np.zeros((len(active), 3))
    for i in range(3):
        atb[:, i] = np.bincount(owner, normals[:, i] * r, len(active))
        for j in range(i, 3):
            ata[:, i, j] = ata[:, j, i] = np.bincount(owner, normals[:, i] * normals[:, j], len(active))
    w, v = np.linalg.eigh(ata)
    inv = np.where(w > RANK_TOLERANCE ** 2 * w[:, -1:], 1.0 / np.where(w > 0, w, 1.0), 0.0)
    x = mass + np.einsum("nij,nj,nkj,nk->ni", v, inv, v, atb)
    cell = np.stack(np.unravel_index(active, tuple(cells)), axis=1).astype(np.float64)
    x = np.clip(x, origin + h * cell, origin + h * (cell + 1))

    vertex = np.searchsorted(active, quads)  # cell id -> vertex number
    a, b, c, d = (vertex[:, k] for k in range(4))
    # split each quad along its shorter diagonal (the flatter pair of triangles)
    ac = np.linalg.norm(x[a] - x[c], axis=1) <= np.linalg.norm(x[b] - x[d], axis=1)
    tris = np.where(ac[:, None, None], np.stack([np.stack([a, b, c], 1), np.stack([a, c, d], 1)], 1),
                    np.stack([np.stack([a, b, d], 1), np.stack([b, c, d], 1)], 1)).reshape(-1, 3)
    return TriMesh(x, tris.astype(np.int64))
