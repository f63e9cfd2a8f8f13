"""The window's session without a window: actions, build requests and previews, errors and
notes, screenshot naming and what it saves. No GL context, no display."""

from __future__ import annotations

import json
import subprocess
import sys
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from viewer.actions import Action, ActionKind
from viewer.scenes import SCENES
from viewer.session import PREVIEW_S, BuildRequest, Session
from viewer.settings import CameraParams, Settings

REPO = Path(__file__).resolve().parents[1]


class Clock:
    def __init__(self, t: float = 100.0):
        self.t = t

    def __call__(self) -> float:
        return self.t


def session(scene: str = "sphere", **kwargs) -> Session:
    return Session(Settings.default(scene), **kwargs)


def test_the_session_imports_no_gl_window_or_imgui():
    code = ("import sys, viewer.session, viewer.view2d, viewer.actions; "
            "bad = [m for m in ('moderngl', 'glfw', 'imgui_bundle', 'moderngl_window') if m in sys.modules]; "
            "print(bad); raise SystemExit(1 if bad else 0)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_a_value_is_validated_and_a_bad_one_changes_nothing():
    s = session()
    assert s.set_value("sphere", "latitudes", 7) and s.settings.params.latitudes == 7
    assert not s.set_value("sphere", "latitudes", 9999)
    assert s.settings.params.latitudes == 7
    assert "sphere.latitudes" in s.status.error and "[1, 256]" in s.status.error
    assert s.set_value("display", "wireframe", True) and s.status.error is None
    assert not s.set_value("nosuch", "key", 1) and "unknown section" in s.status.error


def test_each_scene_keeps_its_own_parameters():
    s = session()
    s.set_value("sphere", "latitudes", 5)
    s.apply(Action(ActionKind.SCENE, value="terrain"))
    assert s.settings.scene == "terrain" and s.settings.params == SCENES["terrain"].Params()
    s.set_value("terrain", "seed", 9)
    s.apply(Action(ActionKind.SCENE, value="sphere"))
    assert s.settings.params.latitudes == 5
    s.select_scene("terrain")
    assert s.settings.params.seed == 9
    s.select_scene("teacup")
    assert s.settings.scene == "terrain" and "unknown scene 'teacup'" in s.status.error


def test_facet_toggle_goes_back_to_the_smooth_normals_it_left():
    s = session()
    s.set_value("sphere", "normals", "vertex")
    s.apply(Action(ActionKind.TOGGLE_FACET))
    assert s.settings.params.normals == "facet"
    s.apply(Action(ActionKind.TOGGLE_FACET))
    assert s.settings.params.normals == "vertex"
    s.select_scene("curve")  # no normals choice
    s.toggle_facet()
    assert "no facet/vertex normals choice" in s.status.error


def test_display_toggles_camera_and_panel():
    s = session()
    s.apply(Action(ActionKind.TOGGLE, key="wireframe"))
    s.apply(Action(ActionKind.TOGGLE, key="normal_vectors"))
    assert s.settings.display.wireframe and s.settings.display.normal_vectors
    s.set_camera(CameraParams(azimuth=10.0, distance=3.0))
    s.apply(Action(ActionKind.RESET_CAMERA))
    assert s.settings.camera == CameraParams()
    s.apply(Action(ActionKind.TOGGLE_PANEL))
    assert s.panel_visible is False


def _moved_camera(s: Session) -> Session:
    s.set_value("camera", "azimuth", 12.0)
    return s


# each kind: (scene, its action, what must hold after it); a new kind without a row fails below
ACTION_EFFECTS = {
    ActionKind.SET: ("curve", Action(ActionKind.SET, "display", "wireframe", True),
                     lambda s, n: s.settings.display.wireframe is True),
    ActionKind.SCENE: ("curve", Action(ActionKind.SCENE, value="terrain"), lambda s, n: s.settings.scene == "terrain"),
    ActionKind.TOGGLE: ("curve", Action(ActionKind.TOGGLE, key="normal_vectors"),
                        lambda s, n: s.settings.display.normal_vectors is True),
    ActionKind.TOGGLE_FACET: ("shapes", Action(ActionKind.TOGGLE_FACET),
                              lambda s, n: s.settings.params.normals != Settings.default("shapes").params.normals),
    ActionKind.RESET_CAMERA: ("sphere", Action(ActionKind.RESET_CAMERA), lambda s, n: s.settings.camera == CameraParams()),
    ActionKind.SCREENSHOT: ("sphere", Action(ActionKind.SCREENSHOT), lambda s, n: s.screenshot_requested),
    ActionKind.RANDOMIZE_SEED: ("terrain", Action(ActionKind.RANDOMIZE_SEED),
                                lambda s, n: s.status.error is None and s.settings.params.seed != n),
    ActionKind.ADD_POINT: ("curve", Action(ActionKind.ADD_POINT), lambda s, n: len(s.settings.params.points) == n + 1),
    ActionKind.REMOVE_POINT: ("curve", Action(ActionKind.REMOVE_POINT),
                              lambda s, n: len(s.settings.params.points) == n - 1),
    ActionKind.TOGGLE_PANEL: ("sphere", Action(ActionKind.TOGGLE_PANEL), lambda s, n: s.panel_visible is False),
    ActionKind.PRESET: ("curve", Action(ActionKind.PRESET, value="circle"),
                        lambda s, n: s.settings.params == Settings.preset("curve", "circle").params),
    ActionKind.TOGGLE_PICKING: ("shapes", Action(ActionKind.TOGGLE_PICKING), lambda s, n: s.inspect.on),
    ActionKind.PICK_KIND: ("shapes", Action(ActionKind.PICK_KIND, value="edge"), lambda s, n: s.inspect.kind == "edge"),
    ActionKind.EXPORT: ("shapes", Action(ActionKind.EXPORT), lambda s, n: s.export_requested),
    ActionKind.CLEAR_SELECTION: ("shapes", Action(ActionKind.CLEAR_SELECTION),
                                 lambda s, n: s.inspect.selected is None and s.inspect.hover is None),
    # a B-spline's "insert knot at t" (set up below): one more control point
    ActionKind.PRESS: ("curve", Action(ActionKind.PRESS, value="insert knot at t"),
                       lambda s, n: len(s.settings.params.points) == n + 1 and s.settings.params.knots == "custom"),
    # the guided tour's first step (viewer/lessons/sphere.md): its preset, the camera kept
    ActionKind.TOUR: ("sphere", Action(ActionKind.TOUR, value=+1),
                      lambda s, n: s.settings.params == Settings.preset("sphere", s.tour.steps("sphere")[0].preset).params
                      and s.settings.camera != CameraParams()),
    ActionKind.TOUR_END: ("sphere", Action(ActionKind.TOUR_END), lambda s, n: not s.tour.active),
    # a lesson question's setup: a preset, then --set assignments on top
    ActionKind.SETUP: ("sphere", Action(ActionKind.SETUP, value=("list", ("display.wireframe=true",))),
                       lambda s, n: s.settings.params == Settings.preset("sphere", "list").params
                       and s.settings.display.wireframe),
}


@pytest.mark.parametrize("kind", list(ActionKind), ids=lambda k: k.name)
def test_every_action_kind_is_applied(kind):
    assert kind in ACTION_EFFECTS, f"no check for {kind}"
    scene, action, holds = ACTION_EFFECTS[kind]
    s = _moved_camera(session(scene))
    if kind is ActionKind.CLEAR_SELECTION:
        s.inspect.selected = s.inspect.hover = "a pick"  # what the window would have picked
    if kind is ActionKind.PRESS:
        s.apply(Action(ActionKind.SET, "curve", "kind", "bspline"))  # the curve kind that has the button
    if kind is ActionKind.TOUR_END:
        s.tour.active = True  # on, as a first step turns it
    before = getattr(s.settings.params, "seed", None) if scene == "terrain" else len(getattr(s.settings.params, "points", ()))
    assert not holds(s, before)  # not already so: the check can fail
    s.apply(action)
    assert holds(s, before), f"{kind} did not do its job (error: {s.status.error})"


def test_points_are_added_removed_and_moved_through_the_scene():
    s = session("curve")
    n = len(s.settings.params.points)
    s.apply(Action(ActionKind.ADD_POINT))
    assert len(s.settings.params.points) == n + 1
    s.apply(Action(ActionKind.REMOVE_POINT))
    assert len(s.settings.params.points) == n
    s.move_handle(1, (0.25, -0.5))
    assert s.settings.params.points[1] == (0.25, -0.5)
    s.move_handle(1, (500.0, 0.0))  # outside the declared range: refused, shown
    assert s.settings.params.points[1] == (0.25, -0.5) and "curve.points" in s.status.error
    sphere = session()
    sphere.apply(Action(ActionKind.ADD_POINT))  # the protocol's default: nothing to add
    assert sphere.settings.params == SCENES["sphere"].Params() and sphere.status.error is None


def test_randomize_seed_uses_the_given_generator():
    a, b = (session("terrain", rng=np.random.default_rng(3)) for _ in range(2))
    a.apply(Action(ActionKind.RANDOMIZE_SEED))
    b.apply(Action(ActionKind.RANDOMIZE_SEED))
    assert a.settings.params.seed == b.settings.params.seed != SCENES["terrain"].Params().seed
    s = session()
    s.randomize_seed()
    assert "unknown key" in s.status.error and "seed" in s.status.error


def test_dropped_files():
    s = session()
    s.open_files(["/tmp/a.png", "/data/mesh.OBJ", "/data/other.obj"])
    assert s.settings.scene == "subdivision" and s.settings.params.mesh == "/data/mesh.OBJ"
    s.open_files(["/tmp/picture.png"])
    assert "only .obj files" in s.status.error


def test_build_requests_preview_while_a_slider_moves_then_the_full_grid():
    clock = Clock()
    s = Session(Settings.default("terrain").with_values("terrain", size=9), clock=clock)
    first = s.build_request()
    assert first == BuildRequest(s.key) and not first.preview  # the start is not a drag
    s.built(first)
    assert s.build_request() is None
    s.set_value("terrain", "roughness", 0.5)
    preview = s.build_request()
    assert preview.preview and preview.key[1].size == 7 and preview.key[1].roughness == 0.5
    s.built(preview)
    clock.t += PREVIEW_S / 2
    assert s.build_request() is None  # the preview is on screen and the values still move
    assert s.build_request(cached=lambda key: key == s.key) == BuildRequest(s.key)  # built before: no preview
    clock.t += PREVIEW_S
    full = s.build_request()
    assert full == BuildRequest(s.key) and full.key[1].size == 9
    s.built(full)
    assert s.build_request() is None


def test_scenes_without_a_preview_build_in_full_at_once():
    clock = Clock()
    s = session(clock=clock)
    s.built(s.build_request())
    s.set_value("sphere", "latitudes", 30)
    assert s.build_request() == BuildRequest(s.key)


def test_a_failed_build_goes_back_to_the_last_good_scene_and_keeps_the_camera():
    s = session()
    s.built(s.build_request())
    good = s.settings.params
    s.set_value("sphere", "latitudes", 40)
    s.set_camera(CameraParams(azimuth=12.0))
    s.build_failed("sphere: this build fails on purpose")
    assert s.settings.params == good and s.settings.camera.azimuth == 12.0
    assert s.status.error == "sphere: this build fails on purpose"
    assert s.build_request() is None  # what is on screen is what the settings say again


def test_a_scene_that_fails_from_the_start_is_not_built_again_every_frame():
    """No good scene to go back to (the window started on a bad file): the error stays and the
    same build is not asked for again each frame; setting a value again retries (a fixed file)."""
    s = session("subdivision")
    request = s.build_request()
    s.build_failed("subdivision.mesh: no faces in empty.obj")
    assert s.build_request() is None and "no faces" in s.status.error
    s.set_value("subdivision", "mesh", s.settings.params.mesh)  # the same value again: try again
    assert s.build_request() == request
    s.build_failed("subdivision.mesh: no faces in empty.obj")
    s.set_value("subdivision", "level", 1)
    assert s.build_request() == BuildRequest(s.key)


def test_samples_above_the_context_are_drawn_with_its_maximum_and_a_note():
    s = Session(Settings.default("sphere").with_values("render", samples=16), max_samples=4)
    assert s.samples == 4
    assert "render.samples=16" in s.status.note and "(4)" in s.status.note
    assert s.screenshot_settings(320, 200).render.samples == 4  # what the JSON records
    s.set_value("render", "samples", 2)
    assert s.samples == 2 and s.status.note is None
    assert Session(Settings.default("sphere")).status.note is None  # no limit known: none


def test_screenshot_is_requested_named_and_saved_with_its_settings(tmp_path):
    s = session(screenshot_dir=tmp_path / "shots")
    s.set_value("sphere", "latitudes", 6)
    assert not s.take_screenshot_request()
    s.apply(Action(ActionKind.SCREENSHOT))
    assert s.take_screenshot_request() and not s.take_screenshot_request()
    settings = s.screenshot_settings(120, 80)
    assert (settings.render.width, settings.render.height) == (120, 80)
    image = np.full((80, 120, 3), 200, np.uint8)
    path = s.save_screenshot(image, settings, now=datetime(2024, 5, 6, 7, 8, 9, 123456))
    assert path == tmp_path / "shots" / "tessera-sphere-20240506-070809-123.png"
    assert s.status.screenshot == str(path)
    assert Image.open(path).size == (120, 80)
    assert Settings.load(path.with_suffix(".json")) == settings
    assert json.loads(path.with_suffix(".json").read_text())["sphere"]["latitudes"] == 6


def test_an_unwritable_screenshot_folder_is_an_error_in_the_panel(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    s = session(screenshot_dir=blocker)
    assert s.save_screenshot(np.zeros((16, 16, 3), np.uint8), s.screenshot_settings(16, 16)) is None
    assert "cannot write" in s.status.error and s.status.screenshot is None


def test_a_screenshot_is_its_png_and_settings_or_neither(tmp_path):
    """The settings file cannot be written (a folder in its place): no PNG is left without it."""
    s = session(screenshot_dir=tmp_path)
    now = datetime(2024, 5, 6, 7, 8, 9, 123456)
    s.screenshot_path(now).with_suffix(".json").mkdir()
    assert s.save_screenshot(np.zeros((16, 16, 3), np.uint8), s.screenshot_settings(16, 16), now=now) is None
    assert "cannot write" in s.status.error and s.status.screenshot is None
    assert [p.name for p in tmp_path.iterdir()] == [s.screenshot_path(now).with_suffix(".json").name]


def test_a_view_too_small_to_save_is_an_error_in_the_panel():
    s = session()
    assert s.screenshot_settings(8, 300) is None
    assert "render.width" in s.status.error


# -- each scene keeps its own camera (issue 11, item 9) -------------------------------------

def test_each_scene_keeps_its_own_camera_and_a_new_one_starts_framed():
    s = session("shapes")
    side = CameraParams(azimuth=90.0, elevation=0.0, distance=2.0)
    s.set_camera(side)
    s.apply(Action(ActionKind.SCENE, value="terrain"))
    assert s.settings.camera == CameraParams()  # first time: framed on the terrain, not the cube's side view
    s.set_camera(CameraParams(azimuth=-10.0))
    s.set_value("camera", "fov", 60.0)  # a panel edit is the terrain's camera too
    s.apply(Action(ActionKind.SCENE, value="shapes"))
    assert s.settings.camera == side
    s.apply(Action(ActionKind.SCENE, value="terrain"))
    assert s.settings.camera == CameraParams(azimuth=-10.0, fov=60.0)
    s.apply(Action(ActionKind.RESET_CAMERA))
    s.apply(Action(ActionKind.SCENE, value="shapes"))
    assert s.settings.camera == side  # R resets the scene on screen only


def test_the_starting_camera_belongs_to_the_starting_scene():
    start = Settings.default("sphere").with_override("camera.azimuth=120")
    s = Session(start)
    s.select_scene("curve")
    assert s.settings.camera == CameraParams()
    s.select_scene("sphere")
    assert s.settings.camera.azimuth == 120.0


def test_a_scene_that_fails_to_build_goes_back_with_the_last_scenes_own_camera():
    s = session("sphere")
    s.built(s.build_request())
    s.set_camera(CameraParams(azimuth=77.0))
    s.select_scene("subdivision")
    s.set_value("subdivision", "mesh", "/nonexistent/x.obj")
    s.build_failed("subdivision.mesh: cannot read /nonexistent/x.obj")
    assert s.settings.scene == "sphere" and s.settings.camera.azimuth == 77.0


def test_escape_closes_a_popup_then_cancels_a_drag_and_only_then_quits():
    assert Session.escape(popup_open=True, dragging=True) == "close_popup"
    assert Session.escape(popup_open=False, dragging=True) == "cancel_drag"
    assert Session.escape(popup_open=False, dragging=False) == "quit"


# -- stats that do not mislead (issue 11, item 6) ---------------------------------------------

def test_the_frame_time_is_the_last_real_renders_not_the_still_images():
    from viewer.status import FrameClock

    clock = FrameClock()
    assert clock.tick(0.229, "fast") == pytest.approx(229.0)  # orbiting: single-sampled frames
    assert clock.tick(0.219, "fast") == pytest.approx(228.0)  # smoothed
    assert clock.tick(0.480, "refine") == pytest.approx(480.0)  # the still image's MSAA render, as it is
    for _ in range(50):  # re-showing the cached image (21 ms of blit and swap) changes nothing
        assert clock.tick(0.021, "cached") == pytest.approx(480.0)
    assert clock.tick(0.5, "") == pytest.approx(480.0)  # nothing drawn (no scene yet)


def test_files_that_opened_are_the_recent_files_most_recent_first(tmp_path):
    """The mesh chooser's recent files: a file enters once its full build is on screen (a path
    that fails to open never does), most recent first, each once, at most RECENT_FILES."""
    from viewer.session import RECENT_FILES

    s = session("subdivision", clock=Clock())
    s.built(s.build_request())
    assert s.status.recent_files == []  # built-in names are not files
    paths = [str(tmp_path / f"m{i}.obj") for i in range(RECENT_FILES + 2)]
    for p in paths:
        s.set_value("subdivision", "mesh", p)
        s._clock.t += 1.0
        s.built(s.build_request())
    assert s.status.recent_files == paths[::-1][:RECENT_FILES]
    s.set_value("subdivision", "mesh", paths[5])
    s._clock.t += 1.0
    s.built(s.build_request())
    assert s.status.recent_files[0] == paths[5] and s.status.recent_files.count(paths[5]) == 1
    s.set_value("subdivision", "mesh", str(tmp_path / "broken.obj"))
    s.build_failed("no faces in broken.obj")
    assert str(tmp_path / "broken.obj") not in s.status.recent_files


def test_a_preset_applies_as_the_gallery_shows_it():
    """The panel's preset combo: the scene's defaults with the preset's values; display keys the
    scene's presets set go back to their defaults unless this one sets them; the camera stays."""
    from viewer.scenes.subdivision import SubdivisionScene

    s = session("subdivision")
    s.set_value("subdivision", "orient", True)
    s.set_camera(CameraParams(azimuth=33.0))
    s.apply(Action(ActionKind.PRESET, value="bunny-loop"))
    assert s.settings.params == Settings.preset("subdivision", "bunny-loop").params
    assert s.settings.params.mesh == "bunny" and s.settings.params.orient is False
    assert s.settings.camera.azimuth == 33.0 and s.build_request() is not None
    assert "bunny-loop" in SubdivisionScene.presets and s.status.error is None

    s = session("sphere")
    s.apply(Action(ActionKind.PRESET, value="wireframe"))
    assert s.settings.display.wireframe is True
    s.apply(Action(ActionKind.PRESET, value="facet"))
    assert s.settings.params.normals == "facet" and s.settings.display.wireframe is False
    before = s.settings
    s.apply(Action(ActionKind.PRESET, value="no-such-preset"))
    assert s.settings == before and "no preset" in s.status.error and "wireframe" in s.status.error


def test_a_bad_pick_kind_changes_nothing_and_says_what_is_valid():
    s = session("shapes")
    s.apply(Action(ActionKind.PICK_KIND, value="corner"))
    assert s.inspect.kind == "face" and "face, vertex, edge" in s.status.error


def test_a_new_mesh_forgets_the_picked_elements():
    s = session("shapes")
    request = s.build_request(lambda key: False)
    s.built(request)
    s.inspect.selected = "a pick"
    s.built(request)  # the same mesh again: kept
    assert s.inspect.selected == "a pick"
    s.set_value("shapes", "shape", "icosahedron")
    s.built(s.build_request(lambda key: False))
    assert s.inspect.selected is None


def test_export_writes_the_mesh_on_screen_beside_the_screenshots(tmp_path):
    from geometry.obj import read_obj
    from viewer.scenes import SCENES

    s = Session(Settings.default("subdivision").with_values("subdivision", level=1), screenshot_dir=tmp_path)
    source = SCENES["subdivision"]().build(s.settings.params).source
    first, second = s.export(source), s.export(source)
    assert first.name == "cube-catmull-clark-1.obj" and second.name == "cube-catmull-clark-1-2.obj"
    back = read_obj(first).to_polymesh()
    assert back.n_faces == 24 and back.is_quads and s.status.screenshot == str(second)
    assert s.export(None) is None and "nothing to export" in s.status.error
