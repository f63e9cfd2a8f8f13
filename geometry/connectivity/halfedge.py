"""Half-edge connectivity of polygon meshes, built with array operations: twins, vertex fans,
boundary loops.

Every face corner c is the half-edge from face_indices[c] to the next corner's vertex, so
inner half-edges share the numbering of PolyMesh corners. Each edge used by exactly one face
gets a boundary half-edge (face -1) running the other way. One sort of the edge keys
(edges.edge_table) gives everything else.

Fans and boundary loops are found without trusting the faces' orientation, so a file whose
faces disagree on orientation still gets the right answers (a square of two triangles, one
flipped, has one boundary loop and no non-manifold vertex): the faces around a vertex form a
fan where they share edges, whichever way each face runs them; a boundary loop passes through
a vertex from one end of a fan to its other end.
"""

from __future__ import annotations

import numpy as np

from ..polymesh import PolyMesh, as_polymesh
from .components import connected_components, index_dtype, root_labels
from .edges import EdgeTable, edge_table, face_adjacency, same_direction
from .rings import CSR, one_rings, valence


def fan_labels(face_indices: np.ndarray, nxt: np.ndarray, table: EdgeTable) -> np.ndarray:
    """(C,) for each corner the smallest corner of its fan (faces around a vertex connected
    through shared edges, of any orientation and any number of faces).

    Two corners c1, c2 on edge {x, y} link the corner of face(c2) at x with c1 (c1 starts at x),
    and likewise at y; a vectorized union-find over those links labels the fans.
    """
    c1, c2 = table.corner_pairs()
    same = face_indices[c1] == face_indices[c2]
    n2 = nxt[c2]
    dt = index_dtype(len(face_indices))
    a = np.concatenate([c1, nxt[c1]], dtype=dt, casting="unsafe")
    # with c1: the corner of face(c2) at origin(c1); with next(c1): the one at target(c1)
    b = np.concatenate([np.where(same, c2, n2), np.where(same, n2, c2)], dtype=dt, casting="unsafe")
    del c1, c2, same, n2
    return root_labels(len(face_indices), a, b)


def count_fans(face_indices: np.ndarray, labels: np.ndarray, n_vertices: int) -> np.ndarray:
    """(V,) how many fans meet at each vertex (0 where no face uses it)."""
    roots = np.flatnonzero(labels == np.arange(len(labels)))
    return np.bincount(face_indices[roots], minlength=n_vertices)


def boundary_slots(face_indices, nxt, table: EdgeTable, labels):
    """Pair the ends of boundary edges through the fans they bound.

    Returns (corner (B,) of each boundary edge, partner (2B,)): slot s < B is boundary edge s at
    its corner's vertex, slot B + s the same edge at the next corner's vertex; partner[s] is the
    slot of the other boundary edge that ends the same fan there, or -1. A fan with more than
    two boundary ends (around an edge of three or more faces) pairs them in edge order.
    """
    one = np.flatnonzero(table.face_count == 1)
    corner = table.order[table.start[one]]
    nb = len(corner)
    fan = np.concatenate([labels[corner], labels[nxt[corner]]])
    order = np.argsort(fan, kind="stable")
    f = fan[order]
    first = np.searchsorted(f, f)
    rank = np.arange(2 * nb) - first
    size = np.searchsorted(f, f, side="right") - first
    partner = np.full(2 * nb, -1, dtype=np.int64)
    up = (rank % 2 == 0) & (rank + 1 < size)
    i = np.flatnonzero(up)
    partner[order[i]] = order[i + 1]
    partner[order[i + 1]] = order[i]
    return corner, partner


