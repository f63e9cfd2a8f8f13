"""Facet and vertex normals of triangle meshes.

Vertex normals are weighted sums of the unit normals of the faces around a
vertex (Gouraud 1971 used the plain mean): "uniform" weights every face
equally, "area" weights by face area (the sum of unnormalized cross products),
"angle" weights by the face's interior angle at the vertex (Thürmer &
Wüthrich 1998, "Computing vertex normals from polygonal facets", JGT 3(1)),
which does not depend on how a polygon is triangulated. Max 1999 ("Weights for
computing vertex normals from facet normals", JGT 4(2)) compares these schemes.
"""

from __future__ import annotations

import numpy as np

from .mesh import as_faces, as_positions
from .validate import choice

WEIGHTINGS = ("uniform", "area", "angle", "max")
UP = np.array([0.0, 0.0, 1.0])

# A face whose sine of the angle at its first corner is below this is treated as
# zero-area: its cross product is then mostly rounding noise and has no direction.
_DEGENERATE_SINE = 1e-12


def _face_cross(p: np.ndarray, f: np.ndarray):
    """Per-face (p1 - p0) x (p2 - p0) and a mask of zero-area faces. Computed one coordinate at a
    time on contiguous 1-D gathers (p's columns indexed by each corner): about a third of the time
    of the same products on (F, 3) rows, which stride through memory."""
    cross, length, degenerate = _face_cross_columns(p, f)
    return np.stack(cross, axis=1), length, degenerate


def _face_cross_columns(p: np.ndarray, f: np.ndarray):
    """_face_cross with the cross product as its three (F,) coordinate columns."""
    cols = np.ascontiguousarray(p.T)
    i0, i1, i2 = (np.ascontiguousarray(f[:, k]) for k in range(3))
    e1 = [c[i1] - c[i0] for c in cols]
    e2 = [c[i2] - c[i0] for c in cols]
    cross = (e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0])
    length = np.sqrt(cross[0] ** 2 + cross[1] ** 2 + cross[2] ** 2)
    scale = np.sqrt((e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2) * (e2[0] ** 2 + e2[1] ** 2 + e2[2] ** 2))
    return cross, length, length <= _DEGENERATE_SINE * scale


def _unit_or_zero(v: np.ndarray, length: np.ndarray, zero: np.ndarray) -> np.ndarray:
    out = np.zeros_like(v)
    keep = ~zero
    out[keep] = v[keep] / length[keep, None]
    return out


def _corner_angles(p: np.ndarray, f: np.ndarray, degenerate: np.ndarray) -> np.ndarray:
    corners = p[f]  # (F, 3, 3): face, corner, xyz
    u = np.roll(corners, -1, axis=1) - corners  # to the next corner
    v = np.roll(corners, -2, axis=1) - corners  # to the previous corner
    # atan2(|u x v|, u . v) stays accurate near 0 and pi, where acos of a dot product does not
    angles = np.arctan2(np.linalg.norm(np.cross(u, v), axis=2), np.einsum("fck,fck->fc", u, v))
    angles[degenerate] = 0.0
    return angles


def face_normals(positions, faces, *, normalize=True) -> np.ndarray:
    """(F, 3) face normals by the right-hand rule; zero vectors for zero-area faces.

    With normalize=False, the raw cross products (p1 - p0) x (p2 - p0), of length 2·area.
    """
    p = as_positions(positions)
    f = as_faces(faces, len(p))
    cross, length, degenerate = _face_cross(p, f)
    return _unit_or_zero(cross, length, degenerate) if normalize else cross


def face_areas(positions, faces) -> np.ndarray:
    """(F,) triangle areas, |(p1 - p0) x (p2 - p0)| / 2."""
    p = as_positions(positions)
    f = as_faces(faces, len(p))
    return 0.5 * _face_cross(p, f)[1]


def corner_angles(positions, faces) -> np.ndarray:
    """(F, 3) interior angle in radians at each corner; all 0 for a zero-area face."""
    p = as_positions(positions)
    f = as_faces(faces, len(p))
    return _corner_angles(p, f, _face_cross(p, f)[2])


