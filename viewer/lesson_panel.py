"""The panel's Learn section: the scene's lesson (and its current method's) rendered by imgui_md,
the course's questions — a first click sets the scene up to answer it, a second reveals the
answer — and the guided tour's arrows with the caption of the step on screen.

Like the rest of the panel it only returns actions; which answers are revealed is the panel's
own state (what the student has looked at, not a setting of the scene).
"""

from __future__ import annotations

from functools import lru_cache

from imgui_bundle import imgui, imgui_md

from viewer.actions import Action, ActionKind
from viewer.lesson import Lesson, LessonError, lessons_for
from viewer.settings import Settings
from viewer.widgets import wrapped

MUTED = (0.62, 0.66, 0.72, 1.0)
ANSWER_BG = (0.16, 0.20, 0.26, 1.0)
TEXT_LINES = 14
CAPTION_SIZE = 20.0  # points: the tour's caption over the view, readable from the back of a room  # the lesson text scrolls in a box of this many lines, so the parameters stay near
_markdown_started = False


def start_markdown(ui_scale: float = 1.0) -> None:
    """imgui_md for the current imgui context, in the panel's font size with the math font merged
    (Roboto alone has no ∇, ‖, ∈ or →). It is started again for each panel: a new imgui context
    (each test makes its own) needs its own fonts, and stopping the old one first is safe."""
    global _markdown_started
    if _markdown_started:
        imgui_md.de_initialize_markdown()
    options = imgui_md.MarkdownOptions()
    options.font_options.merge_fonts = ["fonts/latex/latinmodern-math.otf"]
    options.font_options.regular_size = 14.0 * ui_scale
    # a line break is a line break: a formula of several "> " lines keeps its lines (CommonMark
    # would join them into one paragraph); the lessons write each paragraph on one line
    options.hard_soft_breaks = True
    imgui_md.initialize_markdown(options)
    _markdown_started = True


@lru_cache(maxsize=256)
def _preset_params(scene: str, preset: str):
    return Settings.preset(scene, preset).params


def on_step(scene: str, params, tour) -> bool:
    """Whether the scene is still as the tour's step on screen left it (its preset's values)."""
    at = tour.position(scene)
    return at is not None and _preset_params(scene, tour.steps(scene)[at[0] - 1].preset) == params


