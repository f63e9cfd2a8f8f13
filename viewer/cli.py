"""The `tessera` command: scenes, render, export, turntable, gallery, info (and, without a command,
the main job)."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from viewer.errors import TesseraError
from viewer.export import DEFAULT_TURNTABLE_FRAMES, TURNTABLE_FRAMES
from viewer.selection import KINDS
from viewer.cli_args import (apply_render_args, backend_of, given_out, parse_size, settings_from_args,
                              start_settings)
from viewer.cli_mesh import cmd_export, cmd_pick, cmd_turntable
from viewer.settings import SHARED, Settings

class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line like every other error, not usage text and SystemExit."""

    def error(self, message: str):
        # argparse quotes the arguments it did not take whole: a pasted list of points can be
        # thousands of characters, so the line names them cut short
        if len(message) > 200:
            message = message[:180] + "…"
        raise TesseraError(f"{message} (see `{self.prog} --help`)")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="tessera", description="Real-time demo of geometric representations (OpenGL).")
    p.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    p.add_argument("--backend", help="offscreen GL backend: auto (default), egl or osmesa; also $TESSERA_GL_BACKEND")
    window = p.add_argument_group("the window (no COMMAND)")
    window.add_argument("--scene", dest="window_scene", metavar="SCENE", help="scene to open (default: the first, see `tessera scenes`)")
    window.add_argument("--settings", dest="window_settings", metavar="FILE", help="start from a settings JSON")
    window.add_argument("--set", dest="window_set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a parameter (repeatable)")
    window.add_argument("--window-size", default="1280x720", metavar="WxH", help="window size (default 1280x720)")
    window.add_argument("--screenshot-dir", default="screenshots", metavar="DIR", help="where S / Screenshot writes")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    sc = sub.add_parser("scenes", help="list scenes and every parameter with default, range and help")
    sc.add_argument("scene", nargs="?", help="only this scene (and the shared sections)")
    sc.add_argument("--lesson", action="store_true",
                    help="the scene's lesson instead: what it shows, the formulas, the course's questions, the tour")

    r = sub.add_parser("render", help="render one scene to a PNG offscreen")
    _scene_args(r)
    _common_render_args(r)
    r.add_argument("--out", metavar="IMAGE",
                   help="output image (default: SCENE.png); its extension picks the format: .png, .jpg/.jpeg, .bmp, "
                        ".tif/.tiff, .webp; missing folders are created. The image and its settings JSON are "
                        "written together at the end, or (on an error) neither")
    r.add_argument("--no-settings", action="store_true",
                   help="do not write the settings JSON beside the image (written by default, so every image can be reproduced)")

    e = sub.add_parser("export", help="write the mesh a scene draws as an OBJ file (no GL needed)")
    _scene_args(e)
    _set_arg(e)
    e.add_argument("--out", metavar="MESH",
                   help="output mesh, .obj (default: the mesh's name, e.g. cube.obj or cube-catmull-clark-2.obj); "
                        "the mesh behind the picture: shared vertices, quads kept as quads, no water plane; "
                        "missing folders are created; written at the end, or (on an error) not at all. "
                        "2D views (the curve scene, terrain.view=profile) have no mesh and are refused")

    t = sub.add_parser("turntable", help="render a scene from all around to an animated PNG or GIF, or PNG frames")
    _scene_args(t)
    _common_render_args(t)
    t.add_argument("--frames", default=str(DEFAULT_TURNTABLE_FRAMES), metavar="N",
                   help=f"frames in one turn, {TURNTABLE_FRAMES[0]} to {TURNTABLE_FRAMES[1]} (default "
                        f"{DEFAULT_TURNTABLE_FRAMES}); camera.azimuth steps 360/N degrees from its setting, at the "
                        "set elevation and distance around the scene's framed bounds; frame 0 is `tessera render`'s image")
    t.add_argument("--out", metavar="ANIMATION",
                   help="output (default: SCENE-turntable.png): .png or .apng (animated PNG), .gif, or a folder "
                        "ending with '/' for frame_000.png, frame_001.png, ...; missing folders are created. "
                        "The frames and the settings JSON are written together at the end, or (on an error) none. "
                        "A 2D view (the curve scene, terrain.view=profile) is refused: the camera cannot circle it")
    t.add_argument("--no-settings", action="store_true",
                   help="do not write the settings JSON (beside the animation, or DIR/settings.json for a folder; "
                        "`tessera render --settings` of it draws frame 0)")

    k = sub.add_parser("pick", help="what lies under one pixel of a render: one JSON line (scene, kind, index, position)")
    _scene_args(k)
    _set_arg(k)
    k.add_argument("--at", required=True, metavar="X,Y",
                   help="the pixel, counted from the top left of the image (as an image viewer shows it)")
    k.add_argument("--size", metavar="WxH", help="image size, as for render (default: render.width x render.height)")
    k.add_argument("--kind", default="face", choices=KINDS, help="what to pick: face (default), vertex or edge")
    k.add_argument("--backend", dest="sub_backend", help=argparse.SUPPRESS)

    g = sub.add_parser("gallery", help="render every scene's presets and a contact sheet")
    g.add_argument("--out", default="out", metavar="DIR",
                   help="output folder (default: out/), created if missing; every file is written at the end, or none")
    _common_render_args(g, default_size="400x400")
    g.add_argument("--captions", action="store_true",
                   help="each scene's presets in its tour's order, with the lesson's caption under each tile")

    sub.add_parser("info", help="what each GL backend gives: works?, renderer, GL version, samples, tessellation")
    return p


