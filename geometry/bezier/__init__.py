"""Bézier curves and patches, the CPU reference (float64) for the curve and teapot shaders.

One concept per module:

- `curves`: Bernstein basis, Bernstein form and de Casteljau (all levels),
  hodograph, split, degree elevation; any degree, any dimension.
- `rational`: rational curves via homogeneous points, points at infinity,
  exact arcs and circles.
- `piecewise`: piecewise cubics with a C0 / G1 / C1 mode per joint and the editor rules.
- `bspline`: de Boor's algorithm and its construction, the Cox–de Boor basis; the uniform
  cubic B-spline as Bézier pieces. `bspline_knots`: knot vectors, domain, spans.
  `bspline_insert`: knot insertion (Boehm), any B-spline as Bézier pieces. `nurbs`: rational
  de Boor, the exact circle. `bspline_patch`: tensor-product B-spline patches, bicubic grids
  as Bézier patches.
- `patches`: tensor-product patches of any degree: point, ∂u, ∂v, twist, robust normal.
- `twist`: corner twist vectors from the control points and their parallelograms (b11 − P11).
- `tessellate`: all patches of a batch at a tessellation level, as triangles.
- `bpt`: the BPT patch file reader.

Patch conventions: an (m + 1, n + 1, 3) grid in BPT file order (row-major),
u along a row (column index, degree n), v across rows (row index, degree m),
normal ∂u × ∂v (outward on the teapot).
"""

from .bpt import BPTError, parse_bpt, read_bpt
from .bspline import (
    basis_functions,
    de_boor,
    de_boor_construction,
    uniform_cubic_to_bezier,
)
from .bspline_insert import bspline_to_bezier, insert_knot
from .bspline_knots import MAX_DEGREE, check_knots, domain, open_uniform_knots, uniform_knots
from .bspline_patch import (
    bspline_grid_to_bezier,
    bspline_patch_derivative,
    bspline_patch_normal,
    bspline_patch_point,
    bspline_patch_to_bezier,
)
from .curves import (
    bernstein,
    de_casteljau,
    de_casteljau_point,
    elevate,
    evaluate,
    evaluate_derivative,
    hodograph,
    split,
)
from .nurbs import nurbs_circle, nurbs_construction, nurbs_point
from .patches import PatchFrame, corner_twists, patch_derivative, patch_frame, patch_normal, patch_point
from .piecewise import MODES, PiecewiseCubic, joint_continuity
from .rational import (
    arc,
    circle,
    project,
    quarter_arc,
    rational_de_casteljau,
    rational_derivative,
    rational_evaluate,
    semicircle,
    to_homogeneous,
)
from .tessellate import PatchTessellation, batch_faces, grid_faces, stack_patches, tessellate
from .twist import CORNER_SIGNS, CORNER_UV, corner_cells, twist_deviations, twist_parallelograms, twists

__all__ = [
    "BPTError",
    "CORNER_SIGNS",
    "CORNER_UV",
    "MAX_DEGREE",
    "MODES",
    "PatchFrame",
    "PatchTessellation",
    "PiecewiseCubic",
    "arc",
    "basis_functions",
    "batch_faces",
    "bernstein",
    "bspline_grid_to_bezier",
    "bspline_patch_derivative",
    "bspline_patch_normal",
    "bspline_patch_point",
    "bspline_patch_to_bezier",
    "bspline_to_bezier",
    "check_knots",
    "circle",
    "corner_cells",
    "corner_twists",
    "de_boor",
    "de_boor_construction",
    "de_casteljau",
    "de_casteljau_point",
    "domain",
    "elevate",
    "evaluate",
    "evaluate_derivative",
    "grid_faces",
    "hodograph",
    "insert_knot",
    "joint_continuity",
    "nurbs_circle",
    "nurbs_construction",
    "nurbs_point",
    "open_uniform_knots",
    "parse_bpt",
    "patch_derivative",
    "patch_frame",
    "patch_normal",
    "patch_point",
    "project",
    "quarter_arc",
    "rational_de_casteljau",
    "rational_derivative",
    "rational_evaluate",
    "read_bpt",
    "semicircle",
    "split",
    "stack_patches",
    "tessellate",
    "to_homogeneous",
    "twist_deviations",
    "twist_parallelograms",
    "twists",
    "uniform_cubic_to_bezier",
    "uniform_knots",
]
