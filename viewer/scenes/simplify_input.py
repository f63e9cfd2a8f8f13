"""The simplify scene's input: the mesh to simplify, read once, and what its OBJ file carries
through the collapses - its normals per vertex (simplify.normals=file) and its texture coordinates
per corner (simplify.attributes=uv: Hoppe 1999's wedges, geometry/simplification/wedges.py),
drawn coloured by them."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.normals import face_normals, vertex_normals
from geometry.obj import read_obj
from geometry.simplification import decimate
from viewer.scenes.base import Draw, SceneGeometry, Source
from viewer.scenes.subdivision import ASSETS, BUILT_IN, base_mesh, mesh_file, up_axis, z_up


@lru_cache(maxsize=8)
def original_mesh(name: str, stamp: float) -> TriMesh:
    """The mesh to simplify, as triangles (a polygon mesh is triangulated), read once."""
    mesh = base_mesh(name, stamp)
    return mesh if isinstance(mesh, TriMesh) else mesh.to_trimesh()


@lru_cache(maxsize=8)
def file_normals(name: str, stamp: float) -> np.ndarray:
    """(V, 3) the OBJ file's normals per vertex, turned as the mesh is (z up): the unit sum of the
    normals its corners name (the file's own where they agree; a crease's are averaged)."""
    path = mesh_file(name, "simplify.normals=file")
    obj = read_obj(path)
    has = obj.face_normals >= 0
    if not has.all():
        raise GeometryError(f"simplify.normals=file: {path} has corners without normals (no v//vn); "
                            "valid here: vertex, facet")
    summed = np.zeros((len(obj.positions), 3))
    np.add.at(summed, obj.face_vertices, obj.normals[obj.face_normals])
    normals = summed / np.maximum(np.linalg.norm(summed, axis=1, keepdims=True), 1e-30)
    return z_up(normals) if up_axis(name, "y") == "y" else normals


def qem_options(method: str, weighting: str) -> dict:
    """The decimation options of the scene's settings: the planes' weighting is QEM's alone."""
    return {"weighting": weighting} if method == "qem" else {}


@lru_cache(maxsize=16)
def with_file_normals(name: str, stamp: float, method: str, target: int, weighting: str = "uniform"):
    """(mesh, its carried unit normals): decimate() carries the file's normals through every
    collapse, interpolated at the kept vertex's new place along the edge (Garland & Heckbert 1998
    extend the quadrics with attributes instead; interpolation is what the course can check)."""
    d = decimate(original_mesh(name, stamp), method, target, attributes={"normal": file_normals(name, stamp)},
                 **qem_options(method, weighting))
    n = d.attributes["normal"]
    return d.mesh, n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)


@lru_cache(maxsize=8)
def file_uvs(name: str, stamp: float) -> tuple[np.ndarray, np.ndarray]:
    """The OBJ file's texture coordinates per corner of the mesh's triangles: (values (T, 2),
    index (F, 3)), corner by corner as the triangulation takes them."""
    if name in BUILT_IN and name not in ASSETS:
        raise GeometryError(f"simplify.attributes=uv: {name!r} is built in and has no texture coordinates; valid here: off")
    path = mesh_file(name, "simplify.attributes=uv")
    obj = read_obj(path)
    corners = obj.to_polymesh().triangulate_corners()
    vt = obj.face_texcoords[corners]
    problem = ("has corners without texture coordinates (no v/vt)" if (vt < 0).any() else
               "triangulates differently from the mesh shown"
               if not np.array_equal(obj.face_vertices[corners], original_mesh(name, stamp).faces) else None)
    if problem:
        raise GeometryError(f"simplify.attributes=uv: {path} {problem}; valid here: off")
    return obj.texcoords[:, :2], vt


@lru_cache(maxsize=16)
def with_uvs(name: str, stamp: float, method: str, target: int, weighting: str = "uniform"):
    """(mesh, uv values (W, 2), index (F, 3)): decimate() carries the file's UVs per corner,
    each corner interpolated on its side of any seam, and QEM keeps the seams by penalty planes
    (geometry/simplification/wedges.py); so this mesh is simplified again, not a level of the
    progressive mesh."""
    d = decimate(original_mesh(name, stamp), method, target, corner_attributes={"uv": file_uvs(name, stamp)},
                 **qem_options(method, weighting))
    values, index = d.corner_attributes["uv"]
    return d.mesh, values, index


def uv_geometry(mesh: TriMesh, values: np.ndarray, index: np.ndarray, normals: str, info: dict, name: str):
    """One drawn vertex per wedge (per corner for facet normals), coloured by its uv: a seam
    shows as a change of colour along an edge, an average across it would blur it."""
    lo, hi = values.min(axis=0), values.max(axis=0)
    rgb = np.column_stack([np.clip((values - lo) / np.where(hi > lo, hi - lo, 1.0), 0, 1), np.full(len(values), 0.35)])
    wedge_vertex = np.zeros(len(values), dtype=np.int64)
    wedge_vertex[index.reshape(-1)] = mesh.faces.reshape(-1)
    if normals == "facet":
        n = np.repeat(face_normals(mesh.positions, mesh.faces), 3, axis=0)
        positions, colors = mesh.positions[mesh.faces].reshape(-1, 3), rgb[index].reshape(-1, 3)
        faces, vertex_of = np.arange(3 * mesh.n_faces).reshape(-1, 3), mesh.faces.reshape(-1)
    else:
        n = vertex_normals(mesh.positions, mesh.faces, weighting="area")[wedge_vertex]
        positions, colors, faces, vertex_of = mesh.positions[wedge_vertex], rgb, index, wedge_vertex
    return SceneGeometry(positions, n, [Draw("triangles", faces)], info=info, colors=colors,
                         source=Source(mesh, vertex_of, name))
