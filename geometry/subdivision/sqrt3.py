"""√3 subdivision (L. Kobbelt, "√3-Subdivision", SIGGRAPH 2000): triangles × 3 per step.

Each step inserts the centroid m = (a + b + c) / 3 of every triangle, joins it to the
triangle's corners and flips every old interior edge, so that edge ab between faces
with centroids m1, m2 becomes edge m1 m2. Old vertices are relaxed:

    p' = (1 - α_n) p + α_n / n Σ p_i,   α_n = (4 - 2 cos(2π/n)) / 9
    (the per-neighbour weight α_n / n = (4 - 2cos(2π/n)) / (9n) is the issue's β(n))

Two steps refine each old edge in three (a 1-to-9 split, hence the name).

Boundaries follow Kobbelt's idea of refining the boundary polygon every second step:
on odd steps boundary edges are not flipped and boundary vertices stay; on even steps
each boundary edge is trisected with the ternary cubic B-spline rule, new points
(p_-1 + 16 p_0 + 10 p_1) / 27 and (10 p_0 + 16 p_1 + p_2) / 27, old boundary vertices
(4 p_-1 + 19 p_0 + 4 p_1) / 27, and the boundary triangle is fanned from its centroid
(that fan is this implementation's choice of topology). So two steps also trisect the
boundary, matching the interior.
"""

from __future__ import annotations

import numpy as np

from ..connectivity.rings import neighbour_sum, valence
from ..errors import GeometryError
from ..connectivity import edge_table, tri_next
from ..mesh import TriMesh
from ._topology import check_level, non_manifold_error, triangles_of

NAME = "√3"


def sqrt3_alpha(n: np.ndarray) -> np.ndarray:
    """Kobbelt's α_n = (4 - 2 cos(2π/n)) / 9 (0 where n = 0); α_6 = 1/3."""
    n = np.asarray(n, dtype=np.float64)
    safe = np.where(n > 0, n, 1.0)
    return np.where(n > 0, (4.0 - 2.0 * np.cos(2.0 * np.pi / safe)) / 9.0, 0.0)


def _sides(faces: np.ndarray, n_vertices: int):
    """Edges (E, 2) of a triangle list and, per edge, one side h (a -> b in triangle h // 3) and
    the other side g (-1 on the boundary), straight from the sort that finds the edges."""
    sizes = np.full(len(faces), 3, dtype=np.int64)
    et = edge_table(faces.reshape(-1), sizes, n_vertices, tri_next(len(faces)))
    if (et.face_count > 2).any():
        raise non_manifold_error(NAME, et, np.repeat(np.arange(len(faces)), 3))
    h, g = et.first_two()
    return et.edges, h, g  # the rest of the table is not needed: let it go


