"""Melax 1998 ("A simple, fast, and effective polygon reduction algorithm"), the course's cost
exactly:

    cost(u, v) = ‖u − v‖ × max over faces f at u of ( min over faces n containing u and v
                 of (1 − f.normal · n.normal) )

collapsing u onto v (v stays where it is, u vanishes: a half-edge collapse, so every level of
the progressive mesh uses input positions only). Each vertex's cost is its cheapest target;
vertices sit in a priority queue updated in place (an indexed heap, _heap.py): after u
collapses onto v the faces around every former neighbour of u changed, so exactly those
neighbours are re-costed and their keys moved (the lazy update: nothing else is touched).
Melax's paper has no legality test; here
the collapse must keep the mesh manifold and unflipped (_engine.py): a vertex whose cheapest
target is illegal takes its cheapest legal one, and one with none waits until its
neighbourhood changes.

Speed (issue 13; icosphere level 6 to 8,192 faces, 2-core Xeon, interleaved runs, CPU time):
re-costing the ~6 former neighbours of u is most of a step. Each re-cost reads the vertex's
faces once (_target_costs: neighbours, the two faces of each edge and the unit normals in one
pass, where a pass for the neighbours, one for the normals and one per target to find its
faces were made) and computes each face pair's 1 - f.normal . n.normal once, not once per
target: the loop about 12 % faster; requesting the faces of the step's vertices before
reading them (_prefetch.prefetch_faces), about 5 % more. The costs are the same to the bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import _engine as E
from . import _prefetch as PF
from ._heap import iheap_remove, iheap_set, top
from ._prepare import Prepared, prepare


# the face-pair curvature terms of up to this many faces around a vertex are computed once
# each into a (DOTS, DOTS) scratch matrix; a vertex with more faces computes them per target
DOTS = 32


@njit(cache=True, inline="always")
def _dot_term(fn, i, s):
    # 1 - n_i . n_s: the same products and sum order either way round, so the matrix is symmetric
    return 1.0 - (fn[i, 0] * fn[s, 0] + fn[i, 1] * fn[s, 1] + fn[i, 2] * fn[s, 2])


@njit(cache=True, inline="always")
def _target_costs(u, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, cbuf, fn, sides, D):
    """cost(u, v) of every neighbour v of u into cbuf[:n], the neighbours into nbuf[:n] as
    E.neighbours writes them (dead faces dropped from u's list); returns n.

    One pass over u's faces finds the neighbours, the two faces of each edge (sides: the first
    and the last face holding it, the same face twice on a boundary) and the unit normals; the
    terms 1 - f.normal . n.normal are computed once per pair of faces (D), not once per pair
    and target (a face is a side of two targets): the same values as the formula's, in its
    order, so the costs are the same to the bit."""
    t = E.new_ticks(counters, mark, 1)
    mark[u] = t
    n, k = 0, 0
    s = vstart[u]
    live = s
    for j in range(s, s + vcount[u]):
        f = refs[j]
        if not t_alive[f]:
            continue
        refs[live] = f
        live += 1
        fn[k, 0], fn[k, 1], fn[k, 2], _ = E.unit_normal(P, T, f)
        for c in range(3):
            w = T[f, c]
            if mark[w] != t:
                mark[w] = t
                nbuf[n] = w
                sides[n, 0] = sides[n, 1] = k
                n += 1
            elif w != u:
                i = 0
                while nbuf[i] != w:  # a few neighbours: a scan beats a per-vertex map
                    i += 1
                sides[i, 1] = k
        k += 1
    vcount[u] = live - s
    small = k <= DOTS
    if small:
        for i in range(k):
            for j in range(i, k):
                D[i, j] = D[j, i] = _dot_term(fn, i, j)
    for i in range(n):
        s0, s1 = sides[i, 0], sides[i, 1]
        curvature = 0.0
        for j in range(k):
            if small:
                m = min(D[j, s0], D[j, s1])
            else:
                m = min(_dot_term(fn, j, s0), _dot_term(fn, j, s1))
            curvature = max(curvature, m)
        v = nbuf[i]
        dx, dy, dz = P[u, 0] - P[v, 0], P[u, 1] - P[v, 1], P[u, 2] - P[v, 2]
        cbuf[i] = np.sqrt(dx * dx + dy * dy + dz * dz) * curvature
    return n


@njit(cache=True, _nrt=False, error_model="numpy")
def _best_target(u, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared,
                 nbuf, cbuf, fn, sides, D, legal_only):
    """(cost, v) of u's cheapest target (the cheapest legal one when legal_only); v = -1: none."""
    n = _target_costs(u, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, cbuf, fn, sides, D)
    best, target = np.inf, -1
    for i in range(n):
        if cbuf[i] < best:
            best, target = cbuf[i], nbuf[i]
    if not legal_only or target < 0:
        return best, target
    # the cheapest first, then the others in cost order, until one is legal
    for _ in range(n):
        k = E.argmin_finite(cbuf, n)
        if k < 0:
            break
        v = nbuf[k]
        if E.check_collapse(v, u, P[v, 0], P[v, 1], P[v, 2], P, T, N0, t_alive, vstart, vcount, refs, vbound,
                            mark, counters, min_cos, shared, P) > 0:
            return cbuf[k], v
        cbuf[k] = np.inf
    return np.inf, -1


