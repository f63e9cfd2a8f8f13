"""The `smooth` scene: a mesh with seeded noise, smoothed by the course's filters (geometry/
smoothing.py: explicit Laplacian, Taubin λ|μ, implicit fairing and its explicit (forward Euler)
counterpart, spectral low-pass), coloured by curvature or a Laplacian eigenvector (geometry/
curvature.py), with the course's lesson measured: the volume each filter keeps or loses, per
iteration, in a chart.

The operators of the noisy mesh (Laplacians, mass matrix, factorizations, eigenpairs) are built
once per (mesh, noise, seed) and kept, so moving iterations, λ, μ or the step re-runs only the
filter; a new noise amount keeps the mesh's connectivity caches and rebuilds only what the
positions change. A filter that diverges (the explicit flow with a large step) is stopped before its
coordinates overflow: the stats say after how many iterations, the picture is the last bounded one.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from geometry.curvature import gaussian_curvature, mean_curvature
from geometry.mesh import TriMesh
from geometry.quantities import Quantity
from geometry.smoothing import (DIVERGENCE, SmoothingOperators, add_noise, eigenvector, explicit_flow,
                                implicit_fairing, laplacian_smooth, pass_band, spectral_smooth, taubin_smooth)
from viewer.chart import Chart, Series
from viewer.params import param
from viewer.scenes.base import Scene, SceneGeometry, report_progress
from viewer.scenes.shading import triangle_list_geometry
from viewer.scenes.simplify_input import original_mesh
from viewer.scenes.subdivision import mesh_key, mesh_param

METHODS = ("none", "laplacian", "taubin", "implicit", "spectral", "explicit")
STEPPED = ("laplacian", "taubin", "implicit", "explicit")  # the iterative filters
COLORS = ("none", "mean-curvature", "gaussian-curvature", "eigenvector")
QUANTITY_OF = {"mean-curvature": "mean curvature", "gaussian-curvature": "gaussian curvature",
               "eigenvector": "eigenvector"}
CHART_COLORS = {"laplacian": (0.85, 0.30, 0.15), "taubin": (0.15, 0.55, 0.30), "implicit": (0.15, 0.35, 0.80)}


@dataclass(frozen=True)
class SmoothParams:
    mesh: str = mesh_param("bunny")
    noise: float = param(0.2, min=0.0, max=2.0, step=0.01,
                         help="Seeded displacement along the vertex normals, a fraction of the mean edge length")
    seed: int = param(1, min=0, max=2**31 - 1, help="The noise's seed (the same seed, the same noise)")
    method: str = param("taubin", choices=METHODS,
                        help="Explicit Laplacian smoothing, Taubin λ|μ (1995), implicit fairing (Desbrun et al. 1999), "
                             "the spectral low-pass of the first eigenvectors (Vallet & Lévy 2008), or explicit: "
                             "implicit fairing's flow stepped forward (large steps diverge)")
    iterations: int = param(20, min=0, max=500, step=1, help="Filter iterations (implicit, explicit: steps)",
                            visible_when={"method": STEPPED})
    weights: str = param("uniform", choices=("uniform", "cotangent"),
                         help="The umbrella Laplacian of the course, or cotangent weights (Pinkall & Polthier 1993)",
                         visible_when={"method": STEPPED})
    lam: float = param(0.5, min=0.01, max=0.99, step=0.01, label="λ", help="The shrinking step (0 < λ < 1)",
                       visible_when={"method": ("laplacian", "taubin")})
    mu: float = param(-0.53, min=-0.99, max=-0.01, step=0.01, label="μ",
                      help="Taubin's inflating step (μ < 0, |μ| > λ); the pass band k_PB = 1/λ + 1/μ",
                      visible_when={"method": "taubin"})
    step: float = param(1.0, min=0.001, max=1000.0, step=0.001,
                        help="Implicit fairing's time step, in units of the squared mean edge length (cotangent) "
                             "or of one umbrella step (uniform); large steps stay stable (explicit: they diverge)",
                        visible_when={"method": ("implicit", "explicit")})
    eigenvectors: int = param(50, min=1, max=300, step=1,
                              help="Spectral: the low-pass keeps this many eigenvectors of the cotangent Laplacian",
                              visible_when={"method": "spectral"})
    color: str = param("none", choices=COLORS,
                       help="Colour the result by its mean or Gaussian curvature, or by one Laplacian eigenvector")
    eigenvector: int = param(6, min=0, max=299, step=1, label="eigenvector shown",
                             help="color=eigenvector: which one (0 is constant); the 'Fourier basis' of the mesh",
                             visible_when={"color": "eigenvector"})
    chart: bool = param(True, help="The volume change per iteration of Laplacian, Taubin and implicit fairing")


@lru_cache(maxsize=2)
def original_operators(name: str, stamp: float) -> SmoothingOperators:
    """The operators of the mesh as read: its normals and edge length place the noise, and its
    connectivity (edges, boundary, uniform Laplacian, cotangent pattern) is every noisy mesh's."""
    return SmoothingOperators(original_mesh(name, stamp))


