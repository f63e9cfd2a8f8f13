"""The `deform` scene: the course's mesh deformation (geometry/deformation/). Free-form deformation
(Sederberg & Parry 1986): a Bernstein lattice around the mesh whose control points a preset moves
(bend, twist, taper) and the user drags in the view; as-rigid-as-possible editing (Sorkine &
Alexa 2007): the far end of the mesh is a handle dragged in the view while the near end stays
fixed, with the energy per iteration charted and the edge lengths compared with naive Laplacian
editing (which the stats measure too).

Everything the user changes is a setting — the dragged lattice points (`deform.moved`, absolute
positions by lattice index), the handle's offset (`deform.handle`) and the fixed and handle
regions picked on the mesh (`deform.fixed`, `deform.handles`: 'vertex:radius' lists, a click in
the view with picking on and `deform.pick` set adds one) — so an edited deformation saves and
renders like any other. The solver's factorization is cached per mesh and handle set,
so a drag only re-runs the iterations.
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from geometry.deformation import (ARAP_PRESETS, FFD_PRESETS, ArapSolver, Lattice, arap_preset, bar, control_points,
                                  ffd, ffd_normals, ffd_preset)
from geometry.deformation.regions import edge_graph, region
from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.normals import vertex_normals
from viewer.chart import Chart, Series
from viewer.params import Numbers, param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, Source
from viewer.scenes.simplify_input import original_mesh
from viewer.scenes.subdivision import BUILT_IN, mesh_key

METHODS = ("ffd", "arap")
PRESETS = tuple(dict.fromkeys((*FFD_PRESETS, *ARAP_PRESETS)))
LATTICE_COLOR = (0.20, 0.35, 0.80)
FIXED_COLOR = (0.15, 0.40, 0.85)
HANDLE_COLOR = (0.95, 0.50, 0.05)
PICK_MODES = ("none", "fixed", "handle")
CLEAR = "clear picked regions"  # the panel's button (DeformScene.buttons)
BAR = "bar"  # the demo bar (geometry/deformation/shapes.py): not a file, not a subdivision mesh

# the last build's lattice points / handle centre per settings key: the window's drag picks from
# these on the UI thread, which must not read mesh files (Scene.handles3d)
_HANDLES: OrderedDict[tuple, np.ndarray] = OrderedDict()
HANDLES_KEPT = 32  # a drag makes a new key per step: keep the last few (the one on screen among them)


def _remember_handles(p, points: np.ndarray) -> None:
    _HANDLES[_key(p)] = points
    _HANDLES.move_to_end(_key(p))
    while len(_HANDLES) > HANDLES_KEPT:
        _HANDLES.popitem(last=False)


@dataclass(frozen=True)
class DeformParams:
    method: str = param("ffd", choices=METHODS,
                        help="Free-form deformation by a Bernstein lattice (Sederberg & Parry 1986), or "
                             "as-rigid-as-possible editing with handles (Sorkine & Alexa 2007)")
    mesh: str = param("spot", path=True, names=(*BUILT_IN, BAR),
                      help=f"A built-in mesh ({', '.join((*BUILT_IN, BAR))}) or the path of an .obj file")
    preset: str = param("bend", choices=PRESETS,
                        help="FFD: none, bend, twist or taper of the lattice; ARAP: bend, twist or lift of the "
                             "far end (the near end stays fixed)")
    amount: float = param(1.0, min=-4.0, max=4.0, step=0.05, help="The preset's strength, as a multiple of its default")
    lattice: Numbers = param((4.0, 4.0, 4.0), min=1.0, max=10.0, length=(3, 3),
                             help="FFD: the lattice's degrees l, m, n along x, y, z: (l+1)(m+1)(n+1) control points",
                             visible_when={"method": "ffd"})
    moved: str = param("", help="FFD: lattice points dragged by hand, 'i,j,k: x,y,z; ...' (drag them in the window)",
                       visible_when={"method": "ffd"})
    show_lattice: bool = param(True, help="FFD: draw the lattice and its control points",
                               visible_when={"method": "ffd"})
    handle: Numbers = param((0.0, 0.0, 0.0), min=-100.0, max=100.0, length=(3, 3),
                            help="ARAP: the handle's offset from where the preset puts it (drag it in the window)",
                            visible_when={"method": "arap"})
    iterations: int = param(10, min=0, max=200, step=1, help="ARAP: local/global iterations",
                            visible_when={"method": "arap"})
    weights: str = param("cotangent", choices=("cotangent", "uniform"), help="ARAP: edge weights",
                         visible_when={"method": "arap"})
    fixed: str = param("", help="ARAP: fixed regions 'vertex:radius; ...', the radius a fraction of the mesh's "
                                "longest side, along the surface; empty: the preset's near end",
                       visible_when={"method": "arap"})
    handles: str = param("", help="ARAP: handle regions 'vertex:radius; ...', moved by the preset and the offset; "
                                  "empty: the preset's far end. A vertex in both is a handle",
                         visible_when={"method": "arap"})
    pick: str = param("none", choices=PICK_MODES, label="a click adds",
                      help="ARAP: what a click on the mesh adds with picking on (P): a fixed region, a handle "
                           "region, or nothing", visible_when={"method": "arap"})
    radius: float = param(0.08, min=0.0, max=1.0, step=0.01, label="region radius",
                          help="ARAP: the radius of a region a click adds, a fraction of the mesh's longest side",
                          visible_when={"method": "arap"})


@lru_cache(maxsize=4)
def rest_mesh(name: str, stamp: float) -> TriMesh:
    if name == BAR:
        return bar()
    return original_mesh(name, stamp)


def _lattice_shape(p: DeformParams) -> tuple[int, int, int]:
    if any(v != int(v) for v in p.lattice):
        raise GeometryError(f"deform.lattice: degrees are whole numbers, got {','.join(f'{v:g}' for v in p.lattice)}")
    return tuple(int(v) for v in p.lattice)  # type: ignore[return-value]


def _short(entry: str, most: int = 40) -> str:
    """An entry as an error quotes it: its repr, cut to `most` characters (a pasted megabyte
    must not become the error line)."""
    text = repr(entry)
    return text if len(text) <= most else text[: most - 4] + "...'"


def _entries(text: str, key: str):
    """The non-empty '; '-separated entries of a list setting, each with the words an error about
    it starts with (the key, the entry's number and the entry, cut short)."""
    for k, entry in enumerate(e.strip() for e in text.split(";")):
        if entry:
            yield f"{key} entry {k + 1} ({_short(entry)})", entry


def parse_moved(text: str, shape) -> dict[tuple[int, int, int], np.ndarray]:
    """deform.moved: 'i,j,k: x,y,z; ...' -> {(i, j, k): position}; errors name the entry."""
    out = {}
    for where, entry in _entries(text, "deform.moved"):
        index, colon, xyz = entry.partition(":")
        try:
            ijk = tuple(int(v) for v in index.split(","))
            pos = np.array([float(v) for v in xyz.split(",")])
        except ValueError:
            raise GeometryError(f"{where}: write 'i,j,k: x,y,z' (lattice index, then the point's position)") from None
        if not colon or len(ijk) != 3 or pos.shape != (3,) or not np.isfinite(pos).all():
            raise GeometryError(f"{where}: write 'i,j,k: x,y,z' (three whole indices, three finite numbers)")
        if not all(0 <= a <= n for a, n in zip(ijk, shape)):
            raise GeometryError(f"{where}: index out of the lattice; "
                                f"valid: 0..{shape[0]}, 0..{shape[1]}, 0..{shape[2]}")
        out[ijk] = pos
    return out


def parse_regions(text: str, key: str, n_vertices: int) -> list[tuple[int, float]]:
    """deform.fixed / deform.handles: 'vertex:radius; ...' -> [(vertex, radius)]; errors name the
    key and the entry, and say what is valid."""
    out = []
    for where, entry in _entries(text, key):
        vertex, colon, radius = entry.partition(":")
        try:
            v, r = int(vertex), float(radius)
        except ValueError:
            raise GeometryError(f"{where}: write 'vertex:radius' (a vertex index, then a radius as a fraction of "
                                "the mesh's longest side)") from None
        if not colon or not 0 <= v < n_vertices:
            raise GeometryError(f"{where}: the vertex must be one of the mesh's, valid: 0..{n_vertices - 1}")
        if not 0.0 <= r <= 1.0:
            raise GeometryError(f"{where}: the radius must be in 0..1 (a fraction of the mesh's longest side)")
        out.append((v, r))
    return out


def _has_regions(text: str) -> bool:
    """Whether a region setting has an entry (parse_regions' entries)."""
    return any(True for _ in _entries(text, ""))


def _key(p: DeformParams) -> tuple:
    return (p.method, p.mesh, p.preset, p.amount, tuple(p.lattice), p.moved, tuple(p.handle), p.weights, p.fixed,
            p.handles)


class DeformScene(Scene):
    name = "deform"
    title = "Deformation: free-form lattices and as-rigid-as-possible handles"
    Params = DeformParams
    presets = {
        "ffd-bend": {},
        "ffd-twist": {"deform": {"preset": "twist"}},
        "ffd-taper": {"deform": {"preset": "taper"}},
        "arap-bend": {"deform": {"method": "arap", "mesh": BAR, "preset": "bend"}},
        "arap-twist": {"deform": {"method": "arap", "mesh": BAR, "preset": "twist"}},
        "arap-lift": {"deform": {"method": "arap", "mesh": BAR, "preset": "lift"}},
        # regions picked on spot: the four hooves fixed, the snout the handle, turned aside
        "arap-regions": {"deform": {"method": "arap", "mesh": "spot", "preset": "lift",
                                    "fixed": "577:0.1; 572:0.1; 289:0.1; 284:0.1", "handles": "1453:0.2"}},
    }

    def build(self, p: DeformParams) -> SceneGeometry:
        name, stamp = mesh_key(p.mesh)
        mesh = rest_mesh(name, stamp)
        if p.method == "ffd":
            return self._ffd(p, mesh)
        return self._arap(p, mesh, name, stamp)

    def _ffd(self, p: DeformParams, mesh: TriMesh) -> SceneGeometry:
        if p.preset not in FFD_PRESETS:
            raise GeometryError(f"deform.preset={p.preset}: for method=ffd, valid: {', '.join(FFD_PRESETS)}")
        shape = _lattice_shape(p)
        lattice = Lattice.around(mesh.positions, shape)
        control = ffd_preset(p.preset, lattice, FFD_PRESETS[p.preset].amount * p.amount).copy()
        moved = parse_moved(p.moved, shape)
        for ijk, pos in moved.items():
            control[ijk] = pos
        positions = ffd(lattice, control, mesh.positions)
        normals = ffd_normals(lattice, control, mesh.positions, vertex_normals(mesh.positions, mesh.faces))
        _remember_handles(p, control.reshape(-1, 3))
        info = {"lattice": f"{shape[0]} x {shape[1]} x {shape[2]} (degrees), {control[..., 0].size} control points",
                "mesh V / F": f"{mesh.n_vertices:,} / {mesh.n_faces:,}",
                "moved by hand": str(len(moved))}
        g = SceneGeometry(positions, normals, [Draw("triangles", mesh.faces)], info=info,
                          source=Source(TriMesh(positions, mesh.faces), name=f"{p.mesh}-ffd-{p.preset}"))
        if p.show_lattice:
            g.lines += lattice_lines(control)
        rest = control_points(lattice).reshape(-1, 3)
        g.frame = np.concatenate([rest, control.reshape(-1, 3)])  # the view holds still as points move
        return g

    def _arap(self, p: DeformParams, mesh: TriMesh, name: str, stamp: float) -> SceneGeometry:
        if p.preset not in ARAP_PRESETS:
            raise GeometryError(f"deform.preset={p.preset}: for method=arap, valid: {', '.join(ARAP_PRESETS)}")
        solver = _solver(name, stamp, p.weights, p.fixed, p.handles)
        fixed, handles = solver.fixed, solver.handles
        _, _, targets = arap_preset(p.preset, mesh, ARAP_PRESETS[p.preset].amount * p.amount, fixed, handles)
        targets = targets + np.asarray(p.handle)
        # from the solver's own start every time, never the last drag's result: the picture
        # depends on the settings alone (a saved settings file renders it again)
        result = solver.solve(targets, p.iterations)
        positions = result.positions
        _remember_handles(p, targets.mean(axis=0)[None])
        picked = _has_regions(p.fixed) or _has_regions(p.handles)
        info = {"mesh V / F": f"{mesh.n_vertices:,} / {mesh.n_faces:,}",
                "fixed / handle vertices": f"{len(fixed):,} / {len(handles):,}"
                + (" (picked regions)" if picked else " (the preset's ends)"),
                "energy (last iteration)": f"{result.energies[-1]:.4g}"}
        info.update(edge_stretch(mesh, positions, solver.laplacian_editing(targets)))  # the same factorization
        g = SceneGeometry(positions, vertex_normals(positions, mesh.faces), [Draw("triangles", mesh.faces)],
                          info=info, source=Source(TriMesh(positions, mesh.faces), name=f"{p.mesh}-arap-{p.preset}",
                                                   fields=_pick_fields(mesh.faces)))
        g.lines += [Lines(positions[fixed], "points", FIXED_COLOR, 4.0, label="fixed vertices"),
                    Lines(positions[handles], "points", HANDLE_COLOR, 4.0, label="handle vertices (drag them)")]
        if len(result.energies) > 1:
            e = np.asarray(result.energies, np.float64)
            g.chart = Chart("ARAP energy per iteration", "iteration", tuple(float(i) for i in range(len(e))),
                            (Series("energy", tuple(float(v) for v in e), HANDLE_COLOR),))
        g.frame = np.concatenate([mesh.positions, positions])
        return g

    @staticmethod
    def picked(p: DeformParams, fields: dict) -> DeformParams:
        """A click on the mesh adds a region of `deform.radius` around the picked vertex to the
        fixed or the handle regions, as `deform.pick` says."""
        vertex = fields.get("vertex")
        if p.method != "arap" or p.pick == "none" or vertex is None:
            return p
        entry = f"{int(vertex)}:{p.radius:g}"
        key = "fixed" if p.pick == "fixed" else "handles"
        old = getattr(p, key).strip().rstrip(";").strip()
        return dataclasses.replace(p, **{key: f"{old}; {entry}" if old else entry})

    @staticmethod
    def buttons(p: DeformParams) -> tuple[str, ...]:
        return (CLEAR,) if p.method == "arap" and (p.fixed or p.handles) else ()

    @staticmethod
    def press(p: DeformParams, button: str) -> DeformParams:
        return dataclasses.replace(p, fixed="", handles="") if button == CLEAR else p

    @staticmethod
    def handles3d(p: DeformParams) -> np.ndarray:
        return _HANDLES.get(_key(p), np.zeros((0, 3)))

    @staticmethod
    def move_handle3d(p: DeformParams, index: int, xyz) -> DeformParams:
        if p.method == "arap":
            centre = _HANDLES.get(_key(p))
            if centre is None:
                return p
            offset = np.asarray(p.handle) + np.asarray(xyz) - centre[0]
            return dataclasses.replace(p, handle=tuple(float(round(v, 6)) for v in offset))
        shape = _lattice_shape(p)
        ijk = np.unravel_index(index, tuple(n + 1 for n in shape))
        moved = parse_moved(p.moved, shape)
        moved[tuple(int(v) for v in ijk)] = np.asarray(xyz)
        text = "; ".join(f"{i},{j},{k}: " + ",".join(f"{v:.6g}" for v in pos) for (i, j, k), pos in moved.items())
        return dataclasses.replace(p, moved=text)


def _pick_fields(faces: np.ndarray):
    """Source.fields for picking: the vertex a click names (a face's first corner when the
    panel picks faces), which `picked` grows a region around."""
    def fields(kind: str, index: int) -> dict:
        if kind == "vertex":
            return {"vertex": int(index)}
        if kind == "face" and 0 <= index < len(faces):
            return {"vertex": int(faces[index][0])}
        return {}
    return fields


@lru_cache(maxsize=2)
def _operators(name: str, stamp: float, weights: str) -> tuple[ArapSolver, object]:
    """The solver of the preset's end regions (the same for every preset: only where the handle
    goes differs) and the mesh's edge graph; its operators (weights, Laplacian) serve every
    other handle set."""
    mesh = rest_mesh(name, stamp)
    fixed, handles, _ = arap_preset("lift", mesh)
    return ArapSolver(mesh, fixed, handles, weights), edge_graph(mesh)


def user_region(mesh: TriMesh, text: str, key: str, graph) -> np.ndarray | None:
    """The vertices of the regions in setting `key` (None when it is empty: the preset's end)."""
    entries = parse_regions(text, key, mesh.n_vertices)
    if not entries:
        return None
    long_side = float(np.ptp(mesh.positions, axis=0).max())
    return region(mesh, [v for v, _ in entries], [r * long_side for _, r in entries], graph)


@lru_cache(maxsize=8)
def _solver(name: str, stamp: float, weights: str, fixed_text: str = "", handles_text: str = "") -> ArapSolver:
    """The factorization for a mesh and handle set (the preset's end regions, which its amount
    does not change, or the picked ones), kept across drags and the amount slider; a new handle
    set re-factorizes with the mesh's operators kept (`with_constraints`)."""
    mesh = rest_mesh(name, stamp)
    base, graph = _operators(name, stamp, weights)
    if not _has_regions(fixed_text) and not _has_regions(handles_text):
        return base
    fixed = user_region(mesh, fixed_text, "deform.fixed", graph)
    handles = user_region(mesh, handles_text, "deform.handles", graph)
    fixed = base.fixed if fixed is None else fixed
    handles = base.handles if handles is None else handles
    fixed = np.setdiff1d(fixed, handles)  # a vertex in both moves: the later, finer intent
    try:
        return base.with_constraints(fixed, handles)
    except GeometryError as exc:  # an unconstrained part: say which settings made the sets
        raise GeometryError(f"deform.fixed / deform.handles: {exc}") from None


def lattice_lines(control: np.ndarray) -> list[Lines]:
    """The lattice's edges along its three directions, and its control points."""
    segs = []
    for axis in range(3):
        a = np.moveaxis(control, axis, 0)
        segs.append(np.stack([a[:-1], a[1:]], axis=-2).reshape(-1, 3))
    return [Lines(np.concatenate(segs), "lines", LATTICE_COLOR, 1.0, label="FFD lattice"),
            Lines(control.reshape(-1, 3), "points", LATTICE_COLOR, 6.0, label="control points (drag them)")]


def edge_stretch(mesh: TriMesh, arap: np.ndarray, naive: np.ndarray) -> dict[str, str]:
    """The course's comparison: how much edge lengths change, ARAP against Laplacian editing."""
    e = mesh.edges()
    rest = np.linalg.norm(mesh.positions[e[:, 0]] - mesh.positions[e[:, 1]], axis=1)
    out = {}
    for label, p in (("ARAP", arap), ("Laplacian editing", naive)):
        now = np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1)
        change = np.abs(now / np.where(rest > 0, rest, 1.0) - 1.0)
        out[f"edge length change, {label}"] = f"mean {change.mean() * 100:.2f} %, max {change.max() * 100:.1f} %"
    return out
