"""Quadric error metrics (Garland & Heckbert 1997): greedy edge collapse by a priority queue.

Every vertex carries the sum of the squared-distance quadrics of the planes of its faces; an
edge's cost is the summed quadric at the edge's best point, the solution of the
3x3 system ∇Q = 0, or, when that system is ill-conditioned (a flat or cylindrical
neighbourhood), the best of the two endpoints and the midpoint, as the paper does. Boundary
edges add a penalty plane through the edge, perpendicular to its face, weighted by
`boundary_weight` times what a face's plane weighs (1, or the squared edge length for area
weighting), so boundaries keep their shape; collapses that break the link condition or flip a
face are rejected (_engine.py).

Weighting: each plane counts once ("uniform", the default, as in Garland & Heckbert 1997) or by
its face's area ("area", Garland 1999's thesis: independent of the tessellation). Measured at
10 % of the faces (symmetric Hausdorff / RMS, fractions of the diagonal, 100k samples): spot
0.0076 / 0.00167 uniform against 0.0100 / 0.00159 by area, the bunny 0.0098 / 0.00223 against
0.0104 / 0.00195, bob 0.0031 / 0.00079 against 0.0039 / 0.00076; at 3 % and 20 % too uniform
had the smaller Hausdorff error on all three, area the smaller RMS error. Area weighting lets a
detail made of small faces go cheaply (spot's largest error sat where its faces are a
fourteenth of the median area), and the Hausdorff error is a maximum. fast-simplification and
pyfqmr (Forstmann's code), whose errors the issue compares with ours, add unit-normal planes too.

The loop takes the cheapest edge from a queue of vertices keyed by their cheapest edge
(qem_loop), updating the affected neighbours' keys in place after each collapse.
It is compiled with numba (cache=True): the sequential queue is a loop that numpy cannot
express (see benchmarks/simplify.py for the batched numpy alternative, measured).

Attributes (UVs, normals, colours) are carried by linear interpolation along each collapsed
edge, at the parameter of the new position's projection onto the edge (normals renormalized
by the caller if they want unit length); they do not enter the quadric. Per-corner attributes
(an OBJ file's vt / vn, with seams) are interpolated after the collapses (wedges.py); their
seams add penalty planes as boundaries do (`seam_weight`), so the charts keep their outlines.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from . import _engine as E
from . import _prefetch as PF
from ._heap import iheap_remove, iheap_set, top
from ._prepare import (DEFAULT_WEIGHTING, WEIGHTINGS, Prepared, check_weighting, edge_cost, plane_quadrics,
                       vertex_quadrics)

__all__ = ["DEFAULT_WEIGHTING", "WEIGHTINGS", "check_weighting", "edge_cost", "plane_quadrics", "qem_edge_costs",
           "qem_loop", "run_qem", "vertex_quadrics"]


@intrinsic
def cost_key(typingctx, x):
    """The cost cache's key of a cost: the top 16 bits of its float32 bits, sign cleared (a cost
    is >= 0, or -0). Non-decreasing in the cost (float32 rounding is monotone, and so are the
    bits of floats >= 0 read as integers), so a strictly smaller key means a strictly smaller
    cost: 8 exponent bits (no cost under- or overflows it) and 7 of mantissa. Infinities and
    NaNs get keys above every finite cost's. 16 bits and not a float32: 6 bytes a face instead
    of 12 kept QEM's memory peak at 3.8x the input instead of 4.0x (torus of 100k faces), for
    about 3 % more loop time (more near-ties costed exactly)."""
    def codegen(context, builder, sig, args):
        bits = builder.bitcast(builder.fptrunc(args[0], ir.FloatType()), ir.IntType(32))
        bits = builder.and_(bits, ir.Constant(ir.IntType(32), 0x7FFFFFFF))
        return builder.trunc(builder.lshr(bits, ir.Constant(ir.IntType(32), 16)), ir.IntType(16))
    return types.uint16(types.float64), codegen


@njit(cache=True, inline="always")
def _corners(T, f, u):
    """(cu, cn, cp): the corners of u in face f, of the vertex after it and of the one before.
    The cost cache's slot s of a face holds the key of the edge from its corner s to corner
    s + 1: u's edge to T[f, cn] is slot cu, its edge to T[f, cp] slot cp."""
    cu = 0 if T[f, 0] == u else (1 if T[f, 1] == u else 2)
    cn = cu + 1 if cu < 2 else 0
    return cu, cn, cn + 1 if cn < 2 else 0


