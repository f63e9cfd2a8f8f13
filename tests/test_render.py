"""Renderer behaviour that must hold whatever the goldens say."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.primitives import uv_sphere
from imagecompare import compare
from viewer.errors import SettingsError
from viewer.settings import Settings


def sphere(**values) -> Settings:
    s = Settings.default("sphere").with_values("render", width=192, height=192)
    return s.with_values("sphere", **values)


@pytest.mark.parametrize("normals", ["exact", "facet", "vertex"])
def test_strips_and_fans_draw_the_same_surface_as_the_list(offscreen, normals):
    strips, _ = offscreen.render(sphere(latitudes=7, longitudes=11, layout="strips", normals=normals))
    listed, _ = offscreen.render(sphere(latitudes=7, longitudes=11, layout="list", normals=normals))
    result = compare(strips, listed)
    assert result.matches, f"{result.fraction:.2%} differ"


def test_facet_from_derivatives_matches_split_vertices(offscreen):
    """Strips get facet shading in the fragment shader; lists split vertices. Same picture."""
    a, sa = offscreen.render(sphere(latitudes=5, longitudes=9, layout="strips", normals="facet"))
    b, sb = offscreen.render(sphere(latitudes=5, longitudes=9, layout="list", normals="facet"))
    assert compare(a, b).matches
    assert sb["vertices"] == 3 * sb["triangles"] and sa["vertices"] == 5 * 9 + 2


@pytest.mark.parametrize("m, n", [(1, 3), (6, 10), (12, 24)])
def test_stats_report_strip_fan_and_list_counts(offscreen, m, n):
    _, stats = offscreen.render(sphere(latitudes=m, longitudes=n).with_values("render", width=32, height=32))
    mesh = uv_sphere(m, n)
    assert stats["vertices"] == m * n + 2
    assert stats["triangles"] == 2 * m * n
    assert stats["draw calls"] == (m - 1) + 2
    assert stats["indices"] == stats["strip + fan indices"] == (m - 1) * 2 * (n + 1) + 2 * (n + 2)
    assert stats["list indices"] == 6 * m * n == 3 * mesh.to_trimesh().n_faces


def test_msaa_smooths_edges(offscreen):
    s = Settings.default("shapes").with_values("render", width=128, height=128)
    aliased, _ = offscreen.render(s.with_values("render", samples=0))
    smooth, _ = offscreen.render(s.with_values("render", samples=4))
    # only edge pixels change: some, but few
    changed = (np.abs(aliased.astype(int) - smooth.astype(int)).max(axis=-1) > 8).mean()
    assert 0.002 < changed < 0.2


def test_samples_beyond_the_context_are_clamped_with_a_note(offscreen):
    """fit() clamps to the context's maximum and says so; drawing unfitted settings stays an error."""
    top = offscreen.ctx.max_samples
    too_many = next((n for n in (2, 4, 8, 16) if n > top), None)
    if too_many is None:
        pytest.skip("this context supports 16 samples")
    asked = sphere().with_values("render", width=64, height=64, samples=too_many)
    fitted, note = offscreen.fit(asked)
    assert fitted.render.samples == max(n for n in (0, 1, 2, 4, 8, 16) if n <= top)
    assert f"render.samples={too_many}" in note and f"({top})" in note
    image, _ = offscreen.render(fitted)
    same, _ = offscreen.render(asked.with_values("render", samples=fitted.render.samples))
    assert np.array_equal(image, same)
    with pytest.raises(SettingsError, match=f"render.samples={too_many}"):
        offscreen.render(asked)
    assert offscreen.fit(fitted) == (fitted, None)


def test_background_and_color_settings_reach_the_pixels(offscreen):
    s = Settings.default("shapes").with_values("render", width=64, height=64, samples=0)
    white, _ = offscreen.render(s.with_values("display", background="white"))
    black, _ = offscreen.render(s.with_values("display", background="black"))
    assert tuple(white[0, 0]) == (255, 255, 255) and tuple(black[0, 0]) == (0, 0, 0)
    red, _ = offscreen.render(s.with_values("display", background="black", color=(1.0, 0.0, 0.0)))
    center = red[32, 32].astype(int)
    assert center[0] > 100 and center[1] < 40 and center[2] < 40


def test_each_strip_gets_its_own_color(offscreen):
    """With strip colors on, a band between two latitude circles is one color and neighbours differ."""
    s = sphere(latitudes=4, longitudes=64, normals="exact").with_values("display", strip_colors=True, background="black")
    s = s.with_values("camera", elevation=0.0).with_values("render", samples=0)
    img, _ = offscreen.render(s)
    column = img[:, 96].astype(int)
    column = column[column.sum(axis=1) > 0]
    hues = {tuple(np.round(c / max(c.max(), 1), 1)) for c in column}  # brightness-normalised colors
    assert len(hues) >= 4  # 3 strips + 2 fans, most of them seen from the side


def test_renders_are_deterministic(offscreen):
    a, _ = offscreen.render(sphere(normals="facet").with_values("display", wireframe=True))
    b, _ = offscreen.render(sphere(normals="facet").with_values("display", wireframe=True))
    assert np.array_equal(a, b)
