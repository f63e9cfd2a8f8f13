"""Surfaces of revolution: a profile (r(t), z(t)) in a half plane rotated about an axis.

S(t, φ) = (r(t) cos φ, r(t) sin φ, z(t)) (do Carmo 1976, §2-3, surfaces of revolution). The
normal is exact from the profile's derivative: ∂φ × ∂t = r (z' cos φ, z' sin φ, −r'), so
n = (z' cos φ, z' sin φ, −r') / |(r', z')|, the profile's 2D normal (z', −r') turned about the
axis. The outside is on the right of the profile's direction in the (r, z) half plane: a
profile that runs counter-clockwise around the solid (the sphere from south to north pole, the
torus' circle counter-clockwise) gives outward normals and counter-clockwise faces.

Layout. One ring of vertices per profile sample, one GL_TRIANGLE_STRIP per band between
consecutive samples (as the UV sphere's latitude bands, `primitives.uv_sphere`), and a
GL_TRIANGLE_FAN where the band ends on the axis (r = 0: a pole, one vertex). Strips follow the
rings rather than the meridians because a ring band is where "strip colors" show the profile's
sampling, and because the fans at the poles then close bands of the same kind; the strip order
itself is `grid.grid_strips`' (the one owner of grid strips), read through an index table that
wraps the seam and collapses pole rows; it depends on the counts alone and is kept per size, so
a slider that moves the angle (below 360°) or reshapes the profile only recomputes positions
and normals. For a full turn the seam vertices are shared (no duplicate): the exact normal at
φ = 2π is the one at φ = 0 and the mesh has no texture coordinates, so sharing costs nothing
and leaves the surface closed for `meshcheck`. A closed profile (first sample equal to the
last, the torus' circle) wraps the same way.

With K profile samples (K − 1 after dropping a closed profile's repeated end), P of them on
the axis (0, 1 or 2: only the ends may touch it), n segments, and C = n columns for 360°
(n + 1 for a partial angle, which leaves the mesh open):
    V = (K − P) C + P,
    F = 2 n (number of strips) + n P,
with K − 1 bands for an open profile (K − 1 − P strips, P fans) and K bands, all strips, for a
closed one. `revolve_counts` gives these numbers.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .bezier.bspline import de_boor
from .bezier.rational import circle, quarter_arc, rational_derivative, rational_evaluate
from .errors import GeometryError
from .grid import grid_strips
from .mesh import StripFanMesh
from .validate import choice, float_array, integer, number, positive

PROFILES = ("vase", "torus", "sphere", "terrain")
AXES = ("x", "y", "z")
MAX_SEGMENTS = 4096
MAX_SAMPLES = 8192
# Relative to the profile's size: a radius this small is on the axis (a pole), and end points
# this close make the profile closed. Well above rounding (1e-16), far below any sampling step.
_TOL = 1e-12
# world coordinates from the local frame (X, Y, Z = along the axis); cyclic, so orientation-preserving
_AXIS_ORDER = {"x": [2, 0, 1], "y": [1, 2, 0], "z": [0, 1, 2]}


# ---------------------------------------------------------------- profiles


def _vase_control() -> np.ndarray:
    """De Boor points of the vase (r, z): a flat foot from the axis, a belly, a neck and a lip."""
    return np.array([(0.0, 0.0), (0.35, 0.0), (0.62, 0.06), (0.78, 0.42), (0.62, 0.9),
                     (0.30, 1.18), (0.28, 1.42), (0.44, 1.62), (0.52, 1.70)])


def _open_uniform(n_control: int, degree: int) -> np.ndarray:
    """Clamped knots (p + 1 equal knots at each end, uniform inside): the curve ends at the end points."""
    inner = np.arange(1, n_control - degree, dtype=np.float64)
    return np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, float(n_control - degree))])


def _bspline_with_derivative(control: np.ndarray, degree: int, samples: int):
    """Points and first derivatives of a clamped B-spline (de Boor 1972); the derivative is the
    degree p − 1 B-spline on the inner knots with points p (d_(i+1) − d_i) / (u_(i+p+1) − u_(i+1))
    (Piegl & Tiller, The NURBS Book, eq. 3.4)."""
    u = _open_uniform(len(control), degree)
    t = np.linspace(u[degree], u[len(control)], samples)
    d = degree * np.diff(control, axis=0) / (u[degree + 1:-1] - u[1:len(control)])[:, None]
    return de_boor(control, u, degree, t), de_boor(d, u[1:-1], degree - 1, t)


def _vase(samples: int, scale: float = 1.0):
    points, tangents = _bspline_with_derivative(_vase_control(), 3, samples)
    return points * scale, tangents * scale


def _torus(samples: int, major: float = 1.0, minor: float = 0.35):
    """The tube's circle as four rational quadratic arcs (w = √2/2, Piegl & Tiller ch. 7) centred
    at (R, 0): revolved, an exact torus. K − 1 is rounded to a multiple of 4; the last sample
    repeats the first, so `revolve` closes the profile."""
    R, a = positive(major, "major"), positive(minor, "minor")
    if a >= R:
        raise GeometryError(f"minor = {a!r} must be smaller than major = {R!r}: the tube would cross the axis")
    per_arc = max(1, round((samples - 1) / 4))
    t = np.linspace(0.0, 1.0, per_arc + 1)[:-1]
    arcs = circle(a, (R, 0.0), arcs=4)
    pts = [rational_evaluate(b, w, t) for b, w in arcs]
    tan = [rational_derivative(b, w, t) for b, w in arcs]
    first = arcs[0]
    return (np.concatenate(pts + [rational_evaluate(*first, 0.0)[None]]),
            np.concatenate(tan + [rational_derivative(*first, 0.0)[None]]))


def _sphere(samples: int, radius: float = 1.0):
    """A semicircle from the south pole (0, −R) to the north pole (0, R) as two rational quarter
    arcs (exact, and r = 0 exactly at both poles): the upper one from quarter_arc, the lower its
    mirror image traversed backwards. Odd K puts a sample on the equator."""
    R = positive(radius, "radius")
    b, w = quarter_arc(R)
    m = max(1, (samples - 1) // 2)
    t = np.linspace(0.0, 1.0, m + 1)
    up, dup = rational_evaluate(b, w, t), rational_derivative(b, w, t)
    mirror = np.array([1.0, -1.0])
    low, dlow = up[::-1] * mirror, -dup[::-1] * mirror
    return np.concatenate([low, up[1:]]), np.concatenate([dlow, dup[1:]])


def _terrain(samples: int, radius: float = 1.0, amplitude: float = 0.3, height: float = 2.0,
             H: float = 0.7, seed: int = 0):
    """The terrain scene's 1D midpoint-displacement profile (Fournier, Fussell & Carpenter 1982) as
    r(z) = radius + amplitude h(z): 2^L + 1 heights (the fewest levels that give `samples`),
    resampled linearly. A fractal has no derivative: tangents are central differences, the
    normal of each vertex the average of its two segments' directions."""
    from .terrain import midpoint_profile

    r0, amp, h = positive(radius, "radius"), number(amplitude, "amplitude"), positive(height, "height")
    if abs(amp) >= r0:
        raise GeometryError(f"|amplitude| = {abs(amp)!r} must be below radius = {r0!r}: the profile "
                            "would reach the axis")
    levels = max(1, math.ceil(math.log2(max(samples - 1, 1))))
    heights = midpoint_profile(levels, H=H, seed=seed)
    z = np.linspace(0.0, h, samples)
    r = r0 + amp * np.interp(z, np.linspace(0.0, h, len(heights)), heights)
    points = np.column_stack([r, z])
    return points, np.gradient(points, axis=0)


