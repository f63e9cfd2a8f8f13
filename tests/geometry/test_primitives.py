"""Primitives: topology (Euler), orientation, closed forms, UV-sphere index buffers."""

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.normals import face_areas, face_normals
from geometry.primitives import (
    cube,
    grid,
    icosahedron,
    icosphere,
    octahedron,
    tetrahedron,
    uv_sphere,
)

UV_SIZES = [(1, 3), (1, 8), (2, 3), (3, 4), (5, 7), (16, 32)]

CLOSED = {
    "tetrahedron": tetrahedron,
    "cube": cube,
    "cube-2.5": lambda: cube(2.5),
    "octahedron": octahedron,
    "icosahedron": icosahedron,
    **{f"icosphere-{lv}": (lambda lv=lv: icosphere(lv)) for lv in range(4)},
    **{f"uv-{m}x{n}": (lambda m=m, n=n: uv_sphere(m, n).to_trimesh()) for m, n in UV_SIZES},
}


def directed_edge_counts(faces):
    """Map each directed edge (a, b) to how often it occurs in the faces."""
    d = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    keys, counts = np.unique(d, axis=0, return_counts=True)
    return {tuple(k): c for k, c in zip(keys.tolist(), counts.tolist(), strict=True)}


def canonical(faces):
    """Rotate each triangle to start at its smallest index (winding kept), as a set."""
    f = np.asarray(faces)
    shift = np.argmin(f, axis=1)
    rows = np.arange(len(f))[:, None]
    return {tuple(r) for r in f[rows, (shift[:, None] + np.arange(3)) % 3].tolist()}


@pytest.mark.parametrize("name", CLOSED)
def test_closed_primitive_is_an_oriented_sphere(name):
    m = CLOSED[name]()
    assert m.euler_characteristic() == 2
    assert m.signed_volume() > 0
    counts = directed_edge_counts(m.faces)
    # every directed edge once and its reverse once: closed, manifold, consistently oriented
    assert set(counts.values()) == {1}
    assert all((b, a) in counts for a, b in counts)
    assert (face_areas(m.positions, m.faces) > 0).all()
    # convex and containing its centroid: every face normal points away from it
    c = m.positions.mean(axis=0)
    centres = m.positions[m.faces].mean(axis=1) - c
    assert (np.einsum("ij,ij->i", face_normals(m.positions, m.faces), centres) > 0).all()


def test_tetrahedron_positions_exact():
    m = tetrahedron()
    expected = [
        (-0.363322, -0.387725, 0.859330),
        (-0.550290, -0.387725, -0.682297),
        (-0.038214, 0.990508, -0.126177),
        (0.951827, -0.215059, -0.050857),
    ]
    assert m.positions.tolist() == [list(p) for p in expected]
    assert m.n_faces == 4


@pytest.mark.parametrize("size", [1.0, 2.5, 0.1])
def test_cube(size):
    m = cube(size)
    assert (m.n_vertices, m.n_faces) == (8, 12)
    assert m.signed_volume() == pytest.approx(size**3)
    lo, hi = m.bounds()
    np.testing.assert_allclose(lo, -size / 2)
    np.testing.assert_allclose(hi, size / 2)
    assert len(m.edges()) == 18  # 12 cube edges + 6 face diagonals


@pytest.mark.parametrize("radius", [1.0, 3.0])
def test_octahedron(radius):
    m = octahedron(radius)
    assert (m.n_vertices, m.n_faces, len(m.edges())) == (6, 8, 12)
    assert m.signed_volume() == pytest.approx(4 / 3 * radius**3)


@pytest.mark.parametrize("radius", [1.0, 0.5])
def test_icosahedron_regular_on_sphere(radius):
    m = icosahedron(radius)
    assert (m.n_vertices, m.n_faces) == (12, 20)
    e = m.edges()
    assert len(e) == 30
    length = np.linalg.norm(m.positions[e[:, 0]] - m.positions[e[:, 1]], axis=1)
    np.testing.assert_allclose(length, length[0], rtol=1e-12)
    # circumradius of a regular icosahedron with edge a is a·sin(2π/5)
    np.testing.assert_allclose(length[0] * np.sin(2 * np.pi / 5), radius, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), radius, rtol=1e-12)


@pytest.mark.parametrize("level", range(5))
def test_icosphere_counts_and_sphere(level):
    m = icosphere(level, radius=2.0)
    assert m.n_faces == 20 * 4**level
    assert m.n_vertices == 10 * 4**level + 2  # midpoints shared: no duplicated vertices
    np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), 2.0, rtol=1e-12)


def test_icosphere_volume_converges_from_below():
    v = [icosphere(lv).signed_volume() for lv in range(5)]
    assert all(a < b for a, b in zip(v[:-1], v[1:], strict=True))
    err = 4 / 3 * np.pi - np.array(v)
    assert (err > 0).all()
    # inscribed polyhedra with edge h ~ 2^-level: volume error O(h^2), a factor ~4 per level
    ratio = err[1:] / err[:-1]
    np.testing.assert_allclose(ratio[1:], 0.25, atol=0.02)


def test_icosphere_level_6_for_benchmark():
    m = icosphere(6)
    assert m.n_faces == 81920
    assert m.n_vertices == 40962