@njit(cache=True, inline="always")
def _best_edge(u, Q, P, T, t_alive, vstart, vcount, refs, mark, counters, out, pos, C, vc):
    """(number of neighbours, cost, v) of u's cheapest edge, its neighbours written to out as
    E.neighbours does (same order, dead faces dropped from u's list), their costs to vc, and
    every edge's key to both of its slots in the cost cache C (cost_key). Each edge is costed
    as its far end is found: the far end's quadric (the loop's most frequent cache miss) then
    loads while the list is still being read."""
    t = E.new_ticks(counters, mark, 1)
    mark[u] = t
    n = 0
    best, target = np.inf, -1
    s = vstart[u]
    live = s
    for j in range(s, s + vcount[u]):
        f = refs[j]
        if not t_alive[f]:
            continue
        refs[live] = f
        live += 1
        cu, cn, cp = _corners(T, f, u)
        for c in range(3):
            w = T[f, c]
            if w == u:
                continue
            if mark[w] != t:
                mark[w] = t
                out[n] = w
                cw = edge_cost(Q, P, u, w, pos)
                vc[n] = cw
                n += 1
                if cw < best:
                    best, target = cw, w
            else:  # met in an earlier face: a few neighbours, so a scan (a per-vertex array of
                # costs would be touched all over: its pages count in the memory peak)
                i = 0
                while out[i] != w:
                    i += 1
                cw = vc[i]
            C[f, cu if c == cn else c] = cost_key(cw)
    vcount[u] = live - s
    return n, best, target


@njit(cache=True, inline="always")
def _cached_min(u, T, t_alive, vstart, vcount, refs, C):
    """(the smallest key of u's edges in the cost cache, its far end, whether another far end
    has it too), the far end first in neighbour order; dead faces dropped from u's list."""
    fmin = np.uint16(0xFFFF)  # above every key (cost_key clears the top bit)
    x1, tie = -1, False
    s = vstart[u]
    live = s
    for j in range(s, s + vcount[u]):
        f = refs[j]
        if not t_alive[f]:
            continue
        refs[live] = f
        live += 1
        cu, cn, cp = _corners(T, f, u)
        for slot, c in ((cu, cn), (cp, cp)):
            v = C[f, slot]
            if v <= fmin:
                x = T[f, c]
                if v < fmin:
                    fmin, x1, tie = v, x, False
                elif x != x1:
                    tie = True
    vcount[u] = live - s
    return fmin, x1, tie


@njit(cache=True, inline="always")
def _cached_pick(u, fmin, x1, tie, Q, P, T, vstart, vcount, refs, mark, counters, C, pos):
    """(cost, v) of u's cheapest edge exactly as _best_edge finds it (the first strict minimum
    of the float64 costs in neighbour order), from _cached_min's answer: keys are monotone, so
    every edge of a larger key costs strictly more and the minimum is among the edges of the
    smallest key (equal costs have equal keys). One far end has it (nearly always): one exact
    cost, not one per neighbour; when several do, they are all costed, in neighbour order."""
    if not tie:  # the one candidate; an infinite or NaN cost is no edge, as in _best_edge
        if x1 >= 0:
            cw = edge_cost(Q, P, u, x1, pos)
            if cw < np.inf:
                return cw, x1
        return np.inf, -1
    t = E.new_ticks(counters, mark, 1)
    best, target = np.inf, -1
    for j in range(vstart[u], vstart[u] + vcount[u]):  # the same faces in the same order
        f = refs[j]
        cu, cn, cp = _corners(T, f, u)
        for c in range(3):
            if c != cu and C[f, cu if c == cn else c] == fmin:
                w = T[f, c]
                if mark[w] != t:
                    mark[w] = t
                    cw = edge_cost(Q, P, u, w, pos)
                    if cw < best:
                        best, target = cw, w
    return best, target


