"""What a scene is: a parameter dataclass, presets for the gallery, and build(params) -> geometry."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

MODES = ("triangles", "triangle_strip", "triangle_fan")


@dataclass
class Draw:
    """One draw call: an index range drawn with one primitive mode."""

    mode: str
    indices: np.ndarray

    def __post_init__(self):
        if self.mode not in MODES:
            raise ValueError(f"draw mode {self.mode!r}; valid: {', '.join(MODES)}")
        self.indices = np.asarray(self.indices, dtype=np.int64).ravel()

    @property
    def n_triangles(self) -> int:
        n = len(self.indices)
        return n // 3 if self.mode == "triangles" else max(n - 2, 0)


@dataclass
class SceneGeometry:
    """Arrays ready for upload (float64 here, float32 at upload) plus stats lines for the panel/CLI."""

    positions: np.ndarray
    normals: np.ndarray
    draws: list[Draw]
    flat: bool = False  # facet normals from screen-space derivatives (strips share vertices)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def n_triangles(self) -> int:
        return sum(d.n_triangles for d in self.draws)

    @property
    def n_indices(self) -> int:
        return sum(len(d.indices) for d in self.draws)

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        lo, hi = self.positions.min(axis=0), self.positions.max(axis=0)
        center = (lo + hi) / 2
        radius = float(np.sqrt(((self.positions - center) ** 2).sum(axis=1).max()))
        return center, max(radius, 1e-6)


class Scene:
    """Subclasses set name, title, Params (a frozen dataclass of `param` fields) and presets."""

    name: ClassVar[str]
    title: ClassVar[str]
    Params: ClassVar[type]
    presets: ClassVar[dict[str, dict[str, dict[str, Any]]]] = {"default": {}}
    """Gallery presets: name -> {section: {key: value}}."""

    def build(self, params) -> SceneGeometry:
        raise NotImplementedError