@pytest.mark.parametrize("level", [-1, 9, 1.5, True, "2"])
def test_icosphere_bad_level(level):
    with pytest.raises(GeometryError, match=r"level.*0\.\.8"):
        icosphere(level)


@pytest.mark.parametrize("nx, ny", [(1, 1), (3, 2), (10, 10)])
def test_grid_is_open_and_faces_up(nx, ny):
    m = grid(nx, ny, size=4.0)
    assert (m.n_vertices, m.n_faces) == ((nx + 1) * (ny + 1), 2 * nx * ny)
    assert m.euler_characteristic() == 1
    np.testing.assert_allclose(
        face_normals(m.positions, m.faces), np.tile([0, 0, 1.0], (m.n_faces, 1))
    )
    lo, hi = m.bounds()
    np.testing.assert_allclose(lo, (-2, -2, 0))
    np.testing.assert_allclose(hi, (2, 2, 0))
    counts = directed_edge_counts(m.faces)
    assert set(counts.values()) == {1}
    boundary = [e for e in counts if e[::-1] not in counts]
    assert len(boundary) == 2 * (nx + ny)
    np.testing.assert_allclose(face_areas(m.positions, m.faces).sum(), 16.0)


@pytest.mark.parametrize("m, n", UV_SIZES + [(64, 128)])
def test_uv_sphere_counts(m, n):
    s = uv_sphere(m, n)
    assert len(s.positions) == m * n + 2
    assert len(s.strips) == m - 1 and len(s.fans) == 2
    assert s.strip_index_count == (m - 1) * 2 * (n + 1)
    assert s.fan_index_count == 2 * (n + 2)
    assert s.list_index_count == 6 * m * n
    assert s.to_trimesh().n_faces == 2 * m * n


@pytest.mark.parametrize("m, n, radius", [(1, 3, 1.0), (4, 6, 2.0), (7, 5, 0.5)])
def test_uv_sphere_positions_follow_the_formula(m, n, radius):
    s = uv_sphere(m, n, radius)
    for i in range(1, m + 1):
        r_i = radius * np.sin(i * np.pi / (m + 1))
        z_i = -radius * np.cos(i * np.pi / (m + 1))
        for j in range(n):
            p = (r_i * np.cos(2 * np.pi * j / n), r_i * np.sin(2 * np.pi * j / n), z_i)
            np.testing.assert_allclose(s.positions[(i - 1) * n + j], p, atol=1e-15)
    np.testing.assert_allclose(s.positions[m * n :], [(0, 0, -radius), (0, 0, radius)])
    np.testing.assert_allclose(s.normals, s.positions / radius)
    np.testing.assert_allclose(np.linalg.norm(s.normals, axis=1), 1.0)


def independent_uv_triangles(m, n):
    """The UV sphere as a plain triangle list, built quad by quad (no strips)."""
    south, north = m * n, m * n + 1
    tris = []
    for i in range(m - 1):
        for j in range(n):
            lo, lo1 = i * n + j, i * n + (j + 1) % n
            up, up1 = lo + n, lo1 + n
            # same diagonal as the strip (lo, up1); CCW seen from outside
            tris += [(lo, lo1, up1), (lo, up1, up)]
    for j in range(n):
        tris.append((south, (j + 1) % n, j))
        top = (m - 1) * n
        tris.append((north, top + j, top + (j + 1) % n))
    return tris


@pytest.mark.parametrize("m, n", UV_SIZES)
def test_uv_sphere_strips_and_fans_equal_triangle_list(m, n):
    got = uv_sphere(m, n).to_trimesh().faces
    expected = independent_uv_triangles(m, n)
    assert len(got) == len(expected)
    assert canonical(got) == canonical(expected)


def test_uv_sphere_fans_start_at_poles_and_wrap():
    s = uv_sphere(3, 5)
    south, north = s.fans
    assert south[0] == 15 and north[0] == 16
    assert south[1] == south[-1] and north[1] == north[-1]
    for st in s.strips:
        assert st[-2:].tolist() == st[:2].tolist()


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"latitudes": 0, "longitudes": 8}, r"latitudes.*1\.\.4096"),
        ({"latitudes": 5000, "longitudes": 8}, r"latitudes.*1\.\.4096"),
        ({"latitudes": 2.0, "longitudes": 8}, r"latitudes.*integer"),
        ({"latitudes": 4, "longitudes": 2}, r"longitudes.*3\.\.4096"),
        ({"latitudes": 4, "longitudes": 8, "radius": 0.0}, r"radius.*positive"),
        ({"latitudes": 4, "longitudes": 8, "radius": float("nan")}, r"radius.*positive"),
    ],
)
def test_uv_sphere_bad_parameters(kwargs, pattern):
    with pytest.raises(GeometryError, match=pattern):
        uv_sphere(**kwargs)


@pytest.mark.parametrize(
    "call, pattern",
    [
        (lambda: cube(-1.0), r"size.*positive"),
        (lambda: grid(0, 3), r"nx.*1\.\.4096"),
        (lambda: grid(3, 3, size=0), r"size.*positive"),
        (lambda: octahedron(radius=-2), r"radius.*positive"),
    ],
)
def test_other_bad_parameters(call, pattern):
    with pytest.raises(GeometryError, match=pattern):
        call()
