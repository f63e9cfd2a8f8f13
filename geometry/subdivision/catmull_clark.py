"""Catmull-Clark subdivision (E. Catmull & J. Clark, "Recursively generated B-spline surfaces
on arbitrary topological meshes", Computer-Aided Design 10(6), 1978), for any polygons.

Every n-gon becomes n quads around a new face point:

    face point    f = centroid of the face's vertices
    edge point    e = (v1 + v2 + f1 + f2) / 4            (interior edge with faces f1, f2)
                  e = (v1 + v2) / 2                      (boundary or crease edge)
    vertex point  v' = (F + 2R + (n - 3) P) / n          (interior vertex of valence n)
                  F = mean of the adjacent face points, R = mean of the incident edge midpoints
                  v' = 3/4 P + 1/8 (P_0 + P_1)            (on a boundary / two crease edges: the
                                                         cubic B-spline curve rule along it)
                  v' = P                                 (three or more sharp edges: a corner)

The output is all quads, so from level 2 on the mesh is a quad mesh whose only
irregular vertices are the original extraordinary vertices and the face points of
non-quads. Where the mesh is a regular quad grid the limit is the bicubic uniform
B-spline surface. The results match OpenSubdiv's CATMARK scheme as pyOpenSubdiv runs
it (smooth boundaries and corners, Catmull-Clark rules on triangles), up to vertex order.
"""

from __future__ import annotations

import numpy as np

from ..connectivity.rings import neighbour_sum, valence
from ..polymesh import PolyMesh, as_polymesh
from ._topology import PolyTopology, check_level

NAME = "Catmull-Clark"


def catmull_clark_positions(t: PolyTopology, p: np.ndarray) -> np.ndarray:
    """Vertex points (V, 3), face points (F, 3), edge points (E, 3), for t.split_faces().

    Works one coordinate at a time so temporaries are per-corner scalars, not vectors.
    """
    v, f, e = t.n_vertices, t.n_faces, t.n_edges
    cf = t.corner_face()
    fi, ce = t.face_indices, t.corner_edge
    ea, eb = t.edges[:, 0], t.edges[:, 1]
    sharp = t.sharp | (t.edge_face_count == 1)
    n = valence(ea, eb, v)
    n_faces = np.bincount(fi, minlength=v)
    n_sharp = valence(ea[sharp], eb[sharp], v)
    crease = n_sharp == 2
    keep = (n_sharp > 2) | (n == 0)
    safe_n = np.where(n > 0, n, 1).astype(np.float64)
    inv_faces = 1.0 / np.where(n_faces > 0, n_faces, 1)
    sa, sb = ea[sharp], eb[sharp]

    out = np.empty((v + f + e, 3))
    vert, face_pt, edge_pt = out[:v], out[v : v + f], out[v + f :]
    for d in range(3):
        x = p[:, d]
        if t.quads:
            fp = x[fi].reshape(-1, 4).mean(axis=1)
        else:
            fp = np.bincount(cf, weights=x[fi], minlength=f) / t.face_sizes
        face_pt[:, d] = fp
        corner_fp = fp[cf]
        xa, xb = x[ea], x[eb]
        ep = 0.25 * (xa + xb + np.bincount(ce, weights=corner_fp, minlength=e))
        ep[sharp] = 0.5 * (xa[sharp] + xb[sharp])
        edge_pt[:, d] = ep
        # F = Σ face points / #faces, R = Σ edge midpoints / n = (n P + Σ neighbours) / 2n
        ring = neighbour_sum(ea, eb, xa, xb, v)
        mean_f = np.bincount(fi, weights=corner_fp, minlength=v) * inv_faces
        mean_r = (n * x + ring) / (2.0 * safe_n)
        vp = (mean_f + 2.0 * mean_r + (n - 3.0) * x) / safe_n
        along = neighbour_sum(sa, sb, x[sa], x[sb], v)
        vp[crease] = 0.75 * x[crease] + 0.125 * along[crease]
        vp[keep] = x[keep]
        vert[:, d] = vp
    return out


def catmull_clark_levels(mesh, creases=None):
    """Yield Catmull-Clark level 1, 2, ... of a TriMesh or PolyMesh as all-quad PolyMeshes.

    `creases`: (k, 2) vertex pairs of edges to keep sharp. Only the first level sorts edges.
    """
    for p, quads in _steps(mesh, creases):
        yield _quad_mesh(p, quads)


def _steps(mesh, creases):
    poly = as_polymesh(mesh)
    t = PolyTopology.build(poly, NAME, creases)
    p = poly.positions
    while True:
        p = catmull_clark_positions(t, p)
        quads = t.split_faces()
        yield p, quads
        t = t.refine(quads)


def _quad_mesh(p, quads) -> PolyMesh:
    return PolyMesh(p, quads.reshape(-1), np.full(len(quads), 4, dtype=np.int64))


def catmull_clark_subdivide(mesh, levels: int = 1, creases=None) -> PolyMesh:
    """`levels` steps of Catmull-Clark; level 1 has Σ n_f quads, each further level ×4."""
    levels = check_level(levels)
    if levels == 0:
        return as_polymesh(mesh)
    for level, (p, quads) in enumerate(_steps(mesh, creases), start=1):
        if level == levels:
            return _quad_mesh(p, quads)
