"""Drives the deform scene's ARAP regions in the real window under an X server (xdotool): with
picking on and deform.pick set, a click on the mesh adds a region around the vertex under the
pointer (a handle, then a fixed one), the solver is rebuilt with it, and the panel's button clears
the regions.

Run by tests/test_window_deform.py in its own process:
    python tests/window_deform_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json and the framebuffers it read as PNGs.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import glfw
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from viewer.actions import Action, ActionKind  # noqa: E402
from viewer.app import App, open_window  # noqa: E402
from viewer.scenes import deform  # noqa: E402
from viewer.settings import Settings  # noqa: E402
from window_driver_tools import click, frames, grab, wait_for_build, xdo  # noqa: E402

OUT = Path(sys.argv[1])
results: dict = {}

window = open_window((1100, 800), vsync=False)
app = App(window, Settings.default("deform"), OUT / "shots")
for key, value in (("method", "arap"), ("mesh", "spot"), ("preset", "lift"), ("pick", "handle"), ("radius", 0.15)):
    app.session.apply(Action(ActionKind.SET, "deform", key, value))
app.session.apply(Action(ActionKind.PICK_KIND, value="vertex"))
app.session.apply(Action(ActionKind.TOGGLE_PICKING))
frames(app, 6)
wait_for_build(app)
grab(app, OUT, "start")
before = np.array(app.mesh.source.get_mesh().positions)


def target(fx_range, fy_range):
    """A window point in the view on the mesh, away from the draggable handle: (x, y, vertex)."""
    left, _, w, h = app.view_viewport()
    scale = app._scale()
    for fy in fy_range:
        for fx in fx_range:
            x, y = (left + fx * w) / scale, fy * h / scale
            pick = app.picking.pick_at(x, y)
            if pick is not None and pick.field("vertex") is not None and app.handles3d.pick(x, y) is None:
                return x, y, int(pick.field("vertex"))
    return None


def click_view(x, y):
    wx, wy = glfw.get_window_pos(window._window)
    xdo("mousemove", str(int(wx + x)), str(int(wy + y)))
    frames(app, 3)
    xdo("click", "1")
    frames(app, 4)
    wait_for_build(app)


camera = app.session.settings.camera
# 1. a click on the mesh with pick = handle: a handle region around the vertex under the pointer
first = target((0.5, 0.45, 0.55, 0.4, 0.6), (0.4, 0.35, 0.45, 0.3, 0.5))
results["found_handle_point"] = first is not None
if first:
    click_view(first[0], first[1])
    results["handle_vertex"] = first[2]
results["handles_after_click"] = app.session.settings.params.handles
results["stats_after_click"] = app.mesh.stats.get("fixed / handle vertices")
after = np.array(app.mesh.source.get_mesh().positions)
results["mesh_moved"] = float(np.abs(after - before).max())
grab(app, OUT, "handle")

# 2. pick = fixed: a second click adds a fixed region; the solver constrains both
app.session.apply(Action(ActionKind.SET, "deform", "pick", "fixed"))
wait_for_build(app)
second = target((0.35, 0.3, 0.4, 0.65, 0.7), (0.6, 0.65, 0.55, 0.7))
results["found_fixed_point"] = second is not None
if second:
    click_view(second[0], second[1])
    results["fixed_vertex"] = second[2]
p = app.session.settings.params
results["fixed_after_click"] = p.fixed
name, stamp = deform.mesh_key(p.mesh)
solver = deform._solver(name, stamp, p.weights, p.fixed, p.handles)
results["solver_fixed"] = solver.fixed.tolist()
results["solver_handles"] = solver.handles.tolist()
result = np.array(app.mesh.source.get_mesh().positions)
rest = deform.rest_mesh(name, stamp).positions
results["fixed_kept"] = float(np.abs(result[solver.fixed] - rest[solver.fixed]).max()) if len(solver.fixed) else None
results["camera_kept"] = app.session.settings.camera == camera  # clicks pick, they do not orbit
grab(app, OUT, "fixed")

# 3. the panel's button clears the picked regions: back to the preset's ends
if "header:learn" in app.panel.item_rects:  # the lesson, open at first, pushes the parameters down
    click(app, "header:learn")
    frames(app, 4)
key = f"deform.press.{deform.CLEAR}"
results["button_shown"] = key in app.panel.item_rects
if results["button_shown"]:
    click(app, key)
    wait_for_build(app)
results["after_clear"] = [app.session.settings.params.fixed, app.session.settings.params.handles]
results["stats_after_clear"] = app.mesh.stats.get("fixed / handle vertices")

(OUT / "results.json").write_text(json.dumps(results, indent=1))
window.close()
