"""simplify.normals=file carries the OBJ file's normals per corner through the collapses (Hoppe
1999's wedges, geometry/simplification/wedges.py): a crease, a vertex whose corners name
different normals, stays sharp where the old per-vertex average smoothed it away."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.normals import face_normals, vertex_normals
from geometry.obj import read_obj
from geometry.simplification import decimate
from viewer.scenes.simplify import SimplifyScene
from viewer.scenes.simplify_input import file_normals, original_mesh, with_corner_attributes
from viewer.scenes.subdivision import mesh_key
from viewer.settings import Settings

N = 12  # quads along each side of the cube: 1,728 triangles


def cube_obj(n: int, uv: bool = False) -> str:
    """A cube [-1, 1]^3 whose six sides are n x n grids of triangles, its vertices shared along
    the cube's edges, and one `vn` per side: every vertex on an edge is a crease. With `uv`, a
    seamless vt per vertex (its x and y), so the normals' creases are the only splits."""
    index, points, faces = {}, [], []

    def vertex(p):  # welded: the sides share their edges' vertices
        key = tuple(np.round(p, 12))
        if key not in index:
            index[key] = len(points)
            points.append(p)
        return index[key]

    sides = [(a, s) for a in range(3) for s in (1, -1)]
    for side, (a, s) in enumerate(sides):
        u, v = (a + 1) % 3, (a + 2) % 3
        if s < 0:
            u, v = v, u  # keep (u, v, a) right-handed towards the outside: counter-clockwise faces
        ids = np.empty((n + 1, n + 1), dtype=int)
        for i in range(n + 1):
            for j in range(n + 1):
                p = np.zeros(3)
                p[a], p[u], p[v] = s, -1 + 2 * i / n, -1 + 2 * j / n
                ids[i, j] = vertex(p)
        for i in range(n):
            for j in range(n):
                q = ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]
                faces += [(q[0], q[1], q[2], side), (q[0], q[2], q[3], side)]
    lines = [f"v {x:.12g} {y:.12g} {z:.12g}" for x, y, z in points]
    lines += [f"vt {x:.12g} {y:.12g}" for x, y, _ in points] if uv else []
    for a, s in sides:
        lines.append("vn " + " ".join(str(float(s) if k == a else 0.0) for k in range(3)))
    t = (lambda i: f"{i + 1}/{i + 1}") if uv else (lambda i: f"{i + 1}/")
    lines += [f"f {t(i)}/{k + 1} {t(j)}/{k + 1} {t(m)}/{k + 1}" for i, j, m, k in faces]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def cube(tmp_path_factory):
    path = tmp_path_factory.mktemp("crease") / "cube.obj"
    path.write_text(cube_obj(N))
    return mesh_key(str(path))


def _axis_normals(n: np.ndarray) -> np.ndarray:
    """The nearest of the six axis directions to each row."""
    out = np.zeros_like(n)
    k = np.abs(n).argmax(axis=1)
    out[np.arange(len(n)), k] = np.sign(n[np.arange(len(n)), k])
    return out


