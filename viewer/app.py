"""The interactive window: glfw via moderngl-window, the imgui panel on the left, the 3D view on
the right. The window maps input to the session's actions (session.py holds the settings, what
to build and what to save), builds and uploads what the session asks for, and draws frames.
A bad value or a failing build shows its error in the panel and the last good scene stays."""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import glfw
from imgui_bundle import imgui

from viewer import orbit
from viewer.back_buffer import back_buffer_kept
from viewer.builder import BuildFailed, SceneBuilder
from viewer.errors import TesseraError
from viewer.gpu import GpuMesh
from viewer.imgui_input import ImguiInput
from viewer.imgui_renderer import ImguiRenderer
from viewer.keys import key_actions, tour_step
from viewer.offscreen import RenderTarget
from viewer.panel import Panel
from viewer.preferences import Preferences
from viewer.progressive import ProgressiveView
from viewer.renderer import Renderer
from viewer.scenes import SCENES
from viewer.session import Session
from viewer.status import FrameClock
from viewer.settings import Settings
from viewer.view2d import View2D
from viewer.chart_panel import ensure_context as ensure_plot_context
from viewer.gizmo import NodeGizmo
from viewer.handles3d import WindowHandles
from viewer.window_picking import WindowPicking

DOUBLE_CLICK_S = 0.35
PICK_RADIUS = 10.0  # points: how near a control point a click must be to grab it
CURSOR_SHAPES = {  # imgui's pointer shapes -> glfw's standard cursors (the others: the arrow)
    imgui.MouseCursor_.text_input: glfw.IBEAM_CURSOR,
    imgui.MouseCursor_.resize_ew: glfw.HRESIZE_CURSOR,
    imgui.MouseCursor_.resize_ns: glfw.VRESIZE_CURSOR,
    imgui.MouseCursor_.hand: glfw.HAND_CURSOR,
}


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
        imgui.create_context()
        ensure_plot_context()
        imgui.get_io().set_ini_filename("")  # no imgui.ini in the user's folder
        # we show imgui's pointer shapes (_apply_cursor); imgui resizes windows from their edges
        # only for a backend that says so
        imgui.get_io().backend_flags |= imgui.BackendFlags_.has_mouse_cursors
        self.gui = ImguiRenderer(self.ctx)
        # an unchanged panel is then left as it is in the window (panel_cache.py)
        self.gui.cache.keeps_back_buffer = back_buffer_kept(self.ctx, window.swap_buffers)
        self._panel_column = None  # (framebuffer size, panel width) the window's panel column was drawn at
        self.input = ImguiInput()
        self.panel = Panel(ui_scale=max(glfw.get_window_content_scale(window._window)))
        self.renderer = Renderer(self.ctx)
        self.view = ProgressiveView(self.ctx, self.renderer)
        self.picking = WindowPicking(self)
        self.gizmo = NodeGizmo(self)
        self.handles3d = WindowHandles(self, PICK_RADIUS)
        self.session = Session(settings, max_samples=self.ctx.max_samples, screenshot_dir=screenshot_dir)
        self.session.status.renderer = f"{self.ctx.info['GL_RENDERER']}, OpenGL {self.ctx.info['GL_VERSION']}"
        self.builder = SceneBuilder(self.ctx)
        self._remember_preferences()
        self.mesh: GpuMesh | None = None
        self._keys = key_actions(window.keys)
        self._drag_button: int | None = None
        self._drag_handle: int | None = None
        self._drag_start = None  # (camera, scene params) when the drag began: what Esc goes back to
        self._popup_open = False  # a combo or other popup open in the panel, as of the last frame
        self._close_popups = False  # Esc asked: closed in the next frame
        window.exit_key = None  # Esc is ours: see _escape
        self._last_click = (0.0, 0.0, 0.0)
        self._clock = FrameClock()
        self._last_time = time.perf_counter()
        self._connect()
        self._ensure_mesh()

    # -- geometry ------------------------------------------------------------------------

    def _ensure_mesh(self) -> None:
        """Build (on the worker thread) and show what the session asks for, if anything."""
        request = self.session.build_request(self.builder.cached)
        if request is None:
            return
        try:
            mesh = self.builder.mesh(request.key, keep=self.mesh)
        except BuildFailed as exc:
            self.session.build_failed(str(exc))
            return
        finally:
            self.session.status.building = self.builder.status
        if mesh is not None:  # None: still building
            if self._drag_handle is not None and self.mesh is not None and mesh is not self.mesh:
                # the view holds still under a dragged point; it frames the new curve on release
                mesh.frame_like(self.mesh)
            elif self._drag_handle is None:
                mesh.own_frame()  # a cached mesh last shown mid-drag
            self.mesh = mesh
            self.session.built(request)

    # -- frames --------------------------------------------------------------------------

    def _remember_preferences(self) -> None:
        """The panel width and recent files of the last run (viewer/preferences.py)."""
        prefs, note = Preferences.load()
        self.panel.set_width(prefs.panel_width)
        self.session.status.recent_files[:] = [p for p in prefs.recent_files if Path(p).is_file()]
        if note:
            self.session.status.note = note
        self._cursor_shapes: dict[int, object] = {}
        self.cursor = imgui.MouseCursor_.arrow  # the pointer shape imgui asked for, as last applied

    def _apply_cursor(self) -> None:
        """Show the pointer imgui asks for: a resize arrow on the panel's edge, a text bar in a
        field (imgui draws no cursor of its own here)."""
        wanted = imgui.get_mouse_cursor()
        if wanted == self.cursor:
            return
        self.cursor = wanted
        shape = CURSOR_SHAPES.get(wanted)
        if shape is None:  # arrow, or one glfw has no standard shape for
            glfw.set_cursor(self.window._window, None)
            return
        if shape not in self._cursor_shapes:
            self._cursor_shapes[shape] = glfw.create_standard_cursor(shape)
        glfw.set_cursor(self.window._window, self._cursor_shapes[shape])

    def view_viewport(self) -> tuple[int, int, int, int]:
        """The 3D view's rectangle in framebuffer pixels (right of the panel)."""
        fb_w, fb_h = self.window.buffer_size
        left = int(round(self.panel.width * self._scale())) if self.session.panel_visible else 0
        left = min(left, fb_w - 1)
        return left, 0, fb_w - left, fb_h

    def _scale(self) -> float:
        """Framebuffer pixels per window point (2 on a high-DPI screen)."""
        return self.window.buffer_size[0] / max(self.window.size[0], 1)

    def frame(self) -> None:
        now = time.perf_counter()
        dt, self._last_time = now - self._last_time, now
        frame_ms = self._clock.tick(dt, self.view.last_pass, now)  # the pass dt was spent on; 4 Hz
        self.view.last_pass = ""
        session, status = self.session, self.session.status
        io = imgui.get_io()
        w, h = self.window.size
        fb_w, fb_h = self.window.buffer_size
        io.display_size = (float(w), float(h))
        io.display_framebuffer_scale = (fb_w / max(w, 1), fb_h / max(h, 1))
        io.delta_time = max(dt, 1e-4)

        imgui.new_frame()
        if self._close_popups:
            imgui.internal.close_popups_except_modals()
            self._close_popups = False
        if session.panel_visible:
            status.stats = dict(self.mesh.stats) if self.mesh else {}
            status.tree, status.chart = (self.mesh.tree, self.mesh.chart) if self.mesh else (None, None)
            status.stats.update(self.view.stats() if self.mesh else {})  # still image, or the rung on screen
            status.frame_ms = frame_ms
            for action in self.panel.draw(session.settings, status, float(h)):
                session.apply(action)
        elif session.tour.active:  # presenting with the panel hidden (H): the caption still shows
            self.panel.lesson.caption_over_view(session.settings.scene, session.settings.params, session.tour, 0.0)
        self.gizmo.operation = self.panel.tree.gizmo_operation
        for action in self.gizmo.draw():
            session.apply(action)
        # a widget held (a slider mid-drag) counts as open too: Esc lets go of nothing by quitting
        self._popup_open = imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id) or imgui.is_any_item_active()
        imgui.render()
        self._apply_cursor()
        if session.take_screenshot_request():
            self.screenshot()
        if session.export_requested:
            session.export(self.mesh.source if self.mesh is not None else None)
        self._ensure_mesh()

        if self.mesh is not None:
            marks, marks_key = self.picking.update(dragging=self._drag_button is not None)
            self.view.draw(self.ctx.screen, self.mesh, self._display(), session.settings.camera,
                           self.view_viewport(), session.samples, now, marks, marks_key, session.on_screen)
        self.ctx.screen.use()
        column = ((fb_w, fb_h), self.view_viewport()[0]) if session.panel_visible else None
        if column != self._panel_column:  # resized, or the view drew over the column: copy it again
            self._panel_column = column
            self.gui.cache.lost()
        if session.panel_visible:
            self.panel.clear_background(self.gui.cache, (fb_w, fb_h), self._scale())
            self.gui.cache.render(imgui.get_draw_data())  # re-rasterized only when it changed
        elif session.tour.active:
            self.gui.cache.render(imgui.get_draw_data())

    def _display(self):
        """The display settings to draw with: a quantity this mesh cannot be coloured by is shown
        as an error in the panel, and the mesh drawn uncoloured (the settings keep it, so the
        next mesh that has it is coloured)."""
        display = self.session.settings.display
        self.session.status.quantities = self.mesh.quantity_names()
        self.session.status.colored = display.quantity != "none" or bool(self.mesh.color_by)
        if display.quantity == "none" and not self.mesh.color_by:
            return display
        try:
            self.mesh.quantity(display)
        except TesseraError as exc:
            self.session.status.error = str(exc)
            self.mesh.color_by = None  # the scene's own colouring failed: drawn plain, the error shown
            return dataclasses.replace(display, quantity="none")
        return display

    def pick_at(self, x: float, y: float):
        """The element under window point (x, y) (see WindowPicking.pick_at)."""
        return self.picking.pick_at(x, y)

    def screenshot(self) -> Path | None:
        """The 3D view at its on-screen size as PNG, with the settings JSON that reproduces it."""
        if self.mesh is None:  # the first build is still running, or failed
            why = "the scene is still building" if self.builder.pending else "no scene is on screen"
            self.session.status.error = f"nothing to take a screenshot of yet ({why})"
            return None
        _, _, width, height = self.view_viewport()
        settings = self.session.screenshot_settings(width, height)
        if settings is None:
            return None
        samples = settings.render.samples
        target = RenderTarget(self.ctx, (width, height), samples if samples > 1 else 0)
        try:
            target.fbo.use()
            self.renderer.draw(self.mesh, settings.display, settings.camera, (0, 0, width, height))
            image = target.read()
        finally:
            target.release()
            self.ctx.screen.use()
        return self.session.save_screenshot(image, settings)

    def run(self, frames: int | None = None) -> None:
        n = 0
        while not self.window.is_closing and (frames is None or n < frames):
            self.frame()
            self.window.swap_buffers()  # also polls events
            n += 1

    def release(self) -> None:
        prefs = Preferences(self.panel.width / self.panel.ui_scale, list(self.session.status.recent_files))
        note = prefs.save()
        if note:
            print(f"tessera: note: {note}", file=sys.stderr)
        for shape in self._cursor_shapes.values():
            glfw.destroy_cursor(shape)
        self.builder.release()
        self.picking.release()
        self.view.release()
        self.gui.release()
        imgui.destroy_context()
        self.window.destroy()

    # -- input ---------------------------------------------------------------------------

    def _connect(self) -> None:
        w = self.window
        w.mouse_position_event_func = self._on_move
        w.mouse_drag_event_func = self._on_drag
        w.mouse_press_event_func = lambda x, y, b: self._on_button(x, y, b, True)
        w.mouse_release_event_func = lambda x, y, b: self._on_button(x, y, b, False)
        w.mouse_scroll_event_func = self._on_scroll
        w.key_event_func = self._on_key
        w.unicode_char_entered_func = self.input.char
        w.resize_func = lambda width, height: None  # the next frame reads the new sizes
        # moderngl-window's glfw window has no drop callback: a dropped .obj opens in `subdivision`
        glfw.set_drop_callback(w._window, lambda _window, paths: self.session.open_files(paths))

    def _on_move(self, x, y, dx, dy) -> None:
        self.input.mouse_position(x, y)
        self.picking.moved(x, y)

    def _in_view(self, x: float) -> bool:
        return not self.session.panel_visible or x >= self.panel.width

    def _on_button(self, x, y, button, down) -> None:
        self.input.mouse_button(x, y, button, down)
        if not down:
            if self._drag_handle is not None and self.mesh is not None:
                self.mesh.own_frame()
            self.picking.released(x, y, button, self._drag_handle is not None)
            self._drag_button = self._drag_handle = None
            return
        if imgui.get_io().want_capture_mouse or not self._in_view(x) or self.gizmo.captures_mouse():
            return
        self._drag_button = button
        self.picking.pressed(x, y, button)
        self._drag_start = (self.session.settings.camera, self.session.settings.params)
        self._drag_handle = self._pick_handle(x, y) if button == 1 else None
        if button == 1 and self._drag_handle is None:
            t0, x0, y0 = self._last_click
            now = time.perf_counter()
            if now - t0 < DOUBLE_CLICK_S and abs(x - x0) < 4 and abs(y - y0) < 4:
                self.session.set_camera(orbit.reframe(self.session.settings.camera))
                now = 0.0
            self._last_click = (now, x, y)

    def _on_drag(self, x, y, dx, dy) -> None:
        self.input.mouse_position(x, y)
        session, flat = self.session, bool(self.mesh and self.mesh.view_2d)
        camera = session.settings.camera
        if self._drag_button == 1 and self._drag_handle is not None and (view := self.view2d()) is not None:
            session.move_handle(self._drag_handle, view.to_plane(x, y))
        elif self._drag_button == 1 and self._drag_handle is not None:
            self.handles3d.drag(self._drag_handle, x, y)
        elif self._drag_button == 1 and not flat:
            session.set_camera(orbit.orbit(camera, dx, dy))
        elif self._drag_button in (2, 3) or self._drag_button == 1:
            session.set_camera(orbit.pan(camera, dx, dy, self.window.size[1]))

    def view2d(self) -> View2D | None:
        """The 2D view's window <-> plane mapping, when a 2D scene is on screen."""
        mesh = self.mesh
        if mesh is None or not mesh.view_2d:
            return None
        return View2D.of_mesh(self.session.settings.camera, mesh, self.view_viewport(), self._scale())

    def _pick_handle(self, x: float, y: float) -> int | None:
        """The draggable point under the cursor, if any: a 2D scene's, or a 3D one's (handles3d)."""
        view = self.view2d()
        if view is None:
            return self.handles3d.pick(x, y)
        handles = SCENES[self.session.settings.scene].handles(self.session.settings.params)
        return view.pick(handles, x, y, PICK_RADIUS * self.panel.ui_scale)

    def _on_scroll(self, dx, dy) -> None:
        self.input.scroll(dx, dy)
        if not imgui.get_io().want_capture_mouse:
            self.session.set_camera(orbit.zoom(self.session.settings.camera, dy))

    def _on_key(self, key, action, modifiers) -> None:
        keys = self.window.keys
        self.input.key(key, action == keys.ACTION_PRESS or action == glfw.REPEAT, modifiers)
        if action == keys.ACTION_PRESS and key == keys.ESCAPE:
            self._escape()
            return
        if action != keys.ACTION_PRESS or imgui.get_io().want_text_input:
            return
        action = tour_step(keys, key) if self.session.tour.active else None
        if action is not None or key in self._keys:
            self.session.apply(action or self._keys[key])

    def _escape(self) -> None:
        """Esc: close the open popup (a text field's edit, which imgui cancels itself, and a
        slider being dragged count as one), else cancel the drag in the view, else quit."""
        popup = self._popup_open or imgui.get_io().want_text_input
        what = self.session.escape(popup_open=popup, dragging=self._drag_button is not None)
        if what == "close_popup":
            self._close_popups = True
        elif what == "cancel_drag":
            camera, params = self._drag_start
            if self._drag_handle is not None:
                self.session.edit_scene(lambda _: params)
            else:
                self.session.set_camera(camera)
            self._drag_button = self._drag_handle = None
        else:
            self.window.close()


def run_window(settings: Settings, size=(1280, 720), screenshot_dir: Path = Path("screenshots")) -> None:
    window = open_window(size)
    app = App(window, settings, screenshot_dir)
    try:
        app.run()
    finally:
        app.release()
