"""`tessera gallery`: every scene's presets as PNG + settings JSON, and one contact sheet."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from viewer.errors import TesseraError
from viewer.legend import FONT
from viewer.images import IMAGE_FORMATS, AtomicOutputs, check_output
from viewer.offscreen import OffscreenRenderer
from viewer.scenes import SCENES
from viewer.settings import Settings
from viewer.tour import Tour


def all_presets(tour_order: bool = False) -> list[tuple[str, str]]:
    """Every scene's presets, in the scenes' order; each scene's in its tour's teaching order
    (viewer/lessons/) with `tour_order`, any preset the tour leaves out after those."""
    out = []
    for scene, cls in SCENES.items():
        presets = list(cls.presets)
        if tour_order:
            toured = [s.preset for s in Tour.steps(scene) if s.preset in cls.presets]
            presets = toured + [p for p in presets if p not in toured]
        out += [(scene, p) for p in presets]
    return out


def preset_caption(scene: str, preset: str) -> str:
    """The tour's one-line caption of a preset (what it teaches), else what it sets."""
    return next((s.caption for s in Tour.steps(scene) if s.preset == preset), None) or preset_summary(scene, preset)


def preset_summary(scene: str, preset: str) -> str:
    """What a preset changes, as `key=value` words for its label ("defaults" for none); lists
    are counted rather than spelled out, the camera is left out (the picture shows it)."""
    overrides = SCENES[scene].presets[preset]
    words = []
    for section, values in overrides.items():
        if section == "camera":
            continue
        for key, value in values.items():
            if isinstance(value, (list, tuple)):
                value = f"{len(value)} points" if key == "points" else f"[{len(value)}]"
            elif isinstance(value, bool):
                value = "true" if value else "false"
            words.append(f"{key}={value}")
    return ", ".join(words) or "defaults"


def contact_sheet(images: list[tuple[str, str, np.ndarray]], columns: int = 4, detail_lines: int = 1) -> Image.Image:
    """Tiles in rows of `columns`, each over a label: the scene and preset, then what it sets or
    its caption, wrapped to `detail_lines` lines at the tile's width (the last cut with an ellipsis)."""
    h, w = images[0][2].shape[:2]
    label_height = 29 + 15 * detail_lines
    rows = -(-len(images) // columns)
    sheet = Image.new("RGB", (columns * w, rows * (h + label_height)), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    title, detail = _font(16), _font(12)
    for i, (label, summary, image) in enumerate(images):
        x, y = (i % columns) * w, (i // columns) * (h + label_height)
        sheet.paste(Image.fromarray(image), (x, y))
        draw.text((x + 8, y + h + 4), _fit(label, title, w - 12), font=title, fill=(25, 25, 30))
        for row, line in enumerate(_wrap(summary, detail, w - 12, detail_lines)):
            draw.text((x + 8, y + h + 25 + 15 * row), line, font=detail, fill=(90, 92, 100))
    return sheet


def _wrap(text: str, font, width: float, lines: int) -> list[str]:
    """`text` in at most `lines` lines of `width`, broken at spaces; what is left over is cut."""
    out: list[str] = []
    words = text.split()
    while words and len(out) < lines - 1:
        line = words.pop(0)
        while words and font.getlength(f"{line} {words[0]}") <= width:
            line += " " + words.pop(0)
        out.append(line)
    if words:
        out.append(_fit(" ".join(words), font, width))
    return [_fit(line, font, width) for line in out]


def _fit(text: str, font, width: float) -> str:
    """`text`, cut short with an ellipsis where it would run into the next tile."""
    if font.getlength(text) <= width:
        return text
    while text and font.getlength(text + "…") > width:
        text = text[:-1]
    return text + "…"


def _font(size: int):
    try:
        return ImageFont.truetype(FONT, size)
    except OSError:  # an imgui-bundle without its fonts
        return ImageFont.load_default()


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


def render_gallery(out: Path, adjust: Callable[[Settings], Settings] = lambda s: s, backend: str | None = None,
                   captions: bool = False) -> list[Path]:
    """Every preset's image and settings, and the contact sheet: all written, or (on an error) none.
    With `captions` the sheet follows each scene's tour and writes its captions under the tiles."""
    out = check_gallery_folder(out)
    renderer = OffscreenRenderer(backend)
    shots = []
    try:
        with AtomicOutputs() as files:
            for scene, preset in all_presets(tour_order=captions):
                settings = renderer.fit_and_note(adjust(Settings.preset(scene, preset)))
                image, _ = renderer.render(settings)
                path = files.add_image(image, out / f"{scene}-{preset}.png", settings)
                detail = preset_caption(scene, preset) if captions else preset_summary(scene, preset)
                shots.append((f"{scene}: {preset}", detail, image))
                _progress(f"  {path}")
            sheet = files.add_image(contact_sheet(shots, detail_lines=2 if captions else 1), out / "gallery.png")
            written = [p for p in files.commit() if p.suffix != ".json"]
    finally:
        renderer.release()
    print(f"{len(shots)} images and the contact sheet {sheet} ({renderer.backend})")
    return written
