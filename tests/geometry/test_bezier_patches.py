"""Tensor-product patches: derivatives vs finite differences, twists, robust normals; teapot; tessellation."""

from pathlib import Path

import numpy as np
import pytest

from geometry.bezier import (
    corner_twists,
    evaluate,
    grid_faces,
    patch_derivative,
    patch_frame,
    patch_normal,
    patch_point,
    read_bpt,
    stack_patches,
    tessellate,
)
from geometry.errors import GeometryError
from geometry.normals import face_normals

TEAPOT = Path(__file__).resolve().parents[2] / "assets" / "teapot.bpt"
RIM, BODY, LOWER_BODY, HANDLE, SPOUT, LID_KNOB, LID, BOTTOM = (
    range(0, 4),
    range(4, 8),
    range(8, 12),
    range(12, 16),
    range(16, 20),
    range(20, 24),
    range(24, 28),
    range(28, 32),
)


@pytest.fixture(scope="module")
def teapot():
    return stack_patches(read_bpt(TEAPOT))


def random_patch(m, n, d=3, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (m + 1, n + 1, d))


@pytest.mark.parametrize("m, n", [(1, 1), (3, 3), (2, 5), (4, 1), (6, 6)])
def test_derivatives_match_finite_differences(m, n):
    c = random_patch(m, n, seed=m * 10 + n)
    rng = np.random.default_rng(1)
    u, v = rng.uniform(0.05, 0.95, 40), rng.uniform(0.05, 0.95, 40)
    h = 1e-5
    f = patch_frame(c, u, v)
    fd_u = (patch_point(c, u + h, v) - patch_point(c, u - h, v)) / (2 * h)
    fd_v = (patch_point(c, u, v + h) - patch_point(c, u, v - h)) / (2 * h)
    fd_uv = (
        patch_point(c, u + h, v + h)
        - patch_point(c, u + h, v - h)
        - patch_point(c, u - h, v + h)
        + patch_point(c, u - h, v - h)
    ) / (4 * h * h)
    np.testing.assert_allclose(f.du, fd_u, atol=1e-8 * m * n)
    np.testing.assert_allclose(f.dv, fd_v, atol=1e-8 * m * n)
    np.testing.assert_allclose(f.twist, fd_uv, atol=1e-4 * m * n)
    np.testing.assert_allclose(patch_derivative(c, u, v, 1, 1), f.twist)
    cross = np.cross(f.du, f.dv)
    np.testing.assert_allclose(f.normal, cross / np.linalg.norm(cross, axis=1)[:, None], atol=1e-12)


def test_parameterisation_u_along_rows_v_across_rows():
    c = random_patch(2, 4, seed=3)
    t = np.linspace(0, 1, 17)
    # the boundary v = 0 is the first row as a curve in u, u = 0 the first column as a curve in v
    np.testing.assert_allclose(patch_point(c, t, 0.0), evaluate(c[0], t), atol=1e-14)
    np.testing.assert_allclose(patch_point(c, 1.0, t), evaluate(c[:, -1], t), atol=1e-14)
    np.testing.assert_allclose(patch_point(c, 0.0, 1.0), c[-1, 0], atol=1e-15)
    # a bilinear patch has the closed form (1-u)(1-v) P00 + u (1-v) P01 + (1-u) v P10 + u v P11
    b = random_patch(1, 1, seed=4)
    u, v = np.meshgrid(t, t)
    closed = ((1 - u) * (1 - v))[..., None] * b[0, 0] + (u * (1 - v))[..., None] * b[0, 1]
    closed += ((1 - u) * v)[..., None] * b[1, 0] + (u * v)[..., None] * b[1, 1]
    np.testing.assert_allclose(patch_point(b, u, v), closed, atol=1e-15)
    assert patch_point(c, u, v).shape == (17, 17, 3)


def test_corner_twists_closed_form():
    for m, n in ((3, 3), (2, 4)):
        c = random_patch(m, n, seed=5)
        tw = corner_twists(c)
        for a, v in enumerate((0.0, 1.0)):
            for b, u in enumerate((0.0, 1.0)):
                np.testing.assert_allclose(tw[a, b], patch_derivative(c, u, v, 1, 1), atol=1e-12)
        np.testing.assert_allclose(tw[0, 0], m * n * (c[1, 1] - c[1, 0] - c[0, 1] + c[0, 0]))


def test_flat_patch_normal_orientation():
    # a planar grid in the xy plane, u along +x, v along +y: ∂u × ∂v = +z
    x, y = np.meshgrid(np.linspace(0, 1, 4), np.linspace(0, 2, 4))
    c = np.stack([x, y, np.zeros_like(x)], -1)
    np.testing.assert_allclose(patch_normal(c, [0.1, 0.5, 1.0], [0.0, 0.3, 1.0]), [[0, 0, 1]] * 3, atol=1e-15)


