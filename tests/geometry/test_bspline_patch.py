"""Tensor-product B-spline patches: against curve-wise de Boor, as Bézier patches, derivatives, and the
Catmull–Clark limit of a regular quad grid."""

import numpy as np
import pytest

from geometry.bezier import (
    bspline_grid_to_bezier,
    bspline_patch_derivative,
    bspline_patch_normal,
    bspline_patch_point,
    bspline_patch_to_bezier,
    de_boor,
    open_uniform_knots,
    patch_derivative,
    patch_point,
    uniform_knots,
)
from geometry.errors import GeometryError
from geometry.polymesh import PolyMesh
from geometry.subdivision import subdivide

from test_bspline_curves import random_knots  # the knot vectors with random multiplicities

RNG = np.random.default_rng(2024)
S, T = RNG.uniform(0, 1, 300), RNG.uniform(0, 1, 300)


@pytest.mark.parametrize("pu, pv", [(3, 3), (1, 2), (2, 5), (7, 4)])
def test_patch_is_de_boor_along_rows_then_down_the_column(pu, pv):
    rng = np.random.default_rng(pu * 10 + pv)
    m, n = pv + 4, pu + 3
    c = rng.uniform(-1, 1, (m, n, 3))
    ku, kv = random_knots(rng, n, pu), open_uniform_knots(m, pv)
    u = ku[pu] + S * (ku[n] - ku[pu])
    v = kv[pv] + T * (kv[m] - kv[pv])
    ours = bspline_patch_point(c, ku, kv, pu, pv, u, v)
    rows = np.stack([de_boor(c[i], ku, pu, u) for i in range(m)], axis=1)  # (T, m, 3): each row at u
    ref = np.stack([de_boor(rows[k], kv, pv, v[k]) for k in range(len(u))])
    np.testing.assert_allclose(ours, ref, atol=1e-12, rtol=0)


@pytest.mark.parametrize("pu, pv", [(3, 3), (2, 4)])
def test_patch_derivatives_match_central_differences(pu, pv):
    rng = np.random.default_rng(5)
    m, n = pv + 3, pu + 3
    c = rng.uniform(-1, 1, (m, n, 3))
    ku, kv = uniform_knots(n, pu), uniform_knots(m, pv)
    u, v = pu + 0.01 + 0.98 * S * (n - pu), pv + 0.01 + 0.98 * T * (m - pv)
    f = lambda a, b: bspline_patch_point(c, ku, kv, pu, pv, a, b)  # noqa: E731
    h = 1e-5
    d = lambda du, dv: bspline_patch_derivative(c, ku, kv, pu, pv, u, v, du, dv)  # noqa: E731
    np.testing.assert_allclose(d(1, 0), (f(u + h, v) - f(u - h, v)) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(d(0, 1), (f(u, v + h) - f(u, v - h)) / (2 * h), atol=1e-7)
    twist = (f(u + h, v + h) - f(u + h, v - h) - f(u - h, v + h) + f(u - h, v - h)) / (4 * h * h)
    np.testing.assert_allclose(d(1, 1), twist, atol=1e-4)
    assert np.abs(d(pu + 1, 0)).max() == 0.0  # past the degree the derivative vanishes
    nrm = bspline_patch_normal(c, ku, kv, pu, pv, u, v)
    np.testing.assert_allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-14)
    cross = np.cross(d(1, 0), d(0, 1))
    np.testing.assert_allclose(nrm, cross / np.linalg.norm(cross, axis=1, keepdims=True), atol=1e-12)


def test_bicubic_patch_as_bezier_is_evaluated_by_the_bezier_patch_code():
    c = RNG.uniform(-1, 1, (4, 4, 3))
    b = bspline_patch_to_bezier(c)
    k = uniform_knots(4, 3)
    np.testing.assert_allclose(patch_point(b, S, T), bspline_patch_point(c, k, k, 3, 3, 3 + S, 3 + T),
                               atol=1e-12, rtol=0)
    for du, dv in ((1, 0), (0, 1), (1, 1)):  # the same surface, not just the same points
        np.testing.assert_allclose(patch_derivative(b, S, T, du, dv),
                                   bspline_patch_derivative(c, k, k, 3, 3, 3 + S, 3 + T, du, dv), atol=1e-12)
    # the conversion is not the identity: the B-spline net is not the Bézier net
    assert np.abs(b - c).max() > 1e-2


def test_bicubic_grid_as_bezier_patches_covers_every_span():
    m, n = 7, 6
    c = RNG.uniform(-1, 1, (m, n, 3))
    patches = bspline_grid_to_bezier(c)
    assert patches.shape == ((m - 3) * (n - 3), 4, 4, 3)
    ku, kv = uniform_knots(n, 3), uniform_knots(m, 3)
    for a in range(m - 3):
        for b in range(n - 3):
            p = patches[a * (n - 3) + b]
            np.testing.assert_allclose(p, bspline_patch_to_bezier(c[a : a + 4, b : b + 4]), atol=1e-15, rtol=0)
            np.testing.assert_allclose(patch_point(p, S, T),
                                       bspline_patch_point(c, ku, kv, 3, 3, 3 + b + S, 3 + a + T), atol=1e-12)
    # neighbours share their boundary curve
    np.testing.assert_allclose(patches[0][:, 3], patches[1][:, 0], atol=1e-14)
    np.testing.assert_allclose(patches[0][3, :], patches[n - 3][0, :], atol=1e-14)