_PROFILE_FUNCTIONS = {"vase": _vase, "torus": _torus, "sphere": _sphere, "terrain": _terrain}


def profile(name: str, samples: int = 64, **params) -> tuple[np.ndarray, np.ndarray]:
    """A preset profile as (points (K, 2) of (r, z), tangents (K, 2) d(r, z)/dt).

    vase: scale: a clamped cubic B-spline from the axis (a fan closes the foot) to an open lip.
    torus: major, minor: the rational circle, closed; K − 1 rounded to a multiple of 4 (whole arcs).
    sphere: radius: poles at both ends; K rounded down to an odd number (two equal quarter arcs).
    terrain: radius, amplitude, height, H, seed: midpoint displacement, open at both ends.
    """
    choice(name, "profile", PROFILES)
    n = integer(samples, "samples", 3, MAX_SAMPLES)
    try:
        return _PROFILE_FUNCTIONS[name](n, **params)
    except TypeError as exc:  # an unknown keyword
        raise GeometryError(f"profile {name!r}: {exc}") from None


# ---------------------------------------------------------------- revolution


def _profile_arrays(profile_, tangents, samples):
    """(points, tangents) as (K, 2) float64 from an array, a (points, tangents) pair or a callable."""
    if callable(profile_):
        k = integer(samples if samples is not None else 64, "samples", 2, MAX_SAMPLES)
        profile_, tangents = profile_(np.linspace(0.0, 1.0, k))
    elif isinstance(profile_, tuple) and len(profile_) == 2 and np.ndim(profile_[0]) == 2:
        profile_, tangents = profile_
    p = float_array(profile_, "profile", "a (K, 2) array")
    if p.ndim != 2 or p.shape[1] != 2 or len(p) < 2:
        raise GeometryError(f"profile must have shape (K, 2) with K >= 2 points (r, z), got {p.shape}")
    if tangents is None:
        # no derivative given: central differences, exact only for straight pieces
        t = np.gradient(p, axis=0)
    else:
        t = float_array(tangents, "tangents", "a (K, 2) array")
        if t.shape != p.shape:
            raise GeometryError(f"tangents must have the profile's shape {p.shape}, got {t.shape}")
    for a, name in ((p, "profile"), (t, "tangents")):
        bad = ~np.isfinite(a).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise GeometryError(f"{name}[{i}] = {tuple(a[i].tolist())} is not finite")
    return p, t


