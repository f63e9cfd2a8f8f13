"""The `terrain` scene: fractal heightfields (diamond-square, square-square, fBm, ridged) as an
indexed grid, colored by height and slope, with an optional water plane; fBm and ridged also
tessellated and evaluated on the GPU (terrain.evaluation=gpu, viewer/terrain_gpu.py)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from geometry import terrain
from geometry.terrain import params as T
from viewer.params import Color, param
from geometry.mesh import TriMesh
from geometry.quantities import Quantity, slope_degrees
from viewer.scenes.base import Draw, GpuTerrain, Lines, Scene, SceneGeometry, Source

EXTENT = 2.0  # the tile spans [-1, 1]^2
GPU_ALGORITHMS = ("fbm", "ridged")  # point-wise: a shader evaluates them per vertex
PREVIEW_SIZE = 7  # while a slider moves, grids above 129^2 are previewed at 129^2 (see Session)


@dataclass(frozen=True)
class TerrainParams:
    algorithm: str = param("fbm", choices=terrain.ALGORITHMS, help="How the heights are made")
    view: str = param("surface", choices=("surface", "profile"),
                      help="The heightfield, or the 1D midpoint-displacement profile with its first levels")
    size: int = param(7, min=T.SIZE_EXP.lo, max=T.SIZE_EXP.hi, step=1, help="n: a (2^n + 1)^2 grid")
    roughness: float = param(0.7, min=0.0, max=1.5, step=0.01,
                             help="H: each midpoint level is 2^-H as tall, each fBm / ridged octave lacunarity^-H (lower H: rougher)")
    octaves: int = param(6, min=1, max=12, step=1, help="fBm / ridged: noise octaves summed",
                         visible_when={"algorithm": ("fbm", "ridged")})
    lacunarity: float = param(2.0, min=T.LACUNARITY.lo, max=T.LACUNARITY.hi, step=0.05,
                              help="fBm / ridged: frequency ratio between octaves",
                              visible_when={"algorithm": ("fbm", "ridged")})
    frequency: float = param(2.0, min=0.25, max=16.0, step=0.25, help="fBm / ridged: lattice cells of the first octave",
                             visible_when={"algorithm": ("fbm", "ridged")})
    ridge_offset: float = param(1.0, min=T.RIDGE_OFFSET.lo, max=T.RIDGE_OFFSET.hi, step=0.01,
                                help="Ridged: offset before folding (Musgrave)",
                                label="ridge offset", visible_when={"algorithm": "ridged"})
    seed: int = param(1, min=0, max=2**31 - 1, step=1, help="Random seed: same seed, same terrain")
    height: float = param(0.3, min=0.0, max=2.0, step=0.01, help="Height of the highest point (the tile is 2 wide)")
    water: bool = param(True, help="Show a flat water plane")
    water_level: float = param(-0.15, min=-1.0, max=1.0, step=0.01, help="Water level, as a fraction of the height",
                                label="water level", visible_when={"water": True})
    evaluation: str = param("cpu", choices=("cpu", "gpu"),
                            help="Heights evaluated with numpy and uploaded (cpu), or in the tessellation shaders "
                                 "at a level of detail from each patch's size on screen (gpu; fBm and ridged)",
                            visible_when={"algorithm": GPU_ALGORITHMS, "view": "surface"})
    lod_pixels: float = param(4.0, min=0.0, max=32.0, step=0.5, label="triangle pixels",
                              help="GPU: triangle edges on screen about this long, in pixels (within a factor "
                                   "of 1.4; 0: every grid cell, whatever the distance)",
                              visible_when={"evaluation": "gpu", "algorithm": GPU_ALGORITHMS, "view": "surface"})
    tiles: int = param(1, min=1, max=2, step=1,
                       help="2: the neighbouring tile (x + 1) beside this one, generated on its own; their shared "
                            "edge and the stats show the external and internal consistency",
                       visible_when={"view": "surface"})
    layout: str = param("list", choices=("list", "strips"), help="One triangle list, or one strip per grid row")
    normals: str = param("vertex", choices=("vertex", "facet"),
                         help="Central-difference vertex normals, or facet normals (shader derivatives)")
    water_color: Color = param((0.20, 0.42, 0.66), help="Water")
    sand_color: Color = param((0.82, 0.76, 0.55), help="Sand, just above the water")
    grass_color: Color = param((0.33, 0.55, 0.24), help="Grass")
    rock_color: Color = param((0.50, 0.46, 0.42), help="Rock: steep slopes and high ground")
    snow_color: Color = param((0.95, 0.96, 0.98), help="Snow: the highest, not too steep")


def color_bands(p: TerrainParams) -> dict[str, tuple[np.float32, np.float32]]:
    """The colour blends' ramps as (lo, 1 / (hi - lo)) in float32: sand to grass and to rock, snow
    over height; snow and bare rock over the normal's z. Shared with the GPU path's uniforms."""
    def ramp(lo, hi):
        return np.float32(lo), np.float32(1.0 / (hi - lo))

    w = p.water_level
    return {"sand": ramp(w + 0.03, w + 0.10), "rock": ramp(0.45, 0.65), "snow": ramp(0.70, 0.82),
            "snow_slope": ramp(0.45, 0.65), "steep": ramp(0.40, 0.60)}


def terrain_colors(h: np.ndarray, slope_z: np.ndarray, p: TerrainParams) -> np.ndarray:
    """Colors by normalised height h in [-1, 1] and the normal's z (1 = flat), blended smoothly
    (shaders/terrain_gpu.glsl repeats it per vertex)."""
    bands = color_bands(p)

    def band(x, name):
        lo, inv = bands[name]
        return np.clip((x - lo) * inv, 0.0, 1.0)[:, None]

    water, sand, grass, rock, snow = (np.asarray(c, dtype=np.float32) for c in (p.water_color, p.sand_color, p.grass_color,
                                                               p.rock_color, p.snow_color))
    w = p.water_level
    color = sand + (grass - sand) * band(h, "sand")
    color = color + (rock - color) * band(h, "rock")
    color = color + (snow - color) * (band(h, "snow") * band(slope_z, "snow_slope"))
    color = color + (rock - color) * (1.0 - band(slope_z, "steep"))  # steep: bare rock
    below = (h < w)[:, None]
    return np.where(below, color * np.float32(0.55) + water * np.float32(0.45), color)  # tinted under water


def color_uniforms(p: TerrainParams) -> dict:
    """terrain_colors' constants as the GPU path's uniforms."""
    u = {f"u_band_{name}": (float(lo), float(inv)) for name, (lo, inv) in color_bands(p).items()}
    u["u_water_level"] = float(np.float32(p.water_level))
    for name in ("water", "sand", "grass", "rock", "snow"):
        u[f"u_{name}_color"] = tuple(float(c) for c in np.asarray(getattr(p, f"{name}_color"), dtype=np.float32))
    return u


class TerrainScene(Scene):
    name = "terrain"
    title = "Fractal terrain: midpoint displacement, fBm, ridged"
    Params = TerrainParams
    VIEW = {"elevation": 35.0}
    unframed_presets = ("gpu-grazing",)  # a view across the tile from close to its edge
    presets = {
        "fbm": {"camera": VIEW},
        "ridged": {"terrain": {"algorithm": "ridged", "height": 0.45}, "camera": VIEW},
        "diamond-square": {"terrain": {"algorithm": "diamond-square"}, "camera": VIEW},
        "square-square": {"terrain": {"algorithm": "square-square"}, "camera": VIEW},
        "facet": {"terrain": {"size": 5, "normals": "facet"}, "camera": VIEW},
        "no-water": {"terrain": {"water": False}, "camera": VIEW},
        "profile": {"terrain": {"view": "profile", "size": 7}},
        # the neighbouring tile beside this one: the shared edge matches (external consistency)
        "two-tiles": {"terrain": {"algorithm": "diamond-square", "tiles": 2, "size": 6}, "camera": VIEW},
        # tessellated on the GPU, seen across the tile: patches near and far at different levels
        "gpu-grazing": {"terrain": {"evaluation": "gpu", "size": 9, "lod_pixels": 4.0},
                        "camera": {"elevation": 6.0, "distance": 0.45}},
    }

    @staticmethod
    def preview(p: TerrainParams) -> TerrainParams:
        """A 129^2 stand-in while the parameters keep changing. On llvmpipe (2 cores) a 513^2
        rebuild is 41-54 ms and a frame of it ~63 ms; 257^2 still 10-12 ms + 22-28 ms; 129^2 keeps
        a slider drag above 30 fps (benchmarks/terrain.py, part 3). The preview is every k-th
        sample of the full grid's heights (for diamond-square, fBm and ridged the same as a 129^2
        grid of its own: the lattice hash keeps them), coloured by the full grid's height range
        and slopes, so a vertex has the colour it will have in the full grid. Its own range would
        be off by under 2%, but its own slopes (over 4-8x the spacing) are much flatter: greener,
        with more snow. A range from the parameters alone would recolour the full grid too. The
        full heights cost 10-25 ms of a 513^2 build's 50-85 ms here (2 cores), 25-55 of 1025^2's 230-440."""
        if p.size <= PREVIEW_SIZE or _on_gpu(p) or p.tiles == 2:  # the GPU's build is the heights' peak alone
            return p
        fields = {f.name: getattr(p, f.name) for f in dataclasses.fields(TerrainParams)}
        return TerrainPreview(**{**fields, "size": PREVIEW_SIZE}, full_size=p.size)

    def build(self, p: TerrainParams) -> SceneGeometry:
        if p.view == "profile":
            return _profile_geometry(p)
        if p.tiles == 2:
            return _tiles_geometry(p)
        if _on_gpu(p):
            return _gpu_geometry(p)
        h = _heights(p)
        peak = max(float(np.abs(h).max()), 1e-12)  # the highest point at `height`, whatever the algorithm
        step = 2 ** (p.full_size - p.size) if isinstance(p, TerrainPreview) else 1
        full_spacing = EXTENT / (h.shape[0] - 1)
        h = h / peak
        if step > 1:
            # colours from the full grid's heights and slopes at the samples the preview keeps:
            # its own (smoother, 4-8x coarser) slopes would show less rock, more grass and snow
            slope_z = terrain.vertex_normals_every(p.height * h, full_spacing, step)[..., 2].ravel()
            h = h[::step, ::step]
        n = h.shape[0]
        spacing = EXTENT / (n - 1)
        z = p.height * h
        # float32 from the start (positions, central-difference normals): the upload's precision,
        # and half the memory traffic of float64 at 513^2
        vertices = terrain.vertex_buffer(z, spacing, (-EXTENT / 2, -EXTENT / 2))
        positions, normals = vertices[:, :3], vertices[:, 3:]
        if step == 1:
            slope_z = normals[:, 2]
        colors = terrain_colors(h.ravel().astype(np.float32), slope_z, p)
        info = {"grid": f"{n} x {n}", "list indices": 6 * (n - 1) ** 2}
        if p.algorithm == "fbm":
            info["gain"] = f"lacunarity^-H = {p.lacunarity ** -p.roughness:.3f}"  # Musgrave: amplitude per octave
        if p.evaluation == "gpu":  # asked for, but not point-wise
            info["evaluation"] = (f"CPU: {p.algorithm} is recursive, not point-wise; the GPU evaluates "
                                  f"{' and '.join(GPU_ALGORITHMS)}")
        faces = terrain.grid_faces(n, n)
        if p.layout == "strips":
            draws = [Draw("triangle_strip", s) for s in terrain.grid_strips(n, n)]
            info["strip indices"] = sum(len(d.indices) for d in draws)
        else:
            draws = [Draw("triangles", faces)]
        source = Source(TriMesh(positions, faces), name=f"terrain-{p.algorithm}",  # the water is not the mesh's
                        quantities=lambda pos=positions, nrm=normals: [  # bound now: the water is appended below
                            Quantity("height", "vertex", pos[:, 2], "sequential", "units"),
                            Quantity("slope", "vertex", slope_degrees(nrm), "sequential", "°")])
        if p.water:
            positions, normals, colors, draws = _with_water(positions, normals, colors, draws, p)
        half = EXTENT / 2  # frame the tile's box: no pass over every vertex for the bounds
        frame = np.array([[-half, -half, -p.height], [half, half, p.height]])
        return SceneGeometry(positions, normals, draws, flat=p.normals == "facet", info=info, colors=colors,
                             frame=frame, source=source)


@dataclass(frozen=True)
class TerrainPreview(TerrainParams):
    """TerrainParams of a 129^2 preview (`size`) of the grid of size exponent `full_size`."""

    full_size: int = PREVIEW_SIZE


def _arguments(p: TerrainParams) -> dict:
    kwargs = {"H": p.roughness, "seed": p.seed}
    if p.algorithm in ("fbm", "ridged"):
        kwargs.update(octaves=p.octaves, lacunarity=p.lacunarity, frequency=p.frequency)
    if p.algorithm == "ridged":
        kwargs["offset"] = p.ridge_offset
    return kwargs


def _heights(p: TerrainParams) -> np.ndarray:
    """The full grid's raw heights (a preview's too: it keeps every k-th of them)."""
    return terrain.generate(p.algorithm, getattr(p, "full_size", p.size), **_arguments(p))


def _on_gpu(p: TerrainParams) -> bool:
    return p.evaluation == "gpu" and p.algorithm in GPU_ALGORITHMS and p.view == "surface" and p.tiles == 1


SEAM_COLOR = (0.95, 0.20, 0.55)


def _tiles_geometry(p: TerrainParams) -> SceneGeometry:
    """Tiles (0, 0) and (1, 0) side by side, each generated on its own (with a one-sample apron,
    so the normals along the seam see both sides), scaled by one common peak: Fournier, Fussell &
    Carpenter 1982's external consistency is that they agree on the shared edge, their internal
    consistency that a coarser grid is every second sample of the finer one. The stats measure both."""
    args = _arguments(p)
    raw = [terrain.generate(p.algorithm, p.size, tile=(t, 0), apron=1, **args) for t in (0, 1)]
    peak = max(max(float(np.abs(r[1:-1, 1:-1]).max()) for r in raw), 1e-12)
    n = raw[0].shape[0] - 2
    spacing = EXTENT / (n - 1)
    positions, normals, colors, draws = [], [], [], []
    for t, r in enumerate(raw):
        h = r / peak
        vertices = terrain.vertex_buffer(p.height * h, spacing, (-EXTENT + t * EXTENT, -EXTENT / 2), apron=1)
        base = sum(len(x) for x in positions)
        positions.append(vertices[:, :3])
        normals.append(vertices[:, 3:])
        colors.append(terrain_colors(h[1:-1, 1:-1].ravel().astype(np.float32), vertices[:, 5], p))
        draws.append(Draw("triangles", base + terrain.grid_faces(n, n)))
    positions, normals, colors = np.vstack(positions), np.vstack(normals), np.vstack(colors)
    faces = np.vstack([d.indices.reshape(-1, 3) for d in draws])
    seam = np.abs(raw[0][1:-1, -2] - raw[1][1:-1, 1]).max()  # tile 0's last column, tile 1's first
    span = float(raw[0].max() - raw[0].min()) or 1.0
    info = {"grid": f"2 tiles of {n} x {n}",
            "external consistency": f"shared edge: max |Δh| = {seam:.3g}",
            "internal consistency": _internal_consistency(p, raw[0][1:-1, 1:-1], span)}
    edge = np.column_stack([np.zeros(n), -EXTENT / 2 + spacing * np.arange(n), p.height * raw[0][1:-1, -2] / peak])
    lines = [Lines(edge + [0.0, 0.0, 0.004], "line_strip", SEAM_COLOR, 3.0, label="the shared edge", show_hidden=False)]
    source = Source(TriMesh(positions, faces), name=f"terrain-{p.algorithm}-2-tiles")
    if p.water:
        positions, normals, colors, draws = _with_water(positions, normals, colors, draws, p, x_range=(-EXTENT, EXTENT))
    frame = np.array([[-EXTENT, -EXTENT / 2, -p.height], [EXTENT, EXTENT / 2, p.height]])
    return SceneGeometry(positions, normals, draws, flat=p.normals == "facet", info=info, colors=colors,
                         frame=frame, source=source, lines=lines)


def _internal_consistency(p: TerrainParams, h: np.ndarray, span: float) -> str:
    """This grid against the grid one level coarser at the coarse grid's points, in % of the height
    range. Diamond-square, fBm and ridged keep their samples: the coarse points are every second
    sample. Square-square's sample i sits at (i − ½) 2^-n, so a coarse point lies midway between
    four fine samples: their mean (bilinear) is the fine surface there."""
    if p.size <= T.SIZE_EXP.lo:
        return "the coarsest grid: nothing to compare"
    coarse = terrain.generate(p.algorithm, p.size - 1, **_arguments(p))
    if p.algorithm == "square-square":
        rows = 0.5 * (h[1:-1:2] + h[2::2])  # coarse index i <-> fine samples 2i - 1 and 2i
        fine = 0.5 * (rows[:, 1:-1:2] + rows[:, 2::2])
        d = np.abs(fine - coarse[1:len(fine) + 1, 1:len(fine) + 1]) / span
        return f"2^{p.size - 1} grid vs this one at its points: max |Δh| = {100 * d.max():.2g} %, mean {100 * d.mean():.2g} % of the range"
    d = np.abs(h[::2, ::2] - coarse) / span
    return f"2^{p.size - 1} grid vs every 2nd sample: max |Δh| = {100 * d.max():.2g} % of the range"


def _gpu_geometry(p: TerrainParams) -> SceneGeometry:
    """fBm or ridged evaluated in the tessellation shaders (viewer/terrain_gpu.py): the build is the
    CPU heights' peak alone, for the CPU path's scaling; the CPU mesh (for picking and export) is
    made from the same heights on first use, bit for bit the CPU path's."""
    raw = _heights(p)
    peak = max(float(np.abs(raw).max()), 1e-12)
    n = raw.shape[0]
    spacing = EXTENT / (n - 1)
    gpu = GpuTerrain(p.algorithm, p.size, _arguments(p), p.height, peak, p.lod_pixels, color_uniforms(p),
                     extent=EXTENT)

    def mesh(z=p.height * (raw / peak)):  # the CPU path's mesh, bit for bit (its float32 vertex buffer)
        positions = terrain.vertex_buffer(z, spacing, (-EXTENT / 2, -EXTENT / 2))[:, :3]
        return TriMesh(positions, terrain.grid_faces(n, n))

    detail = "every grid cell" if p.lod_pixels <= 0 else f"triangles about {p.lod_pixels:g} px on screen"
    info = {"grid": f"{n} x {n}", "evaluation": f"GPU: tessellation shaders, {detail}",
            "GPU triangles": f"at most {gpu.max_triangles:,}, fewer far away"}
    if p.algorithm == "fbm":
        info["gain"] = f"lacunarity^-H = {p.lacunarity ** -p.roughness:.3f}"
    positions = normals = np.zeros((0, 3), np.float32)
    colors, draws = np.zeros((0, 3), np.float32), []
    if p.water:
        positions, normals, colors, draws = _with_water(positions, normals, colors, draws, p)
    half = EXTENT / 2
    frame = np.array([[-half, -half, -p.height], [half, half, p.height]])
    return SceneGeometry(positions, normals, draws, flat=p.normals == "facet", info=info, colors=colors,
                         frame=frame, source=Source(mesh, name=f"terrain-{p.algorithm}"), terrain=gpu)


