"""Half-edge connectivity of polygon meshes, built with array operations, and mesh checks.

Every face corner c is the half-edge from face_indices[c] to the next corner's
vertex, so inner half-edges share the numbering of PolyMesh corners. Each edge
used by exactly one face gets a boundary half-edge (face -1) running the other
way; boundary half-edges are chained by `next` around the holes. One sort of the
edge keys gives everything: twins, edge -> faces and the boundary.

The checks report rather than raise: non-manifold edges (> 2 faces) and vertices
(faces around a vertex forming more than one fan), edges two faces traverse in the
same direction (inconsistent orientation), boundary edges and loops, connected
components, χ = V - E + F, genus, duplicated vertices and degenerate faces.
For a connected orientable surface with b boundary loops, χ = 2 - 2g - b.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .polymesh import PolyMesh, as_polymesh, corner_next

# a face whose Newell area vector is this small relative to its perimeter squared has no area
_DEGENERATE_AREA = 1e-12


@dataclass(eq=False)
class EdgeTable:
    """Unique undirected edges of a polygon mesh and which corners use them.

    edges (E, 2) sorted pairs in lexicographic order; corner_edge (C,) the edge from
    corner c to the next corner of its face; face_count (E,) how many face sides use
    each edge; `order` (C,) the corners grouped by edge, group e starting at start[e].
    """

    edges: np.ndarray
    corner_edge: np.ndarray
    face_count: np.ndarray
    order: np.ndarray
    start: np.ndarray

    @property
    def n_edges(self) -> int:
        return len(self.edges)


def edge_table(face_indices: np.ndarray, face_sizes: np.ndarray, n_vertices: int, nxt=None) -> EdgeTable:
    """Build the EdgeTable with one argsort of the (min, max) vertex pairs as int64 keys."""
    fi = np.asarray(face_indices, dtype=np.int64)
    if nxt is None:
        nxt = corner_next(np.asarray(face_sizes, dtype=np.int64))
    n = max(n_vertices, 1)
    b = fi[nxt]
    # key = min * V + max, built in place: this runs on every first subdivision level
    key = np.minimum(fi, b)
    key *= n
    np.maximum(fi, b, out=b)
    key += b
    del b
    order = np.argsort(key)
    sk = key[order]
    del key
    new = np.empty(len(sk), dtype=bool)
    if len(sk):
        new[0] = True
        np.not_equal(sk[1:], sk[:-1], out=new[1:])
    start = np.flatnonzero(new)
    rank = np.cumsum(new, dtype=np.int64)
    rank -= 1
    corner_edge = np.empty(len(fi), dtype=np.int64)
    corner_edge[order] = rank
    del rank, new
    uk = sk[start]
    del sk
    edges = np.empty((len(uk), 2), dtype=np.int64)
    np.floor_divide(uk, n, out=edges[:, 0])
    np.remainder(uk, n, out=edges[:, 1])
    face_count = np.diff(np.append(start, len(fi)))
    return EdgeTable(edges, corner_edge, face_count, order, start)


def connected_components(n: int, a, b) -> tuple[int, np.ndarray]:
    """Components of the graph on nodes 0..n-1 with edges (a[i], b[i]): (count, labels 0..count-1).

    Vectorized union-find in the style of Shiloach & Vishkin (1982): each round hooks
    every root onto the smallest root it touches, then pointer jumping flattens the
    trees; the number of roots per component at least halves per round, so the loop
    runs O(log n) times, each pass over all edges at once.
    """
    labels = np.arange(n, dtype=np.int64)
    a = np.asarray(a, dtype=np.int64).ravel()
    b = np.asarray(b, dtype=np.int64).ravel()
    while a.size:
        la, lb = labels[a], labels[b]
        live = la != lb
        if not live.any():
            break
        # an edge inside one tree stays inside it, so it can be dropped for good
        a, b, la, lb = a[live], b[live], la[live], lb[live]
        np.minimum.at(labels, np.maximum(la, lb), np.minimum(la, lb))
        while True:
            jumped = labels[labels]
            if np.array_equal(jumped, labels):
                break
            labels = jumped
    if n == 0:
        return 0, labels
    uniq, comp = np.unique(labels, return_inverse=True)
    return len(uniq), comp.reshape(-1)


class HalfEdgeMesh:
    """Half-edge arrays for a polygon mesh (TriMesh, PolyMesh or ObjMesh).

    Half-edges 0..C-1 are the face corners (h goes from origin[h] to target[h] inside
    face[h]); C..H-1 are boundary half-edges with face -1. twin[h] is -1 on
    non-manifold edges (> 2 faces) and on edges whose two faces run the same way.
    """

    def __init__(self, mesh):
        poly = as_polymesh(mesh)
        self.mesh: PolyMesh = poly
        self.n_vertices = poly.n_vertices
        self.n_faces = poly.n_faces
        c = poly.n_corners
        self.n_inner = c
        nxt, prv = poly.corner_next, poly.corner_prev
        et = edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices, nxt)
        self.table = et
        self.edges = et.edges
        self.edge_face_count = et.face_count

        origin = poly.face_indices
        target = origin[nxt]
        two = np.flatnonzero(et.face_count == 2)
        h1, h2 = et.order[et.start[two]], et.order[et.start[two] + 1]
        opposite = origin[h1] == target[h2]
        self.inconsistent_edges = two[~opposite]
        one = np.flatnonzero(et.face_count == 1)
        hb = et.order[et.start[one]]
        nb = len(one)
        bnd = c + np.arange(nb, dtype=np.int64)

        self.origin = np.concatenate([origin, target[hb]])
        self.target = np.concatenate([target, origin[hb]])
        self.face = np.concatenate([poly.corner_face, np.full(nb, -1, dtype=np.int64)])
        self.edge = np.concatenate([et.corner_edge, one])
        twin = np.full(c + nb, -1, dtype=np.int64)
        twin[h1[opposite]] = h2[opposite]
        twin[h2[opposite]] = h1[opposite]
        twin[hb] = bnd
        twin[bnd] = hb
        self.twin = twin

        # Chain boundary half-edges: the one after b leaves the vertex b arrives at.
        # At a manifold vertex there is exactly one; where several holes touch one
        # vertex (a non-manifold vertex) they are paired in sorted order.
        b_origin, b_target = self.origin[bnd], self.target[bnd]
        by_origin = np.argsort(b_origin, kind="stable")
        by_target = np.argsort(b_target, kind="stable")
        first_out = np.searchsorted(b_origin[by_origin], b_target)
        first_in = np.searchsorted(b_target[by_target], b_target)
        rank = np.empty(nb, dtype=np.int64)
        rank[by_target] = np.arange(nb) - first_in[by_target]
        pos = first_out + rank
        n_out = np.searchsorted(b_origin[by_origin], b_target, side="right") - first_out
        ok = rank < n_out
        b_next = np.full(nb, -1, dtype=np.int64)
        b_next[ok] = c + by_origin[pos[ok]]
        self.next = np.concatenate([nxt, b_next])
        self.prev = np.concatenate([prv, np.full(nb, -1, dtype=np.int64)])
        linked = self.next[bnd] >= 0
        self.prev[self.next[bnd][linked]] = bnd[linked]

    # -- sizes ---------------------------------------------------------------------------
    @property
    def n_halfedges(self) -> int:
        return len(self.origin)

    @property
    def n_edges(self) -> int:
        return len(self.edges)

    @property
    def boundary_halfedges(self) -> np.ndarray:
        return np.arange(self.n_inner, self.n_halfedges, dtype=np.int64)

    # -- adjacency queries ---------------------------------------------------------------
    def valence(self) -> np.ndarray:
        """(V,) number of edges at each vertex (0 for unreferenced vertices)."""
        return np.bincount(self.edges.ravel(), minlength=self.n_vertices)

    def vertex_neighbors(self) -> tuple[np.ndarray, np.ndarray]:
        """One-rings in CSR form: neighbors of v are indices[offsets[v]:offsets[v+1]], ascending."""
        e = self.edges
        src = np.concatenate([e[:, 0], e[:, 1]])
        dst = np.concatenate([e[:, 1], e[:, 0]])
        order = np.lexsort((dst, src))
        offsets = np.zeros(self.n_vertices + 1, dtype=np.int64)
        np.cumsum(np.bincount(src, minlength=self.n_vertices), out=offsets[1:])
        return offsets, dst[order]

    def edge_faces(self) -> np.ndarray:
        """(E, 2) the first two faces of each edge; -1 where an edge has fewer."""
        et = self.table
        out = np.full((self.n_edges, 2), -1, dtype=np.int64)
        face = self.mesh.corner_face
        out[:, 0] = face[et.order[et.start]]
        has2 = et.face_count >= 2
        out[has2, 1] = face[et.order[et.start[has2] + 1]]
        return out

    def boundary_vertex_mask(self) -> np.ndarray:
        mask = np.zeros(self.n_vertices, dtype=bool)
        mask[self.origin[self.n_inner :]] = True
        return mask

    def vertex_fans(self) -> np.ndarray:
        """(V,) number of fans (edge-connected groups of faces) around each vertex.

        Turning around a vertex, corner h is followed by twin(prev(h)) when the faces share
        a manifold, consistently oriented edge there. Each fan is then a cycle (an interior
        fan) or a chain (a fan with a boundary), and pointer doubling labels it in
        O(log valence) array passes: a cycle by its smallest corner, a chain by its end.
        """
        c = self.n_inner
        if c == 0:
            return np.zeros(self.n_vertices, dtype=np.int64)
        h = np.arange(c, dtype=np.int64)
        turn = self.twin[self.prev[h]]
        end = (turn < 0) | (turn >= c)
        turn[end] = h[end]  # chain ends point at themselves
        label, jump = h.copy(), turn
        longest = int(np.bincount(self.origin[:c]).max())
        for _ in range(max(longest - 1, 1).bit_length() + 1):
            np.minimum(label, label[jump], out=label)
            jump = jump[jump]
        label = np.where(end[jump], jump, label)
        key = np.unique(self.origin[:c] * c + label)
        return np.bincount(key // c, minlength=self.n_vertices)

    def boundary_loop_labels(self) -> tuple[int, np.ndarray]:
        """(number of boundary loops, loop label of each boundary half-edge)."""
        c, nb = self.n_inner, self.n_halfedges - self.n_inner
        nxt = self.next[c:]
        ok = nxt >= 0
        return connected_components(nb, np.arange(nb)[ok], nxt[ok] - c)

    def boundary_loops(self) -> list[np.ndarray]:
        """Each boundary loop as its vertex indices in order (holes are traversed clockwise seen
        from outside, opposite to the faces). Follows `next` one step at a time, which is
        sequential by nature; meant for display and tests, not for hot paths."""
        c = self.n_inner
        seen = np.zeros(self.n_halfedges, dtype=bool)
        loops = []
        nxt, origin = self.next.tolist(), self.origin.tolist()
        for b in range(c, self.n_halfedges):
            if seen[b]:
                continue
            loop, h = [], b
            while h >= 0 and not seen[h]:
                seen[h] = True
                loop.append(origin[h])
                h = nxt[h]
            loops.append(np.array(loop, dtype=np.int64))
        return loops


@dataclass
class MeshStats:
    """What `mesh_stats` finds; arrays list the offending elements, counts are ints."""

    n_vertices: int
    n_edges: int
    n_faces: int
    euler_characteristic: int
    n_components: int
    n_boundary_edges: int
    n_boundary_loops: int
    genus: int | None  # sum over components; None when some component is not an oriented manifold
    component_genus: list
    is_closed: bool
    is_manifold: bool
    is_consistently_oriented: bool
    non_manifold_edges: np.ndarray
    non_manifold_vertices: np.ndarray
    inconsistent_edges: np.ndarray
    duplicated_vertices: np.ndarray  # (k, 2): vertex j repeats the position of vertex i < j
    degenerate_faces: np.ndarray
    unreferenced_vertices: np.ndarray
    extraordinary_vertices: np.ndarray
    regular_valence: tuple  # (interior, boundary)
    valence_histogram: dict = field(default_factory=dict)
    face_size_histogram: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """Plain numbers for a stats panel."""
        return {
            "V": self.n_vertices,
            "E": self.n_edges,
            "F": self.n_faces,
            "χ": self.euler_characteristic,
            "genus": self.genus,
            "components": self.n_components,
            "boundary edges": self.n_boundary_edges,
            "boundary loops": self.n_boundary_loops,
            "non-manifold edges": len(self.non_manifold_edges),
            "non-manifold vertices": len(self.non_manifold_vertices),
            "inconsistent edges": len(self.inconsistent_edges),
            "duplicated vertices": len(self.duplicated_vertices),
            "degenerate faces": len(self.degenerate_faces),
            "unreferenced vertices": len(self.unreferenced_vertices),
            "extraordinary vertices": len(self.extraordinary_vertices),
            "valences": dict(self.valence_histogram),
            "face sizes": dict(self.face_size_histogram),
        }


def _duplicated_vertices(p: np.ndarray) -> np.ndarray:
    if len(p) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    # + 0.0 turns -0.0 into 0.0, so rows compare by value and not by bit pattern
    _, first, inverse = np.unique(p + 0.0, axis=0, return_index=True, return_inverse=True)
    rep = first[inverse.reshape(-1)]
    dup = np.flatnonzero(rep != np.arange(len(p)))
    return np.stack([rep[dup], dup], axis=1)


def _degenerate_faces(poly: PolyMesh) -> np.ndarray:
    if poly.n_faces == 0:
        return np.zeros(0, dtype=np.int64)
    fi, cf = poly.face_indices, poly.corner_face
    # a repeated vertex: next to itself (all a triangle can do), or anywhere in a bigger face
    repeated = cf[fi == fi[poly.corner_next]]
    big = np.flatnonzero(poly.face_sizes[cf] > 3)
    if big.size:
        key = cf[big] * max(poly.n_vertices, 1) + fi[big]
        key.sort()
        repeated = np.concatenate([repeated, key[1:][key[1:] == key[:-1]] // max(poly.n_vertices, 1)])
    if poly.is_triangles:
        t = poly.positions[fi.reshape(-1, 3)]
        e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
        nv = np.cross(e1, e2)
        perim = np.linalg.norm(e1, axis=1) + np.linalg.norm(e2, axis=1) + np.linalg.norm(e2 - e1, axis=1)
    else:
        # Newell's area vector: sum of p_i x p_{i+1}, |.| = 2 * area for planar polygons
        p, q = poly.positions[fi], poly.positions[fi[poly.corner_next]]
        cross = np.cross(p, q)
        nv = np.stack([np.bincount(cf, weights=cross[:, k], minlength=poly.n_faces) for k in range(3)], 1)
        perim = np.bincount(cf, weights=np.linalg.norm(q - p, axis=1), minlength=poly.n_faces)
    flat = np.linalg.norm(nv, axis=1) <= _DEGENERATE_AREA * perim**2
    return np.union1d(repeated, np.flatnonzero(flat)).astype(np.int64)


def mesh_stats(mesh) -> MeshStats:
    """Counts and checks for the stats panel; reports problems instead of raising."""
    he = mesh if isinstance(mesh, HalfEdgeMesh) else HalfEdgeMesh(mesh)
    poly = he.mesh
    v, e, f = he.n_vertices, he.n_edges, he.n_faces
    val = he.valence()
    referenced = np.zeros(v, dtype=bool)
    referenced[poly.face_indices] = True

    non_manifold_e = np.flatnonzero(he.edge_face_count > 2)
    fans = he.vertex_fans()
    non_manifold_v = np.flatnonzero(fans > 1)
    n_boundary_edges = int(np.count_nonzero(he.edge_face_count == 1))
    n_loops, loop_label = he.boundary_loop_labels()

    _, vlabel = connected_components(v, he.edges[:, 0], he.edges[:, 1])
    comp_ids, comp_of_vertex = np.unique(vlabel[referenced], return_inverse=True)
    n_comp = len(comp_ids)
    # χ and boundary loops per component, to get each component's genus
    remap = np.full(v, -1, dtype=np.int64)
    remap[referenced] = comp_of_vertex.reshape(-1)
    vc = np.bincount(remap[referenced], minlength=n_comp)
    ec = np.bincount(remap[he.edges[:, 0]], minlength=n_comp) if e else np.zeros(n_comp, int)
    first_corner = poly.face_offsets[:-1]
    fc = np.bincount(remap[poly.face_indices[first_corner]], minlength=n_comp) if f else np.zeros(n_comp, int)
    bc = np.zeros(n_comp, dtype=np.int64)
    if n_loops:
        loop_vertex = np.zeros(n_loops, dtype=np.int64)
        loop_vertex[loop_label] = he.origin[he.n_inner :]
        bc = np.bincount(remap[loop_vertex], minlength=n_comp)
    chi_c = vc - ec + fc
    # a component is a surface we can give a genus to when it is an oriented 2-manifold
    bad = np.zeros(n_comp, dtype=bool)
    for elements in (he.edges[non_manifold_e, 0], non_manifold_v, he.edges[he.inconsistent_edges, 0]):
        bad[remap[elements]] = True
    twice_g = 2 - chi_c - bc
    comp_genus = [None if bad[i] or twice_g[i] % 2 else int(twice_g[i] // 2) for i in range(n_comp)]
    genus = None if any(g is None for g in comp_genus) else int(sum(comp_genus))

    tri_only = poly.n_faces > 0 and poly.is_triangles
    reg = (6, 4) if tri_only else (4, 3)
    on_boundary = he.boundary_vertex_mask()
    expected = np.where(on_boundary, reg[1], reg[0])
    extraordinary = np.flatnonzero(referenced & (fans <= 1) & (val != expected))
    vals, counts = np.unique(val[referenced], return_counts=True)

    return MeshStats(
        n_vertices=v,
        n_edges=e,
        n_faces=f,
        euler_characteristic=v - e + f,
        n_components=n_comp,
        n_boundary_edges=n_boundary_edges,
        n_boundary_loops=n_loops,
        genus=genus,
        component_genus=comp_genus,
        is_closed=n_boundary_edges == 0,
        is_manifold=len(non_manifold_e) == 0 and len(non_manifold_v) == 0,
        is_consistently_oriented=len(he.inconsistent_edges) == 0,
        non_manifold_edges=he.edges[non_manifold_e],
        non_manifold_vertices=non_manifold_v,
        inconsistent_edges=he.edges[he.inconsistent_edges],
        duplicated_vertices=_duplicated_vertices(poly.positions),
        degenerate_faces=_degenerate_faces(poly),
        unreferenced_vertices=np.flatnonzero(~referenced),
        extraordinary_vertices=extraordinary,
        regular_valence=reg,
        valence_histogram={int(a): int(b) for a, b in zip(vals, counts)},
        face_size_histogram=poly.face_size_histogram(),
    )
