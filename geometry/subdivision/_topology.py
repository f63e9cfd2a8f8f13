"""Connectivity shared by the subdivision schemes, and its refinement without re-sorting.

The first level needs one sort of the edge keys (connectivity.edge_table). After a split
the children's edges are known by construction: parent edge e splits into edges
2e and 2e+1, and each face adds its interior edges with ids after those, so every
further level is pure index arithmetic (the same bookkeeping as OpenSubdiv's Vtr
refinement tables, done with arrays).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..connectivity import EdgeTable, corner_prev, edge_table, group_corners, same_direction, tri_next
from ..connectivity.halfedge import count_fans, fan_labels
from ..errors import GeometryError
from ..mesh import TriMesh
from ..polymesh import PolyMesh, as_polymesh
from ..validate import integer

MAX_LEVEL = 12


def check_level(levels) -> int:
    return integer(levels, "levels", 0, MAX_LEVEL)


def triangles_of(mesh, scheme: str) -> tuple[np.ndarray, np.ndarray]:
    """(positions, (F, 3) faces) of a triangle mesh, or GeometryError naming a non-triangle."""
    if isinstance(mesh, TriMesh):
        return mesh.positions, mesh.faces
    poly = as_polymesh(mesh)
    hint = (
        "Triangulate it first (PolyMesh.to_trimesh() ear-clips each polygon in its plane) "
        "or use Catmull-Clark, which takes any polygons"
    )
    return poly.positions, poly.regular_faces(3, f"{scheme} subdivision", hint)


def non_manifold_error(scheme, table: EdgeTable, corner_face) -> GeometryError:
    """The error naming the first edge with more than two faces, and its faces."""
    e = int(np.flatnonzero(table.face_count > 2)[0])
    faces = corner_face[table.corners_of(e)].tolist()
    a, b = table.edges[e].tolist()
    return GeometryError(
        f"{scheme} subdivision needs every edge shared by at most two faces, but edge ({a}, {b}) "
        f"is shared by {int(table.face_count[e])} faces {faces}; split the mesh there first"
    )


def check_oriented(t: TriTopology, scheme: str, table: EdgeTable | None = None) -> None:
    """Schemes that flip edges or walk around vertices need the two faces of an edge to run
    it in opposite directions."""
    table = table or t.table()
    check_corners_oriented(table, t.faces.reshape(-1), scheme)


def check_corners_oriented(table: EdgeTable, face_indices: np.ndarray, scheme: str) -> None:
    """check_oriented for any polygon mesh: its edge table and its corners' vertices."""
    bad = same_direction(table, face_indices)
    if bad.size:
        a, b = table.edges[bad[0]].tolist()
        raise GeometryError(
            f"{scheme} subdivision needs consistently oriented faces, but the two faces at edge "
            f"({a}, {b}) both run from {a} to {b} or both from {b} to {a}; flip one of them "
            f"(the subdivision scene's `orient` does it for the whole mesh)"
        )


def check_vertex_fans(t: TriTopology, scheme: str, table: EdgeTable | None = None) -> None:
    """Schemes that walk around a vertex need its faces to form one fan (a manifold vertex)."""
    flat = t.faces.reshape(-1)
    fans = count_fans(flat, fan_labels(flat, tri_next(len(t.faces)), table or t.table()), t.n_vertices)
    bad = np.flatnonzero(fans > 1)
    if bad.size:
        v = int(bad[0])
        raise GeometryError(
            f"{scheme} subdivision needs manifold vertices, but the faces around vertex {v} form "
            f"{int(fans[v])} separate fans; split that vertex first"
        )


def crease_edges(edges: np.ndarray, n_vertices: int, creases) -> np.ndarray:
    """(E,) bool: edges named by `creases`, a (k, 2) array of vertex pairs (either order)."""
    sharp = np.zeros(len(edges), dtype=bool)
    if creases is None:
        return sharp
    c = np.asarray(creases)
    if c.size == 0:
        return sharp
    if c.ndim != 2 or c.shape[1] != 2 or not np.issubdtype(c.dtype, np.integer):
        raise GeometryError(f"creases must be a (k, 2) integer array of vertex pairs, got shape {c.shape}")
    c = np.sort(c.astype(np.int64), axis=1)
    n = max(n_vertices, 1)
    keys = edges[:, 0] * n + edges[:, 1]
    want = c[:, 0] * n + c[:, 1]
    at = np.searchsorted(keys, want)
    found = (at < len(keys)) & (keys[np.minimum(at, len(keys) - 1)] == want) & (c[:, 0] >= 0)
    if not found.all():
        a, b = c[int(np.flatnonzero(~found)[0])].tolist()
        raise GeometryError(f"crease ({a}, {b}) is not an edge of the mesh")
    sharp[at] = True
    return sharp


