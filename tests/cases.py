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
    "sphere-normal-vectors": Case("sphere", {"sphere": SPHERE_COARSE, "display": {"normal_vectors": True, "normal_length": 0.2}},
                                  twin={"display": {"normal_vectors": False}}),
}
