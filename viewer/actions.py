"""What the panel and the keys ask for. The session applies actions; the window only maps input
to them, so a test can send the same actions without a window."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any


class ActionKind(Enum):
    SET = "set"  # section.key = value
    SCENE = "scene"  # value: the scene's name
    TOGGLE = "toggle"  # key: a bool of the display section
    TOGGLE_FACET = "toggle_facet"  # facet normals <-> the scene's smooth normals
    RESET_CAMERA = "reset_camera"
    SCREENSHOT = "screenshot"  # the window draws it; the session names and saves it
    RANDOMIZE_SEED = "randomize_seed"
    ADD_POINT = "add_point"
    REMOVE_POINT = "remove_point"
    TOGGLE_PANEL = "toggle_panel"
    PRESET = "preset"  # value: the name of one of the current scene's presets
    TOGGLE_PICKING = "toggle_picking"  # P: hover shows, click selects an element of the mesh
    PICK_KIND = "pick_kind"  # value: "face", "vertex" or "edge"
    CLEAR_SELECTION = "clear_selection"
    EXPORT = "export"  # the mesh on screen as OBJ, beside the screenshots
    PRESS = "press"  # value: the label of one of the scene's own buttons (Scene.buttons)
    TOUR = "tour"  # value: +1 (next) or -1 (previous) step of the scene's guided tour (viewer/tour.py)
    TOUR_END = "tour_end"  # n / p go back to their own toggles
    SETUP = "setup"  # value: (preset or "current", ("section.key=value", ...)): a lesson question's scene


@dataclass(frozen=True)
class Action:
    kind: ActionKind
    section: str = ""
    key: str = ""
    value: Any = None
