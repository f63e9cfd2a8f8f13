"""The simplify scene (issue 13): the issue's commands, the LOD slider reading the stored
progressive mesh, the clustering grid where the clustering puts it, topology that changes."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.simplification import topology_report
from geometry.simplification.clustering import cell_ids
from test_cli import one_error_line, run
from viewer.scenes.simplify import SimplifyScene, grid_lines, progressive
from viewer.scenes.simplify_input import original_mesh
from viewer.settings import Settings


def _build(**values):
    return SimplifyScene().build(Settings.default("simplify").with_values("simplify", **values).params)


@pytest.mark.parametrize("argv", [
    ["--set", "simplify.mesh=bunny", "--set", "simplify.method=qem", "--set", "simplify.keep=0.1"],
    ["--set", "simplify.method=clustering", "--set", "simplify.grid=24"],
])
def test_the_issue_s_commands_work_verbatim(capsys, tmp_path, argv):
    out = tmp_path / "b10.png"
    code, text, err = run(capsys, "render", "simplify", *argv, "--size", "96x96", "--out", str(out))
    assert code == 0, err
    assert out.exists() and "result χ, genus" in text


def test_the_lod_slider_reads_the_stored_collapses():
    """Moving simplify.lod builds no new progressive mesh: each level is a prefix of the one
    computed once, with the faces asked for and the topology of the input."""
    first = _build(lod=2000)
    misses = progressive.cache_info().misses
    for lod in (1500, 700, 300, 2000):
        g = _build(lod=lod)
        assert g.source.mesh.n_faces == lod
        report = topology_report(g.source.mesh)
        assert report.euler_characteristic == 2 and report.genus == 0 and report.is_manifold
        # the stats take the input's topology and the step's counts: the same as measuring the level
        assert g.info["result V / E / F"] == f"{report.n_vertices:,} / {report.n_edges:,} / {report.n_faces:,}"
        assert g.info["result χ, genus"] == "2, 0"
    assert progressive.cache_info().misses == misses
    assert "χ before → after" in first.info and first.info["χ before → after"] == "2 → 2"
    assert _build(keep=0.1).source.mesh.n_faces == round(0.1 * original_mesh("bunny", 0.0).n_faces)


def test_clustering_changes_topology_and_the_stats_say_so():
    """bob (genus 1, manifold) on a coarse grid comes out with edges of more than two faces."""
    assert topology_report(original_mesh("bob", 0.0)).is_manifold
    g = SimplifyScene().build(Settings.preset("simplify", "bob-non-manifold").params)
    edges, vertices = (int(x) for x in g.info["non-manifold edges, vertices"].split(","))
    assert edges > 0 and vertices > 0 and "not a manifold" in g.info["result χ, genus"]


@pytest.mark.parametrize("offset", [0.0, 0.3, 0.5])
def test_the_grid_overlay_is_the_clustering_s_grid(offset):
    """Every drawn segment lies on a plane x = lo + (k - offset) h of one axis, and the vertices
    the clustering puts in one cell lie between the same two of those planes on every axis."""
    mesh = original_mesh("bunny", 0.0)
    grid = 10
    cells = cell_ids(mesh.positions, grid, offset)
    lines = grid_lines(mesh, grid, offset).reshape(-1, 2, 3)
    lo, hi = mesh.bounds()
    h = float((hi - lo).max()) / grid
    k = (lines - (lo - offset * h)) / h  # plane numbers: whole on the segment's own axis
    on_plane = np.isclose(k, np.round(k), atol=1e-6).all(axis=1)  # (K, 3): both ends on a plane of that axis
    assert on_plane.any(axis=1).all() and len(lines) > 100
    slab = np.floor((mesh.positions - (lo - offset * h)) / h + 1e-9).astype(int)
    # the far side of the box belongs to the last cell (clustering.py: no cell of its far faces)
    slab = np.minimum(slab, np.ceil((hi - lo) / h + offset - 1e-9).astype(int) - 1)
    for c in np.unique(cells):
        assert (np.ptp(slab[cells == c], axis=0) == 0).all()


def test_bad_input_is_one_line(capsys, tmp_path):
    bad = tmp_path / "fin.obj"  # three triangles on one edge: not a manifold
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")
    for argv in (["--set", "simplify.keep=0"], ["--set", "simplify.method=decimate"],
                 ["--set", f"simplify.mesh={bad}"]):
        code, _, err = run(capsys, "render", "simplify", *argv, "--size", "32x32", "--out", str(tmp_path / "x.png"))
        line = one_error_line(err)
        assert code == 2 and ("simplify" in line or "manifold" in line), line
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_the_collapse_cost_heatmap_is_cheapest_where_the_next_collapse_is(method):
    g = _build(method=method, lod=600)
    [q] = g.source.quantities()
    pm = progressive("bunny", 0.0, method)
    nxt = pm.next_collapse(600)
    assert q.name == "collapse cost" and len(q.values) == g.source.mesh.n_vertices
    assert np.nanmin(q.values) == pytest.approx(nxt.cost, rel=1e-6, abs=1e-15)
    assert min(q.values[nxt.removed], q.values[nxt.kept]) == pytest.approx(nxt.cost, rel=1e-6, abs=1e-15)


def test_a_slider_preview_skips_the_error_measurement():
    p = Settings.default("simplify").params
    assert SimplifyScene.preview(p).error is False and SimplifyScene.preview(SimplifyScene.preview(p)) == SimplifyScene.preview(p)
    assert "Hausdorff / RMS" not in SimplifyScene().build(SimplifyScene.preview(p)).info


def test_the_original_beside_the_result_is_drawn_but_not_picked_or_exported(offscreen, tmp_path):
    from geometry.obj import read_obj
    from viewer.export import export_mesh
    from viewer.picking import pick_scene

    settings = Settings.preset("simplify", "beside").with_values("render", width=200, height=150)
    g = SimplifyScene().build(settings.params)
    assert len(g.draws) == 2 and (g.source.vertex_of[-original_mesh("bunny", 0.0).n_vertices:] == -1).all()
    hits = [pick_scene(offscreen, settings, x, 75) for x in range(10, 190, 6)]
    kinds = {h is not None for h in hits}
    assert kinds == {True, False}  # the result picks, the original beside it does not (nor the background)
    back = read_obj(export_mesh(settings, tmp_path / "r.obj")).to_polymesh()
    assert back.n_faces == g.source.mesh.n_faces < original_mesh("bunny", 0.0).n_faces


def test_the_geomorph_runs_from_the_coarser_level_to_this_one():
    """At 1 it is the level itself; at 0 its triangles with area are exactly the triangles of the
    level with half the faces (every vertex at its coarse representative, the others collapsed
    to slivers of no area); in between the vertices move on straight lines."""
    pm = progressive("bunny", 0.0, "qem")
    fine, coarse = pm.level(800), pm.level(400)
    at = {t: _build(lod=800, morph=t, error=False).source.mesh for t in (0.0, 0.5, 1.0)}
    assert np.array_equal(at[1.0].positions, fine.positions) and np.array_equal(at[1.0].faces, fine.faces)

    def triangles(mesh):
        t = mesh.positions[mesh.faces]
        area = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
        return {tuple(sorted(map(tuple, np.round(tri, 12)))) for tri in t[area > 1e-14]}

    assert triangles(at[0.0]) == triangles(coarse) and len(triangles(coarse)) == coarse.n_faces
    assert np.allclose(at[0.5].positions, (at[0.0].positions + at[1.0].positions) / 2)


def test_the_file_s_normals_are_carried_through_the_collapses():
    """bob's OBJ has a normal per vertex: untouched vertices keep the file's exactly, and the
    carried normals (per corner: one wedge per vertex here) stay close to the simplified surface's
    own (mean angle to its area-weighted vertex normals), where an unrelated field would not."""
    from geometry.normals import vertex_normals
    from viewer.scenes.simplify_input import file_normals, with_corner_attributes

    original = original_mesh("bob", 0.0)
    mesh, carried = with_corner_attributes("bob", 0.0, "qem", original.n_faces // 10, "uniform", ("normal",))
    values, index = carried["normal"]
    assert len(values) == mesh.n_vertices
    per_vertex = np.zeros((mesh.n_vertices, 3))
    per_vertex[mesh.faces] = values[index]
    g = SimplifyScene().build(Settings.preset("simplify", "bob-file-normals").params)
    assert "carried" in g.info["normals"]
    own = vertex_normals(mesh.positions, mesh.faces, weighting="area")
    angle = np.degrees(np.arccos(np.clip((own * per_vertex).sum(axis=1), -1, 1)))
    assert angle.mean() < 10 and np.median(angle) < 6
    # the vertices no collapse touched keep the file's normal exactly
    from geometry.simplification import decimate

    file_values, file_index = file_normals("bob", 0.0)
    light = decimate(original, "qem", int(original.n_faces * 0.95),
                     corner_attributes={"normal": (file_values, file_index)})
    touched = np.union1d(light.record.kept, light.record.removed)
    untouched = ~np.isin(light.vertex_ids, touched)
    assert untouched.sum() > 1000
    full = np.zeros((original.n_vertices, 3))
    full[original.faces] = file_values[file_index]
    lv, li = light.corner_attributes["normal"]
    at = np.zeros((light.mesh.n_vertices, 3))
    at[light.mesh.faces] = lv[li]
    assert np.array_equal(at[untouched], full[light.vertex_ids[untouched]])
    shuffled = np.roll(per_vertex, 7, axis=0)
    assert np.degrees(np.arccos(np.clip((own * shuffled).sum(axis=1), -1, 1))).mean() > 30
    assert np.allclose(np.linalg.norm(full, axis=1), 1)


def test_the_edge_cost_heatmap_bins_every_edge_cheapest_first():
    import dataclasses

    from viewer.scenes.simplify import HEAT_BINS, SimplifyParams, SimplifyScene

    p = dataclasses.replace(SimplifyParams(), edge_costs=True, keep=0.3, next_collapse=False, error=False)
    g = SimplifyScene().build(p)
    heat = [line for line in g.lines if line.mode == "lines" and line.width == 1.6]
    assert 2 <= len(heat) <= HEAT_BINS
    n_edges = sum(len(line.positions) // 2 for line in heat)
    mesh = g.source.get_mesh()
    assert n_edges == len(mesh.edges())  # every edge of the level, once
    assert heat[0].label.startswith("cheapest") and heat[-1].label.startswith("dearest")
    off = SimplifyScene().build(dataclasses.replace(p, edge_costs=False))
    assert not [line for line in off.lines if line.width == 1.6]


def test_carried_uvs_colour_the_wedges_and_keep_spot_s_seams():
    from viewer.scenes.simplify_input import file_uvs, with_corner_attributes

    g = _build(mesh="spot", attributes="uv")
    mesh = g.source.mesh
    values, index = file_uvs("spot", 0.0)
    _, both = with_corner_attributes("spot", 0.0, "qem", mesh.n_faces, "uniform", ("uv",))
    carried, carried_index = both["uv"]
    # one drawn vertex per wedge, more than the mesh's vertices (seams), each at its vertex
    assert len(g.positions) == len(carried) > mesh.n_vertices
    np.testing.assert_array_equal(g.positions, mesh.positions[g.source.vertex_of])
    assert g.colors.shape == (len(carried), 3) and "wedges" in g.info["attributes"]
    # a vertex with two wedges shows two colours: the seam is not averaged away
    split = np.bincount(g.source.vertex_of, minlength=mesh.n_vertices) > 1
    v = int(np.flatnonzero(split)[0])
    assert len(np.unique(g.colors[g.source.vertex_of == v], axis=0)) >= 2
    # and the colours are the carried uvs, scaled to the file's range
    lo, hi = carried.min(axis=0), carried.max(axis=0)
    np.testing.assert_allclose(g.colors[:, :2], (carried - lo) / (hi - lo))
    assert np.all(carried >= values.min(axis=0) - 1e-12) and np.all(carried <= values.max(axis=0) + 1e-12)
    # facet normals split per corner; the original beside gets colours too
    for extra in ({"normals": "facet"}, {"original": "beside"}, {"normals": "facet", "original": "beside"}):
        h = _build(mesh="spot", attributes="uv", error=False, **extra)
        assert len(h.colors) == len(h.positions) == len(h.normals) == len(h.source.vertex_of)


@pytest.mark.parametrize("extra, message", [
    (["--set", "simplify.method=clustering"], "clustering does not; valid here: off"),
    (["--set", "simplify.mesh=bunny"], "no v/vt"),
    (["--set", "simplify.mesh=cube"], "'cube' is built in and has no texture coordinates; valid here: off"),
])
def test_carried_uvs_refuse_what_they_cannot_show_in_one_line(capsys, tmp_path, extra, message):
    code, _, err = run(capsys, "render", "simplify", "--set", "simplify.attributes=uv", "--set", "simplify.mesh=spot",
                       *extra, "--size", "32x32", "--out", str(tmp_path / "x.png"))
    line = one_error_line(err)
    assert code == 2 and message in line and "simplify.attributes=uv" in line, line


def test_carried_uvs_are_seen_in_the_picture(capsys, tmp_path):
    from PIL import Image

    pictures = {}
    for value in ("off", "uv"):
        out = tmp_path / f"{value}.png"
        code, _, err = run(capsys, "render", "simplify", "--set", "simplify.mesh=spot", "--set",
                           f"simplify.attributes={value}", "--set", "simplify.error=false", "--size", "96x96",
                           "--out", str(out))
        assert code == 0, err
        pictures[value] = np.asarray(Image.open(out).convert("RGB")).astype(int)
    # the plain result is one warm material on a grey background: nowhere much greener than red;
    # the uv colouring (u red, v green) has whole charts that are
    green = {k: np.mean(p[..., 1] > p[..., 0] + 30) for k, p in pictures.items()}
    assert green["off"] == 0 and green["uv"] > 0.02


def test_the_planes_weighting_is_a_setting_of_qem_only():
    """simplify.weighting: uniform planes (the default) or area-weighted ones give different QEM
    levels (each its own progressive mesh); Melax has no planes, so it ignores the setting."""
    base = Settings.default("simplify").with_values("simplify", mesh="spot", error=False)
    build = lambda s: SimplifyScene().build(s.params).source.get_mesh()  # noqa: E731
    uniform, area = build(base), build(base.with_values("simplify", weighting="area"))
    assert uniform.n_faces == area.n_faces and not np.array_equal(uniform.positions, area.positions)
    melax = base.with_values("simplify", method="melax")
    assert np.array_equal(build(melax).positions, build(melax.with_values("simplify", weighting="area")).positions)
    from viewer.params import specs

    spec = next(s for s in specs(type(base.params)) if s.name == "weighting")
    assert spec.applies(base.params) and not spec.applies(melax.params)  # the panel shows it for QEM
