"""Loop subdivision (C. Loop, "Smooth Subdivision Surfaces Based on Triangles", MS thesis,
University of Utah, 1987): each triangle splits 1 -> 4 and every vertex is averaged.

Odd (new, edge) vertex of edge ab with opposite vertices c, d:

            c
          /   \\          interior:  3/8 (a + b) + 1/8 (c + d)
         a --- b         boundary or crease:  1/2 (a + b)
          \\   /
            d

Even (old) vertex v of valence k with neighbours p_i:

    interior:  (1 - k β) v + β Σ p_i,   β = (1/k) (5/8 - (3/8 + 1/4 cos(2π/k))²)
    on a boundary or on exactly two crease edges:  3/4 v + 1/8 (p_0 + p_1), the two along it
    on three or more crease/boundary edges (a corner):  v stays

Boundary edges are creases by definition; other edges can be marked sharp with
`creases` (Hoppe et al. 1994, "Piecewise smooth surface reconstruction", use the
same crease masks). The scheme approximates: the control mesh shrinks towards the
limit surface. Limit surface: quartic box splines where the mesh is regular.
"""

from __future__ import annotations

import numpy as np

from ..connectivity.rings import neighbour_sum, valence
from ..mesh import TriMesh
from ._topology import TriTopology, check_level, triangles_of

NAME = "Loop"


def loop_beta(k: np.ndarray) -> np.ndarray:
    """Loop's β for valence k (0 where k = 0); β(3) = 3/16, β(6) = 1/16."""
    k = np.asarray(k, dtype=np.float64)
    safe = np.where(k > 0, k, 1.0)
    beta = (5.0 / 8.0 - (3.0 / 8.0 + 0.25 * np.cos(2.0 * np.pi / safe)) ** 2) / safe
    return np.where(k > 0, beta, 0.0)


def loop_positions(t: TriTopology, p: np.ndarray) -> np.ndarray:
    """Even vertices (V, 3) followed by odd vertices (E, 3), for the faces t.split_faces().

    Works one coordinate at a time so temporaries are per-edge scalars, not vectors.
    """
    v, e = t.n_vertices, t.n_edges
    ea, eb = t.edges[:, 0], t.edges[:, 1]
    sharp = t.sharp | (t.edge_face_count == 1)
    sa, sb = ea[sharp], eb[sharp]
    side_edge = t.face_edges.reshape(-1)
    opposite = t.opposite().reshape(-1)  # the vertex across each face side
    k = valence(ea, eb, v)
    n_sharp = valence(sa, sb, v)
    beta = loop_beta(k)
    centre = 1.0 - k * beta
    crease, corner = n_sharp == 2, n_sharp > 2

    out = np.empty((v + e, 3))
    for d in range(3):
        x = p[:, d]
        xa, xb = x[ea], x[eb]
        odd = 0.375 * (xa + xb) + 0.125 * np.bincount(side_edge, weights=x[opposite], minlength=e)
        odd[sharp] = 0.5 * (xa[sharp] + xb[sharp])
        out[v:, d] = odd
        ring = neighbour_sum(ea, eb, xa, xb, v)
        even = centre * x + beta * ring
        along = neighbour_sum(sa, sb, x[sa], x[sb], v)
        even[crease] = 0.75 * x[crease] + 0.125 * along[crease]
        even[corner] = x[corner]
        out[:v, d] = even
    return out


def loop_levels(mesh, creases=None):
    """Yield Loop level 1, 2, ... of a triangle mesh (TriMesh, or a PolyMesh of triangles).

    `creases`: (k, 2) vertex pairs of edges to keep sharp. Levels after the first reuse
    the refined edge table, so they need no sorting.
    """
    for p, faces in _steps(mesh, creases):
        yield TriMesh(p, faces)


def _steps(mesh, creases):
    p, faces = triangles_of(mesh, NAME)
    t = TriTopology.build(faces, len(p), NAME, creases)
    while True:
        p = loop_positions(t, p)
        child = t.split_faces()
        yield p, child
        t = t.refine(child)


def loop_subdivide(mesh, levels: int = 1, creases=None) -> TriMesh:
    """`levels` steps of Loop subdivision; F -> F·4^levels triangles, V -> V + E each step."""
    levels = check_level(levels)
    if levels == 0:
        return TriMesh(*triangles_of(mesh, NAME))
    for level, (p, faces) in enumerate(_steps(mesh, creases), start=1):
        if level == levels:
            return TriMesh(p, faces)
