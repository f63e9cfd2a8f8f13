"""Slices of an implicit function and their zero contour (geometry/implicit/slices.py): the values
are f at the plane's points; the contour is closed, on the zero set, runs with the inside on
its left, and encloses the cross-section's area; saddles stay manifold."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.implicit import Sphere, Torus, evaluate, example
from geometry.implicit.slices import marching_squares, slice_values, zero_contour


def _closed(segments) -> bool:
    """Every endpoint starts exactly one segment and ends exactly one (the same floats)."""
    starts = Counter(map(tuple, segments[:, 0].tolist()))
    ends = Counter(map(tuple, segments[:, 1].tolist()))
    return starts == ends and set(starts.values()) == {1}


def _signed_area(segments) -> float:
    a, b = segments[:, 0], segments[:, 1]
    return float((a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]).sum() / 2)


def test_slice_values_are_f_on_the_plane():
    node = example("csg-classic")
    for plane in "xyz":
        s = slice_values(node, plane, 0.37, 64)
        p = s.to_world(np.stack(np.meshgrid(s.u, s.v, indexing="ij"), axis=-1))
        assert p.shape == s.values.shape + (3,)
        assert np.allclose(p[..., "xyz".index(plane)], 0.37)
        assert np.array_equal(s.values, evaluate(node, p.reshape(-1, 3)).reshape(s.values.shape))
        assert max(len(s.u), len(s.v)) == 64


def test_the_contour_of_a_sphere_slice_is_the_closed_counter_clockwise_circle():
    seg2 = None
    for plane in "xyz":
        s = slice_values(Sphere(0.8), plane, 0.3, 128)
        seg2 = marching_squares(s.values, s.u, s.v)
        rho = np.sqrt(0.8 ** 2 - 0.3 ** 2)
        h = s.u[1] - s.u[0]
        assert _closed(seg2)
        assert np.abs(np.linalg.norm(seg2.reshape(-1, 2), axis=1) - rho).max() < h * h  # on the circle
        assert _signed_area(seg2) == pytest.approx(np.pi * rho ** 2, rel=0.005)  # inside on the left
    world = zero_contour(Sphere(0.8), "z", 0.3, 128)
    assert world.shape == seg2.shape[:2] + (3,) and np.allclose(world[..., 2], 0.3)
    assert np.abs(evaluate(Sphere(0.8), world.reshape(-1, 3))).max() < 1e-3


def test_a_torus_slice_has_two_loops_around_an_annulus():
    R, r = 0.8, 0.3
    s = slice_values(Torus(R, r), "y", 0.0, 200)  # the torus' equatorial plane: an annulus
    seg = marching_squares(s.values, s.u, s.v)
    assert _closed(seg)
    assert _signed_area(seg) == pytest.approx(np.pi * ((R + r) ** 2 - (R - r) ** 2), rel=0.005)
    radii = np.linalg.norm(seg[:, 0], axis=1)
    assert np.isclose(radii, R + r, atol=1e-3).sum() + np.isclose(radii, R - r, atol=1e-3).sum() == len(seg)


@pytest.mark.parametrize("centre", [-1.0, 1.0])
def test_saddles_are_decided_by_the_centre_and_stay_manifold(centre):
    """A checkerboard of corner signs makes every cell a saddle. Its centre value (the mean of the
    corners, here 0.1 · centre) decides: inside, the inside corners join across the cell and each
    segment cuts off an outside corner; outside, the reverse."""
    u = v = np.arange(6.0)
    f = np.where(np.add.outer(np.arange(6), np.arange(6)) % 2 == 0, -1.0, 1.0) + 0.1 * centre
    seg = marching_squares(f, u, v)
    assert len(seg) == 2 * 25  # two segments in each of the 5 × 5 cells
    counts = Counter(map(tuple, seg.reshape(-1, 2).tolist()))
    for (x, y), k in counts.items():  # shared by two segments inside, one on the border
        assert k == (1 if x in (0.0, 5.0) or y in (0.0, 5.0) else 2)
    # the corner a segment cuts off is the grid point nearest its midpoint
    mid = seg.mean(axis=1)
    corner = np.rint(mid).astype(int)
    cut_inside = f[corner[:, 0], corner[:, 1]] < 0
    assert (cut_inside == (centre > 0)).all()
    # inside on the left: around a cut-off inside corner the segment turns counter-clockwise
    d = seg[:, 1] - seg[:, 0]
    to_corner = corner - mid
    cross = d[:, 0] * to_corner[:, 1] - d[:, 1] * to_corner[:, 0]
    assert ((cross > 0) == cut_inside).all()


def test_bad_slice_arguments_are_named():
    with pytest.raises(GeometryError, match="implicit.slice_plane must be one of 'x', 'y', 'z'"):
        slice_values(Sphere(), "w")
    with pytest.raises(GeometryError, match="values must have shape"):
        marching_squares(np.zeros((3, 3)), np.arange(3), np.arange(4))
