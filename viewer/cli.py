"""The `tessera` command: scenes, render, gallery, info (and, without a command, the main job)."""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from pathlib import Path

from viewer.errors import SettingsError, TesseraError
from viewer.settings import SHARED, Settings

_SIZE = re.compile(r"^\s*(\d+)\s*[xX×]\s*(\d+)\s*$")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tessera", description="Real-time demo of geometric representations (OpenGL).")
    p.add_argument("--backend", help="offscreen GL backend: auto (default), egl or osmesa; also $TESSERA_GL_BACKEND")
    window = p.add_argument_group("the window (no COMMAND)")
    window.add_argument("--scene", dest="window_scene", metavar="SCENE", help="scene to open (default: the first, see `tessera scenes`)")
    window.add_argument("--settings", dest="window_settings", metavar="FILE", help="start from a settings JSON")
    window.add_argument("--set", dest="window_set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a parameter (repeatable)")
    window.add_argument("--window-size", default="1280x720", metavar="WxH", help="window size (default 1280x720)")
    window.add_argument("--screenshot-dir", default="screenshots", metavar="DIR", help="where S / Screenshot writes")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    sub.add_parser("scenes", help="list scenes and every parameter with default, range and help")

    r = sub.add_parser("render", help="render one scene to a PNG offscreen")
    r.add_argument("scene", nargs="?", help="scene name (see `tessera scenes`); optional with --settings")
    r.add_argument("--settings", metavar="FILE", help="JSON settings file (e.g. the one a screenshot writes)")
    _common_render_args(r)
    r.add_argument("--out", metavar="PNG", help="output path (default: SCENE.png)")
    r.add_argument("--no-settings", action="store_true",
                   help="do not write the settings JSON beside the PNG (written by default, so every image can be reproduced)")

    g = sub.add_parser("gallery", help="render every scene's presets and a contact sheet")
    g.add_argument("--out", default="out", metavar="DIR", help="output folder (default: out/)")
    _common_render_args(g, default_size="400x400")

    sub.add_parser("info", help="what each GL backend gives: works?, renderer, GL version, samples, tessellation")
    return p


def _common_render_args(p: argparse.ArgumentParser, default_size: str | None = None) -> None:
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a parameter, e.g. sphere.latitudes=6 or display.wireframe=true (repeatable)")
    p.add_argument("--size", default=default_size, metavar="WxH", help="image size, e.g. 800x600")
    p.add_argument("--samples", type=str, metavar="N", help="MSAA samples: 0, 2, 4, 8 or 16")
    p.add_argument("--backend", dest="sub_backend", help=argparse.SUPPRESS)


def parse_size(text: str) -> tuple[int, int]:
    m = _SIZE.match(text)
    if not m:
        raise SettingsError(f"--size {text!r}: expected WIDTHxHEIGHT, e.g. 800x600")
    return int(m.group(1)), int(m.group(2))


def _apply_render_args(settings: Settings, args) -> Settings:
    if args.size:
        w, h = parse_size(args.size)
        settings = settings.with_override(f"render.width={w}").with_override(f"render.height={h}")
    if args.samples is not None:
        settings = settings.with_override(f"render.samples={args.samples}")
    for assignment in args.set:
        settings = settings.with_override(assignment)
    return settings


def start_settings(settings_file: str | None, scene: str | None, default_scene: str | None = None) -> Settings:
    """The settings a run starts from, the same for the window and `tessera render`: the file,
    else the scene's defaults. A scene named beside a file must be the file's own: anything else
    is an error, not a choice between them."""
    if settings_file:
        settings = Settings.load(settings_file)
        if scene and scene != settings.scene:
            raise SettingsError(f"scene {scene!r} conflicts with {settings_file}, which is for scene {settings.scene!r}; "
                                "give one of them, or the file's scene")
        return settings
    scene = scene or default_scene
    if not scene:
        raise SettingsError("render needs a scene name or --settings FILE; see `tessera scenes`")
    return Settings.default(scene)


def settings_from_args(args) -> Settings:
    return _apply_render_args(start_settings(args.settings, args.scene), args)


def _check_writable(path: Path) -> None:
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if path.is_dir():
        raise TesseraError(f"cannot write {path}: it is a folder")
    if not os.access(parent, os.W_OK):
        raise TesseraError(f"cannot write {path}: {parent} is not writable")


def _backend(args) -> str | None:
    return getattr(args, "sub_backend", None) or args.backend


