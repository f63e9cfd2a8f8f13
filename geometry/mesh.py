"""Indexed triangle meshes, and triangle strips and fans as OpenGL draws them.

Strip and fan expansion follow the OpenGL 4.6 core specification, section 10.1
(separate triangles, strips, fans): a strip's triangle i is (i, i+1, i+2) for
even i and (i+1, i, i+2) for odd i, so every triangle keeps the first one's
winding; a fan's triangle i is (0, i+1, i+2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .connectivity.edges import unique_edges
from .errors import GeometryError
from .validate import all_finite, float_array


def as_positions(positions, name: str = "positions") -> np.ndarray:
    """Return `positions` as a (V, 3) float64 array of finite values, or raise GeometryError."""
    p = float_array(positions, name)
    if p.ndim != 2 or p.shape[1] != 3:
        raise GeometryError(f"{name} must have shape (V, 3), got {p.shape}")
    return all_finite(p, name)


def _as_int64(indices, name: str) -> np.ndarray:
    a = np.asarray(indices)
    if a.size == 0:
        return a.astype(np.int64)
    if not np.issubdtype(a.dtype, np.integer):
        raise GeometryError(f"{name} must hold integer vertex indices, got dtype {a.dtype}")
    return a.astype(np.int64, copy=False)


def _first_out_of_range(a: np.ndarray, n_vertices: int):
    """Index of the first entry (flat) outside 0..n_vertices-1, or None."""
    bad = (a < 0) | (a >= n_vertices)
    return int(np.flatnonzero(bad.ravel())[0]) if bad.any() else None


def as_faces(faces, n_vertices: int, name: str = "faces") -> np.ndarray:
    """Return `faces` as an (F, 3) int64 array indexing 0..n_vertices-1, or raise GeometryError."""
    f = _as_int64(faces, name)
    if f.size == 0:
        return f.reshape(0, 3)
    if f.ndim != 2 or f.shape[1] != 3:
        raise GeometryError(f"{name} must have shape (F, 3), got {f.shape}")
    k = _first_out_of_range(f, n_vertices)
    if k is not None:
        row = k // 3
        raise GeometryError(
            f"{name}[{row}] = {tuple(f[row].tolist())} references vertex {int(f.flat[k])}, "
            f"but valid indices are 0..{n_vertices - 1} ({n_vertices} vertices)"
        )
    return f


def as_index_buffer(indices, n_vertices: int, name: str) -> np.ndarray:
    """Return a strip or fan as 1-D int64 (>= 3 valid indices), or raise GeometryError."""
    a = _as_int64(indices, name)
    if a.ndim != 1 or a.size < 3:
        raise GeometryError(f"{name} must be a 1-D index array of length >= 3, got shape {a.shape}")
    k = _first_out_of_range(a, n_vertices)
    if k is not None:
        raise GeometryError(
            f"{name}[{k}] = {int(a[k])} is out of range: valid indices are 0..{n_vertices - 1}"
        )
    return a


def _drop_repeated(tris: np.ndarray) -> np.ndarray:
    # A triangle that repeats an index has no area; GL rasterizes nothing for it,
    # and strips use such triangles on purpose to stitch rows together.
    keep = (tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])
    return tris[keep]


def strip_to_triangles(strip: np.ndarray) -> np.ndarray:
    """Expand a GL_TRIANGLE_STRIP index array into oriented triangles (OpenGL 4.6 §10.1.5).

    Triangle i is (s[i], s[i+1], s[i+2]) for even i and (s[i+1], s[i], s[i+2]) for
    odd i; triangles with a repeated index are dropped. Returns (T, 3) int64.
    """
    s = np.asarray(strip, dtype=np.int64).ravel()
    if s.size < 3:
        return np.zeros((0, 3), dtype=np.int64)
    tris = np.stack([s[:-2], s[1:-1], s[2:]], axis=1)
    odd = tris[1::2]
    odd[:, [0, 1]] = odd[:, [1, 0]]  # swap in place: tris[1::2] is a view
    return _drop_repeated(tris)


def fan_to_triangles(fan: np.ndarray) -> np.ndarray:
    """Expand a GL_TRIANGLE_FAN index array into triangles (f0, f_i, f_{i+1}) (OpenGL 4.6 §10.1.6).

    Triangles with a repeated index are dropped, as for strips. Returns (T, 3) int64.
    """
    f = np.asarray(fan, dtype=np.int64).ravel()
    if f.size < 3:
        return np.zeros((0, 3), dtype=np.int64)
    tris = np.stack([np.full(f.size - 2, f[0]), f[1:-1], f[2:]], axis=1)
    return _drop_repeated(tris)


@dataclass(eq=False)
class TriMesh:
    """An indexed triangle mesh: (V, 3) float64 positions, (F, 3) int64 CCW faces."""

    positions: np.ndarray
    faces: np.ndarray

    def __post_init__(self):
        self.positions = as_positions(self.positions)
        self.faces = as_faces(self.faces, len(self.positions))

    @property
    def n_vertices(self) -> int:
        return len(self.positions)

    @property
    def n_faces(self) -> int:
        return len(self.faces)

    def edges(self) -> np.ndarray:
        """Unique undirected edges as (E, 2) int64 pairs with the smaller index first."""
        e = self.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
        return unique_edges(e, self.n_vertices)

    def euler_characteristic(self) -> int:
        """V - E + F (2 for a closed sphere-like surface, 1 for a disc)."""
        return self.n_vertices - len(self.edges()) + self.n_faces

    def signed_volume(self) -> float:
        """Enclosed volume by the divergence theorem: sum of p0 · (p1 × p2) / 6 over faces.

        Positive for a closed mesh with outward (CCW) faces.
        """
        p0, p1, p2 = (self.positions[self.faces[:, k]] for k in range(3))
        return float(np.einsum("ij,ij->", p0, np.cross(p1, p2)) / 6.0)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounding box as (min corner, max corner)."""
        if self.n_vertices == 0:
            raise GeometryError("bounds of a mesh with no vertices are undefined")
        return self.positions.min(axis=0), self.positions.max(axis=0)


