"""Input checks and the starting connectivity shared by the edge-collapse methods (Melax, QEM),
and QEM's quadrics and edge cost.

Edge collapse with the link condition keeps a manifold mesh manifold, so the collapse methods
take only what they can keep: an edge-manifold, vertex-manifold, consistently oriented triangle
mesh without repeated-vertex faces. Anything else raises GeometryError naming the first
offending element (the edge or vertex the mesh core's edge table and fans would name) and the
repair (orient_consistently for orientation; vertex clustering, which accepts any triangle
soup, for the rest). The checks and the vertex -> faces lists come from two compiled passes
over each vertex's own faces (_rings.py): the mesh core's general polygon-mesh tables cost
about as much as a whole simplification of the peers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..errors import GeometryError
from ..mesh import TriMesh
from . import _engine as E
from . import _prefetch as PF
from . import _rings as R
from ._rings import unit_normals


@dataclass(eq=False)
class Prepared:
    positions: np.ndarray  # (V, 3) float64, a private copy the loop may move
    faces: np.ndarray  # (F, 3) int32, a private copy the loop rewrites
    vstart: np.ndarray  # (V,) int32, where each vertex's face list starts in refs
    vcount: np.ndarray  # (V,) int32
    refs: np.ndarray  # int32 face lists, with room to grow
    boundary_vertex: np.ndarray  # (V,) bool
    n_edges: int
    boundary_edges: np.ndarray  # (B, 2) int32 edges of one face, in lexicographic order
    boundary_faces: np.ndarray  # (B,) that face
    inputs: tuple  # (positions, faces) of the input, not copied, and its int16 normals (_engine._turns): no
    # collapse may turn a face past 90° of its input normal


def as_trimesh(mesh, method: str) -> TriMesh:
    if not isinstance(mesh, TriMesh):
        raise GeometryError(f"simplify({method!r}) takes a TriMesh, got {type(mesh).__name__}")
    if mesh.n_faces == 0:
        raise GeometryError(f"simplify({method!r}): the mesh has no faces")
    return mesh


def check_target(target_faces, n_faces: int) -> int:
    if isinstance(target_faces, bool) or not isinstance(target_faces, (int, np.integer)):
        raise GeometryError(f"target_faces must be an integer, got {target_faces!r}")
    if target_faces < 0:
        raise GeometryError(f"target_faces must be >= 0, got {target_faces}")
    return int(target_faces)


def _raise_for(st: np.ndarray, method: str) -> None:
    # in the mesh core's order: non-manifold edges, then orientation, then pinched vertices
    if st[R.N_OVER]:
        raise GeometryError(
            f"simplify({method!r}) needs a manifold mesh: edge ({st[R.OVER_A]}, {st[R.OVER_B]}) has "
            f"{st[R.OVER_COUNT]} faces ({st[R.N_OVER]} such edges); method='clustering' accepts any mesh")
    if st[R.N_WRONG]:
        raise GeometryError(
            f"simplify({method!r}) needs consistently oriented faces: the two faces of edge "
            f"({st[R.WRONG_A]}, {st[R.WRONG_B]}) run it the same way ({st[R.N_WRONG]} such edges); "
            "geometry.connectivity.orientation.orient_consistently repairs it")
    if st[R.N_PINCHED]:
        raise GeometryError(
            f"simplify({method!r}) needs a manifold mesh: vertex {st[R.PINCHED_V]} joins {st[R.PINCHED_FANS]} "
            f"separate fans of faces ({st[R.N_PINCHED]} such vertices); method='clustering' accepts any mesh")


def prepare(mesh, method: str) -> Prepared:
    """Check that `mesh` is a manifold, oriented triangle mesh and build the loop's arrays."""
    mesh = as_trimesh(mesh, method)
    f, n = mesh.faces, mesh.n_vertices
    if 4 * len(f) >= 2**31:
        raise GeometryError(f"simplify({method!r}): {len(f)} faces is more than the int32 face lists hold")
    repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])
    if repeated.any():
        i = int(np.flatnonzero(repeated)[0])
        raise GeometryError(f"simplify({method!r}): face {i} = {tuple(f[i].tolist())} repeats a vertex; "
                            "remove degenerate faces first")
    faces = f.astype(np.int32)
    # room for the lists collapses append (refs is compacted when it fills up)
    vstart, vcount, refs = R.vertex_rings(faces, n, len(f) // 2 + 64)
    bv = np.zeros(n, dtype=np.bool_)
    st = R.vertex_checks(faces, n, vstart, vcount, refs, bv)
    _raise_for(st, method)
    nb = int(st[R.N_BOUNDARY])
    if nb:
        bedges, bfaces = R.boundary_edges(faces, n, vstart, vcount, refs, nb, int(st[R.MAX_DEGREE]))
    else:
        bedges, bfaces = np.zeros((0, 2), np.int32), np.zeros(0, np.int32)
    return Prepared(mesh.positions.copy(), faces, vstart, vcount, refs, bv, int(st[R.N_EDGES]), bedges, bfaces,
                    (mesh.positions, f, R.quantized_normals(mesh.positions, f)))


# QEM's vertex quadrics and edge cost (Garland & Heckbert 1997, described in qem.py, whose loop
# inlines edge_cost: after editing this module, delete __pycache__/*.nbi and *.nbc, as for
# _engine.py). How each face's plane counts in its vertices' quadrics: qem.py's docstring.
WEIGHTINGS = ("uniform", "area")
DEFAULT_WEIGHTING = "uniform"


def plane_quadrics(p: np.ndarray, normals: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(K, 10) weight · (n nᵀ, n d, d²) for planes n·x + d = 0 through points p, unit n, as
    (a², ab, ac, ad, b², bc, bd, c², cd, d²)."""
    a, b, c = normals[:, 0], normals[:, 1], normals[:, 2]
    d = -np.einsum("ij,ij->i", normals, p)
    q = np.stack([a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d], axis=1)
    return q * weights[:, None]


def check_weighting(weighting) -> str:
    if weighting not in WEIGHTINGS:
        raise GeometryError(f"simplify('qem'): weighting must be one of {', '.join(WEIGHTINGS)}, got {weighting!r}")
    return weighting


def vertex_quadrics(prep: Prepared, boundary_weight: float, weighting: str = DEFAULT_WEIGHTING, seams=None,
                    seam_weight: float = 100.0) -> np.ndarray:
    """(V, 10) per-vertex quadrics: face planes, each of weight 1 ("uniform") or its area
    ("area"), plus boundary penalty planes of weight boundary_weight times what a face weighs
    there (1, or the squared edge length: the same units), and the same for `seams` ((S, 2)
    edges, (S,) the face on the side of each; wedges.seam_edges) with seam_weight."""
    area = check_weighting(weighting) == "area"
    p = prep.positions
    out = np.zeros((len(p), 10))
    _face_quadrics(p, prep.faces, out, area)
    if len(prep.boundary_edges) and boundary_weight > 0:
        _add_penalty_planes(out, prep, prep.boundary_edges, prep.boundary_faces, boundary_weight, area)
    if seams is not None and len(seams[0]) and seam_weight > 0:
        _add_penalty_planes(out, prep, seams[0], seams[1], seam_weight, area)
    return out


def _add_penalty_planes(out, prep: Prepared, edges, faces, weight: float, area: bool) -> None:
    # the plane through each edge perpendicular to its face (Garland & Heckbert 1997's penalty)
    p = prep.positions
    a, b = edges[:, 0], edges[:, 1]
    e = p[b] - p[a]
    m = np.cross(e, unit_normals(prep.inputs[0], prep.inputs[1], faces))
    lm = np.linalg.norm(m, axis=1)
    m /= np.where(lm > 0, lm, 1.0)[:, None]
    w = np.einsum("ij,ij->i", e, e) if area else np.ones(len(e))
    _scatter_add(out, edges, plane_quadrics(p[a], m, weight * w))


@njit(cache=True)
def _face_quadrics(P, F, out, area):
    # the plane quadric of every face (weight 1, or its area) added to its three vertices, in
    # one pass (the numpy form, ten bincounts over (3F, 10) temporaries, took 8x as long); the
    # rows of the face 16 ahead are requested first (icosphere level 6: 2.23 ms with it against
    # 2.47 without, level 7: 7.5 against 14.4; the same sums)
    n = len(F)
    for f in range(n):
        if f + 16 < n:
            for c in range(3):
                PF.prefetch_row(out, F[f + 16, c])
                PF.prefetch_row(P, F[f + 16, c])
        nx, ny, nz, dbl = E.unit_normal(P, F, f)
        if dbl == 0.0:
            continue
        w = 0.5 * dbl if area else 1.0
        i, j, k = F[f, 0], F[f, 1], F[f, 2]
        d = -(nx * P[i, 0] + ny * P[i, 1] + nz * P[i, 2])
        q = (nx * nx, nx * ny, nx * nz, nx * d, ny * ny, ny * nz, ny * d, nz * nz, nz * d, d * d)
        for v in (i, j, k):
            for c in range(10):
                out[v, c] += w * q[c]


@njit(cache=True)
def _scatter_add(out, idx, q):
    # every vertex of row r of idx gains q[r]
    for r in range(idx.shape[0]):
        for c in range(idx.shape[1]):
            v = idx[r, c]
            for j in range(10):
                out[v, j] += q[r, j]


# |det A| below this fraction of (trace A / 3)^3 means the optimal point is ill-determined
_ILL_CONDITIONED = 1e-10


@njit(cache=True, inline="always")
def _q_eval(q, x, y, z):
    return (q[0] * x * x + 2 * q[1] * x * y + 2 * q[2] * x * z + 2 * q[3] * x + q[4] * y * y
            + 2 * q[5] * y * z + 2 * q[6] * y + q[7] * z * z + 2 * q[8] * z + q[9])


@njit(cache=True, inline="always")
def _sum_q(Q, a, b):
    # a tuple, not an array: no allocation per edge evaluated
    return (Q[a, 0] + Q[b, 0], Q[a, 1] + Q[b, 1], Q[a, 2] + Q[b, 2], Q[a, 3] + Q[b, 3], Q[a, 4] + Q[b, 4],
            Q[a, 5] + Q[b, 5], Q[a, 6] + Q[b, 6], Q[a, 7] + Q[b, 7], Q[a, 8] + Q[b, 8], Q[a, 9] + Q[b, 9])


@njit(cache=True, inline="always")
def edge_cost(Q, P, a, b, pos):
    """Cost of collapsing edge (a, b) and its best point (written to pos)."""
    q = _sum_q(Q, a, b)
    c00, c01, c02, c11, c12, c22 = q[0], q[1], q[2], q[4], q[5], q[7]
    m00 = c11 * c22 - c12 * c12
    m01 = c02 * c12 - c01 * c22
    m02 = c01 * c12 - c02 * c11
    det = c00 * m00 + c01 * m01 + c02 * m02
    tr = (c00 + c11 + c22) / 3.0
    if abs(det) > _ILL_CONDITIONED * tr * tr * tr and tr > 0:
        m11 = c00 * c22 - c02 * c02
        m12 = c01 * c02 - c00 * c12
        m22 = c00 * c11 - c01 * c01
        bx, by, bz = -q[3], -q[6], -q[8]
        pos[0] = (m00 * bx + m01 * by + m02 * bz) / det
        pos[1] = (m01 * bx + m11 * by + m12 * bz) / det
        pos[2] = (m02 * bx + m12 * by + m22 * bz) / det
        return max(_q_eval(q, pos[0], pos[1], pos[2]), 0.0)
    best = np.inf
    for s in range(3):
        w = 0.5 * s  # endpoint a, the midpoint, endpoint b
        x = (1 - w) * P[a, 0] + w * P[b, 0]
        y = (1 - w) * P[a, 1] + w * P[b, 1]
        z = (1 - w) * P[a, 2] + w * P[b, 2]
        c = _q_eval(q, x, y, z)
        if c < best:
            best = c
            pos[0], pos[1], pos[2] = x, y, z
    return max(best, 0.0)


def compact(positions: np.ndarray, faces: np.ndarray) -> tuple[TriMesh, np.ndarray]:
    """The mesh of `faces` over the vertices they use, in their original order: (mesh, the
    original id of each kept vertex)."""
    used = np.zeros(len(positions), dtype=bool)
    used[faces.reshape(-1)] = True
    ids = np.flatnonzero(used)
    remap = np.full(len(positions), -1, dtype=np.int64)
    remap[ids] = np.arange(len(ids))
    return TriMesh(positions[ids], remap[faces]), ids
