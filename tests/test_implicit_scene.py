"""The implicit scene (issue 18): the issue's commands, the raymarched surface and the marched mesh
covering the same pixels, the level-set slice, trees as JSON settings."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.implicit import example, to_dict
from test_cli import run
from viewer.scenes.implicit import ImplicitParams, ImplicitScene
from viewer.settings import Settings


@pytest.mark.parametrize("argv", [
    ["--set", "implicit.example=csg-classic", "--set", "implicit.view=raymarch"],
    ["--set", "implicit.example=blend", "--set", "implicit.blend=0.3", "--set", "implicit.view=mesh",
     "--set", "implicit.resolution=128"],
])
def test_the_issue_s_commands_work_verbatim(capsys, tmp_path, argv):
    out = tmp_path / "i.png"
    code, _, err = run(capsys, "render", "implicit", *argv, "--size", "96x96", "--out", str(out))
    assert code == 0, err
    assert out.exists()


def _coverage(offscreen, **values) -> np.ndarray:
    s = Settings.default("implicit").with_values("implicit", **values)
    s = s.with_values("render", width=160, height=160, samples=0).with_values("display", background="white")
    image, _ = offscreen.render(s)
    return (np.abs(image.astype(int) - 255).max(axis=-1) > 12)


@pytest.mark.parametrize("name", ["csg-classic", "blend", "torus"])
def test_sphere_tracing_and_marching_cover_the_same_pixels(offscreen, name):
    """The same tree drawn two ways: the shader's exact surface and the mesh of its zero set on a
    128³ grid differ only along the silhouette, by about a grid cell."""
    traced = _coverage(offscreen, example=name, view="raymarch")
    marched = _coverage(offscreen, example=name, view="mesh", resolution=128)
    assert traced.sum() > 2000
    assert (traced ^ marched).sum() / traced.sum() < 0.03


def test_the_slice_shows_f_and_its_zero_contour_on_the_surface():
    p = dataclasses.replace(ImplicitParams(), view="slice", resolution=96)
    g = ImplicitScene().build(p)
    contour = next(line for line in g.lines if line.label == "f = 0").positions
    node = example("csg-classic")
    from geometry.implicit import evaluate

    assert np.abs(evaluate(node, contour)).max() < 0.05  # the contour lies where f = 0
    assert np.allclose(contour[:, 2], 0.0)  # on the plane z = 0
    blue, red = g.colors[:, 2] > g.colors[:, 0] + 0.1, g.colors[:, 0] > g.colors[:, 2] + 0.1
    inside = evaluate(node, g.positions) < -0.05
    assert blue[inside].mean() > 0.95 and red[evaluate(node, g.positions) > 0.05].mean() > 0.95


def test_a_tree_given_as_json_is_the_same_surface_as_the_example():
    node = example("blend", blend=0.25)
    a = ImplicitScene().build(dataclasses.replace(ImplicitParams(), view="mesh", resolution=32, tree=json.dumps(to_dict(node))))
    b = ImplicitScene().build(dataclasses.replace(ImplicitParams(), view="mesh", resolution=32, example="blend", blend=0.25))
    assert np.array_equal(a.positions, b.positions)


@pytest.mark.parametrize("tree, words", [
    ("{not json", "implicit.tree: not JSON"),
    ('{"type": "blob"}', "implicit.tree:"),
])
def test_bad_trees_say_what_is_wrong(tree, words):
    with pytest.raises(GeometryError, match=words):
        ImplicitScene().build(dataclasses.replace(ImplicitParams(), tree=tree))


def test_dual_contouring_covers_the_traced_pixels_too(offscreen):
    """implicit.mesher=dual-contouring: the same silhouette as sphere tracing, within 3 % at 64³
    (marching needs 128³ for that), and the scene says which mesher made the mesh."""
    traced = _coverage(offscreen, example="csg-classic", view="raymarch")
    contoured = _coverage(offscreen, example="csg-classic", view="mesh", mesher="dual-contouring", resolution=64)
    assert (traced ^ contoured).sum() / traced.sum() < 0.03
    g = ImplicitScene().build(dataclasses.replace(ImplicitParams(), view="mesh", mesher="dual-contouring", resolution=24))
    assert g.info["mesher"].startswith("dual contouring") and g.info["χ, genus"] == "-8, 5"
