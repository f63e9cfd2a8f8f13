"""The imgui panel drawn offscreen by our moderngl imgui renderer, against a golden."""

from __future__ import annotations

import os

import numpy as np
import pytest
from imgui_bundle import imgui

from imagecompare import GOLDEN, UI_MAX_DIFF_FRACTION, check_golden, compare, load
from viewer.imgui_renderer import ImguiRenderer
from viewer.offscreen import RenderTarget
from viewer.actions import ActionKind
from viewer.panel import MAX_WIDTH, MIN_WIDTH, PANEL_WIDTH, Panel
from viewer.status import Status
from viewer.settings import Settings

SIZE = (int(PANEL_WIDTH) + 10, 640)
STATUS = Status(stats={"vertices": 290, "triangles": 576}, frame_ms=16.0, renderer="test renderer")


@pytest.fixture
def gui(make_gui):
    return make_gui(SIZE)


def draw_panel(gui, settings: Settings, status: Status = STATUS, frames: int = 3, ui_scale: float = 1.0):
    """A few frames, as imgui sizes windows from the previous frame; returns image and actions.
    The Learn section is folded, as by a user who has read it (tests/test_learn.py tests it open)."""
    ctx, renderer, target = gui
    panel = Panel(ui_scale)
    panel.lesson.open_at_first = False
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
                                                 ("sphere", "layout", "list"), ("sphere", "normals", "facet")])
def test_panel_shows_widget_values(gui, section, key, value):
    """Sensitivity: one different widget value fails the panel golden."""
    image, _, _ = draw_panel(gui, SPHERE.with_values(section, **{key: value}))
    result = compare(image, load(GOLDEN / "panel-sphere.png"), UI_MAX_DIFF_FRACTION)
    assert not result.matches, f"{section}.{key}={value!r} did not change the panel ({result.fraction:.4%})"


SPOT_CAGE = Settings.preset("subdivision", "spot-cage-cc")


@pytest.fixture
def built_levels():
    """The level slider shows face counts once a build has found them (a cache shared by the
    session): build the meshes first, so the picture does not depend on which tests ran before."""
    from viewer.scenes import SCENES

    for mesh, scheme in (("spot_cage", "catmull-clark"), ("bunny", "catmull-clark"), ("spot_cage", "loop")):
        SCENES["subdivision"]().build(SPOT_CAGE.params.__class__(mesh=mesh, scheme=scheme, level=0))


def test_panel_golden_subdivision(gui, update_golden, built_levels):
    """The subdivision scene's panel: the presets combo, the mesh chooser with its Open… button,
    the scheme and level, the mesh checks in the stats."""
    status = Status(stats={"base": "spot_cage: 386 V, 384 F (quads)", "χ": "2, genus 0", "faces": "6,144"},
                    frame_ms=16.0, renderer="test renderer", recent_files=["/data/meshes/armadillo.obj"])
    image, panel, actions = draw_panel(gui, SPOT_CAGE, status)
    assert actions == []
    assert {"subdivision.mesh", "subdivision.scheme", "subdivision.level"} <= set(panel.item_rects)
    assert "subdivision.up" not in panel.item_rects  # a built-in mesh knows its up axis
    check_golden("panel-subdivision", image, update_golden, UI_MAX_DIFF_FRACTION)


@pytest.mark.parametrize("section, key, value", [("subdivision", "mesh", "bunny"), ("subdivision", "scheme", "loop")])
def test_panel_subdivision_twin(gui, section, key, value, built_levels):
    """Its twins: another mesh in the chooser, another scheme, fail the golden."""
    status = Status(stats={"base": "spot_cage: 386 V, 384 F (quads)", "χ": "2, genus 0", "faces": "6,144"},
                    frame_ms=16.0, renderer="test renderer", recent_files=["/data/meshes/armadillo.obj"])
    image, _, _ = draw_panel(gui, SPOT_CAGE.with_values(section, **{key: value}), status)
    result = compare(image, load(GOLDEN / "panel-subdivision.png"), UI_MAX_DIFF_FRACTION)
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
    assert _click(panel, SPHERE, x0 + 8, (y0 + y1) / 2) == [(ActionKind.SET, "display", "wireframe", True)]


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
    SubdivisionScene().build(p)  # the slider's range is what a build of this mesh found
    top, text = SubdivisionScene.slider(p, "level")
    assert 5002 * 4**top <= MAX_FACES < 5002 * 4 ** (top + 1)
    assert text == f"({5002 * 4:,} faces)"
    image, _, _ = draw_panel(gui, Settings.default("subdivision"))  # draws with the hint
    assert image.std() > 10


