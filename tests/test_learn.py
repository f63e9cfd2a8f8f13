"""Issue 19 in use: the Learn section's questions (set up, then answered), the guided tour (n / p,
Page Down / Up), `tessera scenes NAME --lesson`, `render --preset` and the gallery's captions."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from imgui_bundle import imgui

from imagecompare import GOLDEN, UI_MAX_DIFF_FRACTION, check_golden, compare, load
from viewer.actions import Action, ActionKind
from viewer.cli import main
from viewer.gallery import all_presets, contact_sheet, preset_caption, preset_summary
from viewer.lesson import scene_lesson
from viewer.lesson_text import lesson_text, setup_command
from viewer.panel import PANEL_WIDTH, Panel
from viewer.session import Session
from viewer.settings import Settings

SIZE = (int(PANEL_WIDTH) + 10, 900)


@pytest.fixture
def gui(make_gui):
    return make_gui(SIZE)


class Driver:
    """The panel drawn frame by frame with a pointer that clicks remembered items."""

    def __init__(self, gui, session: Session):
        self.ctx, self.renderer, self.target = gui
        self.session = session
        self.panel = Panel(1.0)
        for _ in range(3):
            self.frame()

    def frame(self, pointer=(1.0, 1.0), down=False) -> list[Action]:
        io = imgui.get_io()
        io.delta_time = 1 / 60
        io.add_mouse_pos_event(*pointer)
        io.add_mouse_button_event(0, down)
        imgui.new_frame()
        actions = self.panel.draw(self.session.settings, self.session.status, float(SIZE[1]))
        imgui.render()
        self.target.fbo.use()
        self.ctx.clear(0.3, 0.35, 0.4, 1.0)
        self.panel.clear_background(self.renderer, SIZE)
        self.renderer.render(imgui.get_draw_data())
        for action in actions:
            self.session.apply(action)
        return actions

    def click(self, key: str) -> list[Action]:
        (x0, y0), (x1, y1) = self.panel.item_rects[key]
        at = ((x0 + x1) / 2, (y0 + y1) / 2)
        actions = self.frame(at) + self.frame(at, True) + self.frame(at)
        for _ in range(2):
            self.frame()
        return actions

    def image(self) -> np.ndarray:
        return self.target.read()


def test_a_question_sets_the_scene_up_then_reveals_its_answer(gui):
    session = Session(Settings.default("sphere").with_values("sphere", latitudes=30))
    ui = Driver(gui, session)
    assert "header:learn" in ui.panel.item_rects and "tour.next" in ui.panel.item_rects
    before = ui.image()
    question = scene_lesson("sphere").questions[0]
    actions = ui.click("question.sphere.0")
    assert [a.kind for a in actions] == [ActionKind.SETUP]
    assert session.settings.params == Settings.preset("sphere", question.preset).params  # the preset, latitudes reset
    assert session.settings.display.strip_colors  # and the question's own assignment on top
    hidden = ui.image()
    assert ui.click("question.sphere.0") == []  # the second click only reveals the answer
    shown = ui.image()
    assert not compare(shown, hidden, UI_MAX_DIFF_FRACTION).matches  # the answer's box appeared
    assert not compare(hidden, before, UI_MAX_DIFF_FRACTION).matches  # the widgets show the new values
    ui.click("question.sphere.0")  # a third click hides it again
    assert compare(ui.image(), hidden, UI_MAX_DIFF_FRACTION).matches


def test_the_panel_tour_arrows_step_the_presets_and_show_the_caption(gui):
    session = Session(Settings.default("sphere"))
    ui = Driver(gui, session)
    steps = scene_lesson("sphere").tour
    ui.click("tour.next")
    assert session.settings.params == Settings.preset("sphere", steps[0].preset).params
    assert session.tour.position("sphere") == (1, len(steps), steps[0].caption)
    ui.click("tour.next")
    assert session.settings.params == Settings.preset("sphere", steps[1].preset).params
    ui.click("tour.prev")
    assert session.tour.position("sphere")[0] == 1


def test_the_tour_steps_stop_at_both_ends_and_keep_the_camera():
    session = Session(Settings.default("sphere"))
    session.set_camera(dataclasses.replace(session.settings.camera, distance=7.5))
    steps = scene_lesson("sphere").tour
    for _ in range(len(steps) + 3):
        session.apply(Action(ActionKind.TOUR, value=+1))
    assert session.tour.position("sphere")[0] == len(steps)
    assert session.settings.params == Settings.preset("sphere", steps[-1].preset).params
    assert session.settings.camera.distance == 7.5
    session.apply(Action(ActionKind.TOUR, value=-1))
    assert session.tour.position("sphere")[0] == len(steps) - 1
    assert session.tour.active
    session.apply(Action(ActionKind.TOUR_END))
    assert not session.tour.active


def test_a_setup_that_fails_changes_nothing():
    session = Session(Settings.default("sphere"))
    before = session.settings
    session.apply(Action(ActionKind.SETUP, value=("strips", ("sphere.latitudes=0",))))
    assert session.settings == before and "latitudes" in session.status.error
    session.apply(Action(ActionKind.SETUP, value=("no-such-preset", ())))
    assert session.settings == before and "valid presets" in session.status.error


def test_page_down_steps_the_tour_and_n_p_only_while_it_is_on():
    from types import SimpleNamespace

    import glfw

    from viewer.keys import key_actions, tour_step

    keys = SimpleNamespace(F=1, W=2, N=3, S=4, R=5, H=6, P=7, PAGE_DOWN=glfw.KEY_PAGE_DOWN, PAGE_UP=glfw.KEY_PAGE_UP)
    table = key_actions(keys)
    assert table[glfw.KEY_PAGE_DOWN] == Action(ActionKind.TOUR, value=+1)
    assert table[glfw.KEY_PAGE_UP] == Action(ActionKind.TOUR, value=-1)
    assert table[keys.N].kind is ActionKind.TOGGLE  # outside the tour N stays "normal vectors"
    assert tour_step(keys, keys.N) == Action(ActionKind.TOUR, value=+1)  # while it is on, n / p step it
    assert tour_step(keys, keys.P) == Action(ActionKind.TOUR, value=-1) and tour_step(keys, keys.W) is None


def test_scenes_lesson_prints_text_questions_commands_and_tour(capsys):
    assert main(["scenes", "sphere", "--lesson"]) == 0
    out = capsys.readouterr().out
    lesson = scene_lesson("sphere")
    assert out.startswith(lesson.title)
    assert "**" not in out and "`" not in out  # Markdown marks dropped for the terminal
    for q in lesson.questions:
        assert q.text in out and setup_command("sphere", q) in out
    for step in lesson.tour:
        assert f"{step.preset}: {step.caption}" in out
    assert lesson_text("sphere") == out


def test_scenes_lesson_needs_a_scene(capsys):
    assert main(["scenes", "--lesson"]) == 2
    assert "needs a scene" in capsys.readouterr().err


def test_render_preset_is_the_presets_settings(capsys, tmp_path):
    """A question's "try:" line is a real command: --preset, then the --set assignments."""
    out = tmp_path / "q.png"
    assert main(["render", "sphere", "--preset", "list", "--set", "display.strip_colors=true",
                 "--size", "64x64", "--out", str(out)]) == 0
    written = Settings.load(out.with_suffix(".json"))
    assert written.params == Settings.preset("sphere", "list").params and written.display.strip_colors
    assert main(["render", "sphere", "--preset", "nope", "--out", str(tmp_path / "n.png")]) == 2
    assert "valid presets" in capsys.readouterr().err


