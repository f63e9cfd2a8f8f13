"""Preset trees for the implicit scene, built by `example(name, **params)`.

csg-classic is the picture of the Wikipedia article "Constructive solid geometry": a box
intersected with a sphere, minus three cylinders along x, y and z.
"""

from __future__ import annotations

from ..errors import GeometryError
from ..validate import choice, positive
from .sdf import (Box, Capsule, Cylinder, Difference, Intersection, Node, RoundBox, SmoothDifference,
                  SmoothUnion, Sphere, Tanglecube, Torus, Translate, Union)

EXAMPLES = ("csg-classic", "blend", "torus", "quartic", "capsule-blend", "rounded")

# default parameters of each example: what example() accepts
PARAMS = {
    "csg-classic": {"size": 1.0, "sphere": 1.3, "hole": 0.5},
    "blend": {"blend": 0.3},
    "torus": {"major": 1.0, "minor": 0.35},
    "quartic": {"scale": 0.5},
    "capsule-blend": {"blend": 0.2},
    "rounded": {"blend": 0.15},
}


def _csg_classic(size, sphere, hole):
    # half-extent `size` box ∩ sphere of radius `sphere`·size, minus cylinders of radius hole·size
    # reaching through the box
    solid = Intersection((Box((size, size, size)), Sphere(sphere * size)))
    r, h = hole * size, 1.5 * size
    drills = Union(tuple(Cylinder(r, h, axis) for axis in ("x", "y", "z")))
    return Difference(solid, drills)


def _blend(blend):
    return SmoothUnion((Translate(Sphere(0.6), (-0.55, 0.0, 0.0)),
                        Translate(Sphere(0.5), (0.5, 0.1, 0.0)),
                        Translate(Box((0.35, 0.35, 0.35)), (0.0, 0.6, 0.1))), blend)


def _capsule_blend(blend):
    return SmoothUnion((Capsule((-0.8, 0.0, 0.0), (0.8, 0.0, 0.0), 0.25),
                        Capsule((0.0, -0.8, 0.0), (0.0, 0.8, 0.0), 0.25),
                        Capsule((0.0, 0.0, -0.8), (0.0, 0.0, 0.8), 0.25)), blend)


def _rounded(blend):
    # a rounded cube hollowed by a sphere that breaks through its faces: a frame of genus 5
    return SmoothDifference(RoundBox((0.8, 0.8, 0.8), 0.2), Sphere(0.92), blend)


def example(name: str, **params) -> Node:
    """The preset tree `name` (one of EXAMPLES) with its PARAMS overridden by `params`."""
    choice(name, "implicit.example", EXAMPLES)
    values = dict(PARAMS[name])
    for key, v in params.items():
        if key not in values:
            raise GeometryError(f"example {name!r} has no parameter {key!r}: valid are {', '.join(values)}")
        values[key] = v
    if name == "csg-classic":
        return _csg_classic(positive(values["size"], "size"), positive(values["sphere"], "sphere"),
                            positive(values["hole"], "hole"))
    if name == "blend":
        return _blend(values["blend"])
    if name == "torus":
        return Torus(values["major"], values["minor"])
    if name == "quartic":
        return Tanglecube(values["scale"])
    if name == "capsule-blend":
        return _capsule_blend(values["blend"])
    return _rounded(values["blend"])