# -- text the new user reads (issue 11: glyphs, wrapping, labels, applicability, status line) --


def _strings_the_panel_prints() -> set[str]:
    """Every literal in panel.py, and for every scene and preset: its title, each parameter's
    label, choices and help, and the stats lines of its build."""
    import ast
    import inspect

    import viewer.panel
    from viewer.params import specs
    from viewer.scenes import SCENES
    from viewer.settings import CameraParams, DisplayParams

    out = {n.value for n in ast.walk(ast.parse(inspect.getsource(viewer.panel)))
           if isinstance(n, ast.Constant) and isinstance(n.value, str)}
    out |= {keys + what for keys, what in viewer.panel.HELP}
    for name, cls in SCENES.items():
        out.add(cls.title)
        for spec in (*specs(cls.Params), *specs(DisplayParams), *specs(CameraParams)):
            out |= {spec.label, spec.help, *map(str, spec.choices or ())}
        for preset in cls.presets:
            for key, value in cls().build(Settings.preset(name, preset).params).info.items():
                out.add(f"{key}: {value}")
    return out


def test_every_glyph_the_panel_prints_is_in_the_font(gui):
    """No '?' boxes: χ, √, ², é, ×, → ... are all in the panel's font (imgui's default has no Greek)."""
    draw_panel(gui, SPHERE, frames=1)
    font = imgui.get_font()
    text = "".join(_strings_the_panel_prints())
    assert {"χ", "√", "é", "°"} <= set(text)  # the strings do use them (the check is not vacuous)
    missing = sorted({c for c in text + "²×→…—–" if c.isprintable() and not font.is_glyph_in_font(ord(c))})
    assert missing == []
    assert not font.is_glyph_in_font(ord("\u4e2d"))  # a CJK glyph really is missing: the check checks


def test_long_text_wraps_inside_the_panel(gui):
    """A long renderer string, error, note and screenshot path stay inside the panel's width."""
    long = "a-rather-long-path/" * 8 + "shot.png"
    status = Status(stats={"vertices": 1, "valences": {3: 8, 4: 120, 5: 12, 6: 3000, 7: 5, 8: 1}},
                    renderer="llvmpipe (LLVM 15.0.6, 256 bits) 4.5 (Core Profile) Mesa 23.2.1-1~bpo12+rc3 " * 2,
                    error="sphere.latitudes: 999 is not valid; expected an integer in [1, 256] " * 2,
                    screenshot=long)
    image, panel, _ = draw_panel(gui, SPHERE, status)
    outside = image[:, int(panel.width) + 1 :].reshape(-1, 3).astype(int)
    assert (np.abs(outside - outside[0]).max(axis=1) > 8).sum() == 0, "text drawn beyond the panel"


def test_labels_are_words_and_visible_when_names_real_choices():
    from viewer.params import Not, specs
    from viewer.scenes import SCENES
    from viewer.settings import CameraParams, DisplayParams

    for cls in (*(s.Params for s in SCENES.values()), DisplayParams, CameraParams):
        by_name = {s.name: s for s in specs(cls)}
        for spec in by_name.values():
            assert "_" not in spec.label, (cls.__name__, spec.name, spec.label)
            for key, wanted in (spec.visible_when or {}).items():
                assert key in by_name, (spec.name, key)
                if isinstance(wanted, Not):  # names a built-in value of a path parameter, or "" (no file)
                    other = by_name[key]
                    valid = set(other.names or other.choices or ()) | ({""} if other.path else set())
                    assert set(wanted.values) <= valid, (spec.name, key)
                    continue
                choices = by_name[key].choices or (True, False)
                assert set(wanted if isinstance(wanted, tuple) else (wanted,)) <= set(choices), (spec.name, key)


