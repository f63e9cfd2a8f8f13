"""What a scene is: a parameter dataclass, presets for the gallery, and build(params) -> geometry."""

from __future__ import annotations

import threading
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from geometry.bounds import enclosing_sphere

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


LINE_MODES = ("lines", "line_strip", "line_loop", "points")


@dataclass
class Lines:
    """An overlay drawn with wide screen-space lines (or round points): control polygons and nets,
    de Casteljau construction, convex hulls."""

    positions: np.ndarray  # (K, 3)
    mode: str = "line_strip"
    color: tuple[float, float, float] = (0.15, 0.15, 0.18)
    width: float = 1.5  # pixels (the diameter for points)
    label: str = ""  # what the legend calls it (unlabelled overlays are not listed)
    # in 3D, its parts behind a surface show faintly (nets, cages); lines on the surface itself
    # (isolines, edges of the mesh) say False: their hidden halves would only clutter
    show_hidden: bool = True

    def __post_init__(self):
        if self.mode not in LINE_MODES:
            raise ValueError(f"line mode {self.mode!r}; valid: {', '.join(LINE_MODES)}")
        self.positions = np.asarray(self.positions, dtype=np.float64).reshape(-1, 3)


CURVE_MAX_POINTS = 32  # the control-point block of shaders/curve.glsl (degree 31)


@dataclass
class GpuCurve:
    """A (rational) Bézier curve the vertex shader evaluates by de Casteljau from gl_VertexID."""

    control: np.ndarray  # (n + 1, 4) homogeneous: (w x, w y, w z, w); w = 0 is a point at infinity
    samples: int
    color: tuple[float, float, float] = (0.10, 0.32, 0.80)
    width: float = 2.5
    sample_points: bool = False  # also draw the evaluated samples as dots
    label: str = ""  # what the legend calls it


@dataclass
class GpuPatches:
    """Bicubic Bézier patches tessellated on the GPU (quads domain), 16 control points each, row-major."""

    control: np.ndarray  # (P, 4, 4, 3)
    level: int
    isolines: int = 0  # isoparametric lines per direction per patch (0: none)


@dataclass
class GpuTerrain:
    """A fractal heightfield the tessellation shaders evaluate (shaders/terrain_gpu.glsl, drawn by
    viewer/terrain_gpu.py): the grid of `generate(algorithm, size_exp, **arguments)` scaled to
    `height` / `peak`, over the square [-extent/2, extent/2]^2, at a level of detail from each
    patch's size on screen (`lod_pixels` per triangle edge; 0: every grid cell)."""

    algorithm: str  # fbm or ridged: point-wise, so a shader evaluates it per vertex
    size_exp: int
    arguments: dict  # as geometry.terrain.generate takes them (octaves, H, seed, ...)
    height: float
    peak: float  # the largest |raw height| of the CPU grid: the same scaling as the CPU path
    lod_pixels: float
    colors: dict = field(default_factory=dict)  # shader uniforms of the height/slope colouring
    extent: float = 2.0
    tile: tuple[int, int] = (0, 0)

    @property
    def max_triangles(self) -> int:
        return 2 * 4**self.size_exp


@dataclass
class Source:
    """The mesh behind the drawn triangles: what picking names, what a quantity colours and what
    `tessera export` writes. `mesh` is a TriMesh or a PolyMesh (quads stay quads); `vertex_of` maps
    each drawn vertex to its mesh vertex (facet shading splits vertices; -1 for drawn vertices
    that are not the mesh's, such as the terrain's water), None when the numbering is the same."""

    mesh: Any  # or a function making it on first use (the teapot's GPU scene tessellates only to export)
    vertex_of: np.ndarray | None = None
    name: str = "mesh"  # a file name stem for export
    drawn: bool = True  # the drawn triangles are this mesh's (False: GPU patches stand in for it)
    quantities: Callable[[], list] | None = None  # the scene's own quantities (terrain: height, slope)
    origin: Callable[[str, int], str | None] | None = None  # (kind, index) -> where it comes from (subdivision)
    # (kind, index) -> more about a picked element for `tessera pick`'s JSON (the scene graph's node path)
    fields: Callable[[str, int], dict] | None = None
    # (origin, direction) of a world-space ray -> what an exact CPU ray pick finds (a dict for the JSON), or None
    ray: Callable[[np.ndarray, np.ndarray], dict | None] | None = None
    # the scene itself in a richer format than its mesh: extension -> writer(path) -> what it wrote
    # (the scene graph's glTF)
    writers: dict[str, Callable[[Any], Any]] = field(default_factory=dict)

    def get_mesh(self):
        if callable(self.mesh):
            self.mesh = self.mesh()
        return self.mesh


