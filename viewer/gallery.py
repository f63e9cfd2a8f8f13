"""`tessera gallery`: every scene's presets as PNG + settings JSON, and one contact sheet."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np
from PIL import Image, ImageDraw

from viewer.errors import TesseraError
from viewer.images import IMAGE_FORMATS, AtomicOutputs, check_output
from viewer.offscreen import OffscreenRenderer
from viewer.scenes import SCENES
from viewer.settings import Settings


def all_presets() -> list[tuple[str, str]]:
    return [(scene, preset) for scene, cls in SCENES.items() for preset in cls.presets]


def contact_sheet(images: list[tuple[str, np.ndarray]], columns: int = 4, label_height: int = 22) -> Image.Image:
    h, w = images[0][1].shape[:2]
    rows = -(-len(images) // columns)
    sheet = Image.new("RGB", (columns * w, rows * (h + label_height)), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for i, (label, image) in enumerate(images):
        x, y = (i % columns) * w, (i // columns) * (h + label_height)
        sheet.paste(Image.fromarray(image), (x, y))
        draw.text((x + 6, y + h + 5), label, fill=(30, 30, 30))
    return sheet


def _progress(line: str) -> None:
    """A progress line; a reader that went away (`tessera gallery | head -1`) costs the lines, not the files."""
    try:
        print(line)
    except BrokenPipeError:
        pass


def check_gallery_folder(out: Path) -> Path:
    """`gallery --out` names a folder (made if missing): refuse a file there, or a name that looks like one."""
    out = Path(out)
    if out.suffix.lower() in (*IMAGE_FORMATS, ".json"):
        raise TesseraError(f"gallery --out {out}: expected a folder (the gallery writes SCENE-PRESET.png, its "
                           f".json and gallery.png into it), not a file name; e.g. --out {out.with_suffix('')}/")
    check_output(out / "gallery.png")
    return out


def render_gallery(out: Path, adjust: Callable[[Settings], Settings] = lambda s: s, backend: str | None = None) -> list[Path]:
    """Every preset's image and settings, and the contact sheet: all written, or (on an error) none."""
    out = check_gallery_folder(out)
    renderer = OffscreenRenderer(backend)
    shots = []
    try:
        with AtomicOutputs() as files:
            for scene, preset in all_presets():
                settings = renderer.fit_and_note(adjust(Settings.preset(scene, preset)))
                image, _ = renderer.render(settings)
                path = files.add_image(image, out / f"{scene}-{preset}.png", settings)
                shots.append((f"{scene}: {preset}", image))
                _progress(f"  {path}")
            sheet = files.add_image(contact_sheet(shots), out / "gallery.png")
            written = [p for p in files.commit() if p.suffix != ".json"]
    finally:
        renderer.release()
    print(f"{len(shots)} images and the contact sheet {sheet} ({renderer.backend})")
    return written
