"""The deformation demos' presets as data: FFD lattice moves (bend, twist, taper) and ARAP handle
sets (bend, twist, lift), each a table row of amount and help, applied along the shape's longest
axis so the same preset fits the bar, spot or any mesh."""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..validate import choice, number
from .ffd import Lattice, control_points


class Preset(NamedTuple):
    amount: float  # the default strength: an angle in radians, a scale or a fraction of the length
    help: str
    move: Callable  # (points (N, 3) in the frame (long, up, side) centred, length, amount) -> points


def _bend(q: np.ndarray, length: float, amount: float) -> np.ndarray:
    """Wrap the long axis onto a circular arc of total angle `amount`, up (+y of the frame)
    towards the centre: x -> (R − y) sin(x/R), y -> R − (R − y) cos(x/R), R = length/amount."""
    if amount == 0:
        return q.copy()
    r = length / amount
    phi = q[:, 0] / r
    out = q.copy()
    out[:, 0] = (r - q[:, 1]) * np.sin(phi)
    out[:, 1] = r - (r - q[:, 1]) * np.cos(phi)
    return out


def _twist(q: np.ndarray, length: float, amount: float) -> np.ndarray:
    """Rotate each cross-section about the long axis by amount · x / length (± amount/2 at the ends)."""
    phi = amount * q[:, 0] / length
    c, s = np.cos(phi), np.sin(phi)
    out = q.copy()
    out[:, 1] = c * q[:, 1] - s * q[:, 2]
    out[:, 2] = s * q[:, 1] + c * q[:, 2]
    return out


def _taper(q: np.ndarray, length: float, amount: float) -> np.ndarray:
    """Scale each cross-section from 1 at the low end to 1 − amount at the high end."""
    out = q.copy()
    out[:, 1:] *= (1.0 - amount * (q[:, 0] / length + 0.5))[:, None]
    return out


def _identity(q: np.ndarray, length: float, amount: float) -> np.ndarray:
    return q.copy()


FFD_PRESETS: dict[str, Preset] = {
    "none": Preset(0.0, "the lattice at rest: the identity", _identity),
    "bend": Preset(np.pi / 2, "the long axis bent onto a quarter circle", _bend),
    "twist": Preset(np.pi / 2, "a quarter turn about the long axis from end to end", _twist),
    "taper": Preset(0.6, "the far end's cross-section shrunk to 40 %", _taper),
}


def _frame(lo: np.ndarray, hi: np.ndarray):
    """Centre, (3, 3) rows (long, up, side) of the box lo..hi, and its long length. Up is the
    world axis among the other two closest to +y, so a horizontal bar bends upward."""
    ext = hi - lo
    long_axis = int(np.argmax(ext))
    rest = [k for k in range(3) if k != long_axis]
    up = 1 if long_axis != 1 else rest[0]
    side = 3 - long_axis - up
    rows = np.eye(3)[[long_axis, up, side]]
    if np.linalg.det(rows) < 0:  # keep a right-handed frame: twists turn the same way everywhere
        rows[2] *= -1
    return 0.5 * (lo + hi), rows, float(ext[long_axis])


def _apply(move: Callable, points: np.ndarray, lo: np.ndarray, hi: np.ndarray, amount: float) -> np.ndarray:
    centre, rows, length = _frame(lo, hi)
    q = (points - centre) @ rows.T
    return move(q, length, amount) @ rows + centre


def ffd_preset(name: str, lattice: Lattice, amount: float | None = None) -> np.ndarray:
    """(l+1, m+1, n+1, 3) control points of `lattice` moved by preset `name` ("none", "bend",
    "twist", "taper"), with the preset's default amount unless given."""
    p = FFD_PRESETS[choice(name, "preset", tuple(FFD_PRESETS))]
    amount = p.amount if amount is None else number(amount, "amount")
    c = control_points(lattice)
    if p.move is _identity:  # exactly the rest net, not a round trip through the frame
        return c
    lo, hi = lattice.origin, lattice.origin + lattice.axes.sum(axis=0)
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    return _apply(p.move, c.reshape(-1, 3), lo, hi, amount).reshape(c.shape)


class HandlePreset(NamedTuple):
    amount: float
    help: str
    move: Callable  # as Preset.move: where the handle region goes, applied rigidly (see arap_preset)


ARAP_PRESETS: dict[str, HandlePreset] = {
    "bend": HandlePreset(np.pi / 2, "the far end carried along a quarter circle and turned with it", _bend),
    "twist": HandlePreset(np.pi / 2, "the far end turned a quarter about the long axis", _twist),
    "lift": HandlePreset(0.25, "the far end raised by a quarter of the length, not turned",
                         lambda q, length, amount: q + [0.0, amount * length, 0.0]),
}

END = 0.1  # each end region: this fraction of the long side


def arap_preset(name: str, mesh: TriMesh, amount: float | None = None, fixed=None, handles=None):
    """(fixed, handles, handle_positions) for preset `name` ("bend", "twist", "lift"): the
    vertices in the low END of the longest axis fixed, those in the high END the handle, moved
    rigidly to where the preset's map takes the handle region's centre (position and rotation
    from the map's Jacobian there, orthogonalized), so the handle itself is not stretched.
    `fixed` or `handles` given (vertex indices, regions the user picked) replace the end regions;
    the handles then move by the same rule, the map taken at their own centre."""
    p = ARAP_PRESETS[choice(name, "preset", tuple(ARAP_PRESETS))]
    amount = p.amount if amount is None else number(amount, "amount")
    if not isinstance(mesh, TriMesh):
        raise GeometryError(f"mesh must be a TriMesh, got {type(mesh).__name__}")
    x = mesh.positions
    lo, hi = x.min(axis=0), x.max(axis=0)
    centre, rows, length = _frame(lo, hi)
    if length == 0:
        raise GeometryError("the mesh has no extent: a handle preset needs a long axis")
    t = (x - centre) @ rows[0]
    fixed = np.flatnonzero(t <= -length / 2 + END * length) if fixed is None else np.asarray(fixed, dtype=np.int64)
    handles = np.flatnonzero(t >= length / 2 - END * length) if handles is None else np.asarray(handles, np.int64)
    if len(handles) == 0:
        raise GeometryError("the handle region is empty: a handle preset moves at least one vertex")
    c = x[handles].mean(axis=0)
    h = 1e-6 * length
    moved = _apply(p.move, np.concatenate([c[None], c + h * np.eye(3), c - h * np.eye(3)]), lo, hi, amount)
    jac = (moved[1:4] - moved[4:7]).T / (2 * h)  # columns: images of the unit axes
    u, _, vt = np.linalg.svd(jac)
    rot = u @ vt
    if np.linalg.det(rot) < 0:
        u[:, -1] *= -1
        rot = u @ vt
    return fixed, handles, (x[handles] - c) @ rot.T + moved[0]
