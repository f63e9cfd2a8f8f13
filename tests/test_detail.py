"""Adaptive detail while the view moves (viewer/detail.py, frame_budget.py, progressive.py) and
the panel's cached texture (viewer/panel_cache.py)."""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pytest
from imgui_bundle import imgui

from viewer import detail
from viewer.frame_budget import BUDGET_MS, SAMPLES, STALE_S, FrameBudget
from viewer.offscreen import RenderTarget
from viewer.panel import PANEL_WIDTH, Panel
from viewer.progressive import REFINE_AFTER_S, ProgressiveView
from viewer.scenes import get_scene
from viewer.settings import Settings
from viewer.status import Status


# -- the ladders (GL-free) -------------------------------------------------------------------

def _faces(scene: str, params) -> int:
    return int(get_scene(scene)().build(params).n_triangles)


@pytest.mark.parametrize("scene, values", [
    ("subdivision", {"level": 3}), ("teapot", {"tess_level": 32}), ("terrain", {"size": 8}),
    ("simplify", {}), ("sphere", {"latitudes": 64, "longitudes": 128}), ("implicit", {"view": "mesh"}),
])
def test_each_rung_is_valid_and_coarser_than_the_one_before(scene, values):
    params = Settings.default(scene).with_values(scene, **values).params
    rungs = detail.coarser(scene, params)
    assert rungs, f"{scene} has no coarser form"
    counts = [_faces(scene, params)] + [_faces(scene, q) for q, _ in rungs]
    assert all(b < a for a, b in zip(counts, counts[1:])), counts
    for q, label in rungs:
        assert type(q).__name__.startswith(type(params).__name__[:6]) and label  # the scene's own params


def test_subdivision_rungs_are_the_previous_levels():
    p = Settings.default("subdivision").with_values("subdivision", level=5).params
    assert [q.level for q, _ in detail.coarser("subdivision", p)] == [4, 3, 2]
    assert detail.coarser("subdivision", dataclasses.replace(p, level=0)) == []


def test_the_ladder_ends_in_pixel_scales_and_a_2d_view_has_none():
    p = Settings.default("subdivision").params
    levels = detail.ladder("subdivision", p)
    assert levels[0] == detail.Level(p) and levels[0].scale == 1.0
    assert [lv.scale for lv in levels[-len(detail.PIXEL_SCALES):]] == list(detail.PIXEL_SCALES)
    assert levels[-1].params == levels[-3].params  # the coarsest geometry, at fewer pixels
    assert detail.ladder("curve", Settings.default("curve").params, view_2d=True) == [detail.Level(
        Settings.default("curve").params)]


def test_a_coarser_terrain_keeps_the_full_grid_s_samples():
    """A terrain rung is every k-th sample of the full grid (so its colours do not jump)."""
    scene = get_scene("terrain")()
    p = Settings.default("terrain").with_values("terrain", size=7, water=False).params
    (q, _), *_ = detail.coarser("terrain", p)
    full, coarse = scene.build(p).positions.reshape(-1, 3), scene.build(q).positions.reshape(-1, 3)
    n, m = 2 ** 7 + 1, 2 ** 6 + 1
    assert np.allclose(full.reshape(n, n, 3)[::2, ::2].reshape(-1, 3), coarse.reshape(m * m, 3), atol=1e-6)


def test_a_gpu_terrain_s_rungs_ask_for_longer_triangles_on_screen():
    p = Settings.default("terrain").params
    if not hasattr(p, "lod_pixels"):
        pytest.skip("no GPU terrain in this tree")
    p = Settings.default("terrain").with_values("terrain", evaluation="gpu", lod_pixels=4.0).params
    assert [q.lod_pixels for q, _ in detail.coarser("terrain", p)] == [8.0, 16.0]
    assert all(q.size == p.size and q.seed == p.seed for q, _ in detail.coarser("terrain", p))
    for q, _ in detail.coarser("terrain", p):
        get_scene("terrain")().build(q)  # valid settings of the GPU path


# -- the frame budget (GL-free) --------------------------------------------------------------