@njit(cache=True, _nrt=False, error_model="numpy")
def _steps(P, T, N0, vstart, vcount, refs, vbound, target, min_cos, t_alive, v_alive, mark, face_death,
           counters, rec, shared, nbuf, ring, cbuf, fn, sides, D, target_of, H, hpos, hstate):
    """The collapses, until done (True) or refs needs room (False; as qem._steps: no reference
    counting in here, melax_loop makes the room)."""
    while counters[E.ALIVE_FACES] > target and hstate[0] > 0:
        if E.needs_room(refs, counters):
            return False
        u, c = top(H)
        v = target_of[u]
        # the queued target and cost are exact (every change around u re-costs it), but
        # legality also depends on v's side: test it, and only when the collapse is illegal
        # look for u's cheapest legal target
        best = c
        PF.prefetch_faces(np.int64(u), T, vstart, vcount, refs)  # the legality test's faces
        PF.prefetch_faces(np.int64(v), T, vstart, vcount, refs)
        ns = E.check_collapse(v, u, P[v, 0], P[v, 1], P[v, 2], P, T, N0, t_alive, vstart, vcount, refs, vbound,
                              mark, counters, min_cos, shared, P)
        if ns <= 0:
            best, v = _best_target(u, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters,
                                   min_cos, shared, nbuf, cbuf, fn, sides, D, True)
            if v < 0:
                iheap_remove(H, hpos, hstate, u)  # until a neighbour's collapse re-costs it
                continue
            if best > c:
                target_of[u] = v
                iheap_set(H, hpos, hstate, u, best)
                continue
            ns = E.check_collapse(v, u, P[v, 0], P[v, 1], P[v, 2], P, T, N0, t_alive, vstart, vcount, refs,
                                  vbound, mark, counters, min_cos, shared, P)
        E.record_step(rec, counters[E.STEP], v, u, best, P[v, 0], P[v, 1], P[v, 2], 0.0, ns)
        nr = E.neighbours(u, T, t_alive, vstart, vcount, refs, mark, counters, ring)
        E.apply_collapse(v, u, P[v, 0], P[v, 1], P[v, 2], ns, shared, P, T, t_alive, v_alive, vstart, vcount, refs,
                         vbound, counters, face_death)
        iheap_remove(H, hpos, hstate, u)
        # every former neighbour of u (v among them) has new faces around it: re-cost it (their
        # face lists and faces fetched first, all at once: one after another, each re-cost waits
        # for its list, then its faces)
        for i in range(nr):
            PF.prefetch_at(refs, vstart[ring[i]])
        for i in range(nr):
            PF.prefetch_faces(ring[i], T, vstart, vcount, refs)
        for i in range(nr):
            w = ring[i]
            cw, tw = _best_target(w, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos,
                                  shared, nbuf, cbuf, fn, sides, D, False)
            target_of[w] = tw
            if tw >= 0:
                iheap_set(H, hpos, hstate, w, cw)
            else:
                iheap_remove(H, hpos, hstate, w)
    return True


