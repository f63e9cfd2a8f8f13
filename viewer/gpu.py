"""GPU buffers for a scene: interleaved float32 positions+normals (VBO) and uint32 indices (IBO)
for the triangle mesh, control points for GPU patches and curves, vertices for overlays."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import moderngl
import numpy as np

from viewer.instancing import InstanceBuffers
from viewer.legend import legend_entries, legend_image
from viewer.scenes.base import CURVE_MAX_POINTS, GpuCurve, Lines, SceneGeometry

GL_MODES = {
    "triangles": moderngl.TRIANGLES,
    "triangle_strip": moderngl.TRIANGLE_STRIP,
    "triangle_fan": moderngl.TRIANGLE_FAN,
    "lines": moderngl.LINES,
    "line_strip": moderngl.LINE_STRIP,
    "line_loop": moderngl.LINE_LOOP,
    "points": moderngl.POINTS,
}


TESS_VERTEX_BUDGET = 32768  # tessellated vertices per draw call (see GpuMesh.draw_patches)


@dataclass(frozen=True)
class DrawRange:
    mode: int
    first: int  # in indices
    count: int


class _Vaos:
    """One VAO per (program, buffer set): attribute layouts depend on what the program reads."""

    def __init__(self, ctx):
        self.ctx, self._vaos = ctx, {}

    def get(self, program, key, make):
        k = (program.glo, key)
        if k not in self._vaos:
            self._vaos[k] = make()
        return self._vaos[k]

    def release(self):
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()


class GpuMesh:
    """A scene's geometry on the GPU: mesh VBO/IBO with one range per draw call, GPU patches,
    GPU curves and overlay lines. Empty parts (no vertices, a draw call or overlay with nothing
    in it) get no buffer and no draw call: moderngl refuses empty buffers, and they draw nothing."""

    def __init__(self, ctx: moderngl.Context, geometry: SceneGeometry):
        self.ctx = ctx
        self._vaos = _Vaos(ctx)
        positions = np.asarray(geometry.positions).reshape(-1, 3)
        self.vertex_colors = geometry.colors is not None
        self.instanced = InstanceBuffers(ctx, geometry.instances) if geometry.instances is not None else None
        self.has_colors = self.vertex_colors or self.instanced is not None  # instances bring their own
        columns = [positions, geometry.normals] + ([geometry.colors] if self.vertex_colors else [])
        interleaved = np.empty((len(positions), 3 * len(columns)), dtype=np.float32)  # one copy, no hstack
        for k, column in enumerate(columns):
            interleaved[:, 3 * k : 3 * k + 3] = np.asarray(column).reshape(-1, 3)
        self.vbo = ctx.buffer(interleaved) if len(positions) else None
        draws = [d for d in geometry.draws if len(d.indices)] if self.vbo is not None else []
        indices = [d.indices for d in draws]
        self.ibo = ctx.buffer(np.concatenate(indices).astype(np.uint32)) if indices else None
        starts = np.cumsum([0] + [len(i) for i in indices])
        self.ranges = [DrawRange(GL_MODES[d.mode], int(s), len(d.indices)) for d, s in zip(draws, starts)]
        self.center, self.radius = geometry.bounding_sphere()
        self.half_extent = geometry.half_extent()
        self._own_frame = (self.center, self.radius, self.half_extent)
        self.flat = geometry.flat
        self.closed = geometry.closed  # the surface pass skips back faces (renderer)
        self.legend = legend_entries(geometry)
        self.source, self.draws = geometry.source, draws  # for picking (viewer/selection.py)
        self.chart, self.table = geometry.chart, geometry.table
        self.color_by = geometry.color_by
        self.cull, self.tree, self.raymarch = geometry.cull, geometry.tree, geometry.raymarch
        self._runs: list[DrawRange] | None = None  # this frame's culled ranges (set_view), None: all
        self._view_proj = (np.eye(4, dtype=np.float32),) * 2  # this frame's matrices (set_view)
        self._elements = None
        self._quantities: dict = {}
        self._quantity_names: tuple[str, ...] | None = None
        self.n_drawn_vertices = len(positions)
        self.legend_size = legend_image(self.legend).shape[1::-1]  # (w, h) pixels; (0, 0) without one
        self.view_2d = geometry.view_2d
        self.per_triangle_ids = all(d.mode == "triangles" for d in draws)
        self.n_triangles = geometry.n_triangles  # those of the mesh itself (not patches, curves, terrain)

        self.patches = geometry.patches
        self.patch_vbo = None
        if self.patches is not None and len(self.patches.control) == 0:
            self.patches = None
        if self.patches is not None:
            control = np.asarray(self.patches.control, dtype=np.float32).reshape(-1, 3)
            self.patch_vbo = ctx.buffer(control.tobytes())
        self.terrain = None  # a heightfield the tessellation shaders evaluate (viewer/terrain_gpu.py)
        if geometry.terrain is not None:
            from viewer.terrain_gpu import TerrainBuffers

            self.terrain = TerrainBuffers(ctx, geometry.terrain)
        self.lines = [(line, ctx.buffer(line.positions.astype(np.float32).tobytes()))
                      for line in geometry.lines if len(line.positions)]
        self.curves = [(curve, self._curve_block(curve)) for curve in geometry.curves]

        self.stats = {
            "vertices": len(positions),
            "indices": int(starts[-1]),
            "triangles": geometry.n_triangles,
            "draw calls": len(self.ranges) + (self.patch_draws(self.patches.level) if self.patches is not None else 0),
            **geometry.info,
        }
        self.stats.update(drawn_stats(self))  # the window and `tessera render` report the same counts

    def patch_draws(self, level: int) -> int:
        per_draw = max(1, TESS_VERTEX_BUDGET // (level + 1) ** 2)
        return -(-len(self.patches.control) // per_draw)

    def _curve_block(self, curve: GpuCurve) -> moderngl.Buffer:
        control = np.asarray(curve.control, dtype=np.float32).reshape(-1, 4)
        if not 1 <= len(control) <= CURVE_MAX_POINTS:
            raise ValueError(f"a GPU curve takes 1 to {CURVE_MAX_POINTS} control points, got {len(control)}")
        block = np.zeros((CURVE_MAX_POINTS, 4), np.float32)
        block[: len(control)] = control
        return self.ctx.buffer(block.tobytes())

    # -- triangle mesh -------------------------------------------------------------------

    def vao(self, program: moderngl.Program) -> moderngl.VertexArray:
        def make():
            # A variant that never reads the normal (facet shading) or the color has it optimised
            # away: skip those bytes.
            fmt, names = ["3f"], ["in_position"]
            for attr in ("in_normal", "in_color") if self.vertex_colors else ("in_normal",):
                fmt.append("3f" if attr in program else "3x4")
                names += [attr] if attr in program else []
            layout = (self.vbo, " ".join(fmt), *names)
            return self.ctx.vertex_array(program, [layout], index_buffer=self.ibo, index_element_size=4)

        return self._vaos.get(program, "mesh", make)

    def _instanced_vao(self, program: moderngl.Program, k: int) -> moderngl.VertexArray:
        """Draw k's VAO: the mesh's vertices, and its instances' attributes (viewer/instancing.py)."""
        def make():
            fmt, names = ["3f"], ["in_position"]
            fmt.append("3f" if "in_normal" in program else "3x4")
            names += ["in_normal"] if "in_normal" in program else []
            layouts = [(self.vbo, " ".join(fmt), *names), self.instanced.layout(k, program)]
            return self.ctx.vertex_array(program, layouts, index_buffer=self.ibo, index_element_size=4)

        return self._vaos.get(program, ("instances", k), make)

    def _draw_instanced(self, program: moderngl.Program) -> None:
        for k, r in enumerate(self.ranges):
            if self.instanced.counts[k]:
                self._instanced_vao(program, k).render(r.mode, vertices=r.count, first=r.first,
                                                       instances=self.instanced.counts[k])

    def set_view(self, view, proj, cull: bool = True) -> None:
        """Cull for this frame's matrices, when the scene culls (viewer/scenes/scenegraph.py): the
        draws that follow render only the runs of triangles it keeps, and the stats say how many
        nodes it drew and culled. `cull=False` (the pick pass) draws everything."""
        self._runs = None
        self._view_proj = (view, proj)  # the GPU terrain's pick pass tessellates as the picture does
        if self.instanced is not None:
            self.instanced.set_view(view, proj, cull)
            self.stats.update(self.instanced.stats)
            return
        if self.cull is None or not cull or not self.ranges:
            return
        runs, stats = self.cull(view, proj)
        first = self.ranges[0].first
        self._runs = [DrawRange(moderngl.TRIANGLES, first + 3 * int(a), 3 * int(n)) for a, n in runs]
        self.stats.update(stats)

    def _frame_ranges(self) -> list[DrawRange]:
        return self.ranges if self._runs is None else self._runs

    def draw(self, program: moderngl.Program, draw_id=None) -> None:
        """One GL draw call per range; `draw_id` (a uniform) is set to the range's number when given."""
        if not self.ranges:
            return
        if self.instanced is not None:
            self._draw_instanced(program)
            return
        vao = self.vao(program)
        for i, r in enumerate(self._frame_ranges()):
            if draw_id is not None:
                draw_id.value = i if self._runs is None else 0  # a culled scene is one draw, cut into runs
            vao.render(r.mode, vertices=r.count, first=r.first)

    def draw_numbered(self, program: moderngl.Program, first_triangle) -> None:
        """Like draw(), setting the uniform `first_triangle` to the number of triangles drawn by
        the calls before (gl_PrimitiveID restarts at 0 in each call; see viewer/selection.py)."""
        if self.instanced is not None:  # each instance carries the number of its first face
            self._draw_instanced(program)
            return
        first = 0
        if self.terrain is not None:
            # only the pick pass calls this here (face quantities need evaluation=cpu): the terrain
            # writes the CPU mesh's face under each pixel itself, the water is numbered after them
            self.terrain.draw_pick(*self._view_proj, self.ctx.viewport)
            first = self.terrain.terrain.max_triangles
            if not self.ranges:
                return
        vao = self.vao(program)
        if self._runs is not None:  # runs of one triangle list: a run starts at its own triangle
            for r in self._runs:
                first_triangle.value = (r.first - self.ranges[0].first) // 3
                vao.render(r.mode, vertices=r.count, first=r.first)
            return
        for r in self.ranges:
            first_triangle.value = first
            vao.render(r.mode, vertices=r.count, first=r.first)
            first += r.count // 3 if r.mode == moderngl.TRIANGLES else max(r.count - 2, 0)

    # -- GPU patches, curves, overlays ---------------------------------------------------

    def draw_patches(self, program: moderngl.Program, vertices_per_patch: int, first_patch=None) -> None:
        """All patches, in draw calls of at most TESS_VERTEX_BUDGET tessellated vertices: Mesa's
        llvmpipe slows down 20-40x on a draw that tessellates more than about 2^16 vertices (the
        teapot at level 48: 620 ms a frame in one draw, 27 ms in two)."""
        vao = self._vaos.get(program, "patches", lambda: self.ctx.vertex_array(program, [(self.patch_vbo, "3f", "in_position")]))
        self.ctx.patch_vertices = 16
        count = len(self.patches.control)
        per_draw = max(1, min(count, TESS_VERTEX_BUDGET // max(vertices_per_patch, 1)))
        for first in range(0, count, per_draw):
            n = min(per_draw, count - first)
            if first_patch is not None:  # the pick pass: gl_PrimitiveID restarts in each call
                first_patch.value = first
            vao.render(moderngl.PATCHES, vertices=16 * n, first=16 * first)

    def draw_lines(self, program: moderngl.Program, line: Lines, buffer: moderngl.Buffer) -> None:
        vao = self._vaos.get(program, id(buffer), lambda: self.ctx.vertex_array(program, [(buffer, "3f", "in_position")]))
        vao.render(GL_MODES[line.mode])

    def draw_curve(self, program: moderngl.Program, curve: GpuCurve, block: moderngl.Buffer, mode: int) -> None:
        vao = self._vaos.get(program, "curve", lambda: self.ctx.vertex_array(program, []))
        block.bind_to_uniform_block(0)
        program["Control"].binding = 0
        program["u_count"].value = len(curve.control)
        program["u_samples"].value = curve.samples
        vao.render(mode, vertices=curve.samples)

    def elements(self):
        """The picking tables of this mesh's Source (made on the first pick), or None."""
        if self.terrain is not None and self._elements is None and self.source is not None:
            from viewer.scenes.base import Draw
            from viewer.selection import Elements

            # the pick pass numbers the CPU mesh's faces, then the water (vertices past the mesh's)
            n = 2**self.terrain.terrain.size_exp + 1
            faces = self.source.get_mesh().faces
            self._elements = Elements(self.source, [Draw("triangles", faces)]
                                      + [Draw(d.mode, d.indices + n * n) for d in self.draws])
        if self._elements is None and self.source is not None and self.source.drawn and self.ranges:
            from viewer.selection import Elements  # the inspector's tables: only for meshes picked

            draws = self.draws
            if self.instanced is not None:  # picks number the world mesh's faces
                from viewer.scenes.base import Draw

                draws = [Draw("triangles", self.instanced.instances.world_faces())]
            self._elements = Elements(self.source, draws)
        return self._elements

    def quantity_names(self) -> tuple[str, ...]:
        """The quantities display.quantity can name for this mesh (none for curves, GPU patches)."""
        if self._quantity_names is None:
            from geometry.quantities import STANDARD_NAMES

            names = ()
            # an instanced mesh has no drawn vertex per world vertex to colour
            if self.source is not None and self.source.drawn and self.ranges and self.instanced is None:
                names = STANDARD_NAMES + tuple(q.name for q in (self.source.quantities() if self.source.quantities else ()))
            self._quantity_names = names
        return self._quantity_names

    def quantity(self, display):
        """(location, colour texture, Legend) of display.quantity on this mesh (or, with none, the
        quantity the scene colours by itself: SceneGeometry.color_by), made once per (quantity,
        colormap, range); None for "none". SettingsError when the mesh has no such quantity (or
        no mesh of its own: curves, GPU patches)."""
        if display.quantity == "none":
            if not self.color_by:
                return None
            display = dataclasses.replace(display, quantity=self.color_by)
        key = (display.quantity, display.colormap, display.color_range, display.clip_percent)
        if key not in self._quantities:
            from viewer.coloring import quantity_colors, texture_rows
            from viewer.errors import SettingsError

            elements = self.elements() if self.terrain is None else None
            if elements is None:
                why = "it draws no mesh of its own"
                if self.patches is not None or self.terrain is not None:
                    what = "patches" if self.patches is not None else "heights"
                    why = f"its {what} are evaluated on the GPU (evaluation=cpu draws a mesh)"
                raise SettingsError(f"display.quantity={display.quantity}: nothing to colour in this view, {why}; "
                                    "use display.quantity=none")
            location, colors, legend = quantity_colors(elements, self.source, self.n_drawn_vertices, display)
            rows = texture_rows(colors)
            texture = self.ctx.texture((rows.shape[1], rows.shape[0]), 3, rows.tobytes(), dtype="f4")
            texture.filter = moderngl.NEAREST, moderngl.NEAREST
            for old in self._quantities.values():
                old[1].release()
            self._quantities = {key: (location, texture, legend)}  # one at a time: they are large
        return self._quantities[key]

    def frame_like(self, other: "GpuMesh") -> None:
        """Be framed as `other` is (the window keeps the view still while a point is dragged)."""
        self.center, self.radius, self.half_extent = other.center, other.radius, other.half_extent

    def own_frame(self) -> None:
        """Back to the framing of this mesh's own content."""
        self.center, self.radius, self.half_extent = self._own_frame

    @property
    def frame_key(self) -> tuple:
        return (tuple(np.round(self.center, 12)), self.radius, tuple(np.round(self.half_extent, 12)))

    def release(self) -> None:
        self._vaos.release()
        for _, texture, _ in self._quantities.values():
            texture.release()
        self._quantities = {}
        if self.instanced is not None:
            self.instanced.release()
        if self.terrain is not None:
            self.terrain.release()
        for buf in [self.vbo, self.ibo, self.patch_vbo, *(b for _, b in self.lines), *(b for _, b in self.curves)]:
            if buf is not None:
                buf.release()


def drawn_stats(mesh: GpuMesh) -> dict:
    """Vertices, indices and draw calls of everything the renderer draws for `mesh`, not only its
    indexed triangles: the vertices the GPU tessellates from patches, curve samples the vertex
    shader evaluates, overlay lines, and each of their draws (mirrors Renderer.draw)."""
    vertices, draws = mesh.stats["vertices"], len(mesh.ranges)
    patches = mesh.patches
    if patches is not None:
        n, level = len(patches.control), patches.level
        vertices += n * (level + 1) ** 2
        draws += mesh.patch_draws(level)
        if patches.isolines > 1:
            per_patch = patches.isolines * (max(level, 8) + 1)
            vertices += 2 * n * per_patch
            per_draw = max(1, min(n, TESS_VERTEX_BUDGET // per_patch))
            draws += 2 * -(-n // per_draw)
    if mesh.terrain is not None:  # patch corners; the tessellator makes the rest, by distance
        vertices, draws = vertices + len(mesh.terrain.corners), draws + mesh.terrain.n_draws
    for line, _ in mesh.lines:
        vertices, draws = vertices + len(line.positions), draws + 1
    for curve, _ in mesh.curves:
        passes = (curve.samples > 1) + (curve.sample_points or curve.samples == 1)
        vertices, draws = vertices + passes * curve.samples, draws + passes
    out = {"vertices": vertices, "draw calls": draws}
    if not mesh.stats["indices"] and vertices:
        out["indices"] = "none (drawn unindexed)"
    return out
