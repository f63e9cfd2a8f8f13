"""The real window under Xvfb, driven with real X input events (see window_driver.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from imagecompare import compare, load
from viewer.settings import Settings
from xserver import driver_fixture


driven = driver_fixture("window_driver.py", "window")


def test_panel_is_drawn(driven):
    _, r = driven
    assert r["panel_drawn"] > 10  # the panel region is not a flat color


def test_click_on_facet_checkbox_changes_parameter_and_image(driven):
    _, r = driven
    assert r["normals_after_click"] == "facet"
    assert r["click_view_change"] > 0.01


def test_w_toggles_wireframe(driven):
    _, r = driven
    assert r["wireframe_after_w"] is True
    assert r["w_view_change"] > 0.01


def test_drag_in_view_orbits(driven):
    _, r = driven
    assert r["azimuth_change"] == pytest.approx(-60 * 0.4, abs=3.0)


def test_resize_gives_frames_of_the_new_size(driven):
    _, r = driven
    assert r["resized_buffer"] == [800, 500] and r["resized_image"] == [800, 500]


def test_screenshot_writes_png_and_settings_that_reproduce_it(driven, offscreen):
    _, r = driven
    png = Path(r["screenshot"])
    assert png.exists() and png.with_suffix(".json").exists()
    settings = Settings.load(png.with_suffix(".json"))
    assert [settings.render.width, settings.render.height] == r["screenshot_view_size"]
    assert settings.params.normals == "facet" and settings.display.wireframe
    image, _ = offscreen.render(settings)  # what `tessera render --settings that.json` does
    result = compare(image, load(png))
    assert result.matches, f"{result.fraction:.2%} differ"


def test_bad_value_is_refused_with_a_message(driven):
    _, r = driven
    assert r["bad_value_applied"] is False
    assert "sphere.latitudes" in r["bad_value_error"] and "[1, 256]" in r["bad_value_error"]
    assert r["latitudes_after_bad_value"] == 6


def test_failing_build_keeps_last_good_scene(driven):
    _, r = driven
    assert "fails on purpose" in r["build_error"]
    assert r["latitudes_after_failed_build"] == 6
    assert r["failed_build_view_change"] < 0.001
    assert r["red_error_pixels"] > 50


def test_escape_quits(driven):
    _, r = driven
    assert r["closing_after_esc"] is True


def test_escape_closes_an_open_combo_first_then_cancels_a_drag(driven):
    _, r = driven
    assert r["combo_open_before_esc"] is True
    assert r["esc_with_combo"] == [False, False]  # the window stays; the combo is closed
    assert r["esc_during_drag"] == [False, True, True]  # stays; the camera back where the drag began


def test_each_scene_keeps_its_own_camera_in_the_window(driven):
    _, r = driven
    assert r["curve_camera_is_fresh"] is True  # not the sphere's orbited camera
    assert r["sphere_camera_kept"] == [True, True, True]


def test_curve_points_are_dragged_in_the_view_and_added_from_the_panel(driven):
    _, r = driven
    assert r["scene_after_3"] == "curve"
    assert r["moved_points"] == [2]  # only the grabbed point, and the camera stayed put
    assert r["moved_on_screen"] == pytest.approx([30, 20], abs=2.5)
    assert r["reframed_on_release"]
    assert r["points_after_add"] == 6


def test_terrain_previews_while_a_slider_moves(driven):
    _, r = driven
    assert r["terrain_grid_while_moving"] == "129 x 129"
    assert r["terrain_grid_at_rest"] == "513 x 513"


def test_a_dropped_obj_opens_in_the_subdivision_scene(driven):
    _, r = driven
    scene, mesh, counts = r["after_drop"]
    assert scene == "subdivision" and mesh.endswith("suzanne.obj")
    assert counts.startswith("507 /")  # suzanne: 507 vertices (assets/PROVENANCE.md)
    assert "only .obj files" in r["drop_error"]


def test_choosing_a_mesh_from_the_combo_changes_the_scene(driven):
    """The mesh chooser in the real window: click the combo, click "octahedron" in its popup;
    then a file opened before, from its recent files."""
    _, r = driven
    from viewer.scenes.subdivision import BUILT_IN

    assert {f"subdivision.mesh={name}" for name in BUILT_IN} <= set(r["mesh_combo_lists"])
    assert "subdivision.mesh.recent0" in r["mesh_combo_lists"]
    assert r["mesh_after_combo"] == "octahedron"
    assert r["mesh_combo_stats"].startswith("6 / 12 / 8")
    assert r["mesh_combo_view_change"] > 0.01
    assert r["recent_files"] and r["recent_files"][0].endswith(".obj")
    assert r["mesh_after_recent"] == r["recent_files"][0]


def test_a_slow_build_keeps_the_window_drawing_and_shows_progress(driven):
    _, r = driven
    assert r["slow_build_status"].startswith("building subdivision")
    # the build takes ~1.7 s; frames keep coming meanwhile (under 0.1 s here, loose for busy CI)
    assert r["slow_build_first_frame_s"] < 0.5
    assert r["slow_build_done"] and r["slow_build_frames"] > 3
    assert r["slow_build_longest_frame_s"] < 0.5


def test_wheel_zooms_right_drag_pans_double_click_reframes(driven):
    _, r = driven
    assert r["distance_after_wheel"] == pytest.approx(0.9**3)
    assert r["pan_after_right_drag"] < 0  # the scene follows the cursor to the right
    assert r["camera_after_double_click"] == [1.0, 0.0]


def test_samples_above_the_context_are_drawn_with_its_maximum_and_a_note(driven):
    """The window treats render.samples as `tessera render` does: a visible clamp with a note."""
    _, r = driven
    if r["max_samples"] >= 16:
        pytest.skip("this context has 16 samples")
    assert r["samples_drawn"] == max(n for n in (0, 1, 2, 4, 8, 16) if n <= r["max_samples"])
    assert "render.samples=16" in r["samples_note"] and f"({r['max_samples']})" in r["samples_note"]
    assert r["note_after_reset"] is None


def test_a_slow_mesh_file_or_a_fifo_does_not_freeze_the_window(driven):
    """The UI thread reads no file (the panel's level slider only asks what the build worker
    found), so frames go on while the worker waits on a file that takes 2 s to read, or on a
    FIFO (`mkfifo f.obj`: opening it waits for a writer)."""
    _, r = driven
    assert r["slow_file_longest_frame_s"] < 0.5 and r["slow_file_frames"] > 5
    assert r["slow_file_on_screen"].startswith("6 / 12 / 8")  # then it is on screen (an octahedron)
    assert r["fifo_longest_frame_s"] < 0.5 and r["fifo_frames"] > 5
    assert r["fifo_error"] and r["mesh_after_fifo"] == "bunny"  # an error, then the last good scene


def test_an_obj_without_faces_is_an_error_and_the_last_good_scene_stays(driven):
    _, r = driven
    assert "no faces in" in r["empty_obj_error"] and "empty.obj" in r["empty_obj_error"]
    assert r["mesh_after_empty_obj"] == "bunny"
    assert r["empty_obj_view_change"] < 0.001
    assert r["empty_obj_red_pixels"] > 50


def test_a_window_starting_on_an_obj_without_faces_says_so(driven):
    _, r = driven
    assert "no faces in" in r["start_empty_error"]
    assert "nothing to take a screenshot of" in r["start_empty_screenshot_error"]
    assert not r["start_empty_shots"]


def test_s_with_a_view_too_small_says_so_and_the_window_stays(driven):
    _, r = driven
    assert r["tiny_view"][0] < 16
    assert "render.width" in r["tiny_screenshot_error"] and "[16," in r["tiny_screenshot_error"]
    assert r["tiny_screenshot_new_files"] == [] and r["tiny_still_open"]


def test_s_before_the_first_build_is_done_says_there_is_nothing_to_save_yet(driven):
    _, r = driven
    assert not r["slow_start_mesh"] and r["slow_start_still_building"]
    assert "nothing to take a screenshot of yet" in r["slow_start_screenshot_error"]
    png = Path(r["slow_start_screenshot"])  # once the scene is on screen, S saves it
    assert png.exists() and png.with_suffix(".json").exists()


def test_stats_count_curves_and_gpu_patches(driven):
    _, r = driven
    curve = r["curve_stats"]
    assert curve["vertices"] >= r["curve_samples"] and curve["draw calls"] >= 2  # the curve + its overlays
    assert curve["indices"] == "none (drawn unindexed)" and curve["triangles"] == 0
    teapot, level = r["teapot_stats"], r["teapot_level"]
    assert teapot["vertices"] == 32 * (level + 1) ** 2 and teapot["triangles"] == 32 * 2 * level**2
    assert teapot["indices"] == "none (drawn unindexed)" and teapot["draw calls"] >= 1


def test_at_rest_the_frame_time_is_the_last_real_render_and_says_still_image(driven):
    _, r = driven
    (view, ms), (view_later, ms_later) = r["teapot_still"], r["teapot_still_later"]
    assert view.startswith("still image") and view_later == view
    assert ms > 0 and ms_later == ms  # 30 re-shown frames later: still the MSAA render's time
    assert r["teapot_moving_view"] is None


def test_the_panel_edge_resizes_and_the_width_is_remembered(driven):
    _, r = driven
    assert r["prefs_cursor_on_edge"] == 4 and r["prefs_cursor_in_view"] == 0  # imgui's resize_ew / arrow
    assert r["prefs_width_dragged"] == pytest.approx(r["prefs_width_before"] + 80, abs=3)
    assert r["prefs_file"]["panel_width"] == pytest.approx(r["prefs_width_dragged"], abs=0.5)
    assert r["prefs_width_next_run"] == pytest.approx(r["prefs_width_dragged"], abs=0.5)
    assert r["prefs_recent_next_run"][0].endswith("bunny.obj")
    # a damaged file: the defaults, and a note saying which file and that it is rewritten
    assert "window.json" in r["prefs_damaged_note"] and "rewritten" in r["prefs_damaged_note"]
    assert r["prefs_damaged_width"] == pytest.approx(r["prefs_width_before"], abs=0.5)


def test_a_click_selects_the_face_under_the_pointer_and_the_panel_names_it(driven, offscreen):
    from viewer.picking import pick_scene

    _, r = driven
    assert r["pick_hover_before_p"] is False and r["pick_on"] is True
    vw, vh, x, y = r["pick_view"]
    settings = Settings.default("shapes").with_values("shapes", shape="icosahedron") \
        .with_values("render", width=vw, height=vh)
    expected = pick_scene(offscreen, settings, x, y, "face")
    assert expected is not None
    assert r["pick_hover"] == expected.index  # hovering already names it
    assert r["pick_selected"] == ["face", expected.index]
    assert f"face {expected.index} (triangle)" in r["pick_panel_lines"]
    assert r["pick_marked_pixels"] > 50  # the selection's outline is drawn in the view
    assert r["pick_exported"] == ["icosahedron.obj"]  # the Export OBJ button


def test_dragging_the_lod_slider_shows_each_level_in_the_same_frame(driven):
    _, r = driven
    lods = [lod for lod, _ in r["lod_drag"]]
    assert len(set(lods)) >= 4  # the slider moved the level
    # the level the slider names, in that frame (a collapse removes two faces: an odd count shows
    # the level one face below it)
    same = sum(0 <= lod - faces <= 1 for lod, faces in r["lod_drag"])
    assert same >= len(r["lod_drag"]) - 1, r["lod_drag"]