def _common_render_args(p: argparse.ArgumentParser, default_size: str | None = None) -> None:
    _set_arg(p)
    p.add_argument("--size", default=default_size, metavar="WxH", help="image size, e.g. 800x600")
    p.add_argument("--samples", type=str, metavar="N", help=f"MSAA samples: {_samples_choices()} (0: off)")
    p.add_argument("--backend", dest="sub_backend", help=argparse.SUPPRESS)


def _scene_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", nargs="?", help="scene name (see `tessera scenes`); optional with --settings")
    p.add_argument("--settings", metavar="FILE", help="JSON settings file (e.g. the one a screenshot writes)")
    p.add_argument("--preset", metavar="NAME", help="start from one of the scene's presets (see `tessera scenes SCENE`)")


def _set_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a parameter, e.g. sphere.latitudes=6 or display.wireframe=true (repeatable)")


def cmd_render(args) -> int:
    from viewer.images import AtomicOutputs, check_output, image_format, settings_path, table_csv
    from viewer.offscreen import OffscreenRenderer

    settings = settings_from_args(args)
    out = Path(given_out(args) or f"{settings.scene}.png")
    image_format(out)  # refused before the render, not after it
    check_output(out)
    if not args.no_settings:
        check_output(settings_path(out))
    renderer = OffscreenRenderer(backend_of(args))
    try:
        settings, note = renderer.fit(settings)  # so the JSON written below records what was drawn
        t0 = time.perf_counter()
        image, stats = renderer.render(settings)
        ms = (time.perf_counter() - t0) * 1e3
    finally:
        renderer.release()
    if note:  # after the render: a render that fails says one line, its error
        print(f"tessera: note: {note}", file=sys.stderr)
    with AtomicOutputs() as files:  # the image, its settings and the scene's table: all or none
        files.add_image(image, out, None if args.no_settings else settings)
        if renderer.last_table is not None:
            files.add(out.with_suffix(".csv"), table_csv(*renderer.last_table))
    summary = ", ".join(f"{k} {v}" for k, v in stats.items())
    print(f"{out}: {settings.render.width}x{settings.render.height} {settings.scene} ({renderer.backend}, {ms:.0f} ms): {summary}")
    return 0


def cmd_gallery(args) -> int:
    from viewer.gallery import render_gallery

    render_gallery(Path(given_out(args)), lambda s: apply_render_args(s, args), backend_of(args), getattr(args, "captions", False))
    return 0


def cmd_scenes(args) -> int:
    from viewer.params import specs
    from viewer.scenes import SCENES

    if args.scene is not None:
        Settings.default(args.scene)  # an unknown name is refused as everywhere else
    if args.lesson:
        from viewer.lesson_text import print_lesson

        if args.scene is None:
            raise TesseraError("--lesson needs a scene, e.g. `tessera scenes sphere --lesson`")
        return print_lesson(args.scene)
    scenes = {n: s for n, s in SCENES.items() if args.scene in (None, n)}
    sections = [*((n, s.Params) for n, s in scenes.items()), *SHARED.items()]
    # one column width for every table, so keys, defaults and what is valid line up
    key_w = max(len(f"{n}.{s.name}") for n, cls in sections for s in specs(cls))
    value_w = max(len(_format_value(s.default, _DEFAULT_W)) for _, cls in sections for s in specs(cls))

    def show(section: str, cls: type) -> None:
        for s in specs(cls):
            key = f"{section}.{s.name}"
            print(f"    {key:<{key_w}} = {_format_value(s.default, _DEFAULT_W):<{value_w}}  {s.describe_valid()}. {s.help}")

    for name, scene in scenes.items():
        print(f"{name}: {scene.title}   presets: {', '.join(scene.presets)}")
        show(name, scene.Params)
    print("shared sections (every scene):")
    for name, cls in SHARED.items():
        show(name, cls)
    return 0


