"""Bézier curves: Bernstein basis, de Casteljau vs Bernstein form, classic properties for degrees 1..12."""

from math import comb

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from geometry.bezier import (
    bernstein,
    de_casteljau,
    de_casteljau_point,
    elevate,
    evaluate,
    evaluate_derivative,
    hodograph,
    split,
)
from geometry.errors import GeometryError

DEGREES = range(1, 13)
T = np.linspace(0.0, 1.0, 101)


def control(n, d=2, seed=0):
    return np.random.default_rng(1000 * n + 10 * d + seed).uniform(-1.0, 1.0, (n + 1, d))


def test_bernstein_matches_closed_form_and_partitions_unity():
    for n in range(0, 16):
        b = bernstein(n, T)
        closed = np.array([[comb(n, i) * t**i * (1 - t) ** (n - i) for i in range(n + 1)] for t in T])
        assert b.shape == (len(T), n + 1)
        np.testing.assert_allclose(b, closed, atol=1e-14)
        np.testing.assert_allclose(b.sum(axis=1), 1.0, atol=1e-14)
        assert (b >= 0).all()


def test_bernstein_derivatives_match_finite_differences():
    h = 1e-6
    t = np.linspace(0.05, 0.95, 19)
    for n in (1, 3, 7):
        for k in (1, 2):
            lower = bernstein(n, t, k - 1)
            fd = (bernstein(n, t + h, k - 1) - bernstein(n, t - h, k - 1)) / (2 * h)
            np.testing.assert_allclose(bernstein(n, t, k), fd, atol=1e-5 * max(1, n**k))
            assert lower.shape == fd.shape
    assert not bernstein(3, T, 4).any()


def test_scalar_and_shaped_parameters_keep_their_shape():
    p = control(4, 3)
    assert evaluate(p, 0.3).shape == (3,)
    assert evaluate(p, np.zeros((2, 5))).shape == (2, 5, 3)
    levels = de_casteljau(p, 0.3)
    assert [lv.shape for lv in levels] == [(5 - r, 3) for r in range(5)]
    assert de_casteljau(p, np.zeros((2, 5)))[2].shape == (2, 5, 3, 3)


@pytest.mark.parametrize("n", DEGREES)
@pytest.mark.parametrize("d", [1, 2, 3, 4])
def test_de_casteljau_equals_bernstein_form(n, d):
    p = control(n, d)
    np.testing.assert_allclose(de_casteljau_point(p, T), evaluate(p, T), atol=1e-12, rtol=0)


@pytest.mark.parametrize("n", DEGREES)
def test_endpoints_interpolated_and_end_tangents(n):
    p = control(n, 3)
    np.testing.assert_allclose(evaluate(p, 0.0), p[0], atol=1e-15)
    np.testing.assert_allclose(evaluate(p, 1.0), p[-1], atol=1e-15)
    np.testing.assert_allclose(evaluate_derivative(p, 0.0), n * (p[1] - p[0]), atol=1e-12)
    np.testing.assert_allclose(evaluate_derivative(p, 1.0), n * (p[-1] - p[-2]), atol=1e-12)


@pytest.mark.parametrize("n", DEGREES)
def test_hodograph_is_the_derivative(n):
    p = control(n, 2)
    h = 1e-6
    t = np.linspace(0.01, 0.99, 25)
    np.testing.assert_allclose(evaluate(hodograph(p), t), evaluate_derivative(p, t), atol=1e-10)
    fd = (evaluate(p, t + h) - evaluate(p, t - h)) / (2 * h)
    np.testing.assert_allclose(evaluate_derivative(p, t), fd, atol=1e-6 * n)
    if n >= 2:
        np.testing.assert_allclose(
            evaluate(hodograph(p, 2), t), evaluate_derivative(p, t, 2), atol=1e-9 * n**2
        )
    assert hodograph(p, n + 1).shape == (1, 2) and not hodograph(p, n + 1).any()


def _inside_hull(points, hull_points, tol=1e-12):
    hull = ConvexHull(hull_points)
    # each facet: normal . x + offset <= 0 inside
    return (points @ hull.equations[:, :-1].T + hull.equations[:, -1] <= tol).all(axis=1)


