"""The interactive window: glfw via moderngl-window, the imgui panel on the left, the 3D view on
the right. Geometry is rebuilt only when scene parameters change; everything else re-draws.
A bad value or a failing build shows its error in the panel and the last good scene stays."""

from __future__ import annotations

import dataclasses
import time
from datetime import datetime
from pathlib import Path

import glfw
import numpy as np
from imgui_bundle import imgui

from viewer import camera, orbit
from viewer.builder import BuildFailed, SceneBuilder
from viewer.errors import SettingsError, TesseraError
from viewer.gpu import GpuMesh
from viewer.imgui_input import ImguiInput
from viewer.imgui_renderer import ImguiRenderer
from viewer.offscreen import RenderTarget, save_png
from viewer.panel import Action, Panel, PanelStatus, facet_choice
from viewer.params import specs
from viewer.progressive import ProgressiveView
from viewer.renderer import Renderer
from viewer.scenes import SCENES, get_scene
from viewer.settings import CameraParams, Settings

PREVIEW_S = 0.25  # scene parameters unchanged this long: build at full resolution
DOUBLE_CLICK_S = 0.35


class WindowUnavailable(TesseraError):
    """No display, or glfw could not open a GL 4.1 window on it."""


def open_window(size=(1280, 720), title="tessera", vsync=True):
    """A glfw window with a GL 4.1 core context. Its own framebuffer is single-sampled: the 3D
    view does its multisampling offscreen (see progressive.py) and the panel needs none."""
    from moderngl_window.context.glfw import Window

    glfw.ERROR_REPORTING = "ignore"  # we report failures ourselves, in one line
    try:
        return Window(title=title, gl_version=(4, 1), size=size, resizable=True, vsync=vsync, samples=0)
    except Exception as exc:  # moderngl-window raises ValueError; glfw may raise its own
        raise WindowUnavailable(f"cannot open a window ({str(exc) or type(exc).__name__})") from None


