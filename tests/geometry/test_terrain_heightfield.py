"""Heightfield -> grid mesh, strips, normals and vertex buffers: peers, closed forms, consistency."""

import numpy as np
import pytest

from geometry import terrain as T
from geometry.errors import GeometryError
from geometry.mesh import StripFanMesh, TriMesh
from geometry.normals import face_normals, split_facets, vertex_normals


def bumpy(rows=33, cols=41, seed=1):
    z = 0.3 * T.fbm(5, seed=seed, shape=(rows, cols))
    return z


def canonical(faces):
    """Triangles as rotation-normalised tuples (orientation kept), for set comparison."""
    f = np.asarray(faces)
    k = np.argmin(f, axis=1)
    rolled = np.stack([np.roll(row, -i) for row, i in zip(f, k)])
    return set(map(tuple, rolled.tolist()))


def test_grid_faces_layout_orientation_and_topology():
    z = bumpy()
    mesh = T.heightfield_mesh(z, 0.1, origin=(-1.0, 2.0))
    assert isinstance(mesh, TriMesh)
    assert mesh.n_vertices == 33 * 41 and mesh.n_faces == 2 * 32 * 40
    assert mesh.euler_characteristic() == 1  # a disc
    assert np.all(face_normals(mesh.positions, mesh.faces)[:, 2] > 0)  # CCW seen from above
    np.testing.assert_array_equal(mesh.positions[41 * 3 + 5], [-1.0 + 0.5, 2.0 + 0.3, z[3, 5]])
    # every interior edge is shared by exactly two triangles, in opposite directions
    e = mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    assert len({tuple(x) for x in e.tolist()}) == len(e)
    f = T.grid_faces(33, 41)
    assert not f.flags.writeable and f is T.grid_faces(33, 41)


def test_strips_expand_to_the_same_oriented_triangles():
    z = bumpy()
    strips = T.heightfield_strips(z, 0.1)
    assert isinstance(strips, StripFanMesh)
    assert len(strips.strips) == 32 and all(len(s) == 2 * 41 for s in strips.strips)
    mesh = T.heightfield_mesh(z, 0.1)
    assert canonical(strips.to_trimesh().faces) == canonical(mesh.faces)
    assert strips.strip_index_count == 32 * 82 < strips.list_index_count == 3 * mesh.n_faces
    np.testing.assert_array_equal(strips.normals, T.central_difference_normals(z, 0.1))


def test_facet_normals_match_cross_products():
    z = bumpy()
    mesh = T.heightfield_mesh(z, 0.07)
    np.testing.assert_allclose(T.facet_normals(z, 0.07), face_normals(mesh.positions, mesh.faces), atol=1e-14)


def test_central_differences_match_numpy_gradient():
    # np.gradient: central differences inside, first-order one-sided at the border
    z = bumpy()
    gy, gx = np.gradient(z, 0.05)
    want = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1).reshape(-1, 3)
    want /= np.linalg.norm(want, axis=1, keepdims=True)
    np.testing.assert_allclose(T.central_difference_normals(z, 0.05), want, atol=1e-14)


def test_plane_normals_are_exact_for_both_kinds():
    a, b = 0.7, -1.3
    j, i = np.mgrid[0:9, 0:12] * 0.25
    z = a * i + b * j + 0.2
    exact = np.array([-a, -b, 1.0]) / np.linalg.norm([-a, -b, 1.0])
    np.testing.assert_allclose(T.central_difference_normals(z, 0.25), np.broadcast_to(exact, (108, 3)), atol=1e-14)
    np.testing.assert_allclose(T.facet_normals(z, 0.25), np.broadcast_to(exact, (2 * 8 * 11, 3)), atol=1e-14)


def test_central_differences_converge_at_second_order():
    def err(n):
        t = np.linspace(0, 1, n)
        x, y = t[None, :], t[:, None]
        z = 0.2 * np.sin(3 * x) * np.cos(2 * y)
        g = np.stack(np.broadcast_arrays(-0.6 * np.cos(3 * x) * np.cos(2 * y), 0.4 * np.sin(3 * x) * np.sin(2 * y), 1.0), -1)
        g /= np.linalg.norm(g, axis=-1, keepdims=True)
        got = T.central_difference_normals(z, t[1]).reshape(n, n, 3)
        return np.abs(got - g)[1:-1, 1:-1].max(), got, g

    e1, e2 = err(33)[0], err(65)[0]
    assert 3.5 < e1 / e2 < 4.5
    # and they beat area-weighted face averages on this smooth surface (the vertex_normals peer)
    e, got, g = err(33)
    t = np.linspace(0, 1, 33)
    z = 0.2 * np.sin(3 * t[None, :]) * np.cos(2 * t[:, None])
    mesh = T.heightfield_mesh(z, t[1])
    area = vertex_normals(mesh.positions, mesh.faces, "area").reshape(33, 33, 3)
    assert e < np.abs(area - g)[1:-1, 1:-1].max()


