"""The pick pass: what lies under one pixel of the view, read from the GPU (issue 12).

The mesh is drawn once more, with the picture's own matrices, into an integer attachment (the
drawn triangle's number + 1) and a float one (the surface point), and one pixel is read back: the
answer is exact (the rasterizer's own coverage and depth test) and costs one draw clipped to that
pixel by the scissor, not a ray cast over every triangle. Nothing of it runs while nothing is
picked: frames that do not ask pay nothing.
"""

from __future__ import annotations

import moderngl
import numpy as np

from viewer.gpu import GpuMesh
from viewer.renderer import Renderer
from viewer.selection import patch_pick
from viewer.settings import CameraParams, DisplayParams


class Picker:
    def __init__(self, ctx: moderngl.Context, renderer: Renderer):
        self.ctx, self.renderer = ctx, renderer
        self._size = None
        self._fbo = None
        self._attachments = ()

    def _target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        if self._size != size:
            self.release()
            ids = self.ctx.texture(size, 1, dtype="i4")
            points = self.ctx.texture(size, 4, dtype="f4")
            depth = self.ctx.depth_renderbuffer(size)
            self._fbo = self.ctx.framebuffer([ids, points], depth)
            self._attachments, self._size = (ids, points, depth), size
        return self._fbo

    def _draw(self, mesh: GpuMesh, display: DisplayParams, cam: CameraParams, size, scissor=None) -> moderngl.Framebuffer:
        w, h = size
        ctx = self.ctx
        fbo = self._target((w, h))
        fbo.use()
        ctx.viewport = (0, 0, w, h)
        ctx.scissor = scissor
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)
        ctx.depth_func = "<"
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        view, proj = self.renderer.matrices(mesh, display, cam, (0, 0, w, h))
        triangles = _numbered(mesh)
        if triangles:
            prog = self.renderer.program("pick.glsl", **({"INSTANCED": 1} if mesh.instanced is not None else {}))
        else:  # GPU patches: the patch and its (u, v), tessellated as the picture is
            prog = self.renderer.program("patch.glsl", PATCH_STAGES, PICK=1)
        prog["u_view"].write(view.astype(np.float32).tobytes())
        prog["u_proj"].write(proj.astype(np.float32).tobytes())
        if triangles:
            mesh.set_view(view, proj)  # culled as the picture is: what the cull skips is off screen
            mesh.draw_numbered(prog, prog["u_first_triangle"] if "u_first_triangle" in prog else None)
        else:
            prog["u_level"].value = float(mesh.patches.level)
            mesh.draw_patches(prog, (mesh.patches.level + 1) ** 2, prog["u_first_triangle"])
        ctx.scissor = None
        return fbo

    def pick_all(self, mesh: GpuMesh, display: DisplayParams, cam: CameraParams,
                 size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        """Every pixel at once, top row first: (h, w) drawn triangle (or patch) numbers, -1 for
        none, and the (h, w, 4) values: the surface point and 1, or for a patch (u, v, 0, 2)."""
        w, h = size
        if not pickable(mesh):
            return np.full((h, w), -1), np.zeros((h, w, 4))
        fbo = self._draw(mesh, display, cam, size)
        ids = np.frombuffer(fbo.read(components=1, attachment=0, dtype="i4"), np.int32).reshape(h, w)[::-1]
        points = np.frombuffer(fbo.read(components=4, attachment=1, dtype="f4"), np.float32).reshape(h, w, 4)[::-1]
        return ids.astype(np.int64) - 1, points.astype(np.float64)

    def pick(self, mesh: GpuMesh, display: DisplayParams, cam: CameraParams, size: tuple[int, int],
             x: int, y: int) -> tuple[int, np.ndarray] | None:
        """(drawn triangle, surface point) under pixel (x, y) of a view of `size` (w, h), counted
        from its top left; for GPU patches (patch, (u, v)). None over the background, outside the
        view, or in a 2D view."""
        w, h = size
        if not pickable(mesh) or not (0 <= x < w and 0 <= y < h):
            return None
        gl_y = h - 1 - int(y)
        fbo = self._draw(mesh, display, cam, size, scissor=(int(x), gl_y, 1, 1))
        drawn = np.frombuffer(fbo.read((int(x), gl_y, 1, 1), components=1, attachment=0, dtype="i4"), np.int32)[0]
        if drawn <= 0:
            return None
        values = np.frombuffer(fbo.read((int(x), gl_y, 1, 1), components=4, attachment=1, dtype="f4"), np.float32)
        return int(drawn) - 1, (values[:3] if _numbered(mesh) else values[:2]).astype(np.float64)

    def release(self) -> None:
        if self._fbo is not None:
            self._fbo.release()
            for a in self._attachments:
                a.release()
        self._fbo, self._attachments, self._size = None, (), None


PATCH_STAGES = ("vertex_shader", "tess_control_shader", "tess_evaluation_shader", "fragment_shader")


def _numbered(mesh: GpuMesh) -> bool:
    """Its pick pass numbers triangles (index ranges, or the GPU terrain's tessellated cells, which
    it reports as the CPU mesh's faces), rather than GPU patches and their (u, v)."""
    return bool(mesh.ranges) or mesh.terrain is not None


def pickable(mesh: GpuMesh) -> bool:
    return not mesh.view_2d and (_numbered(mesh) or mesh.patches is not None)


def element_at(mesh: GpuMesh, hit, kind: str):
    """What a pick pass hit is: a mesh element (selection.Pick) or, on GPU patches, the patch
    and its (u, v) (selection.PatchPick); None for what is not the mesh's (the water)."""
    if hit is None:
        return None
    if not _numbered(mesh):
        return patch_pick(mesh.patches.control, *hit)
    elements = mesh.elements()
    return elements.pick(kind, *hit) if elements is not None else None


def pick_scene(offscreen, settings, x: int, y: int, kind: str = "face"):
    """`tessera pick`: build the scene of `settings` on an OffscreenRenderer, pick pixel (x, y)
    (from the top left) of a view of the settings' render size. A Pick, a PatchPick, or None."""
    return pick_scene_and_ray(offscreen, settings, x, y, kind)[0]


def pick_scene_and_ray(offscreen, settings, x: int, y: int, kind: str = "face"):
    """pick_scene(), and what the scene's exact CPU ray pick finds through the centre of the same
    pixel (Source.ray: the scene graph's), or None for a scene without one."""
    mesh = offscreen.build(settings)
    try:
        r = settings.render
        hit = offscreen.picker().pick(mesh, settings.display, settings.camera, (r.width, r.height), x, y)
        ray = None
        if mesh.source is not None and mesh.source.ray is not None:
            from geometry.scene_graph.raypick import camera_ray

            view, proj = offscreen.renderer.matrices(mesh, settings.display, settings.camera, (0, 0, r.width, r.height))
            view_proj = (view.astype(np.float64) @ proj.astype(np.float64)).T  # row-vector -> column convention
            ray = mesh.source.ray(*camera_ray(np.linalg.inv(view_proj), x + 0.5, y + 0.5, r.width, r.height))
        return element_at(mesh, hit, kind), ray
    finally:
        mesh.release()