@pytest.mark.parametrize("scene, values, shown, hidden", [
    ("shapes", {}, set(), {"shapes.icosphere_level", "shapes.grid_size", "shapes.weighting"}),
    ("shapes", {"shape": "icosphere", "normals": "vertex"}, {"shapes.icosphere_level", "shapes.weighting"},
     {"shapes.grid_size"}),
    ("shapes", {"shape": "grid"}, {"shapes.grid_size"}, {"shapes.icosphere_level"}),
    ("subdivision", {}, {"subdivision.mesh"}, {"subdivision.up"}),
    ("subdivision", {"mesh": "suzanne"}, set(), {"subdivision.up"}),
    ("subdivision", {"mesh": "/tmp/any.obj"}, {"subdivision.up"}, set()),
    ("sphere", {}, {"display.wireframe"}, {"sphere.weighting"}),
    ("curve", {}, {"display.color", "display.background"},
     {"display.wireframe", "display.normal_vectors", "display.strip_colors", "curve.weights", "curve.continuity"}),
    ("curve", {"kind": "piecewise"}, {"curve.continuity"}, {"curve.weights"}),
    ("terrain", {"algorithm": "diamond-square"}, {"terrain.roughness"}, {"terrain.octaves", "terrain.ridge_offset"}),
])
def test_controls_that_do_nothing_are_hidden(gui, scene, values, shown, hidden):
    settings = Settings.default(scene).with_values(scene, **values) if values else Settings.default(scene)
    _, panel, _ = draw_panel(gui, settings)
    assert shown <= set(panel.item_rects)
    assert not hidden & set(panel.item_rects)


def _click(panel: Panel, settings: Settings, x: float, y: float, status: Status = STATUS) -> list:
    io, got = imgui.get_io(), []
    for down in (None, True, False, None):
        io.add_mouse_pos_event(x, y)
        if down is not None:
            io.add_mouse_button_event(0, down)
        io.delta_time = 1 / 60
        imgui.new_frame()
        got += panel.draw(settings, status, float(SIZE[1]))
        imgui.render()
    return [(a.kind, a.section, a.key, a.value) for a in got]


@pytest.mark.parametrize("scene", ["sphere", "shapes", "terrain", "teapot", "subdivision"])
def test_facet_normals_has_one_control_the_scenes_normals(gui, scene):
    """No separate 'facet normals' checkbox: the scene's normals radio buttons are the one
    control, and clicking 'facet' sets that parameter."""
    settings = Settings.default(scene).with_values(scene, normals="vertex")
    _, panel, _ = draw_panel(gui, settings)
    (x0, y0), (x1, y1) = panel.item_rects["display.facet_normals"]
    (n0, m0), (n1, m1) = panel.item_rects[f"{scene}.normals"]
    assert n0 <= x0 and x1 <= n1 and m0 <= y0 and y1 <= m1  # inside the normals row
    assert _click(panel, settings, x0 + 6, (y0 + y1) / 2) == [(ActionKind.SET, scene, "normals", "facet")]


def test_status_messages_keep_every_widget_in_place(gui):
    """Building, an error, a note and a saved screenshot show in the status area at the bottom:
    no widget moves when they appear (a slider being dragged stays under the pointer)."""
    _, quiet, _ = draw_panel(gui, SPHERE)
    busy = Status(stats=STATUS.stats, frame_ms=16.0, renderer="test renderer", building="building ... 1.2 s",
                  error="sphere.latitudes: 999 is not valid; expected an integer in [1, 256]",
                  note="samples: 16 asked, 4 used", screenshot="screenshots/sphere-0001.png")
    image, loud, _ = draw_panel(gui, SPHERE, busy)
    assert loud.item_rects == quiet.item_rects
    (_, top), (_, bottom) = loud.item_rects["status"]
    assert bottom > SIZE[1] - 20 and top > max(y1 for k, ((_, _), (_, y1)) in loud.item_rects.items()
                                               if k not in ("status", "screenshot"))
    r, g, b = (image[int(top) :, : int(loud.width), i].astype(int) for i in range(3))
    assert ((r > 200) & (g < 100) & (b < 100)).sum() > 100  # the error is there, in red


