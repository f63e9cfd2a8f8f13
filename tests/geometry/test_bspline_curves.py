"""B-spline curves: de Boor against the Cox–de Boor basis and scipy, partition of unity, the construction,
knot vectors, errors."""

import numpy as np
import pytest
from scipy.interpolate import BSpline

from geometry.bezier import (
    basis_functions,
    check_knots,
    de_boor,
    de_boor_construction,
    de_casteljau,
    domain,
    open_uniform_knots,
    uniform_knots,
)
from geometry.errors import GeometryError

DEGREES = range(1, 8)
KINDS = ("uniform", "open-uniform", "random")


def random_knots(rng, n, p):
    """N + p + 1 non-decreasing knots with random multiplicities 1..p + 1 and a non-empty domain."""
    while True:
        mults = []
        while sum(mults) < n + p + 1:
            mults.append(int(rng.integers(1, p + 2)))
        mults[-1] -= sum(mults) - (n + p + 1)
        mults = [m for m in mults if m > 0]
        u = np.repeat(np.cumsum(rng.uniform(0.2, 1.0, len(mults))), mults)
        if u[p] < u[n]:
            return u


def knots_of(kind, rng, n, p):
    if kind == "uniform":
        return uniform_knots(n, p)
    if kind == "open-uniform":
        return open_uniform_knots(n, p)
    return random_knots(rng, n, p)


def samples(u, p, n, count=501):
    """A grid over the domain plus every knot in it (where the pieces meet, and repeated knots act)."""
    return np.concatenate([np.linspace(u[p], u[n], count), u[p : n + 1]])


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("p", DEGREES)
def test_de_boor_matches_cox_de_boor_basis_and_scipy(p, kind):
    rng = np.random.default_rng(10 * p + KINDS.index(kind))
    for n in (p + 1, p + 4, 17):
        u = knots_of(kind, rng, n, p)
        c = rng.uniform(-1, 1, size=(n, 3))
        x = samples(u, p, n)
        basis = basis_functions(u, p, x) @ c
        for method in ("triangle", "polynomial", "auto"):
            ours = de_boor(c, u, p, x, method=method)
            np.testing.assert_allclose(ours, basis, atol=1e-12, rtol=0)
            # scipy's BSpline takes the span to the right of u_N when the vector goes on past it
            # (giving 0 where a knot of multiplicity < p + 1 ends the domain); we and the basis
            # take the left limit, so scipy is compared on [u_p, u_N) and at u_N from the left
            inside = x < u[n]
            np.testing.assert_allclose(ours[inside], BSpline(u, c, p)(x[inside]), atol=1e-12, rtol=0)
            left = BSpline(u, c, p)(np.nextafter(u[n], -np.inf))
            np.testing.assert_allclose(de_boor(c, u, p, u[n], method=method), left, atol=1e-12, rtol=0)


def test_the_polynomial_path_is_exercised_and_agrees_on_a_long_curve():
    rng = np.random.default_rng(1)
    p, n = 7, 60
    u, c = random_knots(rng, n, p), rng.uniform(-1, 1, (n, 2))
    x = rng.uniform(u[p], u[n], 10_000)  # unsorted, as a pick or a random test may give
    a, b = de_boor(c, u, p, x, method="polynomial"), de_boor(c, u, p, x, method="triangle")
    np.testing.assert_allclose(a, b, atol=1e-12, rtol=0)
    assert a.flags.c_contiguous  # rows go to a vertex buffer as they are
    # a wrong span table would show: the same samples against the basis
    np.testing.assert_allclose(a, basis_functions(u, p, x) @ c, atol=1e-12, rtol=0)


def test_de_boor_keeps_the_shape_of_t():
    c = np.random.default_rng(2).normal(size=(6, 2))
    u = open_uniform_knots(6, 3)
    t = np.linspace(0, 3, 12).reshape(3, 4)
    assert de_boor(c, u, 3, t).shape == (3, 4, 2)
    assert de_boor(c, u, 3, 1.5).shape == (2,)
    np.testing.assert_allclose(de_boor(c, u, 3, t)[1, 2], de_boor(c, u, 3, t[1, 2]), atol=1e-15)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("p", DEGREES)
def test_basis_is_a_partition_of_unity_nonnegative_with_local_support(p, kind):
    rng = np.random.default_rng(p)
    n = 12
    u = knots_of(kind, rng, n, p)
    x = samples(u, p, n)
    b = basis_functions(u, p, x)
    assert b.shape == (len(x), n)
    np.testing.assert_allclose(b.sum(axis=1), 1.0, atol=1e-14, rtol=0)
    assert (b >= -1e-15).all()
    # N_i vanishes outside [u_i, u_(i+p+1)]
    i = np.arange(n)
    outside = (x[:, None] < u[i]) | (x[:, None] > u[i + p + 1])
    assert np.abs(b[outside]).max(initial=0.0) == 0.0


def test_basis_is_independent_of_de_boor_it_reproduces_a_hand_computed_quadratic():
    # uniform quadratic: on [2, 3] the three pieces are (1 - s)^2 / 2, (-2 s^2 + 2 s + 1) / 2, s^2 / 2
    s = np.linspace(0, 1, 11)
    b = basis_functions(uniform_knots(3, 2), 2, 2 + s)
    np.testing.assert_allclose(b, np.stack([(1 - s) ** 2, -2 * s**2 + 2 * s + 1, s**2], 1) / 2, atol=1e-15)


def test_open_uniform_curve_interpolates_its_end_points():
    rng = np.random.default_rng(3)
    for p in DEGREES:
        c = rng.normal(size=(p + 5, 3))
        u = open_uniform_knots(len(c), p)
        lo, hi = domain(u, p)
        assert (lo, hi) == (0.0, 5.0)
        np.testing.assert_allclose(de_boor(c, u, p, [lo, hi]), c[[0, -1]], atol=1e-14)


