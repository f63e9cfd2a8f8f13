"""Exports of a scene beyond one image: the mesh behind its picture as an OBJ file, and a
turntable (frames circling it) as an animated PNG, a GIF or a numbered PNG sequence.

The mesh export is GL-free: the scene is built on the CPU (`Scene.build`), so `tessera export`
needs no context and the window's panel can call `export_mesh` with its current settings. What
is written is the scene's `Source` mesh, not the drawn buffers: shared vertices stay shared where
facet shading splits them for drawing, quads stay quads (a subdivision PolyMesh), a
GPU-tessellated teapot is tessellated on the CPU at the same level, the terrain's water plane
is left out. Reading the file back (geometry.obj.read_obj) gives the same positions, bit for
bit, and the same faces. The turntable needs an OffscreenRenderer (GL imported only there).

Importing this module is cheap (the CLI reads its constants to build its help): numpy, Pillow
and the scenes are imported by the functions that use them.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from viewer.errors import TesseraError

if TYPE_CHECKING:
    from viewer.scenes.base import Source
    from viewer.settings import Settings

MESH_FORMATS = (".obj",)
SCENE_FORMATS = (".gltf", ".glb")  # a scene graph as itself (Source.writers): the scenegraph scene
# where a scene has no mesh (Source None): say which views do have one
_WHAT_HAS_ONE = "export takes the mesh of a 3D view: any scene but curve, terrain with view=surface"


class ExportError(TesseraError):
    """Nothing to export, or an output the exporter does not write."""


def check_mesh_path(path: str | Path) -> Path:
    """`path` if its extension names a format tessera writes (.obj; .gltf and .glb for scenes
    that have a scene graph), else ExportError."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in MESH_FORMATS + SCENE_FORMATS:
        what = f"extension {path.suffix!r}" if ext else "no extension"
        raise ExportError(f"{path}: {what} is not a format tessera writes; valid: "
                          f"{', '.join(MESH_FORMATS)} (any mesh), {', '.join(SCENE_FORMATS)} (the scenegraph scene)")
    return path


def write_scene(source: Source, path: str | Path, scene: str) -> tuple[Path, str]:
    """The scene itself as `path` (.gltf / .glb: the scene graph), through the Source's writer;
    (the path, what it wrote)."""
    from viewer.images import check_output

    path = check_output(check_mesh_path(path))
    writer = source.writers.get(path.suffix.lower())
    if writer is None:
        raise ExportError(f"{path}: scene {scene!r} has no scene graph to write as {path.suffix}; "
                          f"{', '.join(SCENE_FORMATS)} are for the scenegraph scene (an .obj takes any mesh)")
    return path, writer(path)


def scene_source(settings: Settings, geometry=None) -> Source:
    """The Source of the scene's geometry (built from `settings` unless the caller has it, as the
    window does); ExportError when the scene draws no mesh."""
    from viewer.scenes import get_scene

    if geometry is None:
        geometry = get_scene(settings.scene)().build(settings.params)
    if geometry.source is None:
        what = "draws a 2D view (curves, no mesh)" if geometry.view_2d else "has no mesh behind its picture"
        raise ExportError(f"nothing to export: scene {settings.scene!r} with these settings {what}; "
                          f"{_WHAT_HAS_ONE}")
    return geometry.source


def default_export_name(settings: Settings, source: Source | None = None) -> str:
    """The file name an export suggests: the mesh's name (a file stem), e.g. "bunny-loop-2.obj"."""
    source = source if source is not None else scene_source(settings)
    return f"{source.name or settings.scene}.obj"


def mesh_summary(mesh) -> str:
    """"V vertices, F triangles" (quads, or polygons for mixed faces): what an export wrote."""
    sizes = getattr(mesh, "face_sizes", None)
    if sizes is None or mesh.is_triangles:
        kind = "triangles"
    else:
        kind = "quads" if mesh.is_quads else "polygons"
    return f"{mesh.n_vertices} vertices, {mesh.n_faces} {kind}"


def write_mesh(mesh, path: str | Path) -> Path:
    """A TriMesh or PolyMesh as OBJ at `path`, atomically (a temporary file renamed into place)."""
    from geometry.obj import format_obj
    from viewer.images import AtomicOutputs, check_output

    path = check_output(check_mesh_path(path))
    data = format_obj(mesh)
    with AtomicOutputs() as out:
        out.add(path, data)
    return path


