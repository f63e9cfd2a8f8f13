"""Piecewise cubic Bézier curves with a continuity mode per joint, and the editor rules that keep it.

k segments share their end points: segment s has control points p[3s..3s+3],
so the curve has 3k + 1 points. Joint j (1..k-1) is the anchor p[3j] with the
incoming handle a_2 = p[3j-1] and the outgoing handle b_1 = p[3j+1]. The global
parameter is t in [0, k], segment s on [s, s+1] (uniform knots). At a joint:

- C0: the segments meet (true by construction, the anchor is shared);
- G1: a_2, the anchor and b_1 are collinear with the anchor between them: the
  tangent direction is continuous, the handle lengths are free;
- C1: a_3 = b_0 = ½ (a_2 + b_1), so 3 (a_3 - a_2) = 3 (b_1 - b_0): equal first
  derivatives for this uniform parameterisation (Farin, "Curves and Surfaces
  for CAGD", piecewise Bézier curves).

A zero-length handle makes the three points trivially collinear and counts as G1.
Objects are immutable: every edit returns a new curve that satisfies all its modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from ..validate import integer
from .curves import as_control_points, as_parameter, bernstein

MODES = ("C0", "G1", "C1")


def _check_mode(mode, where: str) -> str:
    if mode not in MODES:
        raise GeometryError(f"{where} = {mode!r} is not a continuity mode; valid: {', '.join(MODES)}")
    return mode


def _ray_opposite(anchor, towards, length):
    """The point at `length` from the anchor, on the side opposite to `towards` (G1's rule)."""
    d = towards - anchor
    norm = np.linalg.norm(d)
    if norm == 0.0:
        return None  # no direction to align to: the handles stay as they are
    return anchor - d * (length / norm)


def _impose(p: np.ndarray, j: int, mode: str) -> None:
    """Make joint j satisfy `mode` in place, for a mode change or a new curve.

    C1 moves the anchor to the handles' midpoint (the course's formula); G1 keeps
    the anchor and the incoming handle and turns the outgoing handle onto the opposite ray.
    """
    a, o = 3 * j - 1, 3 * j + 1
    if mode == "C1":
        p[3 * j] = 0.5 * (p[a] + p[o])
    elif mode == "G1":
        q = _ray_opposite(p[3 * j], p[a], np.linalg.norm(p[o] - p[3 * j]))
        if q is not None:
            p[o] = q


@dataclass(frozen=True, eq=False)
class PiecewiseCubic:
    """A chain of cubic Bézier segments, (3k + 1, d) points, with a mode per interior joint (default C1).

    The constructor imposes each joint's mode on the given points (as `with_mode` does).
    """

    points: np.ndarray
    modes: tuple[str, ...] = ()

    def __post_init__(self):
        p = as_control_points(self.points).copy()
        if len(p) < 4 or (len(p) - 1) % 3:
            raise GeometryError(f"a piecewise cubic needs 3k + 1 points (k >= 1 segments), got {len(p)}")
        k = (len(p) - 1) // 3
        modes = tuple(self.modes) if self.modes else ("C1",) * (k - 1)
        if len(modes) != k - 1:
            raise GeometryError(
                f"modes must name one mode per interior joint: {k - 1} for {k} segments, got {len(modes)}"
            )
        for j, m in enumerate(modes, start=1):
            _impose(p, j, _check_mode(m, f"modes[{j - 1}]"))
        p.setflags(write=False)
        object.__setattr__(self, "points", p)
        object.__setattr__(self, "modes", modes)

    @classmethod
    def _edited(cls, points: np.ndarray, modes: tuple[str, ...]) -> PiecewiseCubic:
        """A curve from an edit that kept every joint's condition itself: imposing all modes
        again would only add rounding drift to joints the edit did not touch."""
        curve = object.__new__(cls)
        points.setflags(write=False)
        object.__setattr__(curve, "points", points)
        object.__setattr__(curve, "modes", modes)
        return curve

    def _point(self, value, name: str) -> np.ndarray:
        """`value` as one point of the curve's dimension, or GeometryError."""
        try:
            q = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            q = None
        if q is None or q.shape != self.points.shape[1:] or not np.isfinite(q).all():
            raise GeometryError(f"{name} must be {self.points.shape[1]} finite numbers, got {value!r}")
        return q

    @property
    def n_segments(self) -> int:
        return (len(self.points) - 1) // 3

    def segments(self) -> np.ndarray:
        """(k, 4, d) control points, one cubic per segment."""
        idx = 3 * np.arange(self.n_segments)[:, None] + np.arange(4)
        return self.points[idx]

    def _locate(self, t):
        t = as_parameter(t)
        s = np.clip(np.floor(t), 0, self.n_segments - 1).astype(np.int64)
        return s, t - s

    def evaluate(self, t) -> np.ndarray:
        """Points at global parameters t in [0, k] (segment s on [s, s+1]). Shape t.shape + (d,)."""
        s, local = self._locate(t)
        return np.einsum("...i,...id->...d", bernstein(3, local), self.segments()[s])

    def derivative(self, t) -> np.ndarray:
        """dC/dt at global t; at a joint t = j it is the outgoing segment's (the incoming one at t = k)."""
        s, local = self._locate(t)
        return np.einsum("...i,...id->...d", bernstein(3, local, 1), self.segments()[s])

    def sample(self, per_segment: int) -> np.ndarray:
        """k * per_segment + 1 points, uniform in the global parameter, ends included."""
        m = integer(per_segment, "per_segment", 1)
        return self.evaluate(np.linspace(0.0, self.n_segments, self.n_segments * m + 1))

    def moved(self, index: int, position) -> PiecewiseCubic:
        """The curve after dragging control point `index` to `position`, with its joint's mode re-imposed.

        The editor rule: an anchor carries its handle(s) along (same offset), so
        its joint keeps its geometry; a handle next to an interior joint moves
        the opposite handle, mirrored through the anchor for C1, on the opposite
        ray with its own length kept for G1, not at all for C0. Handles next to
        the two end anchors are free. Each handle belongs to one joint only, so
        no other joint changes.
        """
        i = integer(index, "index", 0, len(self.points) - 1)
        q = self._point(position, "position")
        p = self.points.copy()
        if i % 3 == 0:
            lo, hi = max(i - 1, 0), min(i + 1, len(p) - 1)
            p[lo : hi + 1] += q - p[i]
            p[i] = q  # exactly where dropped, whatever the rounding of the offset
            return PiecewiseCubic._edited(p, self.modes)
        p[i] = q
        anchor = i + 1 if i % 3 == 2 else i - 1
        other = 2 * anchor - i
        j = anchor // 3
        if 0 < j < self.n_segments:
            mode = self.modes[j - 1]
            if mode == "C1":
                p[other] = 2.0 * p[anchor] - q
            elif mode == "G1":
                r = _ray_opposite(p[anchor], q, np.linalg.norm(p[other] - p[anchor]))
                if r is not None:
                    p[other] = r
        return PiecewiseCubic._edited(p, self.modes)

    def with_mode(self, joint: int, mode: str) -> PiecewiseCubic:
        """The curve with interior joint `joint` (1..k-1) switched to `mode` and that mode imposed."""
        if self.n_segments < 2:
            raise GeometryError("a single-segment curve has no interior joint to set a mode on")
        j = integer(joint, "joint", 1, self.n_segments - 1)
        modes = list(self.modes)
        modes[j - 1] = _check_mode(mode, "mode")
        p = self.points.copy()
        _impose(p, j, mode)
        return PiecewiseCubic._edited(p, tuple(modes))

    def appended(self, point, mode: str = "C1") -> PiecewiseCubic:
        """A new last segment from the current end to `point`; the old end becomes a joint in `mode`.

        The new outgoing handle mirrors the old end's handle (which satisfies every
        mode); the new end handle sits a third of the way back towards it.
        """
        q = self._point(point, "point")
        end, handle = self.points[-1], self.points[-2]
        b1 = 2.0 * end - handle
        b2 = q + (b1 - q) / 3.0
        p = np.vstack([self.points, b1, b2, q])
        return PiecewiseCubic._edited(p, self.modes + (_check_mode(mode, "mode"),))

    def without_last(self) -> PiecewiseCubic:
        """The curve with its last segment removed (at least one segment must remain)."""
        if self.n_segments < 2:
            raise GeometryError("cannot remove the only segment of a piecewise cubic")
        return PiecewiseCubic._edited(self.points[:-3].copy(), self.modes[:-1])

    def joint_continuity(self, joint: int, tol: float = 1e-9) -> str:
        """The strongest of "C1", "G1", "C0" that joint (1..k-1) satisfies, to tol times the curve's size."""
        if self.n_segments < 2:
            raise GeometryError("a single-segment curve has no interior joint")
        j = integer(joint, "joint", 1, self.n_segments - 1)
        return joint_continuity(
            self.points[3 * j - 1], self.points[3 * j], self.points[3 * j + 1], tol, self.points
        )


def joint_continuity(a2, anchor, b1, tol: float = 1e-9, points=None) -> str:
    """The strongest of "C1", "G1", "C0" for handles a2, b1 around a shared anchor.

    The tolerance is relative to the size of `points` (default: the three points).
    """
    pts = np.asarray(points if points is not None else [a2, anchor, b1], dtype=np.float64)
    scale = max(float(np.ptp(pts, axis=0).max()), 1e-300)
    ta, tb = np.asarray(anchor) - a2, np.asarray(b1) - anchor
    if np.linalg.norm(ta - tb) <= tol * scale:
        return "C1"
    la, lb = np.linalg.norm(ta), np.linalg.norm(tb)
    if la <= tol * scale or lb <= tol * scale:
        return "G1"
    # |ta ^ tb| from the 2x2 minors, in any dimension; la^2 lb^2 - (ta.tb)^2 would cancel to noise
    m = np.outer(ta, tb)
    cross = np.sqrt(np.sum((m - m.T) ** 2) / 2.0)
    if cross <= tol * la * lb and float(ta @ tb) > 0:
        return "G1"
    return "C0"