@dataclass
class Raymarch:
    """An implicit surface f(p) = 0 that the fragment shader sphere-traces (shaders/raymarch.glsl)
    inside the box [lo, hi]: `sdf` is GLSL source defining `float sdf(vec3 p)`."""

    sdf: str
    lo: np.ndarray
    hi: np.ndarray
    steps: int = 160  # march steps per pixel at most
    epsilon: float = 2e-4  # a hit: f below this fraction of the box's diagonal
    step: float = 1.0  # each step this fraction of f: below 1 where f is not a distance (it may overshoot)
    shadows: float = 0.0  # soft shadows' sharpness k (Quilez's penumbra estimate); 0: none
    ao: int = 0  # ambient occlusion: samples of f along the normal; 0: none


@dataclass
class Instances:
    """Instanced drawing (the scene graph's shared meshes): draw k of the scene's draws once per
    node, placed by the node's world matrix and coloured by its colour. The faces of draw k's
    j-th node are numbered first_face[k][j] + f in the world mesh that picking and export see
    (Source.mesh), so a pick means the same as with that mesh drawn whole."""

    models: list[np.ndarray]  # per draw, (K, 4, 4) world matrices (column vectors)
    colors: list[np.ndarray]  # per draw, (K, 3)
    nodes: list[np.ndarray]  # per draw, (K,) the node of each instance
    first_face: list[np.ndarray]  # per draw, (K,) in the world mesh
    world_faces: Callable[[], np.ndarray]  # the world mesh's faces (F, 3), made on first use (a pick)
    # per frame, (view, proj) -> (visible (N,) bool over nodes, stats): a view-frustum cull; None: all
    cull: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, dict]] | None = None
    # the share of each draw's instances drawn (a level of detail for the moving view): the
    # instances are ordered so that every prefix is spread evenly over them, and a prefix is drawn
    fraction: float = 1.0


@dataclass
class SceneGeometry:
    """Arrays ready for upload (float64 here, float32 at upload) plus stats lines for the panel/CLI.

    A scene may also carry overlays (`lines`), curves and patches the GPU evaluates, and may ask
    for the 2D view (orthographic, looking down -z, for curves in the plane)."""

    positions: np.ndarray
    normals: np.ndarray
    draws: list[Draw]
    flat: bool = False  # facet normals from screen-space derivatives (strips share vertices)
    closed: bool = False  # every triangle on a closed, outward surface, none mirrored: back faces may be skipped
    info: dict[str, Any] = field(default_factory=dict)
    lines: list[Lines] = field(default_factory=list)
    curves: list[GpuCurve] = field(default_factory=list)
    patches: GpuPatches | None = None
    view_2d: bool = False
    frame: np.ndarray | None = None  # points the camera frames (default: everything drawn)
    colors: np.ndarray | None = None  # (V, 3) per-vertex colors in [0, 1] (else the display color)
    source: Source | None = None  # the mesh behind the triangles (picking, quantities, export)
    chart: Any = None  # a viewer.chart.Chart drawn in the view's bottom-right corner
    table: tuple | None = None  # (header, rows): `tessera render` writes it as CSV beside the image
    color_by: str | None = None  # a quantity of the Source the scene colours by while display.quantity is none
    # per frame, (view, proj) -> (face runs (K, 2) [first, count) of the triangles to draw, stats):
    # a view-frustum cull (the scene graph's); None draws everything
    cull: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, dict]] | None = None
    tree: dict | None = None  # the scene's named parts the panel lists as a tree (viewer/tree_panel.py)
    instances: Instances | None = None  # draws drawn once per instance (positions in each mesh's own space)
    raymarch: Raymarch | None = None  # an implicit surface sphere-traced per pixel
    terrain: GpuTerrain | None = None  # a heightfield tessellated and evaluated on the GPU

    @property
    def n_triangles(self) -> int:
        if self.instances is not None:  # each draw once per instance
            return sum(d.n_triangles * len(m) for d, m in zip(self.draws, self.instances.models))
        n = sum(d.n_triangles for d in self.draws)
        if self.patches is not None:
            n += len(self.patches.control) * 2 * self.patches.level**2
        if self.terrain is not None:  # at full detail; the view's level of detail draws fewer
            n += self.terrain.max_triangles
        return n

    @property
    def n_indices(self) -> int:
        return sum(len(d.indices) for d in self.draws)

    def all_points(self) -> np.ndarray:
        parts = [np.asarray(self.positions, dtype=np.float64).reshape(-1, 3)]
        parts += [line.positions for line in self.lines]
        if self.patches is not None:
            parts.append(self.patches.control.reshape(-1, 3))
        for c in self.curves:
            finite = c.control[c.control[:, 3] != 0]
            parts.append(finite[:, :3] / finite[:, 3:])
        points = np.concatenate(parts) if parts else np.zeros((0, 3))
        return points if len(points) else np.zeros((1, 3))

    def framed_points(self) -> np.ndarray:
        return self.all_points() if self.frame is None else np.asarray(self.frame, dtype=np.float64).reshape(-1, 3)

    def half_extent(self) -> np.ndarray:
        """Half the size of the framed points' bounding box (the 2D view fits it)."""
        points = self.framed_points()
        return np.maximum((points.max(axis=0) - points.min(axis=0)) / 2, 1e-6)

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        """The sphere the 3D camera frames: near-smallest around the framed points (a box's
        centre sits far off a tetrahedron's middle); 2D scenes keep the box's centre, which
        their view fits."""
        points = self.framed_points()
        if self.view_2d:
            center = (points.min(axis=0) + points.max(axis=0)) / 2
            radius = float(np.sqrt(((points - center) ** 2).sum(axis=1).max()))
        else:
            center, radius = enclosing_sphere(points)
        return center, max(radius, 1e-6)


