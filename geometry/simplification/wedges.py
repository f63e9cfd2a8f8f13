"""Per-corner attributes (UVs, normals) carried through the collapses, seams kept: wedges.

An OBJ file gives each face corner its own texture coordinate or normal (`f v/vt/vn`); a vertex
on a UV seam or a crease has several of them, one per side, Hoppe 1999's *wedges*. Averaging
them across the seam would smear the texture, so each corner keeps the wedge of its side.

The rule (interpolation, done once after the collapses, which never see the values):

- an output vertex v stands for the input vertices collapsed into it (the record's merge
  chains); its *neighbourhood* is the input faces around them;
- an output corner belongs to an output face, which is an input face with moved corners (the
  loops never create faces); its *side* is the part of v's neighbourhood reachable from that
  face across edges that are not seams (both ends carry the same attribute values on both
  faces);
- the corner's value is the input attribute interpolated, by barycentric coordinates, at the
  point of its side nearest v's new position (Ericson 2005, §5.1.5, for the nearest point).

So a linear attribute on a flat part is carried exactly (linear precision: the new position
lies in the neighbourhood's plane), and the two sides of a seam never mix. Corners of one
vertex on one side get the same value, so they share one output wedge. This is interpolation,
not Garland & Heckbert 1998's attribute quadrics: the values do not steer the collapses (the
course can check interpolation by hand). Only the seams do, for QEM: they get penalty planes
as boundaries do (seam_edges; `seam_weight=0` gives the mesh made without attributes), so a
chart's faces do not spread over its neighbour's and leave their uvs clamped at the seam.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from ..errors import GeometryError


def check_corner_attributes(corner_attributes, faces: np.ndarray) -> dict:
    """{name: (values (K, d) float64, index (F, 3) int64, penalty)}, checked against the mesh's faces.
    An attribute is (values, index), or (values, index, False) where its seams need no penalty
    planes: a split normal marks a crease the faces' own planes already keep, and a file that
    splits every normal (flat shading) would otherwise pin every edge."""
    out = {}
    for name, pair in (corner_attributes or {}).items():
        try:
            values, index, *penalty = pair
            [penalty] = penalty or [True]
        except (TypeError, ValueError):
            raise GeometryError(f"corner attribute {name!r} must be a pair (values (K, d), index (F, 3) into "
                                "values), or that and False for seams without penalty planes") from None
        values = np.array(values, dtype=np.float64)
        if values.ndim == 1:
            values = values[:, None]
        index = np.asarray(index)
        if values.ndim != 2 or index.shape != faces.shape or not np.issubdtype(index.dtype, np.integer):
            raise GeometryError(f"corner attribute {name!r}: values must be (K, d) and index an integer array "
                                f"shaped like the faces {faces.shape}, got {values.shape} and {index.shape}")
        if index.size and (index.min() < 0 or index.max() >= len(values)):
            bad = int(np.flatnonzero((index.reshape(-1) < 0) | (index.reshape(-1) >= len(values)))[0])
            raise GeometryError(f"corner attribute {name!r}: corner {bad} (face {bad // 3}) names value "
                                f"{int(index.reshape(-1)[bad])}, valid 0..{len(values) - 1}")
        out[name] = (values, index.astype(np.int64), bool(penalty))
    return out


def representatives(n_vertices: int, kept: np.ndarray, removed: np.ndarray) -> np.ndarray:
    """(V,) the vertex each input vertex ended in: removed[s] was merged into kept[s]."""
    parent = np.arange(n_vertices)
    parent[removed] = kept
    rep = parent
    while True:  # pointer doubling: log of the longest merge chain passes
        nxt = rep[rep]
        if np.array_equal(nxt, rep):
            return rep
        rep = nxt


def _across(faces: np.ndarray):
    """((F, 3) face g and (F, 3) corner d such that edge c of face f (corner c to c + 1) is edge d
    of g run the other way; (F, 3) whether there is such a face: not at a boundary)."""
    nv = int(faces.max()) + 1
    a, b = faces, np.roll(faces, -1, axis=1)
    key = (a * nv + b).reshape(-1)
    order = np.argsort(key, kind="stable")
    want = (b * nv + a).reshape(-1)
    other = order[np.minimum(np.searchsorted(key[order], want), len(key) - 1)]
    found = key[other] == want
    g, d = np.divmod(other, 3)
    return g.reshape(faces.shape), d.reshape(faces.shape), found.reshape(faces.shape)


class Chart(NamedTuple):
    """A corner attribute with its charts: values (K, d), index (F, 3) into them, twin (F, 3)
    the face across each edge where both faces carry the same values at both ends (-1 at a
    boundary or a seam), seam (F, 3) whether the edge is a seam (an interior edge that is not),
    penalty whether QEM keeps its seams by penalty planes (seam_edges)."""

    values: np.ndarray
    index: np.ndarray
    twin: np.ndarray
    seam: np.ndarray
    penalty: bool = True


def charts(faces: np.ndarray, attributes: dict) -> dict:
    """{name: Chart} of checked (values, index) pairs; the faces' adjacency is found once."""
    if not attributes:
        return {}
    g, d, found = _across(faces)
    out = {}
    for name, (values, index, penalty) in attributes.items():
        _, canon = np.unique(values, axis=0, return_inverse=True)
        k = canon.reshape(-1)[index]  # equal values, equal ids: a file may repeat a vt
        # edge c of f meets edge d of g: corner c of f is corner d + 1 of g, corner c + 1 is corner d
        same = found & (k == k[g, (d + 1) % 3]) & (np.roll(k, -1, axis=1) == k[g, d])
        out[name] = Chart(values, index, np.where(same, g, -1), found & ~same, penalty)
    return out


