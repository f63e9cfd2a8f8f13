"""The panel kept in an offscreen image while it does not change, copied into the window each frame.

imgui builds the panel every frame (it handles the input), but most frames draw the same
triangles: the text, frames and sliders are unchanged while the user looks at the view. On a
software rasterizer their setup and blending cost more than copying the finished pixels
(llvmpipe, 2 cores: 1.5-2 ms to draw the panel's lists and fill, 0.75 ms to copy its 330 x 720
pixels; a textured, blended quad over the same pixels costs as much as drawing, so the copy is a
framebuffer blit). So the draw data is compared with the last frame's - every draw list's vertex
and index bytes, each command's clip rectangle, texture and range, the background fills, the
framebuffer size and any texture imgui updated - and:

  changed since the last frame      drawn straight into the window, as without a cache (while
                                    the camera moves, its widgets change every frame: a copy
                                    on top would only add to the frame)
  the same as the frame before      drawn once more into the image, then copied
  the same for longer               copied
  the same as what the window shows kept: nothing drawn, when the window's back buffer keeps its
                                    pixels through a swap (back_buffer.py; llvmpipe's does)

The image is the panel's opaque background fill with imgui's lists drawn over it, as in the
window: the copy is pixel for pixel what drawing straight gives. Only draw data that stays
within that fill (and a fill at the window's lower-left corner: a blit copies from the origin)
is cached; a popup or tooltip over the 3D view, or the gizmo, is drawn straight.
"""

from __future__ import annotations

import ctypes

import moderngl
import numpy as np
from imgui_bundle import imgui

from viewer.imgui_renderer import ImguiRenderer


class PanelCache:
    def __init__(self, gui: ImguiRenderer):
        self.gui, self.ctx = gui, gui.ctx
        self._fills: list[tuple] = []
        self._last = None  # the content of the last frame
        self._checked = None  # the last _content answer
        self._cached = None  # the content the image holds
        self._on_screen = None  # the content the window's panel column holds (kept mode), None: unknown
        # whether the window's back buffer keeps the last frame (back_buffer.py): the App sets it
        self.keeps_back_buffer = False
        self._fbo: moderngl.Framebuffer | None = None
        self.path = ""  # how the last render() drew: "direct", "redrawn", "copied" or "kept" (tests, the benchmark)

    def fill(self, rect: tuple[int, int, int, int], color) -> None:
        """As ImguiRenderer.fill, into the cached image (Panel.clear_background calls it)."""
        self._fills.append((tuple(int(v) for v in rect), tuple(float(c) for c in color)))

    def render(self, draw_data: imgui.ImDrawData) -> None:
        """The fills since the last call, then the draw data, into the bound framebuffer."""
        fills, self._fills = self._fills, []
        if self.gui.update_textures():
            self._last = self._cached = None  # a glyph added to the atlas: the same vertices may sample anew
        screen = self.ctx.fbo  # the framebuffer bound now: the window's (or a test's)
        self._checked = _content(draw_data, fills, screen.size, self._checked)
        content = self._checked[1]
        last, self._last = self._last, content
        if content is None or content != last:
            self._draw(fills, draw_data)
            self._on_screen = content
            self.path = "direct"
            return
        if self.keeps_back_buffer and content == self._on_screen:
            self.path = "kept"  # its pixels are still in the window's back buffer
            return
        self._on_screen = content
        if content != self._cached:
            size = fills[0][0][2:]
            if self._fbo is None or self._fbo.size != size:
                self._release_target()
                self._fbo = self.ctx.framebuffer(self.ctx.texture(size, 4))
            self._fbo.use()
            self._draw(fills, draw_data)
            screen.use()
            self._cached = content
            self.path = "redrawn"
        else:
            self.path = "copied"
        self.ctx.copy_framebuffer(screen, self._fbo)  # from the lower-left corner: the fill's rectangle

    def lost(self) -> None:
        """The window's panel column was drawn over (the panel hidden, the window resized): the
        next unchanged panel is copied again."""
        self._on_screen = None

    def _draw(self, fills, draw_data) -> None:
        for rect, color in fills:
            self.gui.fill(rect, color)
        self.gui.render(draw_data, textures_done=True)

    def _release_target(self) -> None:
        if self._fbo is not None:
            for att in self._fbo.color_attachments:
                att.release()
            self._fbo.release()
        self._fbo = None

    def release(self) -> None:
        self._release_target()


def _content(draw_data, fills, screen_size, last=None) -> tuple:
    """(what the panel's pixels depend on, the same or None when it cannot be cached: no single
    opaque fill at the framebuffer's lower-left corner, or something drawn outside it). `last`:
    the previous call's answer, whose bounds check is not done again for the same bytes (its
    numpy reductions per draw list were a third of an unchanged panel's cost)."""
    if len(fills) != 1 or fills[0][0][:2] != (0, 0):
        return None, None
    (_, _, fw, fh), _ = fills[0]
    (px, py), (sx, sy) = draw_data.display_pos, draw_data.framebuffer_scale
    fb_h = draw_data.display_size[1] * sy
    if fh < fb_h or fw > screen_size[0] or fh > screen_size[1]:
        return None, None  # the fill must span the panel's whole height (imgui's y runs down from the top)
    parts: list = [tuple(screen_size), (px, py, sx, sy), tuple(fills)]
    lists = []
    for draw_list in draw_data.cmd_lists:
        vtx, idx = draw_list.vtx_buffer, draw_list.idx_buffer
        vertices = ctypes.string_at(vtx.data_address(), vtx.size() * imgui.VERTEX_SIZE)
        commands = [(tuple(c.clip_rect), c.get_tex_id(), c.elem_count, c.idx_offset) for c in draw_list.cmd_buffer]
        lists.append((vertices, commands))
        parts.append(vertices)
        parts.append(ctypes.string_at(idx.data_address(), idx.size() * imgui.INDEX_SIZE))
        parts.extend(commands)
    parts = tuple(parts)
    if last is not None and last[0] == parts:
        return last
    for vertices, commands in lists:
        clips = np.array([c[0] for c in commands if c[2]], np.float64).reshape(-1, 4)
        if vertices and len(clips):
            # what it can cover: its vertices' box, within its commands' clip rectangles
            xy = np.frombuffer(vertices, np.float32).reshape(-1, imgui.VERTEX_SIZE // 4)[:, :2]
            lo = np.maximum(xy.min(axis=0), clips[:, :2].min(axis=0))
            hi = np.minimum(xy.max(axis=0), clips[:, 2:].max(axis=0))
            if (hi > lo).all() and ((lo[0] - px) * sx < 0 or (hi[0] - px) * sx > fw or (lo[1] - py) * sy < 0
                                    or (hi[1] - py) * sy > fh):
                return parts, None  # over the 3D view: a popup, a tooltip, the gizmo
    return parts, parts
