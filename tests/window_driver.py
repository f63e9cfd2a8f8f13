"""Drives the real tessera window under an X server with real input events (xdotool).

Run by tests/test_window.py in its own process (the window's GLX context and the tests' EGL
context stay apart):  python tests/window_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json and the framebuffers it read as PNGs.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import glfw
import numpy as np
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from geometry.errors import GeometryError  # noqa: E402
from viewer.app import App, open_window  # noqa: E402
from viewer.scenes.sphere import SphereScene  # noqa: E402
from viewer.settings import Settings  # noqa: E402

OUT = Path(sys.argv[1])
results: dict = {}


def xdo(*args: str) -> None:
    subprocess.run(["xdotool", *args], check=True, timeout=20)


def frames(app: App, n: int = 4) -> None:
    app.run(frames=n)


def settle(app: App) -> None:
    """Frames until no scene build is pending on the worker thread and the 3D view has its
    final, multisampled image (see progressive.py)."""
    for _ in range(2000):
        if app.view.refined and not app.builder.pending:
            return
        frames(app, 1)
    raise RuntimeError("the view never settled")


def grab(app: App, name: str) -> np.ndarray:
    settle(app)
    w, h = app.window.buffer_size
    app.frame()  # draw into the back buffer and read it before the swap
    data = app.ctx.screen.read(viewport=(0, 0, w, h), components=3, alignment=1)
    image = np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1]
    Image.fromarray(image).save(OUT / f"{name}.png")
    app.window.swap_buffers()
    return image


def view_of(app: App, image: np.ndarray) -> np.ndarray:
    x, _, w, _ = app.view_viewport()
    return image[:, x : x + w]


def changed_fraction(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > 16).mean())


def click(app: App, key: str) -> None:
    """Move the real pointer to the middle-left of a widget (its imgui item rectangle) and click."""
    (x0, y0), (x1, y1) = app.panel.item_rects[key]
    wx, wy = glfw.get_window_pos(app.window._window)
    xdo("mousemove", str(int(wx + x0 + 8)), str(int(wy + (y0 + y1) / 2)))
    frames(app, 3)
    xdo("mousedown", "1")
    frames(app, 3)
    xdo("mouseup", "1")
    frames(app, 4)


window = open_window((960, 640), vsync=False)
app = App(window, Settings.default("sphere").with_values("sphere", latitudes=6, longitudes=10), OUT / "shots")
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
panel = failed[:, : app.view_viewport()[0]].astype(int)
results["red_error_pixels"] = int(((panel[..., 0] > 200) & (panel[..., 1] < 100) & (panel[..., 2] < 100)).sum())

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
xdo("mousemove", str(wx + 700), str(wy + 300))
xdo("key", "3")
frames(app, 4)
results["scene_after_3"] = app.session.settings.scene
before_points = app.session.settings.params.points
sx, sy = app.view2d().to_window(np.array(before_points))[2]
wx, wy = glfw.get_window_pos(window._window)
xdo("mousemove", str(int(wx + sx)), str(int(wy + sy)))
frames(app, 2)
xdo("mousedown", "1")
frames(app, 2)
xdo("mousemove_relative", "--", "30", "20")
frames(app, 3)
xdo("mouseup", "1")
frames(app, 3)
after_points = app.session.settings.params.points
moved = np.array(after_points) - np.array(before_points)
results["moved_points"] = [int(i) for i in np.flatnonzero(np.abs(moved).sum(axis=1) > 1e-9)]
results["moved_on_screen"] = (app.view2d().to_window(np.array(after_points))[2] - (sx, sy)).tolist()
results["camera_after_point_drag"] = [app.session.settings.camera.azimuth, app.session.settings.camera.pan_x]
click(app, "curve.add_point")
results["points_after_add"] = len(app.session.settings.params.points)
grab(app, "curve")

# 8. terrain: while a slider moves, a 513^2 grid is previewed at 257^2, then built in full
app.session.select_scene("terrain")
frames(app, 2)
app.session.set_value("terrain", "size", 9)
frames(app, 1)
results["terrain_grid_while_moving"] = app.mesh.stats["grid"]
import time  # noqa: E402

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

# 11. Esc quits
xdo("key", "Escape")
frames(app, 3)
results["closing_after_esc"] = bool(window.is_closing)
app.release()
(OUT / "results.json").write_text(json.dumps(results, indent=2))
