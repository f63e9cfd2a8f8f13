"""Knot insertion (Boehm) leaves the curve unchanged; B-splines as Bézier pieces; NURBS and the exact circle."""

import numpy as np
import pytest

from geometry.bezier import (
    bspline_to_bezier,
    de_boor,
    de_casteljau_point,
    domain,
    insert_knot,
    nurbs_circle,
    nurbs_construction,
    nurbs_point,
    open_uniform_knots,
    uniform_cubic_to_bezier,
    uniform_knots,
)
from geometry.errors import GeometryError

from test_bspline_curves import DEGREES, KINDS, knots_of  # the knot vectors of every kind


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("p", DEGREES)
def test_knot_insertion_leaves_the_curve_unchanged(p, kind):
    rng = np.random.default_rng(100 + p)
    n = p + 6
    u, c = knots_of(kind, rng, n, p), rng.uniform(-1, 1, (n, 3))
    lo, hi = domain(u, p)
    x = np.linspace(lo, hi, 777)
    before = de_boor(c, u, p, x)
    # a fresh value, an existing knot (where it has room), and the domain's ends
    room = [k for k in np.unique(u[p : n + 1]) if np.count_nonzero(u == k) < p + 1]
    for ub in [rng.uniform(lo, hi), *room]:
        c2, u2 = insert_knot(c, u, p, ub)
        assert c2.shape == (n + 1, 3) and len(u2) == len(u) + 1
        assert np.count_nonzero(u2 == ub) == np.count_nonzero(u == ub) + 1
        assert domain(u2, p) == (lo, hi)
        np.testing.assert_allclose(de_boor(c2, u2, p, x), before, atol=1e-12, rtol=0)


def test_repeated_insertion_up_to_multiplicity_p_interpolates_and_a_wrong_rule_is_caught():
    rng = np.random.default_rng(7)
    p, n = 3, 8
    u, c = open_uniform_knots(n, p), rng.normal(size=(n, 2))
    x = np.linspace(0, n - p, 301)
    c3, u3 = insert_knot(c, u, p, 2.5, times=p)
    np.testing.assert_allclose(de_boor(c3, u3, p, x), de_boor(c, u, p, x), atol=1e-12)
    # at multiplicity p the curve passes through a control point: the one at index k - p
    k = np.flatnonzero(u3 == 2.5)[-1]
    np.testing.assert_allclose(c3[k - p], de_boor(c, u, p, 2.5), atol=1e-12)
    # the check is sharp: moving one inserted point changes the curve far beyond 1e-12
    wrong = c3.copy()
    wrong[k - 1] += 1e-6
    assert np.abs(de_boor(wrong, u3, p, x) - de_boor(c, u, p, x)).max() > 1e-8


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: insert_knot(np.zeros((5, 2)), open_uniform_knots(5, 3), 3, 0.0),
         r"u = 0 already has multiplicity 4 .*exceed p \+ 1 = 4"),
        (lambda: insert_knot(np.zeros((5, 2)), open_uniform_knots(5, 3), 3, 1.0, times=4),
         r"u = 1 already has multiplicity 1"),
        (lambda: insert_knot(np.zeros((5, 2)), open_uniform_knots(5, 3), 3, 2.5),
         r"u = 2\.5 is outside the domain \[knots\[3\], knots\[5\]\] = \[0, 2\]"),
        (lambda: insert_knot(np.zeros((5, 2)), open_uniform_knots(5, 3), 3, "a"), r"u must be a finite number"),
        (lambda: insert_knot(np.zeros((5, 2)), open_uniform_knots(5, 3), 3, 1.0, times=0), r"times must be"),
    ],
)
def test_bad_insertions_name_what_is_wrong(call, message):
    with pytest.raises(GeometryError, match=message):
        call()


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("p", DEGREES)
def test_bezier_pieces_evaluated_by_de_casteljau_are_the_b_spline(p, kind):
    rng = np.random.default_rng(200 + p)
    n = p + 7
    u, c = knots_of(kind, rng, n, p), rng.uniform(-1, 1, (n, 2))
    pieces = bspline_to_bezier(c, u, p)
    breaks = np.unique(u[p : n + 1])
    assert pieces.shape == (len(breaks) - 1, p + 1, 2)
    s = np.linspace(0.0, 1.0, 101)
    for piece, a, b in zip(pieces, breaks[:-1], breaks[1:]):
        # s = 1 is compared with the left limit: at a knot of multiplicity p + 1 the curve jumps
        x = a + s * (b - a)
        x[-1] = np.nextafter(b, a)
        np.testing.assert_allclose(de_casteljau_point(piece, s), de_boor(c, u, p, x), atol=1e-12, rtol=0)


