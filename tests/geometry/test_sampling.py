"""sample_points: samples on the surface, uniform density proportional to area (chi-square), exact
farthest-point sampling against a naive O(nk) reference, Poisson spacing, determinism, the
course's coverage claim, and bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.stats import chi2

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.normals import face_areas
from geometry.obj import read_obj
from geometry.primitives import grid, icosphere
from geometry.sampling import (FPS_ENGINES, METHODS, Samples, covering_radius, farthest_point_indices,
                               local_density, min_spacing, sample_points, sample_surface)
from geometry.surface_distance import point_triangle_distance

ASSETS = Path(__file__).resolve().parents[2] / "assets"
ALPHA = 0.001  # the chi-square test's significance level: a correct sampler fails 1 seed in 1000


@pytest.fixture(scope="module")
def bunny() -> TriMesh:
    return read_obj(ASSETS / "bunny.obj").to_trimesh()


def naive_fps(points: np.ndarray, k: int, start: int) -> np.ndarray:
    """The textbook O(nk) loop, written out: nearest-chosen squared distance, np.argmax."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    d = np.full(len(points), np.inf)
    out, i = [], start
    for _ in range(k):
        out.append(i)
        dx, dy, dz = x - x[i], y - y[i], z - z[i]
        d = np.minimum(d, dx * dx + dy * dy + dz * dz)
        i = int(np.argmax(d))
    return np.array(out)


def _r_max(mesh: TriMesh, count: int) -> float:
    """Yuksel 2015's r_max: half the spacing of `count` points packed hexagonally on the area."""
    return float(np.sqrt(face_areas(mesh.positions, mesh.faces).sum() / (2 * np.sqrt(3) * count)))


# ---------------------------------------------------------------- on the surface

@pytest.mark.parametrize("method", METHODS)
def test_samples_lie_on_their_faces(bunny, method):
    s = sample_points(bunny, method, 600, seed=3)
    assert isinstance(s, Samples) and s.points.shape == (600, 3) and s.faces.shape == (600,)
    tri = bunny.positions[bunny.faces[s.faces]]
    d = point_triangle_distance(s.points, tri[:, 0], tri[:, 1], tri[:, 2])
    assert d.max() <= 1e-9
    # the check can fail: the same points against shuffled faces are far from them
    other = bunny.positions[bunny.faces[np.roll(s.faces, 1)]]
    assert point_triangle_distance(s.points, other[:, 0], other[:, 1], other[:, 2]).max() > 1e-3
    assert sorted(s.order.tolist()) == list(range(600))


def test_farthest_on_vertices_picks_vertices_of_their_faces(bunny):
    s = sample_points(bunny, "farthest", 300, seed=1, candidates="vertices")
    corner = bunny.positions[bunny.faces[s.faces]]
    assert np.min(np.abs(corner - s.points[:, None]).max(axis=2), axis=1).max() == 0.0
    assert len(np.unique(s.points, axis=0)) == 300


# ---------------------------------------------------------------- uniform: density ∝ area

def _ellipsoid() -> TriMesh:
    m = icosphere(1)  # 80 faces, stretched so their areas differ (about 4x between extremes)
    return TriMesh(m.positions * np.array([1.0, 2.5, 0.6]), m.faces)


def _chi_square_p(faces: np.ndarray, area: np.ndarray) -> float:
    observed = np.bincount(faces, minlength=len(area))
    expected = len(faces) * area / area.sum()
    stat = float(((observed - expected) ** 2 / expected).sum())
    return float(chi2.sf(stat, len(area) - 1))


def test_uniform_density_is_proportional_to_area():
    m = _ellipsoid()
    area = face_areas(m.positions, m.faces)
    assert area.max() / area.min() > 3
    s = sample_points(m, "uniform", 200_000, seed=7)
    assert _chi_square_p(s.faces, area) > ALPHA
    # the test has the power to see a wrong density: faces drawn alike regardless of area
    wrong = np.random.default_rng(7).integers(len(area), size=200_000)
    assert _chi_square_p(wrong, area) < 1e-12


