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
GOLDEN = Path(__file__).parent / "golden"
FAILURES = Path(__file__).parent / "_failures"


# imgui text is rasterised on the CPU (stb_truetype) and only blended by GL, so panel images are
# compared much more strictly: one changed digit must show.
UI_MAX_DIFF_FRACTION = 0.0001


@dataclass
class Comparison:
    fraction: float  # of pixels that differ
    max_delta: int
    max_fraction: float = MAX_DIFF_FRACTION

    @property
    def matches(self) -> bool:
        return self.fraction <= self.max_fraction


def compare(actual: np.ndarray, expected: np.ndarray, max_fraction: float = MAX_DIFF_FRACTION) -> Comparison:
    if actual.shape != expected.shape:
        return Comparison(1.0, 255, max_fraction)
    delta = np.abs(actual.astype(np.int16) - expected.astype(np.int16)).max(axis=-1)
    return Comparison(float((delta > CHANNEL_THRESHOLD).mean()), int(delta.max()), max_fraction)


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


def check_golden(name: str, image: np.ndarray, update: bool, max_fraction: float = MAX_DIFF_FRACTION) -> None:
    """Compare with tests/golden/<name>.png (or rewrite it with --update-golden); fail with paths."""
    import pytest

    path = GOLDEN / f"{name}.png"
    if update:
        GOLDEN.mkdir(exist_ok=True)
        Image.fromarray(image).save(path)
        return
    if not path.exists():
        paths = write_failure(name, image, None)
        pytest.fail(f"no golden {path}; rendered {paths[0]}; run pytest --update-golden and review the picture")
    expected = load(path)
    result = compare(image, expected, max_fraction)
    if not result.matches:
        paths = write_failure(name, image, expected)
        pytest.fail(f"{name}: {result.fraction:.3%} of pixels differ (max delta {result.max_delta}, "
                    f"allowed {max_fraction:.3%}); see {', '.join(map(str, paths))}")
