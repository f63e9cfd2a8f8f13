"""Sweeps and extrusions: a planar cross-section carried along a space curve by a moving frame.

Vertex (k, s) = x_k + σ_k (u_s N'_k + v_s B'_k), with (T, N, B)_k the frame at path sample k
(Frenet or rotation-minimizing, geometry/sweep_frames.py), (N', B') the frame turned about T by
θ_k = twist · λ_k and σ_k = 1 + (taper − 1) λ_k, where λ_k in [0, 1] is the arc-length
fraction (chord lengths) of sample k: the last ring is the section turned by `twist` and
scaled by `taper`. An extrusion is the sweep along a straight line (Farin, CAGD, sweeps and
ruled surfaces; the frames as in Wang, Jüttler, Zheng & Liu 2008).

Layout, as `revolve`: a ring of S vertices per path sample, row-major (index k S + s), one
GL_TRIANGLE_STRIP per band between samples k and k + 1 (`grid.grid_strips` through a table that
wraps column S to 0: the section's seam is shared). A counter-clockwise section in the (N, B)
plane (T = N x B) gives outward faces; a clockwise one is reversed first. The end caps are the
section triangulated once by the mesh core's ear clipping (`PolyMesh.triangulate`, Meisters
1975, earcut) and placed on copies of the first and last rings, whose normals are ∓T so the
caps shade flat. A corner of the section that turns by more than a crease angle (the square's,
the star's) is doubled in the ring, one copy per adjacent side, so sides shade flat and edges
stay sharp (`ring_layout`). Counts, with K path samples, S section points and S' = S + creases
ring vertices: V = K S' (+ 2 S with caps), F = 2 S' (K − 1) (+ 2 (S − 2)), K − 1 strips.

Normals are ∂s x ∂k of the sampled surface: ∂s from the section's central differences (for a
regular polygon exactly the circle's tangent; a side's direction at a crease), ∂k from central
differences along the path.
Both are linear in the section, so they are computed on the (K, 2, 3) frame axes and mapped,
never differenced over the whole (K, S, 3) grid.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .bezier.curves import evaluate, evaluate_derivative
from .errors import GeometryError
from .grid import grid_strips
from .mesh import StripFanMesh, TriMesh
from .sweep_frames import frames_frenet, frames_rmf
from .validate import all_finite, choice, float_array, integer, number, positive

PATHS = ("line", "helix", "bezier", "inflection")
SECTIONS = ("circle", "square", "star")
FRAMES = ("frenet", "rmf")
MAX_SAMPLES = 8192

# control points of the two Bézier paths: a non-planar cubic, and a planar S whose point symmetry
# about the origin puts its inflection at t = 1/2, where the Frenet normal changes sides
_BEZIER = np.array([(-1.2, 0.0, -0.4), (-0.4, 1.6, 0.6), (0.8, -1.4, 0.2), (1.2, 0.6, 1.4)])
_S_CURVE = np.array([(-1.5, 0.0, 0.0), (-0.5, 1.6, 0.0), (0.5, -1.6, 0.0), (1.5, 0.0, 0.0)])


# ---------------------------------------------------------------- paths and sections


def path(name: str, samples: int = 128, **params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A preset path as (points, first derivatives, second derivatives), each (K, 3).

    line: length (along +z). helix: radius, pitch (rise per turn), turns.
    bezier: a non-planar cubic Bézier. inflection: a planar cubic S-curve (inflection at t = 1/2).
    """
    choice(name, "path", PATHS)
    k = integer(samples, "samples", 2, MAX_SAMPLES)
    try:
        return _PATHS[name](k, **params)
    except TypeError as exc:  # an unknown keyword
        raise GeometryError(f"path {name!r}: {exc}") from None


def _line(k: int, length: float = 1.2):
    L = positive(length, "length")
    s = np.linspace(0.0, 1.0, k)
    zeros = np.zeros(k)
    return (np.column_stack([zeros, zeros, L * s]), np.tile([0.0, 0.0, L], (k, 1)), np.zeros((k, 3)))


def _helix(k: int, radius: float = 0.8, pitch: float = 0.6, turns: float = 2.0):
    a, c = positive(radius, "radius"), number(pitch, "pitch") / (2.0 * np.pi)
    t = np.linspace(0.0, 2.0 * np.pi * positive(turns, "turns"), k)
    cos, sin, ones = np.cos(t), np.sin(t), np.ones(k)
    return (np.column_stack([a * cos, a * sin, c * t]), np.column_stack([-a * sin, a * cos, c * ones]),
            np.column_stack([-a * cos, -a * sin, 0.0 * ones]))