@dataclass(eq=False)
class StripFanMesh:
    """Vertices plus index buffers as triangle strips and triangle fans (OpenGL conventions)."""

    positions: np.ndarray
    strips: list[np.ndarray] = field(default_factory=list)
    fans: list[np.ndarray] = field(default_factory=list)
    normals: np.ndarray | None = None

    def __post_init__(self):
        self.positions = as_positions(self.positions)
        v = len(self.positions)
        self.strips = [as_index_buffer(s, v, f"strips[{k}]") for k, s in enumerate(self.strips)]
        self.fans = [as_index_buffer(f, v, f"fans[{k}]") for k, f in enumerate(self.fans)]
        if self.normals is not None:
            self.normals = as_positions(self.normals, name="normals")
            if len(self.normals) != v:
                raise GeometryError(
                    f"normals must have one row per vertex: got {len(self.normals)}, expected {v}"
                )

    def _triangles(self) -> list[np.ndarray]:
        return [strip_to_triangles(s) for s in self.strips] + [
            fan_to_triangles(f) for f in self.fans
        ]

    def to_trimesh(self) -> TriMesh:
        """The equivalent indexed triangle list: strips first, then fans, winding preserved."""
        tris = self._triangles()
        faces = np.concatenate(tris) if tris else np.zeros((0, 3), dtype=np.int64)
        return TriMesh(self.positions, faces)

    @property
    def strip_index_count(self) -> int:
        return sum(len(s) for s in self.strips)

    @property
    def fan_index_count(self) -> int:
        return sum(len(f) for f in self.fans)

    @property
    def list_index_count(self) -> int:
        """Indices the same triangles would need as GL_TRIANGLES (3 per non-degenerate triangle)."""
        return 3 * sum(len(t) for t in self._triangles())
