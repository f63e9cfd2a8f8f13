"""Writing images: GL-free, so the session (and its tests) can save screenshots without a context."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from viewer.errors import TesseraError


def save_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an (H, W, 3) uint8 image, making its folder; an unwritable path is a TesseraError."""
    path = Path(path)
    try:
        if path.parent and not path.parent.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(image).save(path, format="PNG")
    except (OSError, ValueError) as exc:
        raise TesseraError(f"cannot write {path}: {getattr(exc, 'strerror', None) or exc}") from None
    return path