def test_gallery_order_follows_the_tour_with_captions():
    order = [p for s, p in all_presets(tour_order=True) if s == "sphere"]
    assert order == [s.preset for s in scene_lesson("sphere").tour]
    assert preset_caption("sphere", "list") == scene_lesson("sphere").caption("list")
    assert sorted(all_presets(tour_order=True)) == sorted(all_presets())


def _sheet(offscreen, captions: bool) -> np.ndarray:
    tiles = []
    for preset in ("strips", "facet"):
        settings = Settings.preset("sphere", preset).with_override("render.width=240").with_override("render.height=180")
        image, _ = offscreen.render(settings)
        detail = preset_caption("sphere", preset) if captions else preset_summary("sphere", preset)
        tiles.append((f"sphere: {preset}", detail, image))
    return np.asarray(contact_sheet(tiles, columns=2, detail_lines=2 if captions else 1))


def test_gallery_captions_golden(offscreen, update_golden):
    sheet = _sheet(offscreen, captions=True)
    label = sheet[180:, :240]
    assert (label.min(axis=-1) < 160).sum() > 200  # the caption's two lines under the tile
    check_golden("gallery-captions", sheet, update_golden)


def test_gallery_captions_twin(offscreen):
    """Without captions the labels say what the preset sets: the golden must notice."""
    plain = _sheet(offscreen, captions=False)
    golden = load(GOLDEN / "gallery-captions.png")
    assert plain.shape != golden.shape or not compare(plain, golden).matches
    shorter = plain[:, :]
    padded = np.full_like(golden, 255)
    padded[: shorter.shape[0]] = shorter  # same size, so the text itself is what differs
    assert not compare(padded, golden).matches


def test_gallery_captions_on_the_command_line(capsys, tmp_path):
    assert main(["gallery", "--captions", "--size", "16x16", "--out", str(tmp_path)]) == 0
    from PIL import Image

    sheet = Image.open(tmp_path / "gallery.png")
    rows = -(-len(all_presets()) // 4)
    assert sheet.size == (4 * 16, rows * (16 + 29 + 2 * 15))  # two caption lines under every tile


def test_a_broken_lesson_shows_its_error_and_keeps_the_panel(gui, monkeypatch, tmp_path):
    import viewer.lesson as lesson_module

    (tmp_path / "sphere.md").write_text("# T\n## Questions\n### Q?\nno setup\n", encoding="utf-8")
    monkeypatch.setattr(lesson_module, "LESSONS", tmp_path)
    ui = Driver(gui, Session(Settings.default("sphere")))
    assert "header:learn" not in ui.panel.item_rects  # the error line instead of the section
    assert "sphere.latitudes" in ui.panel.item_rects  # and every other widget as before

