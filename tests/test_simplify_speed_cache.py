"""The shortcuts that make the collapse loops fast keep their results exact (issue 13):

- QEM's cost cache (qem.py): after collapses, every live face's three slots hold the key of
  their edge's current cost, and re-costing a vertex from the keys picks the same edge, at the
  same float64 cost, as costing all its edges (ties included: a flat grid's edges all cost 0);
- Melax's one-pass costs (melax._target_costs) equal the formula computed directly, with the
  face-pair matrix and without it (a vertex of more than DOTS faces)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from geometry.mesh import TriMesh
from geometry.primitives import grid, icosphere
from geometry.simplification import _engine as E
from geometry.simplification import melax, qem
from geometry.simplification._prepare import prepare


def _wavy_grid(n=24, amplitude=0.2):
    g = grid(n, n, size=2.0)
    p = g.positions.copy()
    p[:, 2] = amplitude * np.sin(3 * p[:, 0]) * np.cos(2 * p[:, 1])
    return TriMesh(p, g.faces)


def _partial_run(mesh, weighting="uniform"):
    """The loop's state after a few hundred collapses: (prep, Q, C, t_alive). Few enough that
    refs is never compacted or reallocated, so prep's arrays are the loop's."""
    prep = prepare(mesh, "qem")
    Q = qem.vertex_quadrics(prep, 100.0, weighting)
    C = np.empty((len(prep.faces), 3), np.uint16)
    target = len(prep.faces) - 2 * (len(prep.faces) // 30)
    out = qem.qem_loop(prep.positions, prep.faces, prep.inputs, Q, prep.vstart, prep.vcount, prep.refs,
                       prep.boundary_vertex, target, np.inf, 0.0, C)
    assert len(out[3]) > 0
    return prep, Q, C, out[2]


@njit
def _stale_slots(C, Q, P, T, t_alive):
    # live face slots whose key is not that of their edge's cost now
    pos = np.empty(3)
    bad = 0
    for f in range(len(T)):
        if t_alive[f]:
            for s in range(3):
                c = qem.edge_cost(Q, P, T[f, s], T[f, (s + 1) % 3], pos)
                if C[f, s] != qem.cost_key(c):
                    bad += 1
    return bad


@njit
def _compare_recosts(Q, P, T, t_alive, vstart, vcount, refs, mark, counters, C, nbuf):
    """(vertices whose cached re-cost differs from the full one, vertices re-costed, ties)."""
    pos = np.empty(3)
    wrong, n_checked, ties = 0, 0, 0
    for u in range(len(vstart)):
        n = E.neighbours(u, T, t_alive, vstart, vcount, refs, mark, counters, nbuf)
        if n == 0:
            continue
        best, target = np.inf, -1  # as the loop did before the cache: every edge, neighbour order
        for i in range(n):
            c = qem.edge_cost(Q, P, u, nbuf[i], pos)
            if c < best:
                best, target = c, nbuf[i]
        fmin, x1, tie = qem._cached_min(u, T, t_alive, vstart, vcount, refs, C)
        c2, t2 = qem._cached_pick(u, fmin, x1, tie, Q, P, T, vstart, vcount, refs, mark, counters, C, pos)
        n_checked += 1
        ties += tie
        if t2 != target or not (c2 == best or (math.isinf(c2) and math.isinf(best))):
            wrong += 1
    return wrong, n_checked, ties


CASES = [("icosphere", lambda: icosphere(3), "uniform"), ("icosphere-area", lambda: icosphere(3), "area"),
         ("wavy-grid", _wavy_grid, "uniform"), ("flat-grid", lambda: _wavy_grid(amplitude=0.0), "uniform")]


@pytest.mark.parametrize("name, make, weighting", CASES, ids=[c[0] for c in CASES])
def test_the_cost_cache_holds_every_live_edge_after_collapses(name, make, weighting):
    prep, Q, C, alive = _partial_run(make(), weighting)
    assert _stale_slots(C, Q, prep.positions, prep.faces, alive) == 0
    # the check sees a stale slot
    f = int(np.flatnonzero(alive)[0])
    C[f, 1] ^= 1
    assert _stale_slots(C, Q, prep.positions, prep.faces, alive) == 1


@pytest.mark.parametrize("name, make, weighting", CASES, ids=[c[0] for c in CASES])
def test_a_cached_recost_picks_what_costing_every_edge_picks(name, make, weighting):
    prep, Q, C, alive = _partial_run(make(), weighting)
    nv = len(prep.vstart)
    mark, counters = np.zeros(nv, np.int32), np.zeros(5, np.int64)
    wrong, n, ties = _compare_recosts(Q, prep.positions, prep.faces, alive, prep.vstart, prep.vcount, prep.refs,
                                      mark, counters, C, np.empty(nv, np.int32))
    assert n > 0.5 * nv
    assert wrong == 0
    if name == "flat-grid":
        assert ties > 0  # the path that costs several edges exactly was taken
    # a cache that lies changes picks: the comparison can fail
    C[alive] = np.random.default_rng(0).integers(0, 0x7F80, (int(alive.sum()), 3), dtype=np.uint16)
    wrong, _, _ = _compare_recosts(Q, prep.positions, prep.faces, alive, prep.vstart, prep.vcount, prep.refs,
                                   mark, counters, C, np.empty(nv, np.int32))
    assert wrong > 0


def _unit_normal(p, face):
    i, j, k = face
    u, v = p[j] - p[i], p[k] - p[i]
    nx, ny, nz = u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]
    ln = math.sqrt(nx * nx + ny * ny + nz * nz)
    return (0.0, 0.0, 0.0) if ln == 0.0 else (nx / ln, ny / ln, nz / ln)


def _melax_formula(p, faces, u, v):
    # the course's formula in the loop's operation order (scalar float64, as the loop)
    fs = [f for f in faces if u in f]
    fn = [_unit_normal(p, f) for f in fs]
    sides = [i for i, f in enumerate(fs) if v in f]
    s0, s1 = sides[0], sides[-1]
    curvature = 0.0
    for n in fn:
        m = min(1.0 - (n[0] * fn[s0][0] + n[1] * fn[s0][1] + n[2] * fn[s0][2]),
                1.0 - (n[0] * fn[s1][0] + n[1] * fn[s1][1] + n[2] * fn[s1][2]))
        curvature = max(curvature, m)
    d = p[u] - p[v]
    return math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * curvature


def _bipyramid(k=40):
    """Two apexes of k faces each (more than melax.DOTS) over a wavy k-gon."""
    a = 2 * np.pi * np.arange(k) / k
    ring = np.stack([np.cos(a), np.sin(a), 0.1 * np.sin(3 * a)], axis=1)
    p = np.concatenate([ring, [[0.0, 0.0, 1.0], [0.1, 0.0, -1.2]]])
    i = np.arange(k)
    faces = np.concatenate([np.stack([i, (i + 1) % k, np.full(k, k)], 1), np.stack([(i + 1) % k, i, np.full(k, k + 1)], 1)])
    return TriMesh(p, faces)


@pytest.mark.parametrize("make", [_bipyramid, lambda: icosphere(1), _wavy_grid], ids=["bipyramid", "icosphere", "grid"])
def test_melax_one_pass_costs_are_the_formula_to_the_bit(make):
    mesh = make()
    prep = prepare(mesh, "melax")
    nv = len(prep.vstart)
    assert mesh.n_faces < 2000
    alive = np.ones(len(prep.faces), np.bool_)
    m = int(prep.vcount.max()) + 2
    if make is _bipyramid:
        assert prep.vcount.max() > melax.DOTS  # the path without the face-pair matrix
    faces = [tuple(f) for f in mesh.faces.tolist()]
    mark, counters = np.zeros(nv, np.int32), np.zeros(5, np.int64)
    for u in range(nv):
        nbuf, cbuf = np.empty(m, np.int32), np.empty(m)
        n = melax._target_costs(u, prep.positions, prep.faces, alive, prep.vstart, prep.vcount, prep.refs, mark,
                                counters, nbuf, cbuf, np.empty((m, 3)), np.empty((m, 2), np.int32),
                                np.empty((melax.DOTS, melax.DOTS)))
        assert n > 0
        for i in range(n):
            assert cbuf[i] == _melax_formula(mesh.positions, faces, u, int(nbuf[i])), (u, int(nbuf[i]))