def _analyse(p: np.ndarray):
    """Which samples lie on the axis, and whether the profile is closed; raise for what cannot be revolved."""
    scale = max(float(np.ptp(p, axis=0).max()), float(np.abs(p).max()), 1e-300)
    tol = _TOL * scale
    if (p[:, 0] < -tol).any():
        i = int(np.flatnonzero(p[:, 0] < -tol)[0])
        raise GeometryError(f"profile[{i}] has r = {p[i, 0]!r} < 0: a profile lies in the half plane r >= 0")
    on_axis = p[:, 0] <= tol
    closed = len(p) >= 4 and float(np.abs(p[0] - p[-1]).max()) <= tol
    inner = np.flatnonzero(on_axis[1:-1]) + 1 if not closed else np.flatnonzero(on_axis)
    if inner.size:
        i = int(inner[0])
        raise GeometryError(f"profile[{i}] = {tuple(p[i].tolist())} touches the axis: only the ends of an "
                            "open profile may (they become fans)")
    if on_axis.all():
        raise GeometryError("the profile lies on the axis: its revolution has no area")
    return on_axis, closed


def revolve_counts(samples: int, segments: int, angle_degrees: float = 360.0, poles: int = 0,
                   closed_profile: bool = False) -> dict:
    """The closed forms of the module docstring: V, F, strips, fans for K samples (K counts a
    closed profile's repeated end), P poles."""
    k = samples - 1 if closed_profile else samples
    cols = segments if angle_degrees >= 360.0 else segments + 1
    bands = k if closed_profile else k - 1
    strips = bands - poles
    return {"V": (k - poles) * cols + poles, "F": 2 * segments * strips + segments * poles,
            "strips": strips, "fans": poles}


@lru_cache(maxsize=16)
def _topology(k: int, n: int, full: bool, start_pole: bool, end_pole: bool, closed: bool):
    """The strips (read-only, one row per ring band) and fans of a revolution: they depend on the
    counts alone, so a slider that moves the angle below 360° or the profile's shape reuses them.

    An index table, row = profile sample, column = angle step 0..n (column n wraps to column 0
    for 360°, pole rows hold their one vertex), read in `grid_strips`' order.
    """
    on_axis = np.zeros(k, dtype=bool)
    on_axis[0], on_axis[-1] = start_pole, end_pole
    cols = n if full else n + 1
    m = k - int(start_pole) - int(end_pole)
    n_ring = m * cols
    table = np.empty((k, n + 1), dtype=np.int64)
    first = int(start_pole)  # the rings are the rows between the poles (only ends may be poles)
    table[first:first + m, :cols] = np.arange(n_ring, dtype=np.int64).reshape(m, cols)
    table[on_axis, :] = n_ring + np.arange(int(on_axis.sum()))[:, None]
    if full:
        table[:, n] = table[:, 0]
    if closed:
        table = np.concatenate([table, table[:1]])
    rows = len(table)
    bands = table.ravel()[grid_strips(n, rows - 1)]
    band_rows = np.arange(rows - 1)
    bands = bands[~(on_axis[band_rows] | on_axis[(band_rows + 1) % k])]
    bands.setflags(write=False)
    fans = []
    if start_pole:  # against j seen from outside below, as the UV sphere's south fan
        fans.append(np.concatenate([table[0, :1], table[1, ::-1]]))
    if end_pole and not closed:
        fans.append(np.concatenate([table[-1, :1], table[-2]]))
    for f in fans:
        f.setflags(write=False)
    return bands, tuple(fans)


