"""The one assembler: an `ObjMesh` from what a reader tier collected, the same for every tier.

A tier hands over the numbers of its v / vt / vn lines with the count on each line (the
rules of `values.ARITY` already checked), resolved corner indices, and the `Attributes`
its o / g / usemtl / s / mtllib lines set. Everything derived from those (which vertices
carry w or colours, texture coordinates padded to u v w, each face's group, object,
material and smoothing group) is decided here once, so tiers agree bit for bit.
"""

from __future__ import annotations

import numpy as np

from .mesh import ObjMesh
from .values import IGNORED_STATEMENTS, attribute

_EMPTY = np.zeros(0, dtype=np.int64)


class Attributes:
    """The state the non-geometry statements set, read one line at a time (they are few):
    per-face events `(faces defined before the line, value)` for g / o / usemtl / s, the
    `mtllib` files (never opened) and the count of each ignored free-form statement."""

    def __init__(self):
        self.events = {b"g": [], b"o": [], b"usemtl": [], b"s": []}
        self.mtllibs: list = []
        self.ignored: dict = {}

    def read(self, kw: bytes, args, faces_before: int) -> bool:
        """Take one statement; False if `kw` is none of these. Raises values.BadValue."""
        if kw in self.events:
            self.events[kw].append((faces_before, attribute(kw, args)))
        elif kw == b"mtllib":
            self.mtllibs.extend(t.decode("utf-8", "replace") for t in args)
        elif kw in IGNORED_STATEMENTS:
            k = kw.decode()
            self.ignored[k] = self.ignored.get(k, 0) + 1
        else:
            return False
        return True


def _table(numbers, counts, width: int) -> np.ndarray:
    """(lines, width) table of each line's first `width` numbers, short lines padded with 0."""
    values = np.asarray(numbers, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    n = len(counts)
    if values.size == width * n and (counts == width).all():
        return values.reshape(n, width)
    out = np.zeros((n, width))
    off = np.cumsum(counts) - counts
    for k in range(width):
        has = counts > k
        out[has, k] = values[off[has] + k]
    return out


def _vertices(numbers, counts):
    """Positions, weights (None when every w is 1) and colours (None unless every `v` has r g b)."""
    counts = np.asarray(counts, dtype=np.int64)
    n = len(counts)
    if not n or (counts == 3).all():
        return _table(numbers, counts, 3), None, None
    values = np.asarray(numbers, dtype=np.float64)
    if (counts == 6).all():
        rows = values.reshape(n, 6)
        return np.ascontiguousarray(rows[:, :3]), None, np.ascontiguousarray(rows[:, 3:])
    off = np.cumsum(counts) - counts
    positions = values[off[:, None] + np.arange(3)]
    weights = np.ones(n)
    has_w = counts == 4
    weights[has_w] = values[off[has_w] + 3]
    return positions, (None if (weights == 1.0).all() else weights), None


def _per_face(events, values, n_faces: int, default: int) -> np.ndarray:
    """Each face's value: that of the last event at or before its index, else `default`."""
    if not events:
        return np.full(n_faces, default, dtype=np.int64)
    at = np.array([e[0] for e in events], dtype=np.int64)
    k = np.searchsorted(at, np.arange(n_faces), side="right") - 1
    return np.where(k >= 0, np.array(values, dtype=np.int64)[np.maximum(k, 0)], default)


def _named(events, n_faces: int):
    """Names in order of first appearance, and each face's index into them (-1 before any)."""
    ids: dict = {}
    seq = [ids.setdefault(value, len(ids)) for _, value in events]
    return list(ids), _per_face(events, seq, n_faces, -1)


def _ints(x) -> np.ndarray:
    return np.asarray(x, dtype=np.int64).reshape(-1) if len(x) else _EMPTY.copy()


def assemble(path, attributes: Attributes, *, v, vt, vn, face_sizes, face_vertices, face_texcoords,
             face_normals, line_sizes=(), line_vertices=()) -> ObjMesh:
    """The ObjMesh. `v`, `vt`, `vn`: (numbers in file order, numbers on each line); the index
    arrays are 0-based with -1 for an absent field."""
    positions, weights, colors = _vertices(*v)
    face_sizes = _ints(face_sizes)
    n_faces = len(face_sizes)
    ev = attributes.events
    groups, face_groups = _named(ev[b"g"], n_faces)
    objects, face_objects = _named(ev[b"o"], n_faces)
    materials, face_materials = _named(ev[b"usemtl"], n_faces)
    return ObjMesh(
        positions=positions,
        face_sizes=face_sizes,
        face_vertices=_ints(face_vertices),
        texcoords=_table(*vt, 3),
        normals=_table(*vn, 3),
        face_texcoords=_ints(face_texcoords),
        face_normals=_ints(face_normals),
        vertex_weights=weights,
        vertex_colors=colors,
        line_sizes=_ints(line_sizes),
        line_vertices=_ints(line_vertices),
        groups=groups,
        face_groups=face_groups,
        objects=objects,
        face_objects=face_objects,
        materials=materials,
        face_materials=face_materials,
        face_smoothing=_per_face(ev[b"s"], [e[1] for e in ev[b"s"]], n_faces, 0),
        mtllibs=attributes.mtllibs,
        ignored=attributes.ignored,
        path=path,
    )
