"""The scenegraph scene in the real window under Xvfb (see window_scenegraph_driver.py)."""

from __future__ import annotations

from xserver import driver_fixture


driven = driver_fixture("window_scenegraph_driver.py", "window-scenegraph")


def test_the_panel_lists_the_tree_and_a_row_selects_its_node(driven):
    _, r = driven
    assert any(row.endswith("/table1Trans/table1Rot/top1Trans") for row in r["tree_rows"])
    assert r["node_after_tree_click"].endswith("/lampArm")
    assert r["selected_view_change"] > 0.001  # its box and tint show in the view
    assert r["editor_shown"]


def test_the_node_editor_writes_the_edit_and_moves_the_node(driven):
    _, r = driven
    assert "lampArm: " in r["edits_after_drag"] and "r=" in r["edits_after_drag"]
    assert r["edited_view_change"] > 0.001


def test_a_click_in_the_view_selects_the_node_under_it(driven):
    _, r = driven
    assert r["found_top"]
    assert r["node_after_view_click"].endswith("/top1Trans")


def test_the_forest_reports_culled_nodes(driven):
    _, r = driven
    drawn, culled = (int(x.replace(",", "")) for x in r["forest_stats_culling"].split(" (")[0].split(" / "))
    assert culled > 0 and drawn > 0


def test_the_gizmo_moves_the_selected_node_and_not_the_camera(driven):
    _, r = driven
    assert r["gizmo_hovered"]
    assert r["gizmo_edit_changed"] and "lampArm: t=" in r["gizmo_edits"]
    assert r["gizmo_camera_kept"]


def test_play_animates_the_solar_system_and_stops(driven):
    _, r = driven
    before, after = r["solar_time"]
    assert after > before + 0.1  # about PLAY_SPEED x 1.5 s, less the slow frames
    stopped, later = r["solar_stopped"]
    assert later == stopped


def test_a_scene_s_chart_is_plotted_in_the_panel(driven):
    _, r = driven
    assert r["chart_plotted"]


def test_a_lattice_point_dragged_in_the_view_deforms_the_mesh(driven):
    _, r = driven
    assert r["deform_moved"].count(":") == 1  # one lattice point, by index: its new position
    assert r["deform_camera_kept"]  # a drag on a handle does not orbit
    assert r["deform_mesh_moved"] > 1e-3