PROFILE_HEIGHT = 0.7  # the profile is drawn normalised to this peak, on a width of 2
PROFILE_COLOR = (0.16, 0.17, 0.24)  # dark: the water line is blue
PROFILE_LEVELS = ((1, (0.80, 0.45, 0.40)), (2, (0.85, 0.60, 0.25)), (3, (0.55, 0.60, 0.30)))


def _profile_geometry(p: TerrainParams) -> SceneGeometry:
    """1D midpoint displacement (Fournier, Fussell & Carpenter 1982) with 2^n + 1 points, and the
    polylines of its first levels: the same seed keys the same midpoints, so each level refines
    the one before it without moving its points."""
    lines = []
    scale = None
    for levels, color in PROFILE_LEVELS + ((p.size, PROFILE_COLOR),):
        h = terrain.midpoint_profile(min(levels, p.size), H=p.roughness, seed=p.seed)
        if scale is None:
            full = terrain.midpoint_profile(p.size, H=p.roughness, seed=p.seed)
            scale = PROFILE_HEIGHT / max(float(np.abs(full).max()), 1e-12)
        x = np.linspace(-EXTENT / 2, EXTENT / 2, len(h))
        pts = np.column_stack([x, h * scale, np.zeros(len(h))])
        last = levels >= p.size
        label = f"level {min(levels, p.size)}: {len(h)} points" + (" (the profile)" if last else "")
        lines.append(Lines(pts, "line_strip", color, 2.2 if last else 1.4, label=label))
        if not last:
            lines.append(Lines(pts, "points", color, 6.0, label=label))
    if p.water:
        w = p.water_level * PROFILE_HEIGHT
        lines.insert(0, Lines([[-EXTENT / 2, w, 0], [EXTENT / 2, w, 0]], "lines", p.water_color, 1.5,
                              label="water level"))
    info = {"profile points": 2**p.size + 1, "levels": p.size, "heights": f"normalised to +-{PROFILE_HEIGHT}"}
    return SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], info=info, lines=lines, view_2d=True)


def _with_water(positions, normals, colors, draws, p: TerrainParams, x_range=(-EXTENT / 2, EXTENT / 2)):
    """A flat quad at the water level, appended as two triangles."""
    w = p.water_level * p.height
    half = EXTENT / 2
    x0, x1 = x_range
    quad = np.array([[x0, -half, w], [x1, -half, w], [x1, half, w], [x0, half, w]])
    base = len(positions)
    positions = np.vstack([positions, quad])
    normals = np.vstack([normals, np.tile([0.0, 0.0, 1.0], (4, 1))])
    colors = np.vstack([colors, np.tile(p.water_color, (4, 1))])
    draws = draws + [Draw("triangles", base + np.array([0, 1, 2, 0, 2, 3]))]
    return positions, normals, colors, draws