@lru_cache(maxsize=4)
def noisy(name: str, stamp: float, noise: float, seed: int) -> tuple[TriMesh, SmoothingOperators]:
    """The noisy mesh and its operators (kept: the filters and sliders reuse them). A new noise
    amount or seed moves the positions only, so its operators share the original's connectivity
    caches (`with_positions`): the noise slider rebuilds just the cotangent weights and areas."""
    ops0 = original_operators(name, stamp)
    if noise <= 0:
        return ops0.mesh, ops0
    noisy_mesh = add_noise(ops0.mesh, noise, seed, ops=ops0)
    return noisy_mesh, ops0.with_positions(noisy_mesh)


def _filter(method: str, p: SmoothParams, mesh: TriMesh, ops: SmoothingOperators, iterations: int,
            volumes: bool = True):
    h2 = ops.mean_edge_length ** 2
    if method == "laplacian":
        return laplacian_smooth(mesh, p.lam, iterations, p.weights, ops=ops, volumes=volumes)
    if method == "taubin":
        return taubin_smooth(mesh, p.lam, p.mu, iterations, p.weights, ops=ops, volumes=volumes)
    if method in ("implicit", "explicit"):
        t = p.step * (h2 if p.weights == "cotangent" else 1.0)
        flow = implicit_fairing if method == "implicit" else explicit_flow
        return flow(mesh, t, iterations, p.weights, ops=ops, volumes=volumes)
    return spectral_smooth(mesh, p.eigenvectors, ops=ops, volumes=volumes)


def volume_chart(p: SmoothParams, mesh: TriMesh, ops: SmoothingOperators) -> Chart | None:
    """Volume change (%) per iteration of the three iterative filters with this scene's λ, μ,
    step and weights: shrinkage, the course's lesson, side by side."""
    if not ops.is_closed:
        return None
    n = max(p.iterations, 1)
    series = []
    for method in ("laplacian", "taubin", "implicit"):
        change = _filter(method, p, mesh, ops, n).volume_change
        series.append(Series(method, tuple(float(v) * 100 for v in change), CHART_COLORS[method],
                             "left"))
    return Chart("volume change (%) per iteration", "iteration", tuple(float(i) for i in range(n + 1)), tuple(series))


