"""The panel's tree of a scene's named parts (the scene graph's nodes: imgui tree nodes, one per
node, depth first) and the editor of the selected node's local transform.

Like the rest of the panel it only returns actions: a click on a row selects that node
(`scenegraph.node`), and the editor's fields rewrite the node's entry of `scenegraph.edits`
(viewer/node_edits.py), so an edit is a setting like any other.
"""

from __future__ import annotations

from imgui_bundle import imgui

from viewer.actions import Action, ActionKind
from viewer.node_edits import parse_edits, set_edit
from viewer.tree_rows import draw_tree_rows

SECTION = "scenegraph"
GIZMO_OPERATIONS = ("translate", "rotate", "scale", "off")
OPEN_ALL = 64
PLAY_SPEED = 0.25  # years of scenegraph.time a second: the earth orbits in 4 s
PLAY_WRAP = 100.0  # scenegraph.time's maximum  # graphs of up to this many nodes show unfolded at first


class TreePanel:
    def __init__(self, remember=lambda key: None) -> None:
        self._opened_for: str | None = None  # the selection whose ancestors were last opened
        self._remember = remember  # (key) -> records the last item's rectangle (the window tests click it)
        self.playing = False  # the solar system's clock runs (scenegraph.time)
        self.gizmo_operation = "translate"  # what the gizmo in the view does (viewer/gizmo.py): or rotate, scale, off

    def draw(self, tree: dict | None, params) -> list[Action]:
        if not tree or not hasattr(params, "edits"):
            return []
        actions: list[Action] = self._play(params)
        selected = tree.get("selected")  # its editor first: a click in the view or the tree, then edit
        if selected is not None and imgui.collapsing_header("selected node", imgui.TreeNodeFlags_.default_open):
            actions += self._editor(selected, params.edits)
        if imgui.collapsing_header("scene tree", imgui.TreeNodeFlags_.default_open):
            actions += self._rows(tree)
        return actions

    def _play(self, params) -> list[Action]:
        """The solar system's clock: while "play" is on, each frame moves scenegraph.time on by
        the frame's duration (PLAY_SPEED years a second), so the orbits and spins animate."""
        if getattr(params, "example", None) != "solar" or getattr(params, "file", ""):
            self.playing = False
            return []
        self.playing = imgui.checkbox("play##sg.play", self.playing)[1]
        self._remember("scenegraph.play")
        imgui.set_item_tooltip(f"Animate the orbits: scenegraph.time moves on {PLAY_SPEED:g} years a second")
        if not self.playing:
            return []
        time = (params.time + imgui.get_io().delta_time * PLAY_SPEED) % PLAY_WRAP
        return [Action(ActionKind.SET, SECTION, "time", round(time, 4))]

    def _rows(self, tree: dict) -> list[Action]:
        rows, hidden = tree["rows"], tree.get("hidden", 0)
        selected = tree.get("selected")
        path = selected["path"] if selected else None
        reveal = path is not None and path != self._opened_for
        self._opened_for = path
        actions: list[Action] = []
        imgui.begin_child("tree", (0.0, min(12, len(rows) + 1) * imgui.get_frame_height_with_spacing()),
                          imgui.ChildFlags_.borders | imgui.ChildFlags_.resize_y)
        # a small graph opens whole: the course's paths at a glance; a node picked in the view
        # opens the way to it, once
        clicked = draw_tree_rows(rows, path, self._remember, "tree",
                            open_row=lambda depth: depth == 0 or len(rows) <= OPEN_ALL,
                            reveal=path if reveal else None)
        if clicked is not None:
            actions.append(Action(ActionKind.SET, SECTION, "node", clicked))
        if hidden:
            imgui.text_disabled(f"... and {hidden:,} more nodes (select one by path or in the view)")
        imgui.end_child()
        return actions

    def _editor(self, selected: dict, edits: str) -> list[Action]:
        """Translation, rotation (degrees about x, y, z) and scale of the selected node's local
        transform; each change rewrites the node's entry of scenegraph.edits."""
        path, t, r, s = selected["path"], selected["t"], selected["r"], selected["s"]
        imgui.text_wrapped(path)
        actions: list[Action] = []
        for k, op in enumerate(GIZMO_OPERATIONS):
            if k:
                imgui.same_line()
            if imgui.radio_button(f"{op}##sg.gizmo", self.gizmo_operation == op):
                self.gizmo_operation = op
            self._remember(f"gizmo.{op}")
        imgui.set_item_tooltip("The gizmo on the selected node in the view: drag its axes")
        changed_t, new_t = imgui.drag_float3("translate##sg.t", list(t), 0.01)
        self._remember("node.translate")
        changed_r, new_r = imgui.drag_float3("rotate °##sg.r", list(r), 0.5)
        self._remember("node.rotate")
        changed_s, new_s = imgui.drag_float3("scale##sg.s", list(s), 0.005, 0.001, 1000.0)
        self._remember("node.scale")
        if changed_t or changed_r or changed_s:
            new_s = [v if abs(v) > 1e-6 else 1e-6 for v in new_s]  # a zero scale would flatten the node
            actions.append(Action(ActionKind.SET, SECTION, "edits", set_edit(edits, path, new_t, new_r, new_s)))
        if any(e.node == path for e in parse_edits(edits)):
            if imgui.button("undo this node's edit##sg.reset"):
                rest = "; ".join(e.text() for e in parse_edits(edits) if e.node != path)
                actions.append(Action(ActionKind.SET, SECTION, "edits", rest))
        return actions
