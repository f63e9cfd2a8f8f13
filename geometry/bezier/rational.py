"""Rational Bézier curves through homogeneous coordinates; exact circular arcs and circles.

A rational curve with points b_i and weights w_i is the central projection of
the polynomial curve with homogeneous control points (w_i b_i, w_i):
C(t) = sum_i w_i b_i B_i^n(t) / sum_i w_i B_i^n(t) (Farin, rational Bézier curves; Piegl & Tiller,
"The NURBS Book", 2nd ed., ch. 1 and ch. 7 for the circle).

Points at infinity. A weight of 0 makes (w b, w) = (0, 0), which is no point at
all; the limit w -> 0 of a finite point is not what the course means by
b1 = (0, r), w1 = 0. Here, as in Piegl & Tiller ch. 7 (infinite control points),
a control point with weight 0 is read as the *direction* b_i, with homogeneous
coordinates (b_i, 0): it pulls the curve towards that direction, scaled by its
length. With b0 = (-r, 0), b1 = (0, r) (w = 0), b2 = (r, 0) this gives
C(t) = (r (2t - 1), 2 r t (1 - t)) / (t^2 + (1 - t)^2), the upper semicircle.

Weights must be >= 0 with positive end weights: then the denominator
sum w_i B_i^n(t) is > 0 on [0, 1] and the curve has no point at infinity there.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import float_array, integer, number
from .curves import as_control_points, bernstein, de_casteljau


def as_weights(weights, n_points: int) -> np.ndarray:
    """(n + 1,) float64 weights, >= 0, with positive end weights, or GeometryError."""
    w = float_array(weights, "weights")
    if w.shape != (n_points,):
        raise GeometryError(f"weights must have shape ({n_points},), one per control point, got {w.shape}")
    bad = ~np.isfinite(w) | (w < 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise GeometryError(f"weights[{i}] = {w[i]!r} is invalid: weights must be finite and >= 0")
    for i in (0, n_points - 1):
        if w[i] == 0:
            raise GeometryError(
                f"weights[{i}] = 0: the end weights must be > 0 (end points are on the curve)"
            )
    return w


def to_homogeneous(points, weights) -> np.ndarray:
    """(n + 1, d + 1) homogeneous control points: (w b, w), or (b, 0) for a point at infinity (w = 0)."""
    p = as_control_points(points)
    w = as_weights(weights, len(p))
    scale = np.where(w == 0, 1.0, w)  # weight 0: b is a direction, taken as it is
    return np.hstack([p * scale[:, None], w[:, None]])


def project(homogeneous) -> np.ndarray:
    """Affine points x / w of homogeneous points (..., d + 1); w must be nonzero."""
    h = np.asarray(homogeneous, dtype=np.float64)
    w = h[..., -1:]
    if (w == 0).any():
        raise GeometryError("a homogeneous point with w = 0 is at infinity and has no affine position")
    return h[..., :-1] / w


def rational_evaluate(points, weights, t) -> np.ndarray:
    """C(t) = (sum w_i b_i B_i^n) / (sum w_i B_i^n). Shape t.shape + (d,)."""
    h = to_homogeneous(points, weights)
    return project(bernstein(len(h) - 1, t) @ h)


def rational_derivative(points, weights, t) -> np.ndarray:
    """C'(t) by the quotient rule on the homogeneous curve (A, w): C' = (A' - w' C) / w (Farin)."""
    h = to_homogeneous(points, weights)
    n = len(h) - 1
    hv, dh = bernstein(n, t) @ h, bernstein(n, t, 1) @ h
    c = project(hv)
    return (dh[..., :-1] - dh[..., -1:] * c) / hv[..., -1:]


def rational_de_casteljau(points, weights, t) -> list[np.ndarray]:
    """The de Casteljau levels of the homogeneous curve at t, each t.shape + (n + 1 - r, d + 1).

    Project a level with `project` to draw its construction polygon. An inner
    point is a positive combination (for 0 < t < 1) of consecutive control
    points, so it is at infinity (w = 0) only where all of those are.
    """
    return de_casteljau(to_homogeneous(points, weights), t)


def quarter_arc(radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The 90° arc from (r, 0) to (0, r): b1 = (r, r) with w1 = √2/2 = cos 45° (Piegl & Tiller ch. 7)."""
    r = number(radius, "radius")
    return np.array([[r, 0.0], [r, r], [0.0, r]]), np.array([1.0, np.sqrt(0.5), 1.0])


def semicircle(radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The course's semicircle b0 = (-r, 0), b1 = (0, r) at infinity (w1 = 0), b2 = (r, 0), through (0, r)."""
    r = number(radius, "radius")
    return np.array([[-r, 0.0], [0.0, r], [r, 0.0]]), np.array([1.0, 0.0, 1.0])


def arc(center, radius: float, start: float, sweep: float) -> tuple[np.ndarray, np.ndarray]:
    """A circular arc of `sweep` radians (0 < |sweep| < π) from angle `start`, as a rational quadratic.

    The middle point is where the end tangents meet, at distance r / cos(θ/2) from
    the centre on the bisector, with weight cos(θ/2) (Piegl & Tiller ch. 7).
    """
    c = np.asarray(center, dtype=np.float64).reshape(2)
    r, a0, th = number(radius, "radius"), number(start, "start"), number(sweep, "sweep")
    if not 0.0 < abs(th) < np.pi:
        raise GeometryError(f"sweep must be in (-π, π) and nonzero for one rational quadratic, got {th!r}")
    half = np.cos(th / 2.0)
    mid = a0 + th / 2.0
    pts = [
        c + r * np.array([np.cos(a0), np.sin(a0)]),
        c + (r / half) * np.array([np.cos(mid), np.sin(mid)]),
        c + r * np.array([np.cos(a0 + th), np.sin(a0 + th)]),
    ]
    return np.array(pts), np.array([1.0, half, 1.0])


def circle(radius: float = 1.0, center=(0.0, 0.0), arcs: int = 4) -> list[tuple[np.ndarray, np.ndarray]]:
    """A full counter-clockwise circle as `arcs` rational quadratics, starting at centre + (r, 0).

    arcs = 4 is the classic four 90° arcs (w = √2/2); arcs = 3 uses 120° arcs (w = 1/2);
    arcs = 2 is two semicircles whose middle points are at infinity (w = 0), the
    directions (0, r) and (0, -r).
    """
    k = integer(arcs, "arcs", 2, 64)
    r = number(radius, "radius")
    c = np.asarray(center, dtype=np.float64).reshape(2)
    if k == 2:
        w = np.array([1.0, 0.0, 1.0])
        top = np.array([c + (r, 0.0), (0.0, r), c - (r, 0.0)])
        bottom = np.array([c - (r, 0.0), (0.0, -r), c + (r, 0.0)])
        return [(top, w), (bottom, w.copy())]
    return [arc(c, r, 2.0 * np.pi * i / k, 2.0 * np.pi / k) for i in range(k)]
