"""Edge collapse in batches: the link condition against collapsing each edge and looking, and
batches that keep the surface's topology."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.connectivity import edge_table, tri_next
from geometry.connectivity.collapse import collapse_edges, independent_edges, link_condition
from geometry.mesh import TriMesh
from geometry.meshcheck import mesh_stats
from geometry.primitives import grid, icosphere, octahedron, tetrahedron


def _table(faces, n):
    return edge_table(faces.reshape(-1), np.full(len(faces), 3), n, tri_next(len(faces)))


def _keeps_topology(positions, faces, edge) -> bool:
    """Collapse one edge and look: still a manifold of the same χ and genus, no face twice."""
    before = mesh_stats(TriMesh(positions, faces))
    out, _ = collapse_edges(faces, len(positions), [edge])
    if len(out) == 0 or len({tuple(sorted(f)) for f in out.tolist()}) < len(out):
        return False
    after = mesh_stats(TriMesh(positions, out))
    return (after.is_manifold and after.euler_characteristic == before.euler_characteristic
            and after.n_boundary_loops == before.n_boundary_loops and after.n_components == before.n_components)


def _random_closed(seed):
    """A closed surface with low-valence spots, made by random valid collapses of an icosphere."""
    rng = np.random.default_rng(seed)
    m = icosphere(1)
    faces = m.faces
    for _ in range(int(rng.integers(3, 14))):
        ok = np.flatnonzero(link_condition(faces, m.n_vertices))
        edge = _table(faces, m.n_vertices).edges[rng.choice(ok)]
        faces, _ = collapse_edges(faces, m.n_vertices, [edge])
    return m.positions, faces


@pytest.mark.parametrize("seed", range(8))
def test_link_condition_equals_collapsing_and_looking(seed):
    p, faces = _random_closed(seed)
    t = _table(faces, len(p))
    ok = link_condition(faces, len(p), t)
    truth = np.array([_keeps_topology(p, faces, e) for e in t.edges])
    assert np.array_equal(ok, truth)
    if seed == 0:
        assert not ok.all()  # the random surfaces do have unsafe edges to find


def test_small_closed_forms():
    assert not link_condition(tetrahedron().faces, 4).any()  # a tetrahedron cannot lose an edge
    assert link_condition(octahedron().faces, 6).all()  # an octahedron's edge leaves a bipyramid
    g = grid(3, 3)
    t = _table(g.faces, g.n_vertices)
    ok = link_condition(g.faces, g.n_vertices, t)
    boundary = np.zeros(g.n_vertices, bool)
    boundary[t.edges[t.face_count == 1].ravel()] = True
    interior_pinch = (t.face_count == 2) & boundary[t.edges[:, 0]] & boundary[t.edges[:, 1]]
    assert interior_pinch.any() and not ok[interior_pinch].any()
    assert ok[t.face_count == 1].any()  # a boundary edge can go


def test_independent_edges_share_no_neighbourhood():
    m = icosphere(3)
    t = _table(m.faces, m.n_vertices)
    cost = np.linalg.norm(m.positions[t.edges[:, 0]] - m.positions[t.edges[:, 1]], axis=1)
    chosen = independent_edges(t.edges, np.arange(t.n_edges), cost, m.n_vertices)
    assert len(chosen) > m.n_vertices // 12  # each choice blocks its ends and their ~10 neighbours
    near = [{v} for v in range(m.n_vertices)]
    for a, b in t.edges.tolist():
        near[a].add(b)
        near[b].add(a)
    ends = [set(e) for e in t.edges[chosen].tolist()]
    for i, (a, b) in enumerate(t.edges[chosen].tolist()):
        around = near[a] | near[b]
        assert not any(ends[k] & around for k in range(len(ends)) if k != i)  # no shared or adjacent ends
    # maximal: every other edge has an end at or next to a chosen edge's end
    taken = set().union(*(near[a] | near[b] for a, b in t.edges[chosen].tolist()))
    assert all(a in taken or b in taken for a, b in t.edges.tolist())
    # the cheapest edge overall is always taken
    assert int(np.argmin(cost)) in set(chosen.tolist())


def test_batches_of_collapses_simplify_a_sphere_keeping_it_a_sphere():
    m = icosphere(4)
    p, faces = m.positions.copy(), m.faces
    while len(faces) > 200:
        t = _table(faces, len(p))
        cost = np.linalg.norm(p[t.edges[:, 0]] - p[t.edges[:, 1]], axis=1)
        safe = np.flatnonzero(link_condition(faces, len(p), t))
        chosen = t.edges[independent_edges(t.edges, safe, cost, len(p))]
        p[chosen[:, 0]] = (p[chosen[:, 0]] + p[chosen[:, 1]]) / 2
        before = len(faces)
        faces, _ = collapse_edges(faces, len(p), chosen)
        assert len(faces) == before - 2 * len(chosen)  # two triangles per interior collapse
    s = mesh_stats(TriMesh(p, faces))
    assert s.is_manifold and s.is_closed and s.genus == 0 and s.is_consistently_oriented
    assert TriMesh(p, faces).signed_volume() > 0
