"""The `sampling` scene: points on a mesh (geometry/sampling.py) — area-uniform random, Poisson-disk
by sample elimination (Yuksel 2015), farthest-point sampling — drawn as splats coloured by the
order they were chosen in or by their local density, over the mesh drawn faintly.

The course's claim is measured in the stats: the covering radius (largest empty ball on the
surface) and the minimum spacing of this method and of the other two at the same count and seed.
Samples and measures are cached per (mesh, method, count, seed): changing the colour, the splat
size or the mesh's visibility draws again without sampling again.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from geometry.errors import GeometryError
from geometry.normals import face_normals
from geometry.sampling import METHODS, Samples, covering_radius, local_density, min_spacing, sample_points, \
    sample_surface
from geometry.validate import choice, integer, positive
from viewer.params import param
from viewer.scenes.base import Lines, Scene, SceneGeometry, report_progress
from viewer.scenes.shading import triangle_list_geometry
from viewer.scenes.simplify_input import original_mesh
from viewer.scenes.subdivision import mesh_key, mesh_param

COLORS = ("order", "density", "none")
GROUPS = 5  # colour groups of the splats (Lines has one colour each)
DENSE = 100_000  # the dense uniform sample the covering radius is measured on
DENSITY_K = 8  # neighbours of local_density
MAX_COUNT = 50_000
# a sequential ramp (viridis at 0, ¼, ½, ¾, 1): the first chosen / the sparsest dark
RAMP = ((0.267, 0.005, 0.329), (0.230, 0.322, 0.546), (0.128, 0.567, 0.551), (0.370, 0.789, 0.383),
        (0.993, 0.906, 0.144))
POINT_COLOR = (0.85, 0.25, 0.12)
MESH_GREY = 0.93  # the mesh under the points, faint: nearly white
LIFT = 0.004  # splats drawn this fraction of the diagonal above the surface (the samples stay exact)


@dataclass(frozen=True)
class SamplingParams:
    mesh: str = mesh_param("bunny")
    method: str = param("farthest", choices=METHODS,
                        help="Area-uniform random points, Poisson-disk by sample elimination (Yuksel 2015), or "
                             "farthest-point sampling (greedy, exact; the course's better coverage)")
    count: int = param(2000, min=2, max=MAX_COUNT, step=100, help="How many samples")
    seed: int = param(0, min=0, max=2**31 - 1, help="The seed (the same seed, the same samples)")
    color: str = param("order", choices=COLORS,
                       help="Colour the splats by the order they were chosen in (FPS: its steps; Poisson: its "
                            "progressive rank), by their local density, or not at all")
    splat: float = param(6.0, min=1.0, max=30.0, step=0.5, label="splat size", help="Splat diameter in pixels")
    show_mesh: bool = param(True, label="show mesh", help="Draw the mesh faintly under the points")


@lru_cache(maxsize=16)
def samples(name: str, stamp: float, method: str, count: int, seed: int) -> tuple[Samples, float]:
    """(samples, milliseconds they took), once per (mesh, method, count, seed)."""
    mesh = original_mesh(name, stamp)
    t = time.perf_counter()
    s = sample_points(mesh, method, count, seed)
    return s, (time.perf_counter() - t) * 1e3


@lru_cache(maxsize=4)
def dense_points(name: str, stamp: float) -> np.ndarray:
    """The dense area-uniform sample the covering radius is measured on (its own fixed seed)."""
    return sample_surface(original_mesh(name, stamp), DENSE, seed=2**31 - 1)[0]


@lru_cache(maxsize=48)
def coverage(name: str, stamp: float, method: str, count: int, seed: int) -> tuple[float, float, float]:
    """(covering radius, minimum spacing, sampling ms) of one method's samples."""
    s, ms = samples(name, stamp, method, count, seed)
    return covering_radius(s, dense_points(name, stamp)), min_spacing(s), ms


def _check(p: SamplingParams) -> None:
    choice(p.method, "sampling.method", METHODS)
    choice(p.color, "sampling.color", COLORS)
    integer(p.count, "sampling.count", lo=2, hi=MAX_COUNT)
    integer(p.seed, "sampling.seed", lo=0)
    positive(p.splat, "sampling.splat")
    if not isinstance(p.show_mesh, bool):
        raise GeometryError(f"sampling.show_mesh must be true or false, got {p.show_mesh!r}")


