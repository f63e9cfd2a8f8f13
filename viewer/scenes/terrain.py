"""The `terrain` scene: fractal heightfields (diamond-square, square-square, fBm, ridged) as an
indexed grid, colored by height and slope, with an optional water plane."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry import terrain
from geometry.terrain import params as T
from viewer.params import Color, param
from viewer.scenes.base import Draw, Scene, SceneGeometry

EXTENT = 2.0  # the tile spans [-1, 1]^2


@dataclass(frozen=True)
class TerrainParams:
    algorithm: str = param("fbm", choices=terrain.ALGORITHMS, help="How the heights are made")
    size: int = param(7, min=T.SIZE_EXP.lo, max=T.SIZE_EXP.hi, step=1, help="n: a (2^n + 1)^2 grid")
    roughness: float = param(0.7, min=0.0, max=1.5, step=0.01,
                             help="H: each octave / level is 2^-H as tall (lower H: rougher)")
    octaves: int = param(6, min=1, max=12, step=1, help="fBm / ridged: noise octaves summed")
    lacunarity: float = param(2.0, min=T.LACUNARITY.lo, max=T.LACUNARITY.hi, step=0.05,
                              help="fBm / ridged: frequency ratio between octaves")
    frequency: float = param(2.0, min=0.25, max=16.0, step=0.25, help="fBm / ridged: lattice cells of the first octave")
    ridge_offset: float = param(1.0, min=T.RIDGE_OFFSET.lo, max=T.RIDGE_OFFSET.hi, step=0.01,
                                help="Ridged: offset before folding (Musgrave)")
    seed: int = param(1, min=0, max=2**31 - 1, step=1, help="Random seed: same seed, same terrain")
    height: float = param(0.3, min=0.0, max=2.0, step=0.01, help="Height of the highest point (the tile is 2 wide)")
    water: bool = param(True, help="Show a flat water plane")
    water_level: float = param(-0.15, min=-1.0, max=1.0, step=0.01, help="Water level, as a fraction of the height")
    layout: str = param("list", choices=("list", "strips"), help="One triangle list, or one strip per grid row")
    normals: str = param("vertex", choices=("vertex", "facet"),
                         help="Central-difference vertex normals, or facet normals (shader derivatives)")
    water_color: Color = param((0.20, 0.42, 0.66), help="Water")
    sand_color: Color = param((0.82, 0.76, 0.55), help="Sand, just above the water")
    grass_color: Color = param((0.33, 0.55, 0.24), help="Grass")
    rock_color: Color = param((0.50, 0.46, 0.42), help="Rock: steep slopes and high ground")
    snow_color: Color = param((0.95, 0.96, 0.98), help="Snow: the highest, not too steep")


def terrain_colors(h: np.ndarray, slope_z: np.ndarray, p: TerrainParams) -> np.ndarray:
    """Colors by normalised height h in [-1, 1] and the normal's z (1 = flat), blended smoothly."""
    def band(x, lo, hi):
        return np.clip((x - lo) / (hi - lo), 0.0, 1.0)[:, None]

    water, sand, grass, rock, snow = (np.asarray(c) for c in (p.water_color, p.sand_color, p.grass_color,
                                                               p.rock_color, p.snow_color))
    w = p.water_level
    color = sand + (grass - sand) * band(h, w + 0.03, w + 0.10)
    color = color + (rock - color) * band(h, 0.45, 0.65)
    color = color + (snow - color) * (band(h, 0.70, 0.82) * band(slope_z, 0.45, 0.65))
    color = color + (rock - color) * (1.0 - band(slope_z, 0.40, 0.60))  # steep: bare rock
    below = (h < w)[:, None]
    return np.where(below, color * 0.55 + water * 0.45, color)  # tinted under the water


class TerrainScene(Scene):
    name = "terrain"
    title = "Fractal terrain: midpoint displacement, fBm, ridged"
    Params = TerrainParams
    VIEW = {"elevation": 35.0, "distance": 0.8}
    presets = {
        "fbm": {"camera": VIEW},
        "ridged": {"terrain": {"algorithm": "ridged", "height": 0.45}, "camera": VIEW},
        "diamond-square": {"terrain": {"algorithm": "diamond-square"}, "camera": VIEW},
        "square-square": {"terrain": {"algorithm": "square-square"}, "camera": VIEW},
        "facet": {"terrain": {"size": 5, "normals": "facet"}, "camera": VIEW},
    }

    def build(self, p: TerrainParams) -> SceneGeometry:
        kwargs = {"H": p.roughness, "seed": p.seed}
        if p.algorithm in ("fbm", "ridged"):
            kwargs.update(octaves=p.octaves, lacunarity=p.lacunarity, frequency=p.frequency)
        if p.algorithm == "ridged":
            kwargs["offset"] = p.ridge_offset
        h = terrain.generate(p.algorithm, p.size, **kwargs)
        h = h / max(float(np.abs(h).max()), 1e-12)  # the highest point at `height`, whatever the algorithm
        n = h.shape[0]
        spacing = EXTENT / (n - 1)
        z = p.height * h
        positions = terrain.grid_positions(z, spacing, (-EXTENT / 2, -EXTENT / 2))
        normals = terrain.central_difference_normals(z, spacing)
        colors = terrain_colors(h.ravel(), normals[:, 2], p)
        info = {"grid": f"{n} x {n}", "list indices": 6 * (n - 1) ** 2}
        if p.layout == "strips":
            draws = [Draw("triangle_strip", s) for s in terrain.grid_strips(n, n)]
            info["strip indices"] = sum(len(d.indices) for d in draws)
        else:
            draws = [Draw("triangles", terrain.grid_faces(n, n))]
        if p.water:
            positions, normals, colors, draws = _with_water(positions, normals, colors, draws, p)
        return SceneGeometry(positions, normals, draws, flat=p.normals == "facet", info=info, colors=colors)


def _with_water(positions, normals, colors, draws, p: TerrainParams):
    """A flat quad at the water level, appended as two triangles."""
    w = p.water_level * p.height
    half = EXTENT / 2
    quad = np.array([[-half, -half, w], [half, -half, w], [half, half, w], [-half, half, w]])
    base = len(positions)
    positions = np.vstack([positions, quad])
    normals = np.vstack([normals, np.tile([0.0, 0.0, 1.0], (4, 1))])
    colors = np.vstack([colors, np.tile(p.water_color, (4, 1))])
    draws = draws + [Draw("triangles", base + np.array([0, 1, 2, 0, 2, 3]))]
    return positions, normals, colors, draws