def _collapsed(which: str):
    """A dome-like patch with one row or column collapsed to a pole, like the teapot's lid knob.

    The row next to the pole has the pole's height, so the tangent plane there is horizontal.
    """
    ang = np.linspace(0, np.pi / 2, 4)
    rad = np.array([0.0, 0.4, 0.8, 1.0])
    height = np.array([1.0, 1.0, 0.6, 0.0])
    c = np.stack(
        [rad[:, None] * np.cos(ang), rad[:, None] * np.sin(ang), np.broadcast_to(height[:, None], (4, 4))], -1
    )
    # P[0, :] at the pole: ∂u = 0 on v = 0; reversed rows: on v = 1; transposed: ∂v = 0 on u = 0
    return {"row0": c, "row3": c[::-1], "col0": np.swapaxes(c, 0, 1), "col3": np.swapaxes(c, 0, 1)[:, ::-1]}[
        which
    ]


@pytest.mark.parametrize("which", ["row0", "row3", "col0", "col3"])
def test_normal_at_a_collapsed_edge_is_the_limit_from_inside(which):
    c = _collapsed(which)
    t = np.linspace(0, 1, 11)
    f = patch_frame(c, *np.meshgrid(t, t))
    assert np.isfinite(f.normal).all()
    np.testing.assert_allclose(np.linalg.norm(f.normal, axis=-1), 1.0, atol=1e-14)
    # at the pole every direction's limit is the dome's axis, pointing the same way as nearby normals
    inside = patch_normal(c, 0.5, 0.5)
    pole = np.argwhere(np.linalg.norm(f.point - [0.0, 0.0, 1.0], axis=-1) < 1e-12)
    assert len(pole) == 11
    for i, j in pole:
        np.testing.assert_allclose(f.normal[i, j], np.sign(inside[2]) * np.array([0, 0, 1.0]), atol=1e-12)
        # and the degenerate normal is close to the normal a step inside
        d = (0.5 - t[j], 0.5 - t[i])
        near = patch_normal(c, t[j] + 1e-6 * d[0], t[i] + 1e-6 * d[1])
        np.testing.assert_allclose(f.normal[i, j], near, atol=1e-4)
    # the batched tessellation takes the same limit
    tess = tessellate([c], 10)
    np.testing.assert_allclose(tess.normals, f.normal.reshape(-1, 3), atol=1e-12)


def test_fully_degenerate_patches_still_give_unit_normals():
    point = np.zeros((4, 4, 3))
    line = np.zeros((4, 4, 3))
    line[..., 0] = np.linspace(0, 1, 4)[None, :]
    for c in (point, line):
        n = patch_normal(c, *np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 1, 5)))
        assert np.isfinite(n).all()
        np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)


def test_patch_input_errors():
    with pytest.raises(GeometryError, match="shape"):
        patch_point(np.zeros((1, 4, 3)), 0.5, 0.5)
    with pytest.raises(GeometryError, match="not finite"):
        patch_point(np.full((2, 2, 3), np.nan), 0.5, 0.5)
    with pytest.raises(GeometryError, match="3D"):
        patch_normal(np.zeros((2, 2, 2)), 0.5, 0.5)
    with pytest.raises(GeometryError, match="one degree"):
        stack_patches([np.zeros((4, 4, 3)), np.zeros((3, 4, 3))])
    with pytest.raises(GeometryError, match="level"):
        tessellate([random_patch(3, 3)], 0)


# --- the teapot --------------------------------------------------------------------------------


