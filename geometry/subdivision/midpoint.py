"""Midpoint (linear) subdivision: the topology of Loop or Catmull-Clark with plain averages.

Triangle meshes split 1 -> 4 with a new vertex at each edge midpoint, (a + b) / 2
(the refinement Loop 1987 smooths). Any other polygon mesh gets the bilinear split
of Catmull & Clark 1978's topology: an n-gon becomes n quads through its edge
midpoints and its centroid. The surface does not change: the mesh only gets finer,
which makes this the reference for what the smoothing schemes add.
"""

from __future__ import annotations

import numpy as np

from ..mesh import TriMesh
from ..polymesh import PolyMesh, as_polymesh
from ._topology import PolyTopology, TriTopology, check_level

NAME = "midpoint"


def _tri_steps(p, faces):
    t = TriTopology.build(faces, len(p), NAME)
    while True:
        p = np.concatenate([p, 0.5 * (p[t.edges[:, 0]] + p[t.edges[:, 1]])])
        child = t.split_faces()
        yield TriMesh(p, child)
        t = t.refine(child)


def _poly_steps(poly: PolyMesh):
    t = PolyTopology.build(poly, NAME)
    p = poly.positions
    while True:
        cf = t.corner_face()
        centroid = np.stack(
            [np.bincount(cf, weights=p[t.face_indices, d], minlength=t.n_faces) for d in range(3)], 1
        ) / t.face_sizes[:, None]
        p = np.concatenate([p, centroid, 0.5 * (p[t.edges[:, 0]] + p[t.edges[:, 1]])])
        quads = t.split_faces()
        yield PolyMesh(p, quads.reshape(-1), np.full(len(quads), 4, dtype=np.int64))
        t = t.refine(quads)


def midpoint_levels(mesh):
    """Yield midpoint level 1, 2, ...: TriMesh for triangle input, all-quad PolyMesh otherwise."""
    if isinstance(mesh, TriMesh):
        return _tri_steps(mesh.positions, mesh.faces)
    poly = as_polymesh(mesh)
    if poly.n_faces and poly.is_triangles:
        return _tri_steps(poly.positions, poly.face_indices.reshape(-1, 3))
    return _poly_steps(poly)


def midpoint_subdivide(mesh, levels: int = 1):
    """`levels` midpoint steps: triangles F -> 4F (TriMesh out); other polygons Σ n_f quads, then ×4."""
    levels = check_level(levels)
    if levels == 0:
        return mesh if isinstance(mesh, TriMesh) else as_polymesh(mesh)
    for level, out in enumerate(midpoint_levels(mesh), start=1):
        if level == levels:
            return out
