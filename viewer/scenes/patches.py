"""The `teapot` and `patch` scenes: bicubic Bézier patches, tessellated on the GPU (TCS + TES over
the quads domain) or evaluated on the CPU (batched numpy) and uploaded as triangles."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache, partial

import numpy as np

from geometry.bezier import patch_point, read_bpt, tessellate
from geometry.bezier.bspline_patch import bspline_patch_to_bezier
from geometry.bezier.twist import twist_parallelograms, twists
from geometry.normals import split_facets
from viewer.params import Numbers, param
from viewer.resources import asset_dir
from geometry.mesh import TriMesh
from viewer.scenes.base import Draw, GpuPatches, Lines, Scene, SceneGeometry, Source

NET_COLOR = (0.78, 0.18, 0.12)
TWIST_COLOR = (0.10, 0.55, 0.20)
TWIST_FIGURE = (0.35, 0.35, 0.40)
BEZIER_NET_COLOR = (0.15, 0.35, 0.80)
ISO_SEGMENTS = 32


@lru_cache(maxsize=1)
def teapot_patches() -> np.ndarray:
    """The 32 bicubic patches of assets/teapot.bpt as (32, 4, 4, 3)."""
    return np.stack(read_bpt(asset_dir() / "teapot.bpt"))


EVALUATION = dict(choices=("gpu", "cpu"), help="Tessellate in shaders (gpu) or evaluate with numpy and upload (cpu)")
NORMALS = dict(choices=("vertex", "facet"), help="Analytic normals dS/du x dS/dv, or facet normals of the tessellated triangles")


@dataclass(frozen=True)
class BicubicParams:
    """What both patch scenes share, and all that patch_geometry reads; a scene's own fields
    (and its own defaults) come in a subclass."""

    tess_level: int = param(8, min=1, max=64, step=1, help="Tessellation level: each patch becomes 2 L^2 triangles",
                          label="tessellation")
    evaluation: str = param("gpu", **EVALUATION)
    normals: str = param("vertex", **NORMALS)
    control_net: bool = param(False, help="Show the 4x4 control nets", label="control nets")
    isolines: int = param(0, min=0, max=16, step=1, help="Isoparametric lines per patch and direction (0: none)")
    twist: bool = param(False, help="The twist vectors ∂²S/∂u∂v at each patch's corners (arrows, a ninth of their "
                                    "length: b11 − P11), and the parallelogram b00 b10 P11 b01 that b11 would "
                                    "complete without twist")


def control_net(control: np.ndarray, label: str = "control nets (4 x 4 points)", color=NET_COLOR) -> list[Lines]:
    """Rows and columns of each control grid as segments, and the control points as dots."""
    rows = np.stack([control[:, :, :-1], control[:, :, 1:]], axis=3).reshape(-1, 3)
    cols = np.stack([control[:, :-1, :], control[:, 1:, :]], axis=3).reshape(-1, 3)
    return [Lines(np.concatenate([rows, cols]), "lines", color, 1.2, label=label),
            Lines(control.reshape(-1, 3), "points", color, 5.0, label=label)]


def twist_lines(control: np.ndarray) -> list[Lines]:
    """The course's twist picture at every corner of every patch: the parallelogram b00, b10,
    P11 = b10 + b01 − b00, b01 (thin), and the twist vector drawn from the corner as an arrow of a
    ninth of its length, which is b11 − P11 up to sign (geometry/bezier/twist.py); with no twist
    the arrow vanishes and b11 sits on P11."""
    figures = twist_parallelograms(control).reshape(-1, 4, 3)  # (P * 4 corners, 4 points)
    edges = dashed(figures, np.roll(figures, -1, axis=1))
    corner = figures[:, 0]
    tip = corner + (twists(control) / 9.0).reshape(-1, 3)  # ∂²S/∂u∂v of a bicubic is 9 (b11 − P11) ± ...
    arrows = np.stack([corner, tip], axis=1).reshape(-1, 3)
    return [Lines(edges, "lines", TWIST_FIGURE, 1.3, label="twist parallelograms (b00 b10 P11 b01), dashed"),
            Lines(arrows, "lines", TWIST_COLOR, 2.5, label="twist vectors / 9 at the corners"),
            Lines(tip, "points", TWIST_COLOR, 6.0, label="twist vectors / 9 at the corners")]


DASHES = 6  # dashes along each side of a twist parallelogram


def dashed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Segments a -> b (any leading shape, last axis 3) as DASHES dashes each, with gaps between:
    "lines" endpoints, (… · DASHES · 2, 3) flattened."""
    t = np.linspace(0.0, 1.0, 2 * DASHES)  # dash k from t[2k] to t[2k+1]
    points = a[..., None, :] + (b - a)[..., None, :] * t[:, None]
    return points.reshape(-1, 3)


def cpu_isolines(control: np.ndarray, lines: int) -> Lines:
    """Isoparametric lines (u and v constant) evaluated on the CPU, as segments."""
    k = np.linspace(0.0, 1.0, lines)
    s = np.linspace(0.0, 1.0, ISO_SEGMENTS + 1)
    segments = []
    for c in control:
        for u, v in ((np.repeat(k, len(s)), np.tile(s, lines)), (np.tile(s, lines), np.repeat(k, len(s)))):
            pts = patch_point(c, u, v).reshape(lines, len(s), 3)
            segments.append(np.stack([pts[:, :-1], pts[:, 1:]], axis=2).reshape(-1, 3))
    return Lines(np.concatenate(segments), "lines", (0.12, 0.16, 0.30), 1.2, show_hidden=False)