@njit(cache=True, _nrt=False, error_model="numpy")
def _best_legal(u, Q, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos, shared,
                nbuf, cbuf, pos):
    """(cost, v) of u's cheapest edge whose collapse is legal; v = -1 when none is."""
    n = E.neighbours(u, T, t_alive, vstart, vcount, refs, mark, counters, nbuf)
    for i in range(n):
        cbuf[i] = edge_cost(Q, P, u, nbuf[i], pos)
    for _ in range(n):
        k = E.argmin_finite(cbuf, n)
        if k < 0:
            break
        v = nbuf[k]
        edge_cost(Q, P, u, v, pos)
        if E.check_collapse(u, v, pos[0], pos[1], pos[2], P, T, N0, t_alive, vstart, vcount, refs, vbound,
                            mark, counters, min_cos, shared, Q) > 0:
            return cbuf[k], v
        cbuf[k] = np.inf
    return np.inf, -1


@njit(cache=True, _nrt=False, error_model="numpy")
def _initial_costs(Q, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, best, target_of, pos, C, vc,
                   H, hpos, hstate):
    """Every edge costed once, kept by both ends if cheapest, its key written to its slots in
    the cost cache C (by its smaller end; vc: scratch). Edges in lexicographic order (each
    vertex's larger neighbours sorted): among equal costs a vertex keeps its lowest-numbered
    neighbour, as the loop always has. Then every vertex with an edge is queued."""
    for a in range(len(vstart)):
        n = E.neighbours(a, T, t_alive, vstart, vcount, refs, mark, counters, nbuf)
        m = 0
        for i in range(n):  # the neighbours above a, in ascending order (insertion: few)
            w = nbuf[i]
            if w > a:
                j = m
                while j > 0 and nbuf[j - 1] > w:
                    nbuf[j] = nbuf[j - 1]
                    j -= 1
                nbuf[j] = w
                m += 1
        for i in range(m):
            b = nbuf[i]
            c = edge_cost(Q, P, a, b, pos)
            vc[i] = c
            if c < best[a]:
                best[a], target_of[a] = c, b
            if c < best[b]:
                best[b], target_of[b] = c, a
        for j in range(vstart[a], vstart[a] + vcount[a]):
            f = refs[j]
            ca, cn, cp = _corners(T, f, a)
            for slot, c in ((ca, cn), (cp, cp)):
                w = T[f, c]
                if w > a:
                    i = 0
                    while nbuf[i] != w:
                        i += 1
                    C[f, slot] = cost_key(vc[i])
    for v in range(len(best)):
        if target_of[v] >= 0:
            iheap_set(H, hpos, hstate, v, best[v])


