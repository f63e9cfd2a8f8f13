"""Which key sends which action in the window (moderngl-window's key constants)."""

from __future__ import annotations

import glfw

from viewer.actions import Action, ActionKind
from viewer.scenes import SCENES


def key_actions(keys) -> dict[int, Action]:
    """The keys that send actions (`keys`: moderngl-window's key constants). Esc is the
    window's own (App._escape): it closes a popup or cancels a drag before it quits."""
    names = list(SCENES)
    actions = {
        keys.F: Action(ActionKind.TOGGLE_FACET),
        keys.W: Action(ActionKind.TOGGLE, key="wireframe"),
        keys.N: Action(ActionKind.TOGGLE, key="normal_vectors"),
        keys.S: Action(ActionKind.SCREENSHOT),
        keys.R: Action(ActionKind.RESET_CAMERA),
        keys.H: Action(ActionKind.TOGGLE_PANEL),
        keys.P: Action(ActionKind.TOGGLE_PICKING),
        keys.PAGE_DOWN: Action(ActionKind.TOUR, value=+1),  # what presentation remotes send
        keys.PAGE_UP: Action(ActionKind.TOUR, value=-1),
    }
    actions.update({glfw.KEY_1 + i: Action(ActionKind.SCENE, value=name) for i, name in enumerate(names[:9])})
    return actions


def tour_step(keys, key) -> Action | None:
    """While the guided tour is on, n / p step it (viewer/tour.py) instead of their own toggles
    (normal vectors, picking): what a teacher presses to present, beside Page Down / Up."""
    if key == keys.N:
        return Action(ActionKind.TOUR, value=+1)
    if key == keys.P:
        return Action(ActionKind.TOUR, value=-1)
    return None
