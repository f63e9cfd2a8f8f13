"""Bounding boxes of SDF trees: a box that holds the inside {f < 0}, for choosing the grid that
polygonize and the slices sample (and a raymarcher's bounding volume)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import GeometryError
from .sdf import (Box, Capsule, Cylinder, Difference, Intersection, Node, Plane, Rotate, RoundBox, Scale,
                  SmoothDifference, SmoothIntersection, SmoothUnion, Sphere, Tanglecube, Torus, Translate, Union)


def bounds(node: Node) -> tuple[np.ndarray, np.ndarray]:
    """A box (lo, hi) holding the inside {f < 0}; ±inf where it is unbounded (a plane)."""
    inf = np.full(3, np.inf)
    if isinstance(node, Sphere):
        r = np.full(3, node.radius)
        return -r, r
    if isinstance(node, (Box, RoundBox)):
        b = np.array(node.half)
        return -b, b
    if isinstance(node, Torus):
        r = np.full(3, node.major + node.minor)
        r["xyz".index(node.axis)] = node.minor
        return -r, r
    if isinstance(node, Cylinder):
        r = np.full(3, node.radius)
        r["xyz".index(node.axis)] = node.half_height
        return -r, r
    if isinstance(node, Capsule):
        a, b = np.array(node.a), np.array(node.b)
        return np.minimum(a, b) - node.radius, np.maximum(a, b) + node.radius
    if isinstance(node, Plane):
        return -inf, inf
    if isinstance(node, Tanglecube):
        # one coordinate must satisfy q⁴ − 5q² ≤ −c + 2 · 6.25 (the other two at their minimum −6.25)
        m = 12.5 - node.c
        x2 = (5.0 + math.sqrt(max(25.0 + 4.0 * m, 0.0))) / 2.0
        r = np.full(3, math.sqrt(x2) * node.scale)
        return -r, r
    if isinstance(node, (Union, SmoothUnion)):
        boxes = [bounds(c) for c in node.children]
        grow = node.k / 4.0 if isinstance(node, SmoothUnion) else 0.0  # smin dips at most k / 4
        return np.min([b[0] for b in boxes], axis=0) - grow, np.max([b[1] for b in boxes], axis=0) + grow
    if isinstance(node, (Intersection, SmoothIntersection)):
        boxes = [bounds(c) for c in node.children]  # smax >= max: the inside only shrinks
        return np.max([b[0] for b in boxes], axis=0), np.min([b[1] for b in boxes], axis=0)
    if isinstance(node, (Difference, SmoothDifference)):
        return bounds(node.a)
    if isinstance(node, Translate):
        lo, hi = bounds(node.child)
        return lo + node.offset, hi + node.offset
    if isinstance(node, Scale):
        lo, hi = bounds(node.child)
        return lo * node.factor, hi * node.factor
    if isinstance(node, Rotate):
        lo, hi = bounds(node.child)
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
            return -inf, inf
        corners = np.array([[(lo, hi)[(k >> i) & 1][i] for i in range(3)] for k in range(8)])
        moved = corners @ node.matrix.T
        return moved.min(axis=0), moved.max(axis=0)
    raise GeometryError(f"no bounds for {type(node).__name__}")
