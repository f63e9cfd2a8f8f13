"""Area-uniform random points on a triangle mesh, reproducible from a seed.

A face is drawn with probability proportional to its area, then a point uniform inside it by
the square-root map of Osada, Funkhouser, Chazelle & Dobkin 2002 ("Shape distributions"):
p = (1 − √r1) a + √r1 (1 − r2) b + √r1 r2 c for r1, r2 uniform in [0, 1).
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..normals import face_areas


def _check_mesh(mesh, who: str) -> np.ndarray:
    if not isinstance(mesh, TriMesh):
        raise GeometryError(f"{who} takes a TriMesh, got {type(mesh).__name__}")
    return face_areas(mesh.positions, mesh.faces)


def sample_surface(mesh: TriMesh, n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(points (n, 3), face (n,) each point lies on), area-uniform; the same seed, the same points."""
    area = _check_mesh(mesh, "sample_surface")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise GeometryError(f"sample count must be a non-negative integer, got {n!r}")
    total = float(area.sum()) if len(area) else 0.0
    if n and not total > 0:
        raise GeometryError("cannot sample a surface of zero area")
    rng = np.random.default_rng(seed)
    cdf = np.cumsum(area)
    face = np.minimum(np.searchsorted(cdf, rng.random(n) * cdf[-1], side="right"), len(area) - 1) if n else \
        np.zeros(0, dtype=np.int64)
    r1 = np.sqrt(rng.random(n))[:, None]
    r2 = rng.random(n)[:, None]
    p = mesh.positions[mesh.faces[face]]
    points = (1 - r1) * p[:, 0] + r1 * (1 - r2) * p[:, 1] + r1 * r2 * p[:, 2]
    return points, face.astype(np.int64)
