"""The collapse loops' starting connectivity and input checks in two compiled passes over the
faces around each vertex (numba, cache=True).

The mesh core (geometry/connectivity/) answers the same questions for any polygon mesh with
several sorts of all corners and a union-find over them; the collapse methods only take
triangle meshes that are edge-manifold, oriented and vertex-manifold, which a vertex's own
faces tell:

- around vertex v every face has a corner at v with a next vertex n and a previous vertex p:
  the face runs edge v -> n and p -> v, so edge {v, w} has (faces with n = w) + (faces with
  p = w) faces: more than 2 is a non-manifold edge, 2 the same way (two n = w or two p = w)
  is an orientation disagreement, 1 is a boundary edge;
- in an oriented edge-manifold mesh the face after face f around v (across edge v -> n) is
  the face whose p is n: the faces at v form chains (a fan ending at boundary edges) and
  cycles (a closed fan), and v is manifold when it has exactly one.

Measured on the 82k-face icosphere (2-core Xeon, CPU time, alternating runs): all of prepare
7-11 ms against 68-85 ms with the mesh core's edge table, fan labels and vertex -> faces
lists, and no (3F,)-corner temporaries.
Everything is reported in the mesh core's terms (edges as (smaller, larger) pairs in
lexicographic order, vertices in index order) so the error messages name the same elements.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._engine import NORMAL_SCALE, face_unit_normal
from ._prefetch import prefetch_faces

# the statistics vertex_checks returns, as indices into its int64 array
(N_OVER, OVER_A, OVER_B, OVER_COUNT, N_WRONG, WRONG_A, WRONG_B, N_PINCHED, PINCHED_V, PINCHED_FANS,
 N_EDGES, N_BOUNDARY, MAX_DEGREE) = range(13)


@njit(cache=True)
def vertex_rings(F, n, spare):
    """CSR of the faces around every vertex in ascending face order (the mesh core's
    vertex_faces order, which fixes the loops' tie-breaking): (start (V,), count (V,), refs),
    int32, `spare` free entries after the lists. Each list is preceded by a header of two
    entries, -(v + 1) and its length, so that refs can be compacted in place (_engine.make_room)."""
    count = np.zeros(n, np.int32)
    for f in range(F.shape[0]):
        for c in range(3):
            count[F[f, c]] += 1
    start = np.empty(n, np.int32)
    refs = np.empty(3 * F.shape[0] + 2 * n + spare, np.int32)
    s = 0
    for v in range(n):
        refs[s], refs[s + 1] = -(v + 1), count[v]
        start[v] = s + 2
        s += 2 + count[v]
    fill = start.copy()
    for f in range(F.shape[0]):
        for c in range(3):
            v = F[f, c]
            refs[fill[v]] = f
            fill[v] += 1
    return start, count, refs


@njit(cache=True)
def _around(v, F, start, count, refs, stamp, n_out, n_in, last, nxt, prv):
    """Write the next and previous vertex of v in each of its faces to nxt, prv; count the
    faces of each edge {v, w} by direction in n_out[w], n_in[w] (valid where stamp[w] == v) and
    keep one face of each in last[w]."""
    d = count[v]
    s = start[v]
    for i in range(d):
        f = refs[s + i]
        if F[f, 0] == v:
            a, b = F[f, 1], F[f, 2]
        elif F[f, 1] == v:
            a, b = F[f, 2], F[f, 0]
        else:
            a, b = F[f, 0], F[f, 1]
        nxt[i], prv[i] = a, b
        if stamp[a] != v:
            stamp[a], n_out[a], n_in[a] = v, 0, 0
        if stamp[b] != v:
            stamp[b], n_out[b], n_in[b] = v, 0, 0
        n_out[a] += 1
        n_in[b] += 1
        last[a] = f
        last[b] = f
    return d


@njit(cache=True)
def _fans(v, d, nxt, prv, slot, has_slot, is_next, seen):
    """How many fans the d faces around v form (chains and cycles of the face-after-face
    map); slot, has_slot, is_next are per-vertex scratch (stamped with v), seen per face."""
    for i in range(d):
        has_slot[prv[i]] = v
        slot[prv[i]] = i
        is_next[nxt[i]] = v
        seen[i] = False
    fans = 0
    for chains in (True, False):  # chains from their first face, then the cycles left over
        for i in range(d):
            if seen[i] or (chains and is_next[prv[i]] == v):
                continue
            fans += 1
            j = i
            while j >= 0 and not seen[j]:
                seen[j] = True
                w = nxt[j]
                j = slot[w] if has_slot[w] == v else -1
    return fans


@njit(cache=True)
def vertex_checks(F, n, start, count, refs, boundary_vertex):
    """One pass over every vertex's faces: the statistics indexed by N_OVER ... MAX_DEGREE
    (first offending elements in the mesh core's order, -1 when none) and boundary_vertex."""
    st = np.full(13, -1, np.int64)
    st[N_OVER] = st[N_WRONG] = st[N_PINCHED] = st[N_EDGES] = st[N_BOUNDARY] = 0
    maxd = 0
    for v in range(n):
        maxd = max(maxd, count[v])
    st[MAX_DEGREE] = maxd
    stamp, has_slot, is_next = np.full(n, -1, np.int32), np.full(n, -1, np.int32), np.full(n, -1, np.int32)
    n_out, n_in = np.zeros(n, np.int32), np.zeros(n, np.int32)
    last, slot = np.zeros(n, np.int32), np.zeros(n, np.int32)
    nxt, prv = np.empty(maxd, np.int32), np.empty(maxd, np.int32)
    seen = np.empty(maxd, np.bool_)
    for v in range(n):
        if v + 8 < n:  # the faces of a vertex 8 ahead requested (level 6: 3.8 ms against 4.2)
            prefetch_faces(np.int64(v + 8), F, start, count, refs)
        d = _around(v, F, start, count, refs, stamp, n_out, n_in, last, nxt, prv)
        if d == 0:
            continue
        # each edge {v, w} is judged at its smaller end v: the first v with an offending edge
        # and its smallest such w give the first offending edge in lexicographic order
        over_w, over_k, wrong_w = -1, 0, -1
        for i in range(2 * d):
            w = nxt[i] if i < d else prv[i - d]
            if stamp[w] != v:
                continue  # this edge was judged already
            stamp[w] = -2 - v
            k = n_out[w] + n_in[w]
            if k == 1:
                boundary_vertex[v] = boundary_vertex[w] = True
            if w < v:
                continue
            st[N_EDGES] += 1
            if k == 1:
                st[N_BOUNDARY] += 1
            elif k > 2:
                st[N_OVER] += 1
                if over_w < 0 or w < over_w:
                    over_w, over_k = w, k
            elif n_out[w] == 2 or n_in[w] == 2:
                st[N_WRONG] += 1
                if wrong_w < 0 or w < wrong_w:
                    wrong_w = w
        if over_w >= 0 and st[OVER_A] < 0:
            st[OVER_A], st[OVER_B], st[OVER_COUNT] = v, over_w, over_k
        if wrong_w >= 0 and st[WRONG_A] < 0:
            st[WRONG_A], st[WRONG_B] = v, wrong_w
        fans = _fans(v, d, nxt, prv, slot, has_slot, is_next, seen)
        if fans > 1:
            st[N_PINCHED] += 1
            if st[PINCHED_V] < 0:
                st[PINCHED_V], st[PINCHED_FANS] = v, fans
    return st


@njit(cache=True)
def boundary_edges(F, n, start, count, refs, n_boundary, max_degree):
    """(B, 2) the edges of one face, (smaller, larger) in lexicographic order, and (B,) that
    face (the order of the mesh core's edge table, which fixes the quadrics' summation order)."""
    out = np.empty((n_boundary, 2), np.int32)
    face = np.empty(n_boundary, np.int32)
    stamp = np.full(n, -1, np.int32)
    n_out, n_in = np.zeros(n, np.int32), np.zeros(n, np.int32)
    last = np.zeros(n, np.int32)
    nxt, prv = np.empty(max_degree, np.int32), np.empty(max_degree, np.int32)
    ws = np.empty(2 * max_degree, np.int32)
    b = 0
    for v in range(n):
        d = _around(v, F, start, count, refs, stamp, n_out, n_in, last, nxt, prv)
        m = 0
        for i in range(2 * d):
            w = nxt[i] if i < d else prv[i - d]
            if w > v and stamp[w] == v and n_out[w] + n_in[w] == 1:
                stamp[w] = -2 - v
                # insertion into ws[:m], ascending (a vertex has few boundary edges)
                j = m
                while j > 0 and ws[j - 1] > w:
                    ws[j] = ws[j - 1]
                    j -= 1
                ws[j] = w
                m += 1
        for j in range(m):
            out[b, 0], out[b, 1] = v, ws[j]
            face[b] = last[ws[j]]
            b += 1
    return out, face


@njit(cache=True)
def unit_normals(P, F, faces):
    """(len(faces), 3) the unit normals of those faces (_engine.face_unit_normal)."""
    out = np.empty((len(faces), 3))
    for i in range(len(faces)):
        out[i, 0], out[i, 1], out[i, 2] = face_unit_normal(P, F, faces[i])
    return out


@njit(cache=True)
def quantized_normals(P, F):
    """(F, 3) int16 unit face normals times NORMAL_SCALE, rounded (for the loops' flip test)."""
    out = np.empty((F.shape[0], 3), np.int16)
    for f in range(F.shape[0]):
        x, y, z = face_unit_normal(P, F, f)
        out[f, 0], out[f, 1], out[f, 2] = round(x * NORMAL_SCALE), round(y * NORMAL_SCALE), round(z * NORMAL_SCALE)
    return out
