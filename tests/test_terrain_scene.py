"""The terrain scene: layouts, colors, water, determinism."""

from __future__ import annotations

import dataclasses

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


@pytest.mark.parametrize("algorithm", ["fbm", "ridged", "diamond-square", "square-square"])
def test_the_preview_colours_a_vertex_as_the_full_grid_does(algorithm):
    """The 129^2 preview keeps every 4th sample of the 513^2 grid: same place, same height, same
    colour (from the full grid's height range and slopes, not its own smoother ones)."""
    p = dataclasses.replace(Settings.default("terrain").params, algorithm=algorithm, size=9, water=False)
    q = TerrainScene.preview(p)
    assert q.size == 7 and q != p
    full, preview = TerrainScene().build(p), TerrainScene().build(q)
    assert preview.info["grid"] == "129 x 129"
    shared = np.arange(513 * 513).reshape(513, 513)[::4, ::4].ravel()
    assert np.array_equal(preview.positions, full.positions[shared])
    assert np.array_equal(preview.colors, full.colors[shared])
    # the histogram of the preview's colours is (nearly) the full grid's: no greener, snowier look
    assert np.abs(preview.colors.mean(axis=0) - full.colors.mean(axis=0)).max() < 0.01


def test_the_preview_colours_differ_from_its_own_coarse_slopes():
    """What the test above guards against: a 129^2 grid of its own is greener (flatter)."""
    p = dataclasses.replace(Settings.default("terrain").params, size=9, water=False)
    own = TerrainScene().build(dataclasses.replace(p, size=7))
    full = TerrainScene().build(p)
    assert own.colors[:, 1].mean() > full.colors[:, 1].mean() + 0.01


def test_small_grids_are_their_own_preview():
    p = dataclasses.replace(Settings.default("terrain").params, size=7)
    assert TerrainScene.preview(p) is p


@pytest.mark.parametrize("algorithm", ["diamond-square", "square-square", "fbm", "ridged"])
def test_two_tiles_share_their_edge_bit_for_bit(algorithm):
    """External consistency (Fournier, Fussell & Carpenter 1982): tile (1, 0), generated on its own,
    meets tile (0, 0) with the same heights and, through the apron, the same normals."""
    p = Settings.default("terrain").with_values("terrain", algorithm=algorithm, tiles=2, size=5).params
    g = TerrainScene().build(p)
    n = 33
    left, right = g.positions[: n * n].reshape(n, n, 3), g.positions[n * n: 2 * n * n].reshape(n, n, 3)
    assert np.array_equal(left[:, -1], right[:, 0])  # x = 0, every y: the same points
    normals_left, normals_right = g.normals[: n * n].reshape(n, n, 3), g.normals[n * n: 2 * n * n].reshape(n, n, 3)
    np.testing.assert_allclose(normals_left[:, -1], normals_right[:, 0], atol=1e-6)
    assert g.info["external consistency"] == "shared edge: max |Δh| = 0"
    assert right[0, 0, 0] == 0.0 and right[0, -1, 0] == pytest.approx(2.0)  # beside, not on top
    # one peak for both: the highest point of the pair, not of each tile, is at `height`
    assert np.abs(g.positions[: 2 * n * n, 2]).max() == pytest.approx(p.height, rel=1e-6)


def test_the_stats_measure_internal_consistency():
    """Diamond-square keeps its samples when the grid is refined; square-square moves them."""
    stats = {a: TerrainScene().build(Settings.default("terrain").with_values("terrain", algorithm=a, tiles=2,
                                                                            size=6).params).info
             for a in ("diamond-square", "square-square")}
    assert stats["diamond-square"]["internal consistency"].endswith("max |Δh| = 0 % of the range")
    moved = stats["square-square"]["internal consistency"]
    assert "max |Δh| = 0 %" not in moved and "mean" in moved


def test_both_tiles_are_scaled_by_one_peak():
    """One peak for the pair, as the shared edge needs: the tile holding the pair's highest point
    reaches `height`, the other stays below it (each scaled by its own peak, both would reach it
    and their shared edge would step)."""
    from geometry import terrain

    p = Settings.default("terrain").with_values("terrain", algorithm="fbm", tiles=2, size=5).params
    n = 33
    z = TerrainScene().build(p).positions[: 2 * n * n, 2].reshape(2, n * n)
    raw = [terrain.generate("fbm", 5, tile=(t, 0), H=p.roughness, seed=p.seed, octaves=p.octaves,
                            lacunarity=p.lacunarity, frequency=p.frequency) for t in (0, 1)]
    peaks = [float(np.abs(r).max()) for r in raw]
    assert peaks[0] != peaks[1]
    high = int(np.argmax(peaks))
    assert np.abs(z[high]).max() == pytest.approx(p.height, rel=1e-6)
    assert np.abs(z[1 - high]).max() == pytest.approx(p.height * peaks[1 - high] / peaks[high], rel=1e-5)
