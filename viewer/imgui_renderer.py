"""A moderngl renderer for Dear ImGui draw data (imgui-bundle >= 1.92).

imgui 1.92 made the font atlas a dynamic texture: the renderer declares
ImGuiBackendFlags_RendererHasTextures and, every frame, services the textures imgui asks for
(create / update sub-rectangles / destroy), as imgui's own OpenGL3 backend does. moderngl-window
3.1's integration predates this and crashes (moderngl/moderngl-window#222), hence this module.

Draw lists are uploaded one at a time; vertex offsets are not used (we do not set
RendererHasVtxOffset, so imgui keeps every command's vtx_offset at 0 with 32-bit indices).
At a 1:1 framebuffer scale textures are sampled nearest: imgui snaps glyphs to whole pixels, so
the image is the same as with bilinear filtering, and a software rasterizer does less work.
"""

from __future__ import annotations

import ctypes

import moderngl
import numpy as np
from imgui_bundle import imgui

from viewer.resources import program_sources


class ImguiRenderer:
    def __init__(self, ctx: moderngl.Context):
        if not imgui.get_current_context():
            raise RuntimeError("create an imgui context (imgui.create_context()) before the renderer")
        self.ctx = ctx
        io = imgui.get_io()
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        limit = int(ctx.info["GL_MAX_TEXTURE_SIZE"])
        pio = imgui.get_platform_io()
        pio.renderer_texture_max_width = pio.renderer_texture_max_height = limit

        self.program = ctx.program(**program_sources("imgui.glsl"))
        self.program["u_texture"].value = 0
        self.vbo = ctx.buffer(reserve=1 << 16, dynamic=True)
        self.ibo = ctx.buffer(reserve=1 << 16, dynamic=True)
        self.vao = ctx.vertex_array(
            self.program, [(self.vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_color")],
            index_buffer=self.ibo, index_element_size=imgui.INDEX_SIZE,
        )
        self._solid = ctx.program(**program_sources("solid.glsl"))
        self._solid_vao = ctx.vertex_array(self._solid, [])
        self.textures: dict[int, moderngl.Texture] = {}
        self._filter = (moderngl.LINEAR, moderngl.LINEAR)
        self._cache = None

    @property
    def cache(self):
        """The panel kept in an offscreen image while unchanged (viewer/panel_cache.py), made on first use."""
        if self._cache is None:
            from viewer.panel_cache import PanelCache  # it builds on this module

            self._cache = PanelCache(self)
        return self._cache

    # -- textures imgui owns -------------------------------------------------------------

    def update_textures(self) -> bool:
        """Service imgui's texture requests; whether there were any (a cached panel redraws)."""
        changed = False
        for tex in imgui.get_platform_io().textures:
            if tex.status != imgui.ImTextureStatus.ok:
                self._update_texture(tex)
                changed = True
        return changed

    def _update_texture(self, tex: imgui.ImTextureData) -> None:
        status = tex.status
        if status == imgui.ImTextureStatus.want_create:
            pixels = tex.get_pixels_array()
            texture = self.ctx.texture((tex.width, tex.height), 4, pixels.tobytes())
            texture.filter = self._filter
            texture.repeat_x = texture.repeat_y = False
            self.textures[texture.glo] = texture
            tex.set_tex_id(texture.glo)
            tex.status = imgui.ImTextureStatus.ok
        elif status == imgui.ImTextureStatus.want_updates:
            texture = self.textures[tex.tex_id]
            pixels = tex.get_pixels_array().reshape(tex.height, tex.width, tex.bytes_per_pixel)
            for r in tex.updates:
                block = np.ascontiguousarray(pixels[r.y : r.y + r.h, r.x : r.x + r.w])
                texture.write(block.tobytes(), viewport=(r.x, r.y, r.w, r.h))
            tex.status = imgui.ImTextureStatus.ok
        elif status == imgui.ImTextureStatus.want_destroy:
            texture = self.textures.pop(tex.tex_id, None)
            if texture is not None:
                texture.release()
            tex.set_tex_id(0)
            tex.status = imgui.ImTextureStatus.destroyed

    # -- drawing -------------------------------------------------------------------------

    def render(self, draw_data: imgui.ImDrawData, textures_done: bool = False) -> None:
        """Draw into the bound framebuffer; `textures_done`: imgui's texture requests were
        serviced already this frame (viewer/panel_cache.py compares before it draws)."""
        if not textures_done:
            self.update_textures()
        (px, py), (dw, dh) = draw_data.display_pos, draw_data.display_size
        sx, sy = draw_data.framebuffer_scale
        fb_w, fb_h = int(dw * sx), int(dh * sy)
        if fb_w <= 0 or fb_h <= 0:
            return

        self._set_filter(exact=(sx, sy) == (1.0, 1.0))
        ctx = self.ctx
        ctx.viewport = (0, 0, fb_w, fb_h)
        ctx.enable_only(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        # Orthographic projection of imgui's display rectangle (y down) to clip space.
        proj = np.array([
            [2.0 / dw, 0.0, 0.0, 0.0],
            [0.0, -2.0 / dh, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [-(2 * px + dw) / dw, (2 * py + dh) / dh, 0.0, 1.0],
        ], dtype=np.float32)
        self.program["u_proj"].write(proj.tobytes())

        try:
            for draw_list in draw_data.cmd_lists:
                self._upload(self.vbo, draw_list.vtx_buffer.data_address(), draw_list.vtx_buffer.size() * imgui.VERTEX_SIZE)
                self._upload(self.ibo, draw_list.idx_buffer.data_address(), draw_list.idx_buffer.size() * imgui.INDEX_SIZE)
                for cmd in draw_list.cmd_buffer:
                    x0, y0, x1, y1 = cmd.clip_rect
                    x0, x1 = max((x0 - px) * sx, 0.0), min((x1 - px) * sx, fb_w)
                    y0, y1 = max((y0 - py) * sy, 0.0), min((y1 - py) * sy, fb_h)
                    if x1 <= x0 or y1 <= y0 or cmd.elem_count == 0:
                        continue
                    ctx.scissor = (int(x0), int(fb_h - y1), int(x1 - x0), int(y1 - y0))  # GL: origin bottom-left
                    texture = self.textures.get(cmd.get_tex_id())
                    if texture is not None:
                        texture.use(0)
                    self.vao.render(moderngl.TRIANGLES, vertices=cmd.elem_count, first=cmd.idx_offset)
        finally:
            ctx.scissor = None
            ctx.disable(moderngl.BLEND)

    def _set_filter(self, exact: bool) -> None:
        wanted = (moderngl.NEAREST, moderngl.NEAREST) if exact else (moderngl.LINEAR, moderngl.LINEAR)
        if wanted != self._filter:
            self._filter = wanted
            for texture in self.textures.values():
                texture.filter = wanted

    def fill(self, rect: tuple[int, int, int, int], color) -> None:
        """Fill a framebuffer rectangle (x, y, w, h in pixels, origin bottom-left) with one color."""
        self.ctx.viewport = rect
        self.ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST)
        self.ctx.scissor = None
        self._solid["u_color"].value = tuple(color)
        self._solid_vao.render(moderngl.TRIANGLES, vertices=3)

    @staticmethod
    def _upload(buffer: moderngl.Buffer, address: int, size: int) -> None:
        if size > buffer.size:
            buffer.orphan(max(size, 2 * buffer.size))
        if size:
            buffer.write((ctypes.c_char * size).from_address(address))

    def release(self) -> None:
        if self._cache is not None:
            self._cache.release()
        for tex in imgui.get_platform_io().textures:
            if tex.status != imgui.ImTextureStatus.destroyed:
                tex.status = imgui.ImTextureStatus.want_destroy
                self._update_texture(tex)
        for texture in self.textures.values():
            texture.release()
        self.textures.clear()
        imgui.get_io().backend_flags &= ~imgui.BackendFlags_.renderer_has_textures
        for obj in (self.vao, self.vbo, self.ibo, self.program, self._solid_vao, self._solid):
            obj.release()
