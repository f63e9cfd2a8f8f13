"""Progressive rendering of the window's 3D view, with adaptive detail while it moves.

Multisampling is the expensive part of a frame on a software rasterizer (llvmpipe: about 2.5x
the single-sampled cost at 1280x720). So while the view changes from frame to frame (orbiting,
dragging a slider) it is drawn single-sampled straight into the window; once it has been still
for REFINE_AFTER_S it is drawn once more with the requested MSAA into a texture (or, for a dense
mesh on a software rasterizer, at twice the size and averaged down: SUPERSAMPLE), and that image
is presented until something changes. On a GPU the same scheme costs nothing noticeable.

While it moves and its frames are over budget, a coarser rung of the scene's detail ladder is
drawn instead (detail.py: the previous subdivision level, a coarser grid, ...; then a fraction
of the pixels, scaled up), chosen from the measured frame times (frame_budget.py); the coarser
meshes are built ahead in the background (detail_meshes.py). The still image is always the full
scene: a coarser rung is only ever on screen while the view moves.
"""

from __future__ import annotations

import time

import moderngl

from viewer import detail
from viewer.chart import chart_image, chart_size
from viewer.detail_meshes import DetailMeshes
from viewer.frame_budget import FrameBudget
from viewer.gpu import GpuMesh
from viewer.legend import legend_image
from viewer.offscreen import RenderTarget
from viewer.renderer import Renderer
from viewer.settings import CameraParams, DisplayParams

REFINE_AFTER_S = 0.12
# A software rasterizer's multisampling costs about twice a single-sampled frame when the view is
# dense (measured on llvmpipe, 2-core Xeon, the 1025² terrain in a 950 x 720 view: MSAA 4x 490 ms,
# 1x 233-268, 2x2 supersampling 270), and it is dense meshes whose still image takes longest. So
# there, with 4 samples asked for, the still image is drawn at twice the size each way instead
# and averaged down 2x2 (four samples a pixel, an ordered grid, shading included); a GPU keeps
# MSAA, which costs it little. Dense: at least as many triangles as the view has pixels.
SUPERSAMPLE = 2
SOFTWARE = ("llvmpipe", "softpipe", "swrast")


