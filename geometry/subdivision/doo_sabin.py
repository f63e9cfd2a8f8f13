"""Doo-Sabin subdivision (D. Doo & M. Sabin, "Behaviour of recursive division surfaces near
extraordinary points", Computer-Aided Design 10(6), 1978), the dual scheme, for any polygons.

Every face corner becomes a new vertex. For the corner i of a face with corners p_0 .. p_(n-1):

    p_i' = Σ_j α_ij p_j,   α_ii = (n + 5) / (4n),   α_ij = (3 + 2 cos(2π (i - j) / n)) / (4n)  (i != j)

(for quads 9/16, 3/16, 3/16, 1/16: the biquadratic B-spline's refinement). Written as
p_i' = p_i / 4 + 3/(4n) Σ p_j + 1/(2n) (cos θ_i Σ cos θ_j p_j + sin θ_i Σ sin θ_j p_j) with
θ_j = 2π j / n, so a whole mesh costs a few per-face sums. New faces, in this order:

    face faces    one per old face: its n new points, in the face's order
    edge faces    one quad per interior edge: the two new points at each end, from both faces
    vertex faces  one n-gon per interior vertex of n >= 3 faces: its corners' new points, in
                  fan order (counter-clockwise seen from outside, as the faces); a vertex of
                  two faces makes none (its 2-gon collapses: the two edge quads there meet)

So F' = F + E + V and V' = Σ n_f on a closed mesh; from level 1 on every vertex has four
faces, and the non-quads (old n-gons, vertex faces of valence != 4) persist at every level
as the extraordinary faces of the limit surface, which is the biquadratic uniform B-spline
surface where the net is a regular quad grid, and C1 at the extraordinary faces' centres
(J. Peters & U. Reif, SIAM J. Numer. Anal. 35(2), 1998).

Boundaries: a boundary edge makes no edge face and a boundary vertex no vertex face (the
interior rules only, nothing added on the border). The surface shrinks away from the
boundary polygon at each step; χ and the number of boundary loops stay, and the new boundary
vertices are exactly the new points of the corners at old boundary vertices. The limit's
border is therefore not the quadratic B-spline of the old boundary polygon (that needs extra
boundary rules, e.g. Nasri 1987, not done here).

The mesh must be manifold and consistently oriented (the vertex faces walk each fan with the
half-edge rule next-around-v = twin(prev(c))). The first level sorts edges (connectivity's
edge table) and checks that; each step writes down its output's half-edge twins, so later
levels sort nothing. The fan walk loops over ring positions (up to the largest valence),
never over vertices.
"""

from __future__ import annotations

import numpy as np

from ..connectivity import edge_table
from ..connectivity.halfedge import count_fans, fan_labels
from ..errors import GeometryError
from ..polymesh import PolyMesh, as_polymesh
from ._topology import check_corners_oriented, check_level, non_manifold_error

NAME = "Doo-Sabin"


def doo_sabin_weights(n: int) -> np.ndarray:
    """(n, n) the mask α_ij of an n-gon (rows sum to 1)."""
    k = np.subtract.outer(np.arange(n), np.arange(n))
    a = (3.0 + 2.0 * np.cos(2.0 * np.pi * k / n)) / (4.0 * n)
    a[np.arange(n), np.arange(n)] = (n + 5.0) / (4.0 * n)
    return a


