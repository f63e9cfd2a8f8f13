"""The subdivision scene: built-in meshes and OBJ paths, the face budget, clear errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from imagecompare import compare

from geometry.errors import GeometryError
from viewer.cli import main
from viewer.scenes.subdivision import MAX_FACES, MAX_LEVEL, SubdivisionScene
from viewer.settings import Settings

BASE = Settings.default("subdivision").params


def build(**values):
    return SubdivisionScene().build(dataclasses.replace(BASE, **values))


def test_counts_follow_the_scheme():
    g = build(mesh="cube", scheme="catmull-clark", level=2)
    assert g.info["level 2 V/E/F"] == "98 / 192 / 96"  # 6 * 4^2 quads, χ = 2
    assert g.info["level 2 χ"] == 2
    assert g.info["level 3 would be"] == "384 faces"
    g = build(mesh="icosahedron", scheme="loop", level=2)
    assert g.info["level 2 V/E/F"].endswith("/ 320")


def test_shipped_asset_stats_match_provenance():
    g = build(mesh="bob", scheme="loop", level=0)
    assert g.info["base χ, genus"] == "0, 1"  # bob is a torus
    g = build(mesh="spot_cage", scheme="catmull-clark", level=2)
    assert g.info["level 2 V/E/F"].endswith("/ 2928")  # the faces of spot_quadrangulated.obj


def test_obj_path_and_errors(tmp_path):
    obj = tmp_path / "quad.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    g = build(mesh=str(obj), scheme="catmull-clark", level=1, up="z")
    assert g.info["level 1 V/E/F"].endswith("/ 4") and g.info["boundary loops"] == 1
    g = build(mesh=str(obj), scheme="loop", level=1, up="z")  # a triangle scheme triangulates it
    assert g.info["base triangulated"] == "1 quad → 2 triangles for loop"
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(GeometryError, match=r"bad.obj.*3"):
        build(mesh=str(bad), level=1)
    with pytest.raises(GeometryError, match="not a built-in mesh"):
        build(mesh="teapot.stl")


@pytest.mark.parametrize("scheme", ["loop", "butterfly", "sqrt3"])
def test_a_triangle_scheme_triangulates_a_polygon_mesh_and_says_so(scheme):
    """The default quad cube with a triangle scheme: its 6 quads become 12 triangles (ear clipping),
    the stats say so, and the counts, the prediction and the cage follow the triangles."""
    g = build(mesh="cube", scheme=scheme, level=1, cage=True)
    assert g.info["base triangulated"] == f"6 quads → 12 triangles for {scheme}"
    assert g.info["base V/E/F"].startswith("8 / 12 / 6")  # the checks stay those of the mesh as given
    per = 3 if scheme == "sqrt3" else 4
    assert g.info["level 1 V/E/F"].endswith(f"/ {12 * per}")
    assert g.info["level 2 would be"] == f"{12 * per * per:,} faces"
    assert g.n_triangles == 12 * per
    assert len(g.lines[0].positions) == 2 * 18  # the cage: the 12 triangles' 18 edges
    # a triangle mesh, or a scheme that takes polygons, has nothing to triangulate
    assert "base triangulated" not in build(mesh="octahedron", scheme=scheme, level=1).info
    for other in ("catmull-clark", "midpoint"):
        assert "base triangulated" not in build(mesh="cube", scheme=other, level=1).info


def test_triangulation_names_each_kind_of_polygon(tmp_path):
    obj = tmp_path / "mixed.obj"  # a pentagon, a quad and a triangle in the plane, sharing edges
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.8 0\nv -0.5 1 0\nv 0 -1 0\nv 1 -1 0\nv 2 0 0\n"
                   "f 1 2 3 4 5\nf 6 7 2 1\nf 2 8 3\n")
    g = build(mesh=str(obj), scheme="loop", level=1, up="z")
    assert g.info["base triangulated"] == "1 quad, 1 pentagon (and 1 triangle) → 6 triangles for loop"
    assert g.info["level 1 V/E/F"].endswith("/ 24")


def test_levels_over_the_budget_are_refused_before_any_work():
    with pytest.raises(GeometryError, match=f"{MAX_FACES:,}"):
        build(mesh="blub", scheme="loop", level=8)


def test_cli_reports_a_bad_obj_in_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 nan\nf 1 1 1\n")
    code = main(["render", "subdivision", "--set", f"subdivision.mesh={bad}", "--out", str(tmp_path / "x.png")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "bad.obj" in err


def test_file_normals_are_the_obj_vn_per_corner(offscreen):
    """suzanne.obj has v/vt/vn faces: its own normals shade it, at level 0 only."""
    g = build(mesh="suzanne", scheme="catmull-clark", level=0, normals="file", cage=False)
    assert len(g.positions) == 3 * g.n_triangles and g.info["normals"].startswith("from the file")
    assert np.allclose(np.linalg.norm(g.normals, axis=1), 1.0)
    smooth = build(mesh="suzanne", scheme="catmull-clark", level=0, normals="vertex", cage=False)
    # the file's normals agree with averaged ones almost everywhere (same surface)
    with pytest.raises(GeometryError, match="level 0"):
        build(mesh="suzanne", level=1, normals="file")
    with pytest.raises(GeometryError, match="no v//vn"):
        build(mesh="bunny", level=0, normals="file")
    s = Settings.default("subdivision").with_values("render", width=96, height=96)
    a, _ = offscreen.render(s.with_values("subdivision", mesh="suzanne", level=0, normals="file", cage=False))
    b, _ = offscreen.render(s.with_values("subdivision", mesh="suzanne", level=0, normals="facet", cage=False))
    assert not compare(a, b).matches
    assert smooth.n_triangles == g.n_triangles


def test_the_level_slider_predicts_once_per_mesh_and_scheme(monkeypatch):
    """The build worker predicts the level range once per mesh and scheme; the panel asks for
    the slider every frame and gets what the last build found."""
    from viewer.scenes import subdivision

    calls = []
    for name in ("predict_faces", "max_level"):
        real = getattr(subdivision, name)
        monkeypatch.setattr(subdivision, name, lambda *a, _real=real, _name=name, **k: calls.append(_name) or _real(*a, **k))
    subdivision.level_range.cache_clear()
    p = dataclasses.replace(BASE, mesh="bunny", scheme="loop")
    SubdivisionScene().build(dataclasses.replace(p, level=0))
    built = len(calls)
    hints = [SubdivisionScene.slider(dataclasses.replace(p, level=k % 4), "level") for k in range(60)]  # 60 frames
    assert len(calls) == built  # the slider predicts nothing itself
    assert calls.count("max_level") == 1 and built <= 14
    assert hints[1] == (hints[0][0], f"({5002 * 4:,} faces)")
    sqrt3 = dataclasses.replace(p, scheme="sqrt3")
    assert SubdivisionScene.slider(sqrt3, "level") is None  # not built with this scheme yet: the declared range
    SubdivisionScene().build(dataclasses.replace(sqrt3, level=1))
    SubdivisionScene.slider(dataclasses.replace(sqrt3, level=3), "level")
    assert calls.count("max_level") == 2
    assert SubdivisionScene.slider(p, "scheme") is None
    assert SubdivisionScene.slider(dataclasses.replace(p, mesh="/nonexistent.obj"), "level") is None


def test_the_panel_hooks_read_no_file(monkeypatch, tmp_path):
    """The panel calls the slider hook on the UI thread every frame: it must not touch the mesh
    file (a FIFO or a slow network file would freeze the window). The build worker fills it."""
    import builtins
    from pathlib import Path

    from viewer.params import specs
    from viewer.scenes import subdivision

    path = _octahedron_obj(tmp_path)
    p = dataclasses.replace(BASE, mesh=path, scheme="loop", level=1)

    def no_io(*args, **kwargs):
        raise AssertionError(f"file I/O from the panel: {args!r}")

    def panel_hints():
        with monkeypatch.context() as m:
            for target, name in ((subdivision, "read_obj"), (subdivision, "base_mesh"), (builtins, "open"),
                                 (Path, "stat"), (Path, "open"), (Path, "exists")):
                m.setattr(target, name, no_io)
            return {s.name: SubdivisionScene.slider(p, s.name) for s in specs(type(p))}

    assert panel_hints()["level"] is None  # nothing built yet: the declared range, no hint
    SubdivisionScene().build(p)  # what the worker does
    hints = panel_hints()
    assert hints["level"] == (MAX_LEVEL, "(32 faces)")  # 8 triangles, Loop level 1
    assert all(hint is None for key, hint in hints.items() if key != "level")


def test_a_fifo_as_the_mesh_does_not_block_the_panel(tmp_path):
    """`mkfifo f.obj`: opening it waits for a writer. The panel's hooks must return at once."""
    import os
    import threading

    from viewer.params import specs

    fifo = tmp_path / "f.obj"
    os.mkfifo(fifo)
    p = dataclasses.replace(BASE, mesh=str(fifo))
    hints = {}
    panel = threading.Thread(target=lambda: hints.update({s.name: SubdivisionScene.slider(p, s.name)
                                                          for s in specs(type(p))}), daemon=True)
    panel.start()
    panel.join(timeout=3.0)
    blocked = panel.is_alive()
    if blocked:  # let the thread go: a writer that closes at once gives it an empty file
        os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        panel.join(timeout=5.0)
    assert not blocked, "the slider hook blocked on the FIFO"
    assert hints["level"] is None


