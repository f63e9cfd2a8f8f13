"""Progressive meshes (Hoppe 1996): every level equals a direct simplification to its face
count, geomorphs start at the coarse level and end at the fine one, the next collapse is the
step to the next level, and the per-edge costs are the method's."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.primitives import icosphere
from geometry.simplification import simplify
from geometry.simplification.progressive import ProgressiveMesh


def bumpy(level=3, seed=0):
    m = icosphere(level)
    r = 1 + 0.05 * np.random.default_rng(seed).standard_normal(m.n_vertices)
    return TriMesh(m.positions * r[:, None], m.faces)


def triangles(m: TriMesh) -> list:
    """The mesh as a sorted list of position triples, each rotated to start at its smallest
    vertex (so orientation counts, vertex numbering does not); degenerate triangles dropped."""
    out = []
    for t in m.positions[m.faces].tolist():
        t = [tuple(p) for p in t]
        if len(set(t)) < 3:
            continue
        i = t.index(min(t))
        out.append(tuple(t[i:] + t[:i]))
    return sorted(out)


@pytest.fixture(scope="module", params=["melax", "qem"])
def pm(request):
    return ProgressiveMesh(bumpy(), request.param)


@pytest.mark.parametrize("target", [1280, 1000, 777, 300, 41, 4])
def test_level_k_equals_a_direct_simplification_to_k_faces(pm, target):
    m = bumpy()
    level = pm.level(target)
    assert triangles(level) == triangles(simplify(m, pm.method, target))


def test_full_and_base_levels(pm):
    m = bumpy()
    assert triangles(pm.level(pm.n_max_faces)) == triangles(m)
    assert pm.level(10**9).n_faces == m.n_faces
    base = pm.level(0)
    assert base.n_faces == pm.n_min_faces == 4  # a closed sphere ends at a tetrahedron
    # each level's vertex buffer is a prefix of the one buffer: one vertex fewer per collapse
    p1, _ = pm.level_arrays(500)
    p2, _ = pm.level_arrays(100)
    assert len(p1) - len(p2) == pm.steps_for(100) - pm.steps_for(500)
    if pm.method == "melax":  # half-edge collapses move nothing: the coarse buffer is the prefix
        np.testing.assert_array_equal(p1[: len(p2)], p2)


def test_levels_have_the_face_counts_they_promise(pm):
    for target in range(4, pm.n_max_faces + 1, 97):
        assert pm.level(target).n_faces == target - (target % 2)  # closed: faces go in pairs


def test_next_collapse_is_the_step_to_the_next_level(pm):
    for target in (1280, 600, 100):
        pos, faces = pm.level_arrays(target)
        c = pm.next_collapse(target)
        assert c.removed == len(pos) - 1  # the last vertex of the buffer goes first
        pos2, faces2 = pm.level_arrays(target - 2)
        f = np.where(faces == c.removed, c.kept, faces)
        f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
        assert sorted(map(tuple, f.tolist())) == sorted(map(tuple, faces2.tolist()))
        assert len(pos2) == len(pos) - 1
        # its cost is the method's cost of that edge at this level
        edges, cost = pm.edge_costs(target)
        e = (min(c.removed, c.kept), max(c.removed, c.kept))
        at = np.flatnonzero((edges[:, 0] == e[0]) & (edges[:, 1] == e[1]))
        assert at.size == 1
        if pm.method == "qem":
            assert cost[at[0]] == pytest.approx(c.cost, rel=1e-9, abs=1e-15)
        else:  # the heatmap shows the cheaper direction; the collapse went removed -> kept
            assert cost[at[0]] <= c.cost * (1 + 1e-12)
    assert pm.next_collapse(0) is None


def test_geomorph_runs_from_the_coarse_level_to_the_fine_one(pm):
    g = pm.geomorph(200, 800)
    fine = pm.level(800)
    np.testing.assert_array_equal(g.faces, fine.faces)
    np.testing.assert_allclose(g.at(1.0), fine.positions, rtol=0, atol=1e-15)
    start = TriMesh(g.at(0.0), g.faces)
    assert triangles(start) == triangles(pm.level(200))  # the fine faces, folded onto the coarse
    mid = g.at(0.5)
    np.testing.assert_allclose(mid, (g.coarse_positions + g.fine_positions) / 2)
    with pytest.raises(GeometryError):
        g.at(1.5)
    with pytest.raises(GeometryError, match="coarse_faces"):
        pm.geomorph(800, 200)


def _qem_cost_brute(m: TriMesh, a: int, b: int, weighting: str) -> float:
    # Garland & Heckbert's cost from scratch: plane quadrics (of weight 1 or the face's area),
    # K = sum, min over x
    p = m.positions
    q = np.zeros((4, 4))
    for f in m.faces:
        if a in f or b in f:
            n = np.cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]])
            area = np.linalg.norm(n) / 2 if weighting == "area" else 1.0
            n /= np.linalg.norm(n)
            plane = np.append(n, -n @ p[f[0]])
            k = np.outer(plane, plane) * area
            q += k * ((a in f) + (b in f))  # a face at both ends counts in both quadrics
    x = np.linalg.solve(q[:3, :3], -q[:3, 3])
    h = np.append(x, 1.0)
    return float(h @ q @ h)


@pytest.mark.parametrize("weighting", ["uniform", "area"])
def test_qem_edge_costs_of_the_full_mesh_are_garland_heckbert_s(weighting):
    pm = ProgressiveMesh(bumpy(2, seed=4), "qem", weighting=weighting)
    edges, cost = pm.edge_costs(pm.n_max_faces)
    m = pm.level(pm.n_max_faces)
    for e in range(0, len(edges), 17):
        a, b = edges[e]
        assert cost[e] == pytest.approx(_qem_cost_brute(m, a, b, weighting), rel=1e-6, abs=1e-14)
    # the first collapse is the cheapest edge
    first = pm.next_collapse(pm.n_max_faces)
    assert first.cost == pytest.approx(cost.min(), rel=1e-9)
