"""Levels of detail for the window's moving frames (GL-free): for each scene, the coarser
versions of its parameters, as settings replacements, and the ladder the window steps down
while the view moves and its frames are over budget (frame_budget.py chooses the rung).

A rung is a scene's own parameters made cheaper - the previous subdivision levels, the
progressive mesh at half its faces (Hoppe 1996), a terrain grid at a half, a quarter of its
resolution, a lower tessellation level - and, below the last of those, the same geometry drawn
at a fraction of the view's pixels and scaled up (a software rasterizer pays per pixel: the
raymarched implicit surface, a close-up fill). The scenes' own modules are not touched: each
replacement is a dataclasses.replace of their declared parameters, validated as any setting.

Screenshots and `tessera render` never use a ladder: they always draw the full parameters.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

PIXEL_SCALES = (0.5, 1 / 3)  # the last rungs: the coarsest geometry at 1/2, then 1/3 of the pixels per side
MAX_COARSER = 3  # coarser parameter sets per scene at most (each costs a background build)


@dataclass(frozen=True)
class Level:
    """One rung: the parameters to draw (level 0: the full ones), the fraction of the view's
    resolution per side to draw them at, and what the stats say about it."""

    params: object
    scale: float = 1.0
    label: str = "full detail"


def _subdivision(p) -> list[tuple[object, str]]:
    # each level has about 4x the faces of the one before: level - 1 costs about a quarter
    return [(dataclasses.replace(p, level=k), f"subdivision level {k} of {p.level}")
            for k in range(p.level - 1, max(p.level - 1 - MAX_COARSER, -1), -1)]


def _tessellated(p) -> list[tuple[object, str]]:
    # a patch is 2 L^2 triangles: half the level, a quarter of them
    out, level = [], p.tess_level
    while level >= 8 and len(out) < MAX_COARSER:
        level //= 2
        out.append((dataclasses.replace(p, tess_level=level), f"tessellation level {level} of {p.tess_level}"))
    return out


def _terrain(p) -> list[tuple[object, str]]:
    if p.view != "surface":
        return []
    if getattr(p, "evaluation", "cpu") == "gpu":
        # tessellated on the GPU from each patch's size on screen: longer triangle edges on
        # screen (2x, 4x) give a quarter, a sixteenth of the triangles, from the same heights
        px = p.lod_pixels or 2.0
        return [(dataclasses.replace(p, lod_pixels=min(px * k, 32.0)), f"triangles ~{min(px * k, 32.0):g} pixels")
                for k in (2, 4) if px * k <= 32.0]
    from viewer.scenes.terrain import TerrainPreview

    # every 2nd, 4th, 8th sample of the full grid, coloured by the full grid's heights and
    # slopes (the scene's slider preview does the same at 129^2): the colours do not jump on release
    full = getattr(p, "full_size", p.size)
    fields = {f.name: getattr(p, f.name) for f in dataclasses.fields(type(p)) if f.name != "full_size"}
    sizes = range(p.size - 1, max(p.size - 1 - MAX_COARSER, 4), -1)
    return [(TerrainPreview(**{**fields, "size": s}, full_size=full),
             f"terrain grid {2 ** s + 1}² of {2 ** full + 1}²") for s in sizes]


def _simplify(p) -> list[tuple[object, str]]:
    if p.method == "clustering":
        return []
    # halving the level's faces moves along the stored collapses (no simplification again);
    # the error measurement (sampling both surfaces) is skipped as the scene's slider preview does
    out = []
    keep, lod = p.keep, p.lod
    for _ in range(2):
        keep, lod = keep / 2, lod // 2
        if keep < 0.001 or (p.lod > 0 and lod < 4):
            break
        q = dataclasses.replace(p, keep=round(max(keep, 0.001), 6), lod=lod, error=False)
        out.append((q, f"{'half' if len(out) == 0 else 'a quarter'} of the level's faces"))
    return out


def _sphere(p) -> list[tuple[object, str]]:
    out, lat, lon = [], p.latitudes, p.longitudes
    while lat >= 32 and lon >= 16 and len(out) < MAX_COARSER:
        lat, lon = lat // 2, lon // 2
        out.append((dataclasses.replace(p, latitudes=lat, longitudes=lon), f"{lat} x {lon} sphere"))
    return out


def _implicit(p) -> list[tuple[object, str]]:
    if p.view != "mesh" or p.resolution < 32:
        return []  # the raymarch's cost is per pixel: its rungs are the pixel scales
    r = p.resolution // 2
    return [(dataclasses.replace(p, resolution=r), f"marching grid {r}³ of {p.resolution}³")]


def _scenegraph(p) -> list[tuple[object, str]]:
    # 10,000 instanced trees are vertex work, which fewer pixels do not reduce: simpler shared
    # meshes for the same nodes (40 -> 16 -> 8 triangles a tree) do, about in proportion
    if p.example != "forest" or p.file or p.tree_detail != "full":
        return []
    # then fewer of them (instanced: llvmpipe's cost is per instance, 1 µs or so), a seeded spread
    # share of the trees: half, then a quarter, so that a loaded machine still has a rung that fits
    return [(dataclasses.replace(p, tree_detail="coarse"), "coarse trees: 16 triangles of 40"),
            (dataclasses.replace(p, tree_detail="coarsest"), "coarsest trees: 8 triangles of 40")] + (
        [(dataclasses.replace(p, tree_detail="coarsest", tree_fraction=f), f"coarsest trees, {share} of them drawn")
         for f, share in ((0.5, "half"), (0.25, "a quarter"))]
        if p.instancing and p.tree_fraction == 1.0 else [])


COARSER: dict[str, Callable[[object], list[tuple[object, str]]]] = {
    "scenegraph": _scenegraph,
    "subdivision": _subdivision,
    "teapot": _tessellated,
    "patch": _tessellated,
    "terrain": _terrain,
    "simplify": _simplify,
    "sphere": _sphere,
    "implicit": _implicit,
}


def coarser(scene: str, params) -> list[tuple[object, str]]:
    """The coarser versions of `params` of `scene`, finest first, each with its stats label;
    none for a scene whose geometry has no cheaper form (its rungs are the pixel scales)."""
    make = COARSER.get(scene)
    return make(params) if make is not None else []


def ladder(scene: str, params, view_2d: bool = False) -> list[Level]:
    """The rungs for the moving view, finest (the full parameters) first. A 2D view (a curve
    editor, a profile) has none: it is cheap, and its lines scaled up would blur."""
    levels = [Level(params)]
    if view_2d:
        return levels
    levels += [Level(q, 1.0, label) for q, label in coarser(scene, params)]
    base = levels[-1]
    for s in PIXEL_SCALES:
        where = "" if base is levels[0] else base.label + ", "
        levels.append(Level(base.params, s, f"{where}1/{round(1 / s)} of the view's resolution"))
    return levels
