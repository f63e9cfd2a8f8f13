"""Settings: the current scene, its parameters and the shared display/camera/render sections.

The same object is read from `--set section.key=value`, from a JSON settings file (the one a
screenshot writes beside its PNG) and from the panel; it is written back as JSON.
"""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from geometry.regular_file import NO_WAIT, FileTooLarge, NotRegularFile, irregular_kind, read_regular
from viewer.errors import SettingsError
from geometry.quantities import SIMPLIFY_NAMES, SMOOTH_NAMES, STANDARD_NAMES, TERRAIN_NAMES
from viewer.colormap import COLORMAPS, RANGE_MODES
from viewer.params import Color, did_you_mean, from_dict, listed, param, shown, spec_of, specs, to_dict

FORMAT_VERSION = 1
MAX_SETTINGS_BYTES = 1 << 20  # a settings file is a few kB; more is not one (and /dev/zero never ends)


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
    quantity: str = param("none", choices=("none", *STANDARD_NAMES, *TERRAIN_NAMES, *SIMPLIFY_NAMES, *SMOOTH_NAMES),
                          help="Color the mesh by a per-vertex or per-face quantity, with its legend "
                               "(the panel lists those the mesh on screen has)")
    colormap: str = param("auto", choices=("auto", *COLORMAPS),
                          help="auto: viridis, coolwarm for signed quantities; categories get their own colors")
    color_range: str = param("auto", choices=("auto", *RANGE_MODES),
                             help="The values the colormap spans: data min-max, symmetric about 0, or clipped "
                                  "at percentiles (auto: by the quantity's kind)",
                             label="color range")
    clip_percent: float = param(2.0, min=0.0, max=25.0, step=0.5,
                                help="color range=percentile: the colormap spans the p-th to (100-p)-th percentile "
                                     "of the values; those outside take the end colors and the legend counts them",
                                label="clip percent", visible_when={"color_range": "percentile"})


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
        return cls(scene=scene, params=_scene(scene).Params())

    @classmethod
    def preset(cls, scene: str, preset: str) -> "Settings":
        """The defaults with one of the scene's presets applied (the gallery's and golden cases')."""
        presets = _scene(scene).presets
        if preset not in presets:
            raise SettingsError(f"scene {shown(scene)} has no preset {shown(preset)}; "
                                f"valid presets: {', '.join(presets)}")
        settings = cls.default(scene)
        for section, values in presets[preset].items():
            settings = settings.with_values(section, **values)
        return settings

    def section(self, name: str):
        if name == self.scene:
            return self.params
        if name in SHARED:
            return getattr(self, name)
        valid = (self.scene, *SHARED)
        raise SettingsError(f"unknown section {shown(name)} for scene {self.scene!r}; "
                            f"{did_you_mean(name, list(valid))}valid sections: {', '.join(valid)}")

    def with_values(self, section: str, /, **values) -> "Settings":  # positional: a key may be named "section"
        """A copy with some keys of one section replaced (values validated)."""
        current = self.section(section)
        checked = {k: spec_of(type(current), k, section).check(v, f"{section}.{k}") for k, v in values.items()}
        new = dataclasses.replace(current, **checked)
        attr = "params" if section == self.scene else section
        return dataclasses.replace(self, **{attr: new})

    def with_override(self, assignment: str) -> "Settings":
        """Apply one `section.key=value` assignment from the command line."""
        if "=" not in assignment or "." not in assignment.split("=", 1)[0]:
            raise SettingsError(f"--set {shown(assignment)}: expected section.key=value, "
                                f"e.g. {self.scene}.{_first_key(self)}=...")
        lhs, text = assignment.split("=", 1)
        section, key = lhs.strip().split(".", 1)
        current = self.section(section)
        value = spec_of(type(current), key, section).parse(text, f"{section}.{key}")
        return self.with_values(section, **{key: value})

    def to_json_dict(self, path: str | Path | None = None) -> dict[str, Any]:
        """The JSON object; `path` is the file it is written to (see to_json)."""
        folder = None if path is None else Path(os.path.realpath(path)).parent
        settings = self._paths(lambda value: _written_path(value, folder))
        return {
            "tessera": FORMAT_VERSION,
            "scene": settings.scene,
            settings.scene: to_dict(settings.params),
            **{name: to_dict(getattr(settings, name)) for name in SHARED},
        }

    def to_json(self, path: str | Path | None = None) -> str:
        """The settings as JSON text. Path-valued parameters (subdivision.mesh) are written
        absolute, or, given the `path` of the file the text goes to and a file inside that file's
        folder, relative to it: the folder moved with its mesh still reproduces the image."""
        return json.dumps(self.to_json_dict(path), indent=2) + "\n"

    @classmethod
    def from_json_dict(cls, data: Any, source: str = "settings") -> "Settings":
        """Settings from a parsed JSON object; `source` names it in errors. Paths stay as given."""
        from viewer.scenes import scene_names

        if not isinstance(data, dict):
            raise SettingsError(f"{source}: expected a JSON object with a 'scene' key")
        scene = data.get("scene")
        if not isinstance(scene, str):
            what = "missing 'scene'" if scene is None else f"'scene' is {shown(scene)}, not a name"
            raise SettingsError(f"{source}: {what}; valid scenes: {', '.join(scene_names())}")
        try:
            scene_cls = _scene(scene)
        except SettingsError as exc:
            raise SettingsError(f"{source}: {exc}") from None
        valid = {"tessera", "scene", scene, *SHARED}
        for key in data:
            if key not in valid:
                raise SettingsError(f"{source}: unknown key {shown(key)}; valid keys: {', '.join(sorted(valid))}")
        version = data.get("tessera", FORMAT_VERSION)
        if type(version) is not int or version != FORMAT_VERSION:  # not True, not 1.0
            raise SettingsError(f"{source}: settings format {shown(version)} is not supported "
                                f"(this is {FORMAT_VERSION})")
        return cls(
            scene=scene,
            params=from_dict(scene_cls.Params, data.get(scene, {}), scene, source),
            **{name: from_dict(kind, data.get(name, {}), name, source) for name, kind in SHARED.items()},
        )

    @classmethod
    def load(cls, path: str | Path) -> "Settings":
        """Read a settings file: a regular file of at most MAX_SETTINGS_BYTES of UTF-8 JSON.
        Relative paths in it (subdivision.mesh) are read against the file's own folder (the real
        one, symlinks followed). Every problem is one SettingsError line naming the file."""
        source = shown(Path(path))
        text = _text(_read_regular(path, source), source)
        try:
            parsed = json.loads(text, parse_int=_json_int)
        except json.JSONDecodeError as exc:
            raise SettingsError(f"{source}:{exc.lineno}: not valid JSON ({exc.msg})") from None
        except RecursionError:
            raise SettingsError(f"{source}: not a settings file (JSON nested too deeply)") from None
        folder = Path(os.path.realpath(path)).parent
        return cls.from_json_dict(parsed, source)._paths(lambda value: _read_path(value, folder))

    def save(self, path: str | Path) -> None:
        """Write the settings JSON to `path` (paths relative to its folder where inside it, see to_json).
        Only a regular file is written: a FIFO or device in the way is refused, never opened to block."""
        cannot = f"cannot write {shown(Path(path))}"
        try:
            data = self.to_json(path).encode("utf-8")
            try:
                _refuse_irregular(os.stat(path), cannot)
            except FileNotFoundError:
                pass
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | NO_WAIT, 0o666)
            with os.fdopen(fd, "wb") as f:
                _refuse_irregular(os.fstat(fd), cannot)  # one swapped in since the stat
                f.truncate(0)
                f.write(data)
        except (OSError, ValueError) as exc:  # ValueError: a NUL in the path
            raise SettingsError(f"{cannot}: {getattr(exc, 'strerror', None) or exc}") from None

    def _paths(self, change: Callable[[str], str]) -> "Settings":
        """A copy with `change` applied to every value that names a file (see ParamSpec.is_path)."""
        replaced = {}
        for attr in ("params", *SHARED):
            obj = getattr(self, attr)
            new = {s.name: change(getattr(obj, s.name)) for s in specs(type(obj)) if s.is_path(getattr(obj, s.name))}
            if new:
                replaced[attr] = dataclasses.replace(obj, **new)
        return dataclasses.replace(self, **replaced) if replaced else self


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


