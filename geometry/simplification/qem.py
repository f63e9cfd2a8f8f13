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
from numba import njit

from ..errors import GeometryError
from . import _engine as E
from ._heap import iheap_remove, iheap_set, top
from ._prepare import Prepared
from ._rings import unit_normals

# |det A| below this fraction of (trace A / 3)^3 means the optimal point is ill-determined
_ILL_CONDITIONED = 1e-10
# how each face's plane counts in its vertices' quadrics (see the module docstring)
WEIGHTINGS = ("uniform", "area")
DEFAULT_WEIGHTING = "uniform"


def plane_quadrics(p: np.ndarray, normals: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(K, 10) weight · (n nᵀ, n d, d²) for planes n·x + d = 0 through points p, unit n, as
    (a², ab, ac, ad, b², bc, bd, c², cd, d²)."""
    a, b, c = normals[:, 0], normals[:, 1], normals[:, 2]
    d = -np.einsum("ij,ij->i", normals, p)
    q = np.stack([a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d], axis=1)
    return q * weights[:, None]


def check_weighting(weighting) -> str:
    if weighting not in WEIGHTINGS:
        raise GeometryError(f"simplify('qem'): weighting must be one of {', '.join(WEIGHTINGS)}, got {weighting!r}")
    return weighting


def vertex_quadrics(prep: Prepared, boundary_weight: float, weighting: str = DEFAULT_WEIGHTING, seams=None,
                    seam_weight: float = 100.0) -> np.ndarray:
    """(V, 10) per-vertex quadrics: face planes, each of weight 1 ("uniform") or its area
    ("area"), plus boundary penalty planes of weight boundary_weight times what a face weighs
    there (1, or the squared edge length: the same units), and the same for `seams` ((S, 2)
    edges, (S,) the face on the side of each; wedges.seam_edges) with seam_weight."""
    area = check_weighting(weighting) == "area"
    p = prep.positions
    out = np.zeros((len(p), 10))
    _face_quadrics(p, prep.faces, out, area)
    if len(prep.boundary_edges) and boundary_weight > 0:
        _add_penalty_planes(out, prep, prep.boundary_edges, prep.boundary_faces, boundary_weight, area)
    if seams is not None and len(seams[0]) and seam_weight > 0:
        _add_penalty_planes(out, prep, seams[0], seams[1], seam_weight, area)
    return out


def _add_penalty_planes(out, prep: Prepared, edges, faces, weight: float, area: bool) -> None:
    # the plane through each edge perpendicular to its face (Garland & Heckbert 1997's penalty)
    p = prep.positions
    a, b = edges[:, 0], edges[:, 1]
    e = p[b] - p[a]
    m = np.cross(e, unit_normals(prep.inputs[0], prep.inputs[1], faces))
    lm = np.linalg.norm(m, axis=1)
    m /= np.where(lm > 0, lm, 1.0)[:, None]
    w = np.einsum("ij,ij->i", e, e) if area else np.ones(len(e))
    _scatter_add(out, edges, plane_quadrics(p[a], m, weight * w))


@njit(cache=True)
def _face_quadrics(P, F, out, area):
    # the plane quadric of every face (weight 1, or its area) added to its three vertices, in
    # one pass (the numpy form, ten bincounts over (3F, 10) temporaries, took 8x as long)
    for f in range(len(F)):
        nx, ny, nz, dbl = E.unit_normal(P, F, f)
        if dbl == 0.0:
            continue
        w = 0.5 * dbl if area else 1.0
        i, j, k = F[f, 0], F[f, 1], F[f, 2]
        d = -(nx * P[i, 0] + ny * P[i, 1] + nz * P[i, 2])
        q = (nx * nx, nx * ny, nx * nz, nx * d, ny * ny, ny * nz, ny * d, nz * nz, nz * d, d * d)
        for v in (i, j, k):
            for c in range(10):
                out[v, c] += w * q[c]


@njit(cache=True)
def _scatter_add(out, idx, q):
    # every vertex of row r of idx gains q[r]
    for r in range(idx.shape[0]):
        for c in range(idx.shape[1]):
            v = idx[r, c]
            for j in range(10):
                out[v, j] += q[r, j]


@njit(cache=True, inline="always")
def _q_eval(q, x, y, z):
    return (q[0] * x * x + 2 * q[1] * x * y + 2 * q[2] * x * z + 2 * q[3] * x + q[4] * y * y
            + 2 * q[5] * y * z + 2 * q[6] * y + q[7] * z * z + 2 * q[8] * z + q[9])


@njit(cache=True, inline="always")
def _sum_q(Q, a, b):
    # a tuple, not an array: no allocation per edge evaluated
    return (Q[a, 0] + Q[b, 0], Q[a, 1] + Q[b, 1], Q[a, 2] + Q[b, 2], Q[a, 3] + Q[b, 3], Q[a, 4] + Q[b, 4],
            Q[a, 5] + Q[b, 5], Q[a, 6] + Q[b, 6], Q[a, 7] + Q[b, 7], Q[a, 8] + Q[b, 8], Q[a, 9] + Q[b, 9])


@njit(cache=True, inline="always")
def edge_cost(Q, P, a, b, pos):
    """Cost of collapsing edge (a, b) and its best point (written to pos)."""
    q = _sum_q(Q, a, b)
    c00, c01, c02, c11, c12, c22 = q[0], q[1], q[2], q[4], q[5], q[7]
    m00 = c11 * c22 - c12 * c12
    m01 = c02 * c12 - c01 * c22
    m02 = c01 * c12 - c02 * c11
    det = c00 * m00 + c01 * m01 + c02 * m02
    tr = (c00 + c11 + c22) / 3.0
    if abs(det) > _ILL_CONDITIONED * tr * tr * tr and tr > 0:
        m11 = c00 * c22 - c02 * c02
        m12 = c01 * c02 - c00 * c12
        m22 = c00 * c11 - c01 * c01
        bx, by, bz = -q[3], -q[6], -q[8]
        pos[0] = (m00 * bx + m01 * by + m02 * bz) / det
        pos[1] = (m01 * bx + m11 * by + m12 * bz) / det
        pos[2] = (m02 * bx + m12 * by + m22 * bz) / det
        return max(_q_eval(q, pos[0], pos[1], pos[2]), 0.0)
    best = np.inf
    for s in range(3):
        w = 0.5 * s  # endpoint a, the midpoint, endpoint b
        x = (1 - w) * P[a, 0] + w * P[b, 0]
        y = (1 - w) * P[a, 1] + w * P[b, 1]
        z = (1 - w) * P[a, 2] + w * P[b, 2]
        c = _q_eval(q, x, y, z)
        if c < best:
            best = c
            pos[0], pos[1], pos[2] = x, y, z
    return max(best, 0.0)


@njit(cache=True, inline="always")
def _best_edge(u, Q, P, T, t_alive, vstart, vcount, refs, mark, counters, out, pos):
    """(number of neighbours, cost, v) of u's cheapest edge, its neighbours written to out as
    E.neighbours does (same order, dead faces dropped from u's list). Each edge is costed as
    its far end is found: the far end's quadric (the loop's most frequent cache miss) then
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
        for c in range(3):
            w = T[f, c]
            if mark[w] != t:
                mark[w] = t
                out[n] = w
                n += 1
                cw = edge_cost(Q, P, u, w, pos)
                if cw < best:
                    best, target = cw, w
    vcount[u] = live - s
    return n, best, target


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
def _initial_costs(Q, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, best, target_of, pos):
    """Every edge costed once, kept by both ends if cheapest. Edges in lexicographic order
    (each vertex's larger neighbours sorted): among equal costs a vertex keeps its
    lowest-numbered neighbour, as the loop always has."""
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
            if c < best[a]:
                best[a], target_of[a] = c, b
            if c < best[b]:
                best[b], target_of[b] = c, a


@njit(cache=True, _nrt=False, error_model="numpy")
def _queue_all(best, target_of, H, hpos, hstate):
    for v in range(len(best)):
        if target_of[v] >= 0:
            iheap_set(H, hpos, hstate, v, best[v])


@njit(cache=True, _nrt=False, error_model="numpy")
def _steps(P, T, N0, Q, vstart, vcount, refs, vbound, target, max_cost, min_cos, t_alive, v_alive, mark,
           face_death, counters, rec, recost, target_of, pos, shared, ring, nbuf, cbuf, H, hpos,
           hstate):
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
        nr, ca, ta = _best_edge(a, Q, P, T, t_alive, vstart, vcount, refs, mark, counters, ring, pos)
        ring[nr] = a
        for i in range(nr + 1):
            w = ring[i]
            if w == a or target_of[w] == a or target_of[w] == b or recost[w]:
                recost[w] = False
                if w == a:
                    cw, tw = ca, ta
                else:
                    _, cw, tw = _best_edge(w, Q, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, pos)
                target_of[w] = tw
                if tw >= 0:
                    iheap_set(H, hpos, hstate, w, cw)
                else:
                    iheap_remove(H, hpos, hstate, w)
    return True


@njit(cache=True)
def qem_loop(P, T, N0, Q, vstart, vcount, refs, vbound, target, max_cost, min_cos):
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
    no faster (CPU best of 11: 90 against 91 ms), and it reorders equal costs, so it is not used."""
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
    _initial_costs(Q, P, T, t_alive, vstart, vcount, refs, mark, counters, nbuf, best, target_of, pos)
    H = np.empty((nv, 2))
    hpos, hstate = np.full(nv, -1, np.int32), np.zeros(1, np.int64)
    _queue_all(best, target_of, H, hpos, hstate)
    while not _steps(P, T, N0, Q, vstart, vcount, refs, vbound, target, max_cost, min_cos, t_alive, v_alive,
                     mark, face_death, counters, rec, recost, target_of, pos, shared, ring, nbuf, cbuf, H,
                     hpos, hstate):
        refs = E.make_room(refs, vstart, vcount, v_alive, t_alive, counters)
    return E.loop_result(P, T, t_alive, rec, face_death, counters[E.STEP])


def run_qem(prep: Prepared, target: int, *, boundary_weight: float = 100.0, min_cos: float = 0.0,
            max_error: float = np.inf, weighting: str = DEFAULT_WEIGHTING, seams=None, seam_weight: float = 100.0):
    """The qem loop on prepared arrays; options: boundary penalty weight, the flip threshold
    (cosine between a face's normal before and after), the largest quadric cost accepted, the
    planes' weighting (WEIGHTINGS), attribute seams and their penalty weight."""
    q = vertex_quadrics(prep, float(boundary_weight), weighting, seams, float(seam_weight))
    return qem_loop(prep.positions, prep.faces, prep.inputs, q, prep.vstart, prep.vcount, prep.refs,
                    prep.boundary_vertex, int(target), float(max_error), float(min_cos))


@njit(cache=True)
def qem_edge_costs(Q, P, edges):
    """(E,) the QEM cost of every edge (for a heatmap)."""
    out = np.empty(len(edges))
    pos = np.empty(3)
    for e in range(len(edges)):
        out[e] = edge_cost(Q, P, edges[e, 0], edges[e, 1], pos)
    return out