def test_over_budget_steps_coarser_to_a_ready_rung_and_back_when_the_finer_fits():
    b = FrameBudget()
    ready = [True, False, True, True]
    now = 0.0
    for _ in range(SAMPLES):
        assert b.choose(ready, now) == 0
        b.record(0, 2 * BUDGET_MS, now)
        now += 0.03
    assert b.choose(ready, now) == 2  # rung 1 is not built yet: skipped
    for _ in range(SAMPLES):
        b.record(2, 0.3 * BUDGET_MS, now)
        now += 0.01
    assert b.choose(ready, now) == 2  # rung 0 was measured over budget, and recently
    now += STALE_S + 0.1
    for _ in range(SAMPLES):
        b.record(2, 0.3 * BUDGET_MS, now)
    assert b.choose(ready, now) == 0  # stale: with headroom, it tries the finer ready rung


def test_within_budget_stays_at_full_detail():
    b = FrameBudget()
    for k in range(10):
        assert b.choose([True, True, True], k * 0.01) == 0
        b.record(0, 0.9 * BUDGET_MS, k * 0.01)
    assert not b.over_budget(0)


def test_a_reset_forgets_the_rungs():
    b = FrameBudget()
    for k in range(SAMPLES):
        b.record(0, 3 * BUDGET_MS, k * 0.01)
    assert b.choose([True, True], 0.1) == 1
    b.reset("another mesh")
    assert b.level == 0 and b.median(0) is None and b.choose([True, True], 0.2) == 0


# -- the view: coarser only while moving (GL) ------------------------------------------------

@pytest.fixture
def view(offscreen):
    v = ProgressiveView(offscreen.ctx, offscreen.renderer)
    yield v
    v.release()


def _drive(view, screen, mesh, settings, source, t0, n, dt, size):
    """n moving frames, dt seconds apart (the measured frame time), the camera turning."""
    now = t0
    for k in range(n):
        s = settings.with_values("camera", azimuth=float(k % 300) - 150.0)
        view.draw(screen.fbo, mesh, s.display, s.camera, (0, 0, *size), 4, now, source=source)
        now += dt
    return now, s


def test_the_moving_view_draws_a_coarser_rung_and_the_still_image_is_full(offscreen, view):
    size = (96, 96)
    settings = Settings.default("subdivision").with_values("subdivision", level=3, cage=False) \
        .with_values("render", width=size[0], height=size[1], samples=4)
    source = (settings.scene, settings.params)
    mesh = offscreen.build(settings)
    screen = RenderTarget(offscreen.ctx, size, 0)
    try:
        now, s = _drive(view, screen, mesh, settings, source, 0.0, SAMPLES + 1, 0.040, size)  # 40 ms frames
        assert view.meshes.pending  # over budget: the coarser levels are being built
        deadline = time.perf_counter() + 60
        while view.meshes.pending and time.perf_counter() < deadline:
            view.meshes.poll(keep=(mesh,))
            time.sleep(0.01)
        now, s = _drive(view, screen, mesh, settings, source, now, 2, 0.040, size)
        assert view.level == 1 and view.last_pass == "fast"
        assert view.stats()["detail"] == "moving: subdivision level 2 of 3"
        moving = screen.read().copy()
        coarse = offscreen.build(settings.with_values("subdivision", level=2))
        coarse.frame_like(mesh)
        expected = offscreen.draw(coarse, s.with_values("render", samples=0))
        coarse.release()
        assert np.array_equal(moving, expected)  # the level-2 mesh, framed as the level-3 one
        # still: the full mesh with MSAA, exactly what `tessera render` gives
        view.draw(screen.fbo, mesh, s.display, s.camera, (0, 0, *size), 4, now + REFINE_AFTER_S + 0.01, source=source)
        assert view.last_pass == "refine" and view.stats()["detail"] == "full"
        assert np.array_equal(screen.read(), offscreen.draw(mesh, s))
        # the next drag starts on the rung the last one ended on
        _drive(view, screen, mesh, settings, source, now + 1.0, 1, 0.040, size)
        assert view.level == 1
    finally:
        screen.release()
        mesh.release()


