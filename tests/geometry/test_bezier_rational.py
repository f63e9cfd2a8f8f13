"""Rational Bézier curves: exact circles (with a point at infinity), derivatives, homogeneous construction."""

import numpy as np
import pytest

from geometry.bezier import (
    arc,
    circle,
    evaluate,
    project,
    quarter_arc,
    rational_de_casteljau,
    rational_derivative,
    rational_evaluate,
    semicircle,
    to_homogeneous,
)
from geometry.errors import GeometryError

T = np.linspace(0.0, 1.0, 1001)


@pytest.mark.parametrize("r", [1.0, 2.5, 1e-3])
def test_semicircle_with_a_point_at_infinity_is_exact(r):
    pts, w = semicircle(r)
    np.testing.assert_array_equal(pts, [[-r, 0], [0, r], [r, 0]])
    np.testing.assert_array_equal(w, [1, 0, 1])
    c = rational_evaluate(pts, w, T)
    assert np.isfinite(c).all()
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), r, rtol=1e-12, atol=0)
    assert (c[:, 1] >= 0).all()  # the upper half, (0, r) at t = 1/2
    np.testing.assert_allclose(rational_evaluate(pts, w, 0.5), [0.0, r], atol=1e-15 * r)
    # the closed form derived in rational.py's docstring
    closed = np.stack([r * (2 * T - 1), 2 * r * T * (1 - T)], 1) / (T**2 + (1 - T) ** 2)[:, None]
    np.testing.assert_allclose(c, closed, atol=1e-14 * r)


def test_point_at_infinity_is_a_direction_not_the_limit_of_small_weights():
    pts, w = semicircle(1.0)
    h = to_homogeneous(pts, w)
    np.testing.assert_array_equal(h[1], [0.0, 1.0, 0.0])
    # a tiny positive weight at (0, r) gives a nearly straight segment, not a semicircle
    flat = rational_evaluate(pts, [1.0, 1e-9, 1.0], 0.5)
    assert abs(flat[1]) < 1e-8
    with pytest.raises(GeometryError, match="infinity"):
        project(h[1])


@pytest.mark.parametrize("r", [1.0, 3.0])
def test_quarter_arc_is_exact(r):
    pts, w = quarter_arc(r)
    np.testing.assert_allclose(w[1], np.sqrt(2) / 2)
    c = rational_evaluate(pts, w, T)
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), r, rtol=1e-12, atol=0)
    assert (c >= -1e-15).all()  # the first quadrant
    # an ordinary (polynomial) quadratic with the same points is not a circle: the test can fail
    poly = evaluate(pts, T)
    assert np.abs(np.linalg.norm(poly, axis=1) - r).max() > 1e-2 * r


@pytest.mark.parametrize("arcs", [2, 3, 4, 5, 8])
def test_full_circle_presets(arcs):
    center, r = np.array([0.5, -2.0]), 1.5
    segs = circle(r, center, arcs)
    assert len(segs) == arcs
    angles = []
    for k, (pts, w) in enumerate(segs):
        c = rational_evaluate(pts, w, T)
        np.testing.assert_allclose(np.linalg.norm(c - center, axis=1), r, rtol=1e-12, atol=0)
        # consecutive arcs join, and the last one closes the circle
        nxt = segs[(k + 1) % arcs][0]
        np.testing.assert_allclose(c[-1], nxt[0], atol=1e-12)
        a = np.unwrap(np.arctan2(*(c - center).T[::-1]))
        assert (np.diff(a) > 0).all()  # counter-clockwise
        angles.append(a[-1] - a[0])
    np.testing.assert_allclose(sum(angles), 2 * np.pi, atol=1e-12)
    np.testing.assert_allclose(segs[0][0][0], center + (r, 0), atol=1e-15)


def test_general_arc_and_its_limits():
    pts, w = arc((0, 0), 2.0, 0.3, 2.0)
    c = rational_evaluate(pts, w, T)
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), 2.0, rtol=1e-12)
    np.testing.assert_allclose(w[1], np.cos(1.0))
    for sweep in (0.0, np.pi, -4.0):
        with pytest.raises(GeometryError, match="sweep"):
            arc((0, 0), 1.0, 0.0, sweep)


def test_equal_weights_give_the_polynomial_curve():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(6, 3))
    np.testing.assert_allclose(rational_evaluate(pts, np.full(6, 2.5), T), evaluate(pts, T), atol=1e-12)


def test_rational_derivative_matches_finite_differences_and_the_circle_tangent():
    rng = np.random.default_rng(5)
    pts, w = rng.normal(size=(5, 2)), rng.uniform(0.2, 3.0, 5)
    t, h = np.linspace(0.02, 0.98, 30), 1e-6
    fd = (rational_evaluate(pts, w, t + h) - rational_evaluate(pts, w, t - h)) / (2 * h)
    np.testing.assert_allclose(rational_derivative(pts, w, t), fd, atol=1e-6)
    # on a circle the tangent is perpendicular to the radius, also through the point at infinity
    for pts, w in (semicircle(2.0), quarter_arc(1.0)):
        c, d = rational_evaluate(pts, w, T), rational_derivative(pts, w, T)
        assert np.abs(np.einsum("ij,ij->i", c, d)).max() < 1e-12 * np.abs(d).max()


def test_homogeneous_de_casteljau_levels_project_to_the_curve():
    pts, w = quarter_arc(1.0)
    levels = rational_de_casteljau(pts, w, 0.3)
    assert [lv.shape for lv in levels] == [(3, 3), (2, 3), (1, 3)]
    np.testing.assert_allclose(project(levels[-1][0]), rational_evaluate(pts, w, 0.3), atol=1e-15)
    # the semicircle's inner levels are finite even though level 0 holds a point at infinity
    pts, w = semicircle(1.0)
    inner = rational_de_casteljau(pts, w, 0.25)[1]
    assert np.isfinite(project(inner)).all()


@pytest.mark.parametrize(
    "weights, message",
    [
        ([1.0, -0.5, 1.0], ">= 0"),
        ([0.0, 1.0, 1.0], "end weights"),
        ([1.0, 1.0], "shape"),
        ([1, np.nan, 1], "finite"),
    ],
)
def test_bad_weights(weights, message):
    pts, _ = quarter_arc()
    with pytest.raises(GeometryError, match=message):
        rational_evaluate(pts, weights, 0.5)
