"""Drives the scenegraph scene in the real window under an X server (xdotool): the tree in the
panel, a click in the view selecting a node, the node editor, and the forest's frame times with
and without culling.

Run by tests/test_window_scenegraph.py in its own process:
    python tests/window_scenegraph_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json and the framebuffers it read as PNGs.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import statistics
import sys
import time
from pathlib import Path

import glfw

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from viewer.actions import Action, ActionKind  # noqa: E402
from viewer.app import App, open_window  # noqa: E402
from viewer.settings import Settings  # noqa: E402
from window_driver_tools import (changed_fraction, click, drag, frames, grab, view_of, wait_for_build,  # noqa: E402
                                 window_points, xdo)

OUT = Path(sys.argv[1])
results: dict = {}
X_CONNECTION = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6").XOpenDisplay(None)

window = open_window((1100, 700), vsync=False)
app = App(window, Settings.default("scenegraph"), OUT / "shots")
app.panel.lesson.open_at_first = False  # the Learn section folded: the widgets this drives stay in view
frames(app, 6)
wait_for_build(app)
start = grab(app, OUT, "start")
results["tree_rows"] = sorted(k for k in app.panel.item_rects if k.startswith("tree:"))

# 1. a row of the tree selects its node
arm = next(k for k in results["tree_rows"] if k.endswith("/lampArm"))
click(app, arm, dx=40)  # the label, not the arrow (which folds the node)
wait_for_build(app)
results["node_after_tree_click"] = app.session.settings.params.node
selected = grab(app, OUT, "selected")
results["selected_view_change"] = changed_fraction(view_of(app, start), view_of(app, selected))
results["editor_shown"] = "node.rotate" in app.panel.item_rects

# 2. dragging the editor's rotate field edits the node's local transform
(x0, y0), (x1, y1) = app.panel.item_rects["node.rotate"]
wx, wy = glfw.get_window_pos(window._window)
field_y = str(int(wy + (y0 + y1) / 2))
third = (x1 - x0) / 3  # the field holds x, y, z: drag the y angle (the arm's joint)
xdo("mousemove", str(int(wx + x0 + third * 1.5)), field_y)
frames(app, 3)
xdo("mousedown", "1")
frames(app, 2)
for step in range(1, 9):
    xdo("mousemove", str(int(wx + x0 + third * 1.5 + 8 * step)), field_y)
    frames(app, 2)
xdo("mouseup", "1")
frames(app, 4)
wait_for_build(app)
results["edits_after_drag"] = app.session.settings.params.edits
edited = grab(app, OUT, "edited")
results["edited_view_change"] = changed_fraction(view_of(app, selected), view_of(app, edited))

# 3. the gizmo: a drag from the selected node's origin (ImGuizmo's move-in-the-view-plane handle)
# moves the node, and the camera stays where it was
import numpy as np  # noqa: E402

settings = app.session.settings
sx, sy, _ = window_points(app, app.mesh.tree["selected"]["world"][:3, 3])[0]
camera_before, edits_before = settings.camera, settings.params.edits
wx, wy = glfw.get_window_pos(window._window)
xdo("mousemove", str(int(wx + sx)), str(int(wy + sy)))
frames(app, 4)
results["gizmo_hovered"] = app.gizmo.captures_mouse()
drag(app, sx, sy, 6, -3)
wait_for_build(app)
results["gizmo_edits"] = app.session.settings.params.edits
results["gizmo_edit_changed"] = app.session.settings.params.edits != edits_before
results["gizmo_camera_kept"] = app.session.settings.camera == camera_before
grab(app, OUT, "gizmo")

# 4. with picking on, a click on the table top in the view selects the top's node
app.session.apply(Action(ActionKind.TOGGLE_PICKING))
frames(app, 2)
left, _, w, h = app.view_viewport()
scale = app._scale()
target = None
picked = app.picking.pick_at if hasattr(app, "picking") else None
for fy in (0.55, 0.5, 0.6, 0.45, 0.65):  # find a point of the view on the table top
    for fx in (0.5, 0.45, 0.55, 0.4, 0.6):
        x, y = (left + fx * w) / scale, fy * h / scale
        pick = picked(x, y) if picked else None
        if pick is not None and pick.field("node", "").endswith("top1Trans"):
            target = (x, y)
            break
    if target:
        break
results["found_top"] = target is not None
if target:
    xdo("mousemove", str(int(wx + target[0])), str(int(wy + target[1])))
    frames(app, 3)
    xdo("click", "1")
    frames(app, 4)
    wait_for_build(app)
results["node_after_view_click"] = app.session.settings.params.node

# 5. the solar system plays: scenegraph.time moves on by itself while "play" is on
app.session.apply(Action(ActionKind.PRESET, value="solar"))
wait_for_build(app)
frames(app, 3)
time_before = app.session.settings.params.time
click(app, "scenegraph.play")
t0 = time.perf_counter()
while time.perf_counter() - t0 < 1.5:
    frames(app, 1)
results["solar_time"] = [time_before, app.session.settings.params.time]
click(app, "scenegraph.play")
frames(app, 3)
stopped = app.session.settings.params.time
frames(app, 10)
results["solar_stopped"] = [stopped, app.session.settings.params.time]

# 6. the forest, close up: frame times with and without culling
app.session.apply(Action(ActionKind.PRESET, value="forest-inside"))
for key, value in (("elevation", 14.0), ("distance", 0.3)):  # a preset keeps the window's camera
    app.session.apply(Action(ActionKind.SET, "camera", key, value))
wait_for_build(app)
app.session.apply(Action(ActionKind.TOGGLE_PICKING))
frames(app, 4)
times = {}
for culling in (True, False, True, False):
    app.session.apply(Action(ActionKind.SET, "scenegraph", "culling", culling))
    wait_for_build(app)
    samples = []
    for k in range(12):  # orbit a little each frame, so every frame draws
        app.session.apply(Action(ActionKind.SET, "camera", "azimuth", 30.0 + k))
        t0 = time.perf_counter()
        frames(app, 1)
        samples.append((time.perf_counter() - t0) * 1e3)
    times.setdefault(str(culling), []).append(statistics.median(samples[2:]))
results["forest_frame_ms"] = {k: min(v) for k, v in times.items()}
results["forest_stats"] = app.session.status.stats.get("nodes drawn / culled")
app.session.apply(Action(ActionKind.SET, "scenegraph", "culling", True))
wait_for_build(app)
frames(app, 3)
results["forest_stats_culling"] = app.session.status.stats.get("nodes drawn / culled")

# 7. a scene with a chart (smooth: the volume per iteration) plots it in the panel with ImPlot
app.session.apply(Action(ActionKind.SCENE, value="smooth"))
wait_for_build(app)
click(app, "header:display")  # folded, so the chart's section is on screen (ImPlot skips hidden plots)
glfw.set_window_size(window._window, 1100, 980)
frames(app, 8)
results["chart_plotted"] = "chart" in app.panel.item_rects
grab(app, OUT, "chart")

# 8. the deform scene: a lattice point dragged in the 3D view becomes deform.moved, the mesh follows
app.session.apply(Action(ActionKind.SCENE, value="deform"))
app.session.apply(Action(ActionKind.PRESET, value="ffd-bend"))
app.session.apply(Action(ActionKind.SET, "deform", "lattice", (2.0, 2.0, 2.0)))
wait_for_build(app)
frames(app, 4)
from viewer.scenes.deform import DeformScene  # noqa: E402

settings = app.session.settings
left, _, w, h = app.view_viewport()
screen = window_points(app, DeformScene.handles3d(settings.params))
inside = (screen[:, 0] > (left + 20) / app._scale()) & (screen[:, 0] < (left + w - 20) / app._scale()) \
    & (screen[:, 1] > 20) & (screen[:, 1] < (h - 20) / app._scale())
k = int(np.flatnonzero(inside)[np.argmin(screen[inside, 2])])  # the nearest on-screen lattice point
before_positions = np.array(app.mesh.source.get_mesh().positions)
drag(app, screen[k, 0], screen[k, 1], 5, -4)
wait_for_build(app)
results["deform_moved"] = app.session.settings.params.moved
results["deform_camera_kept"] = app.session.settings.camera == settings.camera
after_positions = np.array(app.mesh.source.get_mesh().positions)
results["deform_mesh_moved"] = float(np.abs(after_positions - before_positions).max())

(OUT / "results.json").write_text(json.dumps(results, indent=1))
window.close()
