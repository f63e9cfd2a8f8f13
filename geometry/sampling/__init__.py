"""Points on a triangle mesh: area-uniform, Poisson-disk and farthest-point samples, and how well
they cover the surface. `sample_points(mesh, method, count, seed)` is the one entry point;
one module per method (uniform, poisson, farthest) and coverage.py for the measures.

- uniform: a face drawn with probability proportional to its area, then a point uniform inside it
  by the square-root map of Osada, Funkhouser, Chazelle & Dobkin 2002 ("Shape distributions"):
  p = (1 − √r1) a + √r1 (1 − r2) b + √r1 r2 c for r1, r2 uniform in [0, 1).
- poisson: sample elimination (Yuksel 2015, "Sample Elimination for Generating Poisson Disk
  Sample Sets"): `oversample` × count uniform candidates, each weighted by its neighbours within
  2 r_max, w_ij = (1 − d̂_ij / 2r_max)^8 with d̂_ij = max(d_ij, r_min) (weight limiting, γ = 1.5,
  β = 0.65); the heaviest is eliminated and its neighbours' weights lowered until count remain.
  r_max = √(A / (2√3 N)) is the radius of N disks packed hexagonally on the area A. The kept
  samples are ranked by the paper's progressive scheme (halved by elimination again and again,
  each stage with its own r_max). The weights are vectorized (cKDTree pairs); the greedy heap loop
  is inherently sequential and compiled with numba. No hard spacing bound: measured, the minimum
  spacing is 0.64 of 2 r_max on a square and 0.63 on the bunny (uniform: under 0.02).
- farthest: exact greedy farthest-point sampling (Euclidean) on a dense area-uniform candidate set
  (`oversample` × count, or the mesh's vertices with candidates="vertices"), by the incremental
  distance-array method (each step: the argmax of the squared distance to the nearest chosen
  point, then that array lowered by the new point). `farthest_point_indices` runs it three ways:
  numpy (O(nk) vectorized per step), numba (the same O(nk) loop compiled) and "tree" (the
  default): the same updates, skipping the k-d tree nodes whose box is farther from the new point
  than their largest distance (no point there can change), with each node's largest distance kept
  so the argmax is the root's (the pruning of QuickFPS, Han et al. 2023). All three choose the same
  indices (ties: the lowest index, as np.argmax).

Coverage: `covering_radius` (the largest empty ball: the largest distance from a dense surface
sample to its nearest sample), `min_spacing`, `local_density`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..validate import choice, integer, positive
from .coverage import covering_radius, local_density, min_spacing
from .farthest import FPS_ENGINES, farthest_point_indices
from .poisson import eliminate
from .uniform import _check_mesh, sample_surface

METHODS = ("uniform", "poisson", "farthest")
__all__ = ["FPS_ENGINES", "METHODS", "Samples", "covering_radius", "eliminate", "farthest_point_indices",
           "local_density", "min_spacing", "sample_points", "sample_surface"]


@dataclass(frozen=True, eq=False)
class Samples:
    """points (n, 3) on the surface, faces (n,) the face each lies on, order (n,) when each was
    chosen (0 first: FPS's step, Poisson's progressive rank; a prefix by order is a good smaller set)."""

    points: np.ndarray
    faces: np.ndarray
    order: np.ndarray

    def __len__(self) -> int:
        return len(self.points)


def sample_points(mesh: TriMesh, method: str, count: int, seed: int = 0, **options) -> Samples:
    """`count` samples of `method` (uniform, poisson, farthest; see the module docstring).

    Options: oversample (poisson: 5, farthest: 10; candidates per sample), candidates ("surface"
    or, farthest only, "vertices"), engine (farthest: tree, numba, numpy)."""
    area = _check_mesh(mesh, "sample_points")
    method = choice(method, "sampling method", METHODS)
    count = integer(count, "sample count", lo=1)
    seed = integer(seed, "seed", lo=0)
    allowed = {"uniform": set(), "poisson": {"oversample"}, "farthest": {"oversample", "candidates", "engine"}}
    unknown = sorted(set(options) - allowed[method])
    if unknown:
        valid = ", ".join(sorted(allowed[method])) or "none"
        raise GeometryError(f"sample_points({method!r}): unknown option {unknown[0]!r}; valid: {valid}")
    if not float(area.sum()) > 0:
        raise GeometryError("cannot sample a surface of zero area")
    if method == "uniform":
        points, faces = sample_surface(mesh, count, seed)
        return Samples(points, faces, np.arange(count))
    oversample = positive(options.get("oversample", 5 if method == "poisson" else 10), "oversample")
    if oversample < 1:
        raise GeometryError(f"oversample must be >= 1 (candidates per sample), got {oversample!r}")
    if method == "poisson":
        points, faces = sample_surface(mesh, max(count, int(np.ceil(oversample * count))), seed)
        keep, rank = eliminate(points, count, float(area.sum()))
        return Samples(points[keep], faces[keep], rank)
    where = choice(options.get("candidates", "surface"), "candidates", ("surface", "vertices"))
    if where == "vertices":
        used = np.unique(mesh.faces)
        points = mesh.positions[used]
        first_face = np.empty(mesh.n_vertices, dtype=np.int64)
        first_face[mesh.faces[::-1].reshape(-1)] = np.repeat(np.arange(mesh.n_faces)[::-1], 3)
        faces = first_face[used]
        start = int(np.random.default_rng(seed).integers(len(points)))
    else:
        points, faces = sample_surface(mesh, max(count, int(np.ceil(oversample * count))), seed)
        start = 0  # the candidates are seeded already: the first is as random as any
    if count > len(points):
        raise GeometryError(f"sample count {count} is more than the {len(points)} candidate {where}")
    chosen = farthest_point_indices(points, count, start, options.get("engine", "tree"))
    return Samples(points[chosen], faces[chosen], np.arange(count))