@njit(cache=True, _nrt=False, error_model="numpy")
def _steps(P, T, N0, Q, vstart, vcount, refs, vbound, target, max_cost, min_cos, t_alive, v_alive, mark,
           face_death, counters, rec, recost, target_of, pos, shared, ring, nbuf, cbuf, H, hpos,
           hstate, C):
    """The collapses, until done (True) or refs needs room (False: qem_loop makes it, outside
    this function, and calls again). Compiled without reference counting (_nrt=False): it
    allocates nothing, and the increfs and decrefs of the arrays its inlined helpers pass
    around took about 40 % of the loop's time."""
    while counters[E.ALIVE_FACES] > target and hstate[0] > 0:
        if E.needs_room(refs, counters):
            return False
        a, c = top(H)
        b = target_of[a]
        if c > max_cost:
            break
        PF.prefetch_faces(np.int64(b), T, vstart, vcount, refs)  # the legality test's faces
        PF.prefetch_faces(np.int64(a), T, vstart, vcount, refs)
        edge_cost(Q, P, a, b, pos)
        ns = E.check_collapse(a, b, pos[0], pos[1], pos[2], P, T, N0, t_alive, vstart, vcount, refs, vbound,
                              mark, counters, min_cos, shared, Q)
        if ns <= 0:
            c2, b2 = _best_legal(a, Q, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters,
                                 min_cos, shared, nbuf, cbuf, pos)
            recost[a] = True
            target_of[a] = b2
            if b2 < 0:
                iheap_remove(H, hpos, hstate, a)  # until a neighbour's collapse re-costs it
                continue
            if c2 > c:
                iheap_set(H, hpos, hstate, a, c2)
                continue
            b = b2
            edge_cost(Q, P, a, b, pos)
            ns = E.check_collapse(a, b, pos[0], pos[1], pos[2], P, T, N0, t_alive, vstart, vcount, refs, vbound,
                                  mark, counters, min_cos, shared, Q)
        dx, dy, dz = P[b, 0] - P[a, 0], P[b, 1] - P[a, 1], P[b, 2] - P[a, 2]
        dd = dx * dx + dy * dy + dz * dz
        t = ((pos[0] - P[a, 0]) * dx + (pos[1] - P[a, 1]) * dy + (pos[2] - P[a, 2]) * dz) / dd if dd > 0 else 0.0
        E.record_step(rec, counters[E.STEP], a, b, c, pos[0], pos[1], pos[2], min(max(t, 0.0), 1.0), ns)
        for j in range(10):
            Q[a, j] += Q[b, j]
        E.apply_collapse(a, b, pos[0], pos[1], pos[2], ns, shared, P, T, t_alive, v_alive, vstart, vcount, refs,
                         vbound, counters, face_death)
        iheap_remove(H, hpos, hstate, b)
        # a's cheapest edge now (the re-costs below change no quadric or position), its ring
        nr, ca, ta = _best_edge(a, Q, P, T, t_alive, vstart, vcount, refs, mark, counters, ring, pos, C, cbuf)
        ring[nr] = a
        # the neighbours to re-cost (their cheapest edge led to a or b, or was illegal), in ring
        # order, their face lists, then their faces requested first, all at once: re-costed one
        # after another, each waited for its list, then its faces, miss after miss
        m = 0
        for i in range(nr + 1):
            w = ring[i]
            if w == a or target_of[w] == a or target_of[w] == b or recost[w]:
                nbuf[m] = w
                m += 1
                PF.prefetch_at(refs, vstart[w])
        for i in range(m):
            w = nbuf[i]
            for j in range(vstart[w], vstart[w] + vcount[w]):
                PF.prefetch_at(C[:, 0], refs[j])
                PF.prefetch_at(T[:, 0], refs[j])
        # their smallest keys, and the quadric rows of the far ends to cost exactly requested
        # (ring[i], free now: that far end, -1 none, -2 a tie; cbuf[i]: the key)
        for i in range(m):
            w = nbuf[i]
            if w != a:
                fm, x1, tie = _cached_min(w, T, t_alive, vstart, vcount, refs, C)
                cbuf[i] = fm
                ring[i] = -2 if tie else x1
                if x1 >= 0 and not tie:
                    PF.prefetch_row(Q, x1)
        for i in range(m):
            w = nbuf[i]
            recost[w] = False
            if w == a:
                cw, tw = ca, ta
            else:
                cw, tw = _cached_pick(w, np.uint16(cbuf[i]), ring[i], ring[i] == -2, Q, P, T, vstart, vcount, refs,
                                      mark, counters, C, pos)
            target_of[w] = tw
            if tw >= 0:
                iheap_set(H, hpos, hstate, w, cw)
            else:
                iheap_remove(H, hpos, hstate, w)
    return True


