"""Face and vertex normals: closed forms, the trimesh peer, degenerate input, weighting schemes."""

import itertools

import numpy as np
import pytest
import trimesh

from geometry.errors import GeometryError
from geometry.normals import (
    corner_angles,
    face_areas,
    face_normals,
    sphere_normals,
    split_facets,
    vertex_normals,
)
from geometry.primitives import cube, icosphere, octahedron, tetrahedron, uv_sphere

UP = [0.0, 0.0, 1.0]


def bumpy_mesh():
    """An irregular closed mesh: icosphere(2) with seeded radial and tangential noise."""
    m = icosphere(2)
    rng = np.random.default_rng(1234)
    p = m.positions * (1.0 + 0.25 * rng.uniform(-1, 1, (m.n_vertices, 1)))
    p += 0.03 * rng.standard_normal(p.shape)
    return p, m.faces


def meshes():
    m = icosphere(3)
    return {"icosphere-3": (m.positions, m.faces), "bumpy": bumpy_mesh()}


def peer(p, f):
    # process=False keeps our vertex order (no merging, no removal)
    return trimesh.Trimesh(vertices=p, faces=f, process=False)


@pytest.mark.parametrize("name", ["icosphere-3", "bumpy"])
def test_face_quantities_match_trimesh(name):
    p, f = meshes()[name]
    t = peer(p, f)
    np.testing.assert_allclose(face_normals(p, f), t.face_normals, atol=1e-12)
    np.testing.assert_allclose(face_areas(p, f), t.area_faces, rtol=1e-12)
    np.testing.assert_allclose(corner_angles(p, f), t.face_angles, atol=1e-12)
    np.testing.assert_allclose(corner_angles(p, f).sum(axis=1), np.pi)


@pytest.mark.parametrize("name", ["icosphere-3", "bumpy"])
def test_vertex_normals_match_trimesh(name):
    p, f = meshes()[name]
    t = peer(p, f)
    # trimesh's Trimesh.vertex_normals is angle-weighted (Thürmer & Wüthrich 1998,
    # trimesh.geometry.weighted_vertex_normals, fed face_angles)
    np.testing.assert_allclose(vertex_normals(p, f, "angle"), t.vertex_normals, atol=1e-12)
    # trimesh's mean_vertex_normals sums whatever per-face vectors it is given:
    # unit normals give the uniform scheme, normals scaled by area the area-weighted one
    n_v = len(p)
    uniform = trimesh.geometry.mean_vertex_normals(n_v, f, t.face_normals)
    area = trimesh.geometry.mean_vertex_normals(n_v, f, t.face_normals * t.area_faces[:, None])
    np.testing.assert_allclose(vertex_normals(p, f, "uniform"), uniform, atol=1e-12)
    np.testing.assert_allclose(vertex_normals(p, f, "area"), area, atol=1e-12)
    # the schemes really differ on the irregular mesh, so the three checks are distinct
    if name == "bumpy":
        assert np.abs(area - uniform).max() > 1e-2
        assert np.abs(area - t.vertex_normals).max() > 1e-2


def test_face_normals_unnormalized_are_cross_products():
    p, f = bumpy_mesh()
    c = face_normals(p, f, normalize=False)
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), 2 * face_areas(p, f))
    np.testing.assert_allclose(c, np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]))


def test_vertex_normals_of_uv_sphere_approach_exact_normals():
    # M=64, N=128: angle weighting is within 1e-3 everywhere (measured 3.8e-4).
    # Area and uniform weighting are only first order next to the poles here,
    # where a vertex's triangles above and below differ in size (measured max
    # 8.1e-3 area, 4.9e-3 uniform, both on the first ring); away from the poles
    # (|z| < 0.9) area weighting is within 1e-3 too (measured 9.1e-4).
    m, n = 64, 128
    s = uv_sphere(m, n)
    t = s.to_trimesh()
    err = {
        w: np.linalg.norm(vertex_normals(t.positions, t.faces, w) - s.normals, axis=1)
        for w in ("uniform", "area", "angle")
    }
    assert err["angle"].max() < 1e-3
    assert err["area"][np.abs(s.positions[:, 2]) < 0.9].max() < 1e-3
    assert err["area"].max() < 1e-2
    assert err["uniform"].max() < 1e-2
    # the poles' fans are symmetric, so every scheme is exact there
    assert max(e[-2:].max() for e in err.values()) < 1e-12