class SmoothScene(Scene):
    name = "smooth"
    title = "Smoothing and curvature: Laplacian, Taubin, implicit fairing, spectral"
    Params = SmoothParams
    presets = {
        "noisy": {"smooth": {"method": "none"}},
        "taubin": {},
        "laplacian": {"smooth": {"method": "laplacian"}},
        # one large implicit step stays stable where the explicit step shrinks the mesh away
        "implicit-large-step": {"smooth": {"method": "implicit", "weights": "cotangent", "step": 5.0,
                                           "iterations": 1}},
        # the same step forward (explicit Euler): the noise is amplified each step until it diverges
        "explicit-large-step": {"smooth": {"method": "explicit", "weights": "cotangent", "step": 5.0,
                                           "iterations": 10}},
        "spectral-50": {"smooth": {"method": "spectral", "eigenvectors": 50}},
        # curvature peaks at the ears and the tail: the colours span the 2nd to 98th percentiles
        "mean-curvature": {"smooth": {"method": "none", "noise": 0.0, "color": "mean-curvature"},
                           "display": {"color_range": "percentile"}},
        "eigenvector-6": {"smooth": {"method": "none", "noise": 0.0, "color": "eigenvector", "eigenvector": 6}},
    }

    @staticmethod
    def preview(p: SmoothParams) -> SmoothParams:
        """While a slider moves: the chosen filter only. The chart runs all three (and the implicit
        one factors a new matrix for a new step), so it waits until the slider rests."""
        return dataclasses.replace(p, chart=False) if p.chart else p

    def build(self, p: SmoothParams) -> SceneGeometry:
        name, stamp = mesh_key(p.mesh)
        report_progress(0, 3, "step")
        mesh, ops = noisy(name, stamp, p.noise, p.seed)
        info = {"mesh V / F": f"{mesh.n_vertices:,} / {mesh.n_faces:,}",
                "noise": f"{p.noise:g} of the mean edge length ({ops.mean_edge_length:.3g}), seed {p.seed}"}
        report_progress(1, 3, "step")
        diverged = change = None
        if p.method == "none":
            result = mesh
        else:
            # the stats show the last volume only (the per-iteration history is the chart's): two
            # volumes instead of one per iteration while a slider moves
            smoothed = _filter(p.method, p, mesh, ops, p.iterations, volumes=False)
            result, diverged = smoothed.mesh, smoothed.diverged_at
            if ops.is_closed:
                change = ops.volume(np.ascontiguousarray(result.positions.T)) / ops.input_volume - 1.0
        if diverged is not None:
            info["stability"] = (f"diverged after {_count(diverged)} (a vertex beyond {DIVERGENCE:g}× the mesh's "
                                 f"size); shown: iteration {diverged - 1}")
        elif p.method in ("implicit", "explicit"):
            info["stability"] = f"finite after {_count(p.iterations)}"
        if p.method == "taubin":
            info["pass band k_PB = 1/λ + 1/μ"] = f"{pass_band(p.lam, p.mu):.4f}"
        if change is not None:
            info["volume vs the noisy mesh"] = f"{change * 100:+.3f} %"
        elif not ops.is_closed:
            info["volume"] = "- (the mesh has a boundary; its vertices stay fixed)"
        report_progress(2, 3, "step")
        geometry = triangle_list_geometry(result.positions, result.faces, "vertex", "area", info=info,
                                          name=f"{Path(name).stem}-{p.method}")
        geometry.source.quantities = lambda: _quantities(result, mesh, ops, p)
        if p.color != "none":
            geometry.color_by = QUANTITY_OF[p.color]
        if p.chart and p.method in ("laplacian", "taubin", "implicit"):
            geometry.chart = volume_chart(p, mesh, ops)
        return geometry


def _count(n: int) -> str:
    return f"{n} iteration" + ("" if n == 1 else "s")


def _quantities(result: TriMesh, noisy_mesh: TriMesh, ops: SmoothingOperators, p: SmoothParams) -> list[Quantity]:
    """The result's curvatures and one eigenvector of the noisy mesh's Laplacian, for colour."""
    # the result has the noisy mesh's faces: its boundary and unused vertices are known already
    h = mean_curvature(result, ops.topo)
    k = gaussian_curvature(result, ops.topo)
    out = [Quantity("mean curvature", "vertex", h, "diverging", "1/length"),
           Quantity("gaussian curvature", "vertex", k, "diverging", "1/length²")]
    if p.color == "eigenvector":
        out.append(Quantity("eigenvector", "vertex", eigenvector(noisy_mesh, p.eigenvector, ops=ops), "diverging",
                            f"#{p.eigenvector}"))
    return out
