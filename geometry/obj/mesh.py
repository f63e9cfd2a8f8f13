"""What an OBJ file holds once read (`ObjMesh`), and the error a bad file raises (`ObjError`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..polymesh import PolyMesh


class ObjError(GeometryError):
    """A problem in an OBJ file: `.path` (or None), `.line` (1-based, or None) and `.reason`."""

    def __init__(self, reason: str, path=None, line=None):
        self.path = None if path is None else str(path)
        self.line = line
        self.reason = reason
        where = self.path or "<obj data>"
        if line is not None:
            where += f":{line}"
        super().__init__(f"{where}: {reason}")


@dataclass(eq=False)
class ObjMesh:
    """Everything read from an OBJ file. Corner tables are flat, face by face, zero-based;
    -1 in face_texcoords / face_normals means the corner has none."""

    positions: np.ndarray  # (V, 3)
    face_sizes: np.ndarray  # (F,)
    face_vertices: np.ndarray  # (C,)
    texcoords: np.ndarray  # (T, 3): u, v, w; v and w default to 0
    normals: np.ndarray  # (N, 3), as written in the file (not normalized)
    face_texcoords: np.ndarray  # (C,)
    face_normals: np.ndarray  # (C,)
    vertex_weights: np.ndarray | None = None  # (V,) w of `v x y z w`, 1 where absent
    vertex_colors: np.ndarray | None = None  # (V, 3), only when every `v` line has r g b
    line_sizes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    line_vertices: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    groups: list = field(default_factory=list)
    face_groups: np.ndarray | None = None  # (F,) index into groups, -1 before any `g`
    objects: list = field(default_factory=list)
    face_objects: np.ndarray | None = None
    materials: list = field(default_factory=list)
    face_materials: np.ndarray | None = None
    face_smoothing: np.ndarray | None = None  # (F,) smoothing group, 0 = off
    mtllibs: list = field(default_factory=list)
    ignored: dict = field(default_factory=dict)  # statement -> number of lines skipped
    path: str | None = None

    @property
    def n_vertices(self) -> int:
        return len(self.positions)

    @property
    def n_faces(self) -> int:
        return len(self.face_sizes)

    def to_polymesh(self) -> PolyMesh:
        return PolyMesh(self.positions, self.face_vertices, self.face_sizes)

    def to_trimesh(self) -> TriMesh:
        """Triangles by the mesh core's polygon triangulation (`PolyMesh.to_trimesh`); map
        per-corner data through `to_polymesh().triangulate_corners()`."""
        return self.to_polymesh().to_trimesh()
