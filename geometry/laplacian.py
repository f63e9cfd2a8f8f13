"""Discrete Laplacians of triangle meshes as scipy sparse matrices, built without vertex loops.

- The uniform (umbrella) Laplacian of the course, L(p_i) = (1/|N_i|) Σ_j (p_j − p_i) (Taubin 1995):
  row i holds 1/|N_i| at each neighbour and −1 on the diagonal.
- The cotangent Laplacian (Pinkall & Polthier 1993): L_ij = (cot α_ij + cot β_ij) / 2 for an edge
  ij with opposite angles α, β, L_ii = −Σ_j L_ij; symmetric and negative semi-definite, the sign
  and scale of libigl's `cotmatrix`.
- The mixed Voronoi mass matrix (Meyer, Desbrun, Schröder & Barr 2003, "Discrete differential-
  geometry operators for triangulated 2-manifolds", fig. 4): each triangle gives its corners their
  Voronoi areas, or area/2 to an obtuse corner and area/4 to the other two; libigl's
  `massmatrix(..., MASSMATRIX_TYPE_VORONOI)`.

M⁻¹L is then the Laplace–Beltrami operator: M⁻¹L p ≈ −2H n (mean curvature normal, curvature.py).
Edges and boundary come from the mesh core (geometry/connectivity/edges.py).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from .connectivity import boundary_vertex_mask, closed_rings, edge_counts, sorted_side_keys
from .errors import GeometryError
from .mesh import TriMesh


class Topology(NamedTuple):
    """What the operators need of a mesh's connectivity (positions do not enter it)."""

    edges: np.ndarray  # (E, 2) unique undirected edges, smaller index first
    boundary: np.ndarray  # (V,) bool: the vertex is on an edge of one face
    unused: np.ndarray  # (V,) bool: no face uses the vertex


def topology(mesh: TriMesh) -> Topology:
    """Unique edges and boundary vertices from one sort of the edge keys (mesh core's
    `edge_counts`: the operators need no corner -> edge map, so no argsort)."""
    mesh = as_trimesh(mesh)
    v, f = mesh.n_vertices, mesh.faces
    edges, face_count = edge_counts(f, v)
    boundary = np.zeros(v, dtype=bool)
    boundary[edges[face_count == 1].ravel()] = True
    if np.any(face_count > 2):
        e = edges[np.argmax(face_count > 2)]
        raise GeometryError(f"edge ({e[0]}, {e[1]}) has more than two faces: the Laplacians need a manifold mesh")
    unused = np.bincount(f.ravel(), minlength=v) == 0
    return Topology(edges, boundary, unused)


class VertexFlags(NamedTuple):
    """Topology's per-vertex facts without the edge list (what the curvatures read)."""

    boundary: np.ndarray  # (V,) bool
    unused: np.ndarray  # (V,) bool


def vertex_flags(mesh: TriMesh) -> VertexFlags:
    """Boundary and unused vertices from one value sort of the edge keys (mesh core's
    `boundary_vertex_mask`), the same as `topology`'s at a fraction of its cost; a mesh with an
    edge of more than two faces raises `topology`'s error."""
    mesh = as_trimesh(mesh)
    v, f = mesh.n_vertices, mesh.faces
    keys = sorted_side_keys(f, v, compact=True)
    if len(keys) > 2 and np.any(keys[2:] == keys[:-2]):  # a run of three equal keys: a non-manifold edge
        topology(mesh)  # raises, naming the edge
    return VertexFlags(boundary_vertex_mask(f, v, keys), np.bincount(f.ravel(), minlength=v) == 0)


def as_trimesh(mesh) -> TriMesh:
    if not isinstance(mesh, TriMesh):
        raise GeometryError(f"expected a TriMesh (triangles), got {type(mesh).__name__}")
    if mesh.n_faces == 0:
        raise GeometryError("the mesh has no faces: a Laplacian needs triangles")
    return mesh


