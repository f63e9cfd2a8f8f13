"""The implicit scene's CSG tree editor in the panel (viewer/implicit_panel.py), drawn headless by
our imgui renderer and clicked through imgui's input queue: each command returns the SET of
implicit.tree that the edit functions (tested in tests/geometry/test_implicit_edit.py) make, the
first edit of an example starts from its tree, and the editor's picture is a golden with a twin."""

from __future__ import annotations

import json

import pytest
from imgui_bundle import imgui

from geometry.implicit import example, to_dict
from geometry.implicit.edit import node_at
from imagecompare import GOLDEN, UI_MAX_DIFF_FRACTION, check_golden, compare, load
from viewer.actions import ActionKind
from viewer.panel import PANEL_WIDTH, Panel
from viewer.settings import Settings
from viewer.status import Status

SIZE = (int(PANEL_WIDTH) + 10, 1800)  # tall: the tree editor is below the scene's parameters and lesson
STATUS = Status(stats={"tree": "csg-classic"}, frame_ms=16.0, renderer="test renderer")
CSG = Settings.default("implicit")


@pytest.fixture
def gui(make_gui):
    return make_gui(SIZE)


def _frame(panel, settings):
    imgui.get_io().delta_time = 1 / 60
    imgui.new_frame()
    actions = panel.draw(settings, STATUS, float(SIZE[1]))
    imgui.render()
    return actions


def draw(gui, settings, panel=None, frames=3):
    ctx, renderer, target = gui
    panel = panel or Panel()
    for _ in range(frames):
        actions = _frame(panel, settings)
        target.fbo.use()
        ctx.clear(0.3, 0.35, 0.4, 1.0)
        panel.clear_background(renderer, SIZE)
        renderer.render(imgui.get_draw_data())
    return target.read(), panel, actions


def click(panel, settings, key) -> list:
    (x0, y0), (x1, y1) = panel.item_rects[key]
    assert y1 < SIZE[1] - 150, f"{key} is below the panel's scrolled part (y {y1:.0f}): make SIZE taller"
    # a row's arrow (its first ~20 px) folds it instead of selecting it: click past it
    x, y = min(x0 + (30 if key.startswith("implicit.row:") else 8), (x0 + x1) / 2), (y0 + y1) / 2
    io, got = imgui.get_io(), []
    for down in (None, True, False, None):
        io.add_mouse_pos_event(x, y)
        if down is not None:
            io.add_mouse_button_event(0, down)
        got += _frame(panel, settings)
    return [a for a in got if a.kind == ActionKind.SET and a.section == "implicit"]


def tree_set(actions) -> dict:
    assert len(actions) == 1 and actions[0].key == "tree", actions
    return json.loads(actions[0].value)


def with_tree(tree: dict) -> Settings:
    return CSG.with_values("implicit", tree=json.dumps(tree))


def test_the_tree_shows_every_node_of_the_example(gui):
    _, panel, actions = draw(gui, CSG)
    assert actions == []
    rows = {k.split(":", 1)[1] for k in panel.item_rects if k.startswith("implicit.row:")}
    assert rows == {"root", "root.a", "root.a.children[0]", "root.a.children[1]", "root.b",
                    "root.b.children[0]", "root.b.children[1]", "root.b.children[2]"}
    assert "implicit.reset" not in panel.item_rects  # nothing edited yet


def test_selecting_a_node_and_dragging_its_radius_edits_the_example_s_tree(gui):
    _, panel, _ = draw(gui, CSG)
    assert click(panel, CSG, "implicit.row:root.a.children[1]") == []  # a selection is not an edit
    assert panel.csg.selected == "root.a.children[1]"
    _frame(panel, CSG)
    assert "implicit.field.radius" in panel.item_rects and "implicit.field.half" not in panel.item_rects
    (x0, y0), (x1, y1) = panel.item_rects["implicit.field.radius"]
    io, got = imgui.get_io(), []
    y = (y0 + y1) / 2
    for x, down in ((x0 + 20, None), (x0 + 20, True), (x0 + 40, None), (x0 + 60, None), (x0 + 60, False)):
        io.add_mouse_pos_event(x, y)
        if down is not None:
            io.add_mouse_button_event(0, down)
        got += _frame(panel, CSG)
    assert got and all(a.key == "tree" for a in got)
    tree = json.loads(got[-1].value)
    start = to_dict(example("csg-classic"))
    assert node_at(tree, "root.a.children[1]")["radius"] > 1.3  # dragged right: larger
    node_at(tree, "root.a.children[1]")["radius"] = 1.3
    assert tree == start  # the rest of the example's tree as it was


