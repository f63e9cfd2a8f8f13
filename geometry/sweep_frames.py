"""Moving frames along a sampled space curve: Frenet frames, rotation-minimizing frames, and twist.

A frame is the rows (T, N, B) of a 3 x 3 matrix, right-handed (B = T x N); `frames` arrays are
(K, 3, 3). The Frenet frame (do Carmo 1976, §1-5) takes N towards the centre of curvature:
it is undefined where the curvature vanishes and turns by 180° about T through an inflection
of a planar curve, where the centre of curvature changes sides. A rotation-minimizing frame
(RMF, Bishop 1975) turns as little as possible about T: its angular velocity has no tangent
component. It is computed by the double reflection method (Wang, Jüttler, Zheng & Liu 2008,
"Computation of rotation minimizing frames", ACM TOG 27(1)), fourth-order accurate: reflect
the frame in the bisector plane of x_i x_(i+1), then in the plane that takes the reflected
tangent onto t_(i+1).

Each step is a fixed rotation R_i = H2 H1 (a product of two reflections that depends on the
path only), so the frames are r_k = R_(k-1) ... R_0 r_0: a prefix product, computed here by a
Hillis–Steele scan in log2(K) batched 3 x 3 products instead of a loop over samples.
"""

from __future__ import annotations

import numpy as np

from .errors import GeometryError
from .validate import all_finite, float_array

# curvature times the path's size below this is "straight": the Frenet normal is undefined there
_STRAIGHT = 1e-9


def _as_vectors(a, name: str, k: int | None = None) -> np.ndarray:
    v = float_array(a, name, "a (K, 3) array")
    if v.ndim != 2 or v.shape[1] != 3 or (k is not None and len(v) != k):
        want = f"({k}, 3)" if k is not None else "(K, 3)"
        raise GeometryError(f"{name} must have shape {want}, got {v.shape}")
    return all_finite(v, name)


def _unit_tangents(d1: np.ndarray, name: str) -> np.ndarray:
    length = np.linalg.norm(d1, axis=1)
    if (length == 0).any():
        i = int(np.flatnonzero(length == 0)[0])
        raise GeometryError(f"{name}[{i}] is zero: the path has no direction at sample {i}")
    return d1 / length[:, None]


