"""The panel's CSG tree editor for the implicit scene: the tree as imgui tree nodes, the selected
node's parameters as widgets, and buttons to wrap a node in an operation, add an operand, change
a node's type, remove, unwrap or reorder it.

Like the rest of the panel it only returns actions: every edit rewrites `implicit.tree` (JSON) as
one SET, so an edited tree is a setting like any other (a screenshot's JSON reproduces it). The
edits themselves are geometry/implicit/edit.py's pure functions; the first edit of an example
starts from the example's tree. The selection is the panel's own (a path, e.g. root.a.children[1]).
"""

from __future__ import annotations

import json

from imgui_bundle import imgui

from geometry.errors import GeometryError
from geometry.implicit import to_dict
from geometry.implicit import edit
from geometry.implicit.sdf import PRIMITIVES
from viewer.actions import Action, ActionKind
from viewer.scenes.implicit import tree_of
from viewer.tree_rows import draw_tree_rows

SECTION = "implicit"
ERROR = (0.85, 0.25, 0.2, 1.0)
MUTED = (0.55, 0.57, 0.6, 1.0)
DIGITS = 4  # drag widgets give float32 values: 0.3 would be written 0.30000001192092896


def tree_json(tree: dict) -> str:
    """The implicit.tree setting for a tree dict (compact, keys in the tree's order)."""
    return json.dumps(tree, separators=(", ", ": "))


