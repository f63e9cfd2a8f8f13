"""The scene registry: `tessera scenes` lists what is registered here, in this order."""

from __future__ import annotations

from viewer.errors import SettingsError
from viewer.params import listed, shown
from viewer.scenes.base import Draw, Scene, SceneGeometry
from viewer.scenes.curve import CurveScene
from viewer.scenes.deform import DeformScene
from viewer.scenes.implicit import ImplicitScene
from viewer.scenes.patches import PatchScene, TeapotScene
from viewer.scenes.resample import ResampleScene
from viewer.scenes.revolve import RevolveScene
from viewer.scenes.sampling import SamplingScene
from viewer.scenes.scenegraph import SceneGraphScene
from viewer.scenes.shapes import ShapesScene
from viewer.scenes.simplify import SimplifyScene
from viewer.scenes.smooth import SmoothScene
from viewer.scenes.sphere import SphereScene
from viewer.scenes.subdivision import SubdivisionScene
from viewer.scenes.sweep import SweepScene
from viewer.scenes.terrain import TerrainScene

SCENES: dict[str, type[Scene]] = {
    cls.name: cls for cls in (ShapesScene, SphereScene, CurveScene, TeapotScene, PatchScene, SubdivisionScene, TerrainScene,
                              SimplifyScene, ResampleScene, SmoothScene, SceneGraphScene, RevolveScene,
                              SweepScene, DeformScene, ImplicitScene, SamplingScene)
}


def scene_names() -> list[str]:
    return list(SCENES)


def get_scene(name: str) -> type[Scene]:
    try:
        return SCENES[name]
    except KeyError:
        raise SettingsError(f"unknown scene {shown(name)}; valid scenes: {listed(list(SCENES), name)}") from None


__all__ = ["Draw", "Scene", "SceneGeometry", "SCENES", "get_scene", "scene_names"]
