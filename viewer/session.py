"""The window's session, without the window: the current settings and each scene's parameters,
the actions the panel and keys send, which scene to build next (a preview while a slider moves),
errors and notes for the panel, and what a screenshot saves.

GL-free (no moderngl, glfw or imgui): the tests drive it directly. The window (app.py) maps input
to actions, builds what `build_request` names, and draws.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Callable

import numpy as np

from viewer.actions import Action, ActionKind
from viewer.errors import TesseraError
from viewer.images import save_image
from viewer.params import spec_of, specs
from viewer.scenes import SCENES, get_scene
from viewer.selection import KINDS
from viewer.settings import SHARED, CameraParams, Settings, fit_samples
from viewer.status import Status

PREVIEW_S = 0.25  # scene parameters unchanged this long: build at full resolution
RECENT_FILES = 8  # files the panel's mesh chooser offers again, most recent first


@dataclass(frozen=True)
class BuildRequest:
    key: tuple  # (scene name, params): what the builder builds
    preview: bool = False  # a stand-in while the parameters keep changing


def facet_choice(settings: Settings) -> bool | None:
    """Whether the scene shows facet normals; None when it has no facet/vertex choice."""
    for s in specs(type(settings.params)):
        if s.name == "normals" and s.choices and "facet" in s.choices:
            return settings.params.normals == "facet"
    return None


class Session:
    def __init__(self, settings: Settings, *, max_samples: int | None = None,
                 screenshot_dir: Path = Path("screenshots"), clock: Callable[[], float] = time.perf_counter,
                 rng: np.random.Generator | None = None):
        """`max_samples`: the GL context's MSAA maximum (None: no limit); `clock`: seconds, for
        the preview's timing; `rng`: for "randomize seed" (the user asked for chance)."""
        self.status = Status()
        self.inspect = self.status.inspect  # the panel shows it; the window picks into it
        self.tour = self.status.tour  # the guided tour through the presets (n / p)
        self.max_samples = max_samples
        self.screenshot_dir = Path(screenshot_dir)
        self.panel_visible = True
        self.screenshot_requested = False
        self.export_requested = False
        self.scene_params = {name: cls.Params() for name, cls in SCENES.items()}
        self.scene_params[settings.scene] = settings.params
        # each scene keeps its own camera; one not shown yet starts framed on its content
        self.scene_cameras: dict[str, CameraParams] = {settings.scene: settings.camera}
        self.settings = settings
        self._clock = clock
        self._rng = rng
        self._changed_at = -math.inf  # when scene parameters last changed
        self._shown: tuple | None = None  # (scene, params) of the mesh on screen (maybe a preview)
        self._good: tuple | None = None  # (scene, params) of the last full build that succeeded
        self._failed: tuple | None = None  # (scene, params) whose build failed: not asked for again
        self._previous_smooth: dict[str, str] = {}

    @property
    def settings(self) -> Settings:
        return self._settings

    @settings.setter
    def settings(self, settings: Settings) -> None:
        self._settings = settings
        self.status.note = fit_samples(settings, self.max_samples)[1]

    @property
    def samples(self) -> int:
        """The MSAA samples the view is drawn with: render.samples, clamped to the context's."""
        return fit_samples(self.settings, self.max_samples)[0].render.samples

    @property
    def key(self) -> tuple:
        return self.settings.scene, self.settings.params

    @property
    def on_screen(self) -> tuple | None:
        """(scene, params) of the mesh on screen when it is the full build of the settings (not a
        preview, not the last good scene kept after a failure); None otherwise."""
        return self._shown if self._shown == self.key else None

    # -- actions -------------------------------------------------------------------------

    def apply(self, action: Action) -> None:
        kind = action.kind
        if kind is ActionKind.SET:
            self.set_value(action.section, action.key, action.value)
        elif kind is ActionKind.SCENE:
            self.select_scene(action.value)
        elif kind is ActionKind.TOGGLE:
            self.toggle(action.key)
        elif kind is ActionKind.TOGGLE_FACET:
            self.toggle_facet()
        elif kind is ActionKind.RESET_CAMERA:
            self.reset_camera()
        elif kind is ActionKind.SCREENSHOT:
            self.screenshot_requested = True  # the window draws it (take_screenshot_request)
        elif kind is ActionKind.RANDOMIZE_SEED:
            self.randomize_seed()
        elif kind is ActionKind.ADD_POINT:
            self.edit_scene(SCENES[self.settings.scene].add_point)
        elif kind is ActionKind.PRESS:
            scene = SCENES[self.settings.scene]
            self.edit_scene(lambda p: scene.press(p, action.value))
        elif kind is ActionKind.REMOVE_POINT:
            self.edit_scene(SCENES[self.settings.scene].remove_point)
        elif kind is ActionKind.TOGGLE_PANEL:
            self.panel_visible = not self.panel_visible
        elif kind is ActionKind.PRESET:
            self.apply_preset(action.value)
        elif kind is ActionKind.TOGGLE_PICKING:
            self.inspect.on = not self.inspect.on
            self.inspect.hover = None
        elif kind is ActionKind.PICK_KIND:
            if action.value not in KINDS:
                self.status.error = f"pick {action.value!r}: one of {', '.join(KINDS)}"
            else:
                self.inspect.kind = action.value
                self.inspect.clear()  # a face's index names no vertex
        elif kind is ActionKind.CLEAR_SELECTION:
            self.inspect.clear()
        elif kind is ActionKind.EXPORT:
            self.export_requested = True  # the window hands over the mesh on screen (export)
        elif kind is ActionKind.TOUR:
            if (preset := self.tour.step(self.settings.scene, action.value)) is not None:
                self.apply_preset(preset)
            else:
                self.status.error = f"scene {self.settings.scene!r} has no tour (viewer/lessons/)"
        elif kind is ActionKind.TOUR_END:
            self.tour.stop()
        elif kind is ActionKind.SETUP:
            self.apply_setup(*action.value)
        else:
            raise ValueError(f"unknown action {action!r}")  # a bug, not a user error

    def set_value(self, section: str, key: str, value) -> bool:
        """Validate and apply one value; on error the panel shows it and nothing changes."""
        try:
            self.settings = self.settings.with_values(section, **{key: value})
        except TesseraError as exc:
            self.status.error = str(exc)
            return False
        if section == self.settings.scene:
            self._scene_changed()
        self.status.error = None
        return True

    def select_scene(self, name: str) -> None:
        try:
            get_scene(name)
        except TesseraError as exc:
            self.status.error = str(exc)
            return
        self.scene_params[self.settings.scene] = self.settings.params
        self.scene_cameras[self.settings.scene] = self.settings.camera
        self.settings = dataclasses.replace(self.settings, scene=name, params=self.scene_params[name],
                                            camera=self.scene_cameras.get(name, CameraParams()))
        self._failed = None
        self.status.error = None

    def apply_preset(self, name: str) -> None:
        """One of the current scene's presets, as the gallery shows it (see _with_preset)."""
        self.apply_setup(name)

    def apply_setup(self, preset: str, assignments: tuple[str, ...] = ()) -> None:
        """A preset (or the scene as it is: "current") with `--set` assignments on top, all or
        nothing: a lesson question's scene, and apply_preset's."""
        try:
            settings = self.settings if preset == "current" else self._with_preset(preset)
            for assignment in assignments:
                settings = settings.with_override(assignment)
        except TesseraError as exc:
            self.status.error = str(exc)
            return
        self.settings = settings
        self._scene_changed()
        self.status.error = None

    def _with_preset(self, name: str) -> Settings:
        """The scene's parameters are its defaults with the preset's values; of the shared
        sections, the keys any preset of this scene sets go back to their defaults unless this one
        sets them (so "wireframe" then "facet" is not a facet wireframe); the camera stays."""
        scene = SCENES[self.settings.scene]
        preset = Settings.preset(self.settings.scene, name)  # an unknown name: the error lists them
        settings = dataclasses.replace(self.settings, params=preset.params)
        for section in (s for s in SHARED if s != "camera"):
            touched = {k for values in scene.presets.values() for k in values.get(section, {})}
            if touched:
                settings = settings.with_values(section, **{k: getattr(preset.section(section), k) for k in touched})
        return settings

    def toggle(self, key: str) -> None:
        """Flip a display switch (wireframe, normal vectors, strip colors)."""
        self.set_value("display", key, not getattr(self.settings.display, key))

    def toggle_facet(self) -> None:
        """Facet normals, or back to the smooth normals the scene had before (else its first)."""
        facet = facet_choice(self.settings)
        scene = self.settings.scene
        if facet is None:
            self.status.error = f"scene {scene!r} has no facet/vertex normals choice"
        elif facet:
            choices = spec_of(type(self.settings.params), "normals", scene).choices
            back = self._previous_smooth.get(scene) or next(c for c in choices if c != "facet")
            self.set_value(scene, "normals", back)
        else:
            self._previous_smooth[scene] = self.settings.params.normals
            self.set_value(scene, "normals", "facet")

    def randomize_seed(self) -> None:
        try:
            spec = spec_of(type(self.settings.params), "seed", self.settings.scene)
        except TesseraError as exc:
            self.status.error = str(exc)
            return
        self._rng = self._rng or np.random.default_rng()
        self.set_value(self.settings.scene, "seed", int(self._rng.integers(spec.min, spec.max + 1)))

    @staticmethod
    def escape(*, popup_open: bool, dragging: bool) -> str:
        """What Esc does: "close_popup" (a combo, a text edit), else "cancel_drag" (the camera or
        the point goes back to where the drag began), else "quit"."""
        if popup_open:
            return "close_popup"
        return "cancel_drag" if dragging else "quit"

    def reset_camera(self) -> None:
        self.set_camera(CameraParams())

    def set_camera(self, camera: CameraParams) -> None:
        """A camera from the mouse (orbit, pan, zoom, re-frame: already within range)."""
        self.settings = dataclasses.replace(self.settings, camera=camera)
        self.scene_cameras[self.settings.scene] = camera

    def open_files(self, paths) -> None:
        """Files dropped on the window: the first .obj becomes the subdivision scene's mesh."""
        objs = [str(p) for p in paths if str(p).lower().endswith(".obj")]
        if not objs:
            self.status.error = f"dropped {', '.join(map(str, paths))}: only .obj files can be opened"
            return
        self.select_scene("subdivision")
        self.set_value("subdivision", "mesh", objs[0])

    def move_handle(self, index: int, xy: tuple[float, float]) -> None:
        scene = SCENES[self.settings.scene]
        self.edit_scene(lambda p: scene.move_handle(p, index, xy))

    def edit_scene(self, edit: Callable) -> None:
        """Apply a scene's own edit (add / remove / move a point) to its parameters, validated."""
        try:
            params = edit(self.settings.params)
            values = {f.name: getattr(params, f.name) for f in dataclasses.fields(params)}
            changed = {k: v for k, v in values.items() if v != getattr(self.settings.params, k)}
            if not changed:
                return
            self.settings = self.settings.with_values(self.settings.scene, **changed)
        except TesseraError as exc:
            self.status.error = str(exc)
            return
        self._scene_changed()
        self.status.error = None

    def _scene_changed(self) -> None:
        self.scene_params[self.settings.scene] = self.settings.params
        self._changed_at = self._clock()
        self._failed = None  # a value set again (the same file, fixed meanwhile) is tried again

    # -- builds --------------------------------------------------------------------------

    def build_request(self, cached: Callable[[tuple], bool] = lambda key: False) -> BuildRequest | None:
        """What to build to show the current scene parameters, or None when it is on screen.
        While they keep changing (a slider being dragged) a scene may offer a cheaper preview;
        the full build follows once they have rested for PREVIEW_S, or at once if `cached`."""
        key = self.key
        if key == self._shown or key == self._failed:
            return None
        if self._clock() - self._changed_at < PREVIEW_S and not cached(key):
            preview = (key[0], SCENES[key[0]].preview(key[1]))
            if preview != key:
                return None if preview == self._shown else BuildRequest(preview, preview=True)
        return BuildRequest(key)

    def built(self, request: BuildRequest) -> None:
        """The window shows the mesh of `request` now."""
        if request.key != self._shown:
            self.inspect.clear()  # picked elements were the old mesh's
        self._shown = request.key
        if not request.preview:
            self._good = request.key
            params = request.key[1]
            for spec in specs(type(params)):
                if spec.is_path(getattr(params, spec.name)):
                    self.remember_file(getattr(params, spec.name))

    def remember_file(self, path: str) -> None:
        """A file that opened: first in the mesh chooser's recent files (at most RECENT_FILES)."""
        recent = self.status.recent_files
        if path in recent:
            recent.remove(path)
        recent.insert(0, path)
        del recent[RECENT_FILES:]

    def build_failed(self, message: str) -> None:
        """Show why, and go back to the scene on screen, keeping display and camera. With none to
        go back to (the first build failed) the error stays and that build is not asked for again
        until a scene parameter is set."""
        self.status.error = message
        self._failed = self.key
        if self._good is not None:
            scene, params = self._good
            if scene != self.settings.scene:  # back to that scene's own camera
                self.scene_cameras[self.settings.scene] = self.settings.camera
            camera = self.scene_cameras.get(scene, self.settings.camera)
            self.settings = dataclasses.replace(self.settings, scene=scene, params=params, camera=camera)
            self.scene_params[scene] = params

    # -- screenshots ---------------------------------------------------------------------

    def export(self, source) -> Path | None:
        """Write the mesh on screen (its Source) as OBJ into the screenshot folder, named after
        it (cube-catmull-clark-2.obj; an existing file gets a number); errors go to the panel."""
        from viewer.export import default_export_name, export_mesh

        self.export_requested = False
        try:
            if source is None:
                raise TesseraError("nothing to export: this view draws no mesh of its own")
            name = Path(default_export_name(self.settings, source))
            path, k = self.screenshot_dir / name, 2
            while path.exists():
                path, k = self.screenshot_dir / f"{name.stem}-{k}{name.suffix}", k + 1
            path = export_mesh(self.settings, path, source)
        except TesseraError as exc:
            self.status.error = str(exc)
            return None
        self.status.screenshot = str(path)
        return path

    def take_screenshot_request(self) -> bool:
        """Whether a screenshot was asked for since the last call (the window then draws one)."""
        asked, self.screenshot_requested = self.screenshot_requested, False
        return asked

    def screenshot_settings(self, width: int, height: int) -> Settings | None:
        """The settings that reproduce the view: its size on screen and the samples it is drawn
        with; None (and the error in the panel) for a view too small for render.width/height."""
        try:
            return self.settings.with_values("render", width=width, height=height, samples=self.samples)
        except TesseraError as exc:
            self.status.error = str(exc)
            return None

    def screenshot_path(self, now: datetime | None = None) -> Path:
        stamp = (now or datetime.now()).strftime("%Y%m%d-%H%M%S-%f")[:-3]
        return self.screenshot_dir / f"tessera-{self.settings.scene}-{stamp}.png"

    def save_screenshot(self, image: np.ndarray, settings: Settings, now: datetime | None = None) -> Path | None:
        """The PNG and, beside it, the settings JSON that reproduces it, both or neither; errors go
        to the panel."""
        try:
            path = save_image(image, self.screenshot_path(now), settings)
        except TesseraError as exc:
            self.status.error = str(exc)
            return None
        self.status.screenshot = str(path)
        return path