def tessellated_mesh(control: np.ndarray, level: int) -> TriMesh:
    """The patches tessellated on the CPU at `level`: what `tessera export` writes for the GPU view."""
    t = tessellate(control, level)
    return TriMesh(t.positions, t.faces)


def patch_geometry(control: np.ndarray, p: BicubicParams, name: str = "patches") -> SceneGeometry:
    """Shared by both scenes. The camera frames the control points, so the view is the same at
    every level and for both evaluations."""
    level, count = p.tess_level, len(control)
    info = {"patches": count, "tessellated triangles": count * 2 * level * level}
    lines = control_net(control) if p.control_net else []
    if p.twist:
        lines += twist_lines(control)
        t = twists(control)
        info["twist at (0,0) of patch 0"] = "(" + ", ".join(f"{x:.3g}" for x in t[0, 0]) + ")"
        info["largest twist"] = f"{np.linalg.norm(t, axis=-1).max():.3g}"
    if p.evaluation == "gpu":
        info["evaluation"] = "GPU: tessellation control + evaluation shaders"
        geometry = SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], flat=p.normals == "facet", info=info,
                                 lines=lines, patches=GpuPatches(control, level, p.isolines), frame=control,
                                 source=Source(partial(tessellated_mesh, control, level), name=name, drawn=False))
        return geometry
    tess = tessellate(control, level)
    positions, faces, normals = tess.positions, tess.faces, tess.normals
    source = Source(TriMesh(positions, faces), name=name)
    if p.normals == "facet":
        source.vertex_of = np.asarray(faces, dtype=np.int64).reshape(-1)
        positions, faces, normals = split_facets(positions, faces)
    info["evaluation"] = "CPU: batched numpy, uploaded as triangles"
    if p.isolines > 1:
        lines.append(cpu_isolines(control, p.isolines))
    return SceneGeometry(positions, normals, [Draw("triangles", faces)], info=info, lines=lines, frame=control,
                         source=source)


@dataclass(frozen=True)
class TeapotParams(BicubicParams):
    pass


class TeapotScene(Scene):
    name = "teapot"
    title = "Utah teapot: 32 bicubic Bézier patches"
    Params = TeapotParams
    presets = {
        "level-8": {},
        "level-2": {"teapot": {"tess_level": 2}},
        "level-32": {"teapot": {"tess_level": 32}},
        "facet": {"teapot": {"tess_level": 3, "normals": "facet"}},
        "control-net": {"teapot": {"control_net": True, "tess_level": 10}},
        "isolines": {"teapot": {"isolines": 5, "tess_level": 10}},
        "twist": {"teapot": {"twist": True, "tess_level": 10}},
    }

    def build(self, p: TeapotParams) -> SceneGeometry:
        return patch_geometry(teapot_patches(), p, "teapot")


def _wave() -> tuple[float, ...]:
    i, j = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
    return tuple(float(round(z, 3)) for z in (0.9 * np.sin(1.3 * i) * np.cos(1.1 * j)).ravel())


@dataclass(frozen=True)
class PatchParams(BicubicParams):
    kind: str = param("bezier", choices=("bezier", "bspline"),
                      help="The 16 points as a Bézier patch's control net, or as a uniform bicubic B-spline's "
                           "(the patch over its middle span, drawn through its Bézier form)")
    bezier_net: bool = param(True, label="Bézier net",
                             help="B-spline: the control net of the same patch in Bézier form, overlaid",
                             visible_when={"kind": "bspline"})
    tess_level: int = param(16, min=1, max=64, step=1, help="Tessellation level: the patch becomes 2 L^2 triangles",
                          label="tessellation")
    control_net: bool = param(True, help="Show the 4x4 control net", label="control net")
    isolines: int = param(6, min=0, max=16, step=1, help="Isoparametric lines per direction (0: none)")
    heights: Numbers = param(_wave(), min=-3.0, max=3.0, length=(16, 16),
                             help="z of the 16 control points, row by row (x, y on a regular grid)")


class PatchScene(Scene):
    name = "patch"
    title = "One bicubic Bézier (or B-spline) patch with its control net"
    Params = PatchParams
    presets = {"default": {}, "bspline": {"patch": {"kind": "bspline"}}, "twist": {"patch": {"twist": True}},
               "flat-saddle": {"patch": {"heights": (1, 0.3, -0.3, -1, 0.3, 0.1, -0.1, -0.3,
                                                                    -0.3, -0.1, 0.1, 0.3, -1, -0.3, 0.3, 1)}}}

    def build(self, p: PatchParams) -> SceneGeometry:
        g = np.linspace(-1.5, 1.5, 4)
        y, x = np.meshgrid(g, g, indexing="ij")  # row i runs along y, column j along x
        control = np.stack([x, y, np.reshape(p.heights, (4, 4))], axis=-1)[None]
        if p.kind == "bezier":
            return patch_geometry(control, p, "patch")
        # the uniform bicubic B-spline patch is a Bézier patch with other control points (the
        # basis change of geometry/bezier/bspline_patch.py), so the GPU's Bézier shaders draw it
        bezier = bspline_patch_to_bezier(control[0])[None]
        geometry = patch_geometry(bezier, dataclasses.replace(p, control_net=False), "patch-bspline")
        if p.control_net:
            geometry.lines[:0] = control_net(control, "B-spline control net (4 x 4 points)")
        if p.bezier_net:
            geometry.lines += control_net(bezier, "its Bézier form's net", BEZIER_NET_COLOR)
        geometry.frame = control.reshape(-1, 3)  # the B-spline net reaches beyond its patch
        geometry.info["kind"] = "uniform bicubic B-spline, through its Bézier form"
        return geometry
