"""The `simplify` scene: a mesh simplified by vertex clustering, Melax's edge cost or quadric
error metrics (geometry/simplification), with what the course asks to see: the clustering grid
and how its placement changes the result, the topology of the result (χ, genus, non-manifold
elements), the counts each collapse removes, the next edge to collapse and its cost, and the
error to the original measured (Hausdorff and RMS, by sampling).

Melax and QEM run once per (mesh, method) as a progressive mesh (Hoppe 1996); `simplify.lod`
then picks a level of it, a prefix of its buffers: moving the slider re-simplifies nothing.
`simplify.attributes=uv` colours the result by the OBJ file's UVs and `simplify.normals=file` lights
it by the file's normals, both carried per corner with their seams and creases kept (wedges, Hoppe 1999).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache, partial
from pathlib import Path

import numpy as np

from geometry.mesh import TriMesh
from geometry.normals import vertex_normals
from geometry.quantities import Quantity
from geometry.sections import grid_sections
from geometry.simplification import ProgressiveMesh, simplify, topology_report
from geometry.simplification.qem import WEIGHTINGS
from geometry.surface_distance import surface_distance
from viewer.colormap import sample
from viewer.params import param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, report_progress
from viewer.scenes.shading import triangle_list_geometry
from viewer.scenes.simplify_input import (carried_info, carried_names, check_carried, original_mesh, qem_options,
                                          same_triangles, wedge_geometry, with_corner_attributes)
from viewer.scenes.subdivision import mesh_key, mesh_param

METHODS = ("qem", "melax", "clustering")
COLLAPSE = ("melax", "qem")
MAX_LOD = 10_000_000
ERROR_SAMPLES = 20_000  # per surface: about 0.3 s on the 5k-face bunny, enough for 3 digits
GRID_COLOR = (0.30, 0.45, 0.85)
NEXT_COLOR = (0.95, 0.20, 0.55)
ORIGINAL_COLOR = (0.35, 0.36, 0.40)


@dataclass(frozen=True)
class SimplifyParams:
    mesh: str = mesh_param("bunny")
    method: str = param("qem", choices=METHODS,
                        help="Quadric error metrics (Garland & Heckbert 1997), Melax 1998's edge cost, or "
                             "vertex clustering on a grid (Rossignac & Borrel 1993)")
    keep: float = param(0.1, min=0.001, max=1.0, step=0.005, help="Fraction of the faces kept",
                        visible_when={"method": COLLAPSE})
    weighting: str = param("uniform", choices=WEIGHTINGS, label="plane weights",
                           help="QEM: each face's plane counts once (uniform: the smaller Hausdorff error here) "
                                "or by its area (the smaller RMS error)", visible_when={"method": "qem"})
    lod: int = param(0, min=0, max=MAX_LOD, step=1, label="LOD faces",
                     help="The level of the progressive mesh shown, in faces (0: keep x the faces); moves "
                          "through the stored collapses without simplifying again", visible_when={"method": COLLAPSE})
    morph: float = param(1.0, min=0.0, max=1.0, step=0.01, label="geomorph",
                         help="A geomorph (Hoppe 1996): the level's vertices this far from where the level with half "
                              "its faces puts them (0) to their own places (1); slide it for a smooth transition",
                         visible_when={"method": COLLAPSE})
    edge_costs: bool = param(False, label="edge cost heatmap",
                             help="QEM / Melax: every edge of the level coloured by the cost of collapsing it "
                                  "(the colormap's ends: the cheapest and the dearest tenth)",
                             visible_when={"method": ("qem", "melax")})
    next_collapse: bool = param(True, label="next collapse", help="Mark the edge the next collapse removes, with its cost",
                                visible_when={"method": COLLAPSE})
    grid: int = param(24, min=1, max=512, step=1, help="Clustering: cells along the longest side of the bounding box",
                      visible_when={"method": "clustering"})
    offset: float = param(0.0, min=0.0, max=1.0, step=0.01, label="grid offset",
                          help="Clustering: shift the grid by this fraction of a cell (the result depends on it)",
                          visible_when={"method": "clustering"})
    representative: str = param("barycenter", choices=("barycenter", "quadric"),
                                help="Clustering: a cell's vertices become their barycenter (the course's rule) or "
                                     "the cell's quadric-optimal point (Lindstrom 2000)",
                                visible_when={"method": "clustering"})
    show_grid: bool = param(True, label="grid overlay", help="Clustering: draw the grid's cells",
                            visible_when={"method": "clustering"})
    original: str = param("off", choices=("off", "overlay", "beside"),
                          help="The original mesh: its edges, faint, over the result, or the mesh itself beside it")
    error: bool = param(True, help="Measure the Hausdorff and RMS distance to the original (sampling both surfaces)")
    normals: str = param("vertex", choices=("vertex", "facet", "file"),
                         help="Averaged vertex normals, facet normals, or the OBJ file's own normals carried "
                              "per corner through the collapses (melax, qem: wedges, Hoppe 1999; creases kept)")
    attributes: str = param("off", choices=("off", "uv"), label="carried attributes",
                            help="uv: colour the result by the OBJ file's texture coordinates (u red, v green), "
                                 "carried per corner through the collapses with their seams kept (wedges, "
                                 "Hoppe 1999)", visible_when={"method": COLLAPSE})


@lru_cache(maxsize=8)
def input_report(name: str, stamp: float):
    return topology_report(original_mesh(name, stamp))


@lru_cache(maxsize=4)
def progressive(name: str, stamp: float, method: str, weighting: str = "uniform") -> ProgressiveMesh:
    """The collapse sequence of (mesh, method), computed once (the LOD slider reads it)."""
    return ProgressiveMesh(original_mesh(name, stamp), method, **qem_options(method, weighting))


@lru_cache(maxsize=16)
def clustered(name: str, stamp: float, grid: int, offset: float, representative: str) -> TriMesh:
    return simplify(original_mesh(name, stamp), "clustering", None, grid=grid, offset=offset,
                    representative=representative)


_errors: dict[tuple, object] = {}  # (mesh, stamp, method and level or grid) -> SurfaceDistance


def error_to_original(name: str, stamp: float, key: tuple, result: TriMesh):
    """Hausdorff and RMS distance of `result` (identified by `key`) to the original, measured once."""
    k = (name, stamp, key)
    if k not in _errors:
        if len(_errors) > 64:
            _errors.clear()
        _errors[k] = surface_distance(original_mesh(name, stamp), result, n_samples=ERROR_SAMPLES)
    return _errors[k]


_lod_ranges: dict[tuple, tuple[int, int]] = {}  # (mesh, method, weighting) -> (M0 faces, Mn faces), once built


def _edges(mesh: TriMesh) -> np.ndarray:
    e = mesh.edges()
    return mesh.positions[e].reshape(-1, 3)


def grid_lines(mesh: TriMesh, grid: int, offset: float) -> np.ndarray:
    """The clustering grid drawn on the surface: its sections by the cells' boundary planes, so
    each cell's patch of surface is outlined. The planes are those of
    geometry.simplification.clustering.cell_ids: x = lo + (k - offset) h, h = longest side / grid."""
    lo, hi = mesh.bounds()
    side = float((hi - lo).max())
    h = side / grid if side > 0 else 1.0
    parts = [grid_sections(mesh.positions, mesh.faces, axis, lo[axis] - offset * h, h) for axis in range(3)]
    return np.concatenate(parts).reshape(-1, 3)


def collapse_costs(pm: ProgressiveMesh, target: int, n_vertices: int) -> list[Quantity]:
    """The heatmap of the next collapses: at each vertex of the level, the method's cost of the
    cheapest collapse of an edge at it (ProgressiveMesh.edge_costs), for display.quantity."""
    edges, cost = pm.edge_costs(target)
    at_vertex = np.full(n_vertices, np.inf)
    np.minimum.at(at_vertex, edges[:, 0], cost)
    np.minimum.at(at_vertex, edges[:, 1], cost)
    at_vertex[~np.isfinite(at_vertex)] = np.nan
    return [Quantity("collapse cost", "vertex", at_vertex, "sequential", pm.method)]


HEAT_MAP = "viridis"
HEAT_BINS = 8  # colours of the edge heatmap (an overlay has one colour: one overlay per bin)


def edge_cost_lines(pm: ProgressiveMesh, target: int, positions: np.ndarray) -> list[Lines]:
    """The level's edges coloured by their collapse cost (ProgressiveMesh.edge_costs), in
    HEAT_BINS quantile bins of the sequential colormap, cheapest first; the legend names the
    ends' cost ranges."""
    edges, cost = pm.edge_costs(target)
    ok = np.isfinite(cost)
    edges, cost = edges[ok], cost[ok]
    if not len(cost):
        return []
    cuts = np.quantile(cost, np.linspace(0, 1, HEAT_BINS + 1))
    bins = np.clip(np.searchsorted(cuts[1:-1], cost, side="right"), 0, HEAT_BINS - 1)
    colors = sample(HEAT_MAP, (np.arange(HEAT_BINS) + 0.5) / HEAT_BINS)
    out = []
    for b in range(HEAT_BINS):
        rows = edges[bins == b]
        if not len(rows):
            continue
        label = ""
        if b == 0:
            label = f"cheapest (≤ {cuts[1]:.2g})"
        elif b == HEAT_BINS - 1:
            label = f"dearest (≥ {cuts[-2]:.2g})"
        out.append(Lines(positions[rows].reshape(-1, 3), "lines", tuple(float(c) for c in colors[b]), 1.6,
                         label=label, show_hidden=False))
    return out


