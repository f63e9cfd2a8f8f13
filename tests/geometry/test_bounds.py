"""The enclosing sphere: every point inside, and close to the smallest sphere."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.bounds import enclosing_sphere
from geometry.primitives import cube, icosphere, tetrahedron


def _inside(points, c, r):
    return (np.linalg.norm(points - c, axis=1) <= r * (1 + 1e-9)).all()


def test_closed_forms():
    # a regular tetrahedron's smallest sphere is its circumsphere, about its centroid
    t = np.array([(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)], dtype=float) + (3, -2, 5)
    c, r = enclosing_sphere(t)
    assert np.allclose(c, (3, -2, 5), atol=0.02) and r == pytest.approx(np.sqrt(3), rel=0.01)
    c, r = enclosing_sphere(cube(2.0).positions)
    assert np.allclose(c, 0, atol=1e-12) and r == pytest.approx(np.sqrt(3), rel=1e-12)  # symmetric: exact
    c, r = enclosing_sphere(icosphere(3, radius=2.0).positions)
    assert np.allclose(c, 0, atol=0.01) and r == pytest.approx(2.0, rel=0.005)
    assert enclosing_sphere(np.zeros((1, 3)))[1] == 0.0


def test_the_course_tetrahedron_is_framed_about_its_middle_not_its_box():
    p = tetrahedron().positions
    c, r = enclosing_sphere(p)
    box = (p.min(axis=0) + p.max(axis=0)) / 2
    assert _inside(p, c, r)
    # the box's centre needs a sphere a quarter larger; ours is the circumsphere's size
    assert r < 0.8 * np.linalg.norm(p - box, axis=1).max()


@pytest.mark.parametrize("seed", range(5))
def test_random_clouds_against_trimesh(seed):
    nsphere = pytest.importorskip("trimesh.nsphere")
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(500, 3)) * rng.uniform(0.1, 3, 3) + rng.normal(size=3) * 10
    c, r = enclosing_sphere(p)
    assert _inside(p, c, r)
    _, r_min = nsphere.minimum_nsphere(p)
    assert r_min <= r <= 1.05 * r_min
