"""General polygon meshes: a flat corner index array plus per-face sizes.

Face f owns the corners face_offsets[f] .. face_offsets[f+1]-1 of `face_indices`,
listed counter-clockwise seen from outside (right-hand rule), as for TriMesh.
This is the layout OBJ files use and the one Catmull-Clark needs (quads,
pentagons and triangles mixed, as in Spot's control cage).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .errors import GeometryError
from .connectivity import corner_face, corner_next, corner_prev, unique_edges
from .mesh import TriMesh, as_positions
from .triangulate import newell_vectors, triangulate_corners


def _int_array(a, name: str) -> np.ndarray:
    a = np.asarray(a)
    if a.size == 0:
        return a.astype(np.int64).ravel()
    if not np.issubdtype(a.dtype, np.integer):
        raise GeometryError(f"{name} must hold integers, got dtype {a.dtype}")
    if a.ndim != 1:
        raise GeometryError(f"{name} must be 1-D, got shape {a.shape}")
    return a.astype(np.int64, copy=False)


@dataclass(eq=False)
class PolyMesh:
    """Polygon mesh: positions (V, 3) float64, flat `face_indices` (C,) int64, `face_sizes` (F,) int64."""

    positions: np.ndarray
    face_indices: np.ndarray
    face_sizes: np.ndarray

    def __post_init__(self):
        self.positions = as_positions(self.positions)
        self.face_indices = _int_array(self.face_indices, "face_indices")
        self.face_sizes = _int_array(self.face_sizes, "face_sizes")
        small = np.flatnonzero(self.face_sizes < 3)
        if small.size:
            f = int(small[0])
            raise GeometryError(
                f"face {f} has {int(self.face_sizes[f])} vertices; a face needs at least 3"
            )
        total = int(self.face_sizes.sum())
        if total != len(self.face_indices):
            raise GeometryError(
                f"face_sizes add up to {total} corners but face_indices has {len(self.face_indices)}"
            )
        v = len(self.positions)
        bad = np.flatnonzero((self.face_indices < 0) | (self.face_indices >= v))
        if bad.size:
            c = int(bad[0])
            f = int(np.searchsorted(self.face_offsets, c, side="right") - 1)
            raise GeometryError(
                f"face {f} = {self.face(f).tolist()} references vertex {int(self.face_indices[c])}, "
                f"but valid indices are 0..{v - 1} ({v} vertices)"
            )

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_faces(cls, positions, faces) -> PolyMesh:
        """From an (F, k) integer array or a sequence of index sequences of any lengths."""
        if isinstance(faces, np.ndarray) and faces.ndim == 2:
            f = faces
            if f.size and not np.issubdtype(f.dtype, np.integer):
                raise GeometryError(f"faces must hold integers, got dtype {f.dtype}")
            sizes = np.full(len(f), f.shape[1], dtype=np.int64)
            return cls(positions, f.reshape(-1).astype(np.int64), sizes)
        lists = [np.asarray(x).reshape(-1) for x in faces]
        sizes = np.array([len(x) for x in lists], dtype=np.int64)
        flat = np.concatenate(lists) if lists else np.zeros(0, dtype=np.int64)
        return cls(positions, flat, sizes)

    @classmethod
    def from_trimesh(cls, mesh: TriMesh) -> PolyMesh:
        return cls(mesh.positions, mesh.faces.reshape(-1), np.full(mesh.n_faces, 3, dtype=np.int64))

    # -- sizes and per-corner tables ----------------------------------------------------
    @property
    def n_vertices(self) -> int:
        return len(self.positions)

    @property
    def n_faces(self) -> int:
        return len(self.face_sizes)

    @property
    def n_corners(self) -> int:
        return len(self.face_indices)

    @cached_property
    def face_offsets(self) -> np.ndarray:
        """(F + 1,) start of each face's corners in face_indices, then the total."""
        out = np.zeros(self.n_faces + 1, dtype=np.int64)
        np.cumsum(self.face_sizes, out=out[1:])
        return out

    @cached_property
    def corner_face(self) -> np.ndarray:
        """(C,) the face each corner belongs to."""
        return corner_face(self.face_sizes)

    @cached_property
    def corner_next(self) -> np.ndarray:
        return corner_next(self.face_sizes)

    @cached_property
    def corner_prev(self) -> np.ndarray:
        return corner_prev(self.face_sizes)

    def face(self, f: int) -> np.ndarray:
        """The vertex indices of face f, in order."""
        o = self.face_offsets
        return self.face_indices[o[f] : o[f + 1]]

    def face_size_histogram(self) -> dict[int, int]:
        sizes, counts = np.unique(self.face_sizes, return_counts=True)
        return {int(s): int(c) for s, c in zip(sizes, counts)}

    @property
    def is_triangles(self) -> bool:
        return bool(np.all(self.face_sizes == 3))

    @property
    def is_quads(self) -> bool:
        return bool(np.all(self.face_sizes == 4))

    def regular_faces(self, size: int, purpose: str = "this operation", hint: str = "") -> np.ndarray:
        """Faces as an (F, size) array, or GeometryError naming the first face of another size."""
        bad = np.flatnonzero(self.face_sizes != size)
        if bad.size:
            f = int(bad[0])
            raise GeometryError(
                f"{purpose} needs faces with {size} vertices, but face {f} has "
                f"{int(self.face_sizes[f])} ({self.face(f).tolist()}); "
                f"{len(bad)} of {self.n_faces} faces differ" + (f". {hint}" if hint else "")
            )
        return self.face_indices.reshape(-1, size)

    # -- topology and geometry ----------------------------------------------------------
    def edges(self) -> np.ndarray:
        """Unique undirected edges as (E, 2) int64 pairs with the smaller index first."""
        a = self.face_indices
        b = a[self.corner_next]
        return unique_edges(np.stack([a, b], axis=1), self.n_vertices)

    def euler_characteristic(self) -> int:
        """V - E + F."""
        return self.n_vertices - len(self.edges()) + self.n_faces

    def area_vectors(self) -> np.ndarray:
        """(F, 3) each face's Newell vector: the normal of its best-fit plane, twice its area long."""
        return newell_vectors(self.positions, self.face_indices, self.face_sizes, self.corner_face,
                              self.corner_next, self.face_offsets)

    def triangulate_corners(self) -> np.ndarray:
        """Triangles covering each polygon exactly, as corner indices into face_indices,
        (Σ(n_f - 2), 3): the fan from the first corner where it does not fold over, ear clipping
        in the best-fit plane where it does (see geometry/triangulate.py). Corner indices let
        per-corner data (an OBJ file's vt / vn indices) follow the triangles."""
        return triangulate_corners(self.positions, self.face_indices, self.face_sizes, self.face_offsets,
                                   self.corner_face, self.corner_next)

    def triangulate(self) -> np.ndarray:
        """(Σ(n_f - 2), 3) int64 vertex triangles with the faces' winding (see triangulate_corners)."""
        return self.face_indices[self.triangulate_corners()]

    def to_trimesh(self) -> TriMesh:
        """Triangulated copy (see `triangulate`); triangles pass through unchanged."""
        return TriMesh(self.positions, self.triangulate())

    def signed_volume(self) -> float:
        """Enclosed volume of the triangulation (divergence theorem); > 0 for outward faces."""
        return self.to_trimesh().signed_volume()


def as_polymesh(mesh) -> PolyMesh:
    """A PolyMesh view of a TriMesh, PolyMesh or anything with `to_polymesh()` (e.g. ObjMesh)."""
    if isinstance(mesh, PolyMesh):
        return mesh
    if isinstance(mesh, TriMesh):
        return PolyMesh.from_trimesh(mesh)
    if hasattr(mesh, "to_polymesh"):
        return mesh.to_polymesh()
    raise GeometryError(f"expected a TriMesh or PolyMesh, got {type(mesh).__name__}")