def _add_beside(geometry: SceneGeometry, original: TriMesh) -> None:
    """The original drawn to the left of the result (as the default camera sees it), shaded the
    same way: "before" and "after" side by side. Its triangles are not the Source's, so picking,
    quantities and export stay with the result."""
    lo, hi = original.bounds()
    azimuth = np.radians(35.0)  # viewer.settings.CameraParams' default
    right = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    shift = -1.2 * float(np.linalg.norm((hi - lo)[:2])) * right
    n = len(geometry.positions)
    source = geometry.source
    mine = np.arange(n) if source.vertex_of is None else np.asarray(source.vertex_of)
    geometry.positions = np.vstack([geometry.positions, original.positions + shift])
    geometry.normals = np.vstack([geometry.normals, vertex_normals(original.positions, original.faces, weighting="area")])
    if geometry.colors is not None:  # the carried uvs' colours: the original in plain grey
        geometry.colors = np.vstack([geometry.colors, np.full((original.n_vertices, 3), 0.7)])
    geometry.draws.append(Draw("triangles", original.faces + n))
    source.vertex_of = np.concatenate([mine, np.full(original.n_vertices, -1)])
    geometry.frame = np.vstack([original.positions, original.positions + shift])
    geometry.info["left"] = "the original, beside the result"