def revolve(profile_, segments: int = 64, angle_degrees: float = 360.0, axis: str = "z", *,
            tangents=None, samples: int | None = None) -> StripFanMesh:
    """The surface of revolution of a profile, as one strip per ring band and a fan per pole.

    profile_: (K, 2) points (r, z) with `tangents` (K, 2) (their derivative; central differences
    when None), or a (points, tangents) pair as `profile()` returns, or a callable t -> (points,
    tangents) sampled at `samples` uniform t in [0, 1]. angle_degrees in (0, 360]; axis x, y or z
    (the profile's z runs along it). Normals are exact (module docstring).
    """
    p, t = _profile_arrays(profile_, tangents, samples)
    on_axis, closed_profile = _analyse(p)
    angle = number(angle_degrees, "angle_degrees")
    if not 0.0 < angle <= 360.0:
        raise GeometryError(f"angle_degrees must be in (0, 360], got {angle_degrees!r}")
    full = angle == 360.0
    n = integer(segments, "segments", 3 if full else 1, MAX_SEGMENTS)
    order = _AXIS_ORDER[choice(axis, "axis", AXES)]
    if closed_profile:
        p, t, on_axis = p[:-1], t[:-1], on_axis[:-1]

    cols = n if full else n + 1
    phi = np.radians(angle) * np.arange(cols) / n
    cos, sin = np.cos(phi), np.sin(phi)
    ring = ~on_axis
    r, z = p[ring, 0], p[ring, 1]
    m = len(r)
    length = np.hypot(t[:, 0], t[:, 1])
    if (length[ring] == 0).any():
        i = int(np.flatnonzero(ring & (length == 0))[0])
        raise GeometryError(f"tangents[{i}] is zero: the normal at profile sample {i} is undefined")
    unit = t[ring] / length[ring, None]

    poles = np.flatnonzero(on_axis)
    n_ring = m * cols
    positions = np.empty((n_ring + len(poles), 3))
    normals = np.empty_like(positions)
    # written straight into the axis' world columns (a cyclic permutation: orientation kept)
    x, y, ax = order.index(0), order.index(1), order.index(2)
    around = np.zeros((cols, 3))
    around[:, x], around[:, y] = cos, sin
    pos = positions[:n_ring].reshape(m, cols, 3)
    np.multiply(r[:, None, None], around, out=pos)
    pos[..., ax] = z[:, None]
    nrm = normals[:n_ring].reshape(m, cols, 3)
    np.multiply(unit[:, 1, None, None], around, out=nrm)
    nrm[..., ax] = -unit[:, 0, None]
    # a pole's normal is the axis direction on the outer side: −z where the profile leaves the
    # axis with r growing (its start), +z where it arrives (its end); a cone tip's z' != 0 has no
    # single normal, and this is the average of its ring's
    positions[n_ring:] = 0.0
    positions[n_ring:, ax] = p[poles, 1]
    normals[n_ring:] = 0.0
    normals[n_ring:, ax] = np.where(poles == 0, -1.0, 1.0)

    bands, fans = _topology(len(p), n, full, bool(on_axis[0]), bool(on_axis[-1]), closed_profile)
    strips = list(bands)
    mesh = StripFanMesh(positions, [], list(fans), normals)
    # the strips index the table built above, in range by construction: StripFanMesh's per-buffer
    # check would cost a third of the 512 x 512 frame budget for nothing
    mesh.strips = strips
    return mesh
