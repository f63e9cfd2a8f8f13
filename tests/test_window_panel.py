"""The panel left in the window while it does not change, under Xvfb (window_panel_driver.py):
the back buffer's probe, the kept column equal to the copied one, and the column drawn again
after something else drew over it."""

from __future__ import annotations

import numpy as np

from xserver import driver_fixture


driven = driver_fixture("window_panel_driver.py", "window-panel")


def test_the_probe_sees_llvmpipe_keep_its_back_buffer_and_a_lost_one(driven):
    _, r = driven
    assert r["probe"] is True and r["keeps"] is True
    assert r["probe_lost"] is False  # a swap that loses the buffer is told apart


def test_an_unchanged_panel_is_kept_and_is_the_copied_one(driven):
    out, r = driven
    assert r["paths_still"][-3:] == ["kept"] * 3
    for name in ("", "shown_"):  # at first, and after the panel was hidden and shown again
        kept, copied = np.load(out / f"{name}kept.npy"), np.load(out / f"{name}copied.npy")
        assert kept.std() > 5  # a panel, not a blank column
        assert np.array_equal(kept, copied)


def test_a_column_drawn_over_is_drawn_again_once_the_cache_is_told(driven):
    _, r = driven
    path, red = r["painted_told_True"]
    assert path == "copied" and red == 0
    path, red = r["painted_told_False"]  # the twin: kept, nothing drawn, the paint stays
    assert path == "kept" and red > 10_000
