"""`tessera gallery`: every scene's presets as PNG + settings JSON, and one contact sheet."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np
from PIL import Image, ImageDraw

from viewer.images import save_png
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


def render_gallery(out: Path, adjust: Callable[[Settings], Settings] = lambda s: s, backend: str | None = None) -> list[Path]:
    renderer = OffscreenRenderer(backend)
    written, shots = [], []
    try:
        for scene, preset in all_presets():
            settings = renderer.fit_and_note(adjust(Settings.preset(scene, preset)))
            image, _ = renderer.render(settings)
            path = save_png(image, out / f"{scene}-{preset}.png")
            settings.save(path.with_suffix(".json"))
            written.append(path)
            shots.append((f"{scene}: {preset}", image))
            print(f"  {path}")
    finally:
        renderer.release()
    sheet = out / "gallery.png"
    contact_sheet(shots).save(sheet)
    written.append(sheet)
    print(f"{len(shots)} images and the contact sheet {sheet} ({renderer.backend})")
    return written
