"""Golden-image cases: a scene plus overrides, and a `twin` that changes one setting.

Every golden is paired with its twin: rendering the twin must NOT match the golden, which shows
that the comparison can see the setting the golden is about.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from viewer.settings import Settings

SIZE = 256
SAMPLES = 4


@dataclass(frozen=True)
class Case:
    scene: str
    overrides: dict = field(default_factory=dict)
    twin: dict = field(default_factory=dict)  # merged over overrides

    def settings(self, extra: dict | None = None) -> Settings:
        s = Settings.default(self.scene).with_values("render", width=SIZE, height=SIZE, samples=SAMPLES)
        merged = {sec: dict(vals) for sec, vals in self.overrides.items()}
        for sec, vals in (extra or {}).items():
            merged.setdefault(sec, {}).update(vals)
        for section, values in merged.items():
            s = s.with_values(section, **values)
        return s

    def twin_settings(self) -> Settings:
        return self.settings(self.twin)


SPHERE_COARSE = {"latitudes": 8, "longitudes": 16}
TERRAIN_VIEW = {"elevation": 35.0, "distance": 0.8}
PIECEWISE = ((-2.0, 0.0), (-1.6, 1.0), (-0.8, 1.0), (-0.4, 0.0), (0.0, -1.0), (0.8, -1.0), (1.2, 0.0),
             (1.6, 1.0), (2.2, 0.6), (2.4, -0.4))

CASES = {
    "tetrahedron": Case("shapes", {"shapes": {"shape": "tetrahedron"}, "camera": {"azimuth": -90.0, "elevation": 50.0}},
                        twin={"shapes": {"normals": "vertex"}}),
    "cube-facet": Case("shapes", {"shapes": {"shape": "cube", "normals": "facet"}},
                       twin={"shapes": {"normals": "vertex"}}),
    "icosahedron": Case("shapes", {"shapes": {"shape": "icosahedron", "normals": "facet"}},
                        twin={"shapes": {"shape": "octahedron"}}),
    "icosahedron-wireframe": Case("shapes", {"shapes": {"shape": "icosahedron"}, "display": {"wireframe": True}},
                                  twin={"display": {"wireframe": False}}),
    "sphere-strip-colors": Case("sphere", {"sphere": SPHERE_COARSE, "display": {"strip_colors": True}},
                                twin={"sphere": {"latitudes": 9}}),
    "sphere-list-colors": Case("sphere", {"sphere": {**SPHERE_COARSE, "layout": "list"}, "display": {"strip_colors": True}},
                               twin={"display": {"strip_colors": False}}),
    "sphere-facet": Case("sphere", {"sphere": {**SPHERE_COARSE, "normals": "facet"}}, twin={"sphere": {"normals": "vertex"}}),
    "sphere-vertex": Case("sphere", {"sphere": {**SPHERE_COARSE, "normals": "vertex"}}, twin={"sphere": {"normals": "facet"}}),
    "sphere-wireframe": Case("sphere", {"sphere": SPHERE_COARSE, "display": {"wireframe": True}},
                             twin={"sphere": {"longitudes": 17}}),
    "teapot-level-2": Case("teapot", {"teapot": {"tess_level": 2}}, twin={"teapot": {"tess_level": 8}}),
    "teapot-level-8": Case("teapot", {"teapot": {"tess_level": 8}}, twin={"teapot": {"tess_level": 2}}),
    "teapot-level-32": Case("teapot", {"teapot": {"tess_level": 32}}, twin={"teapot": {"tess_level": 3}}),
    "teapot-facet": Case("teapot", {"teapot": {"tess_level": 3, "normals": "facet"}},
                         twin={"teapot": {"normals": "vertex"}}),
    "teapot-control-net": Case("teapot", {"teapot": {"tess_level": 10, "control_net": True}},
                               twin={"teapot": {"control_net": False}}),
    "teapot-isolines": Case("teapot", {"teapot": {"tess_level": 10, "isolines": 5}}, twin={"teapot": {"isolines": 0}}),
    "patch": Case("patch", {}, twin={"patch": {"control_net": False}}),
    "curve-construction": Case("curve", {"curve": {"t": 0.5}}, twin={"curve": {"t": 0.3}}),
    "curve-few-samples": Case("curve", {"curve": {"samples": 4, "sample_points": True, "construction": False}},
                              twin={"curve": {"samples": 64}}),
    "curve-piecewise": Case("curve", {"curve": {"kind": "piecewise", "points": PIECEWISE, "t": 0.45}},
                            twin={"curve": {"t": 0.8}}),
    "curve-circle": Case("curve", {"curve": {"kind": "rational", "preset": "circle", "construction": False}},
                         twin={"curve": {"preset": "circle-2"}}),
    "terrain-fbm": Case("terrain", {"terrain": {"algorithm": "fbm"}, "camera": TERRAIN_VIEW},
                        twin={"terrain": {"seed": 2}}),
    "terrain-ridged": Case("terrain", {"terrain": {"algorithm": "ridged", "height": 0.45}, "camera": TERRAIN_VIEW},
                           twin={"terrain": {"seed": 2}}),
    "terrain-diamond-square": Case("terrain", {"terrain": {"algorithm": "diamond-square"}, "camera": TERRAIN_VIEW},
                                   twin={"terrain": {"seed": 2}}),
    "terrain-square-square": Case("terrain", {"terrain": {"algorithm": "square-square"}, "camera": TERRAIN_VIEW},
                                  twin={"terrain": {"seed": 2}}),
    "terrain-facet": Case("terrain", {"terrain": {"size": 5, "normals": "facet"}, "camera": TERRAIN_VIEW},
                          twin={"terrain": {"normals": "vertex"}}),
    "terrain-no-water": Case("terrain", {"terrain": {"water": False}, "camera": TERRAIN_VIEW},
                             twin={"terrain": {"water": True}}),
    "terrain-profile": Case("terrain", {"terrain": {"view": "profile", "size": 7}}, twin={"terrain": {"roughness": 0.3}}),
    **{f"cube-cc-{k}": Case("subdivision", {"subdivision": {"mesh": "cube", "scheme": "catmull-clark", "level": k,
                                                              "edges": True}},
                            twin={"subdivision": {"level": k + 1}}) for k in range(4)},
    "icosahedron-loop-2": Case("subdivision", {"subdivision": {"mesh": "icosahedron", "scheme": "loop", "level": 2}},
                               twin={"subdivision": {"level": 1}}),
    "bunny-loop-1": Case("subdivision", {"subdivision": {"mesh": "bunny", "scheme": "loop", "level": 1, "cage": False}},
                         twin={"subdivision": {"scheme": "midpoint"}}),
    "spot-cage-cc-2": Case("subdivision", {"subdivision": {"mesh": "spot_cage", "scheme": "catmull-clark", "level": 2}},
                           twin={"subdivision": {"level": 1}}),
    "octahedron-butterfly-2": Case("subdivision", {"subdivision": {"mesh": "octahedron", "scheme": "butterfly",
                                                                   "level": 2, "edges": True}},
                                   twin={"subdivision": {"scheme": "loop"}}),
    "octahedron-sqrt3-2": Case("subdivision", {"subdivision": {"mesh": "octahedron", "scheme": "sqrt3", "level": 2,
                                                               "edges": True}},
                               twin={"subdivision": {"level": 1}}),
    "sphere-normal-vectors": Case("sphere", {"sphere": SPHERE_COARSE, "display": {"normal_vectors": True, "normal_length": 0.2}},
                                  twin={"display": {"normal_vectors": False}}),
}
