"""Undirected edges of a polygon mesh: the edge key, unique edges, and the face -> edge map.

An undirected edge {a, b} is the integer key min(a, b)·V + max(a, b); one sort of the keys of
all face sides numbers the edges in lexicographic order and groups the corners that use each
edge (the grouping pmp-library's SurfaceMesh and trimesh's `grouping` also build). Everything
that asks "which edge is this" or "which faces share an edge" goes through here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .corners import corner_face, corner_next


def edge_keys(a: np.ndarray, b: np.ndarray, n_vertices: int) -> np.ndarray:
    """The undirected key min·n + max of vertex pairs (a[i], b[i]); n = max(n_vertices, 1)."""
    n = max(int(n_vertices), 1)
    key = np.minimum(a, b).astype(np.int64)
    key *= n
    key += np.maximum(a, b)
    return key


def unique_edges(pairs: np.ndarray, n_vertices: int) -> np.ndarray:
    """Unique undirected edges of (K, 2) vertex pairs, as sorted (E, 2) int64 rows.

    Sorting flat integer keys is several times faster than np.unique(axis=0) on rows,
    which also holds the GIL while it sorts."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    n = max(int(n_vertices), int(pairs.max()) + 1 if len(pairs) else 1)
    keys = np.sort(edge_keys(pairs[:, 0], pairs[:, 1], n))
    keys = keys[np.r_[True, keys[1:] != keys[:-1]]] if len(keys) else keys
    return np.stack([keys // n, keys % n], axis=1)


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

    def corners_of(self, e: int) -> np.ndarray:
        """The corners (face sides) that use edge e."""
        return self.order[self.start[e] : self.start[e] + self.face_count[e]]

    def first_two(self) -> tuple[np.ndarray, np.ndarray]:
        """(E,) the first and second corner of each edge; -1 where an edge has fewer."""
        c1 = self.order[self.start] if self.n_edges else np.zeros(0, dtype=np.int64)
        c2 = np.full(self.n_edges, -1, dtype=np.int64)
        has2 = self.face_count >= 2
        c2[has2] = self.order[self.start[has2] + 1]
        return c1, c2

    def edge_faces(self, face_of_corner: np.ndarray) -> np.ndarray:
        """(E, 2) the first two faces of each edge; -1 where an edge has fewer."""
        c1, c2 = self.first_two()
        out = np.full((self.n_edges, 2), -1, dtype=np.int64)
        out[:, 0] = face_of_corner[c1]
        out[c2 >= 0, 1] = face_of_corner[c2[c2 >= 0]]
        return out

    def corner_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """Consecutive corners of each edge group as pairs (every two faces sharing an edge are
        linked through a chain of these): (a, b) with a, b corners of the same edge."""
        if len(self.order) < 2:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        same = np.ones(len(self.order) - 1, dtype=bool)
        same[self.start[1:] - 1] = False  # the last corner of a group is not paired with the next group
        i = np.flatnonzero(same)
        return self.order[i], self.order[i + 1]


def edge_table(face_indices: np.ndarray, face_sizes: np.ndarray, n_vertices: int, nxt=None) -> EdgeTable:
    """Build the EdgeTable with one argsort of the edge keys of all face sides."""
    fi = np.asarray(face_indices, dtype=np.int64)
    if nxt is None:
        nxt = corner_next(np.asarray(face_sizes, dtype=np.int64))
    n = max(n_vertices, 1)
    key = edge_keys(fi, fi[nxt], n)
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


def face_adjacency(table: EdgeTable, face_sizes: np.ndarray) -> np.ndarray:
    """(K, 2) pairs of faces that share an edge (each pair once per shared edge, f < g;
    an edge of k > 2 faces links them in a chain). The dual graph's edges."""
    a, b = table.corner_pairs()
    cf = corner_face(np.asarray(face_sizes, dtype=np.int64))
    fa, fb = cf[a], cf[b]
    keep = fa != fb
    return np.sort(np.stack([fa[keep], fb[keep]], axis=1), axis=1)


def group_corners(corner_edge: np.ndarray, face_count: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(order, start) of an EdgeTable from a face -> edge map known by construction (the
    subdivision refinement tables): the corners grouped by edge, group e at start[e]."""
    order = np.argsort(corner_edge, kind="stable")
    start = np.cumsum(face_count) - face_count
    return order, start


def same_direction(table: EdgeTable, face_indices: np.ndarray) -> np.ndarray:
    """Edges of exactly two faces that both run it the same way (from the same vertex): where
    the faces disagree on orientation. Their union over a mesh is empty iff it is oriented."""
    c1, c2 = table.first_two()
    two = table.face_count == 2
    fi = np.asarray(face_indices)
    return np.flatnonzero(two & (fi[c1] == fi[np.where(two, c2, 0)]))


def sorted_side_keys(faces: np.ndarray, n_vertices: int, compact: bool = False) -> np.ndarray:
    """(3F,) the undirected keys (`edge_keys`) of every side of (F, 3) triangles, ascending.

    One value sort and no argsort: numpy's vectorized sort of int64 is 2-3x faster than the
    argsort `edge_table` needs for its corner grouping, and counting or boundary questions do
    not need which corner a key came from. While every key fits in 31 bits (V ≤ 46,340) they are
    formed and sorted as int32, a third faster, and returned as int64 like `edge_keys`; with
    compact=True they stay int32 then (for callers that only compare keys or divide them by V)."""
    f = np.asarray(faces).reshape(-1, 3)
    n = max(int(n_vertices), 1)
    if n * n <= np.iinfo(np.int32).max:
        f = f.astype(np.int32)
        # side k of a face runs from corner k to corner k+1 (tri_next's order, as in edge_table)
        a, b = f.reshape(-1), f[:, [1, 2, 0]].reshape(-1)
        key = np.minimum(a, b)
        key *= np.int32(n)
        key += np.maximum(a, b)
        key.sort()
        return key if compact else key.astype(np.int64)
    key = edge_keys(f.reshape(-1), f[:, [1, 2, 0]].reshape(-1), n)
    key.sort()
    return key


def _runs(sk: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(start, count) of the runs of equal values of a sorted array."""
    new = np.empty(len(sk), dtype=bool)
    if len(sk):
        new[0] = True
        np.not_equal(sk[1:], sk[:-1], out=new[1:])
    start = np.flatnonzero(new)
    return start, np.diff(np.append(start, len(sk)))


def edge_counts(faces: np.ndarray, n_vertices: int, sorted_keys: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """(edges (E, 2), face_count (E,)) of (F, 3) triangles: the same arrays as `edge_table`'s
    `edges` and `face_count`, from one value sort (`sorted_side_keys`, or the given result of it)."""
    n = max(int(n_vertices), 1)
    sk = sorted_side_keys(faces, n) if sorted_keys is None else sorted_keys
    start, count = _runs(sk)
    uk = sk[start]
    edges = np.empty((len(uk), 2), dtype=np.int64)
    np.floor_divide(uk, n, out=edges[:, 0])
    np.remainder(uk, n, out=edges[:, 1])
    return edges, count


def boundary_vertex_mask(faces: np.ndarray, n_vertices: int, sorted_keys: np.ndarray | None = None) -> np.ndarray:
    """(V,) bool: the vertex is an end of an edge that exactly one side of the (F, 3) triangles
    uses (`edge_table`'s face_count == 1). A key is alone where it differs from both sorted
    neighbours, so no unique or grouping pass is needed."""
    n = max(int(n_vertices), 1)
    sk = sorted_side_keys(faces, n, compact=True) if sorted_keys is None else sorted_keys
    alone = np.ones(len(sk), dtype=bool)
    if len(sk) > 1:
        same = sk[1:] == sk[:-1]
        alone[1:] &= ~same
        alone[:-1] &= ~same
    k = sk[alone]
    mask = np.zeros(int(n_vertices), dtype=bool)
    mask[k // n] = True
    mask[k % n] = True
    return mask
