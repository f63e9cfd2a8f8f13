"""The sampling scene (issue 18), built directly: counts, splat overlays, the three methods' coverage
in the stats, caching, bad values; and the issue's command with the scene registered for the test."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from geometry.errors import GeometryError
from viewer.scenes.sampling import COLORS, GROUPS, SamplingParams, SamplingScene, samples


def build(**values):
    return SamplingScene().build(dataclasses.replace(SamplingParams(), **values))


@pytest.mark.parametrize("method", ["uniform", "poisson", "farthest"])
@pytest.mark.parametrize("color", COLORS)
def test_splats_count_and_groups(method, color):
    g = build(method=method, color=color, count=800)
    assert all(line.mode == "points" and not line.show_hidden for line in g.lines)
    assert sum(len(line.positions) for line in g.lines) == 800
    assert len(g.lines) == (1 if color == "none" else GROUPS)
    assert len({line.label for line in g.lines}) == len(g.lines) and all(line.label for line in g.lines)
    if color != "none":
        assert len({line.color for line in g.lines}) == len(g.lines)


def test_order_groups_follow_the_order():
    g = build(method="farthest", color="order", count=1000)
    assert [len(line.positions) for line in g.lines] == [200] * 5
    assert [ln.label for ln in g.lines[:2]] == ["order 1–200", "order 201–400"]
    # FPS's first fifth already spans the mesh: its box is nearly the whole samples' box
    first, everything = g.lines[0].positions, np.concatenate([ln.positions for ln in g.lines])
    assert (np.ptp(first, axis=0) > 0.9 * np.ptp(everything, axis=0)).all()


def test_stats_compare_the_three_methods():
    g = build(method="farthest", count=2000)
    for key in ("covering radius", "min spacing", "samples", "uniform: cover / spacing",
                "poisson: cover / spacing", "farthest: cover / spacing"):
        assert key in g.info, key
    header, rows = g.table
    cover = {r[0]: float(r[1]) for r in rows}
    spacing = {r[0]: float(r[2]) for r in rows}
    assert rows[0][0] == "farthest"
    assert cover["farthest"] < cover["poisson"] < cover["uniform"]
    assert spacing["uniform"] < spacing["poisson"] and spacing["uniform"] < spacing["farthest"]


def test_show_mesh_draws_it_faintly_or_not_at_all():
    g = build(show_mesh=True)
    assert g.n_triangles > 0 and g.colors is not None and g.colors.min() > 0.85
    g = build(show_mesh=False)
    assert g.n_triangles == 0 and len(g.framed_points()) > 0


def test_display_changes_reuse_the_samples():
    build(count=1500, seed=3)
    misses = samples.cache_info().misses
    for color in COLORS:
        build(count=1500, seed=3, color=color, splat=9.0, show_mesh=False)
    assert samples.cache_info().misses == misses
    build(count=1500, seed=4)
    assert samples.cache_info().misses > misses


def test_seed_changes_the_samples_but_not_their_number():
    a, b = build(method="uniform", seed=1, color="none"), build(method="uniform", seed=2, color="none")
    assert len(a.lines[0].positions) == len(b.lines[0].positions)
    assert not np.array_equal(a.lines[0].positions, b.lines[0].positions)


@pytest.mark.parametrize("values, words", [
    ({"method": "random"}, "sampling.method"),
    ({"color": "rainbow"}, "sampling.color"),
    ({"count": 1}, "sampling.count"),
    ({"count": 10**6}, "sampling.count"),
    ({"seed": -1}, "sampling.seed"),
    ({"splat": 0.0}, "sampling.splat"),
    ({"mesh": "nosuchmesh.txt"}, "nosuchmesh"),
])
def test_bad_values_give_clear_errors(values, words):
    with pytest.raises(GeometryError, match=words):
        build(**values)


def test_presets_build():
    for name, preset in SamplingScene.presets.items():
        g = build(**preset.get("sampling", {}))
        assert g.lines, name


def test_the_issue_s_command_once_registered(capsys, tmp_path, monkeypatch):
    from test_cli import run
    from viewer.scenes import SCENES

    monkeypatch.setitem(SCENES, "sampling", SamplingScene)
    out = tmp_path / "fps.png"
    code, _, err = run(capsys, "render", "sampling", "--set", "sampling.mesh=bunny", "--set",
                       "sampling.method=farthest", "--set", "sampling.count=2000", "--size", "96x96",
                       "--out", str(out))
    assert code == 0, err
    assert out.exists()
    code, _, err = run(capsys, "render", "sampling", "--set", "sampling.method=nearest", "--size", "96x96",
                       "--out", str(tmp_path / "bad.png"))
    assert code == 2 and "sampling.method" in err