class ProgressiveView:
    def __init__(self, ctx: moderngl.Context, renderer: Renderer):
        self.ctx, self.renderer = ctx, renderer
        self._present = renderer.program("present.glsl")
        self._present["u_image"].value = 0
        self._vao = ctx.vertex_array(self._present, [])
        self._upscale = renderer.program("upscale.glsl")
        self._upscale["u_image"].value = 0
        self._upscale_vao = ctx.vertex_array(self._upscale, [])
        self._target: RenderTarget | None = None
        self._small: RenderTarget | None = None  # a moving frame at a fraction of the pixels
        self._key = None
        self._changed_at = 0.0
        self.refined = False  # the image on screen is the final, multisampled one
        self.supersampled = False  # ... drawn at twice the size and averaged down instead (SUPERSAMPLE)
        self._renderer_name = ctx.info["GL_RENDERER"].lower()
        self.last_pass = ""  # "fast", "refine" or "cached", for stats and tests
        self.meshes = DetailMeshes(ctx)
        self.budget = FrameBudget()
        self.levels: list[detail.Level] = [detail.Level(None)]
        self.level = 0  # the rung on screen (0: full detail)
        self._source = None
        self._full: GpuMesh | None = None  # the mesh of the full parameters, this frame's
        self._drawn_at: float | None = None  # when the last frame that drew a moving rung began
        self.adaptive = True  # False: always full detail (benchmarks/window.py compares)

    def draw(self, screen: moderngl.Framebuffer, mesh: GpuMesh, display: DisplayParams, camera: CameraParams,
             viewport: tuple[int, int, int, int], samples: int, now: float | None = None, marks=(),
             marks_key=None, source: tuple | None = None) -> None:
        """Draw into `screen` (the window's framebuffer) at `viewport`; `marks` (the picked
        element's overlays, identified by `marks_key`) are drawn over the scene. `source`: the
        (scene, params) `mesh` is the full build of, when it is (its ladder's rungs are built
        from them); None: only the pixel-scale rungs."""
        now = time.perf_counter() if now is None else now
        self._follow(mesh, display, source, now)
        screen.use()
        key = (id(mesh), mesh.frame_key, display, camera, viewport, samples, marks_key)
        if key != self._key:
            self._key, self._changed_at, self.refined = key, now, False
        moving = not self.refined and now - self._changed_at < REFINE_AFTER_S
        if moving or samples <= 1:
            self.level = self._choose(now) if moving else 0
            self._draw_level(screen, mesh, display, camera, viewport, marks)
            self.last_pass = "fast"
            self._drawn_at = now
            return
        self.level, self._drawn_at = 0, None
        if not self.refined:
            self.supersampled = self._supersample(mesh, display, samples, viewport)
            if self.supersampled:
                size = (viewport[2] * SUPERSAMPLE, viewport[3] * SUPERSAMPLE)
                target = self._target_for(size, 0)
                target.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)  # the 2x2 average, below
                target.fbo.use()
                corners = mesh.legend, mesh.chart
                mesh.legend, mesh.chart = (), None  # drawn at the view's own size (_corners)
                try:
                    self.renderer.draw(mesh, display, camera, (0, 0, *size), marks, pixel_scale=SUPERSAMPLE)
                finally:
                    mesh.legend, mesh.chart = corners
            else:
                target = self._target_for(viewport[2:], samples)
                target.fbo.use()
                self.renderer.draw(mesh, display, camera, (0, 0, *viewport[2:]), marks)
            target.finish()
            self.refined = True
            self.last_pass = "refine"
        else:
            self.last_pass = "cached"
        self._blit(screen, viewport)
        if self.supersampled:
            self._corners(mesh, viewport)

    # -- the detail ladder ---------------------------------------------------------------

    def _follow(self, mesh: GpuMesh, display: DisplayParams, source, now: float) -> None:
        """Measure the last moving frame, keep the ladder to the mesh on screen, and ask for its
        coarser meshes once the full one is over budget."""
        if self._drawn_at is not None:  # the frame since then was spent on that rung
            self.budget.record(self.level, (now - self._drawn_at) * 1e3, now)
        # a colour key drawn at a fraction of the pixels would grow on screen (the overlay names
        # and a chart are drawn afterwards at full size: _corners): such a view keeps its resolution
        scalable = not (mesh.color_by or display.quantity != "none")
        key = (id(mesh), source, scalable, self.adaptive)
        if key != self.budget.key:
            self.budget.reset(key)
            self._source, self._drawn_at = source, None
            scene, params = source if source is not None else ("", None)
            self.levels = detail.ladder(scene, params, mesh.view_2d)
            if not scalable:
                self.levels = [lv for lv in self.levels if lv.scale == 1.0]
            if not self.adaptive:
                self.levels = self.levels[:1]
        self.meshes.poll(keep=(mesh,))
        if len(self.levels) > 1 and self._source is not None and self.budget.over_budget(0) and not self.meshes.pending:
            scene = self._source[0]
            self.meshes.want([(scene, lv.params) for lv in self.levels[1:] if lv.scale == 1.0])
        self._full = mesh

    def _mesh_of(self, level: detail.Level) -> GpuMesh | None:
        if self._source is None or level.params is self._source[1]:
            return self._full
        return self.meshes.get((self._source[0], level.params))

    def _choose(self, now: float) -> int:
        ready = [i == 0 or self._mesh_of(lv) is not None for i, lv in enumerate(self.levels)]
        return self.budget.choose(ready, now)

    def _draw_level(self, screen, mesh: GpuMesh, display, camera, viewport, marks) -> None:
        level = self.levels[self.level] if self.level < len(self.levels) else self.levels[0]
        drawn = self._mesh_of(level) if self.level else mesh
        if drawn is None:
            drawn = mesh
        if drawn is not mesh:
            drawn.frame_like(mesh)  # framed as the full mesh: the camera does not jump between rungs
        if level.scale >= 1.0 or self.level == 0:
            self.renderer.draw(drawn, display, camera, viewport, marks)  # single-sampled, straight to the window
            return
        w, h = viewport[2:]
        size = (max(1, round(w * level.scale)), max(1, round(h * level.scale)))
        small = self._small
        if small is None or small.size != size:
            if small is not None:
                small.release()
            self._small = small = RenderTarget(self.ctx, size, 0)
            small.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        small.fbo.use()
        corners = drawn.legend, drawn.chart
        drawn.legend, drawn.chart = (), None  # drawn below at full size, not scaled up with the rest
        try:
            self.renderer.draw(drawn, display, camera, (0, 0, *size), marks)
        finally:
            drawn.legend, drawn.chart = corners
        screen.use()
        self.ctx.viewport = viewport
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        self._upscale["u_origin"].value = tuple(map(float, viewport[:2]))
        self._upscale["u_size"].value = (float(w), float(h))
        small.texture.use(0)
        self._upscale_vao.render(moderngl.TRIANGLES, vertices=3)
        self._corners(mesh, viewport)

    def _corners(self, mesh: GpuMesh, viewport) -> None:
        """The overlay names and the chart in their corners, as Renderer.draw places them."""
        if mesh.legend:
            self.renderer._draw_legend(mesh.legend, legend_image, viewport)
        if mesh.chart is not None:
            self.renderer._draw_legend((mesh.chart, chart_size(viewport[2])), lambda key: chart_image(*key), viewport,
                                       "bottom-right")

    def stats(self) -> dict[str, str]:
        """The panel's line on what is on screen."""
        if self.refined:
            how = "supersampled 2x2" if self.supersampled else "MSAA"
            return {"view": f"still image (its {how} render's time above)", "detail": "full"}
        if self.level == 0 or self.level >= len(self.levels):
            return {"detail": "full"}
        return {"detail": f"moving: {self.levels[self.level].label}"}

    # -- the still image -----------------------------------------------------------------

    def _supersample(self, mesh: GpuMesh, display: DisplayParams, samples: int, viewport) -> bool:
        """Whether the still image is supersampled 2x2 instead of multisampled (SUPERSAMPLE)."""
        software = any(name in self._renderer_name for name in SOFTWARE)
        plain = (mesh.raymarch is None and mesh.patches is None and mesh.terrain is None and not mesh.view_2d
                 and not mesh.color_by and display.quantity == "none")  # a colour key keeps its own size
        return software and samples == 4 and plain and mesh.n_triangles >= viewport[2] * viewport[3]

    def _blit(self, screen: moderngl.Framebuffer, viewport) -> None:
        screen.use()
        self.ctx.viewport = viewport
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        self._target.texture.use(0)
        if self.supersampled:  # the image at twice the size: each pixel's bilinear sample is its 2x2 average
            self._upscale["u_origin"].value = tuple(map(float, viewport[:2]))
            self._upscale["u_size"].value = (float(viewport[2]), float(viewport[3]))
            self._upscale_vao.render(moderngl.TRIANGLES, vertices=3)
            return
        self._present["u_origin"].value = tuple(viewport[:2])
        self._vao.render(moderngl.TRIANGLES, vertices=3)

    def _target_for(self, size, samples) -> RenderTarget:
        t = self._target
        if t is None or t.size != tuple(size) or t.samples != samples:
            if t is not None:
                t.release()
            self._target = t = RenderTarget(self.ctx, tuple(size), samples)
        return t

    def release(self) -> None:
        for t in (self._target, self._small):
            if t is not None:
                t.release()
        self._target = self._small = None
        self.meshes.release()