def cmd_render(args) -> int:
    from viewer.images import save_png
    from viewer.offscreen import OffscreenRenderer

    settings = settings_from_args(args)
    out = Path(args.out or f"{settings.scene}.png")
    _check_writable(out)
    renderer = OffscreenRenderer(_backend(args))
    try:
        settings = renderer.fit_and_note(settings)  # so the JSON written below records what was drawn
        t0 = time.perf_counter()
        image, stats = renderer.render(settings)
        ms = (time.perf_counter() - t0) * 1e3
    finally:
        renderer.release()
    save_png(image, out)
    if not args.no_settings:
        settings.save(out.with_suffix(".json"))
    summary = ", ".join(f"{k} {v}" for k, v in stats.items())
    print(f"{out}: {settings.render.width}x{settings.render.height} {settings.scene} ({renderer.backend}, {ms:.0f} ms): {summary}")
    return 0


def cmd_gallery(args) -> int:
    from viewer.gallery import render_gallery

    render_gallery(Path(args.out), lambda s: _apply_render_args(s, args), _backend(args))
    return 0


def cmd_scenes(args) -> int:
    from viewer.params import specs
    from viewer.scenes import SCENES

    def show(section: str, cls: type) -> None:
        for s in specs(cls):
            valid = s.describe_valid()
            print(f"    {section}.{s.name} = {_format_value(s.default):<10} {valid}. {s.help}")

    for name, scene in SCENES.items():
        print(f"{name}: {scene.title}   presets: {', '.join(scene.presets)}")
        show(name, scene.Params)
    print("shared sections (every scene):")
    for name, cls in SHARED.items():
        show(name, cls)
    return 0


def _format_value(value, limit: int = 40) -> str:
    """A value as --set takes it: numbers "a,b,c", points "x,y; x,y" (shortened when long)."""
    if isinstance(value, tuple):
        text = "; ".join(",".join(f"{c:g}" for c in v) for v in value) if value and isinstance(value[0], tuple) \
            else ",".join(f"{c:g}" for c in value)
        return text if len(text) <= limit else text[: limit - 3] + "..."
    return str(value)


def cmd_info(args) -> int:
    from viewer.context import BACKENDS, ENV_VAR, probe, requested_backend

    choice = requested_backend(args.backend)
    any_works = False
    for name in BACKENDS:
        r = probe(name)
        if r.get("works"):
            any_works = True
            print(f"{name:7s} works: {r['renderer']}; OpenGL {r['version']}; max samples {r['max_samples']}; "
                  f"tessellation {'yes' if r['tessellation'] else 'no'}; geometry shaders {'yes' if r['geometry_shaders'] else 'no'}; "
                  f"compute {'yes' if r['compute'] else 'no'}")
        else:
            print(f"{name:7s} fails: {r.get('error')}")
    print(f"selected: {choice} (--backend or ${ENV_VAR}; auto tries {' then '.join(BACKENDS)})")
    return 0 if any_works else 2


def cmd_default(args) -> int:
    """The main job: the window where there is a display, else the gallery offscreen into out/."""
    settings = start_settings(args.window_settings, args.window_scene, next(iter(_scenes())))
    for assignment in args.window_set:
        settings = settings.with_override(assignment)
    size = parse_size(args.window_size)

    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        from viewer.app import WindowUnavailable, run_window

        try:
            run_window(settings, size, Path(args.screenshot_dir))
            return 0
        except WindowUnavailable as exc:
            why = str(exc)
    else:
        why = "no display (DISPLAY and WAYLAND_DISPLAY are unset)"
    print(f"tessera: {why}; rendering the gallery offscreen into out/")
    args.out, args.set, args.size, args.samples = "out", [], "400x400", None
    return cmd_gallery(args)


def _scenes():
    from viewer.scenes import SCENES

    return SCENES


COMMANDS = {"render": cmd_render, "gallery": cmd_gallery, "scenes": cmd_scenes, "info": cmd_info, None: cmd_default}


def _no_window_options(args) -> None:
    """The window's --scene/--settings/--set before a COMMAND would be ignored by it: say so."""
    given = [name for name, value in (("--scene", args.window_scene), ("--settings", args.window_settings),
                                      ("--set", args.window_set)) if value]
    if args.command in ("render", "gallery") and given:
        form = "render SCENE --settings FILE --set SECTION.KEY=VALUE" if args.command == "render" \
            else "gallery --set SECTION.KEY=VALUE"
        raise TesseraError(f"{', '.join(given)} before {args.command!r}: the window's options; put them after "
                           f"it (tessera {form})")


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        _no_window_options(args)
        return COMMANDS[args.command](args)
    except TesseraError as exc:
        print(f"tessera: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
