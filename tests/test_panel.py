"""The imgui panel drawn offscreen by our moderngl imgui renderer, against a golden."""

from __future__ import annotations

import numpy as np
import pytest
from imgui_bundle import imgui

from imagecompare import GOLDEN, UI_MAX_DIFF_FRACTION, check_golden, compare, load
from viewer.imgui_renderer import ImguiRenderer
from viewer.offscreen import RenderTarget
from viewer.actions import ActionKind
from viewer.panel import PANEL_WIDTH, Panel
from viewer.session import Status
from viewer.settings import Settings

SIZE = (int(PANEL_WIDTH) + 10, 640)
STATUS = Status(stats={"vertices": 290, "triangles": 576}, frame_ms=16.0, renderer="test renderer")


@pytest.fixture
def gui(offscreen):
    imgui.create_context()
    io = imgui.get_io()
    io.set_ini_filename("")
    io.display_size = SIZE
    renderer = ImguiRenderer(offscreen.ctx)
    target = RenderTarget(offscreen.ctx, SIZE, 0)
    yield offscreen.ctx, renderer, target
    target.release()
    renderer.release()
    imgui.destroy_context()


def draw_panel(gui, settings: Settings, status: Status = STATUS, frames: int = 3, ui_scale: float = 1.0):
    """A few frames, as imgui sizes windows from the previous frame; returns image and actions."""
    ctx, renderer, target = gui
    panel = Panel(ui_scale)
    for _ in range(frames):
        imgui.get_io().delta_time = 1 / 60
        imgui.new_frame()
        actions = panel.draw(settings, status, float(SIZE[1]))
        imgui.render()
        target.fbo.use()
        ctx.clear(0.3, 0.35, 0.4, 1.0)
        target.fbo.use()
        panel.clear_background(renderer, SIZE)
        renderer.render(imgui.get_draw_data())
    return target.read(), panel, actions


SPHERE = Settings.default("sphere")


def test_panel_golden(gui, update_golden):
    image, panel, actions = draw_panel(gui, SPHERE)
    assert actions == []
    # text is there: many bright glyph pixels in the parameter rows
    bright = (image[:, : int(PANEL_WIDTH)].min(axis=-1) > 200).sum()
    assert bright > 2000, bright
    assert {"sphere.latitudes", "display.wireframe", "display.facet_normals", "screenshot"} <= set(panel.item_rects)
    check_golden("panel-sphere", image, update_golden, UI_MAX_DIFF_FRACTION)


@pytest.mark.parametrize("section, key, value", [("sphere", "latitudes", 13), ("display", "wireframe", True),
                                                 ("sphere", "layout", "list")])
def test_panel_shows_widget_values(gui, section, key, value):
    """Sensitivity: one different widget value fails the panel golden."""
    image, _, _ = draw_panel(gui, SPHERE.with_values(section, **{key: value}))
    result = compare(image, load(GOLDEN / "panel-sphere.png"), UI_MAX_DIFF_FRACTION)
    assert not result.matches, f"{section}.{key}={value!r} did not change the panel ({result.fraction:.4%})"


def test_panel_shows_errors_in_red(gui):
    image, _, _ = draw_panel(gui, SPHERE, Status(error="sphere.latitudes: 999 is not valid; expected an integer in [1, 256]"))
    r, g, b = (image[..., i].astype(int) for i in range(3))
    assert ((r > 200) & (g < 100) & (b < 100)).sum() > 100


def test_texture_requests_are_serviced(gui):
    """imgui >= 1.92 asks the renderer for its font atlas; ours creates it and marks it ok."""
    _, renderer, _ = gui
    draw_panel(gui, SPHERE, frames=1)
    textures = list(imgui.get_platform_io().textures)
    assert textures and all(t.status == imgui.ImTextureStatus.ok for t in textures)
    assert {t.tex_id for t in textures} <= set(renderer.textures)


def test_clicking_a_checkbox_returns_an_action(gui):
    """Mouse events through imgui's IO queue reach the generated widgets."""
    _, _, _ = gui
    image, panel, _ = draw_panel(gui, SPHERE)
    (x0, y0), (x1, y1) = panel.item_rects["display.wireframe"]
    io = imgui.get_io()
    x, y = x0 + 8, (y0 + y1) / 2
    got = []
    for down in (None, True, False, None):
        io.add_mouse_pos_event(x, y)
        if down is not None:
            io.add_mouse_button_event(0, down)
        io.delta_time = 1 / 60
        imgui.new_frame()
        got += panel.draw(SPHERE, STATUS, float(SIZE[1]))
        imgui.render()
    assert [(a.kind, a.section, a.key, a.value) for a in got] == [(ActionKind.SET, "display", "wireframe", True)]


def test_high_dpi_scale_doubles_panel_and_text(offscreen):
    """A content scale of 2 (high-DPI monitor) doubles the panel width and the row height."""
    rects = {}
    for scale in (1.0, 2.0):
        imgui.create_context()  # a fresh style per scale
        imgui.get_io().set_ini_filename("")
        imgui.get_io().display_size = (800, 1200)
        renderer = ImguiRenderer(offscreen.ctx)
        target = RenderTarget(offscreen.ctx, (800, 1200), 0)
        try:
            _, panel, _ = draw_panel((offscreen.ctx, renderer, target), SPHERE, ui_scale=scale)
            rects[scale] = (panel.width, panel.item_rects["sphere.latitudes"])
        finally:
            target.release()
            renderer.release()
            imgui.destroy_context()
    (w1, ((_, y0), (_, y1))), (w2, ((_, z0), (_, z1))) = rects[1.0], rects[2.0]
    assert w2 == 2 * w1
    assert (z1 - z0) == pytest.approx(2 * (y1 - y0), rel=0.15)


@pytest.mark.parametrize("scene", sorted(__import__("viewer.scenes", fromlist=["SCENES"]).SCENES))
def test_every_scene_has_a_working_panel(gui, scene):
    """Each scene's generated widgets draw (a slider range imgui refuses would assert here)."""
    image, panel, actions = draw_panel(gui, Settings.default(scene))
    assert actions == []
    assert any(key.startswith(scene + ".") for key in panel.item_rects)


def test_subdivision_level_slider_stops_at_the_face_budget(gui):
    """The slider's top is the highest level under the budget, its label the face count."""
    from viewer.scenes.subdivision import MAX_FACES, SubdivisionScene

    p = Settings.default("subdivision").with_values("subdivision", mesh="bunny", scheme="loop", level=1).params
    top, text = SubdivisionScene.slider(p, "level")
    assert 5002 * 4**top <= MAX_FACES < 5002 * 4 ** (top + 1)
    assert text == f"({5002 * 4:,} faces)"
    image, _, _ = draw_panel(gui, Settings.default("subdivision"))  # draws with the hint
    assert image.std() > 10
