"""A tree of named rows in the panel: imgui tree nodes from a depth-first list, folding and all.
The scene graph's node tree (tree_panel.py) and the implicit scene's CSG tree (implicit_panel.py)
are both drawn by it; each says what a click on a row means."""

from __future__ import annotations

from typing import Callable, Iterable

from imgui_bundle import imgui


def draw_tree_rows(rows: Iterable[tuple[int, str, str, bool]], selected: str | None, remember: Callable[[str], None],
              key: str, open_row: Callable[[int], bool] = lambda depth: True, reveal: str | None = None) -> str | None:
    """Draw `rows` ((depth, label, path, has_children), depth first) as imgui tree nodes and
    return the path of the row clicked this frame (not its fold arrow), else None. A row opens by
    default where `open_row(depth)`; the ancestors of `reveal` open now (a node picked in the
    view). Each row's rectangle is remembered as `key:path` (the tests click them)."""
    clicked = None
    pushed = 0
    hide_below: int | None = None
    for depth, label, path, has_children in rows:
        if hide_below is not None and depth > hide_below:
            continue  # inside a folded node
        hide_below = None
        while pushed > depth:
            imgui.tree_pop()
            pushed -= 1
        flags = imgui.TreeNodeFlags_.open_on_arrow | imgui.TreeNodeFlags_.span_avail_width
        if not has_children:
            flags |= imgui.TreeNodeFlags_.leaf | imgui.TreeNodeFlags_.no_tree_push_on_open
        if path == selected:
            flags |= imgui.TreeNodeFlags_.selected
        if open_row(depth):
            flags |= imgui.TreeNodeFlags_.default_open
        if reveal is not None and has_children and (reveal + "/").startswith(path + "/"):
            imgui.set_next_item_open(True)
        opened = imgui.tree_node_ex(f"{label}##{path}", flags)
        remember(f"{key}:{path}")
        if imgui.is_item_clicked() and not imgui.is_item_toggled_open():
            clicked = path
        if imgui.is_item_hovered():
            imgui.set_tooltip(path)
        if has_children:
            if opened:
                pushed += 1
            else:
                hide_below = depth
    while pushed > 0:
        imgui.tree_pop()
        pushed -= 1
    return clicked
