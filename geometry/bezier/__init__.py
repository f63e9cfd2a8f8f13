"""Bézier curves and patches, the CPU reference (float64) for the curve and teapot shaders.

One concept per module:

- `curves`: Bernstein basis, Bernstein form and de Casteljau (all levels),
  hodograph, split, degree elevation; any degree, any dimension.
- `rational`: rational curves via homogeneous points, points at infinity,
  exact arcs and circles.
- `piecewise`: piecewise cubics with a C0 / G1 / C1 mode per joint and the editor rules.
- `bspline`: de Boor's algorithm; the uniform cubic B-spline as Bézier pieces.
- `patches`: tensor-product patches of any degree: point, ∂u, ∂v, twist, robust normal.
- `tessellate`: all patches of a batch at a tessellation level, as triangles.
- `bpt`: the BPT patch file reader.

Patch conventions: an (m + 1, n + 1, 3) grid in BPT file order (row-major),
u along a row (column index, degree n), v across rows (row index, degree m),
normal ∂u × ∂v (outward on the teapot).
"""

from .bpt import BPTError, parse_bpt, read_bpt
from .bspline import de_boor, uniform_cubic_to_bezier, uniform_knots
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

__all__ = [
    "BPTError",
    "MODES",
    "PatchFrame",
    "PatchTessellation",
    "PiecewiseCubic",
    "arc",
    "batch_faces",
    "bernstein",
    "circle",
    "corner_twists",
    "de_boor",
    "de_casteljau",
    "de_casteljau_point",
    "elevate",
    "evaluate",
    "evaluate_derivative",
    "grid_faces",
    "hodograph",
    "joint_continuity",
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
    "uniform_cubic_to_bezier",
    "uniform_knots",
]