def test_uniform_cubic_pieces_agree_with_uniform_cubic_to_bezier():
    d = np.random.default_rng(5).normal(size=(9, 3))
    pieces = bspline_to_bezier(d, uniform_knots(9, 3), 3)
    flat = uniform_cubic_to_bezier(d)
    assert pieces.shape == (6, 4, 3)
    np.testing.assert_allclose(pieces, np.stack([flat[3 * s : 3 * s + 4] for s in range(6)]), atol=1e-14)
    # C2 at every joint, as the course's slide says: second differences match across joints
    for a, b in zip(pieces[:-1], pieces[1:]):
        np.testing.assert_allclose(a[3], b[0], atol=1e-14)
        np.testing.assert_allclose(a[3] - a[2], b[1] - b[0], atol=1e-14)
        np.testing.assert_allclose(a[3] - 2 * a[2] + a[1], b[2] - 2 * b[1] + b[0], atol=1e-14)


def test_open_uniform_single_span_is_its_own_bezier_curve():
    c = np.random.default_rng(6).normal(size=(6, 2))
    np.testing.assert_array_equal(bspline_to_bezier(c, [0] * 6 + [1] * 6, 5), c[None])


# --- NURBS -------------------------------------------------------------------------------------


@pytest.mark.parametrize("r", [1.0, 2.5])
def test_quadratic_nurbs_circle_is_exact(r):
    pts, w, knots, p = nurbs_circle(r)
    assert pts.shape == (9, 2) and w.shape == (9,) and len(knots) == 12 and p == 2
    np.testing.assert_allclose(w[1::2], np.sqrt(2) / 2)
    t = np.linspace(0.0, 1.0, 10_001)
    c = nurbs_point(pts, w, knots, p, t)
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), r, rtol=1e-12, atol=0)
    np.testing.assert_allclose(c[[0, 2500, 5000, 7500, -1]], r * np.array([[1, 0], [0, 1], [-1, 0], [0, -1], [1, 0]]),
                               atol=1e-14 * r)
    angle = np.unwrap(np.arctan2(c[:, 1], c[:, 0]))
    assert (np.diff(angle) > 0).all() and angle[-1] - angle[0] == pytest.approx(2 * np.pi)
    # the same control points with unit weights are a polynomial B-spline, not a circle
    poly = de_boor(pts, knots, p, t)
    assert np.abs(np.linalg.norm(poly, axis=1) - r).max() > 1e-2 * r


def test_nurbs_with_unit_weights_is_the_b_spline_and_weights_pull():
    rng = np.random.default_rng(8)
    c, u = rng.normal(size=(7, 3)), open_uniform_knots(7, 3)
    t = np.linspace(0, 4, 99)
    np.testing.assert_allclose(nurbs_point(c, np.ones(7), u, 3, t), de_boor(c, u, 3, t), atol=1e-14)
    np.testing.assert_allclose(nurbs_point(c, np.full(7, 3.0), u, 3, t), de_boor(c, u, 3, t), atol=1e-14)
    w = np.ones(7)
    w[3] = 50.0  # a large weight pulls the curve towards its point
    near = lambda ww: np.linalg.norm(nurbs_point(c, ww, u, 3, t) - c[3], axis=1).min()  # noqa: E731
    assert near(w) < 0.5 * near(np.ones(7))


def test_nurbs_construction_ends_on_the_circle_and_level_zero_is_the_control_points():
    pts, w, knots, p = nurbs_circle(1.0)
    levels = nurbs_construction(pts, w, knots, p, 0.6)
    assert [lv.shape for lv in levels] == [(3, 2), (2, 2), (1, 2)]
    np.testing.assert_allclose(levels[0], pts[4:7], atol=1e-15)  # t = 0.6 is in the span [1/2, 3/4]
    np.testing.assert_allclose(levels[-1][0], nurbs_point(pts, w, knots, p, 0.6), atol=1e-15)
    assert np.linalg.norm(levels[-1][0]) == pytest.approx(1.0, abs=1e-14)
    # the inner level's points are the projections of homogeneous combinations: not on the circle
    assert np.abs(np.linalg.norm(levels[1], axis=1) - 1).max() > 1e-3


@pytest.mark.parametrize(
    "weights, message",
    [([1, 1, 0, 1, 1], r"weights\[2\] = 0\.0 must be a positive"), ([1, 1, 1], r"weights must be 5 numbers"),
     ([1, -1, 1, 1, 1], r"weights\[1\] = -1\.0"), ([1, 1, 1, np.inf, 1], r"weights\[3\] = inf")],
)
def test_bad_weights(weights, message):
    with pytest.raises(GeometryError, match=message):
        nurbs_point(np.zeros((5, 2)), weights, open_uniform_knots(5, 2), 2, 0.5)