_progress = threading.local()  # each build runs on a thread of its own (viewer/builder.py)


def report_progress(done: int, total: int, unit: str = "level") -> None:
    """Called from build() as it goes: `done` of `total` units (levels, faces) finished. The
    window's builder shows it ("building level 3 of 5"); anywhere else (the CLI, tests) a no-op."""
    sink = getattr(_progress, "sink", None)
    if sink is not None:
        sink(done, total, unit)


@contextmanager
def progress_to(sink: Callable[[int, int, str], None] | None):
    """report_progress() on this thread calls sink(done, total, unit) while the block runs."""
    previous = getattr(_progress, "sink", None)
    _progress.sink = sink
    try:
        yield
    finally:
        _progress.sink = previous


class Scene:
    """Subclasses set name, title, Params (a frozen dataclass of `param` fields) and presets, and
    write build(). The hooks below are the scene protocol: every scene has them, and the
    defaults mean "this scene has no such thing"; a scene overrides those it offers."""

    name: ClassVar[str]
    title: ClassVar[str]
    Params: ClassVar[type]
    presets: ClassVar[dict[str, dict[str, dict[str, Any]]]] = {"default": {}}
    """Gallery presets: name -> {section: {key: value}}; the golden cases refer to them too."""
    unframed_presets: ClassVar[tuple[str, ...]] = ()
    """Presets whose camera is inside the scene on purpose (a view from among the trees), so their
    pictures do not frame everything they draw."""
    point_editing: ClassVar[bool] = False
    """The panel offers "add point" / "remove point" (add_point, remove_point)."""

    def build(self, params) -> SceneGeometry:
        """The geometry of `params`; a long build may call report_progress(done, total) as it goes."""
        raise NotImplementedError

    @staticmethod
    def preview(params):
        """A cheaper stand-in for `params` while they keep changing (a slider being dragged);
        `params` itself when the scene has none."""
        return params

    @staticmethod
    def handles(params) -> np.ndarray:
        """The points of a 2D scene that can be dragged in the view, (K, 2); none by default."""
        return np.zeros((0, 2))

    @staticmethod
    def move_handle(params, index: int, xy: tuple[float, float]):
        """`params` with handle `index` moved to `xy` in the plane."""
        return params

    @staticmethod
    def handles3d(params) -> np.ndarray:
        """The points of a 3D scene that can be dragged in the view (an FFD lattice), (K, 3)."""
        return np.zeros((0, 3))

    @staticmethod
    def move_handle3d(params, index: int, xyz: tuple[float, float, float]):
        """`params` with 3D handle `index` moved to `xyz`."""
        return params

    @staticmethod
    def picked(params, fields: dict):
        """`params` after a click in the view picked an element with these Source.fields (the
        scene graph selects the node under it); unchanged by default."""
        return params

    @staticmethod
    def buttons(params) -> tuple[str, ...]:
        """The scene's own buttons for these parameters (the curve's "insert knot at t"); the
        panel shows them, and a press is press(params, label): an edit of the settings, as
        add_point is, so nothing lives outside them."""
        return ()

    @staticmethod
    def press(params, button: str):
        return params

    @staticmethod
    def add_point(params):
        return params

    @staticmethod
    def remove_point(params):
        return params

    @staticmethod
    def slider(params, key: str) -> tuple[int, str] | None:
        """For an integer parameter: (highest value to offer, a label for the current value), or
        None for the declared range. Called on the UI thread every frame the panel shows it: keep
        it cheap, and read no file (a FIFO or a slow network file would freeze the window); what
        it needs from a file, let build() (on the worker thread) leave for it."""
        return None