class LessonPanel:
    def __init__(self, remember=lambda key: None, ui_scale: float = 1.0) -> None:
        self._remember = remember  # (key) -> records the last item's rectangle (the window tests click it)
        self.ui_scale = ui_scale
        self.stage: dict[tuple[str, int], int] = {}  # (lesson file, question line) -> 1 set up, 2 answer shown
        self.open_at_first = True  # each scene's section starts open (the panel tests of other widgets fold it)
        start_markdown(ui_scale)

    def draw(self, scene: str, params, tour, view_left: float = 0.0) -> list[Action]:
        """The section, open the first time each scene is shown (imgui remembers it per scene);
        while the tour is on, its caption also shows over the bottom of the view (`view_left`:
        where the view starts), for the audience — the window's only: never in a screenshot."""
        if tour.active:
            self.caption_over_view(scene, params, tour, view_left)
        try:
            lessons = lessons_for(scene, params)
        except LessonError as exc:  # a teacher's edit gone wrong: say where, keep the panel
            wrapped((1.0, 0.45, 0.4, 1.0), str(exc))
            return []
        if not lessons:
            return []
        flags = imgui.TreeNodeFlags_.default_open if self.open_at_first else 0
        opened = imgui.collapsing_header(f"learn##learn.{scene}", flags)
        self._remember("header:learn")
        if not opened:
            return []
        actions = self._tour(scene, params, tour)
        height = TEXT_LINES * imgui.get_text_line_height_with_spacing()
        imgui.begin_child(f"lesson##{scene}", (0.0, height), imgui.ChildFlags_.borders)
        for lesson in lessons:
            imgui_md.render_unindented(lesson.body)
        imgui.end_child()
        count = sum(len(lesson.questions) for lesson in lessons)
        # the questions fold on their own, so a teacher keeps the text and hides the answers' list
        if count and imgui.tree_node_ex(f"the course's questions ({count})##questions.{scene}",
                                        imgui.TreeNodeFlags_.default_open):
            for lesson in lessons:
                actions += self._questions(lesson)
            imgui.tree_pop()
        return actions

    def caption_over_view(self, scene: str, params, tour, view_left: float) -> None:
        """The tour's step and caption over the bottom of the view (foreground: over the 3D view)."""
        at = tour.position(scene)
        if at is None or not on_step(scene, params, tour):
            return
        size = CAPTION_SIZE * self.ui_scale
        text = f"{at[0]}/{at[1]}   {at[2]}"
        width = imgui.get_io().display_size.x - view_left
        text_w = imgui.calc_text_size(text).x * size / imgui.get_font_size()
        pad = 10 * self.ui_scale
        x = view_left + max(pad, (width - text_w) / 2)
        y = imgui.get_io().display_size.y - size - 3 * pad
        draw = imgui.get_foreground_draw_list()
        draw.add_rect_filled((x - pad, y - pad / 2), (x + text_w + pad, y + size + pad / 2),
                             imgui.get_color_u32((0.08, 0.09, 0.11, 0.78)), 6 * self.ui_scale)
        draw.add_text(imgui.get_font(), size, (x, y), imgui.get_color_u32((1.0, 1.0, 1.0, 1.0)), text)

    def _tour(self, scene: str, params, tour) -> list[Action]:
        actions: list[Action] = []
        if not tour.steps(scene):
            return actions
        if imgui.arrow_button(f"##tour.prev.{scene}", imgui.Dir.left):
            actions.append(Action(ActionKind.TOUR, value=-1))
        self._remember("tour.prev")
        imgui.same_line()
        if imgui.arrow_button(f"##tour.next.{scene}", imgui.Dir.right):
            actions.append(Action(ActionKind.TOUR, value=+1))
        self._remember("tour.next")
        imgui.same_line()
        at = tour.position(scene)
        if at is None:
            imgui.text_colored(MUTED, f"tour: {len(tour.steps(scene))} steps (Page Down / Up)")
        elif not on_step(scene, params, tour):  # a question or a widget changed the scene since
            imgui.text_colored(MUTED, f"{at[0]}/{at[1]} (changed since)")
        else:
            imgui.text(f"{at[0]}/{at[1]}")
        if tour.active:
            imgui.same_line()
            if imgui.small_button(f"end tour##{scene}"):
                actions.append(Action(ActionKind.TOUR_END))
            self._remember("tour.end")
        if at is not None:
            wrapped(MUTED, at[2])
        return actions

    def _questions(self, lesson: Lesson) -> list[Action]:
        actions: list[Action] = []
        for number, q in enumerate(lesson.questions):
            key = (str(lesson.path), q.line)
            stage = self.stage.get(key, 0)
            imgui.push_id(f"{lesson.path.name}:{q.line}")
            imgui.bullet()
            imgui.same_line()
            imgui.text_wrapped(q.text)
            label = ("show me", "answer", "hide answer")[stage]
            if imgui.small_button(label):
                if stage == 0:
                    actions.append(Action(ActionKind.SETUP, value=(q.preset, q.assignments)))
                self.stage[key] = 2 if stage == 1 else 1
            self._remember(f"question.{lesson.path.stem}.{number}")
            if stage == 2:
                imgui.push_style_color(imgui.Col_.child_bg, ANSWER_BG)
                imgui.begin_child("answer", (0.0, 0.0), imgui.ChildFlags_.auto_resize_y | imgui.ChildFlags_.borders)
                imgui_md.render_unindented(q.answer)
                imgui.end_child()
                imgui.pop_style_color()
            imgui.pop_id()
        return actions
