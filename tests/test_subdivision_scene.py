"""The subdivision scene: built-in meshes and OBJ paths, the face budget, clear errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from imagecompare import compare

from geometry.errors import GeometryError
from viewer.cli import main
from viewer.scenes.subdivision import MAX_FACES, SubdivisionScene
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
    with pytest.raises(GeometryError, match="loop.*quad|face"):
        build(mesh=str(obj), scheme="loop", level=1)  # a triangle scheme refuses polygons, naming one
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(GeometryError, match=r"bad.obj.*3"):
        build(mesh=str(bad), level=1)
    with pytest.raises(GeometryError, match="not a built-in mesh"):
        build(mesh="teapot.stl")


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
