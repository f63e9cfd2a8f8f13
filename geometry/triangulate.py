"""Polygons to triangles that cover exactly the polygon: fans where they are right, ear
clipping where they are not.

A fan from a polygon's first corner covers it exactly when no fan triangle turns against the
polygon's normal (convex polygons, and many others); a non-convex polygon's fan can fold over
itself and count area twice. Those faces are re-triangulated by ear clipping (Meisters 1975;
mapbox-earcut's implementation of Eberly's method) in the polygon's best-fit plane, the plane of
its Newell normal (Newell 1972; Sutherland, Sproull & Schumacker 1974): a quad by its other
diagonal, larger polygons by earcut. Faces keep n − 2 triangles each, in face order, with the
polygon's winding, and are described by corner indices so per-corner data can follow.
"""

from __future__ import annotations

import numpy as np

# a fan triangle is flipped when its doubled signed area, along the unit normal, is below
# this fraction of the polygon's doubled area (round-off on flat fans stays far above it)
_FLIP_TOLERANCE = 1e-9


def newell_vectors(positions, face_indices, face_sizes, corner_face, corner_next, face_offsets) -> np.ndarray:
    """(F, 3) Σ (p_c − p_0) × (p_next − p_0) over each face's corners: the normal of its best-fit
    plane, of length twice its area when planar (measured from its first vertex so that faces
    far from the origin lose no precision)."""
    p = positions
    p0 = p[face_indices[face_offsets[:-1]]][corner_face]
    cross = np.cross(p[face_indices] - p0, p[face_indices[corner_next]] - p0)
    return np.stack([np.bincount(corner_face, weights=cross[:, k], minlength=len(face_sizes))
                     for k in range(3)], axis=1)


def fan_corners(face_sizes: np.ndarray, face_offsets: np.ndarray) -> np.ndarray:
    """(Σ(n_f − 2), 3) the fan from each face's first corner, as corner indices."""
    n_tri = face_sizes - 2
    total = int(n_tri.sum())
    if total == 0:
        return np.zeros((0, 3), dtype=np.int64)
    tri_face = np.repeat(np.arange(len(face_sizes)), n_tri)
    first_tri = np.cumsum(n_tri) - n_tri
    k = np.arange(total) - first_tri[tri_face] + 1  # 1 .. n_f - 2 within the face
    start = face_offsets[:-1][tri_face]
    return np.stack([start, start + k, start + k + 1], axis=1)


def _signed(p, tri_corners, face_indices, normal):
    a, b, c = (p[face_indices[tri_corners[:, k]]] for k in range(3))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), normal)


def _plane_frame(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors u, v with u × v = n / |n|."""
    n = n / np.linalg.norm(n)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = np.cross(helper, n)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def _ear_clip(points2: np.ndarray) -> np.ndarray | None:
    """Local corner triples of a CCW 2D polygon by ear clipping, CCW; None if it gives no n − 2."""
    import mapbox_earcut

    n = len(points2)
    tri = mapbox_earcut.triangulate_float64(points2, np.array([n], dtype=np.uint32))
    tri = tri.astype(np.int64).reshape(-1, 3)
    if len(tri) != n - 2:
        return None
    q = points2[tri]
    d1, d2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
    turn = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    tri[turn < 0] = tri[turn < 0][:, [0, 2, 1]]
    return tri


def triangulate_corners(positions, face_indices, face_sizes, face_offsets, corner_face, corner_next) -> np.ndarray:
    """(Σ(n_f − 2), 3) corner indices of triangles covering each polygon exactly (see module)."""
    tris = fan_corners(face_sizes, face_offsets)
    big = face_sizes > 3
    if not big.any():
        return tris
    normal = newell_vectors(positions, face_indices, face_sizes, corner_face, corner_next, face_offsets)
    n_tri = face_sizes - 2
    tri_face = np.repeat(np.arange(len(face_sizes)), n_tri)
    length = np.linalg.norm(normal, axis=1)
    unit = normal / np.where(length > 0, length, 1.0)[:, None]
    s = _signed(positions, tris, face_indices, unit[tri_face])
    flipped = s < -_FLIP_TOLERANCE * length[tri_face]
    bad = np.unique(tri_face[flipped & big[tri_face]])
    first_tri = np.cumsum(n_tri) - n_tri
    for f in bad.tolist():  # rare: only faces whose fan folds over; a Python loop is fine here
        o, n = int(face_offsets[f]), int(face_sizes[f])
        if n == 4:
            local = np.array([[1, 2, 3], [1, 3, 0]])
        else:
            u, v = _plane_frame(normal[f])
            pts = positions[face_indices[o : o + n]]
            local = _ear_clip(np.stack([pts @ u, pts @ v], axis=1))
            if local is None:
                continue  # earcut found no full triangulation (self-intersecting): keep the fan
        tris[first_tri[f] : first_tri[f] + n - 2] = o + local
    return tris