def test_uniform_is_uniform_inside_a_face():
    # one triangle: the share of points in the sub-triangle at corner a, of 1/4 of the area
    m = TriMesh(np.array([[0.0, 0, 0], [3, 0, 0], [0.5, 2, 0]]), np.array([[0, 1, 2]]))
    p = sample_points(m, "uniform", 100_000, seed=2).points
    b = np.linalg.solve(np.array([[3.0, 0.5], [0, 2]]), p[:, :2].T)  # barycentric (u, v) of b, c
    inside = (b.sum(axis=0) < 0.5).mean()
    assert abs(inside - 0.25) < 4 * np.sqrt(0.25 * 0.75 / 100_000)


# ---------------------------------------------------------------- farthest: exact

@pytest.mark.parametrize("engine", FPS_ENGINES)
def test_fps_equals_naive_reference_on_random_points(engine):
    p = np.random.default_rng(5).normal(size=(700, 3))
    for start in (0, 123):
        assert np.array_equal(farthest_point_indices(p, 150, start, engine), naive_fps(p, 150, start))


@pytest.mark.parametrize("engine", FPS_ENGINES)
def test_fps_equals_naive_reference_with_ties(engine):
    # an integer lattice: many points at equal distances, ties broken at the lowest index
    g = np.stack(np.meshgrid(*[np.arange(6.0)] * 3, indexing="ij"), -1).reshape(-1, 3)
    p = np.concatenate([g, g[:20]])  # and repeated points: more samples than places
    assert np.array_equal(farthest_point_indices(p, len(p), 7, engine), naive_fps(p, len(p), 7))


def test_fps_on_the_mesh_equals_naive_on_its_candidates(bunny):
    s = sample_points(bunny, "farthest", 400, seed=4, oversample=6)
    candidates, _ = sample_surface(bunny, 2400, 4)
    assert np.array_equal(s.points, candidates[naive_fps(candidates, 400, 0)])
    assert np.array_equal(s.order, np.arange(400))


def test_fps_tree_on_a_large_surface_set(bunny):
    p, _ = sample_surface(bunny, 30_000, 9)
    assert np.array_equal(farthest_point_indices(p, 600, 11), farthest_point_indices(p, 600, 11, "numba"))


# ---------------------------------------------------------------- Poisson by elimination

def test_poisson_spacing_on_a_plane():
    m = grid(20, 20, 1.0)
    for count in (300, 1000):
        s = sample_points(m, "poisson", count, seed=1)
        assert len(s) == count and len(np.unique(s.points, axis=0)) == count
        # elimination gives no hard bound: the relative radius (min spacing / hexagonal packing's)
        # measured 0.64 to 0.66 over seeds 0-5 on this bounded square. Uniform points sit far closer.
        rel = min_spacing(s) / (2 * _r_max(m, count))
        assert rel > 0.6, rel
        assert min_spacing(sample_points(m, "uniform", count, seed=1)) / (2 * _r_max(m, count)) < 0.1


def test_poisson_spacing_on_the_bunny(bunny):
    s = sample_points(bunny, "poisson", 2000, seed=0)
    # on a curved surface, Euclidean distances across thin parts (the ears) are shorter: 0.63 measured
    assert min_spacing(s) / (2 * _r_max(bunny, 2000)) > 0.5
    assert sorted(s.order.tolist()) == list(range(2000))


def test_poisson_progressive_order_spreads_prefixes(bunny):
    s = sample_points(bunny, "poisson", 1500, seed=0)
    first = s.points[np.argsort(s.order)[:150]]
    assert min_spacing(first) > 2 * min_spacing(s)


# ---------------------------------------------------------------- determinism

