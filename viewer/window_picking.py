"""Picking in the window (issue 12): the pointer's and the clicks' picks, and the overlays that
mark what they found. The pick pass (viewer/picking.py) runs only in a frame where the pointer
moved over the view or a click landed, with picking on (P): other frames pay nothing."""

from __future__ import annotations

from viewer.picking import Picker, element_at
from viewer.scenes import SCENES
from viewer.selection import HIGHLIGHT, HOVER, PatchPick, highlight_patch

CLICK_SLOP = 4  # points the pointer may move between press and release and still be a click


class WindowPicking:
    def __init__(self, app):
        self.app = app
        self.picker = Picker(app.ctx, app.renderer)
        self._pointer: tuple[float, float] | None = None  # moved to, since the last frame (window points)
        self._press: tuple[float, float] | None = None  # where the left button went down in the view
        self._select_at: tuple[float, float] | None = None  # a click to pick at in the next frame

    def moved(self, x: float, y: float) -> None:
        self._pointer = (x, y)

    def pressed(self, x: float, y: float, button: int) -> None:
        self._press = (x, y) if button == 1 else None

    def released(self, x: float, y: float, button: int, dragged_handle: bool) -> None:
        press, self._press = self._press, None
        if (button == 1 and press is not None and not dragged_handle and self.app.session.inspect.on
                and abs(x - press[0]) < CLICK_SLOP and abs(y - press[1]) < CLICK_SLOP):
            self._select_at = (x, y)  # a click, not an orbit: select what is under it

    def pick_at(self, x: float, y: float):
        """The element of the current kind under window point (x, y): a selection.Pick, a
        PatchPick on GPU patches, or None."""
        app = self.app
        mesh, session = app.mesh, app.session
        if mesh is None or not app._in_view(x):
            return None
        left, _, w, h = app.view_viewport()
        scale = app._scale()
        hit = self.picker.pick(mesh, session.settings.display, session.settings.camera, (w, h),
                               int(x * scale) - left, int(y * scale))
        return element_at(mesh, hit, session.inspect.kind)

    def update(self, dragging: bool):
        """This frame's hover and click picks, and (overlays, their key) that mark them."""
        inspect = self.app.session.inspect
        if not inspect.on:
            self._select_at = None
            return (), None
        if self._select_at is not None:
            inspect.selected = self.pick_at(*self._select_at)
            self._select_at = None
            self._clicked(inspect.selected)
        pointer, self._pointer = self._pointer, None
        if pointer is not None and not dragging:
            inspect.hover = self.pick_at(*pointer)
        if inspect.hover is None and inspect.selected is None:
            return (), None
        marks = []
        same = inspect.hover is not None and inspect.selected is not None and \
            (inspect.hover.kind, inspect.hover.index) == (inspect.selected.kind, inspect.selected.index)
        if inspect.hover is not None and not same:
            marks += self._highlight(inspect.hover, HOVER)
        if inspect.selected is not None:
            marks += self._highlight(inspect.selected, HIGHLIGHT)
        key = tuple((p.kind, p.index) if p else None for p in (inspect.hover, inspect.selected))
        return marks, key

    def _clicked(self, pick) -> None:
        """Tell the scene what a click picked (Scene.picked: the scene graph selects the node)."""
        if pick is None or not getattr(pick, "fields", ()):
            return
        session = self.app.session
        scene = SCENES[session.settings.scene]
        session.edit_scene(lambda p: scene.picked(p, dict(pick.fields)))

    def _highlight(self, pick, color) -> list:
        if isinstance(pick, PatchPick):
            return highlight_patch(pick, color)
        elements = self.app.mesh.elements()
        return elements.highlight(pick, color) if elements is not None else []

    def release(self) -> None:
        self.picker.release()
