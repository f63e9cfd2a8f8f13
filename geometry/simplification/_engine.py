"""The mutable triangle mesh the greedy collapse loops edit in place (compiled with numba).

Every face keeps its three vertex ids; every vertex keeps a list of the faces around it as a
slice of one flat `refs` array (the vertex -> faces CSR of _rings.py to start with, each list
behind a two-entry header). Collapsing r into k writes k's new list (its faces plus r's, less
the one or two that vanish) at the end of `refs` instead of editing lists in place, and dead
faces stay in the lists, skipped when read: each collapse then costs O(valence), with no
allocation, and `refs` is compacted in place when full (make_room, by the headers). The
loops in qem.py and melax.py share the legality test and the collapse here.

A collapse is legal when (manifold in, manifold out):
- the link condition holds (Dey et al. 1999, as in geometry/connectivity/collapse.py): k and
  r have as many common neighbours as faces in common, the edge is not the middle of a
  tetrahedron-like fold, and an interior edge does not join two boundary vertices;
- no remaining face around k or r turns by more than arccos(min_cos), points away from its
  input normal, or loses its area (Garland & Heckbert 1997 call it mesh inversion);
- it does not remove the last faces of a component (a lone triangle stays a triangle).

counters: [tick for the vertex marks, used length of refs, faces alive, steps taken, the
longest face list written].

Speed (issue 13; 82k-face icosphere to 8,192 faces, 2-core Xeon): the loops' steps are
compiled without reference counting (_nrt=False; numba's incref/decref of the arrays passed
to and between the helpers were about 40 % of the loop's samples under perf) and allocate
nothing; indices are int32 (half the memory traffic of int64 in a loop that is all gathers);
the hot helpers are inlined (inline="always"); reading a vertex's list drops its dead faces in
place (neighbours), so lists stay short without a pass over all of them. What is left is
mostly waiting for memory, the quadric rows above all (prefetch_row). Prefetching the face
rows a step is about to read, all of them before the first is read (_prefetch.prefetch_faces: the
legality test's two lists, the re-costed neighbours' lists), made QEM's loop about 8 % and
Melax's about 5 % faster (interleaved runs, CPU time, icosphere level 6).

numba's on-disk cache (cache=True) keys a function on its own file only: after editing this
module (or _prepare.py, _heap.py, _prefetch.py, whose helpers the loops inline too), delete geometry/simplification/__pycache__/*.nbi and *.nbc, or the loops in qem.py and
melax.py keep the compiled copy of the old code they inlined.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._prefetch import prefetch_row

TICK, REFS_LEN, ALIVE_FACES, STEP, MAX_COUNT = 0, 1, 2, 3, 4
# a face whose doubled area falls below this fraction of its squared edge lengths is a sliver
# that rounding could flip either way: treated as a flip
_SLIVER = 1e-10
# input normals are stored as int16 multiples of 1 / NORMAL_SCALE (see _turns)
NORMAL_SCALE = 32767.0


@njit(cache=True, inline="always")
def unit_normal(P, T, f):
    """(unit normal of face f, twice its area); a zero normal for a face without area."""
    i, j, k = T[f, 0], T[f, 1], T[f, 2]
    ux, uy, uz = P[j, 0] - P[i, 0], P[j, 1] - P[i, 1], P[j, 2] - P[i, 2]
    vx, vy, vz = P[k, 0] - P[i, 0], P[k, 1] - P[i, 1], P[k, 2] - P[i, 2]
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    ln = np.sqrt(nx * nx + ny * ny + nz * nz)
    if ln == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    return nx / ln, ny / ln, nz / ln, ln


@njit(cache=True, inline="always")
def new_ticks(counters, mark, k):
    """k fresh consecutive values for the int32 vertex marks (the first returned); all marks
    are cleared when the counter would overflow (no caller keeps a tick across calls)."""
    if counters[TICK] > 2**31 - 8:
        mark[:] = 0
        counters[TICK] = 0
    t = counters[TICK] + 1
    counters[TICK] += k
    return t


@njit(cache=True, inline="always")
def neighbours(v, T, t_alive, vstart, vcount, refs, mark, counters, out):
    """The distinct neighbours of v, written to out[:n] (a buffer of V entries), in the order of
    v's face list; returns n. Dead faces are dropped from v's list on the way."""
    t = new_ticks(counters, mark, 1)
    mark[v] = t
    n = 0
    s = vstart[v]
    live = s
    for j in range(s, s + vcount[v]):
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
    vcount[v] = live - s
    return n


@njit(cache=True, inline="always")
def face_unit_normal(P, F, f):
    """The unit normal of face f, zero where the sine at the first corner is below 1e-12: the
    products of geometry.normals.face_normals when these loops took their normals from it,
    in its order (its einsum over rows of three summed the squares as (x² + z²) + y²), so
    results equal those made then; computed here, they stay so whatever face_normals does."""
    i, j, k = F[f, 0], F[f, 1], F[f, 2]
    ux, uy, uz = P[j, 0] - P[i, 0], P[j, 1] - P[i, 1], P[j, 2] - P[i, 2]
    vx, vy, vz = P[k, 0] - P[i, 0], P[k, 1] - P[i, 1], P[k, 2] - P[i, 2]
    cx, cy, cz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    length = np.sqrt((cx * cx + cz * cz) + cy * cy)
    scale = np.sqrt(((ux * ux + uz * uz) + uy * uy) * ((vx * vx + vz * vz) + vy * vy))
    if length <= 1e-12 * scale:
        return 0.0, 0.0, 0.0
    return cx / length, cy / length, cz / length


@njit(cache=True, inline="always")
def _turns(P, f, T, N0, moved, px, py, pz, min_cos):
    """Whether moving vertex `moved` of face f to p flips the face (against its current normal,
    or its input normal: many small turns must not add up to a flip) or makes it a sliver
    (scalar arithmetic: small temporary arrays would cost an allocation each).

    N0 = (input positions, input faces, input unit normals as int16 multiples of 1/32767): the
    stored normals decide the sign of n1 · N0[f] unless it is within their rounding error,
    3e-5 |n1| (|component error| <= 0.5 / 32767, times sqrt 3), and only then is the float64
    normal recomputed from the input mesh, so the test is the float64 test exactly, for a
    quarter of the memory of an (F, 3) float64 array (which was two thirds of the input's)."""
    i, j, k = T[f, 0], T[f, 1], T[f, 2]
    ax, ay, az = P[i, 0], P[i, 1], P[i, 2]
    bx, by, bz = P[j, 0], P[j, 1], P[j, 2]
    cx, cy, cz = P[k, 0], P[k, 1], P[k, 2]
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    n0x, n0y, n0z = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    if i == moved:
        ax, ay, az = px, py, pz
    elif j == moved:
        bx, by, bz = px, py, pz
    else:
        cx, cy, cz = px, py, pz
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    wx, wy, wz = cx - bx, cy - by, cz - bz
    n1x, n1y, n1z = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    l1 = np.sqrt(n1x * n1x + n1y * n1y + n1z * n1z)
    if l1 <= _SLIVER * (ux * ux + uy * uy + uz * uz + vx * vx + vy * vy + vz * vz + wx * wx + wy * wy + wz * wz):
        return True
    Nq = N0[2]
    dq = (n1x * Nq[f, 0] + n1y * Nq[f, 1] + n1z * Nq[f, 2]) * (1.0 / NORMAL_SCALE)
    if abs(dq) <= 3e-5 * l1:
        mx, my, mz = face_unit_normal(N0[0], N0[1], f)
        if n1x * mx + n1y * my + n1z * mz <= 0:
            return True
    elif dq < 0:
        return True
    if min_cos == 0.0:  # the default: 0 · l0 · l1 is 0 (lengths are finite), so skip a square root
        return n0x * n1x + n0y * n1y + n0z * n1z <= 0.0
    l0 = np.sqrt(n0x * n0x + n0y * n0y + n0z * n0z)
    return n0x * n1x + n0y * n1y + n0z * n1z <= min_cos * l0 * l1


@njit(cache=True, _nrt=False, error_model="numpy")
def check_collapse(k, r, px, py, pz, P, T, N0, t_alive, vstart, vcount, refs, vbound, mark, counters, min_cos,
                   shared, ahead):
    """Can r collapse into k, k moving to p? Returns the faces they share (1 or 2, in
    shared[:2]), 0 when k and r are no longer an edge, -1 when the collapse is illegal (any
    non-positive value: callers only ask "legal or not").

    One pass over r's faces, then one over k's: a face holding both is shared; every other
    one moves, so it takes the flip test, counts towards "something is left", and gives its
    vertices to the common-neighbour count (the link condition). The rows of `ahead` (the
    quadrics, for QEM) of the vertices met are prefetched: the loop reads them next."""
    tb = new_ticks(counters, mark, 2)
    ta = tb + 1  # tb: a neighbour of r; ta: a common neighbour, counted
    nshared, others = 0, 0
    c0, c1 = -1, -1  # the opposite vertices of the shared faces
    for j in range(vstart[r], vstart[r] + vcount[r]):
        f = refs[j]
        if not t_alive[f]:
            continue
        i0, i1, i2 = T[f, 0], T[f, 1], T[f, 2]
        for w in (i0, i1, i2):
            if mark[w] != tb:
                mark[w] = tb
                prefetch_row(ahead, w)
        if i0 == k or i1 == k or i2 == k:
            if nshared == 2:
                return -1  # an edge of three faces: never produced from manifold input
            shared[nshared] = f
            c = i0 if i0 != k and i0 != r else (i1 if i1 != k and i1 != r else i2)
            if nshared == 0:
                c0 = c
            else:
                c1 = c
            nshared += 1
        else:
            others += 1
            if _turns(P, f, T, N0, r, px, py, pz, min_cos):
                return -1
    if nshared == 0:
        return 0
    if nshared == 2 and vbound[k] and vbound[r]:
        return -1  # would pinch the surface at one vertex
    # common neighbours of k and r must be exactly the opposite vertices of the shared faces
    mark[k], mark[r] = ta, ta
    common = 0
    fold_k = False
    for j in range(vstart[k], vstart[k] + vcount[k]):
        f = refs[j]
        if not t_alive[f]:
            continue
        i0, i1, i2 = T[f, 0], T[f, 1], T[f, 2]
        for w in (i0, i1, i2):
            if mark[w] == tb:
                mark[w] = ta
                common += 1
            elif mark[w] != ta:
                prefetch_row(ahead, w)
        if i0 == r or i1 == r or i2 == r:
            continue
        others += 1
        if nshared == 2 and (i0 == c0 or i1 == c0 or i2 == c0) and (i0 == c1 or i1 == c1 or i2 == c1):
            fold_k = True
        if _turns(P, f, T, N0, k, px, py, pz, min_cos):
            return -1
    if others == 0:
        return -1  # the last face(s) of a component: a vertex would be left with nothing around it
    if common != nshared:
        return -1
    if fold_k:
        # triangles (k, c0, c1) and (r, c0, c1) both present: the edge is the middle of a fold
        for j in range(vstart[r], vstart[r] + vcount[r]):
            f = refs[j]
            if t_alive[f] and f != shared[0] and f != shared[1]:
                i0, i1, i2 = T[f, 0], T[f, 1], T[f, 2]
                if (i0 == c0 or i1 == c0 or i2 == c0) and (i0 == c1 or i1 == c1 or i2 == c1):
                    return -1
    return nshared


@njit(cache=True)
def make_room(refs, vstart, vcount, v_alive, t_alive, counters):
    """Compact refs in place (the lists in the order they lie, each behind its header: a header
    whose vertex is dead or whose list has moved on marks garbage), dropping dead faces; refs
    is reallocated only when that leaves too little room. Called between steps, outside the
    loops' no-refcount part; no second copy of refs, so no peak of twice its size."""
    n, j, end = 0, 0, counters[REFS_LEN]
    while j < end:
        v, cap = -refs[j] - 1, refs[j + 1]
        if v_alive[v] and vstart[v] == j + 2:
            s = vstart[v]
            m = n + 2
            for i in range(s, s + vcount[v]):
                if t_alive[refs[i]]:
                    refs[m] = refs[i]
                    m += 1
            refs[n], refs[n + 1] = -(v + 1), m - n - 2
            vstart[v] = n + 2
            vcount[v] = m - n - 2
            n = m
        j += 2 + cap
    counters[REFS_LEN] = n
    if not needs_room(refs, counters):
        return refs
    out = np.empty(n + n // 2 + 4 * counters[MAX_COUNT] + 16, refs.dtype)
    out[:n] = refs[:n]
    return out


@njit(cache=True, inline="always")
def needs_room(refs, counters):
    """Whether the next collapse might not fit: it appends a header and at most two lists of
    MAX_COUNT."""
    return counters[REFS_LEN] + 2 + 2 * counters[MAX_COUNT] > len(refs)


@njit(cache=True, _nrt=False, error_model="numpy")
def apply_collapse(k, r, px, py, pz, nshared, shared, P, T, t_alive, v_alive, vstart, vcount, refs,
                   vbound, counters, face_death):
    """Collapse r into k (k moves to p); refs must have room (needs_room false)."""
    step = counters[STEP]
    for s in range(nshared):
        t_alive[shared[s]] = False
        face_death[shared[s]] = step
    counters[ALIVE_FACES] -= nshared
    n = counters[REFS_LEN] + 2  # after k's new header
    start = n
    for v in (np.int64(k), np.int64(r)):
        for j in range(vstart[v], vstart[v] + vcount[v]):
            f = refs[j]
            if not t_alive[f]:
                continue
            for c in range(3):
                if T[f, c] == r:
                    T[f, c] = k
            refs[n] = f
            n += 1
    refs[start - 2], refs[start - 1] = -(k + 1), n - start
    vstart[k] = start
    vcount[k] = n - start
    counters[MAX_COUNT] = max(counters[MAX_COUNT], n - start)
    counters[REFS_LEN] = n
    vcount[r] = 0
    v_alive[r] = False
    vbound[k] = vbound[k] or vbound[r]
    P[k, 0], P[k, 1], P[k, 2] = px, py, pz
    counters[STEP] += 1


@njit(cache=True, inline="always")
def argmin_finite(costs, n):
    """Index of the smallest finite costs[:n], -1 when none is (the loops' "next cheapest
    target" when the cheaper ones were illegal: those are set to inf)."""
    k = -1
    for i in range(n):
        if costs[i] < np.inf and (k < 0 or costs[i] < costs[k]):
            k = i
    return k


@njit(cache=True)
def new_state(nv, nf, vstart, vcount):
    """A loop's state: (t_alive, v_alive, mark, face_death, counters)."""
    counters = np.zeros(5, np.int64)
    counters[REFS_LEN] = vstart[-1] + vcount[-1] if nv else 0
    counters[ALIVE_FACES] = nf
    for v in range(nv):
        counters[MAX_COUNT] = max(counters[MAX_COUNT], vcount[v])
    return (np.ones(nf, np.bool_), np.ones(nv, np.bool_), np.zeros(nv, np.int32),
            np.full(nf, np.iinfo(np.int32).max, np.int32), counters)


@njit(cache=True)
def new_record(nv):
    """Room for nv steps: (kept, removed, cost, position, t, faces_removed)."""
    return (np.empty(nv, np.int32), np.empty(nv, np.int32), np.empty(nv, np.float64), np.empty((nv, 3)),
            np.zeros(nv, np.float64), np.empty(nv, np.int8))


@njit(cache=True, inline="always")
def record_step(rec, s, kept, removed, cost, x, y, z, t, faces_removed):
    rec[0][s], rec[1][s], rec[2][s], rec[4][s], rec[5][s] = kept, removed, cost, t, faces_removed
    rec[3][s, 0], rec[3][s, 1], rec[3][s, 2] = x, y, z


@njit(cache=True)
def loop_result(P, T, t_alive, rec, face_death, n):
    """What every loop returns: the edited mesh, the record of its n steps, face deaths."""
    return (P, T, t_alive, rec[0][:n], rec[1][:n], rec[2][:n], rec[3][:n], rec[4][:n], rec[5][:n], face_death)


@njit(cache=True)
def replay_attributes(attr, kept, removed, t):
    """Carry per-vertex attributes through the collapses in order: the kept vertex takes the
    linear interpolation (1 - t) a[kept] + t a[removed] along the collapsed edge."""
    for s in range(len(kept)):
        a, b = kept[s], removed[s]
        for c in range(attr.shape[1]):
            attr[a, c] = (1.0 - t[s]) * attr[a, c] + t[s] * attr[b, c]
    return attr
