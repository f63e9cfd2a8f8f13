"""Edge collapse for triangle meshes, in batches: the link condition, independent sets, and the
collapse itself, so that simplification can remove many edges per pass and rebuild the
connectivity once per pass instead of editing it in place.

Collapsing edge (a, b) merges b into a and removes the one or two triangles on the edge. It
keeps a manifold mesh manifold (and its topology) exactly when the link condition holds (Dey,
Edelsbrunner, Guha & Nekhayev 1999): the links of a and b meet only in the link of the edge,
Lk(a) ∩ Lk(b) = Lk(ab). For a triangle mesh that is three tests:
- a and b have as many common neighbours as the edge has triangles (the opposite vertices);
- no edge lies in both links: the opposite vertices c, d of an interior edge do not form
  triangles (a, c, d) and (b, c, d), which would collapse onto one another (a tetrahedron);
- an interior edge does not join two boundary vertices (that would pinch the surface).

Collapses whose neighbourhoods do not touch do not change each other's link condition, so a
pass collapses an independent set of edges, grown in rounds of local minima: edges cheaper than
every candidate near them (Luby 1986's selection, with cost as the priority).
"""

from __future__ import annotations

import numpy as np

from .corners import tri_next
from .edges import EdgeTable, edge_keys, edge_table
from .rings import one_rings


def _pairs_within_rows(offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All index pairs (i, j), i < j, of entries in the same CSR row."""
    n = int(offsets[-1])
    row_end = np.repeat(offsets[1:], np.diff(offsets))
    later = row_end - np.arange(n) - 1
    first = np.repeat(np.arange(n, dtype=np.int64), later)
    start = np.cumsum(later) - later
    second = first + (np.arange(len(first)) - np.repeat(start, later)) + 1
    return first, second


def _triangle_keys(faces: np.ndarray, n: int) -> np.ndarray:
    s = np.sort(faces, axis=1).astype(np.int64)
    return np.unique((s[:, 0] * n + s[:, 1]) * n + s[:, 2])


def _contains(sorted_keys: np.ndarray, keys: np.ndarray) -> np.ndarray:
    at = np.minimum(np.searchsorted(sorted_keys, keys), max(len(sorted_keys) - 1, 0))
    return (sorted_keys[at] == keys) if len(sorted_keys) else np.zeros(len(keys), dtype=bool)


def link_condition(faces: np.ndarray, n_vertices: int, table: EdgeTable | None = None) -> np.ndarray:
    """(E,) True where collapsing the edge keeps the mesh's topology (see the module docstring).
    Edges are numbered as in edge_table(faces); edges of more than two faces are never safe."""
    faces = np.asarray(faces, dtype=np.int64)
    f = len(faces)
    if table is None:
        table = edge_table(faces.reshape(-1), np.full(f, 3), n_vertices, tri_next(f))
    edges, count = table.edges, table.face_count
    n = max(n_vertices, 1)
    keys = edge_keys(edges[:, 0], edges[:, 1], n)  # ascending: edges are in key order

    # common neighbours: every pair of neighbours (u, w) of a vertex c that is itself an edge
    # gains the common neighbour c
    rings = one_rings(edges, n_vertices)
    i, j = _pairs_within_rows(rings.offsets)
    pair = edge_keys(rings.indices[i], rings.indices[j], n)
    at = np.searchsorted(keys, pair)
    hit = _contains(keys, pair)
    common = np.bincount(at[hit], minlength=len(edges))
    ok = (common == count) & (count <= 2)

    # the opposite vertices of each edge's triangles, from the corners that run along it
    c1, c2 = table.first_two()
    flat = faces.reshape(-1)
    nxt = tri_next(f)
    opp1 = flat[nxt[nxt[c1]]]
    two = count == 2
    opp2 = np.where(two, flat[nxt[nxt[np.where(two, c2, 0)]]], -1)
    tri = _triangle_keys(faces, n)
    a, b = edges[:, 0], edges[:, 1]
    w = np.flatnonzero(two)
    acd = np.sort(np.stack([a[w], opp1[w], opp2[w]], 1), 1)
    bcd = np.sort(np.stack([b[w], opp1[w], opp2[w]], 1), 1)
    both = _contains(tri, (acd[:, 0] * n + acd[:, 1]) * n + acd[:, 2]) & _contains(
        tri, (bcd[:, 0] * n + bcd[:, 1]) * n + bcd[:, 2])
    ok[w[both]] = False

    on_boundary = np.zeros(n_vertices, dtype=bool)
    on_boundary[edges[count == 1].ravel()] = True
    ok &= ~(two & on_boundary[a] & on_boundary[b])
    return ok


def _local_minima(edges, cand, rank, n_vertices):
    big = np.iinfo(np.int64).max
    at_vertex = np.full(n_vertices, big, dtype=np.int64)
    np.minimum.at(at_vertex, edges[cand, 0], rank[cand])
    np.minimum.at(at_vertex, edges[cand, 1], rank[cand])
    near = at_vertex.copy()  # the smallest rank at the vertex or at any of its neighbours
    np.minimum.at(near, edges[:, 0], at_vertex[edges[:, 1]])
    np.minimum.at(near, edges[:, 1], at_vertex[edges[:, 0]])
    e = edges[cand]
    return cand[rank[cand] == np.minimum(near[e[:, 0]], near[e[:, 1]])]


def independent_edges(edges: np.ndarray, candidates: np.ndarray, cost: np.ndarray, n_vertices: int) -> np.ndarray:
    """A maximal set of candidate edges no two of which share a vertex or have adjacent
    endpoints, cheapest first: each round takes the edges cheapest among the candidates near
    them (ties by id), then drops the candidates next to those. Returns edge ids."""
    cand = np.asarray(candidates, dtype=np.int64)
    chosen = []
    # rank: position in (cost, id) order, so that ties cannot select two neighbours
    rank = np.full(len(edges), np.iinfo(np.int64).max, dtype=np.int64)
    rank[cand[np.lexsort((cand, cost[cand]))]] = np.arange(len(cand))
    blocked = np.zeros(n_vertices, dtype=bool)
    while cand.size:
        pick = _local_minima(edges, cand, rank, n_vertices)
        chosen.append(pick)
        hit = np.zeros(n_vertices, dtype=bool)
        hit[edges[pick].ravel()] = True
        blocked |= hit
        blocked[edges[hit[edges[:, 0]], 1]] = True
        blocked[edges[hit[edges[:, 1]], 0]] = True
        cand = cand[~(blocked[edges[cand, 0]] | blocked[edges[cand, 1]])]
    return np.concatenate(chosen) if chosen else cand


def collapse_edges(faces: np.ndarray, n_vertices: int, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Collapse each (a, b) of `edges` (an independent set) by merging b into a: (faces without
    the triangles that vanish, vertex map (V,) old vertex -> the vertex it became)."""
    vmap = np.arange(n_vertices, dtype=np.int64)
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    vmap[edges[:, 1]] = edges[:, 0]
    out = vmap[np.asarray(faces, dtype=np.int64)]
    keep = (out[:, 0] != out[:, 1]) & (out[:, 1] != out[:, 2]) & (out[:, 0] != out[:, 2])
    return out[keep], vmap