def _groups(values: np.ndarray, what: str, fmt) -> list[tuple[np.ndarray, str]]:
    """GROUPS masks by quantiles of `values` (low first), each with a legend label."""
    edges = np.quantile(values, np.linspace(0, 1, GROUPS + 1))
    which = np.clip(np.searchsorted(edges[1:-1], values, side="right"), 0, GROUPS - 1)
    return [(which == g, f"{what} {fmt(edges[g])}–{fmt(edges[g + 1])}") for g in range(GROUPS) if (which == g).any()]


class SamplingScene(Scene):
    name = "sampling"
    title = "Sampling a surface: uniform, Poisson-disk, farthest-point"
    Params = SamplingParams
    presets = {
        "uniform": {"sampling": {"method": "uniform"}},
        "poisson": {"sampling": {"method": "poisson"}},
        "farthest": {"sampling": {"method": "farthest"}},
        # the first few hundred samples already cover the bunny: the order shows it
        "farthest-order": {"sampling": {"method": "farthest", "count": 1000, "color": "order", "splat": 8.0}},
    }

    def build(self, p: SamplingParams) -> SceneGeometry:
        _check(p)
        name, stamp = mesh_key(p.mesh)
        mesh = original_mesh(name, stamp)
        report_progress(0, len(METHODS) + 1, "method")
        s, ms = samples(name, stamp, p.method, p.count, p.seed)
        info = {"mesh V / F": f"{mesh.n_vertices:,} / {mesh.n_faces:,}",
                "samples": f"{len(s):,} {p.method}, seed {p.seed}, {ms:.0f} ms"}
        lo, hi = mesh.bounds()
        diag = float(np.linalg.norm(hi - lo))
        table = []
        # this method first, then the other two at the same count and seed: the course's comparison
        for k, method in enumerate(sorted(METHODS, key=lambda m: m != p.method)):
            report_progress(k + 1, len(METHODS) + 1, "method")
            radius, spacing, t = coverage(name, stamp, method, p.count, p.seed)
            if method == p.method:
                info["covering radius"] = f"{radius:.4g} ({radius / diag * 100:.2f} % of the diagonal)"
                info["min spacing"] = f"{spacing:.4g} ({spacing / diag * 100:.3f} % of the diagonal)"
            info[f"{method}: cover / spacing"] = f"{radius:.4g} / {spacing:.4g} ({t:.0f} ms)"
            table.append((method, f"{radius:.6g}", f"{spacing:.6g}", f"{t:.1f}"))
        info["covering radius"] += " (largest empty ball: smaller covers better)"
        normal = face_normals(mesh.positions, mesh.faces)[s.faces]
        lines = self._splats(s, p, LIFT * diag * normal)
        if p.show_mesh:
            geometry = triangle_list_geometry(mesh.positions, mesh.faces, "vertex", "area", info=info,
                                              name=f"{Path(name).stem}-{p.method}-{p.count}")
            geometry.colors = np.full((mesh.n_vertices, 3), MESH_GREY)
        else:
            geometry = SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], info=info, frame=mesh.positions)
        geometry.lines = lines
        geometry.table = (("method", "covering radius", "min spacing", "ms"), tuple(table))
        report_progress(len(METHODS) + 1, len(METHODS) + 1, "method")
        return geometry

    @staticmethod
    def _splats(s: Samples, p: SamplingParams, lift: np.ndarray) -> list[Lines]:
        """The samples as round splats, lifted off the surface along their faces' normals
        (`lift`, (n, 3)) so that a curved surface does not cut a splat in half."""
        s = Samples(s.points + lift, s.faces, s.order)
        if p.color == "none":
            return [Lines(s.points, "points", POINT_COLOR, p.splat, f"{p.method} samples", show_hidden=False)]
        if p.color == "order":  # equal runs of the order: 1st to 400th chosen, 401st to 800th, ...
            edges = np.linspace(0, len(s), GROUPS + 1).round().astype(int)
            groups = [((s.order >= a) & (s.order < b), f"order {a + 1:,}–{b:,}") for a, b in zip(edges, edges[1:])
                      if b > a]
        else:
            rho = local_density(s, min(DENSITY_K, len(s) - 1))
            mean = float(rho.mean())
            groups = _groups(rho / mean, "density", lambda v: f"{v:.2f}")
            groups = [(mask, f"{label}× mean") for mask, label in groups]
        # colour by the group's place in the ramp (fewer groups than GROUPS: spread over it)
        step = (len(RAMP) - 1) / max(len(groups) - 1, 1)
        return [Lines(s.points[mask], "points", RAMP[int(round(g * step))], p.splat, label, show_hidden=False)
                for g, (mask, label) in enumerate(groups)]
