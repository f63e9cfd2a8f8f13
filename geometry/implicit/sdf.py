"""Signed distance functions as data: primitives, CSG operators and transforms as frozen nodes.

A surface is the zero set of f: R³ → R with f < 0 inside. A CSG tree is nested nodes, evaluated
on (N, 3) points by `evaluate` (numpy, float64) and compiled to GLSL by viewer/implicit_glsl.py;
each numpy kernel `sd_*` / `op_*` (kernels.py) names its GLSL twin in SDF_PRELUDE, same formula.

- Primitive distances are Quilez's closed forms ("distance functions", iquilezles.org): exact
  Euclidean distances where `exact` is set. An exact SDF has |∇f| = 1 off the medial axis.
- Union / intersection / difference are min / max / max(a, −b) (Ricci 1973). The result is a
  1-Lipschitz bound on the distance rather than the distance itself (exact outside a union).
- Smooth blends replace min by Quilez's polynomial smooth minimum of radius k, in the tradition of
  Ricci's 1973 blending operators and Wyvill, McPheeters & Wyvill 1986 "soft objects".
- 1-Lipschitz is what sphere tracing needs (Hart 1996, "Sphere tracing"): a step of |f| never
  crosses the surface. The algebraic `Tanglecube` is not a distance (`lipschitz` is None): trace
  it with steps of f / |∇f| or a bounded step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from ..errors import GeometryError
from ..validate import number, positive
from .kernels import (op_difference, op_intersection, op_smooth_difference, op_smooth_intersection,  # noqa: F401
                      op_smooth_union, op_union, sd_box, sd_capsule, sd_cylinder, sd_plane, sd_round_box,
                      sd_sphere, sd_tanglecube, sd_torus)

AXES = ("x", "y", "z")
# the permutation that brings an axis into the y slot, as the GLSL swizzle does (p.yxz, p, p.xzy)
_TO_Y = {"x": (1, 0, 2), "y": (0, 1, 2), "z": (0, 2, 1)}
AXIS_SWIZZLE = {"x": "yxz", "y": "xyz", "z": "xzy"}  # the same, as GLSL swizzles


# ---------------------------------------------------------------------------------------------
# field checks shared by the constructors and from_dict (tree.py), so both say the same thing

def _vec3(value, name: str, positive_entries: bool = False) -> tuple:
    try:
        items = tuple(value)
    except TypeError:
        items = ()
    if isinstance(value, (str, bytes)) or len(items) != 3:
        raise GeometryError(f"{name} must be a list of 3 numbers, got {value!r}")
    check = positive if positive_entries else number
    return tuple(check(v, f"{name}[{i}]") for i, v in enumerate(items))


def check_field(kind: str, value, name: str):
    """`value` converted for a field of `kind`, or GeometryError naming `name` and what is valid."""
    if kind == "positive":
        return positive(value, name)
    if kind == "number":
        return number(value, name)
    if kind == "nonnegative":
        v = number(value, name)
        if v < 0:
            raise GeometryError(f"{name} must be a number >= 0, got {value!r}")
        return v
    if kind == "vec3":
        return _vec3(value, name)
    if kind == "positive3":
        return _vec3(value, name, positive_entries=True)
    if kind == "axis":
        if value not in AXES:
            raise GeometryError(f"{name} must be one of 'x', 'y', 'z', got {value!r}")
        return value
    if kind == "node":
        if not isinstance(value, Node):
            raise GeometryError(f"{name} must be an SDF node, got {type(value).__name__}")
        return value
    if kind == "nodes":
        items = tuple(value) if isinstance(value, (list, tuple)) else None
        if not items or len(items) < 2:
            raise GeometryError(f"{name} must be a list of at least 2 SDF nodes, got {value!r}")
        return tuple(check_field("node", c, f"{name}[{i}]") for i, c in enumerate(items))
    raise AssertionError(kind)


class Node:
    """Base of every SDF node: `kinds` maps each field to its check in `check_field`."""

    kinds: ClassVar[dict] = {}
    exact: ClassVar[bool] = False  # the value is the Euclidean signed distance
    type_name: ClassVar[str] = ""

    def __post_init__(self):
        for f in fields(self):
            v = check_field(self.kinds[f.name], getattr(self, f.name), f"{type(self).__name__}.{f.name}")
            object.__setattr__(self, f.name, v)
        self._check(type(self).__name__)

    def _check(self, path: str) -> None:
        """Constraints between fields (none by default); messages start with `path`."""

    def eval(self, p: np.ndarray) -> np.ndarray:
        raise NotImplementedError


# ---------------------------------------------------------------------------------------------
# primitives (centred at the origin; place them with Translate / Rotate / Scale)

@dataclass(frozen=True)
class Sphere(Node):
    radius: float = 1.0
    kinds: ClassVar[dict] = {"radius": "positive"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "sphere"

    def eval(self, p):
        return sd_sphere(p, self.radius)


@dataclass(frozen=True)
class Box(Node):
    half: tuple = (1.0, 1.0, 1.0)
    kinds: ClassVar[dict] = {"half": "positive3"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "box"

    def eval(self, p):
        return sd_box(p, self.half)


@dataclass(frozen=True)
class RoundBox(Node):
    half: tuple = (1.0, 1.0, 1.0)
    radius: float = 0.2
    kinds: ClassVar[dict] = {"half": "positive3", "radius": "nonnegative"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "round_box"

    def _check(self, path):
        if self.radius > min(self.half):
            raise GeometryError(f"{path}.radius = {self.radius} must be <= the smallest half-extent "
                                f"{min(self.half)} (the rounding cannot exceed the box)")

    def eval(self, p):
        return sd_round_box(p, self.half, self.radius)


@dataclass(frozen=True)
class Torus(Node):
    major: float = 1.0
    minor: float = 0.25
    axis: str = "y"
    kinds: ClassVar[dict] = {"major": "positive", "minor": "positive", "axis": "axis"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "torus"

    def eval(self, p):
        return sd_torus(tuple(p[:, i] for i in _TO_Y[self.axis]), self.major, self.minor)


@dataclass(frozen=True)
class Cylinder(Node):
    radius: float = 0.5
    half_height: float = 1.0
    axis: str = "y"
    kinds: ClassVar[dict] = {"radius": "positive", "half_height": "positive", "axis": "axis"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "cylinder"

    def eval(self, p):
        return sd_cylinder(tuple(p[:, i] for i in _TO_Y[self.axis]), self.radius, self.half_height)


@dataclass(frozen=True)
class Capsule(Node):
    a: tuple = (0.0, -0.5, 0.0)
    b: tuple = (0.0, 0.5, 0.0)
    radius: float = 0.3
    kinds: ClassVar[dict] = {"a": "vec3", "b": "vec3", "radius": "positive"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "capsule"

    def _check(self, path):
        if self.a == self.b:  # the projection onto the segment divides by |b − a|²
            raise GeometryError(f"{path}: a and b must differ (use a sphere for a point), got {self.a}")

    def eval(self, p):
        return sd_capsule(p, self.a, self.b, self.radius)


@dataclass(frozen=True)
class Plane(Node):
    normal: tuple = (0.0, 1.0, 0.0)
    offset: float = 0.0
    kinds: ClassVar[dict] = {"normal": "vec3", "offset": "number"}
    exact: ClassVar[bool] = True
    type_name: ClassVar[str] = "plane"

    def _check(self, path):
        if math.hypot(*self.normal) < 1e-12:
            raise GeometryError(f"{path}.normal must be a nonzero vector, got {self.normal}")

    @property
    def unit_normal(self) -> tuple:
        n = math.hypot(*self.normal)
        return tuple(c / n for c in self.normal)

    def eval(self, p):
        return sd_plane(p, self.unit_normal, self.offset)


@dataclass(frozen=True)
class Tanglecube(Node):
    """x⁴ − 5x² + y⁴ − 5y² + z⁴ − 5z² + c = 0 at p / scale (c = 11.8: the classic tanglecube, genus 5)."""

    scale: float = 1.0
    c: float = 11.8
    kinds: ClassVar[dict] = {"scale": "positive", "c": "number"}
    exact: ClassVar[bool] = False
    type_name: ClassVar[str] = "tanglecube"

    def eval(self, p):
        return sd_tanglecube(p, self.scale, self.c)


# ---------------------------------------------------------------------------------------------
# operators

@dataclass(frozen=True)
class Union(Node):
    children: tuple = ()
    kinds: ClassVar[dict] = {"children": "nodes"}
    type_name: ClassVar[str] = "union"

    def eval(self, p):
        return _fold(op_union, self.children, p)


@dataclass(frozen=True)
class Intersection(Node):
    children: tuple = ()
    kinds: ClassVar[dict] = {"children": "nodes"}
    type_name: ClassVar[str] = "intersection"

    def eval(self, p):
        return _fold(op_intersection, self.children, p)


@dataclass(frozen=True)
class Difference(Node):
    """`a` minus `b`."""

    a: Node = None
    b: Node = None
    kinds: ClassVar[dict] = {"a": "node", "b": "node"}
    type_name: ClassVar[str] = "difference"

    def eval(self, p):
        return op_difference(self.a.eval(p), self.b.eval(p))


@dataclass(frozen=True)
class SmoothUnion(Node):
    """Children blended left to right with the polynomial smooth minimum of radius k."""

    children: tuple = ()
    k: float = 0.25
    kinds: ClassVar[dict] = {"children": "nodes", "k": "nonnegative"}
    type_name: ClassVar[str] = "smooth_union"

    def eval(self, p):
        return _fold(lambda a, b: op_smooth_union(a, b, self.k), self.children, p)


@dataclass(frozen=True)
class SmoothIntersection(Node):
    children: tuple = ()
    k: float = 0.25
    kinds: ClassVar[dict] = {"children": "nodes", "k": "nonnegative"}
    type_name: ClassVar[str] = "smooth_intersection"

    def eval(self, p):
        return _fold(lambda a, b: op_smooth_intersection(a, b, self.k), self.children, p)


@dataclass(frozen=True)
class SmoothDifference(Node):
    a: Node = None
    b: Node = None
    k: float = 0.25
    kinds: ClassVar[dict] = {"a": "node", "b": "node", "k": "nonnegative"}
    type_name: ClassVar[str] = "smooth_difference"

    def eval(self, p):
        return op_smooth_difference(self.a.eval(p), self.b.eval(p), self.k)


def _fold(op, children, p):
    d = children[0].eval(p)
    for c in children[1:]:
        d = op(d, c.eval(p))
    return d


# ---------------------------------------------------------------------------------------------
# transforms: the child is evaluated at the inverse-transformed point

@dataclass(frozen=True)
class Translate(Node):
    child: Node = None
    offset: tuple = (0.0, 0.0, 0.0)
    kinds: ClassVar[dict] = {"child": "node", "offset": "vec3"}
    type_name: ClassVar[str] = "translate"

    def eval(self, p):
        return self.child.eval(p - np.asarray(self.offset))


def rotation_matrix(axis, degrees: float) -> np.ndarray:
    """Rodrigues' rotation by `degrees` about `axis` (right-hand rule), as a 3×3 matrix."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    t = math.radians(degrees)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(t) * k + (1.0 - math.cos(t)) * (k @ k)


