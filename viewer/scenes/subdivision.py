"""The `subdivision` scene: a base mesh (built-in or any OBJ file), a scheme and a level; the
control cage, polygon edges and the mesh checks of the half-edge structure in the stats."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from geometry import primitives
from geometry.errors import GeometryError
from geometry.halfedge import mesh_stats
from geometry.io_obj import read_obj
from geometry.polymesh import PolyMesh
from geometry.subdivision import SCHEMES, max_level, predict_faces, subdivide_levels
from viewer.params import param
from viewer.resources import asset_dir
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry
from viewer.scenes.shading import triangle_list_geometry

MAX_FACES = 2_000_000  # the face budget: a level over it is refused before any work
EDGE_COUNT_FACES = 300_000  # above this the result's edges (for E and χ) are not counted: ~1 s
ASSETS = {
    "bunny": "bunny.obj",
    "spot_cage": "spot/spot_control_mesh.obj",
    "spot": "spot/spot_triangulated.obj",
    "suzanne": "suzanne.obj",
    "bob": "bob/bob_tri.obj",
    "blub": "blub/blub_triangulated.obj",
}
BUILT_IN = ("cube", "tetrahedron", "octahedron", "icosahedron", *ASSETS)
CAGE_COLOR = (0.85, 0.25, 0.15)
EDGE_COLOR = (0.10, 0.10, 0.12)


@dataclass(frozen=True)
class SubdivisionParams:
    mesh: str = param("cube", help=f"A built-in mesh ({', '.join(BUILT_IN)}) or the path of an .obj file")
    scheme: str = param("catmull-clark", choices=SCHEMES, help="Subdivision scheme")
    level: int = param(2, min=0, max=8, step=1, help="Subdivision steps (refused above the face budget)")
    cage: bool = param(True, help="Show the control cage (the base mesh's edges)")
    edges: bool = param(False, help="Show the polygon edges of the result (quads stay quads)")
    normals: str = param("vertex", choices=("vertex", "facet", "file"),
                         help="Averaged vertex normals, facet normals, or the OBJ file's own normals (level 0)")
    up: str = param("y", choices=("y", "z"), help="The up axis of OBJ files (most are y-up; the view is z-up)")


def _cube_quads() -> PolyMesh:
    """The cube of geometry.primitives with its six square faces as quads (Catmull-Clark's classic)."""
    c = primitives.cube()
    quads = np.array([(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)])
    return PolyMesh.from_faces(c.positions, quads)


@lru_cache(maxsize=16)
def base_mesh(name: str, stamp: float = 0.0, up: str = "y"):
    """The base mesh by name or path (stamp: the file's mtime, so an edited file is read again).
    OBJ files with y up are turned to z up by a rotation of 90° about x (orientation kept)."""
    if name == "cube":
        return _cube_quads()
    if name in ("tetrahedron", "octahedron", "icosahedron"):
        return getattr(primitives, name)()
    path = asset_dir() / ASSETS[name] if name in ASSETS else Path(name).expanduser()
    if name not in ASSETS and path.suffix.lower() != ".obj":
        raise GeometryError(f"subdivision.mesh={name!r}: not a built-in mesh ({', '.join(BUILT_IN)}) "
                            "nor an .obj file")
    mesh = read_obj(path).to_polymesh()
    if up == "y":
        mesh = PolyMesh(_z_up(mesh.positions), mesh.face_indices, mesh.face_sizes)
    return mesh


def _z_up(v: np.ndarray) -> np.ndarray:
    """(x, y, z) -> (x, -z, y): 90° about x, a rotation (determinant +1), so windings stay outward."""
    x, y, z = np.asarray(v, dtype=np.float64).T
    return np.column_stack([x, -z, y])


def file_normals_geometry(name: str, p) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The base mesh with the normals written in its OBJ file, per corner (the vn of `f v//vn`)."""
    path = asset_dir() / ASSETS[name] if name in ASSETS else Path(name).expanduser()
    if name in BUILT_IN and name not in ASSETS:
        raise GeometryError(f"subdivision.normals=file: {name!r} is built in and has no file; valid: vertex, facet")
    obj = read_obj(path)
    corners = obj.to_polymesh().triangulate_corners()
    vn = obj.face_normals[corners]
    if (vn < 0).any():
        raise GeometryError(f"subdivision.normals=file: {path} has faces without normals (no v//vn); "
                            "valid here: vertex, facet")
    positions = obj.positions[obj.face_vertices[corners]].reshape(-1, 3)
    normals = obj.normals[vn].reshape(-1, 3)
    normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-30)
    if p.up == "y":
        positions, normals = _z_up(positions), _z_up(normals)
    return positions, np.arange(len(positions)).reshape(-1, 3), normals


def _mesh_key(name: str) -> tuple[str, float]:
    if name in BUILT_IN:
        return name, 0.0
    path = Path(name).expanduser()
    return str(path), path.stat().st_mtime if path.exists() else 0.0


@lru_cache(maxsize=32)
def subdivided(name: str, stamp: float, up: str, scheme: str, level: int):
    """Level `level` of `scheme`, built from the cached level below it (so a slider is cheap)."""
    base = base_mesh(name, stamp, up)
    if level == 0:
        return base
    previous = subdivided(name, stamp, up, scheme, level - 1) if level > 1 else base
    return next(iter(subdivide_levels(previous, scheme, 1, max_faces=MAX_FACES)))


@lru_cache(maxsize=16)
def base_stats(name: str, stamp: float, up: str) -> dict:
    """The half-edge checks of the base mesh, for the stats panel (cached: 0.1-0.5 s on big meshes)."""
    return mesh_stats(base_mesh(name, stamp, up)).summary()


def _edges(mesh) -> np.ndarray:
    """Unique undirected edges of a TriMesh or PolyMesh, as segment endpoints (2K, 3)."""
    poly = mesh if isinstance(mesh, PolyMesh) else PolyMesh.from_trimesh(mesh)
    return poly.positions[poly.edges().ravel()]


class SubdivisionScene(Scene):
    name = "subdivision"
    title = "Subdivision surfaces: Loop, Catmull-Clark, Butterfly, √3"
    Params = SubdivisionParams
    presets = {
        "cube-cc": {},
        "icosahedron-loop": {"subdivision": {"mesh": "icosahedron", "scheme": "loop", "level": 2}},
        "spot-cage-cc": {"subdivision": {"mesh": "spot_cage", "level": 2}},
        "bunny-butterfly": {"subdivision": {"mesh": "bunny", "scheme": "butterfly", "level": 1, "cage": False}},
        "octahedron-sqrt3": {"subdivision": {"mesh": "octahedron", "scheme": "sqrt3", "level": 2, "edges": True}},
    }

    @staticmethod
    def slider(p: SubdivisionParams, key: str):
        """The level slider stops at the face budget and shows the level's face count."""
        if key != "level":
            return None
        try:
            name, stamp = _mesh_key(p.mesh)
            base = base_mesh(name, stamp, p.up)
        except (GeometryError, OSError):
            return None
        top = max_level(p.scheme, base, MAX_FACES, limit=8)
        return top, f"({predict_faces(p.scheme, base, p.level):,} faces)"

    def build(self, p: SubdivisionParams) -> SceneGeometry:
        name, stamp = _mesh_key(p.mesh)
        base = base_mesh(name, stamp, p.up)
        faces = predict_faces(p.scheme, base, p.level)
        if faces > MAX_FACES:
            raise GeometryError(f"subdivision.level={p.level}: {p.scheme} would make {faces:,} faces, over the "
                                f"budget of {MAX_FACES:,}")
        result = subdivided(name, stamp, p.up, p.scheme, p.level)
        tri = result.to_trimesh() if isinstance(result, PolyMesh) else result
        stats = base_stats(name, stamp, p.up)
        nf = result.n_faces
        e = len(result.edges()) if nf <= EDGE_COUNT_FACES else None
        info = {
            "base V/E/F": f"{stats['V']} / {stats['E']} / {stats['F']}",
            "base χ, genus": f"{stats['χ']}, {stats['genus']}",
            "boundary loops": stats["boundary loops"],
            "extraordinary vertices": stats["extraordinary vertices"],
            "valences": stats["valences"],
            f"level {p.level} V/E/F": f"{result.n_vertices} / {e if e is not None else '-'} / {nf}",
            f"level {p.level} χ": result.n_vertices - e + nf if e is not None else "- (large mesh)",
            f"level {p.level + 1} would be": f"{predict_faces(p.scheme, base, p.level + 1):,} faces",
        }
        if p.normals == "file":
            if p.level:
                raise GeometryError("subdivision.normals=file: the file's normals belong to the base mesh; "
                                    "use level 0, or vertex / facet normals")
            positions, faces, normals = file_normals_geometry(name, p)
            geometry = SceneGeometry(positions, normals, [Draw("triangles", faces)], info=info)
            info["normals"] = "from the file (vn per corner)"
        else:
            geometry = triangle_list_geometry(tri.positions, tri.faces, p.normals, "area", info=info)
        if p.cage and p.level > 0:
            geometry.lines.append(Lines(_edges(base), "lines", CAGE_COLOR, 1.4))
        if p.edges:
            geometry.lines.append(Lines(_edges(result), "lines", EDGE_COLOR, 1.0))
        geometry.frame = base.positions
        return geometry