def test_apron_makes_tile_normals_agree_across_borders():
    n = 6
    a = T.fbm(n, seed=2, tile=(0, 0), apron=1)
    b = T.fbm(n, seed=2, tile=(1, 0), apron=1)
    s = 2.0**-n
    na = T.central_difference_normals(0.4 * a, s, apron=1).reshape(65, 65, 3)
    nb = T.central_difference_normals(0.4 * b, s, apron=1).reshape(65, 65, 3)
    assert np.array_equal(na[:, -1], nb[:, 0])
    # without the apron the border uses one-sided differences and the tiles disagree
    pa = T.central_difference_normals(0.4 * a[1:-1, 1:-1], s).reshape(65, 65, 3)
    assert not np.allclose(pa[:, -1], nb[:, 0])
    assert np.array_equal(pa[1:-1, 1:-1], na[1:-1, 1:-1])  # same arithmetic inside


def test_vertex_buffer_interleaves_positions_and_normals_in_float32():
    z = bumpy()
    vb = T.vertex_buffer(z, 0.1, origin=(-2.0, 0.5))
    assert vb.dtype == np.float32 and vb.shape == (33 * 41, 6) and vb.flags.c_contiguous
    mesh = T.heightfield_mesh(z, 0.1, origin=(-2.0, 0.5))
    np.testing.assert_allclose(vb[:, :3], mesh.positions, rtol=0, atol=1e-6)
    np.testing.assert_allclose(vb[:, 3:], T.central_difference_normals(z, 0.1), rtol=0, atol=1e-6)
    again = T.vertex_buffer(z * 0.5, 0.1, origin=(-2.0, 0.5), out=vb)
    assert again is vb
    np.testing.assert_allclose(vb[:, 2], (z * 0.5).ravel(), atol=1e-7)
    with pytest.raises(GeometryError, match="out must be float32"):
        T.vertex_buffer(z, 0.1, out=np.empty((10, 6), np.float32))


def test_facet_vertex_buffer_matches_split_facets():
    z = bumpy(9, 7)
    mesh = T.heightfield_mesh(z, 0.2)
    p, f, n = split_facets(mesh.positions, mesh.faces)
    fb = T.facet_vertex_buffer(z, 0.2)
    assert fb.dtype == np.float32 and fb.shape == (len(p), 6)
    np.testing.assert_allclose(fb[:, :3], p, atol=1e-6)
    np.testing.assert_allclose(fb[:, 3:], n, atol=1e-6)


def test_profile_surfaces():
    prof = T.midpoint_profile(6, seed=1)
    ex = T.extrude_profile(prof, 5)
    assert ex.shape == (5, 65) and np.array_equal(ex[3], prof)
    rev = T.revolve_profile(prof, 41)
    assert rev.shape == (41, 41)
    np.testing.assert_allclose(rev, rev.T, atol=1e-15)
    np.testing.assert_allclose(rev, rev[::-1], atol=1e-15)
    assert rev[20, 20] == prof[0]  # the axis carries the profile's start
    assert T.heightfield_mesh(rev, 0.05).n_faces == 2 * 40 * 40


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda: T.heightfield_mesh(np.zeros(5), 1.0), "heights must be a 2-D array"),
        (lambda: T.heightfield_mesh(np.zeros((4, 4)), 0.0), "spacing must be a positive"),
        (lambda: T.central_difference_normals(np.full((3, 3), np.nan)), r"heights\[0, 0\] = nan is not finite"),
        (lambda: T.central_difference_normals(np.zeros((3, 3)), apron=1), "at least 4 rows"),
        (lambda: T.grid_faces(1, 5), "at least 2 x 2"),
        (lambda: T.extrude_profile([1.0], 3), "profile must be"),
        (lambda: T.heightfield_mesh([["a", "b"], ["c", "d"]], 1.0), "heights must be a 2-D array of numbers"),
        (lambda: T.heightfield_mesh(np.zeros((4, 4)), True), "spacing must be a positive"),
        (lambda: T.extrude_profile([0.0, 1.0], 1), "rows must be an integer >= 2, got 1"),
        (lambda: T.revolve_profile([0.0, np.nan], 5), r"profile\[1\] = nan is not finite"),
        (lambda: T.revolve_profile([0.0, 1.0], 4.0), "samples must be an integer >= 2"),
    ],
)
def test_heightfield_errors(call, message):
    with pytest.raises(GeometryError, match=message):
        call()


@pytest.mark.parametrize("step", [1, 2, 4, 8])
def test_vertex_normals_every_kth_vertex_are_the_vertex_buffers_bitwise(step):
    z = 0.3 * T.fbm(5, seed=3, shape=(33, 33))
    full = T.vertex_buffer(z, 2 / 32)[:, 3:].reshape(33, 33, 3)
    assert np.array_equal(T.vertex_normals_every(z, 2 / 32, step), full[::step, ::step])