@dataclass(eq=False)
class TriTopology:
    """Triangles with their edge table: face_edges[f, k] is the edge from faces[f, k] to faces[f, k+1]."""

    faces: np.ndarray
    edges: np.ndarray
    face_edges: np.ndarray
    edge_face_count: np.ndarray
    n_vertices: int
    sharp: np.ndarray  # (E,) crease flags (boundary edges are treated as sharp by the rules anyway)

    @classmethod
    def build(cls, faces: np.ndarray, n_vertices: int, scheme: str, creases=None) -> TriTopology:
        sizes = np.full(len(faces), 3, dtype=np.int64)
        et = edge_table(faces.reshape(-1), sizes, n_vertices, tri_next(len(faces)))
        if (et.face_count > 2).any():
            raise non_manifold_error(scheme, et, np.repeat(np.arange(len(faces)), 3))
        sharp = crease_edges(et.edges, n_vertices, creases)
        return cls(faces, et.edges, et.corner_edge.reshape(-1, 3), et.face_count, n_vertices, sharp)

    @property
    def n_edges(self) -> int:
        return len(self.edges)

    def opposite(self) -> np.ndarray:
        """(F, 3) the vertex opposite each face side (side k runs faces[:, k] -> faces[:, k+1])."""
        return self.faces[:, [2, 0, 1]]

    def split_faces(self) -> np.ndarray:
        """The 1 -> 4 split (Loop 1987 topology): corner triangles, then the middle one; (4F, 3).

        New vertex V + e sits on edge e. Per face the order is (a, m_ab, m_ca), (m_ab, b, m_bc),
        (m_ca, m_bc, c), (m_ab, m_bc, m_ca), as trimesh's subdivide writes them.
        """
        a, b, c = self.faces.T
        m_ab, m_bc, m_ca = (self.n_vertices + self.face_edges[:, k] for k in range(3))
        out = np.empty((len(a), 4, 3), dtype=np.int64)
        out[:, 0] = np.stack([a, m_ab, m_ca], 1)
        out[:, 1] = np.stack([m_ab, b, m_bc], 1)
        out[:, 2] = np.stack([m_ca, m_bc, c], 1)
        out[:, 3] = np.stack([m_ab, m_bc, m_ca], 1)
        return out.reshape(-1, 3)

    def refine(self, child_faces: np.ndarray | None = None) -> TriTopology:
        """The topology after split_faces(), with edge ids known by construction (no sort)."""
        v, e, f = self.n_vertices, self.n_edges, len(self.faces)
        faces = self.split_faces() if child_faces is None else child_faces
        ar = np.arange(e, dtype=np.int64)
        # parent edge (lo, hi) -> children 2e = (lo, V+e) and 2e+1 = (hi, V+e)
        halves = np.stack([self.edges[:, 0], v + ar, self.edges[:, 1], v + ar], 1).reshape(-1, 2)
        m = v + self.face_edges  # (F, 3): m_ab, m_bc, m_ca
        inner = np.stack([m, m[:, [1, 2, 0]]], axis=2)  # (m_ab, m_bc), (m_bc, m_ca), (m_ca, m_ab)
        inner = np.sort(inner, axis=2).reshape(-1, 2)
        edges = np.concatenate([halves, inner])
        a, b, c = self.faces.T
        fe = self.face_edges

        def half(edge, vert):  # the child of `edge` that touches `vert`
            return 2 * edge + (self.edges[edge, 0] != vert)

        i = 2 * e + 3 * np.arange(f, dtype=np.int64)  # interior edge ids of face f: i, i+1, i+2
        new_fe = np.empty((f, 4, 3), dtype=np.int64)
        new_fe[:, 0] = np.stack([half(fe[:, 0], a), i + 2, half(fe[:, 2], a)], 1)
        new_fe[:, 1] = np.stack([half(fe[:, 0], b), half(fe[:, 1], b), i], 1)
        new_fe[:, 2] = np.stack([i + 1, half(fe[:, 1], c), half(fe[:, 2], c)], 1)
        new_fe[:, 3] = np.stack([i, i + 1, i + 2], 1)
        count = np.concatenate([np.repeat(self.edge_face_count, 2), np.full(3 * f, 2, dtype=np.int64)])
        sharp = np.concatenate([np.repeat(self.sharp, 2), np.zeros(3 * f, dtype=bool)])
        return TriTopology(faces, edges, new_fe.reshape(-1, 3), count, v + e, sharp)

    def table(self) -> EdgeTable:
        """The corners grouped by edge, from the face -> edge map known by construction (not kept:
        the schemes' memory peak is set by what lives while positions are computed)."""
        order, start = group_corners(self.face_edges.reshape(-1), self.edge_face_count)
        return EdgeTable(self.edges, self.face_edges.reshape(-1), self.edge_face_count, order, start)

    def twins(self, table: EdgeTable | None = None) -> np.ndarray:
        """(3F,) for half-edge 3f+k the half-edge on the other side of its edge, -1 on the boundary."""
        h1, h2 = (table or self.table()).first_two()
        two = self.edge_face_count == 2
        twin = np.full(3 * len(self.faces), -1, dtype=np.int64)
        twin[h1[two]], twin[h2[two]] = h2[two], h1[two]
        return twin


