"""The `tessera` commands about the mesh on screen: export (OBJ), turntable (an animation
around it), pick (what lies under one pixel)."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from viewer.cli_args import backend_of, given_out, parse_at, parse_frames, settings_from_args


def cmd_export(args) -> int:
    from viewer.export import (SCENE_FORMATS, check_mesh_path, default_export_name, mesh_summary, scene_source,
                               write_mesh, write_scene)
    from viewer.images import check_output

    settings = settings_from_args(args)
    given = given_out(args)
    if given is not None:
        check_output(check_mesh_path(given))  # refused before the build, not after it
    t0 = time.perf_counter()
    source = scene_source(settings)
    if given is not None and Path(given).suffix.lower() in SCENE_FORMATS:
        out, summary = write_scene(source, given, settings.scene)
        ms = (time.perf_counter() - t0) * 1e3
        print(f"{out}: {settings.scene} scene {source.name} ({ms:.0f} ms): {summary}")
        return 0
    mesh = source.get_mesh()
    out = write_mesh(mesh, given or default_export_name(settings, source))
    ms = (time.perf_counter() - t0) * 1e3
    print(f"{out}: {settings.scene} mesh {source.name} ({ms:.0f} ms): {mesh_summary(mesh)}")
    return 0


def cmd_turntable(args) -> int:
    from viewer.export import check_turntable, turntable_frames, write_turntable
    from viewer.offscreen import OffscreenRenderer

    frames = parse_frames(args.frames)
    settings = settings_from_args(args)
    out = given_out(args) or f"{settings.scene}-turntable.png"
    check_turntable(settings, frames, out, not args.no_settings)
    renderer = OffscreenRenderer(backend_of(args))
    try:
        settings, note = renderer.fit(settings)  # so the JSON written below records what was drawn
        t0 = time.perf_counter()
        images = turntable_frames(renderer, settings, frames)
        ms = (time.perf_counter() - t0) * 1e3
    finally:
        renderer.release()
    if note:  # after the frames: a turntable that fails says one line, its error
        print(f"tessera: note: {note}", file=sys.stderr)
    written = write_turntable(images, out, None if args.no_settings else settings)
    what = f"{frames} frame{'s' if frames > 1 else ''}"
    if len(written) > 1:  # a PNG sequence
        what += f" ({written[0].name} ... {written[-1].name})"
    print(f"{out}: {what}, {settings.render.width}x{settings.render.height} {settings.scene} turntable from "
          f"azimuth {settings.camera.azimuth:g} at elevation {settings.camera.elevation:g} "
          f"({renderer.backend}, {ms:.0f} ms, {ms / frames:.0f} ms a frame)")
    return 0


def cmd_pick(args) -> int:
    from viewer.offscreen import OffscreenRenderer
    from viewer.picking import pick_scene_and_ray

    settings = settings_from_args(args)
    x, y = parse_at(args.at, (settings.render.width, settings.render.height))
    renderer = OffscreenRenderer(backend_of(args))
    try:
        pick, ray = pick_scene_and_ray(renderer, settings, x, y, args.kind)
    finally:
        renderer.release()
    answer = pick.as_json(settings.scene) if pick is not None else {"scene": settings.scene, "kind": None}
    answer["pixel"] = [x, y]
    if ray is not None:
        answer["ray"] = ray  # the exact CPU ray pick through the pixel's centre (the scene graph's)
    if pick is not None:
        answer["lines"] = pick.lines()
    print(json.dumps(answer, ensure_ascii=False))
    return 0