@pytest.mark.parametrize("n", DEGREES)
def test_convex_hull_containment(n):
    for d in (2, 3):
        if n < d:
            continue  # n + 1 <= d points span no full-dimensional hull; degree 1 is checked below
        for seed in range(3):
            p = control(n, d, seed)
            assert _inside_hull(evaluate(p, T), p).all()
            # and the test itself can fail: points pushed out of the hull are detected
            far = p.mean(axis=0) + 3.0 * (p.max(axis=0) - p.mean(axis=0))
            assert not _inside_hull(far[None], p).any()
    if n == 1:
        p = control(1, 2)
        c = evaluate(p, T)
        cross = (p[1] - p[0])[0] * (c - p[0])[:, 1] - (p[1] - p[0])[1] * (c - p[0])[:, 0]
        along = (c - p[0]) @ (p[1] - p[0]) / ((p[1] - p[0]) @ (p[1] - p[0]))
        assert np.abs(cross).max() < 1e-15  # on the segment's line
        assert along.min() >= -1e-15 and along.max() <= 1 + 1e-15  # and between its ends


@pytest.mark.parametrize("n", DEGREES)
def test_affine_invariance(n):
    rng = np.random.default_rng(n)
    p = control(n, 3)
    a = rng.normal(size=(3, 3))
    b = rng.normal(size=3)
    np.testing.assert_allclose(evaluate(p @ a.T + b, T), evaluate(p, T) @ a.T + b, atol=1e-12)


@pytest.mark.parametrize("n", DEGREES)
@pytest.mark.parametrize("t0", [0.5, 0.2, 0.85])
def test_split_reproduces_the_curve(n, t0):
    p = control(n, 2)
    left, right = split(p, t0)
    assert left.shape == right.shape == p.shape
    np.testing.assert_allclose(left[-1], right[0], atol=0)
    s = np.linspace(0, 1, 41)
    np.testing.assert_allclose(evaluate(left, s), evaluate(p, t0 * s), atol=1e-12)
    np.testing.assert_allclose(evaluate(right, s), evaluate(p, t0 + (1 - t0) * s), atol=1e-12)


@pytest.mark.parametrize("n", DEGREES)
def test_degree_elevation_keeps_the_curve(n):
    p = control(n, 3)
    e = elevate(p)
    assert e.shape == (n + 2, 3)
    np.testing.assert_allclose(evaluate(e, T), evaluate(p, T), atol=1e-12)
    e3 = elevate(p, 3)
    np.testing.assert_allclose(evaluate(e3, T), evaluate(p, T), atol=1e-12)
    # elevated control polygons shrink towards the curve: they stay in the original hull
    if n >= 2:
        assert _inside_hull(e3[:, :2], p[:, :2]).all()


def test_construction_levels_are_the_lerps_drawn_at_t():
    p = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])
    levels = de_casteljau(p, 0.5)
    np.testing.assert_allclose(levels[1], [[0, 0.5], [0.5, 1], [1, 0.5]])
    np.testing.assert_allclose(levels[2], [[0.25, 0.75], [0.75, 0.75]])
    np.testing.assert_allclose(levels[3], [[0.5, 0.75]])


@pytest.mark.parametrize(
    "bad",
    [[], [[np.nan, 0.0]], [[0.0, 0.0], [1.0, np.inf]], [1.0, 2.0], "abc", [[[0.0]]]],
)
def test_bad_control_points_are_geometry_errors(bad):
    with pytest.raises(GeometryError):
        evaluate(bad, 0.5)


def test_bad_parameters_are_geometry_errors():
    p = control(3)
    with pytest.raises(GeometryError, match="t must be finite"):
        evaluate(p, [0.0, np.nan])
    with pytest.raises(GeometryError, match="degree"):
        bernstein(-1, 0.5)
    with pytest.raises(GeometryError, match="t must be a finite number"):
        split(p, np.inf)
    with pytest.raises(GeometryError, match="times"):
        elevate(p, -1)