def test_panel_width_follows_a_drag_of_its_right_edge_and_is_kept(gui):
    """The panel resizes from its right edge (mouse events through imgui's IO queue), within
    MIN_WIDTH..MAX_WIDTH, and keeps the width frame after frame."""
    _, panel, _ = draw_panel(gui, SPHERE)
    io = imgui.get_io()
    io.display_size = (1200, SIZE[1])

    def frame(pos=None, down=None):
        if pos is not None:
            io.add_mouse_pos_event(*pos)
        if down is not None:
            io.add_mouse_button_event(0, down)
        io.delta_time = 1 / 60
        imgui.new_frame()
        panel.draw(SPHERE, STATUS, float(SIZE[1]))
        imgui.render()

    def drag(dx):
        x = panel.width - 1
        frame((x, 300))
        frame((x, 300))
        frame(down=True)
        for i in range(1, 11):
            frame((x + dx * i / 10, 300))
        frame(down=False)
        frame()

    drag(120)
    assert panel.width == pytest.approx(PANEL_WIDTH + 120, abs=2)
    for _ in range(5):
        frame()
    assert panel.width == pytest.approx(PANEL_WIDTH + 120, abs=2)
    drag(-400)
    assert panel.width == MIN_WIDTH
    drag(2000)
    assert panel.width == MAX_WIDTH


def test_popups_are_opaque_and_slider_grabs_let_the_value_show(gui):
    draw_panel(gui, SPHERE, frames=1)
    style = imgui.get_style()
    assert style.color_(imgui.Col_.popup_bg).w == 1.0
    assert style.color_(imgui.Col_.slider_grab).w < 0.7


# -- choosing the subdivision mesh and a scene's preset (issue 11, item 1) --

SUBDIVISION = Settings.default("subdivision")


def _middle(panel: Panel, key: str) -> tuple[float, float]:
    (x0, y0), (x1, y1) = panel.item_rects[key]
    return x0 + 8, (y0 + y1) / 2


def test_the_mesh_chooser_lists_the_built_ins_and_recent_files(gui):
    """subdivision.mesh is a combo (not static text): the built-in meshes and shipped assets, then
    the recently opened files, most recent first; choosing one sets the parameter."""
    from viewer.scenes.subdivision import BUILT_IN

    status = Status(stats=STATUS.stats, renderer="test renderer",
                    recent_files=["/data/meshes/horse.obj", "/data/old/cow.obj"])
    _, panel, _ = draw_panel(gui, SUBDIVISION, status)
    assert "subdivision.mesh" in panel.item_rects and "subdivision.mesh=cube" not in panel.item_rects  # closed
    assert _click(panel, SUBDIVISION, *_middle(panel, "subdivision.mesh"), status) == []  # opens it
    listed = {k for k in panel.item_rects if k.startswith("subdivision.mesh=")}
    assert listed == {f"subdivision.mesh={name}" for name in BUILT_IN}
    assert {"subdivision.mesh.recent0", "subdivision.mesh.recent1"} <= set(panel.item_rects)
    (_, last_built_in), _ = panel.item_rects[f"subdivision.mesh={BUILT_IN[-1]}"]
    assert panel.item_rects["subdivision.mesh.recent0"][0][1] > last_built_in  # below the built-ins
    assert (_click(panel, SUBDIVISION, *_middle(panel, "subdivision.mesh.recent0"), status)
            == [(ActionKind.SET, "subdivision", "mesh", "/data/meshes/horse.obj")])
    _click(panel, SUBDIVISION, *_middle(panel, "subdivision.mesh"), status)
    assert (_click(panel, SUBDIVISION, *_middle(panel, "subdivision.mesh=bunny"), status)
            == [(ActionKind.SET, "subdivision", "mesh", "bunny")])


