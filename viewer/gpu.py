"""GPU buffers for a scene: interleaved float32 positions+normals (VBO), uint32 indices (IBO)."""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from viewer.scenes.base import SceneGeometry

GL_MODES = {
    "triangles": moderngl.TRIANGLES,
    "triangle_strip": moderngl.TRIANGLE_STRIP,
    "triangle_fan": moderngl.TRIANGLE_FAN,
}


@dataclass(frozen=True)
class DrawRange:
    mode: int
    first: int  # in indices
    count: int


class GpuMesh:
    """A scene's geometry on the GPU: one VBO, one IBO, one VAO per program, one range per draw call."""

    def __init__(self, ctx: moderngl.Context, geometry: SceneGeometry):
        positions = np.asarray(geometry.positions, dtype=np.float32)
        normals = np.asarray(geometry.normals, dtype=np.float32)
        self.ctx = ctx
        self.vbo = ctx.buffer(np.hstack([positions, normals]).tobytes())
        indices = [d.indices for d in geometry.draws]
        self.ibo = ctx.buffer(np.concatenate(indices).astype(np.uint32).tobytes() if indices else b"\0" * 4)
        starts = np.cumsum([0] + [len(i) for i in indices])
        self.ranges = [DrawRange(GL_MODES[d.mode], int(s), len(d.indices)) for d, s in zip(geometry.draws, starts)]
        self.center, self.radius = geometry.bounding_sphere()
        self.flat = geometry.flat
        self.per_triangle_ids = all(d.mode == "triangles" for d in geometry.draws)
        self.stats = {
            "vertices": len(positions),
            "indices": int(starts[-1]),
            "triangles": geometry.n_triangles,
            "draw calls": len(self.ranges),
            **geometry.info,
        }
        self._vaos: dict[int, moderngl.VertexArray] = {}

    def vao(self, program: moderngl.Program) -> moderngl.VertexArray:
        key = program.glo
        if key not in self._vaos:
            # A variant that never reads the normal (facet shading) has it optimised away: skip it.
            layout = (self.vbo, "3f 3f", "in_position", "in_normal") if "in_normal" in program else (self.vbo, "3f 3x4", "in_position")
            self._vaos[key] = self.ctx.vertex_array(program, [layout], index_buffer=self.ibo, index_element_size=4)
        return self._vaos[key]

    def draw(self, program: moderngl.Program, draw_id=None) -> None:
        """One GL draw call per range; `draw_id` (a uniform) is set to the range's number when given."""
        vao = self.vao(program)
        for i, r in enumerate(self.ranges):
            if draw_id is not None:
                draw_id.value = i
            vao.render(r.mode, vertices=r.count, first=r.first)

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        self.vbo.release()
        self.ibo.release()
