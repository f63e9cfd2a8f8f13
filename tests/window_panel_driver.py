"""Drives the kept panel (panel_cache.py, back_buffer.py) in the real window under an X server:
the back-buffer probe, a panel left in the window while unchanged, and the panel column after
it was hidden and shown again.

Run by tests/test_window_panel.py in its own process:
    python tests/window_panel_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json and the panel columns compared (*.npy).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from viewer.actions import Action, ActionKind  # noqa: E402
from viewer.app import App, open_window  # noqa: E402
from viewer.back_buffer import back_buffer_kept  # noqa: E402
from viewer.settings import Settings  # noqa: E402
from window_driver_tools import frames, settle, wait_for_build  # noqa: E402

OUT = Path(sys.argv[1])
results: dict = {}

window = open_window((640, 400), vsync=False)
ctx = window.ctx


def lost_swap():
    # a swap that leaves the back buffer undefined (here: black), as an exchange may
    window.swap_buffers()
    ctx.screen.use()
    ctx.clear(0.0, 0.0, 0.0, 1.0)


results["probe"] = back_buffer_kept(ctx, window.swap_buffers)
results["probe_lost"] = back_buffer_kept(ctx, lost_swap)

app = App(window, Settings.default("sphere"), OUT / "shots")
app.panel.lesson.open_at_first = False
frames(app, 6)
wait_for_build(app)
settle(app)


def column_after_frame() -> np.ndarray:
    """The panel column of the back buffer as the frame just run left it (read before its swap)."""
    w, h = app.window.buffer_size
    app.frame()
    x = app.view_viewport()[0]
    data = app.ctx.screen.read(viewport=(0, 0, x, h), components=3, alignment=1)
    app.window.swap_buffers()
    return np.frombuffer(data, np.uint8).reshape(h, x, 3)[::-1]


def paths(n: int) -> list[str]:
    out = []
    for _ in range(n):
        frames(app, 1)
        out.append(app.gui.cache.path)
    return out


def kept_and_copied() -> tuple[np.ndarray, np.ndarray]:
    """The panel column of a frame that kept it, and of the next frame copying the same content
    into the window (the stats change a few times a second: tried until two such frames meet)."""
    for _ in range(50):
        column = column_after_frame()
        if app.gui.cache.path != "kept":
            continue
        app.gui.cache.keeps_back_buffer = False
        copied = column_after_frame()
        path = app.gui.cache.path
        app.gui.cache.keeps_back_buffer = True
        if path == "copied":
            return column, copied
    raise RuntimeError("no two frames with the same panel")


def paint_column() -> None:
    """The panel column painted red behind the cache's back, and the frame swapped."""
    app.ctx.screen.use()
    app.ctx.scissor = (0, 0, app.view_viewport()[0], app.window.buffer_size[1])
    app.ctx.clear(1.0, 0.0, 0.0, 1.0)
    app.ctx.scissor = None


results["keeps"] = app.gui.cache.keeps_back_buffer
results["paths_still"] = paths(6)
kept, copied = kept_and_copied()
np.save(OUT / "kept.npy", kept)
np.save(OUT / "copied.npy", copied)

# hidden (the view spans the window and draws over the column), then shown again
app.session.apply(Action(ActionKind.TOGGLE_PANEL))
frames(app, 4)
app.session.apply(Action(ActionKind.TOGGLE_PANEL))
results["paths_shown"] = paths(4)
kept, copied = kept_and_copied()
np.save(OUT / "shown_kept.npy", kept)
np.save(OUT / "shown_copied.npy", copied)

# the column drawn over behind the cache's back: told (lost), the panel is copied back; not
# told, the paint stays (the kept path draws nothing)
for told in (True, False):
    kept_and_copied()
    paint_column()
    if told:
        app.gui.cache.lost()
    column = column_after_frame()
    results[f"painted_told_{told}"] = [app.gui.cache.path, int((column == [255, 0, 0]).all(axis=-1).sum())]

(OUT / "results.json").write_text(json.dumps(results, indent=1))
app.release()
