"""Draws a GpuMesh: background gradient, Blinn-Phong surface (optional wireframe overlay, strip
colors, facet shading), optional normal vectors. Works into whatever framebuffer is bound, so the
window and the offscreen renders share it."""

from __future__ import annotations

import moderngl
import numpy as np

from viewer import camera
from viewer.gpu import GpuMesh
from viewer.resources import program_sources
from viewer.settings import CameraParams, DisplayParams

BACKGROUNDS = {
    "gradient": ((0.93, 0.94, 0.96), (0.62, 0.67, 0.74)),
    "white": ((1.0, 1.0, 1.0), (1.0, 1.0, 1.0)),
    "black": ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
}
WIRE_COLOR = (0.08, 0.09, 0.11)
NORMAL_COLOR = (0.10, 0.35, 0.85)


class Renderer:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._programs: dict[tuple, moderngl.Program] = {}
        self._background_vao = ctx.vertex_array(self.program("background.glsl"), [])

    def program(self, name: str, stages=None, **defines) -> moderngl.Program:
        key = (name, stages, tuple(sorted(defines.items())))
        if key not in self._programs:
            self._programs[key] = self.ctx.program(**program_sources(name, defines, stages))
        return self._programs[key]

    def mesh_program(self, mesh: GpuMesh, display: DisplayParams) -> moderngl.Program:
        """The surface program variant for these settings (compiled once, then cached)."""
        defines = {"COLOR_MODE": 0 if not display.strip_colors else (2 if mesh.per_triangle_ids else 1)}
        if mesh.flat:
            defines["FLAT"] = 1
        stages = ("vertex_shader", "fragment_shader")
        if display.wireframe:
            defines["WIREFRAME"] = 1
            stages = ("vertex_shader", "geometry_shader", "fragment_shader")
        return self.program("mesh.glsl", stages, **defines)

    def draw(self, mesh: GpuMesh, display: DisplayParams, cam: CameraParams, viewport: tuple[int, int, int, int]) -> None:
        """Draw into the bound framebuffer's `viewport` (x, y, width, height in pixels)."""
        ctx = self.ctx
        width, height = viewport[2], viewport[3]
        ctx.viewport = viewport
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.depth_func = "<"
        ctx.scissor = viewport  # the clear must not touch the rest of a window (the panel side)
        ctx.clear(depth=1.0)
        ctx.scissor = None

        view, proj = camera.matrices(cam, mesh.center, mesh.radius, width / height)
        prog = self.mesh_program(mesh, display)
        _set(prog, u_view=view, u_proj=proj, u_color=display.color, u_wire_color=WIRE_COLOR,
             u_wire_width=display.wire_width)
        mesh.draw(prog, prog["u_draw_id"] if "u_draw_id" in prog else None)

        if display.normal_vectors:
            lines = self.program("normals.glsl")
            _set(lines, u_view=view, u_proj=proj, u_flat=mesh.flat, u_line_color=NORMAL_COLOR,
                 u_length=display.normal_length * mesh.radius)
            mesh.draw(lines)

        # The background goes last, at the far plane, so only pixels the scene left empty pay for it.
        top, bottom = BACKGROUNDS[display.background]
        bg = self.program("background.glsl")
        bg["u_top"].value, bg["u_bottom"].value = top, bottom
        ctx.depth_func = "<="
        self._background_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"


def _set(prog: moderngl.Program, **uniforms) -> None:
    """Set uniforms the program uses (the GLSL compiler drops unused ones)."""
    for name, value in uniforms.items():
        if name not in prog:
            continue
        if isinstance(value, np.ndarray):
            prog[name].write(value.astype(np.float32).tobytes())
        else:
            prog[name].value = value