def edge_vectors(p: np.ndarray, f: np.ndarray) -> np.ndarray:
    """(3 xyz, 3, F): edge k of each face runs from corner k+1 to corner k+2 (opposite corner k).

    Gathered one coordinate at a time with contiguous index columns: 1-D takes are several times
    faster than a fancy index of the (V, 3) array (and a take with a strided index copies it
    first), and this is most of the operators' cost."""
    out = np.empty((3, 3, len(f)))
    ft = np.ascontiguousarray(np.asarray(f).T)
    pt = np.ascontiguousarray(np.asarray(p, dtype=float).T)
    for d in range(3):  # the three coordinates, not a loop over elements
        x = pt[d]
        c0, c1, c2 = x.take(ft[0]), x.take(ft[1]), x.take(ft[2])
        np.subtract(c2, c1, out=out[d, 0])
        np.subtract(c0, c2, out=out[d, 1])
        np.subtract(c1, c0, out=out[d, 2])
    return out


def corner_cotangents(p: np.ndarray, f: np.ndarray, lengths: bool = True
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(F, 3) cotangent of the angle at each corner, (F,) twice the triangle areas and (F, 3)
    the squared length of the edge opposite each corner (None with lengths=False: the angles
    alone do not need them).

    At corner k the two edges leaving it are −e_{k+2}... (e_{k+1} reversed and e_{k+2}), so
    cot_k = −e_{k+1}·e_{k+2} / |e_1 × e_2|; a zero-area face gets cot 0 (its angles are undefined
    and it must not add an infinite weight). In-place products: fewer temporaries of F doubles;
    the (F, 3) arrays are views of (3, F) ones, so each corner's column is contiguous to write
    and `cotangent_from_weights`' transpose is free."""
    e = edge_vectors(p, f)
    dbl, t = _double_areas(e)
    inv = np.zeros_like(dbl)
    np.divide(-1.0, dbl, out=inv, where=dbl > 0)
    cot = np.empty((3, len(f)))
    for k in range(3):  # the three corners of every face at once
        _dot(e, (k + 1) % 3, (k + 2) % 3, cot[k])
        cot[k] *= inv
    if not lengths:
        return cot.T, dbl, None
    l2 = np.empty((3, len(f)))
    for k in range(3):
        _dot(e, k, k, l2[k])
    return cot.T, dbl, l2.T


def corner_angle_sums(p: np.ndarray, f: np.ndarray, n: int) -> np.ndarray:
    """(V,) the sum of the interior angles at each vertex, θ = atan2(|e1 × e2|, −e_i · e_j) per
    corner (accurate near 0 and π, where acos of a dot product is not); a zero-area face has no
    angles (0, as in normals.py). The angles alone: no cotangents, no lengths."""
    e = edge_vectors(p, f)
    dbl, t = _double_areas(e)
    ang = np.empty((len(f), 3))
    for k in range(3):  # the three corners of every face at once
        np.negative(_dot(e, (k + 1) % 3, (k + 2) % 3, t), out=t)
        np.arctan2(dbl, t, out=ang[:, k])
    ang[dbl == 0] = 0.0
    return np.bincount(np.asarray(f).ravel(), weights=ang.ravel(), minlength=n)


def _double_areas(e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F,) |e1 × e2| (twice the areas) from `edge_vectors`, and a scratch array of F doubles."""
    (x1, y1, z1), (x2, y2, z2) = e[:, 1], e[:, 2]
    sq = y1 * z2
    sq -= z1 * y2
    sq *= sq
    t = z1 * x2
    t -= x1 * z2
    t *= t
    sq += t
    np.multiply(x1, y2, out=t)
    t -= y1 * x2
    t *= t
    sq += t
    return np.sqrt(sq, out=sq), t


def _dot(e: np.ndarray, i: int, j: int, out: np.ndarray) -> np.ndarray:
    """out = e_i · e_j per face, summed x + y + z in that order."""
    np.multiply(e[0, i], e[0, j], out=out)
    out += e[1, i] * e[1, j]
    out += e[2, i] * e[2, j]
    return out


def cotangent_laplacian(mesh: TriMesh) -> sp.csr_matrix:
    """(V, V) cotangent Laplacian (Pinkall & Polthier 1993), libigl's `cotmatrix` convention.

    Corner k of a face weighs the opposite edge by cot(angle_k) / 2; the two faces of an
    interior edge add up (duplicates summed by the CSR conversion)."""
    mesh = as_trimesh(mesh)
    f = mesh.faces
    cot = corner_cotangents(mesh.positions, f)[0]
    return cotangent_from_weights(f, 0.5 * cot, mesh.n_vertices)


def cotangent_from_weights(f: np.ndarray, w: np.ndarray, n: int) -> sp.csr_matrix:
    """Symmetric Laplacian from per-corner weights w (F, 3) of the edge opposite each corner."""
    # corner k's opposite edge is (k+1, k+2); int32 indices halve scipy's COO -> CSR time
    f32 = f.astype(np.int32)
    a = np.concatenate([f32[:, 1], f32[:, 2], f32[:, 0]])
    b = np.concatenate([f32[:, 2], f32[:, 0], f32[:, 1]])
    w = np.ascontiguousarray(w.T).ravel()
    diag = -np.bincount(a, weights=w, minlength=n) - np.bincount(b, weights=w, minlength=n)
    idx = np.arange(n, dtype=np.int32)
    rows = np.concatenate([a, b, idx])
    cols = np.concatenate([b, a, idx])
    data = np.concatenate([w, w, diag])
    return sp.coo_matrix((data, (rows, cols)), shape=(n, n)).tocsr()


def voronoi_areas(p: np.ndarray, f: np.ndarray) -> np.ndarray:
    """(F, 3) mixed Voronoi area of each corner of each face (Meyer et al. 2003, fig. 4).

    Non-obtuse: corner i gets (|e_ij|² cot γ_k + |e_ik|² cot γ_j) / 8; obtuse triangle: the
    obtuse corner gets area/2 and the others area/4, so the pieces still tile the triangle."""
    return mixed_areas(*corner_cotangents(p, f))


def mixed_areas(cot: np.ndarray, dbl: np.ndarray, l2: np.ndarray) -> np.ndarray:
    """`voronoi_areas` from the corner cotangents, double areas and squared opposite lengths."""
    # corner i's region touches the edges to i+1 (opposite i+2) and to i+2 (opposite i+1)
    part = cot * l2  # |opposite edge|² cot(angle): edge-of-corner term
    area = np.empty_like(part)
    for i in range(3):  # column by column: np.roll would copy the whole array twice
        np.add(part[:, (i + 1) % 3], part[:, (i + 2) % 3], out=area[:, i])
    area /= 8.0
    obtuse = cot < 0
    tri = 0.5 * dbl
    bad = obtuse.any(axis=1)
    area[bad] = np.where(obtuse[bad], tri[bad, None] / 2, tri[bad, None] / 4)
    return area


class CotangentPattern:
    """Where the cotangent Laplacian of one connectivity stores each corner's weight: the CSR
    pattern (each vertex's closed one-ring, mesh core) and, per corner, the two data slots of its
    opposite edge. Positions that change on fixed faces (the noise slider) then cost one
    bincount into the data instead of a COO -> CSR conversion (sort, duplicate sum), and give
    the same matrix bit for bit: an interior edge's two weights are summed as two terms either
    way, and the diagonal is the same −Σ."""

    def __init__(self, faces: np.ndarray, edges: np.ndarray, n: int):
        ring = closed_rings(edges, n)
        self.n, self.nnz = n, len(ring.indices)
        f32 = np.asarray(faces).astype(np.int32)
        # corner k's opposite edge runs (k+1, k+2), in cotangent_from_weights' order
        self.a = np.concatenate([f32[:, 1], f32[:, 2], f32[:, 0]])
        self.b = np.concatenate([f32[:, 2], f32[:, 0], f32[:, 1]])
        # a face with a repeated vertex would put a weight on the diagonal: such meshes take the COO path
        self.exact = not np.any(self.a == self.b)
        key = ring.rows() * n + ring.indices  # ascending: rows, then columns within a row
        a, b = self.a.astype(np.int64), self.b.astype(np.int64)
        self.slots = np.searchsorted(key, np.concatenate([a * n + b, b * n + a]))
        self.diag = ring.offsets[:-1] + np.bincount(np.asarray(edges)[:, 1], minlength=n)
        self.indices, self.indptr = ring.indices.astype(np.int32), ring.offsets.astype(np.int32)

    def matrix(self, w: np.ndarray) -> sp.csr_matrix:
        """The symmetric Laplacian of per-corner weights w (F, 3), as `cotangent_from_weights`."""
        wt = np.ascontiguousarray(w.T).ravel()
        data = np.bincount(self.slots, weights=np.concatenate([wt, wt]), minlength=self.nnz)
        data[self.diag] = -np.bincount(self.a, weights=wt, minlength=self.n) - np.bincount(self.b, weights=wt,
                                                                                           minlength=self.n)
        # the index arrays copied: a caller may prune its matrix in place (eliminate_zeros), which
        # must not reach the pattern the next matrix is built on
        out = sp.csr_matrix((data, self.indices.copy(), self.indptr.copy()), shape=(self.n, self.n))
        out.has_canonical_format = True
        return out


def cotangent_operators(mesh: TriMesh, pattern: CotangentPattern | None = None) -> tuple[sp.csr_matrix, np.ndarray]:
    """The cotangent Laplacian and the mixed Voronoi areas (the mass matrix's diagonal) from one
    pass over the faces: both read the same corner cotangents. `pattern`: the connectivity's
    `CotangentPattern` if kept (same result, cheaper for new positions on the same faces)."""
    mesh = as_trimesh(mesh)
    f, n = mesh.faces, mesh.n_vertices
    cot, dbl, l2 = corner_cotangents(mesh.positions, f)
    return cotangent_from_corners(f, cot, n, pattern), areas_from_corners(f, cot, dbl, l2, n)


def cotangent_from_corners(f: np.ndarray, cot: np.ndarray, n: int, pattern: CotangentPattern | None = None
                           ) -> sp.csr_matrix:
    """The cotangent Laplacian from `corner_cotangents`' cotangents (weights cot/2 per corner)."""
    w = 0.5 * cot
    return pattern.matrix(w) if pattern is not None and pattern.exact else cotangent_from_weights(f, w, n)


def areas_from_corners(f: np.ndarray, cot: np.ndarray, dbl: np.ndarray, l2: np.ndarray, n: int) -> np.ndarray:
    """(V,) the mixed Voronoi areas from `corner_cotangents`' three arrays."""
    return np.bincount(f.ravel(), weights=mixed_areas(cot, dbl, l2).ravel(), minlength=n)


def mass_matrix(mesh: TriMesh, kind: str = "voronoi") -> sp.dia_matrix:
    """(V, V) diagonal lumped mass matrix: "voronoi" (mixed, Meyer et al. 2003; libigl's
    MASSMATRIX_TYPE_VORONOI) or "barycentric" (a third of each face's area to each corner)."""
    mesh = as_trimesh(mesh)
    return sp.diags(vertex_areas(mesh, kind), format="dia")


def vertex_areas(mesh: TriMesh, kind: str = "voronoi") -> np.ndarray:
    """(V,) the mass matrix's diagonal (see `mass_matrix`)."""
    p, f, n = mesh.positions, mesh.faces, mesh.n_vertices
    if kind == "voronoi":
        a = voronoi_areas(p, f)
    elif kind == "barycentric":
        dbl = np.linalg.norm(np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]), axis=1)
        a = np.repeat(dbl[:, None] / 6.0, 3, axis=1)
    else:
        raise GeometryError(f"mass matrix kind must be 'voronoi' or 'barycentric', got {kind!r}")
    return np.bincount(f.ravel(), weights=a.ravel(), minlength=n)


def uniform_laplacian(mesh: TriMesh, fixed: np.ndarray | None = None, topo: Topology | None = None) -> sp.csr_matrix:
    """(V, V) umbrella Laplacian, L p_i = (1/|N_i|) Σ_j (p_j − p_i) (the course's definition).

    Rows of `fixed` vertices (a (V,) mask, e.g. the boundary) are zero, so L p leaves them still;
    so are rows of vertices no face uses."""
    mesh = as_trimesh(mesh)
    e, n = (topo or topology(mesh)).edges, mesh.n_vertices
    if np.any(e[:, 0] == e[:, 1]):  # a face repeating a vertex: its self-loop edge meets the diagonal
        return _uniform_coo(e[:, 0], e[:, 1], n, fixed)
    # built as CSR arrays directly from the closed one-rings (mesh core): every stored entry is
    # known in place, so there is no COO -> CSR sort, duplicate sum or zero elimination to pay
    ring = closed_rings(e, n)
    counts = np.diff(ring.offsets)  # valence + 1 (the diagonal)
    live = counts > 1
    if fixed is not None:
        live &= ~np.asarray(fixed, dtype=bool)
    inv = np.zeros(n)
    inv[live] = 1.0 / (counts[live] - 1)
    data = np.repeat(inv, counts)
    # a vertex follows its smaller neighbours in its ascending row: those are the edges (x, v)
    data[ring.offsets[:-1] + np.bincount(e[:, 1], minlength=n)] = np.where(live, -1.0, 0.0)
    indices, offsets = ring.indices, ring.offsets
    if not live.all():  # fixed and unused rows hold no entries (as eliminate_zeros would leave them)
        keep = np.repeat(live, counts)
        data, indices = data[keep], indices[keep]
        offsets = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.where(live, counts, 0), out=offsets[1:])
    out = sp.csr_matrix((data, indices.astype(np.int32), offsets.astype(np.int32)), shape=(n, n))
    out.has_canonical_format = True  # rows ascending, no duplicates: by construction
    return out


