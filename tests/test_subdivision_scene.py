"""The subdivision scene: built-in meshes and OBJ paths, the face budget, clear errors."""

from __future__ import annotations

import dataclasses

import pytest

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
