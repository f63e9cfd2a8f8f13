"""The simplify scene's input: the mesh to simplify, read once, and what its OBJ file carries
through the collapses, per corner with its seams kept (Hoppe 1999's wedges,
geometry/simplification/wedges.py): its normals (simplify.normals=file, so a crease stays sharp)
and its texture coordinates (simplify.attributes=uv, drawn as colours), one or both at once."""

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


def qem_options(method: str, weighting: str) -> dict:
    """The decimation options of the scene's settings: the planes' weighting is QEM's alone."""
    return {"weighting": weighting} if method == "qem" else {}


CARRIED = {"uv": "simplify.attributes=uv", "normal": "simplify.normals=file"}  # attribute -> the setting asking
_VALID = {"uv": "off", "normal": "vertex, facet"}  # what else those settings take
_WHAT = {"uv": "texture coordinates", "normal": "normals"}
_SHORT = {"uv": "UVs", "normal": "normals"}  # as the stats and the messages say them


def carried_names(attributes: str, normals: str) -> tuple[str, ...]:
    """The corner attributes the settings ask to carry, in a fixed order (the cache's key)."""
    return ("uv",) * (attributes == "uv") + ("normal",) * (normals == "file")


def check_carried(method: str, names: tuple[str, ...]) -> None:
    """Clustering merges cells, not edges: only the collapse methods carry corner attributes."""
    if names and method == "clustering":
        raise GeometryError(f"{CARRIED[names[0]]}: the collapse methods (qem, melax) carry the file's "
                            f"{_SHORT[names[0]]}; clustering does not; valid here: {_VALID[names[0]]}")


def _file_corners(name: str, stamp: float, attr: str, table: str, missing: str):
    """(the OBJ file, (F, 3) index into its `table` values per corner of the mesh's triangles), corner
    by corner as the triangulation takes them; a file without them, or triangulated otherwise, is refused."""
    if name in BUILT_IN and name not in ASSETS:
        raise GeometryError(f"{CARRIED[attr]}: {name!r} is built in and has no {_WHAT[attr]}; "
                            f"valid here: {_VALID[attr]}")
    path = mesh_file(name, CARRIED[attr])
    obj = read_obj(path)
    corners = obj.to_polymesh().triangulate_corners()
    index = getattr(obj, table)[corners]
    problem = (f"has corners without {_WHAT[attr]} ({missing})" if (index < 0).any() else
               "triangulates differently from the mesh shown"
               if not np.array_equal(obj.face_vertices[corners], original_mesh(name, stamp).faces) else None)
    if problem:
        raise GeometryError(f"{CARRIED[attr]}: {path} {problem}; valid here: {_VALID[attr]}")
    return obj, index


@lru_cache(maxsize=8)
def file_uvs(name: str, stamp: float) -> tuple[np.ndarray, np.ndarray]:
    """The OBJ file's texture coordinates per corner of the mesh's triangles: (values (T, 2), index (F, 3))."""
    obj, index = _file_corners(name, stamp, "uv", "face_texcoords", "no v/vt")
    return obj.texcoords[:, :2], index


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-30)


@lru_cache(maxsize=8)
def file_normals(name: str, stamp: float) -> tuple[np.ndarray, np.ndarray]:
    """The OBJ file's normals per corner of the mesh's triangles: (unit values (N, 3), turned as the
    mesh is (z up), index (F, 3)); a crease is a vertex whose corners name different normals."""
    obj, index = _file_corners(name, stamp, "normal", "face_normals", "no v//vn")
    normals = _unit(obj.normals)  # a file's vn need not be unit; interpolation wants them so
    return (z_up(normals) if up_axis(name, "y") == "y" else normals), index