@pytest.mark.parametrize("method", METHODS)
def test_same_seed_same_samples(bunny, method):
    a, b = sample_points(bunny, method, 300, seed=12), sample_points(bunny, method, 300, seed=12)
    assert a.points.tobytes() == b.points.tobytes() and np.array_equal(a.faces, b.faces)
    assert np.array_equal(a.order, b.order)
    assert not np.array_equal(a.points, sample_points(bunny, method, 300, seed=13).points)


# ---------------------------------------------------------------- coverage: the course's claim

def test_farthest_covers_better_than_uniform(bunny):
    dense, _ = sample_surface(bunny, 200_000, 99)
    radius = {m: covering_radius(sample_points(bunny, m, 2000, seed=0), dense) for m in METHODS}
    spacing = {m: min_spacing(sample_points(bunny, m, 2000, seed=0)) for m in METHODS}
    print("covering radius", radius, "min spacing", spacing)
    assert radius["farthest"] < 0.6 * radius["uniform"]
    assert radius["poisson"] < 0.7 * radius["uniform"]
    assert spacing["uniform"] < 0.1 * spacing["farthest"]
    # FPS's spacing is its last covering radius on the candidates: it cannot be below ½ its cover
    assert spacing["farthest"] >= 0.5 * radius["farthest"] * 0.9


def test_coverage_measures_on_known_points():
    p = np.array([[0.0, 0, 0], [1, 0, 0], [0, 3, 0]])
    assert min_spacing(p) == 1.0
    assert covering_radius(p, np.array([[0.0, 1.5, 0], [0.5, 0, 0]])) == 1.5
    assert covering_radius(p, p) == 0.0
    # a square grid of spacing h: the 4 nearest at h, so density 4 / (π h²)
    h = 0.1
    g = np.stack(np.meshgrid(np.arange(30) * h, np.arange(30) * h, [0.0], indexing="ij"), -1).reshape(-1, 3)
    rho = local_density(g, 4)
    inner = (np.abs(g[:, :2] - 1.45).max(axis=1) < 1.0)
    assert np.allclose(rho[inner], 4 / (np.pi * h * h))


# ---------------------------------------------------------------- bad input

@pytest.mark.parametrize("args, kwargs, words", [
    (("random", 10), {}, "sampling method"),
    (("uniform", 0), {}, "sample count"),
    (("uniform", -3), {}, "sample count"),
    (("uniform", True), {}, "sample count"),
    (("uniform", 2.5), {}, "sample count"),
    (("uniform", 10, -1), {}, "seed"),
    (("uniform", 10), {"oversample": 5}, "unknown option 'oversample'"),
    (("farthest", 10), {"radius": 1}, "unknown option 'radius'"),
    (("poisson", 10), {"oversample": 0.5}, "oversample"),
    (("farthest", 10), {"candidates": "edges"}, "candidates"),
    (("farthest", 10), {"engine": "gpu"}, "engine"),
    (("farthest", 10_000), {"candidates": "vertices"}, "more than the 12 candidate vertices"),
])
def test_bad_arguments(args, kwargs, words):
    with pytest.raises(GeometryError, match=words):
        sample_points(icosphere(0), *args, **kwargs)


def test_bad_meshes_and_points():
    with pytest.raises(GeometryError, match="TriMesh"):
        sample_points(np.zeros((3, 3)), "uniform", 5)
    flat = TriMesh(np.zeros((3, 3)), np.array([[0, 1, 2]]))
    with pytest.raises(GeometryError, match="zero area"):
        sample_points(flat, "farthest", 5)
    with pytest.raises(GeometryError, match="shape"):
        farthest_point_indices(np.zeros((5, 2)), 2)
    with pytest.raises(GeometryError, match="sample count"):
        farthest_point_indices(np.zeros((5, 3)), 6)
    with pytest.raises(GeometryError, match="start index"):
        farthest_point_indices(np.zeros((5, 3)), 2, start=5)
    with pytest.raises(GeometryError, match="at least 2"):
        min_spacing(np.zeros((1, 3)))
    with pytest.raises(GeometryError, match="shape"):
        covering_radius(np.zeros((0, 3)), np.zeros((4, 3)))