def test_area_weighting_error_near_pole_is_first_order():
    # doubling the resolution halves the worst (first-ring) error of area weighting
    worst = []
    for m, n in [(32, 64), (64, 128)]:
        s = uv_sphere(m, n)
        t = s.to_trimesh()
        worst.append(
            np.linalg.norm(vertex_normals(t.positions, t.faces, "area") - s.normals, axis=1).max()
        )
    assert worst[1] / worst[0] == pytest.approx(0.5, abs=0.05)


def test_sphere_normals():
    s = uv_sphere(6, 9, radius=2.0)
    np.testing.assert_allclose(sphere_normals(s.positions), s.normals, atol=1e-15)
    c = np.array([1.0, -2.0, 0.5])
    np.testing.assert_allclose(sphere_normals(s.positions + c, center=c), s.normals, atol=1e-15)
    assert sphere_normals([c], center=c).tolist() == [UP]


def with_degenerate_faces():
    """The octahedron plus a repeated-index face, an exact and an inexact collinear face."""
    m = octahedron()
    a = np.array([0.1, 0.2, 0.3])
    extra = np.array([(0.5, 0.5, 0.0), a, 3 * a, 7 * a])  # 6: midpoint of vertices 0 and 1
    p = np.concatenate([m.positions, extra])
    f = np.concatenate([m.faces, [(0, 0, 2), (0, 6, 1), (7, 8, 9)]])
    return m, p, f


def test_zero_area_faces_give_zero_normals_and_change_nothing():
    m, p, f = with_degenerate_faces()
    fn = face_normals(p, f)
    assert np.isfinite(fn).all()
    assert (fn[-3:] == 0).all()
    assert (face_areas(p, f)[-3:] < 1e-15).all()
    assert (corner_angles(p, f)[-3:] == 0).all()
    for w in ("uniform", "area", "angle"):
        vn = vertex_normals(p, f, w)
        assert np.isfinite(vn).all()
        np.testing.assert_allclose(np.linalg.norm(vn, axis=1), 1.0)
        # neighbours of the degenerate faces keep their normals
        np.testing.assert_array_equal(vn[:6], vertex_normals(m.positions, m.faces, w))
        # vertices used only by degenerate faces have no normal: fall back to +z
        assert vn[6:].tolist() == [UP] * 4


def test_isolated_and_cancelling_vertices_get_up():
    p = np.array(
        [(0, 0, 0), (1, 0, 0), (0, 1, 0), (5, 5, 5), (2, 0, 0), (3, 0, 0), (2, 1, 0)], dtype=float
    )
    # vertex 3 isolated; vertices 4..6 carry one triangle twice, once per winding
    f = np.array([(0, 1, 2), (4, 5, 6), (4, 6, 5)])
    for w in ("uniform", "area", "angle"):
        vn = vertex_normals(p, f, w)
        np.testing.assert_allclose(vn[:3], [UP] * 3)
        assert vn[3:].tolist() == [UP] * 4
    assert vertex_normals(p, np.zeros((0, 3), dtype=int)).tolist() == [UP] * 7


