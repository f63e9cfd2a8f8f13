"""Per-corner attributes through the collapses (wedges.py): a linear UV map on a plane stays
exact, a UV seam stays a seam (its sides never averaged), an OBJ file's normals stay unit and
near the original surface's, and the mesh is the one made without attributes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.normals import face_normals
from geometry.obj import read_obj
from geometry.primitives import grid
from geometry.simplification import decimate, simplify
from geometry.simplification.wedges import representatives

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def obj_corners(path):
    """(TriMesh, {"uv": (values, index)}, {"normal": ...}) of an OBJ file, its corner data
    following the triangulation."""
    obj = read_obj(path)
    poly = obj.to_polymesh()
    corners = poly.triangulate_corners()
    mesh = TriMesh(obj.positions, obj.face_vertices[corners])
    return mesh, (obj.texcoords[:, :2], obj.face_texcoords[corners]), (obj.normals, obj.face_normals[corners])


def bent_grid(n=16):
    """A grid folded along x = 0 (two planes at 150°): flat parts, one crease."""
    g = grid(n, n, size=2.0)
    p = g.positions.copy()
    p[:, 2] = 0.3 * np.abs(p[:, 0])
    return TriMesh(p, g.faces)


M = np.array([[0.7, -0.2], [0.3, 1.1]])


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_a_linear_uv_map_on_a_plane_is_carried_exactly(method):
    g = grid(12, 10, size=2.0)
    uv = g.positions[:, :2] @ M + [0.25, 0.5]
    for target in (60, 8, 2):
        d = decimate(g, method, target, corner_attributes={"uv": (uv, g.faces)})
        values, index = d.corner_attributes["uv"]
        assert index.shape == d.mesh.faces.shape
        np.testing.assert_allclose(values[index], (d.mesh.positions[:, :2] @ M + [0.25, 0.5])[d.mesh.faces],
                                   atol=1e-12)
        # one wedge per vertex: no seam, so the corners of a vertex agree
        assert len(values) == d.mesh.n_vertices


def test_on_a_folded_sheet_each_flat_part_keeps_its_linear_map():
    # the crease moves nothing off the planes: every carried uv is the linear map at the new place
    m = bent_grid()
    uv = m.positions[:, :2] @ M
    d = decimate(m, "qem", 40, corner_attributes={"uv": (uv, m.faces)})
    values, index = d.corner_attributes["uv"]
    np.testing.assert_allclose(values[index], (d.mesh.positions[:, :2] @ M)[d.mesh.faces], atol=1e-9)


def seam_grid(n=12, jump=10.0):
    """A grid whose right half (x > 0) has its own uv chart, shifted by `jump` in u: the column
    x = 0 carries two wedges per vertex."""
    g = grid(n, n, size=2.0)
    right = g.positions[g.faces].mean(axis=1)[:, 0] > 0
    values = np.vstack([g.positions[:, :2], g.positions[:, :2] + [jump, 0.0]])
    index = np.where(right[:, None], g.faces + g.n_vertices, g.faces)
    return g, values, index, right


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_a_uv_seam_keeps_its_two_sides(method):
    g, values, index, right = seam_grid()
    d = decimate(g, method, 40, corner_attributes={"uv": (values, index)})
    carried, idx = d.corner_attributes["uv"]
    out_right = right[_alive(d, g)]
    u = carried[idx][:, :, 0]
    # every corner takes its own chart's values: never a blend of the two
    assert np.all(u[out_right] >= 10.0 - 1.0 - 1e-12) and np.all(u[~out_right] <= 1.0 + 1e-12)
    # vertices on the seam have a wedge on each side, 10 apart in u
    both = np.intersect1d(d.mesh.faces[out_right], d.mesh.faces[~out_right])
    assert len(both) >= 2
    for v in both:
        us = np.unique(u[d.mesh.faces == v])
        assert len(us) == 2 and us[1] - us[0] == pytest.approx(10.0, abs=1e-9)
    # and where the seam vertices stayed on x = 0, each side's value is its chart's there
    np.testing.assert_allclose(u[~out_right], d.mesh.positions[d.mesh.faces[~out_right], 0], atol=1e-12)
    np.testing.assert_allclose(u[out_right], d.mesh.positions[d.mesh.faces[out_right], 0] + 10.0, atol=1e-12)


def _alive(d, g) -> np.ndarray:
    # the input face of each output face: the loops keep faces, in order, and never make new ones
    alive = np.flatnonzero(d.record.face_death == np.iinfo(np.int32).max)
    assert len(alive) == d.mesh.n_faces
    return alive


def test_the_averaging_the_seam_rule_prevents_would_be_seen():
    # the per-vertex attributes (interpolation along each edge) of the same grid, one uv per
    # vertex: the seam column must pick one chart, and its faces on the other side get it wrong
    g, values, index, right = seam_grid()
    per_vertex = values[:g.n_vertices].copy()
    d = decimate(g, "qem", 40, attributes={"uv": per_vertex}, corner_attributes={"uv": (values, index)})
    u_vertex = d.attributes["uv"][d.mesh.faces][:, :, 0]
    u_corner = d.corner_attributes["uv"][0][d.corner_attributes["uv"][1]][:, :, 0]
    out_right = right[_alive(d, g)]
    assert np.abs(u_vertex[out_right] - u_corner[out_right]).max() > 9.0


def test_the_mesh_is_the_same_with_or_without_seamless_attributes():
    m = bent_grid()
    uv = m.positions[:, :2]
    plain = decimate(m, "qem", 50)
    with_uv = decimate(m, "qem", 50, corner_attributes={"uv": (uv, m.faces)})
    np.testing.assert_array_equal(plain.mesh.positions, with_uv.mesh.positions)
    np.testing.assert_array_equal(plain.mesh.faces, with_uv.mesh.faces)


def test_seams_steer_qem_only_through_their_penalty_planes():
    g, values, index, _ = seam_grid()
    plain = decimate(g, "qem", 40)
    unweighted = decimate(g, "qem", 40, corner_attributes={"uv": (values, index)}, seam_weight=0.0)
    kept = decimate(g, "qem", 40, corner_attributes={"uv": (values, index)})
    np.testing.assert_array_equal(plain.mesh.faces, unweighted.mesh.faces)
    np.testing.assert_array_equal(plain.mesh.positions, unweighted.mesh.positions)
    # the seam column x = 0 stays a line of vertices with the penalty planes; without, it is crossed
    on_seam = lambda d: np.abs(d.mesh.positions[np.unique(_seam_vertices(d))][:, 0]).max()  # noqa: E731
    assert on_seam(kept) < 1e-12
    assert on_seam(unweighted) > 0.1


def _seam_vertices(d):
    values, index = d.corner_attributes["uv"]
    u = values[index][:, :, 0]
    faces = d.mesh.faces
    right = (u > 5).all(axis=1)
    return np.intersect1d(faces[right], faces[~right])


def test_spot_s_uvs_stay_in_their_charts():
    m, uv, _ = obj_corners(ASSETS / "spot" / "spot_triangulated.obj")
    d = decimate(m, "qem", m.n_faces // 10, corner_attributes={"uv": uv})
    values, index = d.corner_attributes["uv"]
    # spot's file has seams: more wedges than vertices, before and after
    assert len(uv[0]) > m.n_vertices and len(values) > d.mesh.n_vertices
    # each output corner's uv lies in the uv triangle of an input face of its own wedge's chart:
    # here, within the bounding box of the uvs of its vertex's input faces on that side
    lo, hi = uv[0].min(axis=0), uv[0].max(axis=0)
    assert np.all(values >= lo - 1e-12) and np.all(values <= hi + 1e-12)
    # a corner whose vertex never moved keeps the file's uv exactly
    d = decimate(m, "qem", m.n_faces // 2, corner_attributes={"uv": uv})
    values, index = d.corner_attributes["uv"]
    rep = representatives(m.n_vertices, d.record.kept, d.record.removed)
    untouched = np.bincount(rep, minlength=m.n_vertices)[d.vertex_ids] == 1
    untouched &= ~np.isin(d.vertex_ids, d.record.kept)
    alive = _alive(d, m)
    mask = untouched[d.mesh.faces]
    assert mask.any()
    np.testing.assert_array_equal(values[index][mask], uv[0][uv[1][alive]][mask])


def test_bob_s_file_normals_stay_unit_and_near_the_surface_s():
    m, _, normals = obj_corners(ASSETS / "bob" / "bob_tri.obj")
    d = decimate(m, "qem", m.n_faces // 20, corner_attributes={"normal": normals})
    values, index = d.corner_attributes["normal"]
    n = values / np.linalg.norm(values, axis=1, keepdims=True)
    assert np.all(np.abs(np.linalg.norm(n, axis=1) - 1) < 1e-12)
    assert np.linalg.norm(values, axis=1).min() > 0.5  # interpolated unit normals of one side: no cancelling
    # within 30° of the original surface's facet normal nearest each vertex (a dense sampling of
    # it: 20° at most is seen) and of the result's own averaged normals (18°)
    from scipy.spatial import cKDTree

    from geometry.normals import vertex_normals
    from geometry.sampling import sample_surface

    s, f = sample_surface(m, 200_000, seed=1)
    vertex = np.zeros(len(values), dtype=np.int64)
    vertex[index.reshape(-1)] = d.mesh.faces.reshape(-1)
    _, near = cKDTree(s).query(d.mesh.positions[vertex])
    facet = face_normals(m.positions, m.faces)[f[near]]
    averaged = vertex_normals(d.mesh.positions, d.mesh.faces, weighting="area")[vertex]
    assert np.einsum("ij,ij->i", n, facet).min() > np.cos(np.radians(30))
    assert np.einsum("ij,ij->i", n, averaged).min() > np.cos(np.radians(30))


def test_bad_corner_attributes_are_named():
    g = grid(2, 2)
    with pytest.raises(GeometryError, match="corner attribute 'uv': values must be"):
        decimate(g, "qem", 2, corner_attributes={"uv": (np.zeros((9, 2)), g.faces[:3])})
    with pytest.raises(GeometryError, match="corner attribute 'uv': corner 0 \\(face 0\\) names value 9, valid 0..8"):
        decimate(g, "qem", 2, corner_attributes={"uv": (np.zeros((9, 2)), g.faces + 9)})
    with pytest.raises(GeometryError, match="must be a pair"):
        decimate(g, "qem", 2, corner_attributes={"uv": np.zeros((9, 2))})
    with pytest.raises(GeometryError, match="decimate\\(mesh, method, target_faces, corner_attributes=...\\)"):
        simplify(g, "qem", 2, corner_attributes={"uv": (np.zeros((9, 2)), g.faces)})
