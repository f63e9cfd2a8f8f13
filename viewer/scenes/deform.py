"""The `deform` scene: the course's mesh deformation (geometry/deformation/). Free-form deformation
(Sederberg & Parry 1986): a Bernstein lattice around the mesh whose control points a preset moves
(bend, twist, taper) and the user drags in the view; as-rigid-as-possible editing (Sorkine &
Alexa 2007): the far end of the mesh is a handle dragged in the view while the near end stays
fixed, with the energy per iteration charted and the edge lengths compared with naive Laplacian
editing (which the stats measure too).

Everything the user changes is a setting — the dragged lattice points (`deform.moved`, absolute
positions by lattice index) and the handle's offset (`deform.handle`) — so an edited deformation
saves and renders like any other. The solver's factorization is cached per mesh and handle set,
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
from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.normals import vertex_normals
from viewer.chart import Chart, Series
from viewer.params import Numbers, param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, Source
from viewer.scenes.simplify import original_mesh
from viewer.scenes.subdivision import BUILT_IN, mesh_key

METHODS = ("ffd", "arap")
PRESETS = tuple(dict.fromkeys((*FFD_PRESETS, *ARAP_PRESETS)))
LATTICE_COLOR = (0.20, 0.35, 0.80)
FIXED_COLOR = (0.15, 0.40, 0.85)
HANDLE_COLOR = (0.95, 0.50, 0.05)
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


@lru_cache(maxsize=4)
def rest_mesh(name: str, stamp: float) -> TriMesh:
    if name == BAR:
        return bar()
    return original_mesh(name, stamp)


def _lattice_shape(p: DeformParams) -> tuple[int, int, int]:
    if any(v != int(v) for v in p.lattice):
        raise GeometryError(f"deform.lattice: degrees are whole numbers, got {','.join(f'{v:g}' for v in p.lattice)}")
    return tuple(int(v) for v in p.lattice)  # type: ignore[return-value]


def parse_moved(text: str, shape) -> dict[tuple[int, int, int], np.ndarray]:
    """deform.moved: 'i,j,k: x,y,z; ...' -> {(i, j, k): position}; errors name the entry."""
    out = {}
    for k, entry in enumerate(e.strip() for e in text.split(";")):
        if not entry:
            continue
        where = f"deform.moved entry {k + 1} ({entry!r})"
        index, colon, xyz = entry.partition(":")
        try:
            ijk = tuple(int(v) for v in index.split(","))
            pos = np.array([float(v) for v in xyz.split(",")])
        except ValueError:
            raise GeometryError(f"{where}: write 'i,j,k: x,y,z' (lattice index, then the point's position)") from None
        if not colon or len(ijk) != 3 or pos.shape != (3,) or not np.isfinite(pos).all():
            raise GeometryError(f"{where}: write 'i,j,k: x,y,z' (three whole indices, three finite numbers)")
        if not all(0 <= a <= n for a, n in zip(ijk, shape)):
            raise GeometryError(f"{where}: index out of the lattice; valid: 0..{shape[0]}, 0..{shape[1]}, 0..{shape[2]}")
        out[ijk] = pos
    return out


def _key(p: DeformParams) -> tuple:
    return (p.method, p.mesh, p.preset, p.amount, tuple(p.lattice), p.moved, tuple(p.handle), p.weights)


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
        fixed, handles, targets = arap_preset(p.preset, mesh, ARAP_PRESETS[p.preset].amount * p.amount)
        targets = targets + np.asarray(p.handle)
        solver = _solver(name, stamp, p.preset, p.weights)
        # from the solver's own start every time, never the last drag's result: the picture
        # depends on the settings alone (a saved settings file renders it again)
        result = solver.solve(targets, p.iterations)
        positions = result.positions
        _remember_handles(p, targets.mean(axis=0)[None])
        info = {"mesh V / F": f"{mesh.n_vertices:,} / {mesh.n_faces:,}",
                "fixed / handle vertices": f"{len(fixed):,} / {len(handles):,}",
                "energy (last iteration)": f"{result.energies[-1]:.4g}"}
        info.update(edge_stretch(mesh, positions, solver.laplacian_editing(targets)))  # the same factorization
        g = SceneGeometry(positions, vertex_normals(positions, mesh.faces), [Draw("triangles", mesh.faces)],
                          info=info, source=Source(TriMesh(positions, mesh.faces), name=f"{p.mesh}-arap-{p.preset}"))
        g.lines += [Lines(positions[fixed], "points", FIXED_COLOR, 4.0, label="fixed vertices"),
                    Lines(positions[handles], "points", HANDLE_COLOR, 4.0, label="handle vertices (drag them)")]
        if len(result.energies) > 1:
            e = np.asarray(result.energies, np.float64)
            g.chart = Chart("ARAP energy per iteration", "iteration", tuple(float(i) for i in range(len(e))),
                            (Series("energy", tuple(float(v) for v in e), HANDLE_COLOR),))
        g.frame = np.concatenate([mesh.positions, positions])
        return g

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


@lru_cache(maxsize=4)
def _solver(name: str, stamp: float, preset: str, weights: str) -> ArapSolver:
    """The factorization for a mesh and handle set (the preset's regions, which its amount does not
    change: only where the handle goes), kept across drags and the amount slider."""
    mesh = rest_mesh(name, stamp)
    fixed, handles, _ = arap_preset(preset, mesh)
    return ArapSolver(mesh, fixed, handles, weights)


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