_DEFAULT_W = 24  # a longer default (control points) is cut to this, so the column stays narrow


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("tessera")
    except PackageNotFoundError:
        return "(not installed)"


def _samples_choices() -> str:
    from viewer.params import spec_of
    from viewer.settings import RenderParams

    choices = [str(c) for c in spec_of(RenderParams, "samples", "render").choices]
    return ", ".join(choices[:-1]) + " or " + choices[-1]


def _format_value(value, limit: int = 40) -> str:
    """A value as --set takes it: numbers "a,b,c", points "x,y; x,y" (shortened when long),
    booleans true/false."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple) and not value:
        return '""'  # an empty list (no weights, no knots), as a shell takes it: --set curve.weights=""
    if isinstance(value, tuple):
        text = "; ".join(",".join(f"{c:g}" for c in v) for v in value) if value and isinstance(value[0], tuple) \
            else ",".join(f"{c:g}" for c in value)
        return text if len(text) <= limit else text[: limit - 3] + "..."
    if value == "":
        return '""'  # empty text (no file, no node), as above
    return str(value)


def cmd_info(args) -> int:
    from viewer.context import BACKENDS, ENV_VAR, probe, requested_backend

    choice = requested_backend(args.backend)
    working = []
    for name in BACKENDS:
        r = probe(name)
        if r.get("works"):
            working.append(name)
            print(f"{name:7s} works: {r['renderer']}; OpenGL {r['version']}; max samples {r['max_samples']}; "
                  f"tessellation {'yes' if r['tessellation'] else 'no'}; geometry shaders {'yes' if r['geometry_shaders'] else 'no'}; "
                  f"compute {'yes' if r['compute'] else 'no'}")
        else:
            print(f"{name:7s} fails: {r.get('error')}")
    if choice == "auto":
        chosen = f"auto, which gives {working[0]}" if working else "auto, which finds none that works"
    else:
        chosen = choice if choice in working else f"{choice}, which fails"
    print(f"selected: {chosen} (--backend or ${ENV_VAR}; auto tries {' then '.join(BACKENDS)})")
    return 0 if working else 2


def cmd_default(args) -> int:
    """The main job: the window where there is a display, else the gallery offscreen into out/."""
    settings = start_settings(args.window_settings, args.window_scene, next(iter(_scenes())))
    for assignment in args.window_set:
        settings = settings.with_override(assignment)
    size = parse_size(args.window_size, "--window-size")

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
    # a newcomer's first picture: each scene's presets in teaching order, with the lessons' captions
    args.out, args.set, args.size, args.samples, args.captions = "out", [], "400x400", None, True
    return cmd_gallery(args)


def _scenes():
    from viewer.scenes import SCENES

    return SCENES


COMMANDS = {"render": cmd_render, "export": cmd_export, "turntable": cmd_turntable, "pick": cmd_pick,
            "gallery": cmd_gallery,
            "scenes": cmd_scenes, "info": cmd_info, None: cmd_default}


def _no_window_options(args) -> None:
    """The window's --scene/--settings/--set before a COMMAND would be ignored by it: say so."""
    given = [name for name, value in (("--scene", args.window_scene), ("--settings", args.window_settings),
                                      ("--set", args.window_set)) if value]
    if args.command in ("render", "export", "turntable", "gallery") and given:
        form = "gallery --set SECTION.KEY=VALUE" if args.command == "gallery" \
            else f"{args.command} SCENE --settings FILE --set SECTION.KEY=VALUE"
        raise TesseraError(f"{', '.join(given)} before {args.command!r}: the window's options; put them after "
                           f"it (tessera {form})")


def main(argv: list[str] | None = None) -> int:
    """Run one command; its exit code: 0, 2 for bad input (one line on stderr), 130 on Ctrl-C,
    141 when whoever reads stdout stops reading (`tessera scenes | head`), quietly as other tools do."""
    try:
        try:
            args = _parser().parse_args(argv)
        except SystemExit as exc:  # --help
            return exc.code if isinstance(exc.code, int) else 0
        _no_window_options(args)
        code = COMMANDS[args.command](args)
        sys.stdout.flush()  # a closed pipe shows here, not as a traceback at interpreter exit
        return code
    except TesseraError as exc:
        print(f"tessera: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        _silence_stdout()
        return 141


def _one_line(message: str) -> str:
    """Control characters (a newline inside a value) escaped, so an error stays one line."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in message)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # not a real file (tests capture it)
        pass


if __name__ == "__main__":
    raise SystemExit(main())