def _bezier_path(control: np.ndarray):
    def make(k: int):
        t = np.linspace(0.0, 1.0, k)
        return evaluate(control, t), evaluate_derivative(control, t, 1), evaluate_derivative(control, t, 2)
    return make


_PATHS = {"line": _line, "helix": _helix, "bezier": _bezier_path(_BEZIER), "inflection": _bezier_path(_S_CURVE)}


def section(name: str, points: int = 32, *, radius: float = 0.25, arms: int = 5, inner: float = 0.45) -> np.ndarray:
    """A preset cross-section, (S, 2) counter-clockwise, centred at the origin.

    circle: `points` vertices on a circle of `radius`. square: its 4 corners, circumradius
    `radius`. star: `arms` tips at `radius` and notches at `inner` x radius (non-convex: the
    caps need ear clipping).
    """
    choice(name, "section", SECTIONS)
    r = positive(radius, "radius")
    if name == "circle":
        n = integer(points, "points", 3, MAX_SAMPLES)
        a = 2.0 * np.pi * np.arange(n) / n
        return r * np.column_stack([np.cos(a), np.sin(a)])
    if name == "square":
        a = np.pi / 4 + np.pi / 2 * np.arange(4)
        return r * np.column_stack([np.cos(a), np.sin(a)])
    m = integer(arms, "arms", 3, 64)
    q = positive(inner, "inner")
    if q >= 1.0:
        raise GeometryError(f"inner = {inner!r} must be below 1: the notches lie inside the tips")
    a = np.pi / 2 + np.pi / m * np.arange(2 * m)
    rr = np.where(np.arange(2 * m) % 2 == 0, r, q * r)
    return np.column_stack([rr * np.cos(a), rr * np.sin(a)])


def polygon_area(polygon) -> float:
    """Signed area of a 2D polygon by the shoelace formula (> 0 counter-clockwise)."""
    p = np.asarray(polygon, dtype=np.float64)
    q = np.roll(p, -1, axis=0)
    return 0.5 * float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))


def _as_section(section_) -> np.ndarray:
    s = all_finite(float_array(section_, "section", "an (S, 2) array"), "section")
    if s.ndim != 2 or s.shape[1] != 2 or len(s) < 3:
        raise GeometryError(f"section must have shape (S, 2) with S >= 3 points, got {s.shape}")
    if np.abs(s[0] - s[-1]).max() <= 1e-12 * max(float(np.ptp(s, axis=0).max()), 1e-300):
        s = s[:-1]  # given closed (first point repeated): the seam is shared anyway
    area = polygon_area(s)
    if not abs(area) > 1e-14 * max(float(np.ptp(s, axis=0).max()), 1e-300) ** 2:
        raise GeometryError("section has no area: it must be a simple closed polygon")
    return s if area > 0 else s[::-1].copy()


def cap_triangles(section_) -> np.ndarray:
    """(S − 2, 3) counter-clockwise triangles of a simple polygon by the mesh core's triangulation
    (a fan where it covers the polygon, ear clipping where it folds: geometry/triangulate.py).
    Kept per polygon: a twist, taper or path move sweeps the same section again."""
    s = np.ascontiguousarray(section_, dtype=np.float64)
    return _cap_triangles(s.tobytes(), len(s)).copy()


@lru_cache(maxsize=16)
def _cap_triangles(data: bytes, n: int) -> np.ndarray:
    from .polymesh import PolyMesh

    s = np.frombuffer(data, dtype=np.float64).reshape(n, 2)
    poly = PolyMesh(np.column_stack([s, np.zeros(n)]), np.arange(n), np.array([n]))
    return poly.triangulate()


# ---------------------------------------------------------------- the sweep


