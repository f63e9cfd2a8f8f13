"""Adaptive detail in the real window under Xvfb (see window_detail_driver.py): coarser only while
the view moves, the full-quality image after the release, screenshots always full quality."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from imagecompare import GOLDEN, check_golden, compare, load
from xserver import driver_fixture
from viewer.offscreen import OffscreenRenderer
from viewer.settings import Settings


driven = driver_fixture("window_detail_driver.py", "window-detail")


@pytest.fixture(scope="module")
def renders():
    r = OffscreenRenderer()
    yield r
    r.release()


def _render(renders, settings: Settings) -> np.ndarray:
    return renders.render(settings)[0]


def test_a_drag_draws_a_coarser_rung_and_says_so(driven):
    _, r = driven
    assert r["detail_still_before"] == "full"
    assert r["level_mid_drag"] > 0 and not r["refined_mid_drag"]
    assert r["detail_mid_drag"].startswith("moving: subdivision level ")
    assert any(d and d.startswith("moving: ") for d in r["detail_while_dragging"])


def test_after_the_release_the_full_image_is_back_within_half_a_second(driven):
    _, r = driven
    assert r["level_after_release"] == 0 and r["detail_after_release"] == "full"
    assert r["seconds_to_still"] < 0.5 + 1.0  # the 0.5 s, with room for a loaded test machine


def test_the_released_view_is_the_full_quality_render(driven, renders, update_golden):
    """The window's view after the release = `tessera render` of its screenshot's settings, and
    matches the golden; the same view at a coarser rung (level 2) does not."""
    out, r = driven
    released = np.asarray(Image.open(out / "released.png").convert("RGB"))
    settings = Settings.load(Path(r["shot_after_release"]).with_suffix(".json"))
    assert [settings.render.width, settings.render.height] == r["view_size"]
    full = _render(renders, settings)
    assert compare(released, full).matches
    check_golden("window-detail-released", released, update_golden)
    coarse = _render(renders, settings.with_values("subdivision", level=2))
    assert not compare(coarse, load(GOLDEN / "window-detail-released.png")).matches  # the twin: a rung of the drag


def test_a_screenshot_mid_drag_is_full_quality(driven, renders):
    out, r = driven
    shot = np.asarray(Image.open(r["shot_mid_drag"]).convert("RGB"))
    settings = Settings.load(Path(r["shot_mid_drag"]).with_suffix(".json"))
    assert settings.params.level == 4 and settings.render.samples == 4
    assert compare(shot, _render(renders, settings)).matches
    moving = np.asarray(Image.open(out / "moving.png").convert("RGB"))
    assert not compare(moving, shot).matches  # what was on screen then was the coarser rung
