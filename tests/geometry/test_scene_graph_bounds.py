"""Hierarchical bounds of scene graphs (issue 15): node boxes, subtree boxes, bounding spheres."""

import numpy as np
import pytest

from geometry.mesh import TriMesh
from geometry.scene_graph import EXAMPLES, SceneGraph, Transform, example
from geometry.scene_graph.bounds import bounding_spheres, node_boxes, subtree_boxes

SMALL = {"forest": {"trees": 120}}


def world_vertices(g: SceneGraph, i: int) -> np.ndarray:
    """The node's mesh vertices through its world matrix, by homogeneous coordinates."""
    p = g.meshes[g.mesh_of(i)].positions
    h = np.c_[p, np.ones(len(p))] @ g.world(i).T
    return h[:, :3] / h[:, 3:]


def subtree_vertices(g: SceneGraph, i: int) -> np.ndarray:
    pts = [world_vertices(g, k) for k in range(g.n_nodes)
           if g.mesh_of(k) is not None and (k == i or i in g.ancestors(k))]
    return np.concatenate(pts) if pts else np.zeros((0, 3))


@pytest.mark.parametrize("name", EXAMPLES)
def test_node_boxes_contain_vertices_and_exact_is_tight(name):
    g = example(name, **SMALL.get(name, {}))
    lo, hi = node_boxes(g)
    elo, ehi = node_boxes(g, exact=True)
    for i in range(g.n_nodes):
        if g.mesh_of(i) is None:
            assert np.isnan(lo[i]).all() and np.isnan(elo[i]).all()
            continue
        v = world_vertices(g, i)
        tol = 1e-12 * (1 + np.abs(v).max())
        assert (v >= lo[i] - tol).all() and (v <= hi[i] + tol).all(), g.path(i)
        np.testing.assert_allclose(elo[i], v.min(axis=0), atol=tol)
        np.testing.assert_allclose(ehi[i], v.max(axis=0), atol=tol)
        assert (elo[i] >= lo[i] - tol).all() and (ehi[i] <= hi[i] + tol).all()


def test_boxes_are_minimal_without_rotation():
    rng = np.random.default_rng(3)
    g = SceneGraph()
    g.add_mesh("blob", TriMesh(rng.normal(size=(30, 3)), rng.integers(0, 30, (20, 3))))
    parent = "WORLD"
    for k in range(6):
        s = tuple(rng.uniform(0.2, 3, 3) * rng.choice([-1, 1], 3))
        parent = g.add(f"n{k}", parent, Transform(tuple(rng.normal(size=3)), scale=s), mesh="blob")
    lo, hi = node_boxes(g)
    for i in range(1, g.n_nodes):
        v = world_vertices(g, i)
        # the mesh's extreme vertices stay extreme under translation and axis scaling
        np.testing.assert_allclose(lo[i], v.min(axis=0), atol=1e-12)
        np.testing.assert_allclose(hi[i], v.max(axis=0), atol=1e-12)
    # a rotation makes the corner box larger than the exact one (so the check above can fail)
    g.set_local(3, Transform.from_axis_angle((1, 1, 0), 40.0))
    lo, hi = node_boxes(g)
    v = world_vertices(g, 3)
    assert (lo[3] < v.min(axis=0) - 1e-3).any()


@pytest.mark.parametrize("name", EXAMPLES)
@pytest.mark.parametrize("exact", [False, True])
def test_subtree_boxes_enclose_children(name, exact):
    g = example(name, **SMALL.get(name, {}))
    lo, hi = node_boxes(g, exact)
    slo, shi = subtree_boxes(g, exact)
    for i in range(g.n_nodes):
        kids = [c for c in g.children(i) if not np.isnan(slo[c]).any()]
        for c in kids:
            assert (slo[i] <= slo[c]).all() and (shi[i] >= shi[c]).all()
        if g.mesh_of(i) is not None:
            assert (slo[i] <= lo[i]).all() and (shi[i] >= hi[i]).all()
        # smallest: equal to the union of own and children's boxes
        boxes_lo = [slo[c] for c in kids] + ([lo[i]] if g.mesh_of(i) else [])
        boxes_hi = [shi[c] for c in kids] + ([hi[i]] if g.mesh_of(i) else [])
        if boxes_lo:
            np.testing.assert_array_equal(slo[i], np.min(boxes_lo, axis=0))
            np.testing.assert_array_equal(shi[i], np.max(boxes_hi, axis=0))
        else:
            assert np.isnan(slo[i]).all()
    if exact:  # the exact subtree box of the root is the bound of every world vertex
        v = subtree_vertices(g, 0)
        np.testing.assert_allclose(slo[0], v.min(axis=0), atol=1e-12)
        np.testing.assert_allclose(shi[0], v.max(axis=0), atol=1e-12)


@pytest.mark.parametrize("name", EXAMPLES)
def test_bounding_spheres_enclose_subtrees(name):
    g = example(name, **SMALL.get(name, {}))
    c, r = bounding_spheres(g)
    slo, shi = subtree_boxes(g)
    for i in range(g.n_nodes):
        v = subtree_vertices(g, i)
        if len(v) == 0:
            assert np.isnan(r[i])
            continue
        assert np.linalg.norm(v - c[i], axis=1).max() <= r[i] * (1 + 1e-12) + 1e-12, g.path(i)
        assert r[i] <= np.linalg.norm(shi[i] - slo[i]) / 2 * (1 + 1e-12)


def test_bounds_follow_edits():
    g = example("robot")
    before = subtree_boxes(g)[1].copy()
    g.set_local("joint1", Transform.from_axis_angle((0, 1, 0), 90.0, translation=(0, 0, 0.3)))
    after = subtree_boxes(g)[1]
    assert not np.allclose(before[0], after[0])
    v = subtree_vertices(g, 0)
    assert (v <= after[0] + 1e-12).all()


@pytest.mark.parametrize("exact", [False, True])
def test_incremental_bounds_equal_a_fresh_computation(exact):
    g = example("forest", trees=300)
    fresh = example("forest", trees=300)
    rng = np.random.default_rng(5)
    subtree_boxes(g, exact)
    for step in range(6):
        for _ in range(int(rng.integers(1, 4))):
            i = int(rng.integers(1, g.n_nodes))
            t = Transform.from_axis_angle(rng.normal(size=3), float(rng.uniform(0, 90)), translation=rng.normal(size=3))
            g.set_local(i, t)
            fresh.set_local(i, t)
        got = subtree_boxes(g, exact), node_boxes(g, exact), bounding_spheres(g, exact)
        h = example("forest", trees=300)  # a graph that never computed bounds before
        for k in range(1, h.n_nodes):
            if fresh.local(k) is not h.local(k):
                h.set_local(k, fresh.local(k))
        want = subtree_boxes(h, exact), node_boxes(h, exact), bounding_spheres(h, exact)
        for a, b in zip(got, want):
            np.testing.assert_array_equal(a[0], b[0])
            np.testing.assert_array_equal(a[1], b[1])
