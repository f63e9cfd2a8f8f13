"""The `subdivision` scene: a base mesh (built-in or any OBJ file), a scheme and a level; the
control cage, polygon edges and the mesh checks of the half-edge structure in the stats."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache, partial
from pathlib import Path

import numpy as np

from geometry import primitives
from geometry.connectivity.orientation import orient_consistently, orient_faces
from geometry.errors import GeometryError
from geometry.meshcheck import mesh_stats
from geometry.obj import read_obj
from geometry.polymesh import PolyMesh, as_polymesh
from geometry.subdivision import SCHEMES, max_level, predict_faces, subdivide_levels
from viewer.params import Not, param
from viewer.resources import asset_dir
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, report_progress
from viewer.scenes.shading import triangle_list_geometry

MAX_FACES = 2_000_000  # the face budget: a level over it is refused before any work
MAX_LEVEL = 8
EDGE_COUNT_FACES = 300_000  # above this the result's edges (for E and χ) are not counted: ~1 s
ASSETS = {
    "bunny": "bunny.obj",
    "spot_cage": "spot/spot_control_mesh.obj",
    "spot": "spot/spot_triangulated.obj",
    "suzanne": "suzanne.obj",
    "bob": "bob/bob_tri.obj",
    "blub": "blub/blub_triangulated.obj",
}
ASSET_UP = {
    "bunny": "y",
    "spot_cage": "y",
    "spot": "y",
    "suzanne": "z",  # a Blender export in Blender's own axes: its face looks along -y, its top is +z
    "bob": "y",
    "blub": "y",
}
"""The up axis each shipped mesh was written with (assets/PROVENANCE.md); `subdivision.up` is for
other OBJ files, so a built-in mesh always stands upright."""
BUILT_IN = ("cube", "tetrahedron", "octahedron", "icosahedron", *ASSETS)
TRIANGLE_SCHEMES = ("loop", "butterfly", "sqrt3")
"""Schemes defined on triangles only: a polygon base mesh is triangulated for them (ear clipping
in each face's plane), and the stats say so."""
CAGE_COLOR = (0.85, 0.25, 0.15)
EDGE_COLOR = (0.10, 0.10, 0.12)


def mesh_param(default: str):
    """The `mesh` parameter of the scenes that read a mesh by name or path (subdivision,
    simplify): the panel gives it the mesh chooser (built-in meshes, recent files, Open…)."""
    return param(default, path=True, names=BUILT_IN,
                 help=f"A built-in mesh ({', '.join(BUILT_IN)}) or the path of an .obj file")


@dataclass(frozen=True)
class SubdivisionParams:
    mesh: str = mesh_param("cube")
    scheme: str = param("catmull-clark", choices=SCHEMES, help="Subdivision scheme")
    level: int = param(2, min=0, max=MAX_LEVEL, step=1, help="Subdivision steps (refused above the face budget)")
    cage: bool = param(True, help="Show the control cage (the base mesh's edges)")
    edges: bool = param(False, help="Show the polygon edges of the result (Catmull-Clark's quads stay quads, "
                                    "Doo-Sabin's polygons stay polygons)")
    normals: str = param("vertex", choices=("vertex", "facet", "file"),
                         help="Averaged vertex normals, facet normals, or the OBJ file's own normals (level 0)")
    up: str = param("y", choices=("y", "z"), help="The up axis of OBJ files (most are y-up; the view is z-up)",
                    label="up axis", visible_when={"mesh": Not(*BUILT_IN)})  # built-in meshes know theirs
    orient: bool = param(False, help="Orient the faces consistently before subdividing: flip faces that disagree "
                                     "with their neighbours, closed parts outward (a file's own order otherwise)")


def _cube_quads() -> PolyMesh:
    """The cube of geometry.primitives with its six square faces as quads (Catmull-Clark's classic)."""
    c = primitives.cube()
    quads = np.array([(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)])
    return PolyMesh.from_faces(c.positions, quads)


@lru_cache(maxsize=16)
def base_mesh(name: str, stamp: float = 0.0, up: str = "y", orient: bool = False):
    """The base mesh by name or path (stamp: the file's mtime, so an edited file is read again).
    OBJ files with y up are turned to z up by a rotation of 90° about x (orientation kept);
    with `orient` its faces are flipped to agree with their neighbours (closed parts outward)."""
    up = up_axis(name, up)
    if orient:
        return _oriented(name, stamp, up)[0]
    if name == "cube":
        return _cube_quads()
    if name in ("tetrahedron", "octahedron", "icosahedron"):
        return getattr(primitives, name)()
    path = asset_dir() / ASSETS[name] if name in ASSETS else Path(name).expanduser()
    if name not in ASSETS and path.suffix.lower() != ".obj":
        raise GeometryError(f"subdivision.mesh={name!r}: not a built-in mesh ({', '.join(BUILT_IN)}) "
                            "nor an .obj file")
    mesh = read_obj(path).to_polymesh()
    if mesh.n_faces == 0:  # an empty or comment-only file is valid OBJ, but there is nothing to show
        raise GeometryError(f"subdivision.mesh: no faces in {path} (an OBJ file needs `f` lines); "
                            f"or a built-in mesh: {', '.join(BUILT_IN)}")
    if up == "y":
        mesh = PolyMesh(z_up(mesh.positions), mesh.face_indices, mesh.face_sizes)
    return mesh


def up_axis(name: str, up: str) -> str:
    """The up axis a mesh is read with: a shipped mesh's own, else `up` (subdivision.up)."""
    return ASSET_UP.get(name, up)


def z_up(v: np.ndarray) -> np.ndarray:
    """(x, y, z) -> (x, -z, y): 90° about x, a rotation (determinant +1), so windings stay outward."""
    x, y, z = np.asarray(v, dtype=np.float64).T
    return np.column_stack([x, -z, y])


def mesh_file(name: str, key: str) -> Path:
    """The OBJ file behind a mesh name (a shipped asset or a path); `key` (e.g. "subdivision.normals=file")
    names what asked, for the error a built-in mesh without a file gives."""
    if name in BUILT_IN and name not in ASSETS:
        raise GeometryError(f"{key}: {name!r} is built in and has no file; valid: vertex, facet")
    return asset_dir() / ASSETS[name] if name in ASSETS else Path(name).expanduser()


def file_normals_geometry(name: str, p) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The base mesh with the normals written in its OBJ file, per corner (the vn of `f v//vn`)."""
    path = mesh_file(name, "subdivision.normals=file")
    obj = read_obj(path)
    poly = obj.to_polymesh()
    corners = poly.triangulate_corners()
    if p.orient:  # the triangles of flipped faces run the other way; their normals stay the file's
        flip = orient_faces(poly).flip[poly.corner_face[corners[:, 0]]]
        corners[flip] = corners[flip][:, [0, 2, 1]]
    vn = obj.face_normals[corners]
    if (vn < 0).any():
        raise GeometryError(f"subdivision.normals=file: {path} has faces without normals (no v//vn); "
                            "valid here: vertex, facet")
    positions = obj.positions[obj.face_vertices[corners]].reshape(-1, 3)
    normals = obj.normals[vn].reshape(-1, 3)
    normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-30)
    if up_axis(name, p.up) == "y":
        positions, normals = z_up(positions), z_up(normals)
    return positions, np.arange(len(positions)).reshape(-1, 3), normals


def mesh_key(name: str) -> tuple[str, float]:
    if name in BUILT_IN:
        return name, 0.0
    path = Path(name).expanduser()
    return str(path), path.stat().st_mtime if path.exists() else 0.0


@lru_cache(maxsize=16)
def scheme_base(name: str, stamp: float, up: str, orient: bool, scheme: str):
    """The mesh `scheme` starts from: the base mesh, triangulated when the scheme takes only
    triangles and the mesh has other polygons (the default quad cube with Loop)."""
    base = base_mesh(name, stamp, up, orient)
    if scheme in TRIANGLE_SCHEMES and isinstance(base, PolyMesh) and not base.is_triangles:
        return base.to_trimesh()
    return base


_POLYGONS = {1: "point", 2: "segment", 4: "quad", 5: "pentagon", 6: "hexagon"}


def triangulated_line(base: PolyMesh, tri, scheme: str) -> str:
    """What triangulating `base` for `scheme` did, e.g. "6 quads → 12 triangles for loop"."""
    hist = base.face_size_histogram()
    def count(n: int, size: int) -> str:
        return f"{n} {_POLYGONS.get(size, 'triangle' if size == 3 else f'{size}-gon')}{'s' if n != 1 else ''}"

    parts = [count(n, size) for size, n in sorted(hist.items()) if size != 3]
    kept = f" (and {count(hist[3], 3)})" if 3 in hist else ""
    return f"{', '.join(parts)}{kept} → {count(tri.n_faces, 3)} for {scheme}"


@lru_cache(maxsize=32)
def subdivided(name: str, stamp: float, up: str, orient: bool, scheme: str, level: int):
    """Level `level` of `scheme`, built from the cached level below it (so a slider is cheap)."""
    base = scheme_base(name, stamp, up, orient, scheme)
    if level == 0:
        return base
    previous = subdivided(name, stamp, up, orient, scheme, level - 1) if level > 1 else base
    return next(iter(subdivide_levels(previous, scheme, 1, max_faces=MAX_FACES)))


FACE_POINT_SCHEMES = ("catmull-clark", "midpoint")
"""Schemes whose every child face holds exactly one new face point, numbered after the old
vertices ([V, V + F) at each level): that point names the parent face (a test checks it)."""


def origin(name: str, stamp: float, up: str, orient: bool, scheme: str, level: int, kind: str, index: int):
    """Where an element of level `level` comes from in the base mesh, where the scheme makes
    that well-defined: every scheme numbers the old vertices first, so a vertex below the base's
    count is that base vertex (moved by the scheme's mask); Catmull-Clark's and the midpoint
    scheme's faces each hold one face point, which names the parent face, level by level."""
    meshes = [subdivided(name, stamp, up, orient, scheme, k) for k in range(level + 1)]
    if scheme == "doo-sabin":
        return doo_sabin_origin([as_polymesh(m) for m in meshes], kind, index)
    counts = [m.n_vertices for m in meshes]
    if kind == "vertex":
        if index < counts[0]:
            return f"base vertex {index}" + (" (moved by the scheme)" if level else "")
        k = next(k for k in range(1, level + 1) if index < counts[k])
        return f"new at level {k}"
    if kind != "face" or scheme not in FACE_POINT_SCHEMES or level == 0:
        return None
    face = index
    for k in range(level, 0, -1):
        parent = as_polymesh(meshes[k - 1])
        points = [v for v in as_polymesh(meshes[k]).face(face) if counts[k - 1] <= v < counts[k - 1] + parent.n_faces]
        if len(points) != 1:
            return None
        face = int(points[0]) - counts[k - 1]
    return f"from base face {face}"


def doo_sabin_origin(meshes: list, kind: str, index: int) -> str | None:
    """Where a Doo–Sabin element comes from (geometry/subdivision/doo_sabin.py numbers them so):
    vertex k of a level is corner k of the level below; its first F faces are the faces below,
    in order, then one quad per interior edge, then one face per interior vertex."""
    level = len(meshes) - 1
    if level == 0 or kind not in ("vertex", "face"):
        return None
    k, what = level, ""
    if kind == "vertex":  # corner `index` of level - 1: it lies in that level's face ...
        below = meshes[k - 1]
        index = int(below.corner_face[index])
        k, what = k - 1, "a corner of "
    while k > 0:
        n_below = meshes[k - 1].n_faces
        if index >= n_below:
            made_by = "an edge" if index < n_below + _interior_edges(meshes[k - 1]) else "a vertex"
            return f"{what}a face made for {made_by} of level {k - 1}"
        k -= 1
    return f"{what}base face {index}" if what else f"from base face {index}"


def _interior_edges(poly) -> int:
    from geometry.connectivity.edges import edge_table

    return int((edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices).face_count == 2).sum())


@lru_cache(maxsize=64)
def level_range(name: str, stamp: float, up: str, scheme: str) -> tuple[int, tuple[int, ...]]:
    """The level slider's top (the highest level under the face budget) and the predicted faces
    of levels 0..MAX_LEVEL: once per mesh and scheme. Reads the mesh: the build worker only."""
    base = scheme_base(name, stamp, up, False, scheme)
    top = max_level(scheme, base, MAX_FACES, limit=MAX_LEVEL)
    return top, tuple(predict_faces(scheme, base, level) for level in range(MAX_LEVEL + 1))


SLIDER_RANGES = 64
_slider_ranges: dict[tuple, tuple[int, tuple[int, ...]]] = {}
"""(mesh as the parameter says it, up, scheme) -> what the last build of it found (level_range).
The panel's slider reads only this: it runs on the UI thread, which must never read a file (a
FIFO, a slow network share would freeze the window). Written by the build worker."""


def _remember_levels(key: tuple, levels: tuple[int, tuple[int, ...]]) -> None:
    _slider_ranges.pop(key, None)  # newest last: an edited file's range replaces the old one
    _slider_ranges[key] = levels
    while len(_slider_ranges) > SLIDER_RANGES:
        _slider_ranges.pop(next(iter(_slider_ranges)), None)


@lru_cache(maxsize=16)
def base_stats(name: str, stamp: float, up: str, orient: bool):
    """The mesh checks of the base mesh, for the stats panel (cached: 0.1-0.5 s on big meshes)."""
    return mesh_stats(base_mesh(name, stamp, up, orient))


@lru_cache(maxsize=16)
def _oriented(name: str, stamp: float, up: str):
    """(the consistently oriented base mesh, what orient_consistently found), computed once."""
    return orient_consistently(base_mesh(name, stamp, up))


def flipped_faces(name: str, stamp: float, up: str) -> int:
    return int(_oriented(name, stamp, up)[1].flip.sum())


def stats_lines(s, flipped: int | None) -> dict:
    """The base mesh's checks as panel lines; V, χ and the genus count the vertices faces use."""
    orientation = str(len(s.inconsistent_edges))
    if flipped is not None:
        orientation += f" (orient flipped {flipped} faces)"
    return {
        "base V/E/F": f"{s.n_vertices} / {s.n_edges} / {s.n_faces} (V: used by faces)",
        "base χ, genus": f"{s.euler_characteristic}, {s.genus}",
        "unused vertices": len(s.unreferenced_vertices),
        "boundary loops": s.n_boundary_loops,
        "non-manifold edges, their ends": f"{len(s.non_manifold_edges)}, {len(s.non_manifold_edge_vertices)}",
        "vertices with several fans": len(s.multi_fan_vertices),
        "inconsistently oriented edges": orientation,
        "non-orientable components": s.non_orientable_components,
        "extraordinary vertices": len(s.extraordinary_vertices),
        "valences": dict(s.valence_histogram),
    }


def _used(mesh) -> np.ndarray:
    """(V,) bool: the vertices faces use (subdivision carries a file's unused ones along)."""
    poly = mesh if isinstance(mesh, PolyMesh) else PolyMesh.from_trimesh(mesh)
    used = np.zeros(poly.n_vertices, dtype=bool)
    used[poly.face_indices] = True
    return used


def _used_vertices(mesh) -> int:
    return int(np.count_nonzero(_used(mesh)))


def _edges(mesh) -> np.ndarray:
    """Unique undirected edges of a TriMesh or PolyMesh, as segment endpoints (2K, 3)."""
    poly = mesh if isinstance(mesh, PolyMesh) else PolyMesh.from_trimesh(mesh)
    return poly.positions[poly.edges().ravel()]


class SubdivisionScene(Scene):
    name = "subdivision"
    title = "Subdivision surfaces: Loop, Catmull-Clark, Butterfly, √3, Doo-Sabin"
    Params = SubdivisionParams
    presets = {
        **{f"cube-cc-{k}": {"subdivision": {"level": k, "edges": True}} for k in range(4)},
        "icosahedron-loop": {"subdivision": {"mesh": "icosahedron", "scheme": "loop", "level": 2}},
        "spot-cage-cc": {"subdivision": {"mesh": "spot_cage", "level": 2}},
        "bunny-loop": {"subdivision": {"mesh": "bunny", "scheme": "loop", "level": 1, "cage": False}},
        # colored by a quantity: the extraordinary vertices Catmull-Clark keeps, their valences
        "spot-valence": {"subdivision": {"mesh": "spot_cage", "level": 1, "cage": False},
                         "display": {"quantity": "valence"}},
        # a dense wireframe fades with the triangles' size on screen instead of turning black
        "bunny-wireframe": {"subdivision": {"mesh": "bunny", "scheme": "loop", "level": 1, "cage": False},
                            "display": {"wireframe": True}},
        "octahedron-butterfly": {"subdivision": {"mesh": "octahedron", "scheme": "butterfly", "level": 2, "edges": True}},
        "octahedron-sqrt3": {"subdivision": {"mesh": "octahedron", "scheme": "sqrt3", "level": 2, "edges": True}},
        # the dual scheme: a face per face, edge and vertex; the cube's limit is smooth
        "cube-doo-sabin": {"subdivision": {"mesh": "cube", "scheme": "doo-sabin", "level": 3, "edges": True}},
    }

    @staticmethod
    def slider(p: SubdivisionParams, key: str):
        """The level slider stops at the face budget and shows the level's face count, once a
        build of this mesh and scheme has found them (the declared range until then)."""
        if key != "level":
            return None
        levels = _slider_ranges.get((p.mesh, p.up, p.scheme))
        if levels is None:
            return None
        top, faces = levels
        return top, f"({faces[p.level]:,} faces)"

    def build(self, p: SubdivisionParams) -> SceneGeometry:
        name, stamp = mesh_key(p.mesh)
        original = base_mesh(name, stamp, p.up, p.orient)
        base = scheme_base(name, stamp, p.up, p.orient, p.scheme)  # what the scheme subdivides
        levels = level_range(name, stamp, p.up, p.scheme)  # orientation changes no face count
        _remember_levels((p.mesh, p.up, p.scheme), levels)
        faces = levels[1][p.level]
        if faces > MAX_FACES:
            raise GeometryError(f"subdivision.level={p.level}: {p.scheme} would make {faces:,} faces, over the "
                                f"budget of {MAX_FACES:,}")
        for k in range(p.level + 1):  # level by level (each one cached): the window shows "level k+1 of n"
            result = subdivided(name, stamp, p.up, p.orient, p.scheme, k)
            if p.level:
                report_progress(k, p.level)
        tri = result.to_trimesh() if isinstance(result, PolyMesh) else result
        stats = base_stats(name, stamp, p.up, p.orient)
        nf = result.n_faces
        e = len(result.edges()) if nf <= EDGE_COUNT_FACES else None
        nv = _used_vertices(result)
        info = {
            **stats_lines(stats, flipped_faces(name, stamp, p.up) if p.orient else None),
            **({"base triangulated": triangulated_line(original, base, p.scheme)} if base is not original else {}),
            f"level {p.level} V/E/F": f"{nv} / {e if e is not None else '-'} / {nf}",
            f"level {p.level} χ": nv - e + nf if e is not None else "- (large mesh)",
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
            geometry = triangle_list_geometry(tri.positions, tri.faces, p.normals, "area", info=info, source=result,
                                              name=f"{Path(name).stem}-{p.scheme}-{p.level}")
            geometry.source.origin = partial(origin, name, stamp, p.up, p.orient, p.scheme, p.level)
        if p.cage and p.level > 0:
            geometry.lines.append(Lines(_edges(base), "lines", CAGE_COLOR, 1.4, label="base mesh (level 0)"))
        if p.edges:
            geometry.lines.append(Lines(_edges(result), "lines", EDGE_COLOR, 1.0, show_hidden=False,
                                        label=f"edges at level {p.level}" if p.cage and p.level else ""))
        geometry.frame = base.positions[_used(base)]  # a file's unused `v` lines are not framed
        return geometry