def _quad_points(positions: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """The quad mask (9 p_i + 3 (p_(i-1) + p_(i+1)) + p_(i+2)) / 16 = (8 p_i + 2 (p_(i-1) +
    p_(i+1)) + Σ p) / 16, one coordinate at a time: (F, 4) arrays of scalars give numpy long
    loops, not 3-long ones, and no BLAS call (its spinning threads cost more than they save
    on a busy machine)."""
    out = np.empty((len(corners), 3))
    for d in range(3):
        g = np.take(positions[:, d], corners).reshape(-1, 4)
        a02, a13 = g[:, 0] + g[:, 2], g[:, 1] + g[:, 3]
        total = a02 + a13
        o = np.empty_like(g)
        for across, (i, k) in ((a13, (0, 2)), (a02, (1, 3))):  # corners i, k: their neighbours' sum
            across *= 2.0
            across += total
            np.multiply(g[:, i], 8.0, out=o[:, i])
            o[:, i] += across
            np.multiply(g[:, k], 8.0, out=o[:, k])
            o[:, k] += across
        o *= 1.0 / 16.0
        out[:, d] = o.reshape(-1)
    return out


def doo_sabin_points(poly: PolyMesh) -> np.ndarray:
    """(C, 3) the new point of every face corner (the Doo-Sabin mask of its face)."""
    if poly.n_faces and poly.is_quads:
        return _quad_points(poly.positions, poly.face_indices)
    x = np.take(poly.positions, poly.face_indices, axis=0)
    cf = poly.corner_face
    f = poly.n_faces
    n = poly.face_sizes[cf].astype(np.float64)
    theta = 2.0 * np.pi * (np.arange(poly.n_corners) - poly.face_offsets[cf]) / n
    cos, sin = np.cos(theta), np.sin(theta)
    out = np.empty_like(x)
    for d in range(3):
        xd = x[:, d]
        s = np.bincount(cf, weights=xd, minlength=f)[cf]
        a = np.bincount(cf, weights=cos * xd, minlength=f)[cf]
        b = np.bincount(cf, weights=sin * xd, minlength=f)[cf]
        out[:, d] = 0.25 * xd + (0.75 * s + 0.5 * (cos * a + sin * b)) / n
    return out


def _twins(poly: PolyMesh, check: bool) -> np.ndarray:
    """(C,) the corner on the other side of each corner's outgoing edge, -1 on the boundary."""
    fi, nxt = poly.face_indices, poly.corner_next
    et = edge_table(fi, poly.face_sizes, poly.n_vertices, nxt)
    if check:
        if (et.face_count > 2).any():
            raise non_manifold_error(NAME, et, poly.corner_face)
        check_corners_oriented(et, fi, NAME)
        fans = count_fans(fi, fan_labels(fi, nxt, et), poly.n_vertices)
        many = np.flatnonzero(fans > 1)
        if many.size:
            v = int(many[0])
            raise GeometryError(
                f"{NAME} subdivision needs manifold vertices, but the faces around vertex {v} form "
                f"{int(fans[v])} separate fans; split that vertex first"
            )
    c1, c2 = et.first_two()
    two = et.face_count == 2
    twin = np.full(poly.n_corners, -1, dtype=np.int64)
    twin[c1[two]] = c2[two]
    twin[c2[two]] = c1[two]
    return twin


def _vertex_faces(poly: PolyMesh, twin: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
    """(flat corners, sizes) of the vertex faces: each interior vertex's corners in fan order
    (vertices of two faces, as Suzanne has, make no 2-gon), and whether there were such."""
    fi, v = poly.face_indices, poly.n_vertices
    open_ = twin < 0
    boundary = np.zeros(v, dtype=bool)
    boundary[fi[open_]] = True
    boundary[fi[poly.corner_next[open_]]] = True
    count = np.bincount(fi, minlength=v)
    pairs = bool(np.any(~boundary & (count == 2)))
    inner = np.flatnonzero(~boundary & (count > 2))
    sizes = count[inner]
    root = np.empty(v, dtype=np.int64)
    root[fi] = np.arange(poly.n_corners, dtype=np.int64)  # any corner at each vertex
    around = twin[poly.corner_prev]  # the next corner counter-clockwise around the same vertex
    out = np.empty(int(sizes.sum()), dtype=np.int64)
    at = np.cumsum(sizes) - sizes
    cur, left = root[inner], sizes
    k = 0
    while len(cur):  # one pass per ring position: up to the largest valence
        out[at + k] = cur
        k += 1
        if left.min() <= k:
            keep = left > k
            cur, at, left = cur[keep], at[keep], left[keep]
        cur = around[cur]
    return out, sizes, pairs


def _step(poly: PolyMesh, twin: np.ndarray):
    """One step: the new mesh, and a function giving its half-edge twins by construction (or
    None after a 2-face vertex, whose two edge quads meet each other: then sort again)."""
    c = poly.n_corners
    points = doo_sabin_points(poly)
    nxt = poly.corner_next
    c1 = np.flatnonzero(twin > np.arange(c))  # each interior edge once, from its lower corner
    c2 = twin[c1]
    quads = np.stack([nxt[c1], c1, nxt[c2], c2], axis=1)
    ring, ring_sizes, pairs = _vertex_faces(poly, twin)
    corners = np.concatenate([np.arange(c, dtype=np.int64), quads.reshape(-1), ring])
    sizes = np.concatenate([poly.face_sizes, np.full(len(c1), 4, dtype=np.int64), ring_sizes])
    out = PolyMesh(points, corners, sizes)
    return out, (None if pairs else lambda: _new_twins(poly, twin, c1, c2, ring))


def _new_twins(poly: PolyMesh, twin, c1, c2, ring) -> np.ndarray:
    """The twins of _step's output. The edge quad of (c1, c2) runs next(c1) -> c1 -> next(c2)
    -> c2, its corners at C + 4i + 0..3: side 0 meets c1's face face, side 2 c2's; side 1 (3)
    meets the vertex face side z -> σ(z) of the corner z whose previous corner is c2 (c1)."""
    c, e = poly.n_corners, len(c1)
    new_twin = np.full(c + 4 * e + len(ring), -1, dtype=np.int64)
    q = c + 4 * np.arange(e, dtype=np.int64)
    new_twin[c1], new_twin[q] = q, c1
    new_twin[c2], new_twin[q + 2] = q + 2, c2
    edge_of = np.empty(c, dtype=np.int64)
    edge_of[c1] = edge_of[c2] = np.arange(e, dtype=np.int64)
    p = poly.corner_prev[ring]
    cross = c + 4 * edge_of[p] + np.where(p < twin[p], 3, 1)
    slot = c + 4 * e + np.arange(len(ring), dtype=np.int64)
    new_twin[cross], new_twin[slot] = slot, cross
    return new_twin


def doo_sabin_step(mesh) -> PolyMesh:
    """One Doo-Sabin step of a TriMesh / PolyMesh / ObjMesh: a PolyMesh with V' = Σ n_f."""
    poly = as_polymesh(mesh)
    return _step(poly, _twins(poly, True))[0]


def doo_sabin_levels(mesh):
    """Yield Doo-Sabin level 1, 2, ... of a mesh as PolyMeshes. Only the first level sorts edges
    and checks the mesh; later ones take their half-edge twins from the step before."""
    out = as_polymesh(mesh)
    twin = _twins(out, True)
    while True:
        out, twins = _step(out, twin)
        yield out
        twin = _twins(out, False) if twins is None else twins()


def doo_sabin_subdivide(mesh, levels: int = 1) -> PolyMesh:
    """`levels` steps of Doo-Sabin; each closed level has F + E + V faces of the one before."""
    levels = check_level(levels)
    if levels == 0:
        return as_polymesh(mesh)
    for level, out in enumerate(doo_sabin_levels(mesh), start=1):
        if level == levels:
            return out
