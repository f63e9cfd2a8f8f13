"""What the `tessera` commands share: their settings from --settings, a scene and --set, sizes,
frame counts and pixels in ASCII digits, and --out and --backend as given."""

from __future__ import annotations

import re

from viewer.errors import SettingsError, TesseraError
from viewer.export import DEFAULT_TURNTABLE_FRAMES, TURNTABLE_FRAMES
from viewer.params import shown
from viewer.settings import Settings

# ASCII digits only (\d would take "٦٤"); a number longer than this is refused before int() sees it
_SIZE = re.compile(r"^\s*([0-9]+)\s*[xX×]\s*([0-9]+)\s*$", re.ASCII)
_SIZE_DIGITS = 5
_COUNT = re.compile(r"^\s*([0-9]{1,6})\s*$", re.ASCII)
_AT = re.compile(r"^\s*([0-9]{1,5})\s*,\s*([0-9]{1,5})\s*$", re.ASCII)


def parse_size(text: str, option: str = "--size") -> tuple[int, int]:
    """WIDTHxHEIGHT in ASCII digits; the range is the caller's to check (render.width/height)."""
    m = _SIZE.match(text)
    if not m:
        raise SettingsError(f"{option} {shown(text)}: expected WIDTHxHEIGHT in ASCII digits, e.g. 800x600")
    if max(len(m.group(1)), len(m.group(2))) > _SIZE_DIGITS:
        raise SettingsError(f"{option} {shown(text)}: a number that long is no image size; "
                            "width and height are at most 8192, e.g. 800x600")
    return int(m.group(1)), int(m.group(2))


def parse_frames(text: str) -> int:
    """--frames: a whole number in ASCII digits within TURNTABLE_FRAMES."""
    lo, hi = TURNTABLE_FRAMES
    m = _COUNT.match(text)
    if not m or not lo <= int(m.group(1)) <= hi:
        raise SettingsError(f"--frames {shown(text)}: expected a whole number from {lo} to {hi} in ASCII digits, "
                            f"e.g. --frames {DEFAULT_TURNTABLE_FRAMES}")
    return int(m.group(1))


def apply_render_args(settings: Settings, args) -> Settings:
    if getattr(args, "size", None):  # export has no --size or --samples
        w, h = parse_size(args.size)
        settings = settings.with_override(f"render.width={w}").with_override(f"render.height={h}")
    if getattr(args, "samples", None) is not None:
        settings = settings.with_override(f"render.samples={args.samples}")
    for assignment in args.set:
        settings = settings.with_override(assignment)
    return settings


def start_settings(settings_file: str | None, scene: str | None, default_scene: str | None = None,
                   command: str = "render", preset: str | None = None) -> Settings:
    """The settings a run starts from, the same for the window and `tessera render`: the file,
    else the scene's defaults. A scene named beside a file must be the file's own: anything else
    is an error, not a choice between them."""
    if settings_file and preset:
        raise SettingsError(f"--preset {preset} and --settings {settings_file}: give one of them")
    if settings_file:
        settings = Settings.load(settings_file)
        if scene and scene != settings.scene:
            raise SettingsError(f"scene {scene!r} conflicts with {settings_file}, which is for scene {settings.scene!r}; "
                                "give one of them, or the file's scene")
        return settings
    scene = scene or default_scene
    if not scene:
        raise SettingsError(f"{command} needs a scene name or --settings FILE; see `tessera scenes`")
    return Settings.preset(scene, preset) if preset else Settings.default(scene)


def settings_from_args(args) -> Settings:
    return apply_render_args(start_settings(args.settings, args.scene, command=args.command,
                                            preset=getattr(args, "preset", None)), args)


def given_out(args) -> str | None:
    """--out as given; an empty one (`--out "$UNSET"`) is refused rather than read as the default."""
    if args.out == "":
        what, example = OUT_EXAMPLES[args.command]
        raise TesseraError(f"--out is empty; give {what}, e.g. --out {example}")
    return args.out


OUT_EXAMPLES = {"render": ("an image path", "sphere.png"), "gallery": ("a folder", "out/"),
                 "export": ("a mesh path", "mesh.obj"), "turntable": ("an animation path or a folder/", "spin.png")}


def backend_of(args) -> str | None:
    return getattr(args, "sub_backend", None) or args.backend


def parse_at(text: str, size: tuple[int, int]) -> tuple[int, int]:
    """--at X,Y: a pixel of the image, in ASCII digits, inside it."""
    m = _AT.match(text)
    if not m:
        raise SettingsError(f"--at {shown(text)}: expected X,Y in ASCII digits (pixels from the top left), e.g. --at 400,300")
    x, y = int(m.group(1)), int(m.group(2))
    if not (x < size[0] and y < size[1]):
        raise SettingsError(f"--at {x},{y}: outside the {size[0]}x{size[1]} image (x in 0..{size[0] - 1}, "
                            f"y in 0..{size[1] - 1})")
    return x, y