def _perpendicular(t: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to each unit t, from the axis least aligned with it."""
    helper = np.eye(3)[np.argmin(np.abs(t), axis=1)]
    n = np.cross(helper, t)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _project_normal(n: np.ndarray, t: np.ndarray) -> np.ndarray:
    """n made perpendicular to t and unit (Gram–Schmidt); a parallel n falls back to `_perpendicular`."""
    n = n - np.einsum("ij,ij->i", n, t)[:, None] * t
    length = np.linalg.norm(n, axis=1)
    bad = length < 1e-12
    if bad.any():
        n[bad], length[bad] = _perpendicular(t[bad]), 1.0
    return n / length[:, None]


def _assemble(t: np.ndarray, n: np.ndarray) -> np.ndarray:
    f = np.empty((len(t), 3, 3))
    f[:, 0], f[:, 1], f[:, 2] = t, n, np.cross(t, n)
    return f


def frames_frenet(points, d1, d2) -> np.ndarray:
    """(K, 3, 3) Frenet frames T = x'/|x'|, B = x' x x''/|x' x x''|, N = B x T.

    Where the curvature is zero (a straight piece, an inflection sample) the normal is
    undefined: it is carried over from the previous defined sample (the next one before the
    first), projected onto the normal plane; a path straight everywhere gets one arbitrary normal.
    """
    p = _as_vectors(points, "points")
    a = _as_vectors(d1, "d1", len(p))
    b = _as_vectors(d2, "d2", len(p))
    t = _unit_tangents(a, "d1")
    binormal = np.cross(a, b)
    size = max(float(np.ptp(p, axis=0).max()), 1e-300)
    speed = np.linalg.norm(a, axis=1)
    curvature = np.linalg.norm(binormal, axis=1) / speed**3
    defined = curvature * size > _STRAIGHT
    n = np.cross(binormal, a)  # (x' x x'') x x' points to the centre of curvature
    if not defined.any():
        return _assemble(t, _project_normal(np.repeat(_perpendicular(t[:1]), len(t), axis=0), t))
    if not defined.all():
        idx = np.where(defined, np.arange(len(t)), -1)
        idx = np.maximum.accumulate(idx)
        idx[idx < 0] = int(np.flatnonzero(defined)[0])
        n = n[idx]
    return _assemble(t, _project_normal(n, t))


def _reflections(points: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(K - 1, 3, 3) the double reflection R_i = H2 H1 taking frame i to frame i + 1."""
    v1 = np.diff(points, axis=0)
    c1 = np.einsum("ij,ij->i", v1, v1)
    eye = np.eye(3)
    # H1: reflection in the plane bisecting x_i x_(i+1); a repeated point reflects nothing
    s1 = np.where(c1 > 0, 2.0 / np.where(c1 > 0, c1, 1.0), 0.0)
    h1 = eye - s1[:, None, None] * v1[:, :, None] * v1[:, None, :]
    t_left = np.einsum("kij,kj->ki", h1, t[:-1])
    v2 = t[1:] - t_left
    c2 = np.einsum("ij,ij->i", v2, v2)
    # H2: the reflection taking the reflected tangent onto t_(i+1); none when they already agree
    s2 = np.where(c2 > 1e-30, 2.0 / np.where(c2 > 1e-30, c2, 1.0), 0.0)
    h2 = eye - s2[:, None, None] * v2[:, :, None] * v2[:, None, :]
    return h2 @ h1


def _prefix_products(r: np.ndarray) -> np.ndarray:
    """M_k = R_(k-1) ... R_0 for k = 0..len(r), M_0 = I: Hillis & Steele 1986 inclusive scan."""
    m = np.concatenate([np.eye(3)[None], r])
    d = 1
    while d < len(m):
        m[d:] = m[d:] @ m[:-d]  # the right side is evaluated before the assignment
        d *= 2
    return m


def frames_rmf(points, tangents, first_normal=None) -> np.ndarray:
    """(K, 3, 3) rotation-minimizing frames by double reflection (Wang et al. 2008, see module).

    first_normal: the frame's N at the first sample (projected onto its normal plane); default
    an arbitrary perpendicular. The scan's rounding is removed by one Gram–Schmidt per frame.
    """
    p = _as_vectors(points, "points")
    t = _unit_tangents(_as_vectors(tangents, "tangents", len(p)), "tangents")
    if first_normal is None:
        r0 = _perpendicular(t[:1])[0]
    else:
        r0 = _project_normal(float_array(first_normal, "first_normal").reshape(1, 3), t[:1])[0]
    if len(p) == 1:
        return _assemble(t, r0[None])
    m = _prefix_products(_reflections(p, t))
    return _assemble(t, _project_normal(m @ r0, t))


def frame_twist(frames) -> np.ndarray:
    """(K,) radians: each frame's rotation about its tangent relative to the previous frame
    carried along by the smallest rotation taking T_(i-1) to T_i (the rotation about
    T_(i-1) x T_i, Rodrigues' formula; first entry 0). Zero for an ideal RMF; the torsion
    times the step for Frenet frames, and about ±π across a planar curve's inflection.
    """
    f = float_array(frames, "frames", "a (K, 3, 3) array")
    if f.ndim != 3 or f.shape[1:] != (3, 3):
        raise GeometryError(f"frames must have shape (K, 3, 3), got {f.shape}")
    t0, t1, n0, n1 = f[:-1, 0], f[1:, 0], f[:-1, 1], f[1:, 1]
    axis = np.cross(t0, t1)
    c = np.einsum("ij,ij->i", t0, t1)
    # R v = c v + a x v + (a . v) a / (1 + c), a = t0 x t1: the rotation by angle(t0, t1) about a
    carried = (c[:, None] * n0 + np.cross(axis, n0)
               + (np.einsum("ij,ij->i", axis, n0) / np.maximum(1.0 + c, 1e-300))[:, None] * axis)
    angle = np.arctan2(np.einsum("ij,ij->i", np.cross(carried, n1), t1), np.einsum("ij,ij->i", carried, n1))
    return np.concatenate([[0.0], angle])