def test_a_pixel_scale_rung_draws_fewer_pixels_scaled_up(offscreen, view):
    size = (96, 96)
    settings = Settings.default("sphere").with_values("render", width=size[0], height=size[1], samples=4)
    mesh = offscreen.build(settings)
    screen = RenderTarget(offscreen.ctx, size, 0)
    try:
        _drive(view, screen, mesh, settings, (settings.scene, settings.params), 0.0, 2 * SAMPLES, 0.05, size)
        assert view.levels[view.level].scale == 0.5
        assert view.stats()["detail"] == "moving: 1/2 of the view's resolution"
        small = screen.read().astype(int)
        full = offscreen.draw(mesh, settings.with_values("camera", azimuth=float(2 * SAMPLES - 1) - 150.0)
                              .with_values("render", samples=0)).astype(int)
        diff = np.abs(small - full).max(axis=-1)
        assert (diff > 24).mean() < 0.08  # the same picture ...
        assert (diff > 0).mean() > 0.02  # ... at fewer pixels: edges blur
    finally:
        screen.release()
        mesh.release()


def test_a_view_within_budget_stays_full(offscreen, view):
    size = (64, 64)
    settings = Settings.default("subdivision").with_values("render", width=size[0], height=size[1], samples=4)
    mesh = offscreen.build(settings)
    screen = RenderTarget(offscreen.ctx, size, 0)
    try:
        _drive(view, screen, mesh, settings, (settings.scene, settings.params), 0.0, 20, 0.008, size)
        assert view.level == 0 and not view.meshes.pending and view.stats() == {"detail": "full"}
    finally:
        screen.release()
        mesh.release()


# -- the panel's cached texture (GL) ---------------------------------------------------------

PANEL_SIZE = (int(PANEL_WIDTH) + 120, 480)


@pytest.fixture
def gui(make_gui):
    return make_gui(PANEL_SIZE)


def _panel_frame(gui, panel, settings, status, cached: bool):
    ctx, renderer, target = gui
    imgui.get_io().delta_time = 1 / 60
    imgui.new_frame()
    panel.draw(settings, status, float(PANEL_SIZE[1]))
    imgui.render()
    target.fbo.use()
    ctx.clear(0.3, 0.35, 0.4, 1.0)
    sink = renderer.cache if cached else renderer
    panel.clear_background(sink, PANEL_SIZE)
    sink.render(imgui.get_draw_data())
    return target.read().astype(int)


def test_the_cached_panel_is_the_direct_one_and_is_copied_while_unchanged(gui):
    settings = Settings.default("sphere")
    status = Status(stats={"vertices": 290}, frame_ms=16.0, renderer="test")
    panel = Panel(1.0)
    for _ in range(3):
        direct = _panel_frame(gui, panel, settings, status, cached=False)
    paths = []
    for _ in range(4):
        image = _panel_frame(gui, panel, settings, status, cached=True)
        paths.append(gui[1].cache.path)
        assert np.array_equal(image, direct)  # pixel for pixel, whichever way it was drawn
    assert paths == ["direct", "redrawn", "copied", "copied"]  # changed (nothing cached yet), same once, same
    settings = Settings.default("shapes")
    changed = _panel_frame(gui, panel, settings, status, cached=True)
    assert gui[1].cache.path == "direct" and not np.array_equal(changed, direct)  # the scene's title changed
    for _ in range(5):  # imgui lays a new window's content out from the frames before
        changed = _panel_frame(gui, panel, settings, status, cached=True)
    assert gui[1].cache.path == "copied"
    assert np.array_equal(changed, _panel_frame(gui, panel, settings, status, cached=False))


def test_a_panel_over_the_view_is_drawn_straight(gui):
    """A tooltip or popup beyond the panel's fill is not cached: a blit would copy no more than the fill."""
    settings = Settings.default("sphere")
    status = Status(stats={"vertices": 290}, frame_ms=16.0, renderer="test")
    panel = Panel(1.0)
    ctx, renderer, target = gui
    for _ in range(4):
        imgui.new_frame()
        panel.draw(settings, status, float(PANEL_SIZE[1]))
        imgui.set_next_window_pos((PANEL_WIDTH + 20.0, 40.0))
        imgui.begin("over the view")
        imgui.text("a window beside the panel")
        imgui.end()
        imgui.render()
        target.fbo.use()
        panel.clear_background(renderer.cache, PANEL_SIZE)
        renderer.cache.render(imgui.get_draw_data())
        assert renderer.cache.path == "direct"