class HalfEdgeMesh:
    """Half-edge arrays for a polygon mesh (TriMesh, PolyMesh or ObjMesh).

    Half-edges 0..C-1 are the face corners (h goes from origin[h] to target[h] inside
    face[h]); C..H-1 are boundary half-edges with face -1. twin[h] is -1 on
    non-manifold edges (> 2 faces) and on edges whose two faces run the same way
    (`inconsistent_edges`); `next` of a boundary half-edge is -1 where the boundary
    continues through such a disagreement.
    """

    def __init__(self, mesh):
        poly = as_polymesh(mesh)
        self.mesh: PolyMesh = poly
        self.n_vertices = poly.n_vertices
        self.n_faces = poly.n_faces
        c = poly.n_corners
        self.n_inner = c
        nxt, prv = poly.corner_next, poly.corner_prev
        fi = poly.face_indices
        et = edge_table(fi, poly.face_sizes, poly.n_vertices, nxt)
        self.table = et
        self.edges = et.edges
        self.edge_face_count = et.face_count
        self.inconsistent_edges = same_direction(et, fi)
        self.fan = fan_labels(fi, nxt, et)
        b_corner, partner = boundary_slots(fi, nxt, et, self.fan)
        self._b_partner = partner
        nb = len(b_corner)
        bnd = c + np.arange(nb, dtype=np.int64)

        target = fi[nxt]
        self.origin = np.concatenate([fi, target[b_corner]])
        self.target = np.concatenate([target, fi[b_corner]])
        self.face = np.concatenate([poly.corner_face, np.full(nb, -1, dtype=np.int64)])
        self.edge = np.concatenate([et.corner_edge, et.corner_edge[b_corner]])
        h1, h2 = et.first_two()
        two = np.flatnonzero(et.face_count == 2)
        opposite = np.setdiff1d(two, self.inconsistent_edges, assume_unique=True)
        twin = np.full(c + nb, -1, dtype=np.int64)
        twin[h1[opposite]] = h2[opposite]
        twin[h2[opposite]] = h1[opposite]
        twin[b_corner] = bnd
        twin[bnd] = b_corner
        self.twin = twin

        # Boundary half-edge s arrives at the vertex of its corner (slot s); the boundary goes on
        # along the fan's other boundary edge, as a half-edge leaving there when that edge's
        # slot is its far end (slot >= nb): the faces on both agree on orientation.
        p = partner[:nb]
        b_next = np.where(p >= nb, c + p - nb, -1)
        self.next = np.concatenate([nxt, b_next])
        self.prev = np.concatenate([prv, np.full(nb, -1, dtype=np.int64)])
        linked = b_next >= 0
        self.prev[b_next[linked]] = bnd[linked]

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
        return valence(self.edges[:, 0], self.edges[:, 1], self.n_vertices)

    def vertex_neighbors(self) -> CSR:
        """One-rings in CSR form: neighbors of v are indices[offsets[v]:offsets[v+1]], ascending."""
        return one_rings(self.edges, self.n_vertices)

    def edge_faces(self) -> np.ndarray:
        """(E, 2) the first two faces of each edge; -1 where an edge has fewer."""
        return self.table.edge_faces(self.mesh.corner_face)

    def face_adjacency(self) -> np.ndarray:
        """(K, 2) face pairs sharing an edge (see edges.face_adjacency)."""
        return face_adjacency(self.table, self.mesh.face_sizes)

    def boundary_vertex_mask(self) -> np.ndarray:
        mask = np.zeros(self.n_vertices, dtype=bool)
        mask[self.origin[self.n_inner :]] = True
        return mask

    def vertex_fans(self) -> np.ndarray:
        """(V,) number of fans (faces connected through shared edges) around each vertex."""
        return count_fans(self.mesh.face_indices, self.fan, self.n_vertices)

    def boundary_loop_labels(self) -> tuple[int, np.ndarray]:
        """(number of boundary loops, loop label of each boundary half-edge)."""
        nb = self.n_halfedges - self.n_inner
        s = np.flatnonzero(self._b_partner >= 0)
        return connected_components(nb, s % max(nb, 1), self._b_partner[s] % max(nb, 1))

    def boundary_loops(self) -> list[np.ndarray]:
        """Each boundary loop as its vertex indices in order (holes are traversed clockwise seen
        from outside, opposite to the faces, where the faces agree on orientation). Walks one
        edge at a time, which is sequential by nature; meant for display and tests."""
        nb = self.n_halfedges - self.n_inner
        vertex = np.concatenate([self.target[self.n_inner :], self.origin[self.n_inner :]]).tolist()
        partner = self._b_partner.tolist()
        seen = [False] * nb
        loops = []
        for start in range(nb):
            if seen[start]:
                continue
            loop, slot = [], start + nb  # enter edge `start` at the far end of its corner
            while True:
                e = slot % nb
                if seen[e]:
                    break
                seen[e] = True
                loop.append(vertex[slot])
                exit_slot = slot - nb if slot >= nb else slot + nb
                slot = partner[exit_slot]
                if slot < 0:
                    break
            loops.append(np.array(loop, dtype=np.int64))
        return loops