@dataclass(eq=False)
class SweepMesh:
    """A sweep: the tube as one strip per ring band plus the cap vertices (`mesh`), the caps as
    triangles into the same vertices, and the (untwisted) frames (K, 3, 3) rows T, N, B."""

    mesh: StripFanMesh
    caps: np.ndarray
    frames: np.ndarray
    rings: int  # K
    ring_size: int  # S' = S + creased corners: vertices per ring
    ring_source: np.ndarray  # (S',) the section point each ring vertex comes from

    def to_trimesh(self) -> TriMesh:
        """Strips then caps as one triangle list, winding preserved."""
        tube = self.mesh.to_trimesh()
        return TriMesh(tube.positions, np.concatenate([tube.faces, self.caps]))

    @property
    def n_faces(self) -> int:
        """Strip triangles (zero-area ones at creases included) plus cap triangles."""
        return 2 * self.ring_size * (self.rings - 1) + len(self.caps)


@lru_cache(maxsize=16)
def _tube_strips(k: int, n: int) -> np.ndarray:
    """(K − 1, 2 (S + 1)) read-only: `grid_strips` read through a table whose column S wraps to 0.
    It depends on the counts alone, so a twist, taper or path move reuses it."""
    table = np.empty((k, n + 1), dtype=np.int64)
    table[:, :n] = np.arange(k * n, dtype=np.int64).reshape(k, n)
    table[:, n] = table[:, 0]
    strips = table.ravel()[grid_strips(n, k - 1)]
    strips.setflags(write=False)
    return strips


def sweep_counts(rings: int, section_size: int, caps: bool, creases: int = 0) -> dict:
    """V, F and strips of the module docstring's closed forms (S' = S + creases per ring)."""
    k, s = rings, section_size
    r = s + creases
    return {"V": k * r + (2 * s if caps else 0), "F": 2 * r * (k - 1) + (2 * (s - 2) if caps else 0),
            "strips": k - 1}


def ring_layout(section_, crease_degrees: float | None = 45.0) -> tuple[np.ndarray, np.ndarray]:
    """(source (S',), tangents (S', 2)): the ring's vertices as section points, and ∂s at each.

    A corner that turns by more than `crease_degrees` (None: never) is a crease: it appears twice,
    once with its incoming edge's direction and once with its outgoing one, so the square's and
    the star's sides shade flat and their edges stay sharp. The two copies coincide, so the strip
    crosses a crease with two zero-area triangles. Elsewhere ∂s is the central difference, which
    for a regular polygon is exactly the circle's tangent.
    """
    sec = np.asarray(section_, dtype=np.float64)
    incoming = sec - np.roll(sec, 1, axis=0)
    outgoing = np.roll(sec, -1, axis=0) - sec
    if crease_degrees is None:
        crease = np.zeros(len(sec), dtype=bool)
    else:
        cos = np.einsum("ij,ij->i", incoming, outgoing) / (
            np.linalg.norm(incoming, axis=1) * np.linalg.norm(outgoing, axis=1))
        # strictly more than the angle: a regular octagon's 45° turns, rounded, stay smooth
        crease = cos < np.cos(np.radians(number(crease_degrees, "crease_degrees"))) - 1e-9
    copies = np.where(crease, 2, 1)
    source = np.repeat(np.arange(len(sec)), copies)
    first = np.cumsum(copies) - copies  # each point's first copy in the ring
    tangents = (incoming + outgoing)[source]
    tangents[first[crease]] = incoming[crease]
    tangents[first[crease] + 1] = outgoing[crease]
    return source, tangents


def _frames(kind: str, p, d1, d2, first_normal):
    if kind == "frenet":
        if d2 is None:
            raise GeometryError("frames='frenet' needs the path's second derivatives (d2)")
        return frames_frenet(p, d1, d2)
    if first_normal is None and d2 is not None:
        # start where Frenet starts, so the two differ only by what happens along the way
        first_normal = frames_frenet(p, d1, d2)[0, 1]
    return frames_rmf(p, d1, first_normal)