def test_a_scaled_rung_draws_the_legend_at_full_size(offscreen, view):
    """The overlay names are drawn over the scaled-up frame, not scaled with it."""
    from viewer.legend import legend_image, legend_viewport

    size = (400, 300)
    settings = Settings.preset("teapot", "control-net").with_values("teapot", tess_level=4) \
        .with_values("render", width=size[0], height=size[1], samples=4)
    mesh = offscreen.build(settings)
    assert mesh.legend  # the control nets
    screen = RenderTarget(offscreen.ctx, size, 0)
    try:
        _drive(view, screen, mesh, settings, (settings.scene, settings.params), 0.0, 2 * SAMPLES, 0.05, size)
        assert view.levels[view.level].scale == 0.5  # level 4 has no coarser tessellation: the pixels go first
        moving = screen.read().astype(int)
        s = settings.with_values("camera", azimuth=float(2 * SAMPLES - 1) - 150.0)
        full = offscreen.draw(mesh, s.with_values("render", samples=0)).astype(int)
        x, y, w, h = legend_viewport((0, 0, *size), legend_image(mesh.legend).shape[1::-1], "left")
        rows = slice(size[1] - y - h, size[1] - y)  # GL's rows run up, the image's down
        assert np.abs(moving[rows, x:x + w] - full[rows, x:x + w]).max() <= 4
        assert (np.abs(moving - full).max(axis=-1) > 0).mean() > 0.01  # the rest is scaled up
    finally:
        screen.release()
        mesh.release()


def test_a_coarser_rung_that_saves_nothing_is_left_and_not_tried_again():
    """A scaled-down frame can cost what its scale-up adds: then full detail is drawn (the
    moving frame is no faster for being coarser), and that rung is skipped for the next."""
    b = FrameBudget()
    ready, now = [True, True, True], 0.0
    cost = {0: 1.5 * BUDGET_MS, 1: 1.5 * BUDGET_MS, 2: 0.5 * BUDGET_MS}
    seen = []
    for _ in range(8 * SAMPLES):
        level = b.choose(ready, now)
        seen.append(level)
        b.record(level, cost[level], now)
        now += 0.02
    assert seen[-1] == 2 and seen.count(1) == SAMPLES  # rung 1 measured once, then skipped
    cost = {0: 1.5 * BUDGET_MS, 1: 1.5 * BUDGET_MS, 2: 1.6 * BUDGET_MS}  # say the view zoomed in
    for _ in range(4 * SAMPLES):
        level = b.choose(ready, now)
        b.record(level, cost[level], now)
        now += 0.02
    assert b.level == 0  # nothing is faster than full detail


def test_the_frame_time_shown_changes_a_few_times_a_second():
    """So that a panel showing it is not redrawn every frame (it is copied in between)."""
    from viewer.status import FrameClock

    clock = FrameClock()
    shown = [clock.tick(0.020 + 0.001 * (k % 3), "fast", now=k / 60) for k in range(60)]
    assert 3 <= len(set(shown)) <= 5  # 4 Hz for a second of 60 frames
    assert clock.tick(0.4, "refine", now=1.01) == pytest.approx(400.0)  # the still image's time at once
    assert FrameClock().tick(0.02, "fast") == pytest.approx(20.0)  # without `now`: every frame, as before


def test_the_session_names_the_full_build_on_screen_only():
    """The ladder's rungs are built from the full parameters: not from a slider's preview."""
    from viewer.session import Session

    now = [0.0]
    session = Session(Settings.default("terrain").with_values("terrain", size=9), clock=lambda: now[0])
    assert session.on_screen is None  # nothing built yet
    session.built(session.build_request())
    assert session.on_screen == session.key
    session.set_value("terrain", "roughness", 0.8)
    request = session.build_request()
    assert request.preview  # a 129² stand-in while the slider moves
    session.built(request)
    assert session.on_screen is None
    now[0] += 1.0
    session.built(session.build_request())
    assert session.on_screen == session.key
