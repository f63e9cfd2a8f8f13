"""Drives the real tessera window under an X server with real input events (xdotool).

Run by tests/test_window.py in its own process (the window's GLX context and the tests' EGL
context stay apart):  python tests/window_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json and the framebuffers it read as PNGs.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import json
import os
import sys
import threading
import time
from pathlib import Path

import glfw
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from geometry.errors import GeometryError  # noqa: E402
from viewer.app import App, open_window  # noqa: E402
from viewer.scenes import subdivision  # noqa: E402
from viewer.scenes.sphere import SphereScene  # noqa: E402
from viewer.settings import Settings  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import window_driver_tools as tools  # noqa: E402
from window_driver_tools import changed_fraction, click, frames, settle, until, view_of, wait_for_build, xdo  # noqa: E402,F401

OUT = Path(sys.argv[1])
HERE_ASSETS = Path(__file__).resolve().parents[1] / "assets"
results: dict = {}


def grab(app: App, name: str) -> np.ndarray:
    return tools.grab(app, OUT, name)


def red_pixels(app: App, image: np.ndarray) -> int:
    """Pixels of the panel in the error color (an error shown in red)."""
    panel = image[:, : app.view_viewport()[0]].astype(int)
    return int(((panel[..., 0] > 200) & (panel[..., 1] < 100) & (panel[..., 2] < 100)).sum())


def timed_frames(app: App, seconds: float) -> list[float]:
    """Frames for `seconds`; how long each took."""
    times, end = [], time.perf_counter() + seconds
    while time.perf_counter() < end:
        t1 = time.perf_counter()
        frames(app, 1)
        times.append(time.perf_counter() - t1)
    return times


def unblock(fifo: Path, after_s: float, for_s: float) -> None:
    """From `after_s` on, for `for_s`, whoever waits on the FIFO (the worker; the UI thread too
    before the fix) gets an empty file: a writer that opens and closes at once (ENXIO: nobody
    is reading)."""
    time.sleep(after_s)
    deadline = time.monotonic() + for_s
    while time.monotonic() < deadline:
        try:
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        except OSError as exc:
            if exc.errno != errno.ENXIO:
                raise
        time.sleep(0.05)


# The X server resets when its last client leaves, and a window opened during the reset fails
# ("X11: Failed to open display"): this connection stays open while windows come and go.
X_CONNECTION = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6").XOpenDisplay(None)

window = open_window((960, 640), vsync=False)
app = App(window, Settings.default("sphere").with_values("sphere", latitudes=6, longitudes=10), OUT / "shots")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
wid = str(glfw.get_x11_window(window._window))
frames(app, 6)
before = grab(app, "start")
results["panel_drawn"] = float(before[:, : int(app.view_viewport()[0])].std())

# 1. click the facet-normals checkbox found from imgui's item rectangle
click(app, "display.facet_normals")
results["normals_after_click"] = app.session.settings.params.normals
after_click = grab(app, "facet")
results["click_view_change"] = changed_fraction(view_of(app, before), view_of(app, after_click))

# 2. W toggles the wireframe (pointer over the 3D view, window focused)
wx, wy = glfw.get_window_pos(window._window)
xdo("mousemove", str(wx + 700), str(wy + 320))
xdo("windowfocus", "--sync", wid)
frames(app, 2)
xdo("key", "w")
frames(app, 4)
results["wireframe_after_w"] = app.session.settings.display.wireframe
after_w = grab(app, "wireframe")
results["w_view_change"] = changed_fraction(view_of(app, after_click), view_of(app, after_w))

# 3. a drag in the view orbits the camera; the panel did not take it
azimuth = app.session.settings.camera.azimuth
xdo("mousedown", "1")
frames(app, 2)
xdo("mousemove_relative", "--", "60", "0")
frames(app, 3)
xdo("mouseup", "1")
frames(app, 2)
results["azimuth_change"] = app.session.settings.camera.azimuth - azimuth

# 3b. the wheel zooms, a right-drag pans, a double-click re-frames
xdo("click", "--repeat", "3", "--delay", "30", "4")  # wheel up
frames(app, 3)
results["distance_after_wheel"] = app.session.settings.camera.distance
xdo("mousedown", "3")
frames(app, 2)
xdo("mousemove_relative", "--", "40", "0")
frames(app, 3)
xdo("mouseup", "3")
frames(app, 2)
results["pan_after_right_drag"] = app.session.settings.camera.pan_x
xdo("click", "--repeat", "2", "--delay", "80", "1")
frames(app, 3)
results["camera_after_double_click"] = [app.session.settings.camera.distance, app.session.settings.camera.pan_x]

# 4. resize through the X server
xdo("windowsize", "--sync", wid, "800", "500")
frames(app, 6)
resized = grab(app, "resized")
results["resized_buffer"] = list(window.buffer_size)
results["resized_image"] = list(resized.shape[1::-1])

# 5. the Screenshot button writes PNG + JSON
click(app, "screenshot")
results["screenshot"] = app.session.status.screenshot
results["screenshot_view_size"] = list(app.view_viewport()[2:])

# 6. bad input keeps the window alive and the last good scene on screen
good = grab(app, "good")
ok = app.session.set_value("sphere", "latitudes", 9999)
frames(app, 3)
results["bad_value_applied"] = ok
results["bad_value_error"] = app.session.status.error
results["latitudes_after_bad_value"] = app.session.settings.params.latitudes


def broken(self, params):
    raise GeometryError("sphere: this build fails on purpose (test)")


SphereScene.build = broken
app.session.set_value("sphere", "latitudes", 7)
frames(app, 3)
failed = grab(app, "failed-build")
results["build_error"] = app.session.status.error
results["latitudes_after_failed_build"] = app.session.settings.params.latitudes
results["failed_build_view_change"] = changed_fraction(view_of(app, good), view_of(app, failed))
results["red_error_pixels"] = red_pixels(app, failed)

# 6b. more MSAA samples than the context has: drawn with its maximum, and a note in the panel
results["max_samples"] = app.ctx.max_samples
app.session.set_value("render", "samples", 16)
frames(app, 3)
results["samples_note"] = app.session.status.note
results["samples_drawn"] = app.session.samples
app.session.set_value("render", "samples", 4)
frames(app, 2)
results["note_after_reset"] = app.session.status.note

# 7. the curve editor: key 3 selects it; a control point is dragged with the real pointer
sphere_camera = app.session.settings.camera  # orbited in 3.
xdo("mousemove", str(wx + 700), str(wy + 300))
xdo("key", "3")
frames(app, 4)
results["scene_after_3"] = app.session.settings.scene
results["curve_camera_is_fresh"] = app.session.settings.camera == type(sphere_camera)()
xdo("key", "2")  # back on the sphere: its own orbited camera, then on to the curve again
frames(app, 4)
results["sphere_camera_kept"] = [app.session.settings.scene == "sphere", app.session.settings.camera == sphere_camera,
                                 sphere_camera != type(sphere_camera)()]
xdo("key", "3")
frames(app, 4)
before_points = app.session.settings.params.points
sx, sy = app.view2d().to_window(np.array(before_points))[2]
wx, wy = glfw.get_window_pos(window._window)
xdo("mousemove", str(int(wx + sx)), str(int(wy + sy)))
frames(app, 2)
xdo("mousedown", "1")
frames(app, 2)
xdo("mousemove_relative", "--", "30", "20")
frames(app, 3)
# while the button is held the view keeps its framing, so the point stays under the pointer
dragged_points = app.session.settings.params.points
results["moved_on_screen"] = (app.view2d().to_window(np.array(dragged_points))[2] - (sx, sy)).tolist()
xdo("mouseup", "1")
frames(app, 3)
after_points = app.session.settings.params.points
moved = np.array(after_points) - np.array(before_points)
results["moved_points"] = [int(i) for i in np.flatnonzero(np.abs(moved).sum(axis=1) > 1e-9)]
# on release it frames the edited curve as a screenshot of these settings would
results["reframed_on_release"] = bool(np.allclose(app.mesh.center, app.mesh._own_frame[0])
                                      and np.allclose(app.mesh.half_extent, app.mesh._own_frame[2]))
results["camera_after_point_drag"] = [app.session.settings.camera.azimuth, app.session.settings.camera.pan_x]
click(app, "curve.add_point")
results["points_after_add"] = len(app.session.settings.params.points)
grab(app, "curve")
results["curve_stats"] = {k: app.session.status.stats.get(k) for k in ("vertices", "indices", "triangles", "draw calls")}
results["curve_samples"] = app.session.settings.params.samples

# 7b. the teapot's stats count what the GPU tessellates; at rest the frame time is the still image's
# MSAA render (not the blit that re-shows it) and the panel says a still image is shown
app.session.select_scene("teapot")
wait_for_build(app)
settle(app)
frames(app, 3)
results["teapot_stats"] = {k: app.session.status.stats.get(k) for k in ("vertices", "indices", "triangles", "draw calls")}
results["teapot_level"] = app.session.settings.params.tess_level
results["teapot_still"] = [app.session.status.stats.get("view"), app.session.status.frame_ms]
frames(app, 30)  # only the cached image is shown meanwhile
results["teapot_still_later"] = [app.session.status.stats.get("view"), app.session.status.frame_ms]
app.session.set_camera(app.session.settings.camera.__class__(azimuth=10.0))
frames(app, 2)
results["teapot_moving_view"] = app.session.status.stats.get("view")

# 8. terrain: while a slider moves, a 513^2 grid is previewed at 257^2, then built in full
app.session.select_scene("terrain")
frames(app, 2)
app.session.set_value("terrain", "size", 9)
frames(app, 1)
results["terrain_grid_while_moving"] = app.mesh.stats["grid"]
time.sleep(0.4)
for _ in range(500):  # the full build may finish on the worker thread a few frames later
    frames(app, 1)
    if app.mesh.stats["grid"] != "129 x 129":
        break
results["terrain_grid_at_rest"] = app.mesh.stats["grid"]

# 9. a dropped .obj opens in the subdivision scene (the glfw drop callback calls open_files)
suzanne = str(Path(__file__).resolve().parents[1] / "assets" / "suzanne.obj")
app.session.open_files([suzanne])
for _ in range(500):
    frames(app, 1)
    if "base V/E/F" in app.mesh.stats:
        break
results["after_drop"] = [app.session.settings.scene, app.session.settings.params.mesh, app.mesh.stats.get("base V/E/F")]
app.session.open_files(["/tmp/picture.png"])
results["drop_error"] = app.session.status.error

# 10. a slow build (bunny, Loop level 4: 1.28M triangles) runs in the background
app.session.set_value("subdivision", "mesh", "bunny")
app.session.set_value("subdivision", "scheme", "loop")
frames(app, 3)
app.session.set_value("subdivision", "level", 4)
t0 = time.perf_counter()
app.frame()
app.window.swap_buffers()
results["slow_build_first_frame_s"] = time.perf_counter() - t0
results["slow_build_status"] = app.session.status.building
frame_times, done = [], False
for _ in range(3000):
    t1 = time.perf_counter()
    frames(app, 1)
    frame_times.append(time.perf_counter() - t1)
    if "level 4 V/E/F" in app.mesh.stats:
        done = True
        break
results["slow_build_done"] = done
results["slow_build_frames"] = len(frame_times)
results["slow_build_longest_frame_s"] = max(frame_times[:-1] or [0.0])  # the last one uploads

# 11. the mesh file is slow to read (a network share) or a FIFO (`mkfifo f.obj`, opening it waits
# for a writer): the UI thread reads no file (the panel's level slider only asks what the build
# worker found), so frames keep coming while the worker waits
app.session.set_value("subdivision", "level", 1)  # a light scene to draw meanwhile
until(app, lambda: "level 1 V/E/F" in app.mesh.stats)
read_obj = subdivision.read_obj
slow_obj = OUT / "slow.obj"
slow_obj.write_text("v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"  # an octahedron
                    "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n")


def slow_read_obj(path, *args, **kwargs):
    if Path(path).name == "slow.obj":
        time.sleep(2.0)  # a file on a slow network share
    return read_obj(path, *args, **kwargs)


subdivision.read_obj = slow_read_obj
app.session.set_value("subdivision", "mesh", str(slow_obj))
frame_times = timed_frames(app, 1.0)
wait_for_build(app)
subdivision.read_obj = read_obj
results["slow_file_frames"] = len(frame_times)
results["slow_file_longest_frame_s"] = max(frame_times)
results["slow_file_on_screen"] = app.mesh.stats.get("base V/E/F")
app.session.set_value("subdivision", "mesh", "bunny")
wait_for_build(app)

fifo = OUT / "fifo.obj"
os.mkfifo(fifo)
writer = threading.Thread(target=unblock, args=(fifo, 2.0, 2.0), daemon=True)
writer.start()
app.session.set_value("subdivision", "mesh", str(fifo))
frame_times = timed_frames(app, 1.5)
results["fifo_frames"] = len(frame_times)
results["fifo_longest_frame_s"] = max(frame_times)
writer.join()  # by then the worker has an empty file, if it was not refused at once
wait_for_build(app)
results["fifo_error"] = app.session.status.error
results["mesh_after_fifo"] = app.session.settings.params.mesh

# 12. an OBJ without faces: "no faces in FILE" in red, the last good scene stays
empty = OUT / "empty.obj"
empty.write_text("# a comment, and no faces\n")
good = grab(app, "before-empty-obj")
app.session.set_value("subdivision", "mesh", str(empty))
wait_for_build(app)
failed = grab(app, "empty-obj")
results["empty_obj_error"] = app.session.status.error
results["mesh_after_empty_obj"] = app.session.settings.params.mesh
results["empty_obj_view_change"] = changed_fraction(view_of(app, good), view_of(app, failed))
results["empty_obj_red_pixels"] = red_pixels(app, failed)

# 12a. the mesh chooser: the combo lists the built-in meshes and the files opened before; choosing
# one with the real pointer changes the scene
before_combo = grab(app, "before-mesh-combo")
click(app, "subdivision.mesh")  # opens the combo's popup
results["mesh_combo_lists"] = sorted(k for k in app.panel.item_rects if k.startswith("subdivision.mesh"))
click(app, "subdivision.mesh=octahedron")
wait_for_build(app)
after_combo = grab(app, "mesh-combo-octahedron")
results["mesh_after_combo"] = app.session.settings.params.mesh
results["mesh_combo_stats"] = app.mesh.stats.get("base V/E/F")
results["mesh_combo_view_change"] = changed_fraction(view_of(app, before_combo), view_of(app, after_combo))
results["recent_files"] = list(app.session.status.recent_files)
click(app, "subdivision.mesh")
click(app, "subdivision.mesh.recent0")
wait_for_build(app)
results["mesh_after_recent"] = app.session.settings.params.mesh

# 12b. Esc closes an open combo first, then cancels a drag, and only then quits
click(app, "subdivision.scheme")  # opens the combo's popup
results["combo_open_before_esc"] = app._popup_open
xdo("key", "Escape")
frames(app, 4)
results["esc_with_combo"] = [bool(window.is_closing), app._popup_open]
vx, vy = glfw.get_window_pos(window._window)
xdo("mousemove", str(vx + 700), str(vy + 300))
frames(app, 2)
camera_before_drag = app.session.settings.camera
xdo("mousedown", "1")
frames(app, 2)
xdo("mousemove_relative", "--", "50", "0")
frames(app, 3)
moved_during_drag = app.session.settings.camera != camera_before_drag
xdo("key", "Escape")
frames(app, 2)
xdo("mousemove_relative", "--", "30", "0")  # the button is still down: the drag stays cancelled
frames(app, 3)
xdo("mouseup", "1")
frames(app, 2)
results["esc_during_drag"] = [bool(window.is_closing), moved_during_drag,
                              app.session.settings.camera == camera_before_drag]

# 13. S with a 3D view too small for render.width (the panel takes all of a 200 px window)
shots = OUT / "shots"
shots_before = sorted(shots.iterdir())
xdo("windowsize", "--sync", wid, "200", "200")
frames(app, 6)
results["tiny_view"] = list(app.view_viewport()[2:])
xdo("windowfocus", "--sync", wid)
frames(app, 2)
xdo("key", "s")
frames(app, 6)
results["tiny_screenshot_error"] = app.session.status.error
results["tiny_screenshot_new_files"] = [p.name for p in sorted(shots.iterdir()) if p not in shots_before]
results["tiny_still_open"] = not window.is_closing

# 14. Esc with nothing open quits
xdo("key", "Escape")
frames(app, 3)
results["closing_after_esc"] = bool(window.is_closing)
app.release()

# 15. a window that starts on an OBJ without faces: the error in the panel, nothing drawn, and S
# says there is nothing to save
window = open_window((640, 480), vsync=False)
app = App(window, Settings.default("subdivision").with_values("subdivision", mesh=str(empty)), OUT / "shots-empty")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
wid = str(glfw.get_x11_window(window._window))
frames(app, 4)
results["start_empty_error"] = app.session.status.error
xdo("windowfocus", "--sync", wid)
frames(app, 2)
xdo("key", "s")
frames(app, 4)
results["start_empty_screenshot_error"] = app.session.status.error
results["start_empty_shots"] = (OUT / "shots-empty").exists()
app.release()

# 16. S before the first, slow build is done (spot, Loop level 4: 1.5M triangles): nothing to save
# yet; once it is on screen S saves it
window = open_window((640, 480), vsync=False)
slow = Settings.default("subdivision").with_values("subdivision", mesh="spot", scheme="loop", level=4, cage=False)
app = App(window, slow, OUT / "shots-slow")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
wid = str(glfw.get_x11_window(window._window))
results["slow_start_mesh"] = app.mesh is not None
xdo("windowfocus", "--sync", wid)
xdo("key", "s")
frames(app, 4)
results["slow_start_screenshot_error"] = app.session.status.error
results["slow_start_still_building"] = app.builder.pending
until(app, lambda: app.mesh is not None)
xdo("key", "s")
frames(app, 4)
results["slow_start_screenshot"] = app.session.status.screenshot
app.release()
# 17. picking: P turns it on, hovering marks the face under the pointer, a click selects it and
# the panel shows its index; the answer is the offscreen pick of the same view at that pixel
window = open_window((900, 600), vsync=False)
cube = Settings.default("shapes").with_values("shapes", shape="icosahedron")
app = App(window, cube, OUT / "shots-pick")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
wid = str(glfw.get_x11_window(window._window))
xdo("windowfocus", "--sync", wid)
settle(app)
wx, wy = glfw.get_window_pos(window._window)
left, _, vw, vh = app.view_viewport()
px, py = left + vw // 2 + 17, vh // 2 - 23  # framebuffer pixels: a point on the mesh
xdo("mousemove", str(wx + px), str(wy + py))
frames(app, 2)
results["pick_hover_before_p"] = app.session.inspect.hover is not None
xdo("key", "p")
frames(app, 2)
xdo("mousemove_relative", "--", "1", "0")
xdo("mousemove_relative", "--", "-1", "0")
frames(app, 3)
results["pick_on"] = app.session.inspect.on
results["pick_hover"] = app.session.inspect.hover.index if app.session.inspect.hover else None
before = grab(app, "pick-hover")
xdo("click", "1")
frames(app, 4)
sel = app.session.inspect.selected
results["pick_selected"] = [sel.kind, sel.index] if sel else None
settle(app)
frames(app, 2)
results["pick_panel_lines"] = list(app.panel.inspect_text)
after = grab(app, "pick-selected")
results["pick_marked_pixels"] = int((np.abs(after.astype(int) - before.astype(int)).max(axis=-1) > 40).sum())
results["pick_view"] = [vw, vh, px - left, py]
click(app, "inspect.export")
results["pick_exported"] = sorted(p.name for p in (OUT / "shots-pick").glob("*.obj"))
app.release()

# 17a. the simplify scene's LOD slider: dragged with the real pointer, each frame shows the level
# the slider names (the progressive mesh is read, not recomputed)
window = open_window((1000, 700), vsync=False)
app = App(window, Settings.default("simplify"), OUT / "shots-lod")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
wid = str(glfw.get_x11_window(window._window))
xdo("windowfocus", "--sync", wid)
until(app, lambda: app.mesh is not None and not app.builder.pending)
frames(app, 4)
app.session.set_value("simplify", "lod", 2000)  # a level, so the slider shows its M0 ... Mn range
until(app, lambda: not app.builder.pending and app.mesh.source.mesh.n_faces == 2000)
frames(app, 4)
(x0, y0), (x1, y1) = app.panel.item_rects["simplify.lod"]
wx, wy = glfw.get_window_pos(window._window)
xdo("mousemove", str(int(wx + x0 + (x1 - x0) * 0.4)), str(int(wy + (y0 + y1) / 2)))
frames(app, 2)
xdo("mousedown", "1")
frames(app, 1)
same_frame = []
for step in range(6):
    xdo("mousemove_relative", "--", "12", "0")
    frames(app, 1)
    same_frame.append([app.session.settings.params.lod, app.mesh.source.mesh.n_faces])
xdo("mouseup", "1")
frames(app, 2)
results["lod_drag"] = same_frame
app.release()

# 17b. the panel's right edge: the pointer turns into a resize arrow there, a drag widens the panel,
# and the next run starts with that width and the files opened before (its own preferences folder)
os.environ["TESSERA_CONFIG_DIR"] = str(OUT / "prefs")
window = open_window((900, 600), vsync=False)
app = App(window, Settings.default("sphere"), OUT / "shots-prefs")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
wid = str(glfw.get_x11_window(window._window))
xdo("windowfocus", "--sync", wid)
frames(app, 4)
wx, wy = glfw.get_window_pos(window._window)
results["prefs_width_before"] = app.panel.width
edge = int(app.panel.width) - 2
xdo("mousemove", str(wx + edge), str(wy + 300))
frames(app, 2)
time.sleep(0.1)  # imgui shows the resize arrow once the pointer has rested on the edge for 0.04 s
frames(app, 3)
results["prefs_cursor_on_edge"] = int(app.cursor)
xdo("mousedown", "1")
frames(app, 2)
xdo("mousemove_relative", "--", "80", "0")
frames(app, 4)
xdo("mouseup", "1")
frames(app, 2)
xdo("mousemove", str(wx + 700), str(wy + 300))
frames(app, 3)
results["prefs_cursor_in_view"] = int(app.cursor)
results["prefs_width_dragged"] = app.panel.width
app.session.status.recent_files.insert(0, str(HERE_ASSETS / "bunny.obj"))
app.release()
results["prefs_file"] = json.loads((OUT / "prefs" / "window.json").read_text())
window = open_window((900, 600), vsync=False)
app = App(window, Settings.default("sphere"), OUT / "shots-prefs")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
frames(app, 2)
results["prefs_width_next_run"] = app.panel.width
results["prefs_recent_next_run"] = list(app.session.status.recent_files)
app.release()
(OUT / "prefs" / "window.json").write_text("{not json")
window = open_window((900, 600), vsync=False)
app = App(window, Settings.default("sphere"), OUT / "shots-prefs")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
frames(app, 2)
results["prefs_damaged_note"] = app.session.status.note
results["prefs_damaged_width"] = app.panel.width
app.release()

(OUT / "results.json").write_text(json.dumps(results, indent=2))
