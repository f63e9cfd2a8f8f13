"""The `implicit` scene: surfaces as f(x, y, z) = 0 (geometry/implicit/). One CSG tree of signed
distance primitives, smooth blends and transforms serves three views: `raymarch` sphere-traces
the exact surface in a fragment shader generated from the tree (viewer/implicit_glsl.py,
shaders/raymarch.glsl); `mesh` polygonizes it on a resolution³ grid, by marching tetrahedra or by
dual contouring (`implicit.mesher`, which keeps the sharp CSG edges); and
`slice` shows f on a plane through the grid as a colormap with its zero contour, the level set.

A tree is an example (`implicit.example`) or any tree as JSON (`implicit.tree`, the form of
geometry.implicit.to_dict), so an edited tree is a setting like any other: the panel's tree
editor (viewer/implicit_panel.py) writes it. The raymarch view adds soft shadows and ambient
occlusion (`implicit.shadows`, `implicit.ao`) and antialiases its silhouettes on MSAA targets.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from geometry.errors import GeometryError
from geometry.implicit import EXAMPLES, Box, Translate, Union, example, from_dict, lipschitz, polygonize, to_dict
from geometry.implicit.dual_contouring import dual_contour
from geometry.implicit.examples import PARAMS
from geometry.implicit.grid import padded_bounds
from geometry.implicit.slices import PLANES, slice_values, zero_contour
from geometry.meshcheck import mesh_stats
from geometry.mesh import TriMesh
from viewer.colormap import sample, value_range
from viewer.implicit_glsl import SDF_PRELUDE, glsl_sdf
from viewer.params import param
from viewer.scenes.base import Draw, Lines, Raymarch, Scene, SceneGeometry, Source
from viewer.scenes.shading import triangle_list_geometry

VIEWS = ("raymarch", "mesh", "slice")
MESHERS = ("tetrahedra", "dual-contouring")
BLENDED = tuple(name for name, values in PARAMS.items() if "blend" in values)
CONTOUR = (0.05, 0.05, 0.05)
SLICE_MAP = "coolwarm"  # diverging: inside (f < 0) blue, outside red


@dataclass(frozen=True)
class ImplicitParams:
    example: str = param("csg-classic", choices=EXAMPLES,
                         help="The classic CSG (box ∩ sphere − three cylinders), smooth blends, a torus, the "
                              "tanglecube quartic (not a distance)")
    blend: float = param(0.3, min=0.0, max=1.0, step=0.01,
                         help="The smooth union's radius k (polynomial smooth-min); 0 is the plain min",
                         visible_when={"example": BLENDED})
    tree: str = param("", help="A CSG tree as JSON (geometry.implicit.to_dict's form) instead of the example")
    view: str = param("raymarch", choices=VIEWS,
                      help="Sphere tracing in the fragment shader, marching tetrahedra, or f on a plane")
    mesher: str = param("tetrahedra", choices=MESHERS,
                        help="Mesh: marching tetrahedra (smooth, cuts sharp edges) or dual contouring (Ju et al. "
                             "2002: one vertex a cell where the surface's planes meet, sharp CSG edges kept)",
                        visible_when={"view": "mesh"})
    resolution: int = param(64, min=8, max=256, step=1, help="Mesh and slice: grid samples along the longest side",
                            visible_when={"view": ("mesh", "slice")})
    slice_plane: str = param("z", choices=tuple(PLANES), label="slice plane", help="Slice: the plane's normal axis",
                             visible_when={"view": "slice"})
    slice_offset: float = param(0.0, min=-10.0, max=10.0, step=0.01, label="slice offset",
                                help="Slice: where the plane cuts its axis", visible_when={"view": "slice"})
    steps: int = param(160, min=8, max=1024, step=8, help="Raymarch: march steps per pixel at most",
                       visible_when={"view": "raymarch"})
    shadows: float = param(8.0, min=0.0, max=64.0, step=0.5,
                           help="Raymarch: soft shadows of the key light, their sharpness k (Quilez's penumbra "
                                "estimate k·d/t: larger is harder); 0 turns them off",
                           visible_when={"view": "raymarch"})
    ao: int = param(5, min=0, max=16, step=1, label="ambient occlusion",
                    help="Raymarch: ambient occlusion, samples of f along the normal; 0 turns it off",
                    visible_when={"view": "raymarch"})


def tree_of(p: ImplicitParams):
    """The CSG tree of the settings: implicit.tree's JSON, else the example."""
    if p.tree.strip():
        try:
            data = json.loads(p.tree)
        except json.JSONDecodeError as exc:
            raise GeometryError(f"implicit.tree: not JSON ({exc.msg} at character {exc.pos}); give a tree as "
                                "geometry.implicit.to_dict writes it, e.g. {\"type\": \"sphere\", \"radius\": 1}") from None
        try:
            return from_dict(data)
        except GeometryError as exc:
            raise GeometryError(f"implicit.tree: {exc}") from None
    return example(p.example, **({"blend": p.blend} if p.example in BLENDED else {}))


# the classic CSG standing on a slab: its shadow and the crease at its foot (the lighting's presets)
ON_GROUND = json.dumps(to_dict(Union((example("csg-classic"),
                                      Translate(Box((2.2, 2.2, 0.05)), (0.0, 0.0, -1.05))))))


@lru_cache(maxsize=8)
def _mesh(tree_json: str, resolution: int, mesher: str = "tetrahedra") -> TriMesh:
    node = from_dict(json.loads(tree_json))
    return dual_contour(node, resolution) if mesher == "dual-contouring" else polygonize(node, resolution)


