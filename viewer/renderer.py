"""Draws a GpuMesh: background gradient, Blinn-Phong surface (optional wireframe overlay, strip
colors, facet shading), optional normal vectors. Works into whatever framebuffer is bound, so the
window and the offscreen renders share it."""

from __future__ import annotations

import moderngl
import numpy as np

from viewer import camera
from viewer.chart import chart_image, chart_size
from viewer.coloring import QUANTITY_ROW
from viewer.gpu import GL_MODES, GpuMesh
from viewer.legend import colorbar_height, colorbar_image, legend_image, legend_viewport, reserve_fraction
from viewer.resources import program_sources
from viewer.settings import CameraParams, DisplayParams

BACKGROUNDS = {
    "gradient": ((0.93, 0.94, 0.96), (0.62, 0.67, 0.74)),
    "white": ((1.0, 1.0, 1.0), (1.0, 1.0, 1.0)),
    "black": ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
}
WIRE_COLOR = (0.08, 0.09, 0.11)
NORMAL_COLOR = (0.10, 0.35, 0.85)
ISOLINE_COLOR = (0.12, 0.16, 0.30)
HIDDEN_ALPHA = 0.3  # how much of an overlay shows through the surface in front of it


class Renderer:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._programs: dict[tuple, moderngl.Program] = {}
        self._background_vao = ctx.vertex_array(self.program("background.glsl"), [])
        self._legends: dict[tuple, moderngl.Texture] = {}
        self._legend_vao: moderngl.VertexArray | None = None
        self._raymarch_vaos: dict[tuple, moderngl.VertexArray] = {}

    def program(self, name: str, stages=None, **defines) -> moderngl.Program:
        key = (name, stages, tuple(sorted(defines.items())))
        if key not in self._programs:
            self._programs[key] = self.ctx.program(**program_sources(name, defines, stages))
        return self._programs[key]

    def surface_program(self, mesh: GpuMesh, display: DisplayParams, patches: bool = False,
                        quantity: str | None = None) -> moderngl.Program:
        """The lit-surface program variant for these settings (compiled once, then cached):
        a triangle mesh (mesh.glsl) or GPU-tessellated patches (patch.glsl); `quantity`: the
        location ("vertex" or "face") of the quantity the mesh is coloured by."""
        per_primitive = patches or mesh.per_triangle_ids  # a patch's triangles share its gl_PrimitiveID
        if quantity is not None and not patches:
            color_mode = 4 if quantity == "vertex" else 5
        elif display.strip_colors:
            color_mode = 2 if per_primitive else 1
        else:
            color_mode = 3 if mesh.has_colors and not patches else 0
        defines = {"COLOR_MODE": color_mode, "QUANTITY_ROW": QUANTITY_ROW}
        if mesh.flat:
            defines["FLAT"] = 1
        if mesh.instanced is not None and not patches:
            defines["INSTANCED"] = 1
        stages = ["vertex_shader", "fragment_shader"]
        if patches:
            stages[1:1] = ["tess_control_shader", "tess_evaluation_shader"]
        if display.wireframe:
            defines["WIREFRAME"] = 1
            stages.insert(-1, "geometry_shader")
        return self.program("patch.glsl" if patches else "mesh.glsl", tuple(stages), **defines)

    def terrain_program(self, mesh: GpuMesh, display: DisplayParams) -> moderngl.Program:
        """The GPU terrain's program variant (shaders/terrain_gpu.glsl): coloured by height and
        slope, or per patch with display.strip_colors; facet shading and wireframe as meshes."""
        from viewer.terrain_gpu import STAGES, program_defines

        defines = program_defines(mesh.terrain.terrain, 2 if display.strip_colors else 3)
        stages = list(STAGES)
        if mesh.flat:
            defines["FLAT"] = 1
        if display.wireframe:
            defines["WIREFRAME"] = 1
            stages.insert(-1, "geometry_shader")
        return self.program("terrain_gpu.glsl", tuple(stages), **defines)

    def draw(self, mesh: GpuMesh, display: DisplayParams, cam: CameraParams, viewport: tuple[int, int, int, int],
             marks=(), pixel_scale: float = 1.0) -> None:
        """Draw into the bound framebuffer's `viewport` (x, y, width, height in pixels); `marks`:
        Lines over everything else (the picked element), drawn on top of the surface.
        `pixel_scale`: target pixels per pixel of the picture (2: supersampled, progressive.py),
        so widths given in pixels (lines, wireframe) come out the same once scaled down."""
        ctx = self.ctx
        width, height = viewport[2] / pixel_scale, viewport[3] / pixel_scale
        ctx.viewport = viewport
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.depth_func = "<"
        ctx.scissor = viewport  # the clear must not touch the rest of a window (the panel side)
        ctx.clear(depth=1.0)
        ctx.scissor = None

        view, proj = self.matrices(mesh, display, cam, viewport)
        mesh.set_view(view, proj)
        surface = dict(u_view=view, u_proj=proj, u_color=display.color, u_wire_color=WIRE_COLOR,
                       u_wire_width=display.wire_width, u_viewport=(float(width), float(height)))
        quantity = mesh.quantity(display)  # (location, texture, legend) or None
        if mesh.ranges:
            prog = self.surface_program(mesh, display, quantity=quantity[0] if quantity else None)
            _set(prog, **surface)
            if quantity is not None:
                quantity[1].use(1)
                prog["u_colors"].value = 1
            if mesh.closed:  # a software rasterizer sets up every triangle: half of them face away
                ctx.enable(moderngl.CULL_FACE)
            if "u_first_triangle" in prog:
                mesh.draw_numbered(prog, prog["u_first_triangle"])
            else:
                mesh.draw(prog, prog["u_draw_id"] if "u_draw_id" in prog else None)
            ctx.disable(moderngl.CULL_FACE)
        if mesh.patches is not None:
            prog = self.surface_program(mesh, display, patches=True)
            _set(prog, u_level=float(mesh.patches.level), **surface)
            mesh.draw_patches(prog, (mesh.patches.level + 1) ** 2)

        if mesh.terrain is not None:
            prog = self.terrain_program(mesh, display)
            _set(prog, **surface)
            mesh.terrain.draw(prog, view, proj, viewport)

        if mesh.raymarch is not None:
            self._draw_raymarch(mesh.raymarch, view, proj, display)

        if display.normal_vectors and mesh.ranges and mesh.instanced is None:
            lines = self.program("normals.glsl")
            _set(lines, u_view=view, u_proj=proj, u_flat=mesh.flat, u_line_color=NORMAL_COLOR,
                 u_length=display.normal_length * mesh.radius)
            mesh.draw(lines)

        self._draw_overlays(mesh, view, proj, (width, height))
        if marks:
            self._draw_marks(marks, view, proj, (width, height))

        # The background goes last, at the far plane, so only pixels the scene left empty pay for it.
        top, bottom = BACKGROUNDS[display.background]
        bg = self.program("background.glsl")
        bg["u_top"].value, bg["u_bottom"].value = top, bottom
        ctx.depth_func = "<="
        self._background_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
        if mesh.legend:
            self._draw_legend(mesh.legend, legend_image, viewport)
        if quantity is not None:
            self._draw_legend((quantity[2], colorbar_height(viewport[3])), lambda key: colorbar_image(*key), viewport,
                              "right")
        if mesh.chart is not None:
            self._draw_legend((mesh.chart, chart_size(viewport[2])), lambda key: chart_image(*key), viewport,
                              "bottom-right")

    def _draw_raymarch(self, march, view, proj, display: DisplayParams) -> None:
        """Sphere-trace the scene's implicit surface over the whole view (shaders/raymarch.glsl
        with the scene's `sdf` appended; one program per surface, compiled once)."""
        # the lighting terms are compiled in only when on: an untaken branch costs on llvmpipe
        shadows, ao = float(march.shadows), int(march.ao)
        defines = {**({"SHADOWS": 1} if shadows > 0 else {}), **({"AMBIENT_OCCLUSION": 1} if ao > 0 else {}),
                   **({"NOT_A_DISTANCE": 1} if march.step < 1.0 else {})}
        samples = getattr(self.ctx.fbo, "samples", None)  # the bound target's (None: not known)
        if samples is None or samples > 1:
            defines["SILHOUETTE_COVERAGE"] = 1  # the hits' share of the silhouette's pixels
        key = ("raymarch", hash(march.sdf), tuple(defines))
        prog = self._programs.get(key)
        if prog is None:
            sources = program_sources("raymarch.glsl", defines)
            sources["fragment_shader"] += "\n" + march.sdf
            prog = self._programs[key] = self.ctx.program(**sources)
            if len(self._programs) > 64:  # edited trees each compile one; keep the rest
                for k in [k for k in self._programs if k[0] == "raymarch" and k != key][:16]:
                    if k in self._raymarch_vaos:
                        self._raymarch_vaos.pop(k).release()
                    self._programs.pop(k).release()
        inv = np.linalg.inv(view.astype(np.float64) @ proj.astype(np.float64))
        _set(prog, u_view=view, u_proj=proj, u_inv_view_proj=inv, u_box_lo=tuple(map(float, march.lo)),
             u_box_hi=tuple(map(float, march.hi)), u_color=display.color, u_steps=int(march.steps),
             u_epsilon=float(march.epsilon), u_step=float(march.step), u_shadow_k=shadows, u_ao_steps=ao)
        # by the program's key, released with it: a GL name (prog.glo) of a released program is
        # handed out again, and a VAO found by it would draw with the program it was made for
        vao = self._raymarch_vaos.get(key)
        if vao is None:
            vao = self._raymarch_vaos[key] = self.ctx.vertex_array(prog, [])
        vao.render(moderngl.TRIANGLES, vertices=3)

    def _draw_legend(self, key, make, viewport, corner: str = "left") -> None:
        """A legend image (viewer/legend.py: make(key)), blended over a top corner of the view."""
        texture = self._legends.get(key)
        if texture is None:
            image = make(key)
            if len(self._legends) > 16:
                for old in self._legends.values():
                    old.release()
                self._legends.clear()
            texture = self._legends[key] = self.ctx.texture(image.shape[1::-1], 4, image[::-1].tobytes())
        place = legend_viewport(viewport, texture.size, corner)
        if place is None:
            return  # a view too small for it
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.viewport = place
        prog = self.program("present.glsl")
        if self._legend_vao is None:
            self._legend_vao = ctx.vertex_array(prog, [])  # a full-viewport triangle, no inputs
        texture.use(0)
        prog["u_image"].value = 0
        prog["u_origin"].value = place[:2]
        self._legend_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.viewport = viewport
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)

    @classmethod
    def matrices(cls, mesh: GpuMesh, display: DisplayParams, cam: CameraParams, viewport) -> tuple[np.ndarray, np.ndarray]:
        """(view, proj) for `mesh` drawn into `viewport` (x, y, w, h): the one framing that drawing,
        picking and the 2D editor share."""
        width, height = viewport[2], viewport[3]
        if mesh.view_2d:
            return camera.matrices_2d(cam, mesh.center, mesh.radius, width / height, mesh.half_extent,
                                      reserve_fraction(mesh.legend_size, viewport))
        return camera.matrices(cam, mesh.center, cls.framed_radius(mesh, display), width / height)

    @staticmethod
    def framed_radius(mesh: GpuMesh, display: DisplayParams) -> float:
        """The radius the 3D camera frames: the scene's, grown by the normal vectors when they are
        drawn (each is normal_length x radius long, so their tips lie within radius x (1 + length))."""
        if display.normal_vectors and mesh.ranges:
            return mesh.radius * (1.0 + display.normal_length)
        return mesh.radius

    def _draw_overlays(self, mesh: GpuMesh, view, proj, size) -> None:
        """Isoparametric lines, CPU polylines and points, GPU curves: wide lines in screen space."""
        if mesh.view_2d:
            # Drawn in order, like a 2D canvas: everything lies at z = 0, and "<=" lets each layer
            # over the one before while the depth written still keeps the background out.
            self.ctx.depth_func = "<="
        common = dict(u_view=view, u_proj=proj, u_viewport=tuple(float(s) for s in size), u_depth_bias=2e-4,
                      u_alpha=1.0)
        if mesh.patches is not None and mesh.patches.isolines > 1:
            prog = self.program("patch_isolines.glsl")
            _set(prog, u_lines=float(mesh.patches.isolines), u_segments=float(max(mesh.patches.level, 8)),
                 u_width=1.2, u_color=ISOLINE_COLOR, **common)
            for swap in (False, True):
                prog["u_swap"].value = swap
                mesh.draw_patches(prog, mesh.patches.isolines * (max(mesh.patches.level, 8) + 1))
        if not mesh.view_2d and any(line.show_hidden for line, _ in mesh.lines):
            self._draw_hidden_lines(mesh, common)
        for line, buffer in mesh.lines:
            points = line.mode == "points"
            prog = self.program("lines.glsl", **({"POINTS": 1} if points else {}))
            _set(prog, u_width=line.width, u_color=line.color, **common)
            mesh.draw_lines(prog, line, buffer)
        for curve, block in mesh.curves:
            prog = self.program("curve.glsl")
            _set(prog, u_width=curve.width, u_color=curve.color, **common)
            if curve.samples > 1:
                mesh.draw_curve(prog, curve, block, moderngl.LINE_STRIP)
            if curve.sample_points or curve.samples == 1:
                dots = self.program("curve.glsl", POINTS=1)
                _set(dots, u_width=curve.width * 2.6, u_color=curve.color, **common)
                mesh.draw_curve(dots, curve, block, moderngl.POINTS)
        self.ctx.depth_func = "<"


    def _draw_marks(self, marks, view, proj, size) -> None:
        """A few small overlays made for this frame (the picked element): their own buffers, drawn
        without the depth test so an edge or a vertex on the silhouette stays whole."""
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST)
        common = dict(u_view=view, u_proj=proj, u_viewport=tuple(float(s) for s in size), u_depth_bias=0.0, u_alpha=1.0)
        for line in marks:
            prog = self.program("lines.glsl", **({"POINTS": 1} if line.mode == "points" else {}))
            _set(prog, u_width=line.width, u_color=line.color, **common)
            buffer = ctx.buffer(line.positions.astype(np.float32).tobytes())
            vao = ctx.vertex_array(prog, [(buffer, "3f", "in_position")])
            vao.render(GL_MODES[line.mode])
            vao.release()
            buffer.release()
        ctx.enable(moderngl.DEPTH_TEST)

    def _draw_hidden_lines(self, mesh: GpuMesh, common: dict) -> None:
        """The parts of control nets and cages behind the surface, faint: depth-tested alone, a
        net would stop mid-surface; drawn on top, it would hide which parts are in front. Only
        where something nearer was drawn (depth ">"), blended, without writing depth."""
        ctx = self.ctx
        ctx.depth_func = ">"
        ctx.depth_mask = False
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        for line, buffer in mesh.lines:
            if not line.show_hidden:
                continue
            prog = self.program("lines.glsl", **({"POINTS": 1} if line.mode == "points" else {}))
            _set(prog, u_width=line.width, u_color=line.color, **{**common, "u_alpha": HIDDEN_ALPHA})
            mesh.draw_lines(prog, line, buffer)
        ctx.disable(moderngl.BLEND)
        ctx.depth_mask = True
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
