"""B-splines on the GPU (issue 16): the patch scene's bicubic B-spline patches and the curve
scene's B-spline curves are drawn through their Bézier forms by the same shaders as the Bézier
ones; what the shaders evaluate equals the B-spline evaluated on the CPU by de Boor."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from geometry.bezier.bspline import de_boor
from geometry.bezier.bspline_knots import domain, open_uniform_knots, uniform_knots
from geometry.bezier.bspline_patch import bspline_grid_to_bezier, bspline_patch_point
from test_bezier_gpu import gpu_curve_points, gpu_patch_points
from viewer.scenes.curve import PIECEWISE_POINTS, CurveParams, CurveScene
from viewer.scenes.patches import PatchParams, PatchScene


@pytest.mark.parametrize("level", [3, 12])
def test_the_gpu_tessellates_a_bspline_grid_as_de_boor_evaluates_it(offscreen, level):
    rng = np.random.default_rng(level)
    m, n = 6, 7
    y, x = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    control = np.stack([x, y, rng.uniform(-1, 1, (m, n))], axis=-1)  # rows are v, columns u
    bezier = bspline_grid_to_bezier(control)
    got = gpu_patch_points(offscreen.ctx, bezier, level)
    pid = got[:, 0].astype(int)
    a, b = pid // (n - 3), pid % (n - 3)  # patch a (n - 3) + b covers u in [3 + b, 4 + b], v in [3 + a, 4 + a]
    u, v = 3 + b + got[:, 1].astype(float), 3 + a + got[:, 2].astype(float)
    want = bspline_patch_point(control, uniform_knots(n, 3), uniform_knots(m, 3), 3, 3, u, v)
    assert np.abs(got[:, 3:] - want).max() < 1e-5
    assert set(pid) == set(range(len(bezier)))


def test_the_patch_scene_draws_the_bspline_patch(offscreen):
    p = dataclasses.replace(PatchParams(), kind="bspline")
    g = PatchScene().build(p)
    got = gpu_patch_points(offscreen.ctx, g.patches.control, 6)
    grid = np.linspace(-1.5, 1.5, 4)
    yy, xx = np.meshgrid(grid, grid, indexing="ij")
    control = np.stack([xx, yy, np.reshape(p.heights, (4, 4))], axis=-1)
    # the middle span of a 4 x 4 uniform bicubic B-spline: u, v in [3, 4]
    want = bspline_patch_point(control, uniform_knots(4, 3), uniform_knots(4, 3), 3, 3,
                               3 + got[:, 1].astype(float), 3 + got[:, 2].astype(float))
    assert np.abs(got[:, 3:] - want).max() < 1e-5
    labels = {line.label for line in g.lines}
    assert {"B-spline control net (4 x 4 points)", "its Bézier form's net"} <= labels


@pytest.mark.parametrize("degree, knots", [(3, "uniform"), (3, "open-uniform"), (5, "open-uniform"), (2, "uniform")])
def test_the_curve_scene_s_bspline_pieces_are_the_curve(offscreen, degree, knots):
    p = CurveParams(kind="bspline", points=PIECEWISE_POINTS, degree=degree, knots=knots)
    g = CurveScene().build(p)
    points = np.asarray(PIECEWISE_POINTS, float)
    kv = uniform_knots(len(points), degree) if knots == "uniform" else open_uniform_knots(len(points), degree)
    lo, hi = domain(kv, degree)
    spans = np.unique(kv[(kv >= lo) & (kv <= hi)])
    assert len(g.curves) == len(spans) - 1
    for k, curve in enumerate(g.curves):
        got = gpu_curve_points(offscreen.ctx, curve.control, 33)
        u = spans[k] + (spans[k + 1] - spans[k]) * got[:, 0].astype(float)
        want = de_boor(points, kv, degree, u)
        assert np.abs(got[:, 1:3] - want).max() < 1e-5


def test_insert_knot_keeps_the_curve_and_adds_a_point(offscreen):
    p = CurveParams(kind="bspline", points=PIECEWISE_POINTS, t=0.37)
    q = CurveScene.press(p, "insert knot at t")
    assert len(q.points) == len(p.points) + 1 and q.knots == "custom"
    t = np.linspace(0, 1, 101)
    kv = uniform_knots(len(p.points), 3)
    lo, hi = domain(kv, 3)
    before = de_boor(np.asarray(p.points), kv, 3, lo + (hi - lo) * t)
    after = de_boor(np.asarray(q.points), np.asarray(q.knot_values), 3, lo + (hi - lo) * t)
    assert np.abs(before - after).max() < 1e-8  # the settings keep 9 decimals
    assert len(CurveScene().build(q).curves) == len(CurveScene().build(p).curves) + 1  # one more piece


def test_a_nurbs_circle_is_a_circle():
    from viewer.settings import Settings

    g = CurveScene().build(Settings.preset("curve", "nurbs-circle").params)
    for curve in g.curves:  # each piece a rational quadratic arc of radius 1.5
        h = curve.control
        t = np.linspace(0, 1, 41)[:, None]
        num = ((1 - t) ** 2 * h[0] + 2 * t * (1 - t) * h[1] + t**2 * h[2])
        xy = num[:, :2] / num[:, 3:]
        assert np.abs(np.linalg.norm(xy, axis=1) - 1.5).max() < 1e-9


def test_twist_arrows_are_a_ninth_of_the_mixed_derivative_and_vanish_without_twist():
    from geometry.bezier import patch_derivative

    p = dataclasses.replace(PatchParams(), twist=True)
    g = PatchScene().build(p)
    arrows = next(line for line in g.lines if line.label.startswith("twist vectors") and line.mode == "lines")
    pairs = arrows.positions.reshape(-1, 2, 3)
    grid = np.linspace(-1.5, 1.5, 4)
    yy, xx = np.meshgrid(grid, grid, indexing="ij")
    control = np.stack([xx, yy, np.reshape(p.heights, (4, 4))], axis=-1)
    corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
    for (a, b), (u, v) in zip(pairs, corners):
        assert np.allclose(b - a, patch_derivative(control, u, v, 1, 1).reshape(3) / 9.0, atol=1e-9)
    # heights affine in x and y: a bilinear net has no twist, every arrow has length 0
    flat = dataclasses.replace(p, heights=tuple(float(0.3 * x - 0.2 * y) for x, y in zip(xx.ravel(), yy.ravel())))
    arrows = next(line for line in PatchScene().build(flat).lines if line.label.startswith("twist vectors"))
    pairs = arrows.positions.reshape(-1, 2, 3)
    assert np.abs(pairs[:, 1] - pairs[:, 0]).max() < 1e-12