@njit(cache=True)
def qem_loop(P, T, N0, Q, vstart, vcount, refs, vbound, target, max_cost, min_cos, C):
    """Collapse cheapest-first until at most `target` faces remain, the cheapest legal
    collapse costs more than max_cost, or none is legal. Returns the per-step record.

    The queue holds every vertex once, keyed by its cheapest edge (Garland & Heckbert queue the
    edges; this is a quarter of the entries, updated in place, so nothing stale is ever popped:
    the queue's traffic was the loop's largest cost). It stays exact because collapsing b into
    a only raises the costs of a's edges (a's quadric grows by b's, and a sum of nonnegative
    quadrics has no smaller minimum): a neighbour's cheapest edge changes only if it led to a
    or b, and only those neighbours are re-costed (plus those whose cheapest was illegal,
    whose surroundings just changed).

    Lazy re-costing (those neighbours left in the queue at their old key, a lower bound, and
    re-costed when they reach the top) was measured (issue 13, 82k-face icosphere, 2-core Xeon):
    no faster (CPU best of 11: 90 against 91 ms), and it reorders equal costs, so it is not used.

    Only the edges at a change cost in a collapse (Q and P change only at a), yet a re-costed
    neighbour used to cost all its ~6 edges in float64. C (F, 3), the cost cache, holds a
    16-bit monotone key of every edge's cost in each face's three slots (cost_key), written
    whenever an edge is costed (_initial_costs, then _best_edge of a: every edge whose cost can
    have changed, the faces renamed from b to a included); a neighbour's re-cost reads the keys
    and costs exactly only the edges of the smallest one, about 1.03 per re-cost instead of 6,
    with the same result to the bit (_cached_pick). Re-costing a vertex went from 152 to 76 ns
    (icosphere level 4, every vertex in random order), the loop about 8 % faster with the
    neighbours' lists prefetched (interleaved runs, CPU time, level 6)."""
    nv, nf = len(P), len(T)
    t_alive, v_alive, mark, face_death, counters = E.new_state(nv, nf, vstart, vcount)
    rec = E.new_record(nv)
    # recost[w]: w's queued edge is not its cheapest (that one was illegal) or it has none
    recost = np.zeros(nv, np.bool_)
    target_of = np.full(nv, -1, np.int32)
    best = np.full(nv, np.inf)
    pos = np.empty(3)
    shared = np.empty(2, np.int32)
    ring = np.empty(nv + 1, np.int32)
    nbuf = np.empty(nv, np.int32)
    cbuf = np.empty(nv, np.float64)
    H = np.empty((nv, 2))
    hpos, hstate = np.full(nv, -1, np.int32), np.zeros(1, np.int64)
    _initial_costs(Q, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, best, target_of, pos, C, cbuf,
                   H, hpos, hstate)
    while not _steps(P, T, N0, Q, vstart, vcount, refs, vbound, target, max_cost, min_cos, t_alive, v_alive,
                     mark, face_death, counters, rec, recost, target_of, pos, shared, ring, nbuf, cbuf, H,
                     hpos, hstate, C):
        refs = E.make_room(refs, vstart, vcount, v_alive, t_alive, counters)
    return E.loop_result(P, T, t_alive, rec, face_death, counters[E.STEP])


def run_qem(prep: Prepared, target: int, *, boundary_weight: float = 100.0, min_cos: float = 0.0,
            max_error: float = np.inf, weighting: str = DEFAULT_WEIGHTING, seams=None, seam_weight: float = 100.0):
    """The qem loop on prepared arrays; options: boundary penalty weight, the flip threshold
    (cosine between a face's normal before and after), the largest quadric cost accepted, the
    planes' weighting (WEIGHTINGS), attribute seams and their penalty weight."""
    q = vertex_quadrics(prep, float(boundary_weight), weighting, seams, float(seam_weight))
    return qem_loop(prep.positions, prep.faces, prep.inputs, q, prep.vstart, prep.vcount, prep.refs,
                    prep.boundary_vertex, int(target), float(max_error), float(min_cos),
                    np.empty((len(prep.faces), 3), np.uint16))


@njit(cache=True)
def qem_edge_costs(Q, P, edges):
    """(E,) the QEM cost of every edge (for a heatmap)."""
    out = np.empty(len(edges))
    pos = np.empty(3)
    for e in range(len(edges)):
        out[e] = edge_cost(Q, P, edges[e, 0], edges[e, 1], pos)
    return out