@pytest.mark.parametrize("p", DEGREES)
def test_construction_levels(p):
    rng = np.random.default_rng(p)
    n = p + 6
    u, c = random_knots(rng, n, p), rng.normal(size=(n, 2))
    t = 0.37 * u[p] + 0.63 * u[n]
    levels = de_boor_construction(c, u, p, t)
    assert [lv.shape for lv in levels] == [(p + 1 - r, 2) for r in range(p + 1)]
    k = np.flatnonzero((u[:-1] <= t) & (t < u[1:]))[0]
    np.testing.assert_array_equal(levels[0], c[k - p : k + 1])  # the points acting on t's span
    np.testing.assert_allclose(levels[-1][0], de_boor(c, u, p, t), atol=1e-14)
    # each point of level r lies on the segment between its two parents
    for r in range(1, p + 1):
        a, b, m = levels[r - 1][:-1], levels[r - 1][1:], levels[r]
        cross = (b - a)[:, 0] * (m - a)[:, 1] - (b - a)[:, 1] * (m - a)[:, 0]
        assert np.abs(cross).max() < 1e-12


def test_construction_on_bezier_knots_is_de_casteljau():
    c = np.random.default_rng(4).normal(size=(5, 3))
    t = np.array([0.0, 0.3, 1.0])
    ours = de_boor_construction(c, [0] * 5 + [1] * 5, 4, t)
    theirs = de_casteljau(c, t)
    assert len(ours) == len(theirs) == 5
    for a, b in zip(ours, theirs):
        np.testing.assert_allclose(a, b, atol=1e-15)


def test_knot_vectors():
    np.testing.assert_array_equal(open_uniform_knots(5, 2), [0, 0, 0, 1, 2, 3, 3, 3])
    np.testing.assert_array_equal(uniform_knots(4, 3), np.arange(8))
    assert domain(uniform_knots(4, 3), 3) == (3.0, 4.0)
    np.testing.assert_array_equal(check_knots([0, 0, 1, 1, 2, 2], 4, 1), [0, 0, 1, 1, 2, 2])


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: check_knots([0, 1, 3, 2, 4, 5, 6, 7], 4, 3), r"non-decreasing: knots\[3\] = 2 < knots\[2\] = 3"),
        (lambda: check_knots([0, 1, 2], 4, 3), r"N \+ p \+ 1 = 8 values"),
        (lambda: check_knots([0, 1, 1, 1, 1, 1, 2, 3], 4, 3),
         r"knots\[1\.\.5\] = 1 .*multiplicity 5.*at most p \+ 1 = 4"),
        (lambda: check_knots([0, 1, 2, np.nan, 4, 5, 6, 7], 4, 3), r"knots\[3\] = nan is not finite"),
        # inside a non-empty domain too (the cases above also empty it)
        (lambda: check_knots([0, 0, 0, 1, 2, 2, 2, 2, 3], 6, 2),
         r"knots\[4\.\.7\] = 2 .*multiplicity 4.*at most p \+ 1 = 3"),
        (lambda: de_boor(np.zeros((6, 2)), [0, 0, 0, 1, 2, 2, 2, 2, 3], 2, 0.5), r"multiplicity 4"),
        (lambda: check_knots([0, 0, 0, 0, 0, 1, 1, 1], 4, 3), r"multiplicity 5"),
        (lambda: check_knots([0, 0, 0, 1, 1, 1, 1, 1], 4, 3), r"multiplicity 5"),
        (lambda: de_boor(np.zeros((5, 2)), uniform_knots(5, 0), 0, 0.5), r"degree must be an integer in 1\.\.7, got 0"),
        (lambda: de_boor(np.zeros((9, 2)), uniform_knots(9, 8), 8, 8.5), r"degree must be an integer in 1\.\.7, got 8"),
        (lambda: de_boor(np.zeros((3, 2)), uniform_knots(3, 3), 3, 3), r"at least p \+ 1 = 4 control points, got 3"),
        (lambda: de_boor(np.zeros((5, 2)), uniform_knots(5, 3), 3, [3.5, 6.0]),
         r"t\[1\] = 6 is outside the domain \[knots\[3\], knots\[5\]\] = \[3, 5\]"),
        (lambda: de_boor(np.zeros((5, 2)), uniform_knots(5, 3), 3, 2.9), r"t = 2\.9 is outside the domain"),
        (lambda: de_boor(np.zeros((5, 2)), uniform_knots(5, 3), 3, np.nan), r"t must be finite"),
        (lambda: de_boor(np.zeros((5, 2)), uniform_knots(5, 3), 3, 4, method="fast"), r"method must be one of"),
        (lambda: basis_functions([0, 1, 2, 3, 3, 3, 3, 3], 3, 3.5), r"multiplicity 5"),
        (lambda: de_boor_construction(np.zeros((4, 2)), [0, 0, 0, 0, 0, 1, 1, 1], 3, 0.5), r"multiplicity 5"),
        (lambda: domain([0, 1, 2], 3), r"at least 2 \(p \+ 1\) = 8 values"),
        (lambda: open_uniform_knots(3, 3), r"n_control must be an integer >= 4"),
    ],
)
def test_bad_input_names_what_is_wrong(call, message):
    with pytest.raises(GeometryError, match=message):
        call()


def test_empty_domain_is_refused():
    # N = 4, p = 3: domain [u_3, u_4], empty when they are equal
    with pytest.raises(GeometryError, match=r"domain \[knots\[3\], knots\[4\]\] = \[1, 1\] is empty"):
        check_knots([0, 0, 0, 1, 1, 2, 2, 2], 4, 3)
