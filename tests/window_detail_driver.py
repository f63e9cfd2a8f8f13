"""Drives adaptive detail in the real window under an X server (xdotool): a drag in the view
orbits the camera with a coarser rung on screen (the stats say which), a screenshot taken
mid-drag is still the full scene, and once the button is released the full-quality image
comes back.

Run by tests/test_window_detail.py in its own process:
    python tests/window_detail_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json, the view after the release (released.png), the frame grabbed mid-
drag (moving.png) and the screenshots (shots/).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import glfw
import numpy as np
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from viewer import frame_budget  # noqa: E402
from viewer.actions import Action, ActionKind  # noqa: E402
from viewer.app import App, open_window  # noqa: E402
from viewer.settings import Settings  # noqa: E402
from window_driver_tools import frames, settle, view_of, wait_for_build, xdo  # noqa: E402

OUT = Path(sys.argv[1])
results: dict = {"detail_while_dragging": [], "levels_while_dragging": []}

window = open_window((600, 360), vsync=False)
settings = Settings.default("subdivision").with_values("subdivision", level=4, cage=False, edges=True)
app = App(window, settings, OUT / "shots")
frames(app, 6)
wait_for_build(app)
settle(app)
frames(app, 1)  # the panel shows the stats of the frame before: the first frames of a new mesh may have moved
results["detail_still_before"] = app.session.status.stats.get("detail")
# Any frame is over a 1 ms budget, and any rung counts as a saving (NO_GAIN 0), so the test does
# not depend on how fast this machine draws: the view steps down its ladder as far as the built
# rungs go, and stays there while the drag goes on.
app.view.budget.budget_ms = 1.0
frame_budget.NO_GAIN = 0.0


def read_view() -> np.ndarray:
    """The window's framebuffer as drawn by the frame just run (before its swap): the 3D view part."""
    w, h = app.window.buffer_size
    app.frame()
    data = app.ctx.screen.read(viewport=(0, 0, w, h), components=3, alignment=1)
    image = np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1]
    app.window.swap_buffers()
    return view_of(app, image)


left, _, vw, vh = app.view_viewport()
scale = app._scale()
wx, wy = glfw.get_window_pos(window._window)
x0, y0 = (left + vw * 0.5) / scale, vh * 0.5 / scale
xdo("mousemove", str(int(wx + x0)), str(int(wy + y0)))
frames(app, 3)
xdo("mousedown", "1")
frames(app, 2)
moving = None
t0 = time.perf_counter()
step = 0
while time.perf_counter() - t0 < 60:  # orbit until a coarser rung is on screen (its mesh built meanwhile)
    step += 1
    xdo("mousemove", str(int(wx + x0 + 3 * (step % 40) - 60)), str(int(wy + y0)))
    frames(app, 1)
    results["detail_while_dragging"].append(app.session.status.stats.get("detail"))
    results["levels_while_dragging"].append(app.view.level)
    if app.view.level > 0 and app.session.status.stats.get("detail", "").startswith("moving") and step > 20:
        break
xdo("mousemove", str(int(wx + x0 + 40)), str(int(wy + y0)))  # the camera depends only on where the drag ends
frames(app, 2)
moving = read_view()
results["level_mid_drag"] = app.view.level
results["detail_mid_drag"] = app.session.status.stats.get("detail")
results["refined_mid_drag"] = app.view.refined
Image.fromarray(moving).save(OUT / "moving.png")
app.session.apply(Action(ActionKind.SCREENSHOT))  # mid-drag: the screenshot is the full scene all the same
frames(app, 1)
results["shot_mid_drag"] = app.session.status.screenshot
xdo("mouseup", "1")

t_release = time.perf_counter()
for _ in range(400):
    frames(app, 1)
    if app.view.refined:
        break
results["seconds_to_still"] = time.perf_counter() - t_release
frames(app, 2)  # the panel shows the stats of the frame before
results["level_after_release"] = app.view.level
results["detail_after_release"] = app.session.status.stats.get("detail")
released = read_view()
Image.fromarray(released).save(OUT / "released.png")
app.session.apply(Action(ActionKind.SCREENSHOT))
frames(app, 1)
results["shot_after_release"] = app.session.status.screenshot
results["view_size"] = list(app.view_viewport()[2:])

(OUT / "results.json").write_text(json.dumps(results, indent=1))
app.release()