def sweep(section_, points, tangents, second=None, frames: str = "rmf", twist_degrees: float = 0.0,
          taper: float = 1.0, caps: bool = True, first_normal=None,
          crease_degrees: float | None = 45.0) -> SweepMesh:
    """Sweep the closed polygon `section_` (S, 2) along `points` (K, 3) with `tangents` (K, 3)
    (and second derivatives (K, 3) for Frenet frames). Corners turning by more than
    `crease_degrees` stay sharp (`ring_layout`). See the module docstring."""
    sec = _as_section(section_)
    p = all_finite(float_array(points, "points", "a (K, 3) array"), "points")
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise GeometryError(f"points must have shape (K, 3) with K >= 2, got {p.shape}")
    d1 = float_array(tangents, "tangents", "a (K, 3) array")
    d2 = None if second is None else float_array(second, "second", "a (K, 3) array")
    f = _frames(choice(frames, "frames", FRAMES), p, d1, d2, first_normal)
    twist = np.radians(number(twist_degrees, "twist_degrees"))
    scale_end = positive(taper, "taper")
    if not isinstance(caps, bool):
        raise GeometryError(f"caps must be true or false, got {caps!r}")

    chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    if chord[-1] == 0:
        raise GeometryError("the path has no length: all its points coincide")
    lam = chord / chord[-1]
    theta = twist * lam
    sigma = 1.0 + (scale_end - 1.0) * lam
    c, s_ = (sigma * np.cos(theta))[:, None], (sigma * np.sin(theta))[:, None]
    axes = np.empty((len(p), 2, 3))  # rows σ N', σ B'
    axes[:, 0] = c * f[:, 1] + s_ * f[:, 2]
    axes[:, 1] = -s_ * f[:, 1] + c * f[:, 2]

    source, tau = ring_layout(sec, crease_degrees)
    ring_sec = sec[source]
    k, n, n_sec = len(p), len(source), len(sec)
    ring = n * k
    total = ring + (2 * n_sec if caps else 0)
    positions = np.empty((total, 3))
    normals = np.empty((total, 3))
    # positions: [u v 1] against the rows σN', σB', x_k, in one batched product
    lift = np.empty((len(p), 3, 3))
    lift[:, :2], lift[:, 2] = axes, p
    tube = positions[:ring].reshape(k, n, 3)
    np.matmul(np.column_stack([ring_sec, np.ones(n)])[None], lift, out=tube)
    # ∂s x ∂k with ∂s = τ1 a1 + τ2 a2 and ∂k = x' + u1 a1' + u2 a2' (a_i the axes, ' along the
    # path): bilinear, so the normal is six section coefficients against six vectors per sample
    da, dp = np.gradient(axes, axis=0), np.gradient(p, axis=0)
    coeff = np.column_stack([tau, tau[:, :1] * ring_sec, tau[:, 1:] * ring_sec])  # τ1, τ2, τ1 u, τ2 u
    vec = np.empty((k, 6, 3))
    vec[:, 0], vec[:, 1] = np.cross(axes[:, 0], dp), np.cross(axes[:, 1], dp)
    for i in range(2):  # the four a_i x a_j' terms
        for j in range(2):
            vec[:, 2 + 2 * i + j] = np.cross(axes[:, i], da[:, j])
    nrm = normals[:ring].reshape(k, n, 3)
    np.matmul(coeff[None], vec, out=nrm)
    length = np.sqrt(np.einsum("ksd,ksd->ks", nrm, nrm))
    np.maximum(length, 1e-300, out=length)
    nrm /= length[..., None]

    strips = list(_tube_strips(k, n))
    cap_faces = np.zeros((0, 3), dtype=np.int64)
    if caps:
        local = cap_triangles(sec)
        first = np.flatnonzero(np.r_[True, source[1:] != source[:-1]])  # one copy of each point
        positions[ring:ring + n_sec] = tube[0, first]
        positions[ring + n_sec:] = tube[-1, first]
        normals[ring:ring + n_sec] = -f[0, 0]
        normals[ring + n_sec:] = f[-1, 0]
        # the section is counter-clockwise seen from +T: the end cap keeps it, the start cap faces −T
        cap_faces = np.concatenate([ring + local[:, ::-1], ring + n_sec + local])
    mesh = StripFanMesh(positions, [], [], normals)
    # in range by construction; StripFanMesh's per-buffer check would cost a third of the frame
    mesh.strips = strips
    return SweepMesh(mesh, cap_faces, f, k, n, source)


def extrude(section_, height: float = 1.0, samples: int = 2, twist_degrees: float = 0.0, taper: float = 1.0,
            caps: bool = True, crease_degrees: float | None = 45.0) -> SweepMesh:
    """The section extruded along +z by `height` with `samples` rings: a sweep along a line.
    With twist or taper, more rings follow the twist (the side faces are ruled between rings)."""
    p, d1, d2 = _line(integer(samples, "samples", 2, MAX_SAMPLES), height)
    return sweep(section_, p, d1, d2, "rmf", twist_degrees, taper, caps, first_normal=(1.0, 0.0, 0.0),
                 crease_degrees=crease_degrees)
