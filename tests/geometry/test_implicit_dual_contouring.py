"""Dual contouring (geometry/implicit/dual_contouring.py): closed, manifold, outward meshes of the
shape's genus; a box's corners and volume exact where marching cuts the corners off; the CSG
preset's volume nearer the Monte Carlo value than marching tetrahedra's on the same grid."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.spatial import cKDTree

from geometry.errors import GeometryError
from geometry.implicit import (Box, Plane, Rotate, Sphere, Torus, evaluate, example, grid_points, padded_bounds,
                               polygonize)
from geometry.implicit.dual_contouring import dual_contour
from test_implicit_marching import _check_closed_manifold_outward, _monte_carlo_csg_volume

HALF = (0.5, 0.7, 0.3)
CORNERS = np.array(list(itertools.product(*[(-c, c) for c in HALF])))


def _h(node, resolution):
    lo, hi = padded_bounds(node)
    return grid_points(lo, hi, resolution)[1]


@pytest.mark.parametrize("name, node, genus", [
    ("sphere", Sphere(0.8), 0), ("torus", Torus(0.8, 0.3), 1), ("box", Box(HALF), 0),
    ("csg-classic", example("csg-classic"), 5), ("blend", example("blend"), 0), ("rounded", example("rounded"), 5)])
def test_closed_manifold_outward_of_the_shape_s_genus(name, node, genus):
    _check_closed_manifold_outward(dual_contour(node, 48), node, genus, along_gradient=0.98)


@pytest.mark.parametrize("resolution", [16, 33])
def test_a_box_comes_out_exact(resolution):
    """Three face planes meet at each corner: its cell's QEF vertex is the corner itself, every
    vertex is on the surface and the volume is the box's; marching cuts each corner by a good
    part of a cell."""
    node = Box(HALF)
    m = dual_contour(node, resolution)
    h = _h(node, resolution)
    assert cKDTree(m.positions).query(CORNERS)[0].max() < 1e-9
    assert np.abs(evaluate(node, m.positions)).max() < 1e-9
    assert m.signed_volume() == pytest.approx(8 * np.prod(HALF), rel=1e-9)
    marched = polygonize(node, resolution)
    assert cKDTree(marched.positions).query(CORNERS)[0].min() > 0.2 * h


def test_a_rotated_box_keeps_its_corners_near():
    """Off the grid's axes a corner's three planes may not all cross its own cell's edges; still
    within a quarter cell, against about half a cell for marching."""
    node = Rotate(Box(HALF), (1.0, 1.0, 0.0), 30.0)
    corners = CORNERS @ node.matrix.T
    h = _h(node, 24)
    assert cKDTree(dual_contour(node, 24).positions).query(corners)[0].max() < 0.25 * h
    assert cKDTree(polygonize(node, 24).positions).query(corners)[0].min() > 0.4 * h


def test_csg_classic_volume_beats_marching_on_the_same_grid():
    want, _ = _monte_carlo_csg_volume()
    for resolution in (24, 48):
        dc = abs(dual_contour(example("csg-classic"), resolution).signed_volume() - want) / want
        mt = abs(polygonize(example("csg-classic"), resolution).signed_volume() - want) / want
        assert dc < mt / 3, (resolution, dc, mt)  # measured 0.14 % against 1.3 % at 24³
    assert dc < 0.002


def test_arguments_are_checked():
    with pytest.raises(GeometryError, match="implicit.resolution must be an integer in 4..512"):
        dual_contour(Sphere(), 2)
    with pytest.raises(GeometryError, match="unbounded"):
        dual_contour(Plane())
    assert dual_contour(Sphere(0.1), 8, bounds=((1, 1, 1), (2, 2, 2))).n_faces == 0  # nothing in the box
