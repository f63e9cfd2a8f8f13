"""Frame times of the real window (glfw, vsync off) at 1280x720 with the panel shown, under the
current DISPLAY or a private Xvfb when there is none: every scene's defaults, and the heaviest
preset of the scenes that have one (issue 20).

  full       orbiting (the camera turns a little every frame) at full detail: the adaptive detail
             off, single-sampled (viewer/progressive.py)
  moving     the same with adaptive detail on, once the coarser meshes are built (they are built
             in the background after the first slow frames): the frame time, and the rung drawn
  still      from the last moving frame to the full-quality image on screen (all levels, MSAA):
             the REFINE_AFTER_S wait and the refine frame
  panel      the panel alone when nothing in it changed: building it (imgui, Python) and drawing it
             straight into the window (direct), or through viewer/panel_cache.py (cached): left as
             it is where the window's back buffer keeps its pixels ("kept", llvmpipe), else copied
             from its image ("copied"); the path is printed; timed around a glFinish on each side

Our two columns per row are measured in the same round, interleaved (full, then moving), and
the best of the rounds kept (the machine is shared and noisy). Targets (2-core machine,
llvmpipe): moving <= 16.7 ms for every row, still <= 0.5 s, panel (cached) <= 1 ms.

    .venv/bin/python benchmarks/window.py [--frames 90] [--rounds 2] [--only subdivision,terrain]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(REPO / "benchmarks"))
from connectivity import cpu_name  # noqa: E402

SIZE = (1280, 720)
HEAVY = {  # the heaviest presets of the scenes that have them: [(name, {section: values})]
    "subdivision": [("cube level 7", {"subdivision": {"mesh": "cube", "level": 7}})],
    "terrain": [("1025²", {"terrain": {"size": 10}}), ("1025² on GPU", {"terrain": {"size": 10, "evaluation": "gpu"}})],
    "teapot": [("level 64", {"teapot": {"tess_level": 64}})],
    "scenegraph": [("forest 10,000", {"scenegraph": {"example": "forest"}}),
                   # issue 15: from among the trees, with and without the frustum culling
                   ("forest inside", {"scenegraph": {"example": "forest"}, "camera": {"elevation": 14.0, "distance": 0.3}}),
                   ("forest inside, no culling", {"scenegraph": {"example": "forest", "culling": False},
                                                  "camera": {"elevation": 14.0, "distance": 0.3}})],
    "sphere": [("256 x 512", {"sphere": {"latitudes": 256, "longitudes": 512}})],
}


def settle(app, limit_s: float = 120.0) -> None:
    """Frames until the scene is built, the coarser meshes asked for are built, and the view is still."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < limit_s:
        app.frame()
        app.window.swap_buffers()
        busy = app.builder.pending or app.session.build_request(app.builder.cached) is not None
        if not busy and not app.view.meshes.pending and app.view.refined:
            return
        time.sleep(0.005)


