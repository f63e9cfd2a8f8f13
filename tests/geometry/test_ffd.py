"""Free-form deformation (Sederberg & Parry 1986): the rest lattice is the identity, affine
invariance and linear precision of the Bernstein basis, Jacobian normals against finite
differences, the presets, and clear errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.deformation import (FFD_PRESETS, Lattice, bar, control_points, ffd, ffd_jacobian, ffd_normals,
                                  ffd_preset, local_coordinates)
from geometry.errors import GeometryError
from geometry.normals import vertex_normals
from geometry.obj import read_obj

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SHAPES = [(1, 1, 1), (4, 4, 4), (2, 3, 5)]


def spot():
    return read_obj(ASSETS / "spot/spot_triangulated.obj").to_trimesh()


def random_affine(rng):
    a = rng.normal(size=(3, 3)) + 2 * np.eye(3)
    return a, rng.normal(size=3)


def oblique_lattice(shape):
    # a sheared, non-axis-aligned box: local coordinates must not assume a diagonal frame
    return Lattice([0.3, -1.0, 0.5], [[2.0, 0.3, 0.0], [0.2, 1.5, -0.4], [0.1, 0.2, 1.2]], shape)


@pytest.mark.parametrize("shape", SHAPES)
def test_rest_lattice_is_the_identity(shape):
    m = spot()
    lat = Lattice.around(m.positions, shape)
    out = ffd(lat, control_points(lat), m.positions)
    assert np.abs(out - m.positions).max() <= 1e-12
    # and on an oblique lattice, for points inside it
    ob = oblique_lattice(shape)
    pts = ob.origin + np.random.default_rng(0).random((500, 3)) @ ob.axes
    assert np.abs(ffd(ob, control_points(ob), pts) - pts).max() <= 1e-12


def test_local_coordinates_span_the_unit_cube():
    m = spot()
    lat = Lattice.around(m.positions, (4, 4, 4), margin=0.05)
    stu = local_coordinates(lat, m.positions)
    assert stu.min() > 0 and stu.max() < 1
    ob = oblique_lattice((2, 2, 2))
    corners = ob.origin + np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]) @ ob.axes
    assert np.allclose(local_coordinates(ob, corners), [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]])


@pytest.mark.parametrize("shape", SHAPES)
def test_affine_map_of_the_control_points_moves_the_points_by_the_same_map(shape):
    rng = np.random.default_rng(1)
    m = spot()
    lat = Lattice.around(m.positions, shape)
    # start from a displaced lattice: invariance must hold for any control net, not only the rest one
    c = control_points(lat) + 0.05 * rng.normal(size=control_points(lat).shape)
    a, t = random_affine(rng)
    before = ffd(lat, c, m.positions)
    after = ffd(lat, c @ a.T + t, m.positions)
    assert np.abs(after - (before @ a.T + t)).max() <= 1e-11 * np.abs(after).max()


def test_linear_precision_control_points_on_a_linear_map_give_that_map():
    # control points placed by any affine function of (s, t, u) reproduce it exactly at every point
    rng = np.random.default_rng(2)
    lat = Lattice.around(spot().positions, (3, 4, 5))
    a, t = random_affine(rng)
    c = control_points(lat) @ a.T + t
    pts = lat.origin + rng.random((1000, 3)) @ lat.axes
    assert np.abs(ffd(lat, c, pts) - (pts @ a.T + t)).max() <= 1e-11 * np.abs(pts @ a.T + t).max()
    # a non-linear net does not: the check above can fail
    bent = ffd_preset("bend", lat)
    assert np.abs(ffd(lat, bent, pts) - pts).max() > 1e-2


def test_ffd_equals_the_triple_sum_written_out():
    # eq. 2 with binomials, summed term by term, on a few points: the separable product is the same
    from math import comb
    rng = np.random.default_rng(3)
    lat = oblique_lattice((2, 3, 1))
    c = control_points(lat) + 0.2 * rng.normal(size=(3, 4, 2, 3))
    pts = lat.origin + rng.random((7, 3)) @ lat.axes
    s, t, u = local_coordinates(lat, pts).T
    ref = np.zeros((7, 3))
    for i in range(3):
        for j in range(4):
            for k in range(2):
                w = (comb(2, i) * s**i * (1 - s)**(2 - i) * comb(3, j) * t**j * (1 - t)**(3 - j)
                     * comb(1, k) * u**k * (1 - u)**(1 - k))
                ref += w[:, None] * c[i, j, k]
    assert np.abs(ffd(lat, c, pts) - ref).max() <= 1e-13


@pytest.mark.parametrize("shape", SHAPES)
def test_compiled_kernel_equals_the_numpy_form_across_chunks_and_outside_the_lattice(shape):
    from geometry.deformation.ffd import ffd_numpy
    from geometry.deformation.ffd_kernel import CHUNK
    rng = np.random.default_rng(5)
    lat = oblique_lattice(shape)
    c = control_points(lat) + 0.3 * rng.normal(size=control_points(lat).shape)
    # a count that is no multiple of the chunk, and points up to half a lattice outside
    pts = lat.origin + (rng.random((3 * CHUNK + 17, 3)) * 2.0 - 0.5) @ lat.axes
    ours, ref = ffd(lat, c, pts), ffd_numpy(lat, c, pts)
    assert np.abs(ours - ref).max() <= 1e-13 * np.abs(ref).max()
    assert np.abs(ours - pts).max() > 0.1  # the lattice really moved them


@pytest.mark.parametrize("preset", ["bend", "twist", "taper"])
def test_jacobian_and_normals_equal_finite_differences(preset):
    m = bar(20, 3, 3)
    lat = Lattice.around(m.positions, (4, 3, 3))
    c = ffd_preset(preset, lat)
    p = m.positions
    jac = ffd_jacobian(lat, c, p)
    h = 1e-6
    fd = np.stack([(ffd(lat, c, p + h * e) - ffd(lat, c, p - h * e)) / (2 * h) for e in np.eye(3)], axis=-1)
    assert np.abs(jac - fd).max() <= 1e-7 * np.abs(jac).max()
    # the normal of the deformed surface: cross product of two deformed tangents, by differences
    n = vertex_normals(m.positions, m.faces)
    t1 = np.cross(n, [0.3, 0.5, 0.7])
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(n, t1)
    d1 = (ffd(lat, c, p + h * t1) - ffd(lat, c, p - h * t1)) / (2 * h)
    d2 = (ffd(lat, c, p + h * t2) - ffd(lat, c, p - h * t2)) / (2 * h)
    ref = np.cross(d1, d2)
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    got = ffd_normals(lat, c, p, n)
    assert np.abs(got - ref).max() <= 1e-6
    # the deformation really turns the normals (else the check would be trivial)
    assert np.abs(got - n).max() > 0.1


def test_normals_of_a_mirroring_lattice_follow_the_flipped_faces():
    m = bar(4, 2, 2)
    lat = Lattice.around(m.positions, (1, 1, 1))
    c = control_points(lat) * [-1.0, 1.0, 1.0]
    n = vertex_normals(m.positions, m.faces)
    got = ffd_normals(lat, c, m.positions, n)
    # a mirror reverses the winding, so the moved faces' normals are −(mirrored normals)
    assert np.allclose(got, -(n * [-1.0, 1.0, 1.0]))


def test_presets_are_data_and_move_the_mesh():
    m = spot()
    lat = Lattice.around(m.positions, (4, 4, 4))
    assert set(FFD_PRESETS) == {"none", "bend", "twist", "taper"}
    assert np.array_equal(ffd_preset("none", lat), control_points(lat))
    moved = {name: ffd(lat, ffd_preset(name, lat), m.positions) for name in ("bend", "twist", "taper")}
    for name, p in moved.items():
        assert np.abs(p - m.positions).max() > 0.05, name
    assert np.abs(moved["twist"] - moved["bend"]).max() > 0.05
    # amount 0 of any preset is the rest lattice
    for name in FFD_PRESETS:
        assert np.allclose(ffd_preset(name, lat, amount=0.0), control_points(lat), atol=1e-12)


def test_bad_input_is_a_geometry_error():
    lat = Lattice.around(np.random.default_rng(0).random((10, 3)), (2, 2, 2))
    with pytest.raises(GeometryError, match="control must have shape"):
        ffd(lat, np.zeros((4, 4, 4, 3)), np.zeros((2, 3)))
    with pytest.raises(GeometryError, match="lattice shape"):
        Lattice.around(np.zeros((3, 3)), (2, 2))
    with pytest.raises(GeometryError, match="lattice shape\\[1\\]"):
        Lattice.around(np.zeros((3, 3)), (2, 0, 2))
    with pytest.raises(GeometryError, match="axes must span"):
        Lattice(np.zeros(3), np.diag([1.0, 1.0, 0.0]), (1, 1, 1))
    with pytest.raises(GeometryError, match="preset must be one of"):
        ffd_preset("wobble", lat)
    with pytest.raises(GeometryError, match="points must have shape"):
        ffd(lat, control_points(lat), np.zeros((5, 2)))
    with pytest.raises(GeometryError, match="normals must have one row per point"):
        ffd_normals(lat, control_points(lat), np.zeros((5, 3)), np.zeros((4, 3)))
    with pytest.raises(GeometryError, match="not finite"):
        ffd(lat, control_points(lat) * np.nan, np.zeros((5, 3)))


@pytest.mark.parametrize("degree", [1, 2, 4, 7])
def test_basis_rows_equal_the_bernstein_owner(degree):
    from geometry.bezier.curves import bernstein
    from geometry.bezier.curves import bernstein_rows
    t = np.concatenate([np.linspace(0, 1, 101), [1e-9, 1 - 1e-9]])
    assert np.abs(bernstein_rows(degree, t) - bernstein(degree, t).T).max() <= 1e-14


def test_jacobian_of_an_oblique_lattice_equals_finite_differences():
    # a sheared frame: ∂(s, t, u)/∂X is not diagonal, so its transpose matters
    rng = np.random.default_rng(5)
    lat = oblique_lattice((3, 2, 4))
    c = control_points(lat) + 0.1 * rng.normal(size=(4, 3, 5, 3))
    p = lat.origin + rng.random((200, 3)) @ lat.axes
    h = 1e-6
    fd = np.stack([(ffd(lat, c, p + h * e) - ffd(lat, c, p - h * e)) / (2 * h) for e in np.eye(3)], axis=-1)
    jac = ffd_jacobian(lat, c, p)
    assert np.abs(jac - fd).max() <= 1e-7 * np.abs(jac).max()
    n = rng.normal(size=(200, 3))
    ref = np.einsum("nji,nj->ni", np.linalg.inv(jac), n)  # J^{-T} n
    ref *= np.sign(np.linalg.det(jac))[:, None] / np.linalg.norm(ref, axis=1, keepdims=True)
    assert np.abs(ffd_normals(lat, c, p, n) - ref).max() <= 1e-10