@lru_cache(maxsize=16)
def with_corner_attributes(name: str, stamp: float, method: str, target: int, weighting: str = "uniform",
                           names: tuple[str, ...] = ("uv",)):
    """(mesh, {name: (values (W, d), index (F, 3))}): one decimate() carries each named attribute
    per corner, interpolated on its side of any seam or crease (Hoppe 1999's wedges,
    geometry/simplification/wedges.py). QEM keeps the UV seams by penalty planes, so with uvs this
    mesh is simplified again, not a level of the progressive mesh. The normals' creases get none:
    where the surface folds, its faces' planes keep the crease already, and a flat-shaded file
    (blub: a normal per face) would have every edge pinned and the shape lost. Carried normals are
    renormalized: an interpolated unit vector is shorter."""
    attributes = {"uv": lambda: file_uvs(name, stamp), "normal": lambda: (*file_normals(name, stamp), False)}
    d = decimate(original_mesh(name, stamp), method, target, corner_attributes={k: attributes[k]() for k in names},
                 **qem_options(method, weighting))
    carried = dict(d.corner_attributes)
    if "normal" in carried:
        values, index = carried["normal"]
        carried["normal"] = (_unit(values), index)
    return d.mesh, carried


def carried_info(mesh: TriMesh, carried: dict) -> str:
    """The stats' line: how many wedges each attribute has on how many vertices."""
    parts = [f"{_SHORT[k]} {len(values):,}" for k, (values, _) in carried.items()]
    kept = "seams kept (simplified again with their penalty planes)" if "uv" in carried else "creases kept"
    return f"the file's {' and '.join(_SHORT[k] for k in carried)} per corner: wedges {', '.join(parts)} on " \
           f"{mesh.n_vertices:,} vertices, {kept}"


def wedge_geometry(mesh: TriMesh, carried: dict, normals: str, info: dict, name: str) -> SceneGeometry:
    """One drawn vertex per distinct (vertex, uv wedge, normal wedge) of the corners (per corner for
    facet normals): coloured by the carried uv, lit by the carried normal (normals=file) or the
    welded mesh's own. A seam or a crease shows as a change of colour or light along an edge; an
    average across it would blur it."""
    corners = mesh.faces.reshape(-1)
    names = list(carried)
    if normals == "facet":
        chosen, faces = np.arange(len(corners)), np.arange(len(corners)).reshape(-1, 3)
    else:
        key = np.column_stack([corners] + [carried[k][1].reshape(-1) for k in names])
        _, chosen, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        faces = inverse.reshape(-1, 3)
    vertex_of = corners[chosen]
    if normals == "facet":
        n = np.repeat(face_normals(mesh.positions, mesh.faces), 3, axis=0)
    elif normals == "file":
        values, index = carried["normal"]
        n = values[index.reshape(-1)[chosen]]
    else:
        n = vertex_normals(mesh.positions, mesh.faces, weighting="area")[vertex_of]
    colors = None
    if "uv" in carried:
        values, index = carried["uv"]
        lo, hi = values.min(axis=0), values.max(axis=0)
        rgb = np.column_stack([np.clip((values - lo) / np.where(hi > lo, hi - lo, 1.0), 0, 1),
                               np.full(len(values), 0.35)])
        colors = rgb[index.reshape(-1)[chosen]]
    return SceneGeometry(mesh.positions[vertex_of], n, [Draw("triangles", faces)], info=info, colors=colors,
                         source=Source(mesh, vertex_of, name))



def same_triangles(a: TriMesh, b: TriMesh) -> bool:
    """Whether two meshes have the same triangles, however their vertices are numbered (a progressive
    mesh level orders them by removal time, decimate by input order)."""
    return a.n_faces == b.n_faces and np.array_equal(_triangle_rows(a), _triangle_rows(b))


def _triangle_rows(m: TriMesh) -> np.ndarray:
    """(F, 9) each triangle's corner positions from its (x, y, z)-smallest corner on, orientation
    kept, the rows sorted."""
    t = m.positions[m.faces]  # (F, 3, 3)

    def less(p, q):  # (F,) lexicographic p < q
        return (p[:, 0] < q[:, 0]) | ((p[:, 0] == q[:, 0]) & ((p[:, 1] < q[:, 1]) | ((p[:, 1] == q[:, 1]) & (p[:, 2] < q[:, 2]))))

    first = np.zeros(len(t), np.int64)
    for c in (1, 2):
        first = np.where(less(t[:, c], t[np.arange(len(t)), first]), c, first)
    rolled = t[np.arange(len(t))[:, None], (first[:, None] + np.arange(3)) % 3].reshape(len(t), 9)
    return rolled[np.lexsort(rolled.T[::-1])]