def test_the_path_field_opens_a_typed_path_on_enter(gui, tmp_path):
    _, panel, _ = draw_panel(gui, SUBDIVISION)
    _click(panel, SUBDIVISION, *_middle(panel, "subdivision.mesh.path"))  # focus the field
    io, got = imgui.get_io(), []
    path = str(tmp_path / "m.obj")
    for c in path:
        io.add_input_character(ord(c))
    for step in ("type", "enter down", "enter up", "after"):
        if step.startswith("enter"):
            io.add_key_event(imgui.Key.enter, step == "enter down")
        io.delta_time = 1 / 60
        imgui.new_frame()
        got += panel.draw(SUBDIVISION, STATUS, float(SIZE[1]))
        imgui.render()
        if step == "type":
            assert got == []  # typing alone opens nothing
    assert [(a.kind, a.section, a.key, a.value) for a in got] == [(ActionKind.SET, "subdivision", "mesh", path)]
    assert panel.path_text["subdivision.mesh"] == ""  # emptied for the next one


def test_the_preset_combo_offers_the_scenes_presets(gui):
    from viewer.scenes.subdivision import SubdivisionScene

    _, panel, _ = draw_panel(gui, SUBDIVISION)
    _click(panel, SUBDIVISION, *_middle(panel, "subdivision.preset"))
    listed = {k.split("=", 1)[1] for k in panel.item_rects if k.startswith("subdivision.preset=")}
    assert listed == set(SubdivisionScene.presets) and "bunny-loop" in listed
    assert (_click(panel, SUBDIVISION, *_middle(panel, "subdivision.preset=bunny-loop"))
            == [(ActionKind.PRESET, "", "", "bunny-loop")])


def test_open_shows_a_file_dialog_only_where_there_is_one(gui, tmp_path, monkeypatch):
    """Linux: portable-file-dialogs runs zenity (or kdialog...). Without one the button is hidden;
    with one (a stand-in zenity that answers a path) its answer sets the mesh, and no frame waits."""
    import time

    import viewer.panel

    monkeypatch.setattr(viewer.panel.shutil, "which", lambda tool: None)
    if viewer.panel.sys.platform.startswith("linux"):
        _, panel, _ = draw_panel(gui, SUBDIVISION)
        assert "subdivision.mesh.open" not in panel.item_rects and "subdivision.mesh.path" in panel.item_rects
        monkeypatch.undo()
        chosen = tmp_path / "chosen.obj"
        zenity = tmp_path / "zenity"
        zenity.write_text(f"#!/bin/sh\nsleep 0.3\necho {chosen}\n")
        zenity.chmod(0o755)
        monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    _, panel, _ = draw_panel(gui, SUBDIVISION)
    assert "subdivision.mesh.open" in panel.item_rects
    if not viewer.panel.sys.platform.startswith("linux"):
        return  # a real dialog would open: not in a test
    got = _click(panel, SUBDIVISION, *_middle(panel, "subdivision.mesh.open"))
    deadline, longest = time.monotonic() + 10, 0.0
    while not got and time.monotonic() < deadline:
        t0 = time.perf_counter()
        imgui.new_frame()
        got += [(a.kind, a.section, a.key, a.value) for a in panel.draw(SUBDIVISION, STATUS, float(SIZE[1]))]
        imgui.render()
        longest = max(longest, time.perf_counter() - t0)
        time.sleep(0.02)
    assert got == [(ActionKind.SET, "subdivision", "mesh", str(chosen))]
    assert longest < 0.1  # the frames went on while the dialog was open


def test_the_quantity_combo_lists_the_mesh_s_quantities_only(gui):
    """A mesh with quantities: the combo and, once one is chosen, the colormap and range; a
    scene without (GPU patches, curves): none of them."""
    with_mesh = Status(quantities=("valence", "area"))
    _, panel, _ = draw_panel(gui, Settings.default("shapes"), with_mesh)
    assert "display.quantity" in panel.item_rects and "display.colormap" not in panel.item_rects
    _, panel, _ = draw_panel(gui, Settings.default("shapes").with_values("display", quantity="area"), with_mesh)
    assert {"display.quantity", "display.colormap", "display.color_range"} <= set(panel.item_rects)
    _, panel, _ = draw_panel(gui, Settings.default("teapot"), Status())
    assert "display.quantity" not in panel.item_rects
    # a scene that colours by a quantity of its own (smooth.color): how to colour is offered too
    _, panel, _ = draw_panel(gui, Settings.default("smooth"), Status(quantities=("mean curvature",), colored=True))
    assert {"display.colormap", "display.color_range"} <= set(panel.item_rects)
