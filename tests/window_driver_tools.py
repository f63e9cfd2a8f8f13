"""What the window drivers (window_driver.py, window_scenegraph_driver.py) share: real X input
through xdotool, frames until the window settles, reading its framebuffer."""

from __future__ import annotations

import subprocess
from pathlib import Path

import glfw
import numpy as np
from PIL import Image

from viewer.app import App  # noqa: F401 (the type of the drivers' app)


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


def grab(app: App, out: Path, name: str) -> np.ndarray:
    settle(app)
    w, h = app.window.buffer_size
    app.frame()  # draw into the back buffer and read it before the swap
    data = app.ctx.screen.read(viewport=(0, 0, w, h), components=3, alignment=1)
    image = np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1]
    Image.fromarray(image).save(out / f"{name}.png")
    app.window.swap_buffers()
    return image


def view_of(app: App, image: np.ndarray) -> np.ndarray:
    x, _, w, _ = app.view_viewport()
    return image[:, x : x + w]


def changed_fraction(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > 16).mean())


def click(app: App, key: str, dx: float = 8) -> None:
    """Move the real pointer to the middle-left of a widget (its imgui item rectangle; `dx` points
    in from its left edge) and click."""
    (x0, y0), (x1, y1) = app.panel.item_rects[key]
    wx, wy = glfw.get_window_pos(app.window._window)
    xdo("mousemove", str(int(wx + x0 + dx)), str(int(wy + (y0 + y1) / 2)))
    frames(app, 3)
    xdo("mousedown", "1")
    frames(app, 3)
    xdo("mouseup", "1")
    frames(app, 4)


def until(app: App, done, limit: int = 3000) -> None:
    """Frames until done() holds."""
    for _ in range(limit):
        if done():
            return
        frames(app, 1)
    raise RuntimeError("the window never got there")


def wait_for_build(app: App) -> None:
    """Frames until no build is pending and the settings' scene is on screen (or has failed)."""
    until(app, lambda: not app.builder.pending and app.session.build_request(app.builder.cached) is None)


def window_points(app: App, points: np.ndarray) -> np.ndarray:
    """(K, 3) world points -> (K, 3): x, y in window points (as xdotool's offsets from the
    window's corner take them) and the clip w, as the 3D view draws them now."""
    from viewer.handles3d import project
    from viewer.renderer import Renderer

    settings = app.session.settings
    left, _, w, h = app.view_viewport()
    view, proj = Renderer.matrices(app.mesh, settings.display, settings.camera, (0, 0, w, h))
    s = project(np.asarray(points, np.float64).reshape(-1, 3), view, proj, (w, h))
    scale = app._scale()
    return np.column_stack([(left + s[:, 0]) / scale, s[:, 1] / scale, s[:, 2]])


def drag(app: App, x: float, y: float, dx: float, dy: float, steps: int = 6) -> None:
    """A left-button drag with the real pointer from window point (x, y), `steps` moves of (dx, dy)."""
    wx, wy = glfw.get_window_pos(app.window._window)
    xdo("mousemove", str(int(wx + x)), str(int(wy + y)))
    frames(app, 3)
    xdo("mousedown", "1")
    frames(app, 2)
    for step in range(1, steps + 1):
        xdo("mousemove", str(int(wx + x + dx * step)), str(int(wy + y + dy * step)))
        frames(app, 2)
    xdo("mouseup", "1")
    frames(app, 4)