@dataclass(eq=False)
class PolyTopology:
    """Polygons (flat corners) with their edge table; corner_edge[c] runs from corner c to the next."""

    face_indices: np.ndarray
    face_sizes: np.ndarray
    corner_edge: np.ndarray
    edges: np.ndarray
    edge_face_count: np.ndarray
    n_vertices: int
    sharp: np.ndarray
    quads: bool = False  # all faces are quads: corner tables follow from c // 4

    @classmethod
    def build(cls, poly: PolyMesh, scheme: str, creases=None) -> PolyTopology:
        et = edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices, poly.corner_next)
        if (et.face_count > 2).any():
            raise non_manifold_error(scheme, et, poly.corner_face)
        sharp = crease_edges(et.edges, poly.n_vertices, creases)
        return cls(poly.face_indices, poly.face_sizes, et.corner_edge, et.edges, et.face_count,
                   poly.n_vertices, sharp, bool(poly.n_faces) and poly.is_quads)

    @property
    def n_faces(self) -> int:
        return len(self.face_sizes)

    @property
    def n_edges(self) -> int:
        return len(self.edges)

    @cached_property
    def _corner_face(self) -> np.ndarray:
        return np.repeat(np.arange(self.n_faces, dtype=np.int64), self.face_sizes)

    @cached_property
    def _corner_prev(self) -> np.ndarray:
        if self.quads:
            base = 4 * np.arange(self.n_faces, dtype=np.int64)[:, None]
            return (base + np.array([3, 0, 1, 2])).reshape(-1)
        return corner_prev(self.face_sizes)

    def corner_face(self) -> np.ndarray:
        return self._corner_face

    def corner_prev(self) -> np.ndarray:
        return self._corner_prev

    def split_faces(self) -> np.ndarray:
        """Catmull-Clark topology: one quad per corner, (C, 4). New vertices: the V old ones,
        then F face points (V + f), then E edge points (V + F + e). Quad of corner c at vertex v:
        (v, edge point of the side leaving c, face point, edge point of the side entering c)."""
        v, f = self.n_vertices, self.n_faces
        out = np.empty((len(self.face_indices), 4), dtype=np.int64)
        out[:, 0] = self.face_indices
        np.add(self.corner_edge, v + f, out=out[:, 1])
        np.add(self.corner_face(), v, out=out[:, 2])
        out[:, 3] = out[self.corner_prev(), 1]
        return out

    def refine(self, child_faces: np.ndarray | None = None) -> PolyTopology:
        """The all-quad topology after split_faces() (edge ids by construction, no sort)."""
        v, f, e = self.n_vertices, self.n_faces, self.n_edges
        c = len(self.face_indices)
        quads = self.split_faces() if child_faces is None else child_faces
        ar = np.arange(e, dtype=np.int64)
        ep = v + f + ar
        halves = np.stack([self.edges[:, 0], ep, self.edges[:, 1], ep], 1).reshape(-1, 2)
        # interior edge 2E + c joins the edge point of corner c's outgoing side to its face point
        inner = np.stack([v + self.corner_face(), v + f + self.corner_edge], 1)
        edges = np.concatenate([halves, inner])
        prv = self.corner_prev()
        fi, ce = self.face_indices, self.corner_edge
        cid = np.arange(c, dtype=np.int64)
        new_ce = np.stack(
            [
                2 * ce + (self.edges[ce, 0] != fi),
                2 * e + cid,
                2 * e + prv,
                2 * ce[prv] + (self.edges[ce[prv], 0] != fi),
            ],
            axis=1,
        ).reshape(-1)
        count = np.concatenate([np.repeat(self.edge_face_count, 2), np.full(c, 2, dtype=np.int64)])
        sharp = np.concatenate([np.repeat(self.sharp, 2), np.zeros(c, dtype=bool)])
        return PolyTopology(quads.reshape(-1), np.full(c, 4, dtype=np.int64), new_ce, edges, count,
                            v + f + e, sharp, True)
