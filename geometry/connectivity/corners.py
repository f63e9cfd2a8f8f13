"""Corner tables of the flat polygon layout: which corner follows, precedes, and owns which face.

Face f owns corners offsets[f] .. offsets[f+1]-1 of a flat index array (the OBJ layout, see
polymesh.py). Corner c is also the half-edge from its vertex to the next corner's vertex, so
these tables are the `next`, `prev` and `face` arrays of the half-edge structure's inner half.
"""

from __future__ import annotations

import numpy as np


def corner_next(face_sizes: np.ndarray) -> np.ndarray:
    """For flat corners grouped by face, the index of the next corner of the same face (cyclic)."""
    n = int(face_sizes.sum())
    nxt = np.arange(1, n + 1, dtype=np.int64)
    if n:
        ends = np.cumsum(face_sizes)
        nxt[ends - 1] = ends - face_sizes
    return nxt


def corner_prev(face_sizes: np.ndarray) -> np.ndarray:
    """For flat corners grouped by face, the index of the previous corner of the same face."""
    n = int(face_sizes.sum())
    prv = np.arange(-1, n - 1, dtype=np.int64)
    if n:
        ends = np.cumsum(face_sizes)
        prv[ends - face_sizes] = ends - 1
    return prv


def corner_face(face_sizes: np.ndarray) -> np.ndarray:
    """(C,) the face each corner belongs to."""
    return np.repeat(np.arange(len(face_sizes), dtype=np.int64), face_sizes)


def tri_next(n_faces: int) -> np.ndarray:
    """corner_next for F triangles, by arithmetic (corner 3f+k is followed by 3f+(k+1)%3)."""
    c = np.arange(3 * n_faces, dtype=np.int64)
    return c - c % 3 + (c + 1) % 3


def tri_prev(n_faces: int) -> np.ndarray:
    """corner_prev for F triangles: 3f+k is preceded by 3f+(k+2)%3."""
    c = np.arange(3 * n_faces, dtype=np.int64)
    return c - c % 3 + (c + 2) % 3