def seam_edges(faces: np.ndarray, attributes: dict) -> tuple[np.ndarray, np.ndarray]:
    """((S, 2) vertex pairs, (S,) face): the seam edges of any of the corner attributes (charts
    of them) that ask for penalty planes, once from each side. QEM gives them penalty planes as
    it does boundaries (Hoppe 1999 keeps discontinuities so), so a seam stays where its two charts
    meet instead of one chart's faces spreading over the other."""
    seam = np.zeros(faces.shape, dtype=bool)
    for chart in attributes.values():
        if chart.penalty:
            seam |= chart.seam
    f, c = np.nonzero(seam)
    return np.column_stack([faces[f, c], faces[f, (c + 1) % 3]]).astype(np.int32), f.astype(np.int32)


@njit(cache=True)
def _nearest_barycentric(px, py, pz, P, F, g):
    """(squared distance, barycentric coordinates) of the point of input face g nearest p
    (Ericson 2005, ClosestPtPointTriangle, by the Voronoi regions of the corners and edges)."""
    i, j, k = F[g, 0], F[g, 1], F[g, 2]
    abx, aby, abz = P[j, 0] - P[i, 0], P[j, 1] - P[i, 1], P[j, 2] - P[i, 2]
    acx, acy, acz = P[k, 0] - P[i, 0], P[k, 1] - P[i, 1], P[k, 2] - P[i, 2]
    apx, apy, apz = px - P[i, 0], py - P[i, 1], pz - P[i, 2]
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    bpx, bpy, bpz = px - P[j, 0], py - P[j, 1], pz - P[j, 2]
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    cpx, cpy, cpz = px - P[k, 0], py - P[k, 1], pz - P[k, 2]
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    if d1 <= 0 and d2 <= 0:
        u, v, w = 1.0, 0.0, 0.0
    elif d3 >= 0 and d4 <= d3:
        u, v, w = 0.0, 1.0, 0.0
    elif vc <= 0 and d1 >= 0 and d3 <= 0:
        t = d1 / (d1 - d3)
        u, v, w = 1.0 - t, t, 0.0
    elif d6 >= 0 and d5 <= d6:
        u, v, w = 0.0, 0.0, 1.0
    elif vb <= 0 and d2 >= 0 and d6 <= 0:
        t = d2 / (d2 - d6)
        u, v, w = 1.0 - t, 0.0, t
    elif va <= 0 and d4 - d3 >= 0 and d5 - d6 >= 0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        u, v, w = 0.0, 1.0 - t, t
    else:
        den = va + vb + vc
        if den == 0.0:  # a face without area: its first corner
            u, v, w = 1.0, 0.0, 0.0
        else:
            v, w = vb / den, vc / den
            u = 1.0 - v - w
    qx = u * P[i, 0] + v * P[j, 0] + w * P[k, 0]
    qy = u * P[i, 1] + v * P[j, 1] + w * P[k, 1]
    qz = u * P[i, 2] + v * P[j, 2] + w * P[k, 2]
    return (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2, u, v, w


@njit(cache=True)
def _carry(P0, F0, A, index, twin, alive, out_faces, out_pos, nb_start, nb_faces):
    """(F' * 3, d) the value of every output corner (see the module docstring)."""
    nf = len(F0)
    d = A.shape[1]
    out = np.empty((3 * len(alive), d))
    in_nb = np.full(nf, -1, np.int64)  # = v while face is in v's neighbourhood
    on_side = np.full(nf, -1, np.int64)  # = corner id while face is on that corner's side
    stack = np.empty(nf, np.int64)
    for j in range(len(alive)):
        f = alive[j]
        for c in range(3):
            v = out_faces[j, c]
            for t in range(nb_start[v], nb_start[v + 1]):
                in_nb[nb_faces[t]] = v
            corner = 3 * j + c
            n = 1
            stack[0] = f
            on_side[f] = corner
            while n:  # the faces of v's neighbourhood reachable from f across no seam
                n -= 1
                g = stack[n]
                for e in range(3):
                    h = twin[g, e]
                    if h >= 0 and in_nb[h] == v and on_side[h] != corner:
                        on_side[h] = corner
                        stack[n] = h
                        n += 1
            best, bg, bu, bv, bw = np.inf, -1, 0.0, 0.0, 0.0
            px, py, pz = out_pos[v, 0], out_pos[v, 1], out_pos[v, 2]
            for t in range(nb_start[v], nb_start[v + 1]):  # in face order: ties go the same way for every corner
                g = nb_faces[t]
                if on_side[g] != corner:
                    continue
                dd, u, bv_, w = _nearest_barycentric(px, py, pz, P0, F0, g)
                if dd < best:
                    best, bg, bu, bv, bw = dd, g, u, bv_, w
            for k in range(d):
                out[corner, k] = bu * A[index[bg, 0], k] + bv * A[index[bg, 1], k] + bw * A[index[bg, 2], k]
            for t in range(nb_start[v], nb_start[v + 1]):
                in_nb[nb_faces[t]] = -1
    return out


def carry_corner_attributes(positions0: np.ndarray, faces0: np.ndarray, rep: np.ndarray, out_of: np.ndarray,
                            alive: np.ndarray, out_positions: np.ndarray, out_faces: np.ndarray,
                            attributes: dict) -> dict:
    """{name: (values (W, d), index (F', 3))} for the output mesh from {name: Chart} of the input
    (charts): `rep` maps input vertices to the vertex they ended in, `out_of` such a vertex to
    its output number, `alive` the input face of each output face."""
    if not attributes:
        return {}
    nv_out = len(out_positions)
    owner = out_of[rep[faces0]].reshape(-1)  # output vertex of each input corner
    pairs = np.unique(owner * len(faces0) + np.repeat(np.arange(len(faces0)), 3))
    v_of, nb_faces = np.divmod(pairs, len(faces0))
    nb_start = np.searchsorted(v_of, np.arange(nv_out + 1))
    corner_vertex = out_faces.reshape(-1)
    carried = {}
    for name, (values, index, twin, *_) in attributes.items():
        per_corner = _carry(positions0, faces0, values, index, twin, alive, out_faces, out_positions, nb_start,
                            nb_faces)
        # corners of one vertex with one value share a wedge
        key = np.column_stack([corner_vertex.astype(np.float64), per_corner])
        wedges, inverse = np.unique(key, axis=0, return_inverse=True)
        carried[name] = (wedges[:, 1:], inverse.reshape(out_faces.shape))
    return carried


def wedge_vertices(index: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(W,) the mesh vertex of each wedge of a carried attribute's index (for drawing: one drawn
    vertex per wedge)."""
    out = np.full(int(index.max()) + 1 if index.size else 0, -1, dtype=np.int64)
    out[index.reshape(-1)] = faces.reshape(-1)
    return out
