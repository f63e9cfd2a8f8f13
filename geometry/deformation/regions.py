"""Handle regions for ARAP editing (Sorkine & Alexa 2007, sec. 4: the user marks a region of
fixed vertices and a handle region): the vertices of a mesh within a radius of a picked seed
vertex, measured along the surface.

The distance is the shortest path along mesh edges (Dijkstra 1959), not the straight line: a
region grown on spot's leg must not jump the gap to the next leg, nor a region on one side of a
thin part reach through to the other. Edge paths overestimate the geodesic distance by a few per
cent on a regular mesh, which a region's radius does not need better than.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from ..errors import GeometryError
from ..mesh import TriMesh


def edge_graph(mesh: TriMesh) -> sp.csr_matrix:
    """(V, V) symmetric sparse matrix of the edge lengths: the graph regions grow on."""
    e = mesh.edges()
    p = mesh.positions
    length = np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1)
    # a zero-length edge would be a missing entry of the sparse graph: keep it as a tiny step
    length = np.maximum(length, 1e-300)
    n = mesh.n_vertices
    g = sp.coo_matrix((np.concatenate([length, length]), (np.concatenate([e[:, 0], e[:, 1]]),
                                                          np.concatenate([e[:, 1], e[:, 0]]))), shape=(n, n))
    return g.tocsr()


def region(mesh: TriMesh, seeds, radii, graph: sp.csr_matrix | None = None) -> np.ndarray:
    """Sorted vertex indices within edge-path distance radii[k] of seeds[k], for any k (the union
    of the regions); a radius of 0 is the seed alone. Radii are absolute lengths."""
    if not isinstance(mesh, TriMesh):
        raise GeometryError(f"mesh must be a TriMesh, got {type(mesh).__name__}")
    seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
    radii = np.asarray(radii, dtype=np.float64).reshape(-1)
    if len(seeds) != len(radii):
        raise GeometryError(f"one radius per seed: {len(seeds)} seeds, {len(radii)} radii")
    n = mesh.n_vertices
    bad = (seeds < 0) | (seeds >= n)
    if bad.any():
        raise GeometryError(f"seed vertex {int(seeds[bad][0])} is out of range: valid vertex indices are 0..{n - 1}")
    if (radii < 0).any() or not np.isfinite(radii).all():
        raise GeometryError(f"region radii must be finite and >= 0, got {radii[(radii < 0) | ~np.isfinite(radii)][0]}")
    if len(seeds) == 0:
        return np.zeros(0, dtype=np.int64)
    g = edge_graph(mesh) if graph is None else graph
    inside = np.zeros(n, dtype=bool)
    for s, r in zip(seeds, radii):  # one bounded search per picked region: a few, never per vertex
        d = dijkstra(g, indices=int(s), limit=float(r))
        inside |= d <= r
    return np.flatnonzero(inside)