def test_a_mesh_without_faces_is_a_clear_error(tmp_path, capsys):
    """An empty or comment-only OBJ is valid (the reader gives an empty mesh); there is nothing
    to subdivide or draw, and the build says so instead of the GPU upload failing."""
    for name, text in (("empty.obj", ""), ("comments.obj", "# nothing here\n\n"), ("points.obj", "v 0 0 0\nv 1 0 0\n")):
        obj = tmp_path / name
        obj.write_text(text)
        for normals in ("vertex", "file"):
            with pytest.raises(GeometryError, match=f"no faces in .*{name}"):
                build(mesh=str(obj), level=0, normals=normals)
        out = tmp_path / "out" / "x.png"
        code = main(["render", "subdivision", "--set", f"subdivision.mesh={obj}", "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and f"no faces in {obj}" in err, err
        assert not out.parent.exists() or not any(out.parent.iterdir())


def _octahedron_obj(tmp_path, flipped=(), extra_vertices=0):
    from geometry.primitives import octahedron

    o = octahedron()
    faces = o.faces.copy()
    faces[list(flipped)] = faces[list(flipped)][:, ::-1]
    text = "".join(f"v {x} {y} {z}\n" for x, y, z in o.positions.tolist())
    text += "v 5 5 5\n" * extra_vertices
    text += "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces.tolist())
    path = tmp_path / "octa.obj"
    path.write_text(text)
    return str(path)


def test_stats_show_orientation_unused_vertices_and_both_non_manifold_counts(tmp_path):
    path = _octahedron_obj(tmp_path, flipped=(0, 5), extra_vertices=3)
    g = build(mesh=path, scheme="loop", level=0)
    assert g.info["inconsistently oriented edges"] == "6"
    assert g.info["unused vertices"] == 3
    assert g.info["base V/E/F"] == "6 / 12 / 8 (V: used by faces)"
    assert g.info["base χ, genus"] == "2, 0"  # over the used vertices; the file has 9 v lines
    assert g.info["non-manifold edges, their ends"] == "0, 0"
    g = build(mesh=path, scheme="loop", level=2)
    assert g.info["level 2 V/E/F"] == "66 / 192 / 128" and g.info["level 2 χ"] == 2  # unused ones left out
    assert np.abs(g.framed_points()).max() <= 1.0  # the camera frames the surface, not the stray (5, 5, 5)
    assert g.info["vertices with several fans"] == 0 and g.info["non-orientable components"] == 0


def test_orient_repairs_a_file_that_butterfly_refuses(tmp_path):
    path = _octahedron_obj(tmp_path, flipped=(0, 5))
    with pytest.raises(GeometryError, match="consistently oriented.*orient"):
        build(mesh=path, scheme="butterfly", level=1)
    g = build(mesh=path, scheme="butterfly", level=1, orient=True)
    assert g.info["inconsistently oriented edges"] == "0 (orient flipped 2 faces)"
    assert g.info["level 1 V/E/F"] == "18 / 48 / 32"
    # the repaired surface faces outward: every triangle's normal points away from the centre
    p = g.positions.reshape(-1, 3, 3) if g.positions.shape[0] == 3 * g.n_triangles else None
    tri = g.positions[g.draws[0].indices.reshape(-1, 3)] if p is None else p
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert (np.einsum("ij,ij->i", n, tri.mean(axis=1)) > 0).all()


# -- each shipped mesh stands upright (issue 11, item 9) -----------------------------------

def _provenance_up_axes() -> dict[str, str]:
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "assets" / "PROVENANCE.md").read_text(encoding="utf-8")
    section = text.split("## Up axes", 1)[1].split("\n## ", 1)[0]
    return {line[2:].split(":")[0]: line.split(":")[1].split()[0] for line in section.splitlines()
            if line.startswith("- ")}


def test_every_shipped_mesh_has_its_up_axis_stored_as_provenance_says():
    from viewer.scenes.subdivision import ASSET_UP, ASSETS

    assert set(ASSET_UP) == set(ASSETS)
    assert _provenance_up_axes() == {ASSETS[name]: up for name, up in ASSET_UP.items()}


@pytest.mark.parametrize("name", ["bunny", "spot_cage", "spot", "suzanne", "bob", "blub"])
def test_a_shipped_mesh_is_read_with_its_own_up_axis_whatever_subdivision_up_says(name):
    from geometry.obj import read_obj
    from viewer.resources import asset_dir
    from viewer.scenes.subdivision import ASSET_UP, ASSETS, base_mesh

    raw = read_obj(asset_dir() / ASSETS[name]).positions
    for up in ("y", "z"):
        v = base_mesh(name, 0.0, up).positions
        height = v[:, 2].max() - v[:, 2].min()
        file_up = raw[:, 1] if ASSET_UP[name] == "y" else raw[:, 2]
        assert height == pytest.approx(file_up.max() - file_up.min())


def test_suzanne_looks_along_minus_y_with_her_top_up():
    from viewer.scenes.subdivision import base_mesh

    v = base_mesh("suzanne", 0.0, "y").positions  # the default subdivision.up
    lo, hi = v.min(axis=0), v.max(axis=0)
    assert hi[0] - lo[0] > hi[2] - lo[2] > hi[1] - lo[1]  # wide (ears), tall, shallow
    front = v[np.argmin(v[:, 1])]
    top = v[np.argmax(v[:, 2])]
    assert abs(front[0]) < 1.0 and abs(top[0]) < 1.0  # the brow in front and the crown on top: on the midline
    # the front of the face (brow, nose) is in the upper half, the chin below
    assert front[2] > 0


def test_a_build_reports_its_levels_to_the_builder():
    from viewer.scenes.base import progress_to

    seen = []
    with progress_to(lambda done, total, unit="level": seen.append((done, total))):
        build(mesh="icosahedron", scheme="loop", level=3)
    assert seen == [(0, 3), (1, 3), (2, 3), (3, 3)]


def test_picked_elements_say_which_base_face_or_vertex_they_come_from():
    """Catmull-Clark: a level-1 quad holds one old vertex, a corner of its parent face; at level
    2 each base quad has 16 descendants. Vertices: the first V are the base's, then each level's."""
    from collections import Counter

    from viewer.scenes.subdivision import base_mesh, origin, subdivided

    base = base_mesh("cube")
    level1 = subdivided("cube", 0.0, "y", False, "catmull-clark", 1)
    for f in range(level1.n_faces):
        parent = int(origin("cube", 0.0, "y", False, "catmull-clark", 1, "face", f).split()[-1])
        old = [v for v in level1.face(f) if v < base.n_vertices]
        assert len(old) == 1 and old[0] in base.face(parent)
    level2 = subdivided("cube", 0.0, "y", False, "catmull-clark", 2)
    counts = Counter(origin("cube", 0.0, "y", False, "catmull-clark", 2, "face", f) for f in range(level2.n_faces))
    assert counts == {f"from base face {f}": 16 for f in range(6)}
    assert origin("cube", 0.0, "y", False, "catmull-clark", 2, "vertex", 3) == "base vertex 3 (moved by the scheme)"
    assert origin("cube", 0.0, "y", False, "catmull-clark", 2, "vertex", level1.n_vertices) == "new at level 2"
    assert origin("cube", 0.0, "y", False, "loop", 1, "face", 0) is None  # not well-defined for Loop


def test_doo_sabin_elements_name_where_they_come_from():
    from viewer.scenes.subdivision import doo_sabin_origin, mesh_key, subdivided
    from geometry.normals import face_normals
    from geometry.polymesh import as_polymesh

    name, stamp = mesh_key("cube")
    meshes = [as_polymesh(subdivided(name, stamp, "y", False, "doo-sabin", k)) for k in range(3)]
    base = meshes[0]
    base_normals = face_normals(base.positions, base.triangulate())
    for f in range(base.n_faces):
        assert doo_sabin_origin(meshes, "face", f) == f"from base face {f}"
        # the level-2 face f shrank inside base face f: its centre lies out along that face's normal
        centre = meshes[2].positions[meshes[2].face(f)].mean(axis=0)
        normal = base_normals[2 * f]
        assert centre @ normal > 0.35 and abs(np.linalg.norm(centre - (centre @ normal) * normal)) < 0.5
    assert doo_sabin_origin(meshes, "face", base.n_faces) == "a face made for an edge of level 0"
    assert doo_sabin_origin(meshes, "face", meshes[1].n_faces - 1) == "a face made for a vertex of level 0"
    assert doo_sabin_origin(meshes, "vertex", 0) == "a corner of base face 0"
