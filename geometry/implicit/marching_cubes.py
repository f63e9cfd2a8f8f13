"""Polygonization of a sampled implicit function: marching tetrahedra on the cubes of a grid.

The variant: each grid cube is cut into the 6 tetrahedra of Kuhn's (Freudenthal's) triangulation,
all sharing the cube's main diagonal, and each tetrahedron is polygonized on its own (the
tetrahedral variant of Lorensen & Cline 1987's marching cubes; Doi & Koide 1991). Why this and
not the 256-case cube table: a tetrahedron has no ambiguous configuration (its 16 sign patterns
give 0, 1 or 2 triangles, and a face's crossing is decided by its 3 corners alone), and Kuhn's
triangulation cuts the face shared by two cubes along the same diagonal from both sides, so the
output is watertight and manifold by construction, without the face and interior tests that
the classic table needs to resolve its ambiguous cases (Nielson & Hamann 1991, Chernyaev 1995).
The price is more triangles: about 3.3 times what the cube table gives (csg-classic at 128³:
717k against scikit-image's 217k), many of them thin.

Conventions: f < 0 is inside and f >= 0 outside (an exact 0 counts as outside, so every vertex
lies on an edge with a strict sign change); triangles wind counter-clockwise seen from outside
(normals towards f > 0). A vertex is placed on its grid edge by linear interpolation and is
shared by every triangle on that edge: vertices are welded by edge id (grid vertex × 8 + edge
direction), so there are no duplicates (only where samples are exactly 0 do distinct edges end
at the same point, giving coincident vertices and zero-area faces, topologically still manifold).

Vectorized: only cubes with a sign change are visited; triangles come from one table lookup
per cube (the triangles of its 6 tetrahedra, tabulated for each of the 256 sign codes), vertices
from a scatter/gather on a dense edge-id map (no sort).
"""

from __future__ import annotations

from itertools import permutations

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..validate import integer
from .grid import grid_points, padded_bounds, sample_grid
from .sdf import Node

# cube corner c = bx | by << 1 | bz << 2 at offset (bx, by, bz); an edge of Kuhn's triangulation
# joins corner u to u | d, d a nonzero bitmask (7 directions: 3 axes, 3 face and 1 main diagonal)
_OFFSET = np.array([[(c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)], dtype=np.int64)
_TET_EDGES = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))


def _kuhn_tets() -> list[tuple[int, int, int, int]]:
    """The 6 tetrahedra 0 → e_i → e_i + e_j → 7, each ordered to be positively oriented."""
    tets = []
    for i, j, k in permutations(range(3)):
        t = [0, 1 << i, (1 << i) | (1 << j), 7]
        m = _OFFSET[t[1:]] - _OFFSET[t[0]]
        if np.linalg.det(m) < 0:
            t[2], t[3] = t[3], t[2]
        tets.append(tuple(t))
    return tets


def _tet_table():
    """For each of the 16 inside-patterns of a positively oriented tetrahedron: up to 2 triangles
    as local edge indices, wound so that the normal points from the inside corners outward.

    The winding is found once on the reference tetrahedron (0, e1, e2, e3) with edge midpoints;
    an affine map of positive determinant keeps it, so it holds for every tetrahedron of the grid.
    """
    ref = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    mid = np.array([(ref[a] + ref[b]) / 2 for a, b in _TET_EDGES])
    edge_of = {frozenset(e): k for k, e in enumerate(_TET_EDGES)}
    table = np.zeros((16, 2, 3), dtype=np.int64)
    count = np.zeros(16, dtype=np.int64)
    for cfg in range(16):
        inside = [m for m in range(4) if (cfg >> m) & 1]
        outside = [m for m in range(4) if not (cfg >> m) & 1]
        if len(inside) in (0, 4):
            continue
        if len(inside) == 2:
            (a, b), (c, d) = inside, outside
            ring = [edge_of[frozenset(e)] for e in ((a, c), (a, d), (b, d), (b, c))]  # a cycle
            tris = [(ring[0], ring[1], ring[2]), (ring[0], ring[2], ring[3])]
        else:
            tris = [tuple(k for k, e in enumerate(_TET_EDGES) if (e[0] in inside) != (e[1] in inside))]
        out_dir = ref[outside].mean(axis=0) - ref[inside].mean(axis=0)
        for s, (e0, e1, e2) in enumerate(tris):
            n = np.cross(mid[e1] - mid[e0], mid[e2] - mid[e0])
            table[cfg, s] = (e0, e1, e2) if n @ out_dir > 0 else (e0, e2, e1)
        count[cfg] = len(tris)
    return table, count