def sqrt3_step(p: np.ndarray, faces: np.ndarray, trisect_boundary: bool, sides=None):
    """One √3 step: (positions, faces). Vertices: V relaxed old ones, F centroids, then two
    per boundary edge when `trisect_boundary`. Works per coordinate to keep temporaries small."""
    v, f = len(p), len(faces)
    edges, h, g = _sides(faces, v) if sides is None else sides
    flat = faces.reshape(-1)
    a, b = flat[h], flat[h - h % 3 + (h + 1) % 3]
    inner = np.flatnonzero(g >= 0)
    bnd = np.flatnonzero(g < 0)
    ea, eb = edges[:, 0], edges[:, 1]
    n = valence(ea, eb, v)
    on_boundary = np.zeros(v, dtype=bool)
    on_boundary[edges[bnd].ravel()] = True
    alpha = sqrt3_alpha(n)
    per_nbr = alpha / np.where(n > 0, n, 1)
    trisect = trisect_boundary and len(bnd) > 0
    nb = len(bnd)

    out = np.empty((v + f + (2 * nb if trisect else 0), 3))
    if trisect:
        sa, sb = edges[bnd, 0], edges[bnd, 1]
        ba, bb = a[bnd], b[bnd]
    for d in range(3):
        x = p[:, d]
        ring = neighbour_sum(ea, eb, x[ea], x[eb], v)
        col = (1.0 - alpha) * x + per_nbr * ring
        col[on_boundary] = x[on_boundary]
        out[v : v + f, d] = x[faces].mean(axis=1)
        if trisect:
            # Σ of each boundary vertex's two boundary neighbours; a's other one is bsum[a] - b
            bsum = neighbour_sum(sa, sb, x[sa], x[sb], v)
            xa, xb = x[ba], x[bb]
            out[v + f :: 2, d] = ((bsum[ba] - xb) + 16.0 * xa + 10.0 * xb) / 27.0
            out[v + f + 1 :: 2, d] = (10.0 * xa + 16.0 * xb + (bsum[bb] - xa)) / 27.0
            col[on_boundary] = (4.0 * bsum[on_boundary] + 19.0 * x[on_boundary]) / 27.0
        out[:v, d] = col

    # each interior edge ab between faces with centroids m_f (a -> b) and m_g: (a, m_g, m_f), (m_g, b, m_f)
    n_in = len(inner)
    new = np.empty((2 * n_in + (3 if trisect else 1) * nb, 3), dtype=np.int64)
    m_f, m_g = v + h[inner] // 3, v + g[inner] // 3
    new[:n_in, 0], new[:n_in, 1], new[:n_in, 2] = a[inner], m_g, m_f
    new[n_in : 2 * n_in, 0], new[n_in : 2 * n_in, 1], new[n_in : 2 * n_in, 2] = m_g, b[inner], m_f
    rest = new[2 * n_in :]
    bm = v + h[bnd] // 3
    if trisect:
        i1 = v + f + 2 * np.arange(nb, dtype=np.int64)
        rest[:nb] = np.stack([a[bnd], i1, bm], 1)
        rest[nb : 2 * nb] = np.stack([i1, i1 + 1, bm], 1)
        rest[2 * nb :] = np.stack([i1 + 1, b[bnd], bm], 1)
    else:
        rest[:] = np.stack([a[bnd], b[bnd], bm], 1)
    return out, new


def sqrt3_levels(mesh):
    """Yield √3 level 1, 2, ... of a consistently oriented triangle mesh with manifold edges."""
    p, faces = triangles_of(mesh, NAME)
    sides = _sides(faces, len(p))
    _check(sides, faces, len(p))
    step = 0
    while True:
        step += 1
        p, faces = sqrt3_step(p, faces, trisect_boundary=step % 2 == 0, sides=sides)
        sides = None
        yield TriMesh(p, faces)


def _check(sides, faces, n_vertices):
    """Consistent orientation (for the flips) and two boundary edges per boundary vertex."""
    edges, h, g = sides
    flat = faces.reshape(-1)
    inner = g >= 0
    same = np.flatnonzero(inner)[flat[h[inner]] == flat[g[inner]]]  # both sides start at one end
    if same.size:
        a, b = edges[same[0]].tolist()
        raise GeometryError(
            f"{NAME} subdivision needs consistently oriented faces, but the two faces at edge "
            f"({a}, {b}) both run from {a} to {b} or both from {b} to {a}; flip one of them"
        )
    per_vertex = np.bincount(edges[~inner].ravel(), minlength=n_vertices)
    if (per_vertex > 2).any():
        v = int(np.argmax(per_vertex > 2))
        raise GeometryError(
            f"{NAME} subdivision needs manifold boundary vertices, but vertex {v} is on "
            f"{int(per_vertex[v])} boundary edges (several holes or fans meet there); split it first"
        )


def sqrt3_subdivide(mesh, levels: int = 1) -> TriMesh:
    """`levels` √3 steps; a closed mesh goes F -> 3F per step (boundaries: see the module doc)."""
    levels = check_level(levels)
    if levels == 0:
        return TriMesh(*triangles_of(mesh, NAME))
    for level, out in enumerate(sqrt3_levels(mesh), start=1):
        if level == levels:
            return out
