"""The numpy kernels of the signed distance functions: one per primitive and operator, each the
twin of the GLSL function of the same name in viewer/implicit_glsl.SDF_PRELUDE, with the same
formula (Quilez's distance functions, iquilezles.org; his polynomial smooth minimum).

Kernels take (N, 3) points, or a tuple of the 3 coordinate columns (how a node passes a permuted
axis without a copy), and work column by column.
"""

from __future__ import annotations

import numpy as np

def _length(q: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("ij,ij->i", q, q))


def _cols(p):
    """The x, y, z columns of (N, 3) points, or the 3 columns as given (a permuted axis: no copy).

    Kernels work column by column: numpy's reductions over a short last axis are slow."""
    return (p[:, 0], p[:, 1], p[:, 2]) if isinstance(p, np.ndarray) else p


def _hypot(a, b):
    return np.sqrt(a * a + b * b)  # np.hypot guards overflow we never meet, at twice the cost


def sd_sphere(p: np.ndarray, r: float) -> np.ndarray:
    """|p| − r. GLSL twin: sd_sphere."""
    x, y, z = _cols(p)
    return np.sqrt(x * x + y * y + z * z) - r


def sd_box(p: np.ndarray, b) -> np.ndarray:
    """Box of half-extents b: |max(q, 0)| + min(max_i q_i, 0), q = |p| − b. GLSL twin: sd_box."""
    qx, qy, qz = (np.abs(c) - bc for c, bc in zip(_cols(p), b))
    # outside: distance to the nearest point of the box; inside: the nearest face (negative)
    ox, oy, oz = np.maximum(qx, 0.0), np.maximum(qy, 0.0), np.maximum(qz, 0.0)
    return np.sqrt(ox * ox + oy * oy + oz * oz) + np.minimum(np.maximum(qx, np.maximum(qy, qz)), 0.0)


def sd_round_box(p: np.ndarray, b, r: float) -> np.ndarray:
    """Box of outer half-extents b with edges rounded by r: sd_box(p, b − r) − r. GLSL twin: sd_round_box."""
    # the Minkowski sum of the shrunk box and a ball of radius r is exactly offset by r
    return sd_box(p, [c - r for c in b]) - r


def sd_torus(p: np.ndarray, major: float, minor: float) -> np.ndarray:
    """Torus around the y axis: |(|p.xz| − R, p.y)| − r. GLSL twin: sd_torus."""
    x, y, z = _cols(p)
    return _hypot(_hypot(x, z) - major, y) - minor


def sd_cylinder(p: np.ndarray, r: float, h: float) -> np.ndarray:
    """Capped cylinder along y of radius r and half-height h. GLSL twin: sd_cylinder."""
    x, y, z = _cols(p)
    dx = _hypot(x, z) - r
    dy = np.abs(y) - h
    return np.minimum(np.maximum(dx, dy), 0.0) + _hypot(np.maximum(dx, 0.0), np.maximum(dy, 0.0))


def sd_capsule(p: np.ndarray, a, b, r: float) -> np.ndarray:
    """Segment a–b swept by a ball of radius r: distance to the segment − r. GLSL twin: sd_capsule."""
    a = np.asarray(a, dtype=np.float64)
    ba = np.asarray(b, dtype=np.float64) - a
    pa = p - a
    h = np.clip(pa @ ba / (ba @ ba), 0.0, 1.0)
    return _length(pa - h[:, None] * ba) - r


def sd_plane(p: np.ndarray, n, h: float) -> np.ndarray:
    """Half-space n·p ≤ h for a unit normal n: n·p − h. GLSL twin: sd_plane."""
    return p @ np.asarray(n, dtype=np.float64) - h


def sd_tanglecube(p: np.ndarray, s: float, c: float) -> np.ndarray:
    """Σ q_i⁴ − 5 q_i² + c with q = p / s: an algebraic quartic, NOT a distance. GLSL twin: sd_tanglecube."""
    total = np.full(len(p), float(c))
    for col in _cols(p):
        q2 = (col / s) ** 2
        total += q2 * q2 - 5.0 * q2
    return total


def op_union(a, b):
    """min(a, b). GLSL twin: op_union."""
    return np.minimum(a, b)


def op_intersection(a, b):
    """max(a, b). GLSL twin: op_intersection."""
    return np.maximum(a, b)


def op_difference(a, b):
    """max(a, −b): a with b carved out. GLSL twin: op_difference."""
    return np.maximum(a, -b)


def op_smooth_union(a, b, k: float):
    """Quilez's quadratic smooth minimum of radius k: min(a, b) − h² k / 4, h = max(k − |a − b|, 0) / k.

    Equals min where |a − b| ≥ k; at a = b it dips by k / 4. GLSL twin: op_smooth_union.
    """
    if k <= 0.0:  # the limit k → 0 is min; dividing by k would not be
        return np.minimum(a, b)
    h = np.maximum(k - np.abs(a - b), 0.0) / k
    return np.minimum(a, b) - h * h * k * 0.25


def op_smooth_intersection(a, b, k: float):
    """−smooth_union(−a, −b, k). GLSL twin: op_smooth_intersection."""
    return -op_smooth_union(-a, -b, k)


def op_smooth_difference(a, b, k: float):
    """smooth_intersection(a, −b, k). GLSL twin: op_smooth_difference."""
    return op_smooth_intersection(a, -b, k)
