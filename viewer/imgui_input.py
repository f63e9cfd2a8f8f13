"""Feeds moderngl-window's (glfw) input events to imgui's IO queue (imgui >= 1.87 event API)."""

from __future__ import annotations

import string

import glfw
from imgui_bundle import imgui

# moderngl-window numbers mouse buttons 1 (left), 2 (right), 3 (middle); imgui 0, 1, 2.
MOUSE_BUTTONS = {1: 0, 2: 1, 3: 2}


def _key_map() -> dict[int, int]:
    keys = {getattr(glfw, f"KEY_{c}"): getattr(imgui.Key, c.lower()) for c in string.ascii_uppercase}
    keys.update({getattr(glfw, f"KEY_{d}"): getattr(imgui.Key, f"_{d}") for d in string.digits})
    named = {
        "TAB": "tab", "LEFT": "left_arrow", "RIGHT": "right_arrow", "UP": "up_arrow", "DOWN": "down_arrow",
        "PAGE_UP": "page_up", "PAGE_DOWN": "page_down", "HOME": "home", "END": "end", "INSERT": "insert",
        "DELETE": "delete", "BACKSPACE": "backspace", "SPACE": "space", "ENTER": "enter", "ESCAPE": "escape",
        "KP_ENTER": "keypad_enter", "LEFT_SHIFT": "left_shift", "RIGHT_SHIFT": "right_shift",
        "LEFT_CONTROL": "left_ctrl", "RIGHT_CONTROL": "right_ctrl", "LEFT_ALT": "left_alt", "RIGHT_ALT": "right_alt",
        "LEFT_SUPER": "left_super", "RIGHT_SUPER": "right_super", "MINUS": "minus", "PERIOD": "period",
        "COMMA": "comma", "SLASH": "slash", "EQUAL": "equal",
    }
    keys.update({getattr(glfw, f"KEY_{g}"): getattr(imgui.Key, i) for g, i in named.items()})
    return keys


KEYS = _key_map()


class ImguiInput:
    """Translate window events; the caller decides whether the 3D view also gets them."""

    def __init__(self):
        self.io = imgui.get_io()

    def mouse_position(self, x: float, y: float) -> None:
        self.io.add_mouse_pos_event(float(x), float(y))

    def mouse_button(self, x: float, y: float, button: int, down: bool) -> None:
        self.io.add_mouse_pos_event(float(x), float(y))
        if button in MOUSE_BUTTONS:
            self.io.add_mouse_button_event(MOUSE_BUTTONS[button], down)

    def scroll(self, dx: float, dy: float) -> None:
        self.io.add_mouse_wheel_event(float(dx), float(dy))

    def key(self, key: int, down: bool, modifiers) -> None:
        io = self.io
        io.add_key_event(imgui.Key.mod_ctrl, bool(modifiers.ctrl))
        io.add_key_event(imgui.Key.mod_shift, bool(modifiers.shift))
        io.add_key_event(imgui.Key.mod_alt, bool(modifiers.alt))
        if key in KEYS:
            io.add_key_event(KEYS[key], down)

    def char(self, text: str) -> None:
        for c in text:
            self.io.add_input_character(ord(c))