def _uniform_coo(a: np.ndarray, b: np.ndarray, n: int, fixed=None) -> sp.csr_matrix:
    """`uniform_laplacian` through COO (duplicates summed, zeros eliminated): the path for edge
    lists with self-loops, whose entries the closed one-ring layout does not place."""
    rows = np.concatenate([a, b]).astype(np.int32)
    cols = np.concatenate([b, a]).astype(np.int32)
    total = np.bincount(rows, minlength=n).astype(float)
    live = total != 0
    if fixed is not None:
        live &= ~np.asarray(fixed, dtype=bool)
    inv = np.zeros(n)
    inv[live] = 1.0 / total[live]
    idx = np.arange(n, dtype=np.int32)
    data = np.concatenate([inv[rows], -live.astype(float)])
    out = sp.coo_matrix((data, (np.concatenate([rows, idx]), np.concatenate([cols, idx]))), shape=(n, n)).tocsr()
    out.eliminate_zeros()
    return out


def normalized(lap: sp.csr_matrix, fixed: np.ndarray | None = None) -> sp.csr_matrix:
    """Each row of a Laplacian divided by minus its diagonal (rows then sum to zero with −1 on the
    diagonal, like the umbrella operator), so an explicit step p + λLp is an average for 0 < λ < 1
    (Desbrun et al. 1999's normalized weights). Rows of `fixed` vertices and empty rows are zero."""
    d = -lap.diagonal()
    live = d != 0
    if fixed is not None:
        live &= ~np.asarray(fixed, dtype=bool)
    inv = np.zeros(len(d))
    inv[live] = 1.0 / d[live]
    out = lap.tocsr(copy=True)
    # scale the stored entries row by row in place: cheaper than a product with a diagonal matrix
    out.data *= np.repeat(inv, np.diff(out.indptr))
    out.eliminate_zeros()
    return out
