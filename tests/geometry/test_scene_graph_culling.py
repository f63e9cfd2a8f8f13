"""Hierarchical frustum culling (issue 15): never culls a box that meets the frustum."""

import numpy as np
import pyrr
import pytest
from scipy.optimize import linprog

from geometry.errors import GeometryError
from geometry.scene_graph import EXAMPLES, example
from geometry.scene_graph.bounds import node_boxes, subtree_boxes
from geometry.scene_graph.culling import cull, frustum_planes

SMALL = {"forest": {"trees": 400}}


def view_proj(eye, target, fov=60.0, near=0.1, far=100.0, aspect=1.3):
    # pyrr builds row-vector matrices: transposed to the column convention
    proj = pyrr.matrix44.create_perspective_projection(fov, aspect, near, far, dtype=np.float64).T
    view = pyrr.matrix44.create_look_at(np.asarray(eye, float), np.asarray(target, float), [0.0, 0.0, 1.0],
                                        dtype=np.float64).T
    return proj @ view


def box_meets_frustum(lo, hi, vp) -> bool:
    """Exact: is some point of the box inside the clip volume -w <= x, y, z <= w? (an LP feasibility)."""
    # clip = vp @ [p, 1]; constraints  ±clip_k - clip_w <= 0
    a, b = [], []
    for k in range(3):
        for s in (1.0, -1.0):
            row = s * vp[k] - vp[3]
            a.append(row[:3])
            b.append(-row[3])
    res = linprog(np.zeros(3), A_ub=np.array(a), b_ub=np.array(b), bounds=list(zip(lo, hi)), method="highs")
    return res.status == 0


def random_cameras(g, rng, n):
    slo, shi = subtree_boxes(g)
    c = (slo[0] + shi[0]) / 2
    r = np.linalg.norm(shi[0] - slo[0]) / 2
    for _ in range(n):
        eye = c + rng.normal(size=3) * r * rng.uniform(0.3, 1.5)
        target = c + rng.normal(size=3) * r * 0.7
        yield view_proj(eye, target, fov=rng.uniform(20, 90), far=rng.uniform(0.5, 3) * r + 1.0)


@pytest.mark.parametrize("name", EXAMPLES)
def test_never_culls_a_box_in_the_frustum(name):
    g = example(name, **SMALL.get(name, {}))
    rng = np.random.default_rng(7)
    lo, hi = node_boxes(g)
    mesh_nodes = np.flatnonzero([g.mesh_of(i) is not None for i in range(g.n_nodes)])
    culled_total = 0
    for vp in random_cameras(g, rng, 12):
        res = cull(g, frustum_planes(vp))
        assert not res.visible[[i for i in range(g.n_nodes) if g.mesh_of(i) is None]].any()
        hidden = mesh_nodes[~res.visible[mesh_nodes]]
        culled_total += len(hidden)
        check = hidden if len(hidden) <= 40 else rng.choice(hidden, 40, replace=False)
        for i in check:
            assert not box_meets_frustum(lo[i], hi[i], vp), f"{g.path(i)} culled but its box meets the frustum"
        # random points in the frustum: every box holding one is drawn
        ndc = rng.uniform(-1, 1, (2000, 4))
        ndc[:, 3] = 1
        p = ndc @ np.linalg.inv(vp).T
        p = p[:, :3] / p[:, 3:]
        inside = ((p[:, None] >= lo[mesh_nodes][None]) & (p[:, None] <= hi[mesh_nodes][None])).all(axis=2).any(axis=0)
        assert res.visible[mesh_nodes[inside]].all()
    assert culled_total > 0  # the cameras did leave something out


def test_hierarchical_equals_flat_per_node_test():
    g = example("forest", trees=400)
    lo, hi = node_boxes(g)
    rng = np.random.default_rng(2)
    for vp in random_cameras(g, rng, 8):
        planes = frustum_planes(vp)
        res = cull(g, planes)
        # flat: a node is out when all 8 corners of its box are behind one plane
        corners = np.stack([np.where(np.array([(k >> a) & 1 for a in range(3)], bool), hi, lo) for k in range(8)], 1)
        dist = corners @ planes[:, :3].T + planes[:, 3]  # (N, 8, 6)
        flat = ~(dist < 0).all(axis=1).any(axis=1) & ~np.isnan(lo[:, 0])
        np.testing.assert_array_equal(res.visible, flat)


def test_forest_looking_away_culls_whole_patches():
    g = example("forest", trees=2500)
    vp = view_proj((0.0, 0.0, 5.0), (30.0, 30.0, 0.0), fov=50.0, far=60.0)
    res = cull(g, frustum_planes(vp))
    assert res.culled_subtrees > 0 and res.culled_nodes > res.culled_subtrees
    n_mesh = sum(g.mesh_of(i) is not None for i in range(g.n_nodes))
    assert 0 < res.drawn < n_mesh / 2
    # hierarchy pays: fewer box tests than nodes
    assert res.tested < g.n_nodes / 2
    # a camera that sees everything culls nothing
    res = cull(g, frustum_planes(view_proj((0.0, -1.0, 150.0), (0.0, 0.0, 0.0), fov=60.0, far=400.0)))
    assert res.drawn == n_mesh and res.culled_nodes == 0


def test_frustum_planes_point_inwards():
    vp = view_proj((0, -5, 0), (0, 0, 0), near=1.0, far=10.0)
    planes = frustum_planes(vp)
    assert ((planes[:, :3] @ [0, 0, 0] + planes[:, 3]) > 0).all()
    assert ((planes[:, :3] @ [0, 6, 0] + planes[:, 3]) < 0).any()  # beyond far
    np.testing.assert_allclose(planes[4, :3] @ [0, -4, 0] + planes[4, 3], 0, atol=1e-9)  # near at distance 1
    with pytest.raises(GeometryError, match="4, 4"):
        frustum_planes(np.eye(3))
