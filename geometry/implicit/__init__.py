"""Implicit surfaces: signed distance functions, CSG trees and their polygonization.

    kernels         the numpy formulas, one per primitive and operator (GLSL twins alike)
    sdf             primitives, CSG operators (min/max, smooth blends) and transforms as frozen
                    nodes; evaluate, gradient, lipschitz (Quilez's distance formulas; Hart 1996)
    bounding        a box holding a tree's inside
    grid            the sampling grid around a tree and f on it
    tree            to_dict / from_dict: a tree as JSON-able data, errors naming the path
    edit            the tree editor's edits on that data: wrap, add, remove, move, set a field
    examples        presets: csg-classic, blend, torus, quartic, ...
    marching_cubes  marching tetrahedra on a grid (Lorensen & Cline 1987, Kuhn's 6 tetrahedra
                    per cube): watertight, manifold, outward; polygonize(node, resolution)
    dual_contouring one QEF vertex a cell (Ju et al. 2002): sharp CSG edges and corners kept
    slices          f on a plane for the level-set view and its zero contour (marching squares)

The GLSL twin of every primitive and operator is in viewer/implicit_glsl.py.
"""

from __future__ import annotations

from .bounding import bounds
from .evaluate import evaluate, gradient, lipschitz
from .examples import EXAMPLES, example
from .grid import grid_points, padded_bounds, sample_grid
from .marching_cubes import marching_cubes, polygonize
from .sdf import (NODE_TYPES, PRIMITIVES, Box, Capsule, Cylinder, Difference, Intersection, Node, Plane,
                  Rotate, RoundBox, Scale, SmoothDifference, SmoothIntersection, SmoothUnion, Sphere,
                  Tanglecube, Torus, Translate, Union)
from .tree import from_dict, to_dict
from .slices import Slice, marching_squares, slice_values, zero_contour

__all__ = ["EXAMPLES", "NODE_TYPES", "PRIMITIVES", "Box", "Capsule", "Cylinder", "Difference", "Intersection",
           "Node", "Plane", "Rotate", "RoundBox", "Scale", "Slice", "SmoothDifference", "SmoothIntersection",
           "SmoothUnion", "Sphere", "Tanglecube", "Torus", "Translate", "Union", "bounds", "evaluate",
           "example", "from_dict", "gradient", "grid_points", "lipschitz", "marching_cubes", "marching_squares",
           "padded_bounds", "polygonize", "sample_grid", "slice_values", "to_dict", "zero_contour"]
