"""Face counts of subdivision levels, known before computing them (for a face budget).

Triangle schemes split 1 -> 4 (Loop, Butterfly, midpoint on triangles): F·4^L.
Catmull-Clark (and midpoint on other polygons) makes one quad per face corner, then
×4: Σ n_f · 4^(L-1). √3 makes 3F per step, plus two triangles per boundary edge on
the steps that trisect the boundary (every second one), which triples the boundary.
Doo-Sabin makes F + E_i + V_i faces (interior edges and vertices; F + E + V when closed), and
the next level's counts follow from the same few numbers (see _doo_sabin).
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

SCHEMES = ("midpoint", "loop", "butterfly", "sqrt3", "catmull-clark", "doo-sabin")
_ALIASES = {"catmull_clark": "catmull-clark", "cc": "catmull-clark", "catmark": "catmull-clark",
            "doo_sabin": "doo-sabin", "doosabin": "doo-sabin", "ds": "doo-sabin",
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


def _doo_sabin(mesh_or_faces, level: int) -> int:
    """Doo-Sabin faces after `level` steps. A step maps (F, C corners, E edges, E_b boundary
    edges, V_i interior vertices, C_i corners at interior vertices) to

        F' = F + E_i + V_i     C' = C + 4 E_i + C_i     E' = C + 2 E_i
        E_b' = E_b + 2 E_i - C_i     V_i' = C_i     C_i' = 4 C_i

    (E_i = E - E_b; every new interior vertex has four faces). An interior vertex of only two
    faces makes no vertex face: the first step counts those n_2 apart (F' and C' lose them,
    E' loses one edge each, C_i' two corners each). A plain count is taken to be closed quads
    with V = F (a torus): ×4 per level."""
    if isinstance(mesh_or_faces, Integral) and not isinstance(mesh_or_faces, bool):
        f = int(mesh_or_faces)
        if f < 0:
            raise GeometryError(f"a face count must be >= 0, got {f}")
        return f * 4**level
    poly = as_polymesh(mesh_or_faces)
    f, c = poly.n_faces, poly.n_corners
    et = edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices, poly.corner_next)
    e, eb = et.n_edges, int(np.count_nonzero(et.face_count == 1))
    ei = int(np.count_nonzero(et.face_count == 2))
    boundary = np.zeros(poly.n_vertices, dtype=bool)
    boundary[et.edges[et.face_count == 1].reshape(-1)] = True
    used = np.bincount(poly.face_indices, minlength=poly.n_vertices)
    inner = ~boundary & (used > 0)
    two = int(np.count_nonzero(inner & (used == 2)))
    vi = int(np.count_nonzero(inner))
    ci = int(used[inner].sum())
    for step in range(level):
        n2 = two if step == 0 else 0
        f, c, e, eb, vi, ci = (f + ei + vi - n2, c + 4 * ei + ci - 2 * n2, c + 2 * ei - n2, eb + 2 * ei - ci,
                               ci, 4 * ci - 2 * n2)
        ei = e - eb
    return f


def predict_faces(scheme, mesh_or_faces, level: int) -> int:
    """Faces after `level` steps of `scheme`, from a mesh (exact) or a face count.

    With a plain count, faces are taken to be of the scheme's kind (triangles; quads for
    Catmull-Clark) and, for √3, the mesh closed; for Doo-Sabin, closed quads with V = F.
    """
    scheme = scheme_name(scheme)
    level = integer(level, "level", 0)
    if scheme == "doo-sabin":
        return _doo_sabin(mesh_or_faces, level)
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
