"""Orientation of polygon meshes: which faces to flip so that neighbours agree, and outward.

Two faces sharing a manifold edge agree when they run it in opposite directions. Whether face g
must be flipped relative to f is then a parity on the dual graph, solved for all faces at once
on the orientation double cover: every face has two nodes, f (as it is) and F + f (flipped);
an edge whose faces agree links f–g and F+f–F+g, one whose faces disagree links f–F+g and
F+f–g. A component is orientable exactly when no face's two nodes end up connected; then the
cover splits into two mirror halves and the half that keeps the component's first face as it
is says which faces to flip. Closed components are then turned outward by the sign of their
enclosed volume (divergence theorem, as TriMesh.signed_volume).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..polymesh import PolyMesh, as_polymesh
from .components import root_labels
from .edges import EdgeTable, edge_table


@dataclass(eq=False)
class Orientation:
    """What orient_faces finds: per face its edge-connected component and whether to flip it."""

    flip: np.ndarray  # (F,) bool: reverse this face to agree with its component (and face outward)
    component: np.ndarray  # (F,) component label 0..n-1 (faces connected through manifold edges)
    orientable: np.ndarray  # (n,) bool per component
    closed: np.ndarray  # (n,) bool per component: every edge of it has two faces

    @property
    def n_components(self) -> int:
        return len(self.orientable)

    @property
    def n_non_orientable(self) -> int:
        return int(np.count_nonzero(~self.orientable))


def orient_faces(poly: PolyMesh, table: EdgeTable | None = None, outward: bool = True) -> Orientation:
    """Which faces to flip so that every orientable component is consistently oriented (and,
    with `outward`, each closed one encloses positive volume). Faces of a non-orientable
    component (a Möbius strip) are left as they are."""
    f = poly.n_faces
    fi = poly.face_indices
    if table is None:
        table = edge_table(fi, poly.face_sizes, poly.n_vertices, poly.corner_next)
    c1, c2 = table.first_two()
    two = table.face_count == 2
    c1, c2 = c1[two], c2[two]
    cf = poly.corner_face
    fa, fb = cf[c1], cf[c2]
    agree = fi[c1] != fi[c2]  # opposite directions
    a = np.concatenate([fa, fa + f])
    b = np.concatenate([np.where(agree, fb, fb + f), np.where(agree, fb + f, fb)])
    cover = root_labels(2 * f, a, b)
    first = root_labels(f, fa, fb)  # each face's component by its smallest face
    _, comp = np.unique(first, return_inverse=True)
    comp = comp.reshape(-1)
    n_comp = int(comp.max()) + 1 if f else 0
    orientable = np.ones(n_comp, dtype=bool)
    orientable[comp[cover[:f] == cover[f:]]] = False
    # the half of the cover holding a component's first face (as it is) keeps its faces as they are
    flip = (cover[:f] != cover[first]) & orientable[comp]

    # closed: no edge of the component lies on the boundary or on a non-manifold edge
    open_edge = table.face_count != 2
    closed = np.ones(n_comp, dtype=bool)
    closed[comp[cf[table.order[np.repeat(open_edge, table.face_count)]]]] = False
    if outward and f:
        vol_sign = np.where(flip, -1.0, 1.0)
        vol = np.bincount(comp, weights=face_volumes(poly) * vol_sign, minlength=n_comp)
        inward = closed & orientable & (vol < 0)
        flip ^= inward[comp]
    return Orientation(flip, comp, orientable, closed)


def face_volumes(poly: PolyMesh) -> np.ndarray:
    """(F,) each face's signed contribution p0 · Σ (p_c × p_next) / 6 to the enclosed volume
    (the fan from the face's first corner; any triangulation of a planar face gives the same)."""
    p = poly.positions
    fi = poly.face_indices
    cf = poly.corner_face
    if poly.n_faces == 0:
        return np.zeros(0)
    p0 = p[fi[poly.face_offsets[:-1]]][cf]
    a, b = p[fi], p[fi[poly.corner_next]]
    # the triple product p0 · (a × b), written out: np.cross is several times slower here
    contrib = (p0[:, 0] * (a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]) + p0[:, 1] * (a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2])
               + p0[:, 2] * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]))
    return np.bincount(cf, weights=contrib, minlength=poly.n_faces) / 6.0


def flipped_corners(poly: PolyMesh, flip: np.ndarray) -> np.ndarray:
    """(C,) the corner permutation that reverses the faces marked in `flip`, keeping each
    face's first corner first ((a, b, c, d) -> (a, d, c, b)); apply it to per-corner data too."""
    cf = poly.corner_face
    start = poly.face_offsets[:-1][cf]
    k = np.arange(poly.n_corners, dtype=np.int64) - start
    size = poly.face_sizes[cf]
    rev = np.where(k == 0, 0, size - k)
    return start + np.where(flip[cf], rev, k)


def orient_consistently(mesh, outward: bool = True):
    """(mesh with faces flipped so that neighbours agree and closed parts face outward,
    Orientation). Returns the input's type (TriMesh or PolyMesh); positions are shared."""
    from ..mesh import TriMesh

    poly = as_polymesh(mesh)
    info = orient_faces(poly, outward=outward)
    perm = flipped_corners(poly, info.flip)
    fi = poly.face_indices[perm]
    if isinstance(mesh, TriMesh):
        return TriMesh(mesh.positions, fi.reshape(-1, 3)), info
    return PolyMesh(poly.positions, fi, poly.face_sizes), info