@njit(cache=True, _nrt=False, error_model="numpy")
def _queue_all(P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared, nbuf, cbuf,
               fn, sides, D, target_of, H, hpos, hstate):
    for u in range(len(vstart)):
        if vcount[u]:
            c, target_of[u] = _best_target(u, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters,
                                           min_cos, shared, nbuf, cbuf, fn, sides, D, False)
            iheap_set(H, hpos, hstate, u, c)


@njit(cache=True)
def melax_loop(P, T, N0, vstart, vcount, refs, vbound, target, min_cos):
    """Collapse the cheapest vertex onto its target until at most `target` faces remain or no
    legal collapse is left. Returns the per-step record (as qem_loop). The queue holds every
    vertex once, keyed by its cost, and is updated in place."""
    nv, nf = len(P), len(T)
    t_alive, v_alive, mark, face_death, counters = E.new_state(nv, nf, vstart, vcount)
    rec = E.new_record(nv)
    shared = np.empty(2, np.int32)
    nbuf = np.empty(nv, np.int32)
    ring = np.empty(nv, np.int32)
    cbuf = np.empty(nv, np.float64)
    fn = np.empty((nv, 3))
    sides = np.empty((nv, 2), np.int32)
    D = np.empty((DOTS, DOTS))
    target_of = np.full(nv, -1, np.int32)
    H = np.empty((nv, 2))
    hpos, hstate = np.full(nv, -1, np.int32), np.zeros(1, np.int64)
    _queue_all(P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared, nbuf, cbuf,
               fn, sides, D, target_of, H, hpos, hstate)
    while not _steps(P, T, N0, vstart, vcount, refs, vbound, target, min_cos, t_alive, v_alive, mark, face_death,
                     counters, rec, shared, nbuf, ring, cbuf, fn, sides, D, target_of, H, hpos, hstate):
        refs = E.make_room(refs, vstart, vcount, v_alive, t_alive, counters)
    return E.loop_result(P, T, t_alive, rec, face_death, counters[E.STEP])


def run_melax(prep: Prepared, target: int, *, min_cos: float = 0.0):
    """The Melax loop on prepared arrays; min_cos: the flip threshold (see _engine)."""
    return melax_loop(prep.positions, prep.faces, prep.inputs, prep.vstart, prep.vcount, prep.refs,
                      prep.boundary_vertex, int(target), float(min_cos))


@njit(cache=True)
def _cost_to(u, v, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, cbuf, fn, sides, D):
    """cost(u, v) above; inf when u and v share no face."""
    n = _target_costs(u, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, cbuf, fn, sides, D)
    for i in range(n):
        if nbuf[i] == v:
            return cbuf[i]
    return np.inf


@njit(cache=True)
def _directed_min(P, T, t_alive, vstart, vcount, refs, edges):
    nv = len(vstart)
    mark, counters = np.zeros(nv, np.int32), np.zeros(5, np.int64)
    m = vcount.max() + 2
    nbuf, cbuf, fn, sides, D = (np.empty(m, np.int32), np.empty(m), np.empty((m, 3)), np.empty((m, 2), np.int32),
                                np.empty((DOTS, DOTS)))
    out = np.empty(len(edges))
    for e in range(len(edges)):
        a, b = edges[e, 0], edges[e, 1]
        out[e] = min(_cost_to(a, b, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, cbuf, fn, sides, D),
                     _cost_to(b, a, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, cbuf, fn, sides, D))
    return out


def melax_edge_costs(mesh):
    """((E, 2) edges, (E,) min(cost(u, v), cost(v, u))) of a manifold mesh (for a heatmap)."""
    prep = prepare(mesh, "melax")
    alive = np.ones(len(prep.faces), dtype=np.bool_)
    edges = mesh.edges()
    return edges, _directed_min(prep.positions, prep.faces, alive, prep.vstart, prep.vcount, prep.refs, edges)