def vertex_normals(positions, faces, weighting="area") -> np.ndarray:
    """(V, 3) unit vertex normals, weighted sums of adjacent face normals.

    `weighting` is "uniform", "area", "angle" (Thürmer & Wüthrich 1998) or "max" (Max 1999:
    each face adds e_a × e_b / (|e_a|² |e_b|²) for its two edges at the vertex, exact for
    vertices on a sphere, which curvature estimation needs). Zero-area faces contribute
    nothing; a vertex with no usable face (isolated, only degenerate faces, or normals that
    cancel) gets (0, 0, 1).
    """
    choice(weighting, "weighting", WEIGHTINGS)
    p = as_positions(positions)
    f = as_faces(faces, len(p))
    n_v = len(p)
    idx = f.ravel()
    summed = np.empty((3, n_v))
    if weighting in ("uniform", "area"):
        # one weight per face for its three corners: summed per vertex one coordinate at a time
        # (a bincount of contiguous values; an (F, 3, 3) array and its norms took 3x as long)
        cross, length, degenerate = _face_cross_columns(p, f)
        keep = ~degenerate
        if weighting == "area":  # |cross| = 2·area, and the common factor 2 vanishes when normalizing
            face_vectors, face_weights = [np.where(keep, c, 0.0) for c in cross], np.where(keep, length, 0.0)
        else:
            inv = np.divide(1.0, length, out=np.zeros_like(length), where=keep)
            face_vectors, face_weights = [c * inv for c in cross], keep.astype(np.float64)
        for d in range(3):
            summed[d] = np.bincount(idx, weights=np.repeat(face_vectors[d], 3), minlength=n_v)
        total = np.bincount(idx, weights=np.repeat(face_weights, 3), minlength=n_v)
    else:
        cross, length, degenerate = _face_cross(p, f)
        if weighting == "max":
            corner_vectors, corner_weights = _max_corners(p, f, degenerate)
        else:
            corner_weights = _corner_angles(p, f, degenerate)
            unit = _unit_or_zero(cross, length, degenerate)
            corner_vectors = [unit[:, d, None] * corner_weights for d in range(3)]  # (F, 3) each
        for d in range(3):
            summed[d] = np.bincount(idx, weights=corner_vectors[d].ravel(), minlength=n_v)
        total = np.bincount(idx, weights=np.abs(corner_weights).ravel(), minlength=n_v)
    # compare against the total weight so "cancelled out" is judged relative to the mesh's scale
    s_len = np.sqrt(summed[0] ** 2 + summed[1] ** 2 + summed[2] ** 2)
    ok = s_len > 1e-12 * total
    out = np.tile(UP, (n_v, 1))
    out[ok] = (summed[:, ok] / s_len[ok]).T
    return out


def _max_corners(p: np.ndarray, f: np.ndarray, degenerate: np.ndarray):
    """Max 1999's corner vectors (e_a × e_b / (|e_a|² |e_b|²), per coordinate, (F, 3) each) and
    their lengths, for vertex_normals."""
    vectors = [np.zeros((len(f), 3)) for _ in range(3)]
    weights = np.zeros((len(f), 3))
    for k in range(3):
        a = p[f[:, (k + 1) % 3]] - p[f[:, k]]
        b = p[f[:, (k + 2) % 3]] - p[f[:, k]]
        c = np.cross(a, b)
        denom = np.einsum("ij,ij->i", a, a) * np.einsum("ij,ij->i", b, b)
        c /= np.where(denom > 0, denom, 1.0)[:, None]
        c[degenerate] = 0.0
        for d in range(3):
            vectors[d][:, k] = c[:, d]
        weights[:, k] = np.sqrt(np.einsum("ij,ij->i", c, c))
    return vectors, weights


def sphere_normals(positions, center=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Exact normals of a sphere, (p - c) / |p - c|; (0, 0, 1) for a point at the centre."""
    d = as_positions(positions) - np.asarray(center, dtype=np.float64).reshape(1, 3)
    length = np.linalg.norm(d, axis=1)
    out = np.tile(UP, (len(d), 1))
    ok = length > 0
    out[ok] = d[ok] / length[ok, None]
    return out


def split_facets(positions, faces):
    """Facet (flat) shading: unshare vertices so each face's 3 corners carry its face normal.

    Returns positions (3F, 3), faces arange(3F).reshape(F, 3) and normals (3F, 3).
    """
    p = as_positions(positions)
    f = as_faces(faces, len(p))
    new_positions = p[f].reshape(-1, 3)
    new_faces = np.arange(3 * len(f), dtype=np.int64).reshape(-1, 3)
    normals = np.repeat(face_normals(p, f), 3, axis=0)
    return new_positions, new_faces, normals
