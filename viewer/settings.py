"""Settings: the current scene, its parameters and the shared display/camera/render sections.

The same object is read from `--set section.key=value`, from a JSON settings file (the one a
screenshot writes beside its PNG) and from the panel; it is written back as JSON.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from viewer.errors import SettingsError
from viewer.params import Color, from_dict, param, spec_of, to_dict

FORMAT_VERSION = 1


@dataclass(frozen=True)
class DisplayParams:
    """How a scene is drawn; changing these only re-draws, never rebuilds geometry."""

    wireframe: bool = param(False, help="Overlay the triangle edges (works for lists, strips and fans)")
    wire_width: float = param(1.2, min=0.5, max=4.0, step=0.1, help="Wireframe line width in pixels")
    normal_vectors: bool = param(False, help="Draw the shading normals as short lines")
    normal_length: float = param(0.08, min=0.01, max=0.5, step=0.01, help="Normal vector length, fraction of the scene radius")
    strip_colors: bool = param(False, help="Give each triangle strip / fan (or each listed triangle) its own color")
    color: Color = param((0.78, 0.62, 0.42), help="Surface base color")
    background: str = param("gradient", choices=("gradient", "white", "black"), help="Background")


@dataclass(frozen=True)
class CameraParams:
    """Orbit camera around the centre of the scene's bounding sphere (z is up)."""

    azimuth: float = param(35.0, min=-180.0, max=180.0, step=1.0, help="Rotation about the up axis, degrees")
    elevation: float = param(25.0, min=-89.0, max=89.0, step=1.0, help="Angle above the horizon, degrees")
    distance: float = param(1.0, min=0.1, max=20.0, step=0.05, help="Distance as a multiple of the framing distance")
    fov: float = param(40.0, min=10.0, max=120.0, step=1.0, help="Vertical field of view, degrees")
    pan_x: float = param(0.0, min=-10.0, max=10.0, step=0.01, help="Sideways pan, in scene radii")
    pan_y: float = param(0.0, min=-10.0, max=10.0, step=0.01, help="Vertical pan, in scene radii")


@dataclass(frozen=True)
class RenderParams:
    """Offscreen image size and multisampling."""

    width: int = param(800, min=16, max=8192, help="Image width in pixels")
    height: int = param(600, min=16, max=8192, help="Image height in pixels")
    samples: int = param(4, choices=(0, 1, 2, 4, 8, 16),
                         help="MSAA samples (0 = off); more than the GL context offers is clamped to its maximum, with a note")


SHARED = {"display": DisplayParams, "camera": CameraParams, "render": RenderParams}


@dataclass(frozen=True)
class Settings:
    scene: str
    params: Any  # the scene's parameter dataclass instance
    display: DisplayParams = field(default_factory=DisplayParams)
    camera: CameraParams = field(default_factory=CameraParams)
    render: RenderParams = field(default_factory=RenderParams)

    @classmethod
    def default(cls, scene: str) -> "Settings":
        from viewer.scenes import get_scene

        return cls(scene=scene, params=get_scene(scene).Params())

    @classmethod
    def preset(cls, scene: str, preset: str) -> "Settings":
        """The defaults with one of the scene's presets applied (the gallery's and golden cases')."""
        from viewer.scenes import get_scene

        presets = get_scene(scene).presets
        if preset not in presets:
            raise SettingsError(f"scene {scene!r} has no preset {preset!r}; valid presets: {', '.join(presets)}")
        settings = cls.default(scene)
        for section, values in presets[preset].items():
            settings = settings.with_values(section, **values)
        return settings

    def section(self, name: str):
        if name == self.scene:
            return self.params
        if name in SHARED:
            return getattr(self, name)
        valid = ", ".join((self.scene, *SHARED))
        raise SettingsError(f"unknown section {name!r} for scene {self.scene!r}; valid sections: {valid}")

    def with_values(self, section: str, **values) -> "Settings":
        """A copy with some keys of one section replaced (values validated)."""
        current = self.section(section)
        checked = {k: spec_of(type(current), k, section).check(v, f"{section}.{k}") for k, v in values.items()}
        new = dataclasses.replace(current, **checked)
        attr = "params" if section == self.scene else section
        return dataclasses.replace(self, **{attr: new})

    def with_override(self, assignment: str) -> "Settings":
        """Apply one `section.key=value` assignment from the command line."""
        if "=" not in assignment or "." not in assignment.split("=", 1)[0]:
            raise SettingsError(f"--set {assignment!r}: expected section.key=value, e.g. {self.scene}.{_first_key(self)}=...")
        lhs, text = assignment.split("=", 1)
        section, key = lhs.strip().split(".", 1)
        current = self.section(section)
        value = spec_of(type(current), key, section).parse(text, f"{section}.{key}")
        return self.with_values(section, **{key: value})

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "tessera": FORMAT_VERSION,
            "scene": self.scene,
            self.scene: to_dict(self.params),
            **{name: to_dict(getattr(self, name)) for name in SHARED},
        }

    def to_json(self) -> str:
        return json.dumps(self.to_json_dict(), indent=2) + "\n"

    @classmethod
    def from_json_dict(cls, data: Any, source: str = "settings") -> "Settings":
        from viewer.scenes import get_scene, scene_names

        if not isinstance(data, dict):
            raise SettingsError(f"{source}: expected a JSON object with a 'scene' key")
        scene = data.get("scene")
        if not isinstance(scene, str):
            raise SettingsError(f"{source}: missing 'scene'; valid scenes: {', '.join(scene_names())}")
        try:
            scene_cls = get_scene(scene)
        except SettingsError as exc:
            raise SettingsError(f"{source}: {exc}") from None
        valid = {"tessera", "scene", scene, *SHARED}
        for key in data:
            if key not in valid:
                raise SettingsError(f"{source}: unknown key {key!r}; valid keys: {', '.join(sorted(valid))}")
        if data.get("tessera", FORMAT_VERSION) != FORMAT_VERSION:
            raise SettingsError(f"{source}: settings format {data['tessera']!r} is not supported (this is {FORMAT_VERSION})")
        return cls(
            scene=scene,
            params=from_dict(scene_cls.Params, data.get(scene, {}), scene, source),
            **{name: from_dict(kind, data.get(name, {}), name, source) for name, kind in SHARED.items()},
        )

    @classmethod
    def load(cls, path: str | Path) -> "Settings":
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise SettingsError(f"{path}: cannot read settings ({exc.strerror or exc})") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise SettingsError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
        return cls.from_json_dict(data, str(path))

    def save(self, path: str | Path) -> None:
        try:
            Path(path).write_text(self.to_json(), encoding="utf-8")
        except OSError as exc:
            raise SettingsError(f"cannot write {path}: {exc.strerror or exc}") from None


def fit_samples(settings: Settings, max_samples: int | None) -> tuple[Settings, str | None]:
    """`render.samples` as a GL context with `max_samples` can draw them: above its maximum, the
    largest valid count it allows, and a note that says so (the CLI prints it, the window's panel
    shows it, and settings written afterwards record the samples actually used)."""
    asked = settings.render.samples
    if max_samples is None or asked <= max(max_samples, 1):
        return settings, None
    valid = spec_of(RenderParams, "samples", "render").choices
    used = max(n for n in valid if n <= max(max_samples, 1))
    note = f"render.samples={asked} is more than this GL context allows ({max_samples}); drawing with {used}"
    return dataclasses.replace(settings, render=dataclasses.replace(settings.render, samples=used)), note


def _first_key(settings: Settings) -> str:
    fields = dataclasses.fields(settings.params)
    return fields[0].name if fields else "key"