def test_the_cube_file_has_creases_the_per_vertex_average_smooths(cube):
    name, stamp = cube
    obj = read_obj(name)
    m = original_mesh(name, stamp)
    assert m.n_faces == 12 * N * N and len(obj.normals) == 6
    values, index = file_normals(name, stamp)
    # every vertex on the cube's edges names two normals (three at its corners)
    per_vertex = [len(np.unique(index[m.faces == v])) for v in range(m.n_vertices)]
    on_edges = (np.abs(np.abs(m.positions) - 1) < 1e-12).sum(axis=1)
    assert [max(per_vertex[v] for v in np.flatnonzero(on_edges == k)) for k in (1, 2, 3)] == [1, 2, 3]
    # the old path (simplify.normals=file before): the unit sum of a vertex's corners' normals,
    # which at a cube corner has a part along each of the three sides' axes, and at a vertex
    # on an edge along both sides': it is no side's normal
    summed = np.zeros((m.n_vertices, 3))
    np.add.at(summed, m.faces, values[index])
    averaged = np.abs(summed / np.linalg.norm(summed, axis=1, keepdims=True))
    assert np.all(np.sort(averaged[on_edges == 3], axis=1)[:, 0] > 0.3)
    assert np.all(np.sort(averaged[on_edges == 2], axis=1)[:, 1] > 0.3)
    assert np.all(averaged[on_edges == 0].max(axis=1) == 1)  # inside a side it is the side's


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_every_carried_corner_normal_is_its_side_s_axis(cube, method):
    name, stamp = cube
    m = original_mesh(name, stamp)
    mesh, carried = with_corner_attributes(name, stamp, method, m.n_faces // 10, "uniform", ("normal",))
    assert mesh.n_faces <= m.n_faces // 10 + 1
    values, index = carried["normal"]
    own = face_normals(mesh.positions, mesh.faces)
    side = _axis_normals(own)
    assert np.abs(own - side).max() < 1e-9  # the result is still a cube: each face on one side
    assert np.abs(values[index] - side[:, None, :]).max() < 1e-9
    np.testing.assert_allclose(np.linalg.norm(values, axis=1), 1, atol=1e-12)
    # the old path carried the per-vertex average along the collapses: at the cube's edges its
    # corners point off their side's axis, by far more than the tolerance
    summed = np.zeros((m.n_vertices, 3))
    v, i = file_normals(name, stamp)
    np.add.at(summed, m.faces, v[i])
    old = decimate(m, method, m.n_faces // 10, attributes={"normal": summed}).attributes["normal"]
    old /= np.linalg.norm(old, axis=1, keepdims=True)
    assert np.abs(old[mesh.faces] - side[:, None, :]).max() > 0.3


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_a_crease_vertex_keeps_a_wedge_per_side(cube, method):
    """The wedges at a crease survive the collapses: each output vertex on a cube edge still has
    two normals, each cube corner three, each vertex inside a side one."""
    name, stamp = cube
    m = original_mesh(name, stamp)
    mesh, carried = with_corner_attributes(name, stamp, method, m.n_faces // 10, "uniform", ("normal",))
    values, index = carried["normal"]
    on_edges = (np.abs(np.abs(mesh.positions) - 1) < 1e-9).sum(axis=1)
    normals_at = np.array([len(np.unique(np.round(values[index[mesh.faces == v]], 9), axis=0))
                           for v in range(mesh.n_vertices)])
    assert (on_edges == 3).sum() == 8  # the cube's corners are kept
    for k in (1, 2, 3):
        assert np.all(normals_at[on_edges == k] == k), (k, normals_at[on_edges == k])
    assert len(values) == normals_at.sum()  # one wedge per (vertex, normal)


def test_bob_s_smooth_normals_are_unit_and_near_the_result_s_own():
    m = original_mesh("bob", 0.0)
    mesh, carried = with_corner_attributes("bob", 0.0, "qem", m.n_faces // 10, "uniform", ("normal",))
    values, index = carried["normal"]
    assert len(values) == mesh.n_vertices  # bob's file has one normal per vertex: no creases
    np.testing.assert_allclose(np.linalg.norm(values, axis=1), 1, atol=1e-12)
    vertex = np.zeros(len(values), dtype=np.int64)
    vertex[index.reshape(-1)] = mesh.faces.reshape(-1)
    own = vertex_normals(mesh.positions, mesh.faces, weighting="area")[vertex]
    angle = np.degrees(np.arccos(np.clip((own * values).sum(axis=1), -1, 1)))
    assert angle.mean() < 10 and np.median(angle) < 6
    shuffled = np.roll(values, 7, axis=0)  # an unrelated unit field is far off
    assert np.degrees(np.arccos(np.clip((own * shuffled).sum(axis=1), -1, 1))).mean() > 30


def _build(mesh, **values):
    settings = Settings.default("simplify").with_values("simplify", mesh=mesh, error=False, **values)
    return SimplifyScene().build(settings.params)


def test_the_scene_draws_the_carried_normals_per_wedge(cube):
    name, stamp = cube
    g = _build(name, normals="file", keep=0.1)
    mesh = g.source.mesh
    _, carried = with_corner_attributes(name, stamp, "qem", mesh.n_faces, "uniform", ("normal",))
    values, index = carried["normal"]
    # one drawn vertex per wedge, at its vertex, lit by the carried normal
    assert len(g.positions) == len(values) > mesh.n_vertices
    np.testing.assert_array_equal(g.positions, mesh.positions[g.source.vertex_of])
    [draw] = g.draws
    corners = draw.indices.reshape(-1, 3)
    np.testing.assert_array_equal(g.source.vertex_of[corners], mesh.faces)
    np.testing.assert_allclose(g.normals[corners], values[index], atol=1e-12)
    side = _axis_normals(face_normals(mesh.positions, mesh.faces))
    assert np.abs(g.normals[corners] - side[:, None, :]).max() < 1e-9
    assert "carried per corner" in g.info["normals"] and "wedges" in g.info["attributes"]
    # averaged vertex normals of the same mesh round the edges off
    h = _build(name, normals="vertex", keep=0.1)
    n = h.normals[h.draws[0].indices.reshape(-1, 3)]
    assert np.abs(n - _axis_normals(face_normals(h.source.mesh.positions, h.source.mesh.faces))[:, None]).max() > 0.3


def test_uvs_and_file_normals_are_carried_together(tmp_path):
    """simplify.attributes=uv with simplify.normals=file: one decimate carries both; a drawn vertex
    per distinct (vertex, uv, normal), coloured by its uv and lit by its normal."""
    path = tmp_path / "cube_uv.obj"
    path.write_text(cube_obj(N, uv=True))
    name, stamp = mesh_key(str(path))
    g = _build(name, normals="file", attributes="uv", keep=0.1)
    mesh = g.source.mesh
    _, carried = with_corner_attributes(name, stamp, "qem", mesh.n_faces, "uniform", ("uv", "normal"))
    (uv, uv_index), (normal, normal_index) = carried["uv"], carried["normal"]
    assert len(uv) == mesh.n_vertices < len(normal) == len(g.positions)  # the uvs have no seam here
    corners = g.draws[0].indices.reshape(-1, 3)
    np.testing.assert_allclose(g.normals[corners], normal[normal_index], atol=1e-12)
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    np.testing.assert_allclose(g.colors[corners][..., :2], ((uv - lo) / (hi - lo))[uv_index], atol=1e-12)
    # the carried uv is the file's planar (x, y): linear, so carried exactly (turned z up, the file's y is z)
    at = mesh.positions[mesh.faces]
    np.testing.assert_allclose(uv[uv_index], np.stack([at[..., 0], at[..., 2]], axis=-1), atol=1e-9)
    # bob: seams in the uvs, none in the normals: a drawn vertex per uv wedge
    b = _build("bob", normals="file", attributes="uv", keep=0.05)
    _, both = with_corner_attributes("bob", 0.0, "qem", b.source.mesh.n_faces, "uniform", ("uv", "normal"))
    assert len(b.positions) == len(both["uv"][0]) > len(both["normal"][0]) == b.source.mesh.n_vertices


def test_creases_get_no_penalty_planes():
    """The normals' seams are not pinned by QEM's penalty planes: blub's file has a normal per face
    (every edge a crease), and pinning them all would wreck the shape; its faces' planes keep a
    real crease (the cube tests above). With the penalty, the result is another mesh."""
    m = original_mesh("blub", 0.0)
    values, index = file_normals("blub", 0.0)
    plain = decimate(m, "qem", m.n_faces // 10).mesh
    free = decimate(m, "qem", m.n_faces // 10, corner_attributes={"normal": (values, index, False)}).mesh
    pinned = decimate(m, "qem", m.n_faces // 10, corner_attributes={"normal": (values, index)}).mesh
    scene, _ = with_corner_attributes("blub", 0.0, "qem", m.n_faces // 10, "uniform", ("normal",))
    for mesh in (free, scene):
        np.testing.assert_array_equal(mesh.positions, plain.positions)
        np.testing.assert_array_equal(mesh.faces, plain.faces)
    assert pinned.n_vertices != plain.n_vertices or not np.array_equal(pinned.positions, plain.positions)


@pytest.mark.parametrize("values, message", [
    ({"mesh": "cube", "normals": "file"}, "simplify.normals=file: 'cube' is built in and has no normals; "
                                          "valid here: vertex, facet"),
    ({"mesh": "spot", "normals": "file"}, "has corners without normals (no v//vn); valid here: vertex, facet"),
    ({"mesh": "bob", "normals": "file", "method": "clustering"},
     "simplify.normals=file: the collapse methods (qem, melax) carry the file's normals; clustering does not; "
     "valid here: vertex, facet"),
])
def test_file_normals_refuse_what_they_cannot_carry_in_one_line(values, message):
    with pytest.raises(GeometryError) as err:
        _build(**values)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_same_triangles_sees_through_the_numbering_and_not_past_a_flip():
    from geometry.mesh import TriMesh
    from geometry.primitives import icosphere
    from viewer.scenes.simplify_input import same_triangles

    m = icosphere(2)
    perm = np.random.default_rng(3).permutation(m.n_vertices)
    inverse = np.argsort(perm)
    renumbered = TriMesh(m.positions[perm], np.roll(inverse[m.faces], 1, axis=1)[::-1])
    assert same_triangles(m, renumbered)
    flipped = m.faces.copy()
    flipped[5] = flipped[5, ::-1]
    assert not same_triangles(m, TriMesh(m.positions, flipped))


def test_normals_alone_keep_the_level_s_next_collapse_and_heatmap_uvs_do_not():
    """Normals add no penalty planes, so the carried mesh is the progressive mesh's level and its
    overlays still apply; UV seams change the collapses, and the overlays are dropped."""
    import dataclasses

    bob = Settings.preset("simplify", "bob-file-normals").params
    normals = SimplifyScene().build(dataclasses.replace(bob, edge_costs=True, next_collapse=True))
    assert "next collapse" in normals.info and any("next collapse" in (ln.label or "") for ln in normals.lines)
    assert any("cheapest" in (ln.label or "") for ln in normals.lines)
    uv = SimplifyScene().build(dataclasses.replace(Settings.preset("simplify", "spot-uv").params, next_collapse=True))
    assert "next collapse" not in uv.info and not any("next collapse" in (ln.label or "") for ln in uv.lines)
