"""Modified Butterfly subdivision: interpolating, 1 -> 4 triangles, old vertices stay put.

Regular edge ab (both ends of valence 6), Dyn, Levin & Gregory, "A butterfly subdivision
scheme for surface interpolation with tension control", ACM TOG 9(2), 1990:

        e1 --- c --- e2
          \\   / \\   /        new = 1/2 (a + b) + 2w (c + d) - w (e1 + e2 + e3 + e4)
           \\ /   \\ /         (tension w = 1/16: 1/2, 1/8, -1/16)
            a --- b
           / \\   / \\
          /   \\ /   \\
        e4 --- d --- e3

Edge with an extraordinary end v of valence k (Zorin, Schröder & Sweldens, "Interpolating
subdivision for meshes with arbitrary topology", SIGGRAPH 1996): new = 3/4 v + Σ s_j v_j
over v's ring v_0 (the other end of the edge), v_1, ... in order, with
    k = 3: s = 5/12, -1/12, -1/12        k = 4: s = 3/8, 0, -1/8, 0
    k ≥ 5: s_j = (1/k) (1/4 + cos(2πj/k) + 1/2 cos(4πj/k))
and the mean of both ends' results when both are extraordinary.

Boundaries: a boundary edge uses the four-point curve rule along the boundary,
(-1, 9, 9, -1) / 16 (Dyn, Gregory & Levin 1987); an interior edge with one end on the
boundary uses the ring rule of its interior end (whatever its valence). An interior
edge with both ends on the boundary has no complete ring to use; we give it Loop's
odd mask 3/8 (a + b) + 1/8 (c + d), a simplification of Zorin's boundary tables.
"""

from __future__ import annotations

import numpy as np

from ..connectivity.rings import valence
from ..mesh import TriMesh
from ._topology import TriTopology, check_level, check_oriented, check_vertex_fans, triangles_of

NAME = "Butterfly"


def ring_weights(k: int) -> np.ndarray:
    """Zorin et al. 1996 weights s_0 .. s_{k-1} for an extraordinary vertex of valence k."""
    if k == 3:
        return np.array([5.0, -1.0, -1.0]) / 12.0
    if k == 4:
        return np.array([3.0, 0.0, -1.0, 0.0]) / 8.0
    j = np.arange(k)
    return (0.25 + np.cos(2 * np.pi * j / k) + 0.5 * np.cos(4 * np.pi * j / k)) / k