def export_mesh(settings: Settings, path: str | Path, source: Source | None = None) -> Path:
    """Write the mesh behind the scene of `settings` to `path` (.obj); returns the path. The path
    is checked before the (possibly slow) build; errors are TesseraErrors of one line."""
    from viewer.images import check_output

    check_output(check_mesh_path(path))
    source = source if source is not None else scene_source(settings)
    return write_mesh(source.get_mesh(), path)


# --- turntables -------------------------------------------------------------------------------

TURNTABLE_FRAMES = (1, 720)  # the valid range of --frames (720: half a degree apart)
DEFAULT_TURNTABLE_FRAMES = 36  # 10 degrees apart
MAX_TURNTABLE_BYTES = 2 << 30  # every frame is held until the animation is encoded


def turntable_settings_path(out: str | os.PathLike) -> Path:
    """Where the settings JSON of a turntable goes: beside an animation (spin.png -> spin.json) as
    for an image, inside the folder of a PNG sequence (DIR/settings.json)."""
    from viewer.animation import is_sequence_path
    from viewer.images import settings_path

    return Path(out) / "settings.json" if is_sequence_path(out) else settings_path(out)


def check_turntable(settings: Settings, frames: int, out: str | os.PathLike, with_settings: bool = True) -> None:
    """Refuse before rendering what would fail after it: a frame count out of range, an output that
    is no animation (or a folder path for a sequence), an unwritable target, frames that would not
    fit the memory budget."""
    from viewer.animation import animation_format, is_sequence_path, sequence_names
    from viewer.images import check_output

    lo, hi = TURNTABLE_FRAMES
    if isinstance(frames, bool) or not isinstance(frames, int) or not lo <= frames <= hi:
        raise ExportError(f"turntable frames must be a whole number from {lo} to {hi}, got {frames!r}")
    if is_sequence_path(out):
        check_output(Path(out) / sequence_names(frames)[0])
    else:
        animation_format(out)
        check_output(out)
    if with_settings:
        check_output(turntable_settings_path(out))
    r = settings.render
    size = frames * r.width * r.height * 3
    if size > MAX_TURNTABLE_BYTES:
        raise ExportError(f"a turntable of {frames} frames at {r.width}x{r.height} holds {size / (1 << 30):.1f} GiB "
                          f"of frames; the budget is {MAX_TURNTABLE_BYTES >> 30} GiB: fewer frames or a smaller size")


def turntable_azimuth(start: float, k: int, frames: int) -> float:
    """Frame k's camera.azimuth: `start` plus k/frames of a turn, kept in the parameter's [-180, 180]."""
    if k == 0:
        return start  # frame 0 is the settings' own picture, bit for bit
    return (start + 360.0 * k / frames + 180.0) % 360.0 - 180.0


def turntable_frames(renderer, settings: Settings, frames: int) -> list:
    """`frames` images of the scene, built once, the camera circling it: camera.azimuth steps a
    turn / frames from the settings' azimuth, at their elevation and distance around the centre
    of the framed bounds (as the orbit camera always does). `renderer` is an OffscreenRenderer;
    `settings` fitted to it. A 2D view is refused: circling a plane seen from above shows nothing."""
    from viewer.context import activate

    mesh = renderer.build(settings)
    try:
        if mesh.view_2d:
            raise ExportError(f"turntable: scene {settings.scene!r} with these settings draws a 2D view, which the "
                              "camera cannot circle; `tessera render` draws it")
        start = settings.camera.azimuth
        return [renderer.draw(mesh, settings if k == 0 else
                              settings.with_values("camera", azimuth=turntable_azimuth(start, k, frames)))
                for k in range(frames)]
    finally:
        activate(renderer.ctx)
        mesh.release()


def write_turntable(images: list, out: str | os.PathLike, settings: Settings | None = None) -> list[Path]:
    """The frames as an animation or PNG sequence (viewer.animation.write_animation) and, given
    `settings`, its JSON: the JSON is staged first and placed after the animation, so a failure
    while writing the frames leaves neither."""
    from viewer.animation import write_animation
    from viewer.images import AtomicOutputs

    with AtomicOutputs() as staged:
        if settings is not None:
            json_path = turntable_settings_path(out)
            staged.add(json_path, settings.to_json(json_path).encode("utf-8"))
        return write_animation(images, out)
