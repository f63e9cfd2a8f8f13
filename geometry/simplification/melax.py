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
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import _engine as E
from ._heap import iheap_remove, iheap_set, top
from ._prepare import Prepared, prepare


@njit(cache=True, inline="always")
def _gather(u, P, T, t_alive, vstart, vcount, refs, fids, fn):
    """The live faces at u into fids[:n] and their unit normals into fn[:n]; returns n."""
    n = 0
    for j in range(vstart[u], vstart[u] + vcount[u]):
        f = refs[j]
        if t_alive[f]:
            fids[n] = f
            fn[n, 0], fn[n, 1], fn[n, 2], _ = E.unit_normal(P, T, f)
            n += 1
    return n


@njit(cache=True, inline="always")
def _cost_gathered(u, v, P, T, fids, fn, n):
    # the formula, over u's faces gathered once (normals computed once per vertex, not per target)
    s0, s1 = -1, -1
    for i in range(n):
        f = fids[i]
        if T[f, 0] == v or T[f, 1] == v or T[f, 2] == v:
            if s0 < 0:
                s0 = i
            else:
                s1 = i
    if s0 < 0:
        return np.inf
    if s1 < 0:
        s1 = s0  # a boundary edge: one face contains both
    curvature = 0.0
    for i in range(n):
        m = min(1.0 - (fn[i, 0] * fn[s0, 0] + fn[i, 1] * fn[s0, 1] + fn[i, 2] * fn[s0, 2]),
                1.0 - (fn[i, 0] * fn[s1, 0] + fn[i, 1] * fn[s1, 1] + fn[i, 2] * fn[s1, 2]))
        curvature = max(curvature, m)
    dx, dy, dz = P[u, 0] - P[v, 0], P[u, 1] - P[v, 1], P[u, 2] - P[v, 2]
    return np.sqrt(dx * dx + dy * dy + dz * dz) * curvature


@njit(cache=True)
def melax_cost(u, v, P, T, t_alive, vstart, vcount, refs):
    """cost(u, v) above; inf when u and v share no face."""
    fids = np.empty(vcount[u], np.int32)
    fn = np.empty((vcount[u], 3))
    n = _gather(u, P, T, t_alive, vstart, vcount, refs, fids, fn)
    return _cost_gathered(u, v, P, T, fids, fn, n)


@njit(cache=True, _nrt=False, error_model="numpy")
def _best_target(u, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared,
                 nbuf, cbuf, fids, fn, legal_only):
    """(cost, v) of u's cheapest target (the cheapest legal one when legal_only); v = -1: none."""
    n = E.neighbours(u, T, t_alive, vstart, vcount, refs, mark, counters, nbuf)
    nf = _gather(u, P, T, t_alive, vstart, vcount, refs, fids, fn)
    best, target = np.inf, -1
    for i in range(n):
        cbuf[i] = _cost_gathered(u, nbuf[i], P, T, fids, fn, nf)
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
           counters, rec, shared, nbuf, ring, cbuf, fids, fn, target_of, H, hpos, hstate):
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
        ns = E.check_collapse(v, u, P[v, 0], P[v, 1], P[v, 2], P, T, N0, t_alive, vstart, vcount, refs, vbound,
                              mark, counters, min_cos, shared, P)
        if ns <= 0:
            best, v = _best_target(u, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters,
                                   min_cos, shared, nbuf, cbuf, fids, fn, True)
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
        # every former neighbour of u (v among them) has new faces around it: re-cost it
        for i in range(nr):
            w = ring[i]
            cw, tw = _best_target(w, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos,
                                  shared, nbuf, cbuf, fids, fn, False)
            target_of[w] = tw
            if tw >= 0:
                iheap_set(H, hpos, hstate, w, cw)
            else:
                iheap_remove(H, hpos, hstate, w)
    return True


@njit(cache=True, _nrt=False, error_model="numpy")
def _queue_all(P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared, nbuf, cbuf,
               fids, fn, target_of, H, hpos, hstate):
    for u in range(len(vstart)):
        if vcount[u]:
            c, target_of[u] = _best_target(u, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters,
                                           min_cos, shared, nbuf, cbuf, fids, fn, False)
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
    fids = np.empty(nv, np.int32)
    fn = np.empty((nv, 3))
    target_of = np.full(nv, -1, np.int32)
    H = np.empty((nv, 2))
    hpos, hstate = np.full(nv, -1, np.int32), np.zeros(1, np.int64)
    _queue_all(P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared, nbuf, cbuf,
               fids, fn, target_of, H, hpos, hstate)
    while not _steps(P, T, N0, vstart, vcount, refs, vbound, target, min_cos, t_alive, v_alive, mark, face_death,
                     counters, rec, shared, nbuf, ring, cbuf, fids, fn, target_of, H, hpos, hstate):
        refs = E.make_room(refs, vstart, vcount, v_alive, t_alive, counters)
    return E.loop_result(P, T, t_alive, rec, face_death, counters[E.STEP])


def run_melax(prep: Prepared, target: int, *, min_cos: float = 0.0):
    """The Melax loop on prepared arrays; min_cos: the flip threshold (see _engine)."""
    return melax_loop(prep.positions, prep.faces, prep.inputs, prep.vstart, prep.vcount, prep.refs,
                      prep.boundary_vertex, int(target), float(min_cos))


@njit(cache=True)
def _directed_min(P, T, t_alive, vstart, vcount, refs, edges):
    out = np.empty(len(edges))
    for e in range(len(edges)):
        a, b = edges[e, 0], edges[e, 1]
        out[e] = min(melax_cost(a, b, P, T, t_alive, vstart, vcount, refs),
                     melax_cost(b, a, P, T, t_alive, vstart, vcount, refs))
    return out


def melax_edge_costs(mesh):
    """((E, 2) edges, (E,) min(cost(u, v), cost(v, u))) of a manifold mesh (for a heatmap)."""
    prep = prepare(mesh, "melax")
    alive = np.ones(len(prep.faces), dtype=np.bool_)
    edges = mesh.edges()
    return edges, _directed_min(prep.positions, prep.faces, alive, prep.vstart, prep.vcount, prep.refs, edges)