class ImplicitScene(Scene):
    name = "implicit"
    title = "Implicit surfaces and CSG: sphere tracing, marching tetrahedra, level sets"
    Params = ImplicitParams
    presets = {
        "csg-classic": {},
        "csg-classic-mesh": {"implicit": {"view": "mesh"}},
        "csg-dual-contouring": {"implicit": {"view": "mesh", "mesher": "dual-contouring", "resolution": 24}},
        "csg-slice": {"implicit": {"view": "slice", "resolution": 160}},
        "blend": {"implicit": {"example": "blend", "blend": 0.3}},
        "blend-mesh": {"implicit": {"example": "blend", "blend": 0.3, "view": "mesh"}},
        "torus-mesh": {"implicit": {"example": "torus", "view": "mesh"}},
        "quartic": {"implicit": {"example": "quartic"}},
        "on-ground": {"implicit": {"tree": ON_GROUND}, "camera": {"elevation": 35.0}},
    }

    def build(self, p: ImplicitParams) -> SceneGeometry:
        node = tree_of(p)
        key = json.dumps(to_dict(node), sort_keys=True)  # one cache entry per tree, however it was given
        lo, hi = padded_bounds(node)
        info = {"tree": p.example if not p.tree.strip() else "implicit.tree (JSON)",
                "a true distance": "yes (1-Lipschitz)" if lipschitz(node) is not None else
                "no: an algebraic surface; sphere tracing takes shorter steps"}
        if p.view == "mesh":
            mesh = _mesh(key, p.resolution, p.mesher)
            info.update(_mesh_info(mesh, p.resolution, p.mesher))
            # dual contouring's point is the sharp CSG edge: vertex normals averaged across it
            # would shade it round again, so its faces keep their own (facet) normals
            normals = "facet" if p.mesher == "dual-contouring" else "vertex"
            g = triangle_list_geometry(mesh.positions, mesh.faces, normals, "area", info=info,
                                       name=f"implicit-{p.example}")
            g.frame = np.array([lo, hi])  # as the raymarched view: switching views keeps the camera
            return g
        if p.view == "slice":
            return self._slice(node, p, lo, hi, info)
        step = 1.0 if lipschitz(node) is not None else 0.5  # and f / |∇f| per step (raymarch.glsl)
        g = SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], info=info,
                          frame=np.array([lo, hi]),
                          source=Source(lambda: _mesh(key, 96), name=f"implicit-{p.example}", drawn=False))
        g.raymarch = Raymarch(SDF_PRELUDE + glsl_sdf(node), lo, hi, p.steps, step=step, shadows=p.shadows,
                                 ao=p.ao)
        info["raymarch"] = f"sphere tracing, at most {p.steps} steps a pixel" + ("" if step == 1 else
                                                                                 f", steps of {step:g} f")
        lighting = ([f"soft shadows (k = {p.shadows:g})"] if p.shadows > 0 else []) + (
            [f"ambient occlusion ({p.ao} samples)"] if p.ao > 0 else [])
        info["lighting"] = ", ".join(lighting) or "direct only (no shadows, no occlusion)"
        return g

    @staticmethod
    def _slice(node, p: ImplicitParams, lo, hi, info) -> SceneGeometry:
        """f on the plane as a coloured grid (diverging: inside blue, outside red, 0 white) and
        its zero contour, with the box drawn around it."""
        s = slice_values(node, p.slice_plane, p.slice_offset, p.resolution, (lo, hi))
        uu, vv = np.meshgrid(s.u, s.v, indexing="ij")
        positions = s.to_world(np.stack([uu, vv], axis=-1)).reshape(-1, 3)
        m, n = len(s.u), len(s.v)
        i, j = np.meshgrid(np.arange(m - 1), np.arange(n - 1), indexing="ij")
        a = (i * n + j).ravel()
        faces = np.concatenate([np.stack([a, a + n, a + n + 1], 1), np.stack([a, a + n + 1, a + 1], 1)])
        values = s.values.reshape(-1)
        lo_v, hi_v = value_range(values, "percentile")
        reach = max(abs(lo_v), abs(hi_v), 1e-12)
        colors = sample(SLICE_MAP, 0.5 + 0.5 * np.clip(values / reach, -1, 1))  # 0 in the middle: white
        normal = np.zeros(3)
        normal["xyz".index(p.slice_plane)] = 1.0
        g = SceneGeometry(positions, np.tile(normal, (len(positions), 1)), [Draw("triangles", faces)], colors=colors,
                          info=info, source=Source(TriMesh(positions, faces), name=f"implicit-slice-{p.slice_plane}"))
        contour = zero_contour(node, p.slice_plane, p.slice_offset, p.resolution, (lo, hi))
        if len(contour):
            g.lines.append(Lines(contour.reshape(-1, 3), "lines", CONTOUR, 2.0, label="f = 0", show_hidden=False))
        info["slice"] = (f"{p.slice_plane} = {p.slice_offset:g}, {m} x {n} samples, f from {values.min():.3g} "
                         f"to {values.max():.3g}; {len(contour)} contour segments")
        return g


def _mesh_info(mesh: TriMesh, resolution: int, mesher: str) -> dict[str, str]:
    stats = mesh_stats(mesh)
    how = ("dual contouring (a QEF vertex a cell, sharp edges kept)" if mesher == "dual-contouring" else
           "marching tetrahedra (6 a cube, no ambiguous case)")
    return {"mesher": f"{how} on a {resolution}³ grid",
            "V / F": f"{mesh.n_vertices:,} / {mesh.n_faces:,}",
            "χ, genus": f"{stats.euler_characteristic}, {stats.genus}",
            "volume": f"{mesh.signed_volume():.4g}"}
