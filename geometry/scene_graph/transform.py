"""A node's local transform: translation, rotation (unit quaternion x, y, z, w) and scale, or a raw matrix.

Column-vector convention (the course's and glTF's): a point maps as M @ [x, y, z, 1], and the TRS
matrix is T @ R @ S, so a vertex is scaled first, then rotated, then translated. Quaternions are
stored (x, y, z, w) as pyrr and glTF store them. The rotation matrix of a unit quaternion is the
standard one (Shoemake 1985, "Animating rotation with quaternion curves"); `decompose` goes the
other way with Shepperd's branch-free-of-cancellation choice of the largest diagonal term
(Shepperd 1978, "Quaternion from rotation matrix").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError

# a column-norm product of R^T R off the identity by more than this means shear (not a TRS matrix)
_SHEAR_TOL = 1e-6


def _vector(value, n: int, name: str) -> tuple:
    # fast path: building a 30k-node forest makes 90k of these checks
    if type(value) is tuple and len(value) == n:
        try:
            total = sum(value)  # nan or inf if any entry is (or an overflow: then the slow path decides)
        except TypeError:
            total = None
        if type(total) in (float, int) and math.isfinite(total):
            return tuple(map(float, value))
    try:
        a = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise GeometryError(f"{name} must be {n} numbers, got {value!r}") from None
    if a.shape != (n,):
        raise GeometryError(f"{name} must be {n} numbers, got {value!r}")
    if not np.isfinite(a).all():
        raise GeometryError(f"{name} = {tuple(a.tolist())} is not finite")
    return tuple(float(x) for x in a)


def as_matrix(m, name: str = "matrix") -> np.ndarray:
    """`m` as a finite (4, 4) float64 array, or GeometryError naming `name`."""
    try:
        a = np.array(m, dtype=np.float64)
    except (TypeError, ValueError):
        raise GeometryError(f"{name} must be a 4x4 array of numbers, got {m!r}") from None
    if a.shape != (4, 4):
        raise GeometryError(f"{name} must have shape (4, 4), got {a.shape}")
    if not np.isfinite(a).all():
        raise GeometryError(f"{name} has non-finite entries")
    return a


def quaternion_matrix(q) -> np.ndarray:
    """3x3 rotation of the quaternion (x, y, z, w), normalized first (Shoemake 1985)."""
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0.0:
        raise GeometryError("rotation quaternion (0, 0, 0, 0) has no direction: use (0, 0, 0, 1) for none")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_quaternion(r: np.ndarray) -> tuple:
    """Unit quaternion (x, y, z, w) with w >= 0 of a 3x3 rotation matrix (Shepperd 1978)."""
    r = np.asarray(r, dtype=np.float64)
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    # pick the largest of 4w², 4x², 4y², 4z² to divide by: no cancellation near 180° turns
    k = int(np.argmax([tr, r[0, 0], r[1, 1], r[2, 2]]))
    if k == 0:
        s = 2.0 * math.sqrt(max(1.0 + tr, 0.0))
        q = ((r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4)
    elif k == 1:
        s = 2.0 * math.sqrt(max(1.0 + r[0, 0] - r[1, 1] - r[2, 2], 0.0))
        q = (s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s)
    elif k == 2:
        s = 2.0 * math.sqrt(max(1.0 + r[1, 1] - r[0, 0] - r[2, 2], 0.0))
        q = ((r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s)
    else:
        s = 2.0 * math.sqrt(max(1.0 + r[2, 2] - r[0, 0] - r[1, 1], 0.0))
        q = ((r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s)
    q = np.array(q)
    q /= np.linalg.norm(q)
    if q[3] < 0:
        q = -q
    return tuple(float(v) for v in q)


@dataclass(eq=False)
class Transform:
    """Local transform of a node: T @ R @ S from translation, rotation (x, y, z, w) and scale,
    or `matrix` (4, 4) used as is when given (glTF's matrix nodes, which may shear)."""

    translation: tuple = (0.0, 0.0, 0.0)
    rotation: tuple = (0.0, 0.0, 0.0, 1.0)
    scale: tuple = (1.0, 1.0, 1.0)
    matrix: np.ndarray | None = None

    def __post_init__(self):
        self.translation = _vector(self.translation, 3, "translation")
        self.rotation = _vector(self.rotation, 4, "rotation (quaternion x, y, z, w)")
        if self.rotation == (0.0, 0.0, 0.0, 0.0):
            raise GeometryError("rotation quaternion (0, 0, 0, 0) has no direction: use (0, 0, 0, 1) for none")
        self.scale = _vector(self.scale, 3, "scale")
        if self.matrix is not None:
            self.matrix = as_matrix(self.matrix)

    def to_matrix(self) -> np.ndarray:
        """The (4, 4) float64 local matrix: the raw matrix if set, else T @ R @ S."""
        if self.matrix is not None:
            return as_matrix(self.matrix)
        m = np.eye(4)
        if self.rotation != (0.0, 0.0, 0.0, 1.0):
            # R @ S scales R's columns
            m[:3, :3] = quaternion_matrix(self.rotation) * np.asarray(self.scale, dtype=np.float64)
        elif self.scale != (1.0, 1.0, 1.0):
            m[0, 0], m[1, 1], m[2, 2] = self.scale
        m[:3, 3] = self.translation
        return m

    @property
    def is_trs(self) -> bool:
        """True when the transform is given as translation/rotation/scale (no raw matrix)."""
        return self.matrix is None

    @classmethod
    def from_axis_angle(cls, axis, degrees, translation=(0.0, 0.0, 0.0), scale=(1.0, 1.0, 1.0)) -> "Transform":
        """Rotation by `degrees` about `axis` (right-hand rule), then translation; scale applied first."""
        a = np.asarray(_vector(axis, 3, "axis"))
        n = float(np.linalg.norm(a))
        if n == 0.0:
            raise GeometryError("axis (0, 0, 0) has no direction: give a non-zero rotation axis")
        deg = _vector([degrees], 1, "degrees")[0]
        half = math.radians(deg) / 2.0
        xyz = a / n * math.sin(half)
        return cls(translation, (xyz[0], xyz[1], xyz[2], math.cos(half)), scale)

    @classmethod
    def from_matrix(cls, m) -> "Transform":
        """A transform that is the raw matrix `m` (kept as given, shear and all)."""
        return cls(matrix=as_matrix(m))

    def __repr__(self) -> str:
        if self.matrix is not None:
            return f"Transform(matrix={self.matrix.tolist()})"
        return f"Transform(translation={self.translation}, rotation={self.rotation}, scale={self.scale})"


def decompose(m) -> Transform:
    """TRS of an affine matrix without shear (to edit a glTF matrix node with sliders).

    Scale is the column norms of the upper 3x3; a negative determinant (a mirror) puts the sign
    on the x scale. GeometryError when the matrix is projective, singular or sheared.
    """
    a = as_matrix(m)
    if not np.allclose(a[3], (0.0, 0.0, 0.0, 1.0), atol=1e-12):
        raise GeometryError(f"matrix bottom row is {tuple(a[3].tolist())}, not (0, 0, 0, 1): not an affine transform")
    upper = a[:3, :3]
    scale = np.linalg.norm(upper, axis=0)
    if (scale == 0.0).any():
        raise GeometryError("matrix has a zero-length column (a zero scale): it cannot be decomposed into TRS")
    if np.linalg.det(upper) < 0:
        scale[0] = -scale[0]
    r = upper / scale
    err = float(np.abs(r.T @ r - np.eye(3)).max())
    if err > _SHEAR_TOL:
        raise GeometryError(
            f"matrix has shear (columns not orthogonal, error {err:.2g}): it cannot be decomposed into "
            "translation, rotation and scale; keep it as a raw matrix (Transform.from_matrix)"
        )
    return Transform(tuple(a[:3, 3]), matrix_quaternion(r), tuple(scale))
