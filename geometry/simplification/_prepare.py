"""Input checks and the starting connectivity shared by the edge-collapse methods (Melax, QEM).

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

from ..errors import GeometryError
from ..mesh import TriMesh
from . import _rings as R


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


def compact(positions: np.ndarray, faces: np.ndarray) -> tuple[TriMesh, np.ndarray]:
    """The mesh of `faces` over the vertices they use, in their original order: (mesh, the
    original id of each kept vertex)."""
    used = np.zeros(len(positions), dtype=bool)
    used[faces.reshape(-1)] = True
    ids = np.flatnonzero(used)
    remap = np.full(len(positions), -1, dtype=np.int64)
    remap[ids] = np.arange(len(ids))
    return TriMesh(positions[ids], remap[faces]), ids
