"""Golden-image comparison that tolerates small driver / Mesa differences.

A pixel differs when any channel is off by more than CHANNEL_THRESHOLD (of 255); an image matches
when at most MAX_DIFF_FRACTION of its pixels differ. The numbers sit where three.js' screenshot
tests and pixelmatch users put theirs: a small per-pixel threshold and well under 1 % of pixels.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

CHANNEL_THRESHOLD = 16
MAX_DIFF_FRACTION = 0.005
FAILURES = Path(__file__).parent / "_failures"


@dataclass
class Comparison:
    fraction: float  # of pixels that differ
    max_delta: int

    @property
    def matches(self) -> bool:
        return self.fraction <= MAX_DIFF_FRACTION


def compare(actual: np.ndarray, expected: np.ndarray) -> Comparison:
    if actual.shape != expected.shape:
        return Comparison(1.0, 255)
    delta = np.abs(actual.astype(np.int16) - expected.astype(np.int16)).max(axis=-1)
    return Comparison(float((delta > CHANNEL_THRESHOLD).mean()), int(delta.max()))


def diff_image(actual: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Differing pixels in red over a faded copy of the expected image."""
    out = (expected.astype(np.float32) * 0.3 + 178).astype(np.uint8)
    if actual.shape == expected.shape:
        bad = np.abs(actual.astype(np.int16) - expected.astype(np.int16)).max(axis=-1) > CHANNEL_THRESHOLD
        out[bad] = (230, 20, 20)
    return out


def write_failure(name: str, actual: np.ndarray, expected: np.ndarray | None) -> list[Path]:
    FAILURES.mkdir(exist_ok=True)
    paths = [FAILURES / f"{name}-actual.png"]
    Image.fromarray(actual).save(paths[0])
    if expected is not None:
        paths += [FAILURES / f"{name}-expected.png", FAILURES / f"{name}-diff.png"]
        Image.fromarray(expected).save(paths[1])
        Image.fromarray(diff_image(actual, expected)).save(paths[2])
    return paths


def load(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))