def _scene(name: str):
    from viewer.scenes import SCENES

    if name not in SCENES:
        raise SettingsError(f"unknown scene {shown(name)}; {did_you_mean(name, list(SCENES))}"
                            f"valid scenes: {listed(list(SCENES), name)}")
    return SCENES[name]


class _JsonInt:
    """An integer in a JSON file longer than Python converts (4300 digits): kept as its digit
    count, so validation refuses it naming the key, like any other value out of range."""

    def __init__(self, text: str) -> None:
        self.digits = len(text.lstrip("-"))

    def __repr__(self) -> str:
        return f"an integer of {self.digits} digits"


def _json_int(text: str):
    try:
        return int(text)
    except ValueError:
        return _JsonInt(text)


def _refuse_irregular(st: os.stat_result, prefix: str) -> None:
    kind = irregular_kind(st.st_mode)
    if kind is not None:
        raise SettingsError(f"{prefix}: not a regular file ({kind})")


def _read_regular(path: str | Path, source: str) -> bytes:
    """The bytes of `path`: a regular file (symlinks followed; a FIFO is never opened to block,
    see geometry/regular_file.py) of at most MAX_SETTINGS_BYTES."""
    try:
        return read_regular(path, MAX_SETTINGS_BYTES)
    except NotRegularFile as exc:
        raise SettingsError(f"{source}: not a regular file ({exc.kind})") from None
    except FileTooLarge:
        _refuse_large(MAX_SETTINGS_BYTES + 1, source)
    except ValueError:  # "embedded null byte"
        raise SettingsError(f"{source}: cannot read settings (the path contains a NUL character)") from None
    except OSError as exc:
        raise SettingsError(f"{source}: cannot read settings ({exc.strerror or exc})") from None


