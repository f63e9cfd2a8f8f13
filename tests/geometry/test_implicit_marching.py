"""Marching tetrahedra (geometry/implicit/marching_cubes.py): watertight, manifold, outward, welded
output with the topology of the shape; vertices on the zero set; area and volume as
skimage.measure.marching_cubes gives them on the same grid; the CSG preset's volume converging to
a Monte Carlo estimate and agreeing with a manifold3d mesh boolean of the same shapes."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.implicit import (Box, Plane, Sphere, Torus, Translate, Union, evaluate, example, gradient,
                               marching_cubes, polygonize, sample_grid)
from geometry.implicit import grid_points, padded_bounds
from geometry.mesh import TriMesh
from geometry.meshcheck import mesh_stats


def _area(m: TriMesh) -> float:
    p = m.positions[m.faces]
    return float(np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum() / 2)


def _grid(node, resolution, bounds=None):
    lo, hi = padded_bounds(node, bounds)
    origin, h, shape = grid_points(lo, hi, resolution)
    return sample_grid(node, origin, h, shape), h, origin


def _check_closed_manifold_outward(m: TriMesh, node, genus: int, along_gradient: float = 0.999):
    s = mesh_stats(m)
    assert s.is_closed and s.n_boundary_edges == 0
    assert s.is_manifold and len(s.multi_fan_vertices) == 0
    assert s.is_consistently_oriented
    assert s.n_components == 1 and s.genus == genus and s.euler_characteristic == 2 - 2 * genus
    assert len(s.unreferenced_vertices) == 0
    assert m.signed_volume() > 0
    # every face's normal points up the gradient, towards f > 0 (but where a face cuts a sharp
    # CSG edge: its centroid's gradient may belong to the other primitive)
    p = m.positions[m.faces]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    big = np.linalg.norm(n, axis=1) > 1e-12
    g = gradient(node, p.mean(axis=1)[big])
    assert (np.einsum("ij,ij->i", n[big], g) > 0).mean() > along_gradient
    return s


@pytest.mark.parametrize("resolution", [16, 33, 64])
def test_a_sphere_is_a_closed_outward_genus_0_surface_on_the_zero_set(resolution):
    node = Translate(Sphere(0.71), (0.013, -0.021, 0.007))
    f, h, origin = _grid(node, resolution)
    m = marching_cubes(f, h, origin)
    s = _check_closed_manifold_outward(m, node, 0)
    assert len(s.duplicated_vertices) == 0  # welded by edge: one vertex per crossed edge
    d = evaluate(node, m.positions)
    assert np.abs(d).max() <= np.sqrt(3) * h  # on a crossed grid edge of a 1-Lipschitz f
    # and for a sphere much closer: linear interpolation along an edge of length <= √3 h errs by at
    # most L² max|f''| / 8, with |f''| <= 1 / |p| <= 1 / (R − 2h) near the surface
    assert np.abs(d).max() <= 3 * h * h / (8 * (0.71 - 2 * h))
    assert m.signed_volume() == pytest.approx(4 / 3 * np.pi * 0.71 ** 3, rel=8 * h)


def test_a_torus_has_euler_characteristic_0():
    node = Torus(0.8, 0.3)
    m = polygonize(node, 48)
    _check_closed_manifold_outward(m, node, 1)
    assert m.signed_volume() == pytest.approx(2 * np.pi ** 2 * 0.8 * 0.3 ** 2, rel=0.01)


def test_csg_classic_is_closed_with_genus_5():
    """A box with three orthogonal through-holes meeting at its centre has genus 5."""
    node = example("csg-classic")
    f, h, origin = _grid(node, 64)
    m = marching_cubes(f, h, origin)
    _check_closed_manifold_outward(m, node, 5, along_gradient=0.99)
    assert np.abs(evaluate(node, m.positions)).max() <= np.sqrt(3) * h


def test_exact_zeros_on_the_grid_still_give_a_manifold():
    """Samples exactly on the surface (a box whose faces lie on grid planes) count as outside,
    so the mesh stays closed and manifold (with zero-area faces where edges end on the surface)."""
    node = Box((0.5, 0.5, 0.5))
    f, h, origin = _grid(node, 21, bounds=((-1, -1, -1), (1, 1, 1)))
    assert (f == 0).sum() > 100
    m = marching_cubes(f, h, origin)
    s = mesh_stats(m)
    assert s.is_closed and s.is_manifold and s.is_consistently_oriented and s.euler_characteristic == 2
    # the surface through the zeros is the box's faces: its cells' outside half, volume (1 − h)³ .. 1
    assert (1 - h) ** 3 - 1e-9 <= m.signed_volume() <= 1.0 + 1e-9


def test_two_separate_spheres_are_two_components_and_empty_grids_give_no_faces():
    node = Union((Translate(Sphere(0.4), (-0.6, 0, 0)), Translate(Sphere(0.3), (0.6, 0, 0))))
    s = mesh_stats(polygonize(node, 40))
    assert s.n_components == 2 and s.euler_characteristic == 4 and s.is_closed and s.is_manifold
    assert marching_cubes(np.ones((5, 5, 5))).n_faces == 0
    assert marching_cubes(-np.ones((5, 5, 5))).n_faces == 0


@pytest.mark.parametrize("name", ["sphere", "torus", "csg-classic", "blend", "quartic"])
def test_area_and_volume_match_skimage_on_the_same_grid(name):
    measure = pytest.importorskip("skimage.measure")
    node = Sphere(0.8) if name == "sphere" else example(name)
    f, h, origin = _grid(node, 64)
    ours = marching_cubes(f, h, origin)
    verts, faces, _, _ = measure.marching_cubes(f, 0.0, spacing=(h, h, h))
    peer = TriMesh(verts + origin, faces.astype(np.int64))
    assert _area(ours) == pytest.approx(measure.mesh_surface_area(verts, faces), rel=0.01)
    assert ours.signed_volume() == pytest.approx(abs(peer.signed_volume()), rel=0.01)


def _monte_carlo_csg_volume(samples: int = 4_000_000) -> tuple[float, float]:
    """The csg-classic volume by Monte Carlo in the positive octant (the shape has the cube's
    mirror symmetries), and the estimate's standard error."""
    node = example("csg-classic")
    rng = np.random.default_rng(2024)
    hits = 0
    for _ in range(samples // 1_000_000):
        hits += int((evaluate(node, rng.uniform(0, 1, size=(1_000_000, 3))) < 0).sum())
    p = hits / samples
    return 8 * p, 8 * np.sqrt(p * (1 - p) / samples)


def test_csg_classic_volume_converges_to_the_monte_carlo_value():
    want, sigma = _monte_carlo_csg_volume()
    assert sigma / want < 1e-3  # 0.05 %, well under the differences tested
    errors = [abs(polygonize(example("csg-classic"), r).signed_volume() - want) / want for r in (24, 48, 96)]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.004


def test_csg_classic_volume_agrees_with_a_manifold3d_boolean():
    m3 = pytest.importorskip("manifold3d")
    box = m3.Manifold.cube((2.0, 2.0, 2.0), True)
    solid = box ^ m3.Manifold.sphere(1.3, 512)
    drill = m3.Manifold.cylinder(3.0, 0.5, -1.0, 512, True)  # along z
    drills = drill + drill.rotate((90.0, 0.0, 0.0)) + drill.rotate((0.0, 90.0, 0.0))
    peer = solid - drills
    assert peer.genus() == 5
    ours = polygonize(example("csg-classic"), 96)
    assert ours.signed_volume() == pytest.approx(peer.volume(), rel=0.01)
    assert _area(ours) == pytest.approx(peer.surface_area(), rel=0.02)


def test_polygonize_checks_its_arguments():
    with pytest.raises(GeometryError, match="unbounded"):
        polygonize(Plane())
    with pytest.raises(GeometryError, match="implicit.resolution must be an integer in 4..512"):
        polygonize(Sphere(), 2)
    with pytest.raises(GeometryError, match="bounds must be"):
        polygonize(Sphere(), 16, bounds=((0, 0, 0), (0, 1, 1)))
    with pytest.raises(GeometryError, match="grid must have shape"):
        marching_cubes(np.zeros((4, 4)))
    # a plane inside given bounds meshes to an open sheet
    s = mesh_stats(polygonize(Plane((0, 0, 1), 0.1), 16, bounds=((-1, -1, -1), (1, 1, 1))))
    assert s.n_boundary_loops == 1 and s.is_manifold


@pytest.mark.parametrize("name, genus", [("csg-classic", 5), ("blend", 0), ("torus", 1), ("quartic", 5),
                                         ("capsule-blend", 0), ("rounded", 5)])
def test_every_example_polygonizes_to_a_closed_oriented_surface_of_its_genus(name, genus):
    from geometry.implicit import EXAMPLES

    assert name in EXAMPLES
    node = example(name)
    m = polygonize(node, 48)
    # the sharp-edged CSG shapes tilt some faces at their creases; the quartic is no distance but
    # its gradient still points outward
    _check_closed_manifold_outward(m, node, genus, along_gradient=0.98)


def test_the_genus_table_above_covers_every_example():
    from geometry.implicit import EXAMPLES

    params = test_every_example_polygonizes_to_a_closed_oriented_surface_of_its_genus.pytestmark[0].args[1]
    assert sorted(name for name, _ in params) == sorted(EXAMPLES)