class App:
    def __init__(self, window, settings: Settings, screenshot_dir: Path = Path("screenshots")):
        self.window, self.ctx = window, window.ctx
        self.screenshot_dir = screenshot_dir
        imgui.create_context()
        imgui.get_io().set_ini_filename("")  # no imgui.ini in the user's folder
        self.gui = ImguiRenderer(self.ctx)
        self.input = ImguiInput()
        self.panel = Panel(ui_scale=max(glfw.get_window_content_scale(window._window)))
        self.renderer = Renderer(self.ctx)
        self.view = ProgressiveView(self.ctx, self.renderer)
        self.status = PanelStatus(renderer=f"{self.ctx.info['GL_RENDERER']}, OpenGL {self.ctx.info['GL_VERSION']}")
        self.panel_visible = True
        self.scene_params = {name: cls.Params() for name, cls in SCENES.items()}
        self.scene_params[settings.scene] = settings.params
        self.settings = settings
        self._good: Settings | None = None  # the settings of the last full build that succeeded
        self._shown: tuple | None = None  # (scene, params) of the mesh on screen (maybe a preview)
        self._changed_at = 0.0  # when scene parameters last changed
        self.builder = SceneBuilder(self.ctx)
        self.mesh: GpuMesh | None = None
        self._drag_button: int | None = None
        self._drag_handle: int | None = None
        self._last_click = (0.0, 0.0, 0.0)
        self._frame_ms = 0.0
        self._last_time = time.perf_counter()
        self._previous_smooth: dict[str, str] = {}
        self._connect()
        self._ensure_mesh()

    # -- settings ------------------------------------------------------------------------

    def set_value(self, section: str, key: str, value) -> bool:
        """Validate and apply one value; on error the panel shows it and nothing changes."""
        try:
            self.settings = self.settings.with_values(section, **{key: value})
        except SettingsError as exc:
            self.status.error = str(exc)
            return False
        if section == self.settings.scene:
            self.scene_params[section] = self.settings.params
            self._changed_at = time.perf_counter()
        self.status.error = None
        return True

    def select_scene(self, name: str) -> None:
        try:
            get_scene(name)
        except SettingsError as exc:
            self.status.error = str(exc)
            return
        self.scene_params[self.settings.scene] = self.settings.params
        self.settings = dataclasses.replace(self.settings, scene=name, params=self.scene_params[name])
        self.status.error = None

    def toggle_facet(self) -> None:
        facet = facet_choice(self.settings)
        if facet is None:
            self.status.error = f"scene {self.settings.scene!r} has no facet/vertex normals choice"
            return
        scene = self.settings.scene
        if facet:
            choices = next(s.choices for s in specs(type(self.settings.params)) if s.name == "normals")
            back = self._previous_smooth.get(scene) or next(c for c in choices if c != "facet")
            self.set_value(scene, "normals", back)
        else:
            self._previous_smooth[scene] = self.settings.params.normals
            self.set_value(scene, "normals", "facet")

    def open_files(self, paths) -> None:
        """Files dropped on the window: the first .obj becomes the subdivision scene's mesh."""
        objs = [str(p) for p in paths if str(p).lower().endswith(".obj")]
        if not objs:
            self.status.error = f"dropped {', '.join(map(str, paths))}: only .obj files can be opened"
            return
        self.select_scene("subdivision")
        self.set_value("subdivision", "mesh", objs[0])

    def toggle(self, key: str) -> None:
        self.set_value("display", key, not getattr(self.settings.display, key))

    def reset_camera(self) -> None:
        self.settings = dataclasses.replace(self.settings, camera=CameraParams())

    def _set_camera(self, camera: CameraParams) -> None:
        self.settings = dataclasses.replace(self.settings, camera=camera)

    # -- geometry ------------------------------------------------------------------------

    def _ensure_mesh(self) -> None:
        """Show the mesh of the current scene parameters. While they keep changing (a slider being
        dragged) a scene may offer a cheaper preview of them; the full build follows once they
        have rested for PREVIEW_S."""
        key = (self.settings.scene, self.settings.params)
        if key == self._shown:
            return
        scene = SCENES[key[0]]
        moving = time.perf_counter() - self._changed_at < PREVIEW_S
        if moving and not self.builder.cached(key) and hasattr(scene, "preview"):
            preview = (key[0], scene.preview(key[1]))
            if preview != key:
                if preview != self._shown and (mesh := self._mesh_for(preview)) is not None:
                    self.mesh, self._shown = mesh, preview
                return
        if (mesh := self._mesh_for(key)) is not None:
            self.mesh, self._shown, self._good = mesh, key, self.settings

    def _mesh_for(self, key: tuple) -> GpuMesh | None:
        """The built scene, or None while it builds on the worker thread or if it failed."""
        try:
            mesh = self.builder.mesh(key, keep=self.mesh)
        except BuildFailed as exc:
            self._build_failed(str(exc))
            return None
        finally:
            self.status.building = self.builder.status
        return mesh

    def _build_failed(self, message: str) -> None:
        self.status.error = message
        if self._good is not None:  # back to the scene on screen, keeping display and camera
            self.settings = dataclasses.replace(self.settings, scene=self._good.scene, params=self._good.params)
            self.scene_params[self._good.scene] = self._good.params

    # -- frames --------------------------------------------------------------------------

    def view_viewport(self) -> tuple[int, int, int, int]:
        """The 3D view's rectangle in framebuffer pixels (right of the panel)."""
        fb_w, fb_h = self.window.buffer_size
        left = int(round(self.panel.width * fb_w / max(self.window.size[0], 1))) if self.panel_visible else 0
        left = min(left, fb_w - 1)
        return left, 0, fb_w - left, fb_h

    def frame(self) -> None:
        now = time.perf_counter()
        dt, self._last_time = now - self._last_time, now
        self._frame_ms = dt * 1e3 if self._frame_ms == 0 else 0.9 * self._frame_ms + 0.1 * dt * 1e3
        io = imgui.get_io()
        w, h = self.window.size
        fb_w, fb_h = self.window.buffer_size
        io.display_size = (float(w), float(h))
        io.display_framebuffer_scale = (fb_w / max(w, 1), fb_h / max(h, 1))
        io.delta_time = max(dt, 1e-4)

        imgui.new_frame()
        if self.panel_visible:
            self.status.stats = dict(self.mesh.stats) if self.mesh else {}
            self.status.frame_ms = self._frame_ms
            for action in self.panel.draw(self.settings, self.status, float(h)):
                self.apply(action)
        imgui.render()
        self._ensure_mesh()

        if self.mesh is not None:
            samples = min(self.settings.render.samples, self.ctx.max_samples)
            self.view.draw(self.ctx.screen, self.mesh, self.settings.display, self.settings.camera,
                           self.view_viewport(), samples, now)
        self.ctx.screen.use()
        if self.panel_visible:
            self.panel.clear_background(self.gui, (fb_w, fb_h), fb_w / max(w, 1))
            self.gui.render(imgui.get_draw_data())

    def apply(self, action: Action) -> None:
        if action.kind == "set":
            self.set_value(action.section, action.key, action.value)
        elif action.kind == "scene":
            self.select_scene(action.value)
        elif action.kind == "toggle_facet":
            self.toggle_facet()
        elif action.kind == "reset_camera":
            self.reset_camera()
        elif action.kind == "screenshot":
            self.screenshot()
        elif action.kind == "randomize_seed":
            spec = next(sp for sp in specs(type(self.settings.params)) if sp.name == "seed")
            seed = int(np.random.default_rng().integers(spec.min, spec.max + 1))  # the user asked for chance
            self.set_value(self.settings.scene, "seed", seed)
        elif action.kind in ("add_point", "remove_point"):
            self.edit_scene(getattr(SCENES[self.settings.scene], action.kind))

    def edit_scene(self, edit) -> None:
        """Apply a scene's own edit (add / remove / move a point) to its parameters, validated."""
        try:
            params = edit(self.settings.params)
        except TesseraError as exc:
            self.status.error = str(exc)
            return
        values = {f.name: getattr(params, f.name) for f in dataclasses.fields(params)}
        changed = {k: v for k, v in values.items() if v != getattr(self.settings.params, k)}
        if changed:
            try:
                self.settings = self.settings.with_values(self.settings.scene, **changed)
            except SettingsError as exc:
                self.status.error = str(exc)
                return
            self.scene_params[self.settings.scene] = self.settings.params
            self._changed_at = time.perf_counter()
            self.status.error = None

    def screenshot(self) -> Path | None:
        """The 3D view at its on-screen size as PNG, with the settings JSON that reproduces it."""
        _, _, width, height = self.view_viewport()
        settings = self.settings.with_values("render", width=width, height=height,
                                             samples=min(self.settings.render.samples, self.ctx.max_samples))
        target = RenderTarget(self.ctx, (width, height), settings.render.samples if settings.render.samples > 1 else 0)
        try:
            target.fbo.use()
            self.renderer.draw(self.mesh, settings.display, settings.camera, (0, 0, width, height))
            image = target.read()
        finally:
            target.release()
            self.ctx.screen.use()
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S-%f")[:-3]
        try:
            path = save_png(image, self.screenshot_dir / f"tessera-{settings.scene}-{stamp}.png")
            settings.save(path.with_suffix(".json"))
        except (TesseraError, OSError) as exc:
            self.status.error = str(exc)
            return None
        self.status.screenshot = str(path)
        return path

    def run(self, frames: int | None = None) -> None:
        n = 0
        while not self.window.is_closing and (frames is None or n < frames):
            self.frame()
            self.window.swap_buffers()  # also polls events
            n += 1

    def release(self) -> None:
        self.builder.release()
        self.view.release()
        self.gui.release()
        imgui.destroy_context()
        self.window.destroy()

    # -- input ---------------------------------------------------------------------------

    def _connect(self) -> None:
        w = self.window
        w.mouse_position_event_func = lambda x, y, dx, dy: self.input.mouse_position(x, y)
        w.mouse_drag_event_func = self._on_drag
        w.mouse_press_event_func = lambda x, y, b: self._on_button(x, y, b, True)
        w.mouse_release_event_func = lambda x, y, b: self._on_button(x, y, b, False)
        w.mouse_scroll_event_func = self._on_scroll
        w.key_event_func = self._on_key
        w.unicode_char_entered_func = self.input.char
        w.resize_func = lambda width, height: None  # the next frame reads the new sizes
        # moderngl-window's glfw window has no drop callback: a dropped .obj opens in `subdivision`
        glfw.set_drop_callback(w._window, lambda _window, paths: self.open_files(paths))

    def _in_view(self, x: float) -> bool:
        return not self.panel_visible or x >= self.panel.width

    def _on_button(self, x, y, button, down) -> None:
        self.input.mouse_button(x, y, button, down)
        if not down:
            self._drag_button = None
            return
        if imgui.get_io().want_capture_mouse or not self._in_view(x):
            return
        self._drag_button = button
        self._drag_handle = self._pick_handle(x, y) if button == 1 else None
        if button == 1 and self._drag_handle is None:
            t0, x0, y0 = self._last_click
            now = time.perf_counter()
            if now - t0 < DOUBLE_CLICK_S and abs(x - x0) < 4 and abs(y - y0) < 4:
                self._set_camera(orbit.reframe(self.settings.camera))
                now = 0.0
            self._last_click = (now, x, y)

    def _on_drag(self, x, y, dx, dy) -> None:
        self.input.mouse_position(x, y)
        if self._drag_button == 1 and self._drag_handle is not None:
            index, xy = self._drag_handle, self._world_of(x, y)
            self.edit_scene(lambda p: SCENES[self.settings.scene].move_handle(p, index, xy))
        elif self._drag_button == 1 and not (self.mesh and self.mesh.view_2d):
            self._set_camera(orbit.orbit(self.settings.camera, dx, dy))
        elif self._drag_button in (2, 3) or (self._drag_button == 1 and self.mesh and self.mesh.view_2d):
            self._set_camera(orbit.pan(self.settings.camera, dx, dy, self.window.size[1]))

    # -- 2D editing: window points <-> the plane of a 2D scene ----------------------------

    def _view_transform(self):
        """(matrix world->NDC, view rect in window points) of the 2D view."""
        x0, _, w, h = self.view_viewport()
        view, proj = camera.matrices_2d(self.settings.camera, self.mesh.center, self.mesh.radius, w / h,
                                        self.mesh.half_extent)
        scale = self.window.buffer_size[0] / max(self.window.size[0], 1)
        return view.astype(np.float64) @ proj.astype(np.float64), (x0 / scale, w / scale, h / scale)

    def _screen_of(self, points: np.ndarray) -> np.ndarray:
        m, (left, w, h) = self._view_transform()
        ndc = np.column_stack([points, np.zeros(len(points)), np.ones(len(points))]) @ m
        return np.column_stack([left + (ndc[:, 0] + 1) / 2 * w, (1 - ndc[:, 1]) / 2 * h])

    def _world_of(self, x: float, y: float) -> tuple[float, float]:
        m, (left, w, h) = self._view_transform()
        ndc = np.array([(x - left) / w * 2 - 1, 1 - y / h * 2, 0.0, 1.0])
        world = ndc @ np.linalg.inv(m)
        return float(world[0] / world[3]), float(world[1] / world[3])

    def _pick_handle(self, x: float, y: float, radius: float = 10.0) -> int | None:
        """The draggable point of a 2D scene under the cursor (within `radius` points), if any."""
        scene = SCENES[self.settings.scene]
        if self.mesh is None or not self.mesh.view_2d or not hasattr(scene, "handles"):
            return None
        handles = scene.handles(self.settings.params)
        if not len(handles):
            return None
        d = np.linalg.norm(self._screen_of(handles) - (x, y), axis=1)
        i = int(np.argmin(d))
        return i if d[i] <= radius * self.panel.ui_scale else None

    def _on_scroll(self, dx, dy) -> None:
        self.input.scroll(dx, dy)
        if not imgui.get_io().want_capture_mouse:
            self._set_camera(orbit.zoom(self.settings.camera, dy))

    def _on_key(self, key, action, modifiers) -> None:
        keys = self.window.keys
        self.input.key(key, action == keys.ACTION_PRESS or action == glfw.REPEAT, modifiers)
        if action != keys.ACTION_PRESS or imgui.get_io().want_text_input:
            return
        if key == keys.F:
            self.toggle_facet()
        elif key == keys.W:
            self.toggle("wireframe")
        elif key == keys.N:
            self.toggle("normal_vectors")
        elif key == keys.S:
            self.screenshot()
        elif key == keys.R:
            self.reset_camera()
        elif key == keys.H:
            self.panel_visible = not self.panel_visible
        elif glfw.KEY_1 <= key <= glfw.KEY_9:
            names = list(SCENES)
            index = key - glfw.KEY_1
            if index < len(names):
                self.select_scene(names[index])


def run_window(settings: Settings, size=(1280, 720), screenshot_dir: Path = Path("screenshots")) -> None:
    window = open_window(size)
    app = App(window, settings, screenshot_dir)
    try:
        app.run()
    finally:
        app.release()