@dataclass(frozen=True)
class Rotate(Node):
    """The child rotated by `degrees` about `axis` through the origin (degrees: what a panel shows)."""

    child: Node = None
    axis: tuple = (0.0, 0.0, 1.0)
    degrees: float = 0.0
    kinds: ClassVar[dict] = {"child": "node", "axis": "vec3", "degrees": "number"}
    type_name: ClassVar[str] = "rotate"

    def _check(self, path):
        if math.hypot(*self.axis) < 1e-12:
            raise GeometryError(f"{path}.axis must be a nonzero vector, got {self.axis}")

    @property
    def matrix(self) -> np.ndarray:
        return rotation_matrix(self.axis, self.degrees)

    def eval(self, p):
        # rows are points: R^T p for each is p @ R
        return self.child.eval(p @ self.matrix)


@dataclass(frozen=True)
class Scale(Node):
    """Uniform scale by `factor`: s · f(p / s), so a distance stays a distance."""

    child: Node = None
    factor: float = 1.0
    kinds: ClassVar[dict] = {"child": "node", "factor": "positive"}
    type_name: ClassVar[str] = "scale"

    def eval(self, p):
        return self.factor * self.child.eval(p / self.factor)


NODE_TYPES = {cls.type_name: cls for cls in (Sphere, Box, RoundBox, Torus, Cylinder, Capsule, Plane, Tanglecube,
                                              Union, Intersection, Difference, SmoothUnion, SmoothIntersection,
                                              SmoothDifference, Translate, Rotate, Scale)}
PRIMITIVES = ("sphere", "box", "round_box", "torus", "cylinder", "capsule", "plane", "tanglecube")
