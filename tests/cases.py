"""Golden-image cases: a scene preset, and a `twin` that changes one setting of it.

Every golden is paired with its twin: rendering the twin must NOT match the golden, which shows
that the comparison can see the setting the golden is about. The cases name presets rather than
restate settings, so the gallery shows what the goldens check.
"""

from __future__ import annotations

from dataclasses import dataclass

from viewer.settings import Settings

SIZE = 256
SAMPLES = 4


@dataclass(frozen=True)
class Case:
    scene: str
    preset: str
    twin: dict  # {section: {key: value}}: exactly one setting changed
    size: int = SIZE  # legends are left out of small views: the cases about them are bigger

    def __post_init__(self):
        changes = [(sec, key) for sec, values in self.twin.items() for key in values]
        if len(changes) != 1:
            raise ValueError(f"{self.scene}/{self.preset}: a twin changes exactly one setting, not {changes}")

    def settings(self) -> Settings:
        return Settings.preset(self.scene, self.preset).with_values("render", width=self.size, height=self.size, samples=SAMPLES)

    def twin_settings(self) -> Settings:
        [(section, values)] = self.twin.items()
        return self.settings().with_values(section, **values)


CASES = {
    "tetrahedron": Case("shapes", "tetrahedron", {"shapes": {"normals": "vertex"}}),
    "cube-facet": Case("shapes", "cube-facet", {"shapes": {"normals": "vertex"}}),
    "icosahedron": Case("shapes", "icosahedron-facet", {"shapes": {"shape": "octahedron"}}),
    "icosahedron-wireframe": Case("shapes", "icosahedron", {"display": {"wireframe": False}}),
    "sphere-strip-colors": Case("sphere", "strips", {"sphere": {"latitudes": 9}}),
    "sphere-list-colors": Case("sphere", "list", {"display": {"strip_colors": False}}),
    "sphere-facet": Case("sphere", "facet", {"sphere": {"normals": "vertex"}}),
    "sphere-vertex": Case("sphere", "vertex", {"sphere": {"normals": "facet"}}),
    "sphere-wireframe": Case("sphere", "wireframe", {"sphere": {"longitudes": 17}}),
    "sphere-normal-vectors": Case("sphere", "normal-vectors", {"display": {"normal_vectors": False}}),
    "teapot-level-2": Case("teapot", "level-2", {"teapot": {"tess_level": 8}}),
    "teapot-level-8": Case("teapot", "level-8", {"teapot": {"tess_level": 2}}),
    "teapot-level-32": Case("teapot", "level-32", {"teapot": {"tess_level": 3}}),
    "teapot-facet": Case("teapot", "facet", {"teapot": {"normals": "vertex"}}),
    "teapot-control-net": Case("teapot", "control-net", {"teapot": {"control_net": False}}),
    "teapot-isolines": Case("teapot", "isolines", {"teapot": {"isolines": 0}}),
    "patch": Case("patch", "default", {"patch": {"control_net": False}}),
    "curve-construction": Case("curve", "construction", {"curve": {"t": 0.3}}),
    "curve-few-samples": Case("curve", "few-samples", {"curve": {"samples": 64}}),
    "curve-piecewise": Case("curve", "piecewise", {"curve": {"t": 0.8}}),
    "curve-circle": Case("curve", "circle", {"curve": {"preset": "circle-2"}}),
    "terrain-fbm": Case("terrain", "fbm", {"terrain": {"seed": 2}}),
    "terrain-ridged": Case("terrain", "ridged", {"terrain": {"seed": 2}}),
    "terrain-diamond-square": Case("terrain", "diamond-square", {"terrain": {"seed": 2}}),
    "terrain-square-square": Case("terrain", "square-square", {"terrain": {"seed": 2}}),
    "terrain-facet": Case("terrain", "facet", {"terrain": {"normals": "vertex"}}),
    "terrain-no-water": Case("terrain", "no-water", {"terrain": {"water": True}}),
    "terrain-profile": Case("terrain", "profile", {"terrain": {"roughness": 0.3}}),
    "terrain-two-tiles": Case("terrain", "two-tiles", {"terrain": {"tiles": 1}}),
    "terrain-gpu-grazing": Case("terrain", "gpu-grazing", {"terrain": {"lod_pixels": 16.0}}),
    # legends: each row names an overlay; the twins take one overlay (and its row) away
    "terrain-profile-legend": Case("terrain", "profile", {"terrain": {"water": False}}, size=400),
    "curve-legend": Case("curve", "construction", {"curve": {"control_polygon": False}}, size=400),
    "spot-cage-legend": Case("subdivision", "spot-cage-cc", {"subdivision": {"cage": False}}, size=400),
    **{f"cube-cc-{k}": Case("subdivision", f"cube-cc-{k}", {"subdivision": {"level": k + 1}}) for k in range(4)},
    "icosahedron-loop-2": Case("subdivision", "icosahedron-loop", {"subdivision": {"level": 1}}),
    "bunny-loop-1": Case("subdivision", "bunny-loop", {"subdivision": {"scheme": "midpoint"}}),
    "spot-valence": Case("subdivision", "spot-valence", {"display": {"quantity": "area"}}, size=400),
    # simplification: each method at 10 % of the bunny, the clustering grid and its offset, three
    # levels of the progressive mesh (the LOD slider)
    "simplify-qem": Case("simplify", "bunny-qem-10", {"simplify": {"keep": 0.02}}),
    "simplify-melax": Case("simplify", "bunny-melax-10", {"simplify": {"keep": 0.02}}),
    "simplify-clustering": Case("simplify", "bunny-clustering", {"simplify": {"grid": 12}}),
    "simplify-grid-offset": Case("simplify", "grid-offset", {"simplify": {"offset": 0.0}}),
    "simplify-grid-overlay": Case("simplify", "bunny-clustering", {"simplify": {"show_grid": False}}, size=400),
    "simplify-lod-250": Case("simplify", "lod-250", {"simplify": {"lod": 120}}),
    "simplify-lod-1000": Case("simplify", "lod-1000", {"simplify": {"lod": 250}}),
    "simplify-lod-4000": Case("simplify", "lod-4000", {"simplify": {"lod": 1000}}),
    "simplify-beside": Case("simplify", "beside", {"simplify": {"original": "overlay"}}),
    "simplify-uv": Case("simplify", "spot-uv", {"simplify": {"attributes": "off"}}),
    # smoothing: the noisy bunny, each filter, curvature and an eigenvector through the colormap
    "smooth-noisy": Case("smooth", "noisy", {"smooth": {"noise": 0.5}}),
    "smooth-taubin": Case("smooth", "taubin", {"smooth": {"iterations": 3}}),
    "smooth-laplacian": Case("smooth", "laplacian", {"smooth": {"iterations": 80}}),
    "smooth-implicit": Case("smooth", "implicit-large-step", {"smooth": {"step": 0.5}}),
    # the same large step taken explicitly: it diverges (the stats say after how many iterations)
    "smooth-explicit": Case("smooth", "explicit-large-step", {"smooth": {"method": "implicit"}}),
    "smooth-spectral": Case("smooth", "spectral-50", {"smooth": {"eigenvectors": 8}}),
    "smooth-mean-curvature": Case("smooth", "mean-curvature", {"smooth": {"color": "gaussian-curvature"}}, size=400),
    "smooth-eigenvector": Case("smooth", "eigenvector-6", {"smooth": {"eigenvector": 2}}),
    # B-splines: de Boor's construction, open-uniform knots with the Bézier points, the NURBS
    # circle, the bicubic B-spline patch with its Bézier form
    "curve-bspline": Case("curve", "bspline", {"curve": {"degree": 2}}),
    "curve-bspline-open": Case("curve", "bspline-open", {"curve": {"knots": "uniform"}}),
    "curve-nurbs-circle": Case("curve", "nurbs-circle", {"curve": {"weights": ()}}),
    "patch-bspline": Case("patch", "bspline", {"patch": {"kind": "bezier"}}),
    "patch-twist": Case("patch", "twist", {"patch": {"twist": False}}),
    "subdivision-doo-sabin": Case("subdivision", "cube-doo-sabin", {"subdivision": {"level": 1}}),
    "simplify-edge-costs": Case("simplify", "bunny-edge-costs", {"simplify": {"method": "melax"}}, size=400),
    # surfaces of revolution and sweeps; Frenet and rotation-minimizing frames on the S-curve
    "revolve-vase": Case("revolve", "vase", {"revolve": {"segments": 12}}),
    "revolve-torus": Case("revolve", "torus", {"revolve": {"angle": 270.0}}),
    "revolve-sphere": Case("revolve", "sphere", {"revolve": {"samples": 5}}),
    "revolve-half-vase": Case("revolve", "half-vase", {"revolve": {"angle": 300.0}}),
    "revolve-goblet": Case("revolve", "goblet", {"revolve": {"curve_kind": "bezier"}}),
    "sweep-helix": Case("sweep", "helix", {"sweep": {"section": "circle"}}),
    "sweep-inflection-frenet": Case("sweep", "inflection-frenet", {"sweep": {"frames": "rmf"}}, size=400),
    "sweep-inflection-rmf": Case("sweep", "inflection-rmf", {"sweep": {"frames": "frenet"}}, size=400),
    "sweep-extrude-twist": Case("sweep", "extrude-twist", {"sweep": {"twist": 0.0}}),
    # deformation: each FFD preset with its lattice, each ARAP preset with its handles
    "deform-ffd-bend": Case("deform", "ffd-bend", {"deform": {"amount": -1.0}}),
    "deform-ffd-twist": Case("deform", "ffd-twist", {"deform": {"show_lattice": False}}),
    "deform-ffd-taper": Case("deform", "ffd-taper", {"deform": {"lattice": (2.0, 2.0, 2.0)}}),
    "deform-arap-bend": Case("deform", "arap-bend", {"deform": {"preset": "lift"}}),
    "deform-arap-twist": Case("deform", "arap-twist", {"deform": {"amount": 2.0}}),
    "deform-arap-regions": Case("deform", "arap-regions", {"deform": {"handles": "1453:0.1"}}),
    # implicit surfaces: sphere tracing and marching of each preset, a level-set slice
    "implicit-csg-classic": Case("implicit", "csg-classic", {"implicit": {"example": "rounded"}}),
    "implicit-csg-mesh": Case("implicit", "csg-classic-mesh", {"implicit": {"resolution": 16}}),
    "implicit-csg-dual-contouring": Case("implicit", "csg-dual-contouring", {"implicit": {"mesher": "tetrahedra"}}),
    "implicit-csg-slice": Case("implicit", "csg-slice", {"implicit": {"slice_offset": 0.6}}, size=400),
    "implicit-blend": Case("implicit", "blend", {"implicit": {"blend": 0.0}}),
    "implicit-blend-mesh": Case("implicit", "blend-mesh", {"implicit": {"blend": 0.0}}),
    "implicit-torus-mesh": Case("implicit", "torus-mesh", {"implicit": {"example": "blend"}}),
    "implicit-quartic": Case("implicit", "quartic", {"implicit": {"example": "torus"}}),
    "implicit-shadows": Case("implicit", "on-ground", {"implicit": {"shadows": 0.0}}),
    "implicit-ao": Case("implicit", "on-ground", {"implicit": {"ao": 0}}),  # the same picture, another twin
    # point sampling: uniform clumps, Poisson-disk and farthest-point spread
    "sampling-uniform": Case("sampling", "uniform", {"sampling": {"seed": 1}}),
    "sampling-poisson": Case("sampling", "poisson", {"sampling": {"count": 500}}),
    "sampling-farthest": Case("sampling", "farthest", {"sampling": {"method": "uniform"}}),
    "sampling-farthest-order": Case("sampling", "farthest-order", {"sampling": {"color": "density"}}, size=400),
    # scene graphs: each example, the bounds overlay by depth, a selected node, an edited joint
    "scenegraph-table": Case("scenegraph", "table", {"scenegraph": {"lamp_arm": 30.0}}),
    "scenegraph-bounds": Case("scenegraph", "table-bounds", {"scenegraph": {"bounds": "spheres"}}, size=400),
    "scenegraph-selected": Case("scenegraph", "table-selected", {"scenegraph": {"node": "top1Trans"}}, size=400),
    "scenegraph-edited": Case("scenegraph", "table-edited", {"scenegraph": {"edits": ""}}),
    "scenegraph-solar": Case("scenegraph", "solar", {"scenegraph": {"time": 20.0}}),
    "scenegraph-robot": Case("scenegraph", "robot", {"scenegraph": {"joints": (30.0, 40.0, 55.0, 25.0)}}),
    "scenegraph-forest-inside": Case("scenegraph", "forest-inside", {"scenegraph": {"trees": 5000}}),
    "resample-strip": Case("resample", "bunny-loop", {"resample": {"iterations": 3}}, size=400),
    "bunny-wireframe": Case("subdivision", "bunny-wireframe", {"display": {"wireframe": False}}),
    "spot-cage-cc-2": Case("subdivision", "spot-cage-cc", {"subdivision": {"level": 1}}),
    "octahedron-butterfly-2": Case("subdivision", "octahedron-butterfly", {"subdivision": {"scheme": "loop"}}),
    "octahedron-sqrt3-2": Case("subdivision", "octahedron-sqrt3", {"subdivision": {"level": 1}}),
    # the file's normals carried per corner (wedges): blub's flat facets stay flat; averaged per
    # vertex (the twin) they would shade smooth
    "simplify-file-normals": Case("simplify", "blub-file-normals", {"simplify": {"normals": "vertex"}}),
}
