"""The terrain scene: layouts, colors, water, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from imagecompare import compare
from viewer.errors import SettingsError
from viewer.scenes.terrain import TerrainScene
from viewer.settings import Settings


def terrain(**values) -> Settings:
    s = Settings.default("terrain").with_values("render", width=160, height=160)
    return s.with_values("terrain", **values).with_values("camera", elevation=35.0, distance=0.8)


def test_strips_draw_the_same_terrain_as_the_list(offscreen):
    a, sa = offscreen.render(terrain(size=5, layout="list"))
    b, sb = offscreen.render(terrain(size=5, layout="strips"))
    assert compare(a, b).matches
    assert sb["draw calls"] == 32 + 1 and sa["draw calls"] == 1 + 1  # rows of strips (+ the water quad)
    assert sb["triangles"] == sa["triangles"] == 2 * 32 * 32 + 2


def test_same_settings_same_bytes_and_highest_point_at_height():
    p = Settings.default("terrain").params
    g1, g2 = TerrainScene().build(p), TerrainScene().build(p)
    assert np.array_equal(g1.positions, g2.positions) and np.array_equal(g1.colors, g2.colors)
    z = g1.positions[:-4, 2]  # without the water quad
    assert np.abs(z).max() == pytest.approx(p.height)


def test_colors_follow_height_and_water():
    import dataclasses

    p = dataclasses.replace(Settings.default("terrain").params, size=6)
    g = TerrainScene().build(p)
    z, c = g.positions[:-4, 2], g.colors[:-4]
    under = z < p.water_level * p.height
    water = np.asarray(p.water_color)
    # under water the ground is tinted towards the water color; the highest ground is not green
    assert np.linalg.norm(c[under] - water, axis=1).mean() < np.linalg.norm(c[~under] - water, axis=1).mean()
    top = z > 0.8 * p.height
    assert (c[top, 1] < c[top, 0] + 0.15).all()


def test_out_of_range_parameters_name_the_key():
    with pytest.raises(SettingsError, match=r"terrain.size.*\[4, 10\]"):
        Settings.default("terrain").with_override("terrain.size=11")
    with pytest.raises(SettingsError, match=r"terrain.octaves"):
        Settings.default("terrain").with_override("terrain.octaves=-1")