def _refuse_large(size: int, source: str) -> None:
    if size > MAX_SETTINGS_BYTES:
        raise SettingsError(f"{source}: too large for a settings file (over {MAX_SETTINGS_BYTES >> 20} MiB)")


def _text(data: bytes, source: str) -> str:
    """The file's bytes as UTF-8 text (a byte order mark is fine); UTF-16 and other bytes are refused."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise SettingsError(f"{source}: the file is UTF-16 text; settings files are UTF-8")
    if b"\0" in data:
        line = data.count(b"\n", 0, data.index(b"\0")) + 1
        raise SettingsError(f"{source}:{line}: NUL bytes in the file; settings files are UTF-8 text (is it UTF-16?)")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise SettingsError(f"{source}:{line}: not UTF-8 text (byte 0x{data[exc.start]:02x})") from None


def _read_path(value: str, folder: Path) -> str:
    """A path from a settings file: relative ones are relative to the file's `folder`."""
    return value if os.path.isabs(os.path.expanduser(value)) else os.path.join(folder, value)


def _written_path(value: str, folder: Path | None) -> str:
    """A path as a settings file records it: relative to the file's `folder` when inside it, else absolute."""
    absolute = os.path.abspath(os.path.expanduser(value))
    if folder is not None:
        try:
            return Path(os.path.realpath(absolute)).relative_to(folder).as_posix()
        except ValueError:
            pass
    return absolute


def _first_key(settings: Settings) -> str:
    fields = dataclasses.fields(settings.params)
    return fields[0].name if fields else "key"
