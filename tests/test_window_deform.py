"""The deform scene's picked ARAP regions in the real window under Xvfb (see window_deform_driver.py)."""

from __future__ import annotations

import numpy as np

from xserver import driver_fixture


driven = driver_fixture("window_deform_driver.py", "window-deform")


def test_a_click_with_pick_handle_adds_a_handle_region_around_the_vertex_under_the_pointer(driven):
    _, r = driven
    assert r["found_handle_point"]
    assert r["handles_after_click"] == f"{r['handle_vertex']}:0.15"
    assert "picked regions" in r["stats_after_click"]
    assert r["mesh_moved"] > 1e-3  # the new handle moves where the far end did not


def test_a_click_with_pick_fixed_adds_a_fixed_region_and_the_solver_holds_it(driven):
    _, r = driven
    assert r["found_fixed_point"]
    assert r["fixed_after_click"] == f"{r['fixed_vertex']}:0.15"
    assert r["fixed_vertex"] in r["solver_fixed"] and r["handle_vertex"] in r["solver_handles"]
    assert r["fixed_kept"] is not None and r["fixed_kept"] <= 1e-9
    assert r["camera_kept"]
    assert not np.isin(r["solver_fixed"], r["solver_handles"]).any()


def test_the_panel_button_clears_the_picked_regions(driven):
    _, r = driven
    assert r["button_shown"]
    assert r["after_clear"] == ["", ""]
    assert "the preset's ends" in r["stats_after_clear"]
