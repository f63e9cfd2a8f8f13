"""Face counts of subdivision levels, known before computing them (for a face budget).

Triangle schemes split 1 -> 4 (Loop, Butterfly, midpoint on triangles): F·4^L.
Catmull-Clark (and midpoint on other polygons) makes one quad per face corner, then
×4: Σ n_f · 4^(L-1). √3 makes 3F per step, plus two triangles per boundary edge on
the steps that trisect the boundary (every second one), which triples the boundary.
"""

from __future__ import annotations

from numbers import Integral

import numpy as np

from ..connectivity import edge_table
from ..errors import GeometryError
from ..validate import integer
from ..mesh import TriMesh
from ..polymesh import as_polymesh
from ._topology import MAX_LEVEL

SCHEMES = ("midpoint", "loop", "butterfly", "sqrt3", "catmull-clark")
_ALIASES = {"catmull_clark": "catmull-clark", "cc": "catmull-clark", "catmark": "catmull-clark",
            "√3": "sqrt3", "sqrt-3": "sqrt3", "modified-butterfly": "butterfly", "linear": "midpoint"}


def scheme_name(scheme) -> str:
    """The canonical scheme name, or GeometryError listing the valid ones."""
    key = scheme.strip().lower().replace(" ", "-") if isinstance(scheme, str) else scheme
    key = _ALIASES.get(key, key)
    if key not in SCHEMES:
        raise GeometryError(f"unknown subdivision scheme {scheme!r}; valid: {', '.join(SCHEMES)}")
    return key


def _counts(mesh_or_faces, scheme):
    """(faces, corners, all triangles?, boundary edges) of a mesh, or of F faces of the scheme's kind."""
    if isinstance(mesh_or_faces, Integral) and not isinstance(mesh_or_faces, bool):
        f = int(mesh_or_faces)
        if f < 0:
            raise GeometryError(f"a face count must be >= 0, got {f}")
        per = 4 if scheme == "catmull-clark" else 3
        return f, per * f, per == 3, 0
    poly = as_polymesh(mesh_or_faces)
    tri = isinstance(mesh_or_faces, TriMesh) or (poly.n_faces > 0 and poly.is_triangles)
    boundary = 0
    if scheme == "sqrt3" and poly.n_faces:
        et = edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices, poly.corner_next)
        boundary = int(np.count_nonzero(et.face_count == 1))
    return poly.n_faces, poly.n_corners, tri, boundary


def predict_faces(scheme, mesh_or_faces, level: int) -> int:
    """Faces after `level` steps of `scheme`, from a mesh (exact) or a face count.

    With a plain count, faces are taken to be of the scheme's kind (triangles; quads for
    Catmull-Clark) and, for √3, the mesh closed.
    """
    scheme = scheme_name(scheme)
    level = integer(level, "level", 0)
    f, corners, tri, boundary = _counts(mesh_or_faces, scheme)
    if level == 0:
        return f
    if scheme == "catmull-clark" or (scheme == "midpoint" and not tri):
        return corners * 4 ** (level - 1)
    if scheme == "sqrt3":
        for step in range(1, level + 1):
            if step % 2 == 0:
                f, boundary = 3 * f + 2 * boundary, 3 * boundary
            else:
                f = 3 * f
        return f
    return f * 4**level


def max_level(scheme, mesh_or_faces, max_faces: int, limit: int = MAX_LEVEL) -> int:
    """The highest level (up to `limit`) whose predicted face count is within `max_faces`."""
    level = 0
    while level < limit and predict_faces(scheme, mesh_or_faces, level + 1) <= max_faces:
        level += 1
    return level
