"""Piecewise cubics: continuity modes hold after random edits (property-based), editor rules; de Boor."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline

from geometry.bezier import (
    MODES,
    PiecewiseCubic,
    de_boor,
    evaluate,
    evaluate_derivative,
    uniform_cubic_to_bezier,
    uniform_knots,
)
from geometry.errors import GeometryError

RANK = {"C0": 0, "G1": 1, "C1": 2}
coord = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)


def observed(curve: PiecewiseCubic, j: int, tol=1e-9) -> str:
    """The continuity at joint j measured on the segments' own derivatives, not with the library's check."""
    segs = curve.segments()
    scale = max(np.ptp(curve.points, axis=0).max(), 1.0)
    if np.linalg.norm(evaluate(segs[j - 1], 1.0) - evaluate(segs[j], 0.0)) > tol * scale:
        return "none"
    da, db = evaluate_derivative(segs[j - 1], 1.0), evaluate_derivative(segs[j], 0.0)
    if np.linalg.norm(da - db) <= 3 * tol * scale:
        return "C1"
    la, lb = np.linalg.norm(da), np.linalg.norm(db)
    if la <= 3 * tol * scale or lb <= 3 * tol * scale:
        return "G1"  # a zero-length handle: trivially collinear (the documented convention)
    ua, ub = da / la, db / lb
    if np.linalg.norm(ua - ub) <= 1e-7:
        return "G1"
    return "C0"


def assert_modes_hold(curve: PiecewiseCubic):
    for j, mode in enumerate(curve.modes, start=1):
        got = observed(curve, j)
        assert got != "none" and RANK[got] >= RANK[mode], f"joint {j} is {mode} but measures {got}"
        assert RANK[curve.joint_continuity(j)] >= RANK[mode]


@st.composite
def curves_and_edits(draw):
    k = draw(st.integers(1, 5))
    d = draw(st.sampled_from([2, 3]))
    points = draw(st.lists(st.lists(coord, min_size=d, max_size=d), min_size=3 * k + 1, max_size=3 * k + 1))
    modes = draw(st.lists(st.sampled_from(MODES), min_size=k - 1, max_size=k - 1))
    move = st.tuples(st.just("move"), st.integers(0, 3 * k), st.lists(coord, min_size=d, max_size=d))
    switch = st.tuples(st.just("mode"), st.integers(1, max(k - 1, 1)), st.sampled_from(MODES))
    edits = draw(st.lists(st.one_of(move, switch) if k > 1 else move, max_size=12))
    return np.array(points), tuple(modes), edits


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(curves_and_edits())
def test_modes_hold_after_random_edits(case):
    points, modes, edits = case
    curve = PiecewiseCubic(points, modes)
    assert_modes_hold(curve)
    for kind, a, b in edits:
        before = curve
        if kind == "move":
            curve = curve.moved(a, b)
            np.testing.assert_allclose(
                curve.points[a], b, atol=1e-12
            )  # the dragged point lands where dropped
            # only the dragged point's joint changes: its anchor and the two handles around it
            anchor = a if a % 3 == 0 else (a + 1 if a % 3 == 2 else a - 1)
            untouched = np.abs(np.arange(len(points)) - anchor) > 1
            np.testing.assert_array_equal(curve.points[untouched], before.points[untouched])
        else:
            curve = curve.with_mode(a, b)
            assert curve.modes[a - 1] == b
        assert_modes_hold(curve)


def zigzag(k=3, modes=None):
    rng = np.random.default_rng(7)
    pts = np.cumsum(
        rng.uniform(0.5, 1.5, (3 * k + 1, 2)) * [1, 0] + rng.normal(0, 1, (3 * k + 1, 2)) * [0, 1], 0
    )
    return PiecewiseCubic(pts, modes or ("C0",) * (k - 1))


def test_c0_curve_is_not_smooth_until_a_mode_imposes_it():
    c = zigzag()
    assert [observed(c, j) for j in (1, 2)] == ["C0", "C0"]  # the check can see a kink
    c1 = c.with_mode(1, "C1")
    np.testing.assert_allclose(
        c1.points[3], 0.5 * (c.points[2] + c.points[4])
    )  # a_n = b_0 = (a_(n-1) + b_1) / 2
    g1 = c.with_mode(2, "G1")
    np.testing.assert_array_equal(g1.points[5:7], c.points[5:7])  # anchor and incoming handle stay
    assert np.isclose(np.linalg.norm(g1.points[7] - g1.points[6]), np.linalg.norm(c.points[7] - c.points[6]))
    assert observed(c1, 1) == "C1" and observed(g1, 2) == "G1"


def test_editor_rules_per_mode():
    c = zigzag(modes=("C1", "G1"))
    q = c.points[2] + [0.3, -0.7]
    m = c.moved(2, q)  # incoming handle of C1 joint 1: the outgoing one mirrors
    np.testing.assert_allclose(m.points[4], 2 * m.points[3] - q)
    np.testing.assert_array_equal(m.points[3], c.points[3])
    g = c.moved(
        7, c.points[7] + [1.0, 2.0]
    )  # outgoing handle of G1 joint 2: the incoming one keeps its length
    assert np.isclose(np.linalg.norm(g.points[5] - g.points[6]), np.linalg.norm(c.points[5] - c.points[6]))
    d_in, d_out = g.points[6] - g.points[5], g.points[7] - g.points[6]
    assert abs(d_in[0] * d_out[1] - d_in[1] * d_out[0]) < 1e-12 and d_in @ d_out > 0
    a = c.moved(3, c.points[3] + [5.0, 5.0])  # an anchor carries both handles
    np.testing.assert_allclose(a.points[2:5] - c.points[2:5], 5.0)
    e = c.moved(0, [9.0, 9.0])  # an end anchor carries its one handle
    np.testing.assert_allclose(e.points[1] - c.points[1], [9.0, 9.0] - c.points[0])
    h = c.moved(1, [4.0, -4.0])  # a handle at an end is free
    np.testing.assert_array_equal(h.points[2:], c.points[2:])
    c0 = PiecewiseCubic(c.points, ("C0", "C0"))
    k = c0.moved(4, [0.0, 0.0])
    np.testing.assert_array_equal(np.delete(k.points, 4, 0), np.delete(c0.points, 4, 0))


def test_evaluation_parameterisation_and_growth():
    c = zigzag(3, ("C1", "C1"))
    assert c.n_segments == 3
    np.testing.assert_allclose(c.evaluate([0.0, 1.0, 2.0, 3.0]), c.points[::3])
    np.testing.assert_allclose(c.evaluate(1.25), evaluate(c.segments()[1], 0.25))
    assert c.sample(8).shape == (25, 2)
    g = c.appended([20.0, 0.0], "C1")
    assert g.n_segments == 4 and g.modes == ("C1", "C1", "C1")
    assert observed(g, 3) == "C1"
    assert g.without_last().n_segments == 3
    np.testing.assert_array_equal(g.without_last().points, c.points)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: PiecewiseCubic(np.zeros((5, 2))), "3k \\+ 1"),
        (lambda: PiecewiseCubic(np.zeros((7, 2)), ("C2",)), "not a continuity mode"),
        (lambda: PiecewiseCubic(np.zeros((7, 2)), ("C1", "C1")), "one mode per interior joint"),
        (lambda: zigzag().moved(10, [0, 0]), "index"),
        (lambda: zigzag().moved(2, [0, 0, 0]), "position"),
        (lambda: zigzag().moved(2, ["x", 0]), "position must be 2 finite numbers"),
        (lambda: zigzag().appended([0, np.inf]), "point must be 2 finite numbers"),
        (lambda: zigzag().with_mode(0, "C1"), "joint"),
        (lambda: PiecewiseCubic(np.zeros((4, 2))).without_last(), "only segment"),
    ],
)
def test_bad_edits_are_geometry_errors(make, message):
    with pytest.raises(GeometryError, match=message):
        make()


# --- B-splines: de Boor against scipy, and the uniform cubic's Bézier form -------------------------


@pytest.mark.parametrize("p", [1, 2, 3, 5])
def test_de_boor_matches_scipy(p):
    rng = np.random.default_rng(p)
    n = 9
    c = rng.normal(size=(n, 3))
    inner = np.sort(rng.uniform(0, 1, n - p - 1))
    clamped = np.concatenate([np.zeros(p + 1), inner, np.ones(p + 1)])
    for knots in (clamped, uniform_knots(n, p)):
        t = np.linspace(knots[p], knots[n], 200)
        np.testing.assert_allclose(de_boor(c, knots, p, t), BSpline(knots, c, p)(t), atol=1e-12)


def test_clamped_single_span_b_spline_is_the_bezier_curve():
    c = np.random.default_rng(2).normal(size=(6, 2))
    t = np.linspace(0, 1, 50)
    np.testing.assert_allclose(de_boor(c, [0] * 6 + [1] * 6, 5, t), evaluate(c, t), atol=1e-12)


def test_uniform_cubic_b_spline_as_piecewise_bezier():
    d = np.random.default_rng(4).normal(size=(8, 2))
    b = uniform_cubic_to_bezier(d)
    curve = PiecewiseCubic(b, ("C1",) * 4)
    np.testing.assert_allclose(curve.points, b, atol=1e-15)  # already C1: imposing the mode changes nothing
    t = np.linspace(0.0, 5.0, 301)
    np.testing.assert_allclose(curve.evaluate(t), de_boor(d, uniform_knots(8, 3), 3, t + 3.0), atol=1e-12)
    segs = curve.segments()
    for j in range(1, 5):  # and C2, which the Bézier pieces of a cubic B-spline always are
        assert curve.joint_continuity(j) == "C1"
        np.testing.assert_allclose(
            evaluate_derivative(segs[j - 1], 1.0, 2), evaluate_derivative(segs[j], 0.0, 2), atol=1e-12
        )


def test_de_boor_rejects_bad_input():
    c = np.zeros((5, 2))
    with pytest.raises(GeometryError, match="knots"):
        de_boor(c, [0, 1, 2], 3, 0.5)
    with pytest.raises(GeometryError, match="domain"):
        de_boor(c, uniform_knots(5, 3), 3, 0.5)
    with pytest.raises(GeometryError, match="at least 4"):
        uniform_cubic_to_bezier(np.zeros((3, 2)))