def test_teapot_counts_and_bounding_box(teapot):
    # assets/PROVENANCE.md: 32 bicubic patches, 290 distinct positions,
    # bbox x [-3, 3.525], y [-2, 2], z [0, 3.15]
    assert teapot.shape == (32, 4, 4, 3)
    assert len(np.unique(teapot.reshape(-1, 3), axis=0)) == 290
    np.testing.assert_array_equal(teapot.reshape(-1, 3).min(0), [-3.0, -2.0, 0.0])
    np.testing.assert_array_equal(teapot.reshape(-1, 3).max(0), [3.525, 2.0, 3.15])
    # the surface lies in the control net's box (convex hull property) and reaches it, except at
    # the spout's tip, whose outermost control point (x = 3.525) is not on the surface
    surface = tessellate(teapot, 32).positions
    lo, hi = surface.min(0), surface.max(0)
    assert (lo >= [-3.0, -2.0, -1e-12]).all() and (hi <= [3.525, 2.0, 3.15 + 1e-12]).all()
    np.testing.assert_allclose(lo, [-3.0, -2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(hi[1:], [2.0, 3.15], atol=1e-12)
    assert 3.4 < hi[0] < 3.5
    # the collapsed first rows of the lid knob and the bottom
    for k in list(LID_KNOB) + list(BOTTOM):
        assert np.ptp(teapot[k, 0], axis=0).max() == 0.0


@pytest.mark.parametrize("level", [1, 2, 3, 8, 16])
def test_teapot_normals_finite_unit_and_outward(teapot, level):
    t = tessellate(teapot, level)
    assert np.isfinite(t.normals).all()
    np.testing.assert_allclose(np.linalg.norm(t.normals, axis=1), 1.0, atol=1e-14)
    per = (level + 1) ** 2
    n = t.normals.reshape(32, per, 3)
    p = t.positions.reshape(32, per, 3)
    radial = np.einsum("pkd,pkd->pk", n[..., :2], p[..., :2])
    inner = (t.uv[:per, 1] > 0) & (t.uv[:per, 1] < 1)  # off the seams with neighbouring parts
    assert (radial[list(BODY) + list(LOWER_BODY)][:, inner] > 0).all()  # the body faces away from the z axis
    assert (n[list(LID), :, 2][:, inner] > 0).all()  # the lid faces up
    assert (n[list(BOTTOM), :, 2][:, t.uv[:per, 1] < 1] < 0).all()  # the bottom faces down, pole included
    # the poles: lid knob top straight up, bottom straight down
    pole = t.uv[:per, 1] == 0
    np.testing.assert_allclose(
        n[list(LID_KNOB)][:, pole], np.broadcast_to([0, 0, 1.0], (4, pole.sum(), 3)), atol=1e-12
    )
    np.testing.assert_allclose(
        n[list(BOTTOM)][:, pole], np.broadcast_to([0, 0, -1.0], (4, pole.sum(), 3)), atol=1e-12
    )
    # the handle's normals point away from its mid-plane y = 0, on both halves
    handle = np.einsum("pk,pk->pk", n[list(HANDLE), :, 1], p[list(HANDLE), :, 1])
    assert (handle[:, inner & (t.uv[:per, 0] > 0) & (t.uv[:per, 0] < 1)] > 0).all()


def test_teapot_triangles_wind_with_the_normals(teapot):
    t = tessellate(teapot, 8)
    fn = face_normals(t.positions, t.faces, normalize=False)
    keep = np.linalg.norm(fn, axis=1) > 1e-12  # the pole triangles have no area, up to rounding
    assert (~keep).sum() == 8 * 8  # one degenerate triangle per cell along each of the 8 poles
    vn = t.normals[t.faces[keep]].mean(axis=1)
    assert (np.einsum("ij,ij->i", fn[keep], vn) > 0).all()
    # closed enough to have a positive enclosed volume with these outward faces
    assert t.to_trimesh().signed_volume() > 0


def test_teapot_shared_edges_have_no_cracks(teapot):
    """Where two patches share an edge of control points, their tessellated boundaries coincide."""
    level = 8
    t = tessellate(teapot, level)
    grid = t.positions.reshape(32, level + 1, level + 1, 3)
    sides = (np.s_[0], np.s_[-1], np.s_[:, 0], np.s_[:, -1])
    edges = [(k, teapot[k][sel], grid[k][sel]) for k in range(32) for sel in sides]
    shared = 0
    for k, ctrl, pts in edges:
        for k2, ctrl2, pts2 in edges:
            if k2 <= k:
                continue
            for flip in (False, True):
                if np.array_equal(ctrl, ctrl2[::-1] if flip else ctrl2) and np.ptp(ctrl, axis=0).max() > 0:
                    shared += 1
                    np.testing.assert_allclose(pts, pts2[::-1] if flip else pts2, atol=1e-12)
    assert shared >= 40  # the rim, body, lid and bottom rings and seams, handle and spout halves


def test_batched_tessellation_equals_pointwise_evaluation(teapot):
    level = 5
    t = tessellate(teapot, level)
    assert t.positions.shape == (32 * 36, 3) and t.faces.shape == (32 * 50, 3)
    np.testing.assert_array_equal(t.faces[:50], grid_faces(level))
    uv, idx = t.uv, t.patch_index
    for k in (0, 13, 20, 31):
        sel = idx == k
        f = patch_frame(teapot[k], uv[sel, 0], uv[sel, 1])
        np.testing.assert_allclose(t.positions[sel], f.point, atol=1e-13)
        np.testing.assert_allclose(t.normals[sel], f.normal, atol=1e-12)
    # general degree too, not only bicubic
    c = np.stack([random_patch(2, 5, seed=s) for s in range(3)])
    t2 = tessellate(c, 4)
    f = patch_frame(c[1], t2.uv[t2.patch_index == 1, 0], t2.uv[t2.patch_index == 1, 1])
    np.testing.assert_allclose(t2.positions[t2.patch_index == 1], f.point, atol=1e-13)