def test_wrap_add_remove_and_reorder_through_the_panel(gui):
    _, panel, _ = draw(gui, CSG)
    click(panel, CSG, "implicit.row:root.b")
    assert click(panel, CSG, "implicit.add") == []  # opens the combo
    tree = tree_set(click(panel, CSG, "implicit.add=torus"))
    assert [c["type"] for c in tree["b"]["children"]] == ["cylinder"] * 3 + ["torus"]
    assert panel.csg.selected == "root.b.children[3]"

    edited = with_tree(tree)
    _frame(panel, edited)
    moved = tree_set(click(panel, edited, "implicit.up"))
    assert [c["type"] for c in moved["b"]["children"]] == ["cylinder", "cylinder", "torus", "cylinder"]
    assert panel.csg.selected == "root.b.children[2]"

    edited = with_tree(moved)
    _frame(panel, edited)
    removed = tree_set(click(panel, edited, "implicit.remove"))
    assert removed == to_dict(example("csg-classic"))
    assert panel.csg.selected == "root.b"

    click(panel, edited, "implicit.row:root")
    click(panel, edited, "implicit.wrap")
    wrapped = tree_set(click(panel, edited, "implicit.wrap=rotate"))
    assert wrapped["type"] == "rotate" and wrapped["child"] == moved


def test_the_root_cannot_be_removed_and_a_refusal_is_shown(gui):
    tree = {"type": "union", "children": [{"type": "sphere"}, {"type": "box"}]}
    s = with_tree(tree)
    _, panel, _ = draw(gui, s)
    assert click(panel, s, "implicit.remove") == []  # disabled at the root
    assert panel.csg.error is None
    click(panel, s, "implicit.row:root.children[0]")
    assert click(panel, s, "implicit.up") == []  # the first child cannot go up: refused, said why
    assert "cannot move by -1: it is child 0 of 2" in panel.csg.error
    assert [(a.key, a.value) for a in click(panel, s, "implicit.reset")] == [("tree", "")]


def test_an_axis_is_three_radio_buttons(gui):
    _, panel, _ = draw(gui, CSG)
    click(panel, CSG, "implicit.row:root.b.children[0]")
    _frame(panel, CSG)
    tree = tree_set(click(panel, CSG, "implicit.field.axis=z"))
    assert node_at(tree, "root.b.children[0]")["axis"] == "z"


GOLDEN_TREE = {"type": "smooth_union", "k": 0.2, "children": [
    {"type": "translate", "offset": [-0.5, 0.0, 0.0], "child": {"type": "sphere", "radius": 0.6}},
    {"type": "torus", "major": 0.7, "minor": 0.2, "axis": "x"}]}


def draw_editor(gui, settings, selected: str):
    """The tree editor alone in a window of the panel's width (the rest of the panel has goldens
    of its own), a few frames as imgui sizes windows from the previous one."""
    from viewer.implicit_panel import ImplicitPanel
    from viewer.widgets import load_font

    ctx, renderer, target = gui
    load_font()
    editor = ImplicitPanel()
    editor.selected = selected
    for _ in range(3):
        imgui.get_io().delta_time = 1 / 60
        imgui.new_frame()
        imgui.set_next_window_pos((0.0, 0.0))
        imgui.set_next_window_size((PANEL_WIDTH, 420.0))
        imgui.begin("csg", None, imgui.WindowFlags_.no_decoration)
        editor.draw("implicit", settings.params)
        imgui.end()
        imgui.render()
        target.fbo.use()
        ctx.clear(0.3, 0.35, 0.4, 1.0)
        renderer.render(imgui.get_draw_data())
    return target.read()[:420]


def test_tree_editor_golden(gui, update_golden):
    image = draw_editor(gui, with_tree(GOLDEN_TREE), "root.children[0]")
    check_golden("implicit-panel-tree", image, update_golden, UI_MAX_DIFF_FRACTION)


def test_tree_editor_golden_twin_another_selection(gui):
    """Sensitivity: the same tree with the torus selected (its fields instead) fails the golden."""
    image = draw_editor(gui, with_tree(GOLDEN_TREE), "root.children[1]")
    result = compare(image, load(GOLDEN / "implicit-panel-tree.png"), UI_MAX_DIFF_FRACTION)
    assert not result.matches, f"another selection did not change the editor ({result.fraction:.4%})"


def test_an_edit_is_a_setting_the_session_keeps_and_a_screenshot_reproduces(gui, tmp_path):
    """The panel's SET goes through the session like any other: the settings then hold the tree,
    a build is requested, and the settings JSON of a screenshot round-trips it."""
    from viewer.session import Session

    session = Session(CSG)
    _, panel, _ = draw(gui, CSG)
    click(panel, CSG, "implicit.row:root.b")
    click(panel, CSG, "implicit.add")
    [action] = click(panel, CSG, "implicit.add=capsule")
    session.apply(action)
    assert json.loads(session.settings.params.tree) == json.loads(action.value)
    assert session.build_request() is not None
    session.settings.save(tmp_path / "shot.json")
    assert Settings.load(tmp_path / "shot.json").params.tree == session.settings.params.tree