def quad_grid(n, heights):
    """(n + 1)² vertices (j, i, heights[i, j]) in row-major order, quads CCW seen from +z."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    p = np.stack([j, i, heights], -1).reshape(-1, 3).astype(float)
    a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    at = lambda r, col: r * (n + 1) + col  # noqa: E731
    quads = np.stack([at(a, b), at(a, b + 1), at(a + 1, b + 1), at(a + 1, b)], -1).reshape(-1, 4)
    return PolyMesh.from_faces(p, quads), p.reshape(n + 1, n + 1, 3)


def test_catmull_clark_limit_of_a_regular_grid_is_the_bicubic_b_spline():
    """Catmull & Clark 1978: on a regular quad grid the scheme refines the uniform bicubic B-spline,
    so an original interior vertex, kept at its index by every level, tends to S at its knot:
    vertex (i, j) is the B-spline at (u, v) = (j + 2, i + 2) on `uniform_knots`. The error of a
    regular vertex falls by the subdominant eigenvalue 1/4 of the subdivision matrix per level."""
    n = 6
    mesh, net = quad_grid(n, np.random.default_rng(0).uniform(-1, 1, (n + 1, n + 1)))
    k = uniform_knots(n + 1, 3)
    i, j = np.meshgrid(np.arange(1, n), np.arange(1, n), indexing="ij")  # every interior vertex
    exact = bspline_patch_point(net, k, k, 3, 3, j + 2.0, i + 2.0).reshape(-1, 3)
    ids = (i * (n + 1) + j).ravel()
    errors = [np.abs(subdivide(mesh, "catmull-clark", level).positions[ids] - exact).max() for level in range(1, 6)]
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert ((ratios > 3.5) & (ratios < 4.5)).all(), ratios
    assert errors[-1] < 1e-3, errors
    # and the B-spline it converges to is not just any smooth surface: the control net's own points
    # (what a wrong parameter or a wrong basis would approach) are far off
    assert np.abs(net[1:n, 1:n].reshape(-1, 3) - exact).max() > 1e-1


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: bspline_patch_point(np.zeros((4, 4, 3)), uniform_knots(5, 3), uniform_knots(4, 3), 3, 3, 3.5, 3.5),
         r"knots_u must have N \+ p \+ 1 = 8 values"),
        (lambda: bspline_patch_point(np.zeros((4, 4, 3)), uniform_knots(4, 3), [0, 1, 2, 3, 2, 5, 6, 7], 3, 3,
                                     3.5, 3.5),
         r"knots_v must be non-decreasing: knots_v\[4\]"),
        (lambda: bspline_patch_point(np.zeros((4, 4, 3)), uniform_knots(4, 3), uniform_knots(4, 3), 3, 3, 4.5, 3.5),
         r"u = 4\.5 is outside the domain \[knots_u\[3\], knots_u\[4\]\]"),
        (lambda: bspline_patch_point(np.zeros((4, 4, 3)), uniform_knots(4, 3), uniform_knots(4, 3), 3, 3, 3.5, [3, 9]),
         r"v\[1\] = 9 is outside"),
        (lambda: bspline_patch_point(np.zeros((4, 4, 3)), uniform_knots(4, 4), uniform_knots(4, 3), 4, 3, 3.5, 3.5),
         r"at least 4 x 5 control points"),
        (lambda: bspline_patch_point(np.zeros((4, 4, 3)), uniform_knots(4, 3), uniform_knots(4, 3), 0, 3, 3.5, 3.5),
         r"degree_u must be an integer in 1\.\.7"),
        (lambda: bspline_patch_to_bezier(np.zeros((4, 5, 3))), r"4 x 4 control points, got 4 x 5"),
        (lambda: bspline_grid_to_bezier(np.zeros((3, 5, 3))), r"at least 4 x 4 control points, got 3 x 5"),
        (lambda: bspline_patch_normal(np.zeros((4, 4, 2)), uniform_knots(4, 3), uniform_knots(4, 3), 3, 3, 3.5, 3.5),
         r"a normal needs a 3D patch"),
    ],
)
def test_bad_patch_input_names_what_is_wrong(call, message):
    with pytest.raises(GeometryError, match=message):
        call()


def test_normal_on_a_collapsed_row_is_the_limit_from_inside():
    # a clamped bicubic whose first row collapses to a point (a cone's apex): ∂u = 0 there
    k = open_uniform_knots(4, 3)
    ang = np.linspace(0, np.pi / 2, 4)
    ring = np.stack([np.cos(ang), np.sin(ang), np.zeros(4)], 1)
    c = np.stack([np.zeros((4, 3)) + [0, 0, 1], 0.33 * ring + [0, 0, 0.67], 0.67 * ring + [0, 0, 0.33], ring])
    nrm = bspline_patch_normal(c, k, k, 3, 3, np.array([0.2, 0.5, 0.8]), 0.0)
    assert np.isfinite(nrm).all()
    inside = bspline_patch_normal(c, k, k, 3, 3, np.array([0.2, 0.5, 0.8]), 1e-3)
    assert (np.einsum("ij,ij->i", nrm, inside) > 0.99).all()