def orbit_ms(app, frames: int) -> tuple[float, str]:
    """Median frame time while orbiting, and the rung on screen at the end."""
    from viewer import orbit

    times = []
    for _ in range(frames):
        t = time.perf_counter()
        app.session.set_camera(orbit.orbit(app.session.settings.camera, 2.0, 0.0))
        app.frame()
        app.window.swap_buffers()
        times.append(time.perf_counter() - t)
    rung = app.view.levels[app.view.level].label if app.view.level else "full"
    return float(np.median(times[frames // 3:]) * 1e3), rung  # the first third finds the rung


def still_s(app) -> float:
    """Seconds from the end of a moving frame until the refined image has been presented."""
    t0 = time.perf_counter()
    for _ in range(1000):
        app.frame()
        app.ctx.finish()
        app.window.swap_buffers()
        if app.view.last_pass == "refine":
            return time.perf_counter() - t0
    return float("nan")


def panel_ms(app, frames: int, cached: bool) -> tuple[float, str]:
    from imgui_bundle import imgui

    w, h = app.window.size
    fb = app.window.buffer_size
    times = []
    for _ in range(frames):
        app.ctx.finish()
        t = time.perf_counter()
        imgui.new_frame()
        app.panel.draw(app.session.settings, app.session.status, float(h))
        imgui.render()
        app.ctx.screen.use()
        sink = app.gui.cache if cached else app.gui
        app.panel.clear_background(sink, fb, fb[0] / max(w, 1))
        sink.render(imgui.get_draw_data())
        app.ctx.finish()
        times.append(time.perf_counter() - t)
    return float(np.median(times[2:]) * 1e3), app.gui.cache.path if cached else "direct"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=90)
    ap.add_argument("--rounds", type=int, default=2, help="repeat and keep each column's best (machine noise)")
    ap.add_argument("--only", default="", help="comma-separated scene names")
    args = ap.parse_args()
    server = None
    if not os.environ.get("DISPLAY"):
        from xserver import Xvfb

        server = Xvfb()
        os.environ["DISPLAY"] = server.display
    try:
        run(args.frames, args.rounds, [s for s in args.only.split(",") if s])
    finally:
        if server:
            server.stop()


def rows(only):
    from viewer.scenes import SCENES

    for name in SCENES:
        if only and name not in only:
            continue
        yield name, "defaults", {}
        for label, values in HEAVY.get(name, ()):
            yield name, label, values


def run(frames: int, rounds: int, only) -> None:
    from viewer.app import App, open_window
    from viewer.scenes import SCENES
    from viewer.settings import Settings

    window = open_window(SIZE, vsync=False)
    app = App(window, Settings.default(next(iter(SCENES))), Path(tempfile.gettempdir()))
    session = app.session
    print(f"window {SIZE[0]}x{SIZE[1]}, {window.ctx.info['GL_RENDERER']} on {cpu_name()} ({os.cpu_count()} cores), "
          f"MSAA {session.samples} when still; median frame (ms), best of {rounds} rounds")
    print(f"{'scene':<12} {'preset':<15} {'full':>8} {'moving':>8} {'still s':>8} {'direct':>7} {'cached':>7}  "
          "rung while moving")
    worst = {"moving": 0.0, "still": 0.0, "cached": 0.0}
    for name, label, values in rows(only):
        session.select_scene(name)
        session.edit_scene(lambda p, name=name: Settings.default(name).params)
        if not all(session.set_value(section, key, value) for section, kv in values.items() for key, value in kv.items()):
            print(f"{name:<12} {label:<15} skipped: {session.status.error}")
            continue
        settle(app)
        best: dict[str, float] = {}
        rung = ""
        for _ in range(rounds):
            app.view.adaptive = False
            full, _ = orbit_ms(app, frames)
            app.view.adaptive = True
            orbit_ms(app, frames // 2)  # finds the rung, asks for the coarser meshes
            settle(app)
            moving, rung = orbit_ms(app, frames)
            still = still_s(app)
            (direct, _), (cached, path) = panel_ms(app, frames // 3, cached=False), panel_ms(app, frames // 3, cached=True)
            row = {"full": full, "moving": moving, "still": still, "direct": direct, "cached": cached}
            best = {k: min(v, best.get(k, v)) for k, v in row.items()}
        for k in worst:
            worst[k] = max(worst[k], best[k])
        print(f"{name:<12} {label:<15} {best['full']:>8.2f} {best['moving']:>8.2f} {best['still']:>8.2f} "
              f"{best['direct']:>7.2f} {best['cached']:>7.2f}  {rung}; panel {path}", flush=True)
    print(f"worst: moving {worst['moving']:.2f} ms (target <= 16.7), still {worst['still']:.2f} s (target <= 0.5), "
          f"panel cached {worst['cached']:.2f} ms (target <= 1)")
    app.release()


if __name__ == "__main__":
    main()
