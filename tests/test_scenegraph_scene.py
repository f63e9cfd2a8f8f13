"""The scenegraph scene (issue 15): the issue's commands, the world mesh it draws, culling that
never changes a pixel, GPU picks that name the node a CPU ray names, edits and selection."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from geometry.scene_graph import example
from geometry.scene_graph.flatten import flatten
from geometry.scene_graph.raypick import camera_ray, ray_pick
from test_cli import run
from viewer.errors import SettingsError
from viewer.renderer import Renderer
from geometry.scene_graph.flatten import face_runs
from viewer.scenes.scenegraph import SceneGraphParams, SceneGraphScene, base_graph
from viewer.scenes import SCENES
from viewer.settings import Settings


def _params(**values) -> SceneGraphParams:
    return dataclasses.replace(SceneGraphParams(), **values)


@pytest.mark.parametrize("argv", [
    ["render", "scenegraph", "--set", "scenegraph.example=table"],
    ["render", "scenegraph", "--set", "scenegraph.example=solar", "--set", "scenegraph.time=3.5"],
])
def test_the_issue_s_render_commands_work_verbatim(capsys, tmp_path, argv):
    out = tmp_path / "t.png"
    code, _, err = run(capsys, *argv, "--size", "96x96", "--out", str(out))
    assert code == 0, err
    assert out.exists()


def test_the_issue_s_pick_command_prints_the_node_path(capsys):
    code, out, err = run(capsys, "pick", "scenegraph", "--at", "400,300", "--set", "scenegraph.example=table")
    assert code == 0, err
    answer = json.loads(out.strip().splitlines()[-1])
    assert answer["node"].startswith("WORLD/")
    assert answer["ray"]["node"] == answer["node"]
    assert np.allclose(answer["ray"]["position"], answer["position"], atol=2e-3)


@pytest.mark.parametrize("name", ["table", "solar", "robot"])
def test_the_world_mesh_is_every_mesh_node_transformed(name):
    graph = example(name)
    flat = flatten(graph)
    assert len(flat.faces) == sum(graph.meshes[graph.mesh_of(i)].n_faces for i in flat.mesh_nodes)
    world = graph.world_all()
    for i in flat.mesh_nodes:  # each face's corners are its node's mesh's corners, moved by its world matrix
        rows = np.flatnonzero(flat.face_node == i)
        mesh = graph.meshes[graph.mesh_of(int(i))]
        local = mesh.positions[mesh.faces[flat.local_face[rows]]]  # (k, 3, 3)
        expected = local @ world[i][:3, :3].T + world[i][:3, 3]
        got = flat.positions[flat.faces[rows]]
        assert np.allclose(np.sort(got, axis=1), np.sort(expected, axis=1), atol=1e-12)


def test_each_mesh_node_is_one_run_of_faces_in_drawing_order():
    graph = example("table")
    flat = flatten(graph)
    assert np.array_equal(flat.face_start, np.concatenate([[0], np.cumsum(flat.face_count)[:-1]]))
    for node, first, count in zip(flat.mesh_nodes, flat.face_start, flat.face_count):
        assert (flat.face_node[first:first + count] == node).all()
        assert np.array_equal(flat.local_face[first:first + count], np.arange(count))


def test_face_runs_merge_consecutive_visible_nodes():
    start, count = np.array([0, 5, 7, 20]), np.array([5, 2, 13, 1])
    runs = face_runs(np.array([True, True, False, True]), start, count)
    assert runs.tolist() == [[0, 7], [20, 1]]
    assert face_runs(np.zeros(4, bool), start, count).shape == (0, 2)


def _settings(camera=None, **values) -> Settings:
    s = Settings.default("scenegraph")
    s = dataclasses.replace(s, params=_params(**values))
    s = dataclasses.replace(s, render=dataclasses.replace(s.render, width=160, height=120, samples=1))
    if camera:
        s = dataclasses.replace(s, camera=dataclasses.replace(s.camera, **camera))
    return s


VIEWS = [dict(azimuth=a, elevation=e, distance=d) for a, e, d in
         [(30, 25, 1.0), (120, 10, 0.35), (250, 40, 0.2), (0, 5, 0.15), (200, -10, 0.5)]]


def _culled(stats) -> int:
    return int(stats["nodes drawn / culled"].split(" (")[0].split(" / ")[1].replace(",", ""))


@pytest.mark.parametrize("instancing", [True, False])
def test_culling_never_changes_a_pixel_and_culls_something(offscreen, instancing):
    culled_any = False
    for cam in VIEWS:
        on = _settings(cam, example="forest", trees=900, culling=True, instancing=instancing)
        off = _settings(cam, example="forest", trees=900, culling=False, instancing=instancing)
        image_on, stats = offscreen.render(on)
        image_off, _ = offscreen.render(off)
        assert np.array_equal(image_on, image_off), cam
        culled_any |= _culled(stats) > 0
    assert culled_any


@pytest.mark.parametrize("name", ["table", "solar", "robot", "forest"])
def test_instanced_drawing_draws_what_the_world_mesh_draws(offscreen, name):
    """The same pixels (to rounding: the GPU multiplies the model matrix, numpy did before) and
    the same pick ids, face for face, drawn instanced or as one world-space mesh."""
    for cam in VIEWS[:3]:
        a, b = (_settings(cam, example=name, trees=400, instancing=i, node="WORLD") for i in (True, False))
        image_a, _ = offscreen.render(a)
        image_b, _ = offscreen.render(b)
        differ = (np.abs(image_a.astype(int) - image_b.astype(int)).max(axis=-1) > 16).mean()
        assert differ < 0.002, (cam, differ)
        ids = []
        for s in (a, b):
            mesh = offscreen.build(s)
            try:
                ids.append(offscreen.picker().pick_all(mesh, s.display, s.camera, (160, 120))[0])
            finally:
                mesh.release()
        covered = (ids[0] >= 0) | (ids[1] >= 0)
        assert covered.sum() > 100
        assert (ids[0] == ids[1])[covered].mean() > 0.995


@pytest.mark.parametrize("name", ["table", "solar", "robot", "forest"])
def test_gpu_picks_name_the_node_a_cpu_ray_names(offscreen, name):
    """On 64 x 64 pixels: the node under each covered pixel by the id buffer equals the node the
    exact CPU ray pick through the hierarchy finds (>= 99.5 %: edge pixels may round apart)."""
    settings = _settings(example=name, trees=400)
    settings = dataclasses.replace(settings, render=dataclasses.replace(settings.render, width=64, height=64))
    mesh = offscreen.build(settings)
    try:
        ids, _ = offscreen.picker().pick_all(mesh, settings.display, settings.camera, (64, 64))
        view, proj = Renderer.matrices(mesh, settings.display, settings.camera, (0, 0, 64, 64))
    finally:
        mesh.release()
    graph, _, _ = base_graph(settings.params)
    flat = flatten(graph)
    inv = np.linalg.inv((view.astype(np.float64) @ proj.astype(np.float64)).T)
    covered = agree = 0
    for y, x in zip(*np.nonzero(ids >= 0)):
        origin, direction = camera_ray(inv, x + 0.5, y + 0.5, 64, 64)
        hit = ray_pick(graph, origin, direction)
        covered += 1
        agree += hit is not None and hit.node == int(flat.face_node[ids[y, x]])
    assert covered > 100
    assert agree / covered >= 0.995, (agree, covered)


def test_edits_move_exactly_the_edited_subtree():
    base = SceneGraphScene().build(_params()).source.get_mesh()  # the world mesh
    moved = SceneGraphScene().build(_params(edits="lampArm: r=0,45,0")).source.get_mesh()
    graph, _, _ = base_graph(_params())
    flat = flatten(graph)
    arm = graph.find("lampArm")
    inside = np.isin(flat.vertex_node, graph.subtree(arm))
    assert np.array_equal(base.positions[~inside], moved.positions[~inside])
    assert not np.allclose(base.positions[inside], moved.positions[inside])
    assert SceneGraphScene().build(_params(edits="lampArm: r=0,45,0")).info["edited"].endswith("/lampArm")


def test_selection_shows_path_matrices_and_bounds():
    g = SceneGraphScene().build(_params(node="lampArm"))
    assert g.info["selected"].startswith("WORLD/") and g.info["selected"].endswith("/lampArm")
    assert "world matrix" in g.info and "subtree box" in g.info
    assert g.tree["selected"]["path"] == g.info["selected"]
    graph, _, _ = base_graph(_params())
    arm = graph.find("lampArm")
    assert np.allclose(g.tree["selected"]["parent_world"] @ graph.local_matrix(arm), g.tree["selected"]["world"])
    assert g.info["selected"] in [row[2] for row in g.tree["rows"]]  # its row is listed


@pytest.mark.parametrize("values, words", [
    (dict(node="noSuchNode"), "scenegraph.node"),
    (dict(edits="noSuchNode: t=0,0,1"), "scenegraph.edits"),
    (dict(edits="lampArm t=0,0,1"), "scenegraph.edits entry 1"),
    (dict(file="/nonexistent/scene.gltf"), "scenegraph.file"),
])
def test_bad_settings_say_which_key(values, words):
    with pytest.raises((SettingsError,)) as err:
        SceneGraphScene().build(_params(**values))
    assert words in str(err.value)


def test_bounds_overlay_colours_each_depth_and_names_the_ends():
    g = SceneGraphScene().build(_params(bounds="boxes"))
    graph, _, _ = base_graph(_params())
    deepest = int(graph.depth.max())
    assert len(g.lines) == deepest + 1  # every depth has a box in the table
    assert len({line.color for line in g.lines}) == deepest + 1
    assert [line.label for line in g.lines if line.label] == ["depth 0 boxes (the root's)", f"depth {deepest} boxes"]
    # the root's box encloses every vertex of the world mesh
    lo, hi = g.lines[0].positions.min(axis=0), g.lines[0].positions.max(axis=0)
    world = g.source.get_mesh().positions
    assert (world >= lo - 1e-12).all() and (world <= hi + 1e-12).all()


def _trimesh_scene(path):
    import trimesh

    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box((1, 1, 1)), node_name="base", geom_name="box")
    scene.add_geometry(trimesh.creation.icosphere(1), node_name="ball", geom_name="ico", parent_node_name="base",
                       transform=trimesh.transformations.translation_matrix((0, 2, 0)))
    scene.export(path)
    return scene


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_a_gltf_file_from_another_tool_is_shown_z_up(tmp_path, suffix):
    path = tmp_path / f"scene{suffix}"
    _trimesh_scene(path)
    g = SceneGraphScene().build(_params(file=str(path)))
    graph, _, name = base_graph(_params(file=str(path)))
    assert name == "scene" and graph.find("ball") > 0
    assert g.n_triangles == 12 + 80
    world = g.source.get_mesh()
    ball = np.isin(np.arange(world.n_vertices), np.unique(world.faces[12:]))
    # y-up in the file (the ball 2 above the box along y) is z-up in the view
    assert world.positions[ball][:, 2].mean() == pytest.approx(2.0, abs=1e-9)
    assert abs(world.positions[ball][:, 1].mean()) < 1e-9
    as_is = SceneGraphScene().build(_params(file=str(path), up="z")).source.get_mesh()
    assert as_is.positions[ball][:, 1].mean() == pytest.approx(2.0, abs=1e-9)


def test_a_broken_gltf_file_is_one_clear_error(capsys, tmp_path):
    bad = tmp_path / "bad.glb"
    bad.write_bytes(b"glTF\x02\x00\x00\x00garbage")
    out = tmp_path / "x.png"
    code, _, err = run(capsys, "render", "scenegraph", "--set", f"scenegraph.file={bad}", "--out", str(out))
    assert code == 2 and str(bad) in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_export_writes_the_scene_as_gltf_and_it_loads_back_the_same(capsys, tmp_path, suffix):
    out = tmp_path / f"table{suffix}"
    edits = "lampArm: r=0,-70,0"
    code, printed, err = run(capsys, "export", "scenegraph", "--set", f"scenegraph.edits={edits}", "--out", str(out))
    assert code == 0, err
    assert "12 nodes" in printed
    original = SceneGraphScene().build(_params(edits=edits))
    loaded = SceneGraphScene().build(_params(file=str(out), up="z"))  # our examples are z-up already
    a, b = original.source.get_mesh(), loaded.source.get_mesh()
    assert b.n_faces == a.n_faces
    assert np.allclose(np.sort(b.positions, axis=0), np.sort(a.positions, axis=0), atol=1e-6)
    graph, _, _ = base_graph(_params(file=str(out)))
    assert graph.find("lampArm") >= 0 and graph.path(graph.find("lampArm")).endswith("/lampBase/lampArm")


def test_export_of_a_scene_without_a_graph_to_gltf_is_refused(capsys, tmp_path):
    out = tmp_path / "sphere.glb"
    code, _, err = run(capsys, "export", "sphere", "--out", str(out))
    assert code == 2 and "no scene graph" in err and not out.exists()


def test_the_robot_shows_where_its_end_effector_is():
    shown = {}
    for joints in [(0.0, 0.0, 0.0, 0.0), (30.0, -40.0, 55.0, 25.0)]:
        g = SceneGraphScene().build(_params(example="robot", joints=joints))
        shown[joints] = np.array([float(v) for v in g.info["end effector (world)"].strip("()").split(",")])
        graph = example("robot", joints=joints)
        assert np.allclose(shown[joints], graph.world(graph.find("effector"))[:3, 3], atol=1e-4)
    a, b = shown.values()
    assert np.linalg.norm(a - b) > 0.1  # bending the joints moves it


def test_the_tree_lists_the_first_rows_and_the_way_to_a_deep_selection_in_order():
    from viewer.scene_graph_overlays import TREE_ROWS, tree_rows

    graph = example("forest", trees=900)
    selected = graph.find("tree_850")
    rows = tree_rows(graph, selected)
    order = graph.preorder()[0]
    keep = set(graph.ancestors(selected)) | {selected}
    naive = [int(i) for k, i in enumerate(order) if k < TREE_ROWS or int(i) in keep]  # the plain walk
    assert [r[2] for r in rows["rows"]] == [graph.path(i) for i in naive]
    assert rows["hidden"] == graph.n_nodes - len(naive) > 0
    assert rows["selected"]["path"] == graph.path(selected) in [r[2] for r in rows["rows"]]


def test_a_click_that_picks_a_node_selects_it_and_other_picks_change_nothing():
    p = _params()
    q = SceneGraphScene.picked(p, {"node": "WORLD/table1Trans/table1Rot/top1Trans", "node_face": 3})
    assert q.node == "WORLD/table1Trans/table1Rot/top1Trans"
    assert SceneGraphScene.picked(q, {"node": q.node}) is q
    assert SceneGraphScene.picked(p, {}) is p


def test_coarse_trees_are_the_same_forest_with_simpler_meshes():
    """scenegraph.tree_detail=coarse: node for node the same graph (paths, world transforms),
    its two shared meshes simpler (16 or 8 triangles a tree instead of 40): the moving view's levels,
    closed and outward, so back faces may be culled."""
    from geometry.meshcheck import mesh_stats

    full = example("forest", trees=400)
    tris = lambda g: sum(len(g.meshes[name].faces) for name in ("trunk", "crown"))  # noqa: E731
    for detail, n in (("coarse", 16), ("coarsest", 8)):
        coarse = example("forest", trees=400, detail=detail)
        assert full.paths() == coarse.paths()
        np.testing.assert_array_equal(full.world_all(), coarse.world_all())
        assert (tris(full), tris(coarse)) == (40, n)
        for part in coarse.meshes.values():
            stats = mesh_stats(part)
            assert stats.is_closed and stats.is_consistently_oriented and part.signed_volume() > 0  # outward
    with pytest.raises(Exception, match="detail"):
        example("forest", trees=4, detail="billboard")


def test_the_moving_forest_draws_coarse_trees_and_other_examples_have_no_such_level():
    from viewer.detail import COARSER

    p = Settings.default("scenegraph").with_values("scenegraph", example="forest").params
    (coarse, label), (coarsest, _), (half, _), (quarter, _) = COARSER["scenegraph"](p)
    assert (half.tree_detail, half.tree_fraction, quarter.tree_fraction) == ("coarsest", 0.5, 0.25)
    assert (coarse.tree_detail, coarsest.tree_detail) == ("coarse", "coarsest") and "16" in label
    assert COARSER["scenegraph"](Settings.default("scenegraph").params) == []  # the table: nothing coarser
    built = SCENES["scenegraph"]().build(dataclasses.replace(coarse, trees=400))
    assert built.n_triangles == 400 * 16


def test_back_faces_are_skipped_only_where_no_one_can_see_them(offscreen):
    """Closed, outward meshes under transforms that do not mirror: culling back faces leaves the
    picture as it was (but for a pixel where a back face tied in depth with a front one) and halves the triangles a software rasterizer sets up; a
    mirrored node or an open mesh turns it off."""
    from geometry.mesh import TriMesh
    from geometry.scene_graph import SceneGraph, Transform
    from geometry.scene_graph.flatten import layout
    from imagecompare import compare
    from viewer.scene_graph_draw import closed_surfaces

    settings = Settings.preset("scenegraph", "table").with_values("render", width=160, height=120, samples=0)
    mesh = offscreen.build(settings)
    assert mesh.closed
    culled = offscreen.draw(mesh, settings)
    mesh.closed = False
    plain = offscreen.draw(mesh, settings)
    result = compare(culled, plain)
    assert result.matches and result.fraction < 1e-3

    g = example("table")
    assert closed_surfaces(g, g.world_all(), layout(g))
    g.set_local(g.find("top1Trans"), Transform(scale=(1.0, -1.0, 1.0)))  # a mirror
    assert not closed_surfaces(g, g.world_all(), layout(g))
    open_box = SceneGraph()
    open_box.add_mesh("lid", TriMesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]]), np.array([[0, 1, 2]])))
    open_box.add("lid", mesh="lid")
    assert not closed_surfaces(open_box, open_box.world_all(), layout(open_box))


def test_a_share_of_the_trees_drawn_keeps_whole_trees_spread_over_the_forest(offscreen):
    """scenegraph.tree_fraction (the moving view's last rung): a seeded shuffle of the instances,
    the same for the trunks' and the crowns' draws, so a prefix keeps whole trees; spread over the
    forest (each quarter of it keeps about its share); the picture and the stats say so."""
    from viewer.instancing import InstanceBuffers

    s = Settings.default("scenegraph").with_values("scenegraph", example="forest", trees=900, tree_fraction=0.5)
    geometry = SCENES["scenegraph"]().build(s.params)
    assert geometry.info["trees drawn"] == "50%, spread evenly"
    buffers = InstanceBuffers(offscreen.ctx, geometry.instances)
    try:
        assert buffers.counts == [450, 450]
        graph = example("forest", trees=900)
        trees = [graph.parents[buffers.nodes[k][:450]] for k in range(2)]
        np.testing.assert_array_equal(np.sort(trees[0]), np.sort(trees[1]))  # whole trees, trunk and crown
        kept = np.array([int(graph.name(t).split("_")[1]) for t in trees[0]])
        quarter = np.bincount((kept % 30 >= 15) * 2 + (kept // 30 >= 15), minlength=4)
        assert (np.abs(quarter - 450 / 4) < 40).all(), quarter  # no corner of the forest left bare
    finally:
        buffers.release()
    full = Settings.default("scenegraph").with_values("scenegraph", example="forest", trees=900)
    from viewer.detail import COARSER

    *_, (half, label), (quarter, label4) = COARSER["scenegraph"](full.params)
    assert half.tree_fraction == 0.5 and "half" in label and quarter.tree_fraction == 0.25 and "quarter" in label4
    small = lambda x: x.with_values("render", width=96, height=96, samples=0)  # noqa: E731
    from imagecompare import compare

    assert not compare(offscreen.render(small(s))[0], offscreen.render(small(full))[0]).matches