def cube_with_diagonals(flip):
    """Unit cube from 6 CCW quads; each quad split on diagonal (q0,q2) or, where flip, (q1,q3)."""
    p = np.array(list(itertools.product((-0.5, 0.5), repeat=3)))  # index 4x + 2y + z
    quads = np.array(
        [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    )
    tris = []
    for q, fl in zip(quads, flip, strict=True):
        a, b, c, d = np.roll(q, -1) if fl else q
        tris += [(a, b, c), (a, c, d)]
    return p, np.array(tris)


def test_angle_weighting_is_independent_of_triangulation():
    # The classic motivation for Thürmer & Wüthrich 1998: at a cube corner the three
    # squares meet at right angles, so the normal should be the diagonal however the
    # squares are cut into triangles. Angle weights see pi/2 per square either way;
    # uniform and area weights count how many of a square's triangles touch the corner.
    def diag(p):
        return np.sign(p) / np.sqrt(3)

    m = cube()
    np.testing.assert_allclose(
        vertex_normals(m.positions, m.faces, "angle"), diag(m.positions), atol=1e-15
    )
    for w in ("uniform", "area"):
        assert np.abs(vertex_normals(m.positions, m.faces, w) - diag(m.positions)).max() > 0.05, w

    symmetric = {"uniform": [], "area": []}
    for flip in itertools.product((0, 1), repeat=6):  # all 64 ways to cut the 6 squares
        p, f = cube_with_diagonals(flip)
        np.testing.assert_allclose(vertex_normals(p, f, "angle"), diag(p), atol=1e-15)
        for w in symmetric:
            if np.abs(vertex_normals(p, f, w) - diag(p)).max() < 1e-12:
                symmetric[w].append(flip)
    # only the two cuttings whose diagonals form a regular tetrahedron treat all corners alike
    tetrahedral = [(0, 1, 0, 1, 0, 1), (1, 0, 1, 0, 1, 0)]
    assert symmetric == {"uniform": tetrahedral, "area": tetrahedral}


def test_cube_with_diagonals_is_a_closed_unit_cube():
    for flip in ([0] * 6, [1] * 6, [0, 1, 1, 0, 1, 0]):
        p, f = cube_with_diagonals(flip)
        t = peer(p, f)
        assert t.is_winding_consistent and t.is_watertight
        assert t.volume == pytest.approx(1.0)


def test_angle_weighting_invariant_to_splitting_a_face():
    # splitting a face of the tetrahedron in two at an edge midpoint leaves the
    # angle-weighted normals of the original vertices alone; uniform weighting moves
    m = tetrahedron()
    a, b, c = m.faces[0]
    mid = (m.positions[a] + m.positions[b]) / 2
    p = np.concatenate([m.positions, [mid]])
    f = np.concatenate([m.faces[1:], [(a, 4, c), (4, b, c)]])
    np.testing.assert_allclose(
        vertex_normals(p, f, "angle")[:4], vertex_normals(m.positions, m.faces, "angle"), atol=1e-14
    )
    assert (
        np.abs(
            vertex_normals(p, f, "uniform")[:4] - vertex_normals(m.positions, m.faces, "uniform")
        ).max()
        > 1e-2
    )


def test_split_facets():
    p, f = bumpy_mesh()
    sp, sf, sn = split_facets(p, f)
    n_f = len(f)
    assert sp.shape == (3 * n_f, 3) and sn.shape == (3 * n_f, 3)
    assert sf.dtype == np.int64 and sf.tolist() == np.arange(3 * n_f).reshape(n_f, 3).tolist()
    # same triangles, corner for corner
    np.testing.assert_array_equal(sp[sf], p[f])
    fn = face_normals(p, f)
    np.testing.assert_array_equal(sn.reshape(n_f, 3, 3), np.repeat(fn[:, None], 3, axis=1))
    np.testing.assert_allclose(face_normals(sp, sf), fn)


def test_bad_weighting_names_the_valid_values():
    m = cube()
    with pytest.raises(GeometryError) as info:
        vertex_normals(m.positions, m.faces, weighting="bogus")
    msg = str(info.value)
    assert "weighting" in msg and "bogus" in msg
    for w in ("uniform", "area", "angle"):
        assert repr(w) in msg


def test_normals_validate_their_input():
    with pytest.raises(GeometryError, match=r"faces\[0\].*vertex 9"):
        face_normals(np.zeros((3, 3)), [(0, 1, 9)])