def _cube_table():
    """For each of the 256 cube codes (bit c: corner c inside): its triangles, those of its 6
    tetrahedra in turn (at most 12), each corner as a grid edge (start corner, direction)."""
    tets = _kuhn_tets()
    table, count = _tet_table()
    n_tris = np.zeros(256, dtype=np.int64)
    start = np.zeros((256, 12, 3), dtype=np.int64)
    direction = np.zeros((256, 12, 3), dtype=np.int64)
    for code in range(256):
        k = 0
        for verts in tets:
            cfg = sum(((code >> c) & 1) << m for m, c in enumerate(verts))
            ends = np.array([(verts[a], verts[b]) for a, b in _TET_EDGES])
            lo, hi = ends.min(axis=1), ends.max(axis=1)  # along a Kuhn chain the smaller is a subset
            for s in range(count[cfg]):
                start[code, k] = lo[table[cfg, s]]
                direction[code, k] = (hi ^ lo)[table[cfg, s]]
                k += 1
        n_tris[code] = k
    return n_tris, start, direction


_N_TRIS, _START, _DIR = _cube_table()


def marching_cubes(f, spacing=1.0, origin=(0.0, 0.0, 0.0)) -> TriMesh:
    """The surface f = 0 of samples f (nx, ny, nz) at origin + spacing · (i, j, k), as a TriMesh.

    Watertight where the surface stays inside the grid; see the module docstring for the method.
    """
    f = np.asarray(f, dtype=np.float64)
    if f.ndim != 3 or min(f.shape) < 2:
        raise GeometryError(f"the grid must have shape (nx, ny, nz) with each >= 2, got {f.shape}")
    if not np.isfinite(f).all():
        raise GeometryError("the grid has values that are not finite")
    h = np.broadcast_to(np.asarray(spacing, dtype=np.float64), (3,))
    o = np.broadcast_to(np.asarray(origin, dtype=np.float64), (3,))
    nx, ny, nz = f.shape
    inside = f < 0.0
    code = np.zeros((nx - 1, ny - 1, nz - 1), dtype=np.uint8)
    for c, (bx, by, bz) in enumerate(_OFFSET):
        code |= inside[bx:nx - 1 + bx, by:ny - 1 + by, bz:nz - 1 + bz].view(np.uint8) << np.uint8(c)
    flat = code.ravel()
    active = np.flatnonzero((flat != 0) & (flat != 255))
    if active.size == 0:
        return TriMesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))
    # an edge's id: 8 × (its start sample's index) + direction; a table entry's id offset from
    # the cube's corner 0 depends on the grid's strides only. int32 where the ids fit (up to
    # 640³ samples): half the memory traffic of int64 in the gathers and scatters below
    itype = np.int32 if nx * ny * nz * 8 < 2 ** 31 else np.int64
    corner_lin = ((_OFFSET[:, 0] * ny + _OFFSET[:, 1]) * nz + _OFFSET[:, 2]).astype(itype)
    id_offset = (corner_lin[_START] * 8 + _DIR).reshape(-1, 3).astype(itype)  # (256 × 12, 3)
    active = active.astype(itype)
    ci, rest = np.divmod(active, itype((ny - 1) * (nz - 1)))
    cj, ck = np.divmod(rest, itype(nz - 1))
    base = ((ci * ny + cj) * nz + ck) * 8  # the cube's corner 0 in the sample grid, as an edge id
    cube_code = flat[active].astype(itype)
    n = _N_TRIS[cube_code]
    first = (np.cumsum(n) - n).astype(itype)
    # triangle t of its cube is row 12 × code + (t − first) of the table
    key = np.repeat(cube_code * 12 - first, n) + np.arange(int(n.sum()), dtype=itype)
    ids = (np.repeat(base, n)[:, None] + id_offset[key]).ravel()
    # weld by edge id: a dense map remembers one triangle corner per edge (scatter, last wins),
    # and corners whose map entry is themselves become the vertices, numbered in order
    lookup = np.empty(nx * ny * nz * 8, dtype=np.int32)  # pages never written cost nothing
    lookup[ids] = np.arange(ids.size, dtype=np.int32)
    rep = lookup[ids]
    is_rep = np.zeros(ids.size, dtype=bool)
    is_rep[rep] = True
    number = np.cumsum(is_rep, dtype=np.int32) - 1
    faces = number[rep].reshape(-1, 3)
    u, d = np.divmod(ids[is_rep], 8)
    fu, fv = f.ravel()[u], f.ravel()[u + corner_lin[d]]
    t = fu / (fu - fv)  # one sign strictly negative, the other >= 0: never 0 / 0
    i, rest = np.divmod(u, ny * nz)
    j, k = np.divmod(rest, nz)
    positions = np.empty((u.size, 3))
    for axis, index in enumerate((i, j, k)):
        positions[:, axis] = o[axis] + h[axis] * (index + t * _OFFSET[d, axis])
    return TriMesh(positions, faces)


def polygonize(node: Node, resolution: int = 64, bounds=None) -> TriMesh:
    """The surface of `node` on a grid of `resolution` samples along the longest side of `bounds`
    (default: the tree's bounding box plus a margin, so the surface closes inside the grid)."""
    resolution = integer(resolution, "implicit.resolution", 4, 512)
    lo, hi = padded_bounds(node, bounds)
    origin, h, shape = grid_points(lo, hi, resolution)
    return marching_cubes(sample_grid(node, origin, h, shape), h, origin)
