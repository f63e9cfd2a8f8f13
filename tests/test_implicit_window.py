"""The implicit scene's CSG tree editor in the real window under Xvfb, with real input (xdotool):
a row of the tree selects a node, a drag of its radius field and the "add" combo edit the tree,
each edit becomes implicit.tree and the sphere-traced view changes with it.

This file is both the tests (pytest collects it) and their driver: run as a script, as
run_driver does in its own process (the window's GLX context and the tests' EGL context stay
apart), it drives the window:  python tests/test_implicit_window.py OUTDIR   (DISPLAY set)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve()


@pytest.fixture(scope="module")
def driven(tmp_path_factory):
    from xserver import run_driver

    out = tmp_path_factory.mktemp("window-implicit")
    return run_driver(HERE, out)


def test_a_row_selects_and_a_drag_of_its_radius_edits_the_tree(driven):
    assert "implicit.row:root.a.children[1]" in driven["rows"]
    assert driven["selected"] == "root.a.children[1]" and driven["radius_field_shown"]
    assert driven["radius_after_drag"] > 1.3  # dragged right from the example's 1.3
    assert driven["view_change_after_drag"] > 0.002  # the traced sphere grew


def test_the_add_combo_adds_a_primitive_the_view_shows(driven):
    assert driven["solid_after_add"] == ["box", "sphere", "torus"]
    assert driven["view_change_after_add"] > 0.01  # most of the solid is gone
    assert driven["error"] is None


def _drive(out: Path) -> None:
    import glfw

    sys.path.insert(0, str(HERE.parents[1]))
    sys.path.insert(0, str(HERE.parent))
    from viewer.app import App, open_window
    from viewer.settings import Settings
    from window_driver_tools import changed_fraction, click, frames, grab, view_of, wait_for_build, xdo

    results: dict = {}

    def reveal(key: str) -> None:
        """Scroll the panel (the wheel over it) until the widget `key` is inside the window: the
        editor sits below the scene's parameters, lower than the screen is tall."""
        for _ in range(40):
            (_, top), (_, bottom) = app.panel.item_rects[key]
            if 40 < top and bottom < glfw.get_window_size(window._window)[1] - 120:
                return
            wx, wy = glfw.get_window_pos(window._window)
            # the wheel over a plain widget on screen scrolls the panel (over the tree's rows it
            # would scroll their own list)
            height = glfw.get_window_size(window._window)[1]
            over = next(k for k in ("implicit.remove", "implicit.header", "header:display", "implicit.wrap")
                        if k in app.panel.item_rects and 40 < app.panel.item_rects[k][0][1] < height - 120)
            (ox, oy), (_, oy1) = app.panel.item_rects[over]
            xdo("mousemove", str(int(wx + ox + 4)), str(int(wy + (oy + oy1) / 2)))
            frames(app, 2)
            xdo("click", "5" if bottom > 400 else "4")  # wheel down / up
            frames(app, 3)
        raise RuntimeError(f"could not scroll {key} into the window")
    window = open_window((900, 960), vsync=False)  # tall: the editor is below the scene's parameters
    app = App(window, Settings.default("implicit"), out / "shots")
    frames(app, 6)
    wait_for_build(app)
    start = grab(app, out, "start")
    results["rows"] = sorted(k for k in app.panel.item_rects if k.startswith("implicit.row:"))

    reveal("implicit.row:root.a.children[1]")
    click(app, "implicit.row:root.a.children[1]", dx=40)  # the label, not the arrow
    frames(app, 3)
    results["selected"] = app.panel.csg.selected
    results["radius_field_shown"] = "implicit.field.radius" in app.panel.item_rects

    reveal("implicit.field.radius")
    (x0, y0), (x1, y1) = app.panel.item_rects["implicit.field.radius"]
    wx, wy = glfw.get_window_pos(window._window)
    y = str(int(wy + (y0 + y1) / 2))
    xdo("mousemove", str(int(wx + x0 + 20)), y)
    frames(app, 3)
    xdo("mousedown", "1")
    frames(app, 2)
    for step in range(1, 7):
        xdo("mousemove", str(int(wx + x0 + 20 + 6 * step)), y)
        frames(app, 2)
    xdo("mouseup", "1")
    frames(app, 4)
    wait_for_build(app)
    frames(app, 4)
    tree = json.loads(app.session.settings.params.tree)
    results["radius_after_drag"] = tree["a"]["children"][1]["radius"]
    dragged = grab(app, out, "dragged")
    results["view_change_after_drag"] = changed_fraction(view_of(app, start), view_of(app, dragged))

    reveal("implicit.row:root.a")
    click(app, "implicit.row:root.a", dx=40)  # the box ∩ sphere: a third operand cuts it down
    reveal("implicit.add")
    click(app, "implicit.add")
    frames(app, 3)
    click(app, "implicit.add=torus")
    wait_for_build(app)
    frames(app, 4)
    tree = json.loads(app.session.settings.params.tree)
    results["solid_after_add"] = [c["type"] for c in tree["a"]["children"]]
    added = grab(app, out, "added")
    results["view_change_after_add"] = changed_fraction(view_of(app, dragged), view_of(app, added))
    results["error"] = app.session.status.error
    (out / "results.json").write_text(json.dumps(results, indent=1))
    window.close()


if __name__ == "__main__":
    _drive(Path(sys.argv[1]))
