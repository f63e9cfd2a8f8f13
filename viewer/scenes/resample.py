"""The `resample` scene: the course's breakout, "what is M10?" (geometry/resample.py). M0 … Mn in
a strip, side by side at their own size, with a chart of the vertex count and the Hausdorff
error to M0 per iteration; `tessera render --out m10.png` also writes the table as m10.csv.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from geometry.mesh import TriMesh
from geometry.normals import vertex_normals
from geometry.resample import ORDERS, resample
from geometry.simplification import topology_report
from viewer.chart import Chart, Series
from viewer.params import param
from viewer.scenes.base import Draw, Scene, SceneGeometry, Source, report_progress
from viewer.scenes.simplify_input import original_mesh
from viewer.scenes.subdivision import mesh_key, mesh_param

SCHEMES = ("loop", "butterfly", "sqrt3", "midpoint", "catmull-clark")
PER_ROW = 6
VERTICES_COLOR = (0.15, 0.35, 0.80)
ERROR_COLOR = (0.85, 0.30, 0.15)


@dataclass(frozen=True)
class ResampleParams:
    mesh: str = mesh_param("bunny")
    scheme: str = param("loop", choices=SCHEMES, help="The subdivision scheme of each round")
    subdivision_levels: int = param(1, min=1, max=3, step=1, label="subdivision levels",
                                    help="Subdivision steps per round (each multiplies the faces by 4, or 3 for sqrt3)")
    method: str = param("qem", choices=("qem", "melax", "clustering"), help="The simplification of each round")
    keep: float = param(0.25, min=0.005, max=0.95, step=0.005,
                        help="Fraction of the vertices each simplification keeps (the course removes 95 % or 98 %: "
                             "keep 0.05 or 0.02)")
    iterations: int = param(6, min=1, max=20, step=1, help="Rounds of subdivision and simplification: M1 … Mn")
    order: str = param("subdivide-first", choices=ORDERS, help="Subdivide then simplify in each round, or the other way")


@lru_cache(maxsize=8)
def rounds(name: str, stamp: float, scheme: str, levels: int, method: str, keep: float, iterations: int, order: str):
    return resample(original_mesh(name, stamp), scheme, levels, method, keep, iterations, order,
                    progress=lambda done, total: report_progress(done, total, "iteration"))


def strip(meshes: list[TriMesh]) -> tuple[np.ndarray, np.ndarray, list[np.ndarray], np.ndarray]:
    """The meshes side by side (rows of at most PER_ROW, as even as they go, left to right as the
    default camera sees them), each at its own size, spaced by M0's bounding box: (positions,
    normals, faces per mesh, frame)."""
    lo, hi = meshes[0].bounds()
    size = hi - lo
    azimuth = np.radians(35.0)  # viewer.settings.CameraParams' default: the strip faces it
    right = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    step = 1.25 * float(np.linalg.norm(size[:2]))
    drop = 1.3 * float(size[2])
    per_row = -(-len(meshes) // -(-len(meshes) // PER_ROW))
    positions, normals, faces, offset = [], [], [], 0
    for i, m in enumerate(meshes):
        shift = (i % per_row) * step * right - (i // per_row) * drop * np.array([0.0, 0.0, 1.0]) - (lo + hi) / 2
        positions.append(m.positions + shift)
        normals.append(vertex_normals(m.positions, m.faces, weighting="area"))
        faces.append(m.faces + offset)
        offset += m.n_vertices
    p = np.concatenate(positions)
    return p, np.concatenate(normals), faces, np.array([p.min(axis=0), p.max(axis=0)])


def last_mesh_vertices(meshes: list[TriMesh]) -> np.ndarray:
    """Source.vertex_of for the strip: the drawn vertices of Mn are its own, the others no one's
    (picking, colouring and export are about the last mesh)."""
    before = sum(m.n_vertices for m in meshes[:-1])
    return np.concatenate([np.full(before, -1), np.arange(meshes[-1].n_vertices)])


class ResampleScene(Scene):
    name = "resample"
    title = "The up/down-sampling experiment: what is M10?"
    Params = ResampleParams
    presets = {
        "bunny-loop": {},
        # the course's numbers: two Loop steps, then 95 % of the vertices removed, ten times
        "course-95": {"resample": {"subdivision_levels": 2, "keep": 0.05, "iterations": 10}},
        "simplify-first": {"resample": {"order": "simplify-first"}},
    }

    def build(self, p: ResampleParams) -> SceneGeometry:
        name, stamp = mesh_key(p.mesh)
        result = rounds(name, stamp, p.scheme, p.subdivision_levels, p.method, p.keep, p.iterations, p.order)
        meshes = [r.mesh for r in result]
        positions, normals, faces, frame = strip(meshes)
        draws = [Draw("triangles", f) for f in faces]
        it = list(range(len(result)))
        vertices = tuple(float(r.n_vertices) for r in result)
        errors = tuple(float(r.hausdorff) for r in result)
        last = topology_report(meshes[-1])
        info = {
            "M0 → Mn vertices": f"{result[0].n_vertices:,} → {result[-1].n_vertices:,}",
            "Mn Hausdorff / RMS": f"{result[-1].hausdorff:.3g} / {result[-1].rms:.3g} of M0's diagonal",
            "Mn χ, genus": f"{last.euler_characteristic}, {last.genus if last.genus is not None else '- (not a manifold)'}",
            "per round": f"{p.order}: {p.scheme} x{p.subdivision_levels}, {p.method} keeping {p.keep:g} of the vertices",
        }
        chart = Chart(f"M0 … M{len(result) - 1}, left to right: vertices, error", "iteration", tuple(float(i) for i in it),
                      (Series("vertices", vertices, VERTICES_COLOR, "left"),
                       Series("Hausdorff", errors, ERROR_COLOR, "right")))
        table = (["iteration", "vertices", "faces", "hausdorff", "rms"],
                 [[i, r.n_vertices, r.mesh.n_faces, f"{r.hausdorff:.6g}", f"{r.rms:.6g}"] for i, r in enumerate(result)])
        return SceneGeometry(positions, normals, draws, info=info, frame=frame, chart=chart, table=table,
                             source=Source(meshes[-1], last_mesh_vertices(meshes), name=f"{name}-M{len(result) - 1}"))