def butterfly_positions(t: TriTopology, p: np.ndarray, twin: np.ndarray, tension: float = 1.0 / 16.0) -> np.ndarray:
    """Old vertices (V, 3) unchanged, then one new vertex per edge (E, 3); works per coordinate."""
    v, e = t.n_vertices, t.n_edges
    flat = t.faces.reshape(-1)

    def nxt(x):  # the next / previous half-edge in the same triangle
        return x - x % 3 + (x + 1) % 3

    def prv(x):
        return x - x % 3 + (x + 2) % 3

    # one half-edge per edge, the lower-numbered side: it runs a -> b, its twin b -> a
    first = np.flatnonzero((twin < 0) | (np.arange(len(flat)) < twin))
    rep = np.empty(e, dtype=np.int64)
    rep[t.face_edges.reshape(-1)[first]] = first
    del first
    a, b, g = flat[rep], flat[nxt(rep)], twin[rep]
    ea, eb = t.edges[:, 0], t.edges[:, 1]
    k = valence(ea, eb, v)
    boundary = t.edge_face_count == 1
    on_boundary = np.zeros(v, dtype=bool)
    on_boundary[t.edges[boundary].ravel()] = True

    be = np.flatnonzero(boundary)
    ie = np.flatnonzero(~boundary)
    ba, bb = a[be], b[be]
    h, g, ia, ib = rep[ie], g[ie], a[ie], b[ie]
    del rep, a, b  # index arrays are most of this function's memory: drop each when done
    ring_a = ~on_boundary[ia] & ((k[ia] != 6) | on_boundary[ib])
    ring_b = ~on_boundary[ib] & ((k[ib] != 6) | on_boundary[ia])
    n_rules = ring_a.astype(np.int64) + ring_b
    regular = np.flatnonzero(~on_boundary[ia] & ~on_boundary[ib] & (n_rules == 0))
    loop_like = np.flatnonzero(on_boundary[ia] & on_boundary[ib])
    hr, gr = h[regular], g[regular]
    stencil = flat[prv(hr)], flat[prv(gr)]  # c, d: the vertices opposite ab
    wings = [flat[prv(twin[x])] for x in (nxt(hr), prv(hr), nxt(gr), prv(gr))]
    del hr, gr
    # ring walks, one group per (end, valence): the half-edges leaving the centre, in order
    walks = []
    for use, start in ((ring_a, h), (ring_b, g)):
        centre = flat[start]
        for kv in np.unique(k[centre[use]]).tolist():
            sel = np.flatnonzero(use & (k[centre] == kv))
            walks.append((sel, centre[sel], start[sel], ring_weights(kv)))
    ex = np.flatnonzero(n_rules > 0)
    ex_rules = n_rules[ex]
    del ring_a, ring_b, n_rules
    w = float(tension)

    out = np.empty((v + e, 3))
    out[:v] = p
    new = out[v:]
    for d in range(3):
        x = p[:, d]
        col = np.empty(e)
        # boundary edges: four-point rule; a's other boundary neighbour is bsum[a] - b
        bsum = np.bincount(ea[boundary], weights=x[eb[boundary]], minlength=v) + np.bincount(
            eb[boundary], weights=x[ea[boundary]], minlength=v
        )
        xa, xb = x[ba], x[bb]
        col[be] = (9.0 * (xa + xb) - (bsum[ba] - xb) - (bsum[bb] - xa)) / 16.0
        xi = col[ie]
        xi[regular] = (
            0.5 * (x[ia[regular]] + x[ib[regular]])
            + 2.0 * w * (x[stencil[0]] + x[stencil[1]])
            - w * (x[wings[0]] + x[wings[1]] + x[wings[2]] + x[wings[3]])
        )
        lo = loop_like
        xi[lo] = 0.375 * (x[ia[lo]] + x[ib[lo]]) + 0.125 * (x[flat[prv(h[lo])]] + x[flat[prv(g[lo])]])
        acc = np.zeros(len(ie))
        for sel, centre, start, weights in walks:
            part = 0.75 * x[centre]
            cur = start
            for s in weights:
                part += s * x[flat[nxt(cur)]]
                cur = twin[prv(cur)]  # the next half-edge around the centre
            acc[sel] += part
        xi[ex] = acc[ex] / ex_rules
        col[ie] = xi
        new[:, d] = col
    return out


def butterfly_levels(mesh, tension: float = 1.0 / 16.0):
    """Yield modified-Butterfly level 1, 2, ... of a manifold, consistently oriented triangle mesh."""
    p, faces = triangles_of(mesh, NAME)
    t = TriTopology.build(faces, len(p), NAME)
    table = t.table()
    twin = t.twins(table)
    check_oriented(t, NAME, table)
    check_vertex_fans(t, NAME, table)
    del table  # only the first level is checked: refinement keeps a mesh manifold and oriented
    while True:
        p = butterfly_positions(t, p, twin, tension)
        child = t.split_faces()
        yield TriMesh(p, child)
        t = t.refine(child)
        twin = t.twins()


def butterfly_subdivide(mesh, levels: int = 1, tension: float = 1.0 / 16.0) -> TriMesh:
    """`levels` steps of modified Butterfly; F -> 4F per step, original vertices interpolated."""
    levels = check_level(levels)
    if levels == 0:
        return TriMesh(*triangles_of(mesh, NAME))
    for level, out in enumerate(butterfly_levels(mesh, tension), start=1):
        if level == levels:
            return out