class SimplifyScene(Scene):
    name = "simplify"
    title = "Simplification: clustering, Melax, quadric error metrics"
    Params = SimplifyParams
    presets = {
        "bunny-qem-10": {},
        "bunny-melax-10": {"simplify": {"method": "melax"}},
        "bunny-clustering": {"simplify": {"method": "clustering", "grid": 24}},
        # where the next collapses are: cheap on flat parts, dear at the ears and creases
        "bunny-edge-costs": {"simplify": {"keep": 0.3, "edge_costs": True, "next_collapse": False}},
        "grid-offset": {"simplify": {"method": "clustering", "grid": 24, "offset": 0.5}},
        # a manifold, genus-1 input comes out with edges of three or more faces
        "bob-non-manifold": {"simplify": {"mesh": "bob", "method": "clustering", "grid": 8}},
        "lod-250": {"simplify": {"lod": 250}},
        "lod-1000": {"simplify": {"lod": 1000}},
        "lod-4000": {"simplify": {"lod": 4000}},
        "beside": {"simplify": {"keep": 0.03, "original": "beside"}},
        "geomorph": {"simplify": {"lod": 300, "morph": 0.3}},
        # bob's own normals (its OBJ has vn), interpolated per corner through the collapses
        "bob-file-normals": {"simplify": {"mesh": "bob", "keep": 0.05, "normals": "file"}},
        # blub's file has a normal per face (flat shading): carried per corner, its facets stay flat
        "blub-file-normals": {"simplify": {"mesh": "blub", "keep": 0.05, "normals": "file"}},
        "spot-uv": {"simplify": {"mesh": "spot", "keep": 0.1, "attributes": "uv"}},  # per-corner UVs, seams kept
    }

    @staticmethod
    def preview(p: SimplifyParams) -> SimplifyParams:
        """While the LOD slider (or any control) moves, levels without the error measurement: a
        level is a prefix of the stored buffers (about a millisecond), the sampling is not."""
        return dataclasses.replace(p, error=False) if p.error else p

    @staticmethod
    def slider(p: SimplifyParams, key: str):
        """The LOD slider spans the progressive mesh's levels, M0 to Mn faces, once it is built."""
        if key != "lod" or (p.mesh, p.method, p.weighting) not in _lod_ranges:
            return None
        lo, hi = _lod_ranges[(p.mesh, p.method, p.weighting)]
        return hi, f"(M0 {lo:,} … Mn {hi:,})"

    def build(self, p: SimplifyParams) -> SceneGeometry:
        name, stamp = mesh_key(p.mesh)
        carry = carried_names(p.attributes, p.normals)  # per-corner attributes of the file (wedges)
        check_carried(p.method, carry)
        original = original_mesh(name, stamp)
        info = {"original V / F": f"{original.n_vertices:,} / {original.n_faces:,}"}
        lines: list[Lines] = []
        if p.method == "clustering":
            result = clustered(name, stamp, p.grid, p.offset, p.representative)
            key = ("clustering", p.grid, p.offset, p.representative)
            info["grid"] = f"{p.grid} cells along the longest side, offset {p.offset:g} of a cell"
            if p.show_grid:
                lines.append(Lines(grid_lines(original, p.grid, p.offset), "lines", GRID_COLOR, 1.2,
                                   label=f"clustering cells ({p.grid})", show_hidden=False))
        else:
            report_progress(0, 2, "step")
            pm = progressive(name, stamp, p.method, p.weighting)
            _lod_ranges[(p.mesh, p.method, p.weighting)] = (pm.n_min_faces, pm.n_max_faces)
            target = p.lod if p.lod > 0 else max(1, int(round(p.keep * original.n_faces)))
            target = min(max(target, pm.n_min_faces), pm.n_max_faces)
            result = pm.level(target)
            if p.morph < 1.0:
                coarse = max(pm.n_min_faces, target // 2)
                morph = pm.geomorph(coarse, target)
                result = TriMesh(morph.at(p.morph), morph.faces)
                info["geomorph"] = f"{p.morph:g} of the way from the {coarse:,}-face level to this one"
            s = pm.steps_for(target)
            key = (p.method, p.weighting, s)
            counts = pm.record.counts()
            info["collapses"] = f"{s:,} of {pm.n_steps:,} (level {target:,} faces; M0 has {pm.n_min_faces:,})"
            info["each interior collapse"] = "-1 V, -3 E, -2 F: χ unchanged"
            info["χ before → after"] = f"{int(counts['chi'][0])} → {int(counts['chi'][s])}"
            if p.edge_costs:
                lines += edge_cost_lines(pm, target, result.positions)
            nxt = pm.next_collapse(target) if p.next_collapse else None
            if nxt is not None:
                seg = result.positions[[nxt.removed, nxt.kept]] if max(nxt.removed, nxt.kept) < result.n_vertices else None
                if seg is not None:
                    lines.append(Lines(seg, "lines", NEXT_COLOR, 4.0, label=f"next collapse (cost {nxt.cost:.3g})"))
                info["next collapse"] = f"vertex {nxt.removed} onto {nxt.kept}, cost {nxt.cost:.4g}"
        level = result
        if carry:
            result, carried = with_corner_attributes(name, stamp, p.method, result.n_faces, p.weighting, carry)
            key = (p.method, p.weighting, carry, result.n_faces)
            # normals alone add no penalty planes: the same collapses, so the level's mesh, whose
            # next collapse and heatmap then still apply (UV seams change the collapses)
            same = p.method != "clustering" and p.morph >= 1.0 and same_triangles(level, result)
            if not same:
                lines = []
                for k in ("next collapse", "geomorph"):
                    info.pop(k, None)
            info["attributes"] = carried_info(result, carried)
        if p.method == "clustering" or carry:
            report = topology_report(result)
        else:
            # collapses under the link condition keep the topology: the input's report with the
            # step's counts, without a pass over the level (the LOD slider stays cheap)
            c = pm.record.counts()
            report = dataclasses.replace(input_report(name, stamp), n_vertices=int(c["V"][s]), n_edges=int(c["E"][s]),
                                         n_faces=int(c["F"][s]), euler_characteristic=int(c["chi"][s]))
        info["result V / E / F"] = f"{report.n_vertices:,} / {report.n_edges:,} / {report.n_faces:,}"
        info["result χ, genus"] = f"{report.euler_characteristic}, {report.genus if report.genus is not None else '- (not a manifold)'}"
        info["non-manifold edges, vertices"] = f"{report.non_manifold_edges}, {report.non_manifold_vertices}"
        info["boundary loops"] = report.n_boundary_loops
        if p.error and result.n_faces:
            report_progress(1, 2, "step")
            d = error_to_original(name, stamp, key, result)
            info["Hausdorff / RMS"] = f"{d.hausdorff:.3g} / {d.rms:.3g} of the bounding-box diagonal"
        if carry:
            geometry = wedge_geometry(result, carried, p.normals, info,
                                      f"{Path(name).stem}-{p.method}-{result.n_faces}-{'-'.join(carry)}")
            info["normals"] = ("the file's, carried per corner through the collapses (wedges, interpolated, "
                               "creases kept)" if p.normals == "file" else f"{p.normals}, on the welded mesh")
        else:
            geometry = triangle_list_geometry(result.positions, result.faces, p.normals, "area", info=info,
                                              source=result, name=f"{Path(name).stem}-{p.method}-{result.n_faces}")
        if p.method in COLLAPSE and not carry:  # (per vertex of the level, numbered as it is)
            geometry.source.quantities = partial(collapse_costs, pm, target, result.n_vertices)
        if p.original == "overlay":
            lines.append(Lines(_edges(original), "lines", ORIGINAL_COLOR, 1.0, label="original edges", show_hidden=False))
        geometry.lines += lines
        geometry.frame = original.positions  # the view stays put as the level changes
        if p.original == "beside":
            _add_beside(geometry, original)
        return geometry
