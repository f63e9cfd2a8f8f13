"""Twist vectors from control points (the bicubic patch slides): m·n(b11 − b01 − b10 + b00) and
its three symmetric forms against the evaluated patch's mixed derivative (the Bernstein
derivative and a central finite difference of points), the parallelogram P11 and b11's
deviation from it, and locality: b11 changes its own corner's twist only."""

from pathlib import Path

import numpy as np
import pytest

from geometry.bezier import (
    CORNER_SIGNS,
    CORNER_UV,
    corner_cells,
    corner_twists,
    patch_derivative,
    patch_point,
    read_bpt,
    stack_patches,
    twist_deviations,
    twist_parallelograms,
    twists,
)
from geometry.errors import GeometryError

TEAPOT = stack_patches(read_bpt(Path(__file__).resolve().parents[2] / "assets" / "teapot.bpt"))
RNG = np.random.default_rng(16)
PATCHES = {
    "bicubic": RNG.normal(size=(4, 4, 3)),
    "biquadratic-cubic": RNG.normal(size=(3, 4, 3)),
    "quintic-by-two": RNG.normal(size=(6, 3, 3)),
    "teapot-body": TEAPOT[5],
    "teapot-lid": TEAPOT[26],
}


def mixed_difference(control, u, v, h=1e-4):
    """∂²S/∂u∂v by the central difference of patch_point, stepping inside [0, 1]² at the corners."""
    u0 = min(max(u, h), 1 - h)  # a one-sided corner is O(h) off; a centred one a step inside is O(h)
    v0 = min(max(v, h), 1 - h)
    p = lambda a, b: patch_point(control, a, b)  # noqa: E731
    return (p(u0 + h, v0 + h) - p(u0 + h, v0 - h) - p(u0 - h, v0 + h) + p(u0 - h, v0 - h)) / (4 * h * h), (u0, v0)


@pytest.mark.parametrize("name", PATCHES)
def test_twist_from_control_points_is_the_mixed_derivative(name):
    c = PATCHES[name]
    t = twists(c)
    assert t.shape == (4, 3)
    for k, (u, v) in enumerate(CORNER_UV):
        exact = patch_derivative(c, u, v, 1, 1)
        assert np.abs(t[k] - exact).max() <= 1e-6 * max(1.0, np.abs(exact).max())
        # a finite difference of evaluated points, a step h inside, corrected to the corner by the
        # third derivatives' first-order term (so the check is within 1e-6, not O(h))
        fd, (u0, v0) = mixed_difference(c, u, v)
        to_corner = (u - u0) * patch_derivative(c, u0, v0, 2, 1) + (v - v0) * patch_derivative(c, u0, v0, 1, 2)
        assert np.abs(fd + to_corner - exact).max() <= 1e-6 * max(1.0, np.abs(exact).max())
    assert np.allclose(t, corner_twists(c).reshape(4, 3), rtol=0, atol=1e-12)


def test_the_four_forms_written_out():
    c = PATCHES["bicubic"]
    m = n = 3
    forms = [
        9 * (c[1, 1] - c[0, 1] - c[1, 0] + c[0, 0]),
        9 * (c[1, n] - c[1, n - 1] - c[0, n] + c[0, n - 1]),
        9 * (c[m, 1] - c[m, 0] - c[m - 1, 1] + c[m - 1, 0]),
        9 * (c[m, n] - c[m, n - 1] - c[m - 1, n] + c[m - 1, n - 1]),
    ]
    assert np.allclose(corner_twists(c).reshape(4, 3), forms, rtol=0, atol=1e-12)
    assert np.allclose(twists(c), forms, rtol=0, atol=1e-12)
    c = PATCHES["quintic-by-two"]  # m = 5 rows-1, n = 2 columns-1: the factor is m·n = 10
    assert np.allclose(twists(c)[0], 10 * (c[1, 1] - c[0, 1] - c[1, 0] + c[0, 0]), rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", PATCHES)
def test_the_parallelogram_and_the_deviation_of_b11(name):
    c = PATCHES[name]
    m, n = c.shape[0] - 1, c.shape[1] - 1
    par = twist_parallelograms(c)
    cells = corner_cells(c)
    assert par.shape == (4, 4, 3)
    # P11 = b00 + (b10 − b00) + (b01 − b00); the other three corners are the net's
    assert np.allclose(par[:, 2], cells[:, 0] + (cells[:, 1] - cells[:, 0]) + (cells[:, 3] - cells[:, 0]))
    assert np.array_equal(par[:, [0, 1, 3]], cells[:, [0, 1, 3]])
    assert np.allclose(par[:, 0] + par[:, 2], par[:, 1] + par[:, 3])  # a parallelogram: diagonals bisect
    assert np.array_equal(cells[0], c[[0, 0, 1, 1], [0, 1, 1, 0]])
    assert np.array_equal(cells[3], c[[m, m, m - 1, m - 1], [n, n - 1, n - 1, n]])
    dev = twist_deviations(c)
    assert np.allclose(dev, cells[:, 2] - par[:, 2], rtol=0, atol=1e-12)
    assert np.allclose(dev, CORNER_SIGNS[:, None] * twists(c) / (m * n), rtol=0, atol=1e-12)


def test_a_twist_free_patch_has_b11_on_the_parallelogram():
    # a bilinear surface raised to degree 3: translational corners, then twist it at one corner
    j, i = np.meshgrid(np.arange(4) / 3, np.arange(4) / 3)
    c = np.stack([j, i, 0.5 * j + 0.25 * i], -1)
    assert np.abs(twists(c)).max() < 1e-12 and np.abs(twist_deviations(c)).max() < 1e-12
    c[2, 2] += (0, 0, 0.1)  # b11 of the (m, n) corner: its inner point
    assert np.allclose(twists(c)[3], (0, 0, 0.9)) and np.abs(twists(c)[:3]).max() < 1e-12
    assert np.allclose(patch_derivative(c, 1.0, 1.0, 1, 1), (0, 0, 0.9))


@pytest.mark.parametrize("corner", range(4))
def test_editing_b11_changes_only_its_corner(corner):
    c = PATCHES["bicubic"].copy()
    before = twists(c)
    m, n = c.shape[0] - 1, c.shape[1] - 1
    i, j = [(1, 1), (1, n - 1), (m - 1, 1), (m - 1, n - 1)][corner]
    c[i, j] += (0.3, -0.2, 0.5)
    after = twists(c)
    changed = np.flatnonzero(np.abs(after - before).max(axis=1) > 1e-12)
    assert changed.tolist() == [corner]
    # by m·n times the move, the sign of the corner's parameter directions
    assert np.allclose(after[corner] - before[corner], CORNER_SIGNS[corner] * 9 * np.array([0.3, -0.2, 0.5]))
    # and the evaluated patch agrees
    u, v = CORNER_UV[corner]
    assert np.allclose(after[corner], patch_derivative(c, u, v, 1, 1), rtol=0, atol=1e-9)


def test_batches_and_errors():
    t = twists(TEAPOT)
    assert t.shape == (len(TEAPOT), 4, 3)
    assert np.allclose(t, corner_twists_batch(TEAPOT), rtol=0, atol=1e-12)
    assert twist_parallelograms(TEAPOT).shape == (len(TEAPOT), 4, 4, 3)
    with pytest.raises(GeometryError, match=r"control must have shape"):
        twists(np.zeros((1, 4, 3)))
    with pytest.raises(GeometryError):
        twists(np.full((4, 4, 3), np.nan))


def corner_twists_batch(patches):
    return np.stack([corner_twists(p).reshape(4, 3) for p in patches])