class ImplicitPanel:
    def __init__(self, remember=lambda key: None) -> None:
        self._remember = remember  # (key) -> records the last item's rectangle (the tests click it)
        self.selected = "root"
        self._shown = "root"  # the selection this frame's tree has (see draw)
        self.error: str | None = None  # the last edit refused, until the next one

    def draw(self, scene: str, params) -> list[Action]:
        if scene != SECTION:
            return []
        try:
            tree = to_dict(tree_of(params))
        except GeometryError:
            return self._back_to_example(params)  # the scene shows the error; offer a way out
        if not imgui.collapsing_header("CSG tree", imgui.TreeNodeFlags_.default_open):
            return []
        self._remember("implicit.header")
        # the selection as this tree has it: an edit's new selection resolves once its SET has
        # come back as the setting, and a path another example lacks shows the root meanwhile
        self._shown = self.selected if self._resolves(tree, self.selected) else "root"
        imgui.text_colored(MUTED, "editing the example's tree: the first edit copies it into implicit.tree"
                           if not params.tree.strip() else "implicit.tree (edited)")
        self._rows(tree)
        actions = self._buttons(tree)
        if not actions:  # after an edit the fields wait for the edited tree
            actions = self._fields(tree)
        if self.error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ERROR, self.error)
            imgui.pop_text_wrap_pos()
        return actions + self._back_to_example(params)

    @staticmethod
    def _resolves(tree: dict, path: str) -> bool:
        try:
            edit.node_at(tree, path)
        except GeometryError:
            return False
        return True

    def _back_to_example(self, params) -> list[Action]:
        if not params.tree.strip():
            return []
        if imgui.button(f"back to the example ({params.example})##implicit.reset"):
            self.selected, self.error = "root", None
            return [Action(ActionKind.SET, SECTION, "tree", "")]
        self._remember("implicit.reset")
        return []

    def _rows(self, tree: dict) -> None:
        rows = edit.rows(tree)
        imgui.begin_child("csg", (0.0, min(12, len(rows) + 1) * imgui.get_frame_height_with_spacing()),
                          imgui.ChildFlags_.borders | imgui.ChildFlags_.resize_y)
        clicked = draw_tree_rows(((depth, label, path, kids) for depth, path, label, kids in rows), self._shown,
                            self._remember, "implicit.row")
        if clicked is not None:
            self.selected = self._shown = clicked
            self.error = None
        imgui.end_child()

    def _apply(self, fn, tree: dict, *args) -> list[Action]:
        """One edit of the tree: the SET of implicit.tree, or the refusal shown in red."""
        try:
            new, selected = fn(tree, self._shown, *args)
        except GeometryError as exc:
            self.error = str(exc)
            return []
        self.selected, self.error = selected, None
        return [Action(ActionKind.SET, SECTION, "tree", tree_json(new))]

    def _menu(self, key: str, title: str, choices, enabled: bool = True) -> str | None:
        """A combo showing its title: picking an item is the command."""
        picked = None
        imgui.begin_disabled(not enabled)
        if imgui.begin_combo(f"##implicit.{key}", title, imgui.ComboFlags_.height_large):
            for choice in choices:
                if imgui.selectable(f"{choice}##implicit.{key}={choice}", False)[0]:
                    picked = choice
                self._remember(f"implicit.{key}={choice}")
            imgui.end_combo()
        imgui.end_disabled()
        self._remember(f"implicit.{key}")
        return picked

    def _button(self, label: str, key: str, enabled: bool = True) -> bool:
        imgui.begin_disabled(not enabled)
        pressed = imgui.button(f"{label}##implicit.{key}")
        imgui.end_disabled()
        self._remember(f"implicit.{key}")
        return pressed

    def _buttons(self, tree: dict) -> list[Action]:
        node = edit.node_at(tree, self._shown)
        kind = node["type"]
        group = next(g for g in (edit.NARY, edit.BINARY, edit.TRANSFORMS, PRIMITIVES) if kind in g)
        is_root = self._shown == "root"
        actions: list[Action] = []
        imgui.push_item_width(imgui.get_content_region_avail().x / 3 - imgui.get_style().item_spacing.x)
        choice = self._menu("wrap", "wrap in ...", edit.OPERATIONS)
        if choice:
            actions += self._apply(edit.wrap, tree, choice)
        imgui.same_line()
        choice = self._menu("add", "add ...", PRIMITIVES, enabled=kind in edit.NARY)
        if choice:
            actions += self._apply(edit.add_child, tree, choice)
        imgui.same_line()
        choice = self._menu("change", "change to ...", [t for t in group if t != kind])
        if choice:
            actions += self._apply(edit.change_type, tree, choice)
        imgui.pop_item_width()
        if self._button("remove", "remove", enabled=not is_root):
            actions += self._apply(edit.remove, tree)
        imgui.same_line()
        if self._button("unwrap", "unwrap", enabled=kind not in PRIMITIVES):
            actions += self._apply(edit.unwrap, tree)
        imgui.same_line()
        if self._button("up", "up", enabled=not is_root):
            actions += self._apply(edit.move, tree, -1)
        imgui.same_line()
        if self._button("down", "down", enabled=not is_root):
            actions += self._apply(edit.move, tree, +1)
        return actions

    def _fields(self, tree: dict) -> list[Action]:
        """The selected node's parameters: a drag per number, three for a vector, x/y/z for an axis."""
        node = edit.node_at(tree, self._shown)
        imgui.text(f"{node['type']} at {self._shown}")
        actions: list[Action] = []
        for name, kind, value in edit.fields_of(node):
            label = f"{name}##implicit.field.{name}"
            if kind == "axis":
                new = value
                imgui.text(name)
                for axis in ("x", "y", "z"):
                    imgui.same_line()
                    if imgui.radio_button(f"{axis}##implicit.field.{name}", value == axis):
                        new = axis
                    self._remember(f"implicit.field.{name}={axis}")
                changed = new != value
            elif kind in ("vec3", "positive3"):
                lo = 1e-3 if kind == "positive3" else -1e3
                changed, v = imgui.drag_float3(label, list(value), 0.01, lo, 1e3, "%.3f")
                new = [round(float(c), DIGITS) for c in v]
            else:
                lo = {"positive": 1e-3, "nonnegative": 0.0}.get(kind, -1e3)
                speed = 0.5 if name == "degrees" else 0.01
                changed, v = imgui.drag_float(label, float(value), speed, lo, 1e3, "%.3f")
                new = round(float(v), DIGITS)
            self._remember(f"implicit.field.{name}")
            if changed and new != value:
                actions += self._apply(edit.set_field, tree, name, new)
        return actions
