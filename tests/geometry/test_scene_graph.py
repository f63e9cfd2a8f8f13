"""Scene graph core: transforms, paths, cached world transforms, examples (issue 15)."""

import numpy as np
import pyrr
import pytest
from scipy.spatial.transform import Rotation

from geometry.errors import GeometryError
from geometry.primitives import cube
from geometry.scene_graph import EXAMPLES, SceneGraph, Transform, decompose, example

SMALL = {"forest": {"trees": 300}}


def graphs():
    return [(name, example(name, **SMALL.get(name, {}))) for name in EXAMPLES]


def reference_local(t: Transform) -> np.ndarray:
    """Column-convention local matrix built by other libraries: pyrr's translation and scale
    (row-vector matrices, so transposed) and scipy's rotation of the (x, y, z, w) quaternion.
    (pyrr's create_from_quaternion already returns the column-convention rotation, so it is not
    transposed like the others; scipy is used instead to stay clear of that inconsistency.)"""
    if t.matrix is not None:
        return np.asarray(t.matrix, dtype=float)
    tr = pyrr.matrix44.create_from_translation(np.array(t.translation), dtype=np.float64).T
    sc = pyrr.matrix44.create_from_scale(np.array(t.scale), dtype=np.float64).T
    r = np.eye(4)
    r[:3, :3] = Rotation.from_quat(np.array(t.rotation)).as_matrix()
    return tr @ r @ sc


def reference_world(g: SceneGraph, i: int) -> np.ndarray:
    chain = [i] + g.ancestors(i)
    m = np.eye(4)
    for k in reversed(chain):  # root first
        m = m @ reference_local(g.local(k))
    return m


@pytest.mark.parametrize("name,g", graphs(), ids=EXAMPLES)
def test_world_equals_composition_along_path(name, g):
    w = g.world_all()
    assert w.shape == (g.n_nodes, 4, 4) and w.dtype == np.float64
    for i in range(g.n_nodes):
        np.testing.assert_allclose(w[i], reference_world(g, i), atol=1e-12, err_msg=g.path(i))
        np.testing.assert_array_equal(g.world(i), w[i])
    # the path walk matches the parent links
    for i in range(1, g.n_nodes):
        assert g.path(i) == g.path(g.parent(i)) + "/" + g.name(i)
        assert g.find(g.path(i)) == i
        assert g.depth[i] == g.depth[g.parent(i)] + 1


@pytest.mark.parametrize("name,g", graphs(), ids=EXAMPLES)
def test_edit_changes_exactly_the_subtree(name, g):
    rng = np.random.default_rng(1)
    before = g.world_all().copy()
    for i in rng.choice(np.arange(1, g.n_nodes), size=min(6, g.n_nodes - 1), replace=False):
        i = int(i)
        sub = set(g.subtree(i).tolist())
        # independent subtree: nodes whose ancestor chain contains i
        expect = {k for k in range(g.n_nodes) if k == i or i in g.ancestors(k)}
        assert sub == expect
        g.set_local(i, Transform.from_axis_angle(rng.normal(size=3), 37.0, translation=rng.normal(size=3),
                                                 scale=(1.0, 2.0, 0.5)))
        after = g.world_all().copy()
        changed = {k for k in range(g.n_nodes) if not np.array_equal(after[k], before[k])}
        others = [k for k in range(g.n_nodes) if k not in sub]
        assert changed == sub
        np.testing.assert_array_equal(after[others], before[others])
        for k in sub:
            np.testing.assert_allclose(after[k], reference_world(g, k), atol=1e-12)
        before = after


def test_many_dirty_subtrees_and_root_edit():
    g = example("forest", trees=200)
    g.world_all()
    trees = [g.find(f"tree_{k}") for k in (3, 50, 51, 199)]
    patch = g.parent(trees[1])
    for i in trees + [patch]:
        g.set_local(i, Transform((1.0, 2.0, 3.0)))
    w = g.world_all()
    for i in range(g.n_nodes):
        np.testing.assert_allclose(w[i], reference_world(g, i), atol=1e-12)
    g.set_local(0, Transform.from_axis_angle((1, 0, 0), 90.0))
    w = g.world_all()
    for i in range(0, g.n_nodes, 7):
        np.testing.assert_allclose(w[i], reference_world(g, i), atol=1e-12)
    # nodes added after a compute get their world too
    k = g.add("extra", trees[0], Transform((0, 0, 5.0)))
    np.testing.assert_allclose(g.world(k), reference_world(g, k), atol=1e-12)


def test_transform_trs_and_decompose_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(50):
        t = Transform.from_axis_angle(rng.normal(size=3), rng.uniform(-360, 360), translation=rng.normal(size=3),
                                      scale=rng.uniform(0.1, 3, 3) * rng.choice([-1, 1], 3))
        m = t.to_matrix()
        np.testing.assert_allclose(m, reference_local(t), atol=1e-12)
        d = decompose(m)
        np.testing.assert_allclose(d.to_matrix(), m, atol=1e-10)
    assert Transform.from_matrix(m).to_matrix().tolist() == m.tolist()
    shear = np.eye(4)
    shear[0, 1] = 0.5
    with pytest.raises(GeometryError, match="shear"):
        decompose(shear)
    with pytest.raises(GeometryError, match="4 numbers"):
        Transform(rotation=(1, 0, 0))
    with pytest.raises(GeometryError, match="not finite"):
        Transform(translation=(0, float("nan"), 0))


def test_axis_angle_is_right_handed():
    m = Transform.from_axis_angle((0, 0, 1), 90.0).to_matrix()
    np.testing.assert_allclose(m @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-15)


def test_missing_and_ambiguous_paths():
    g = example("table")
    with pytest.raises(GeometryError, match="lampTrans"):
        g.find("WORLD/table1Trans/table1Rot/top1Trans/lampTrnas")
    with pytest.raises(GeometryError, match="did you mean 'lampBase'"):
        g.find("lampBse")
    with pytest.raises(GeometryError, match="has no child 'nothing'"):
        g.find("WORLD/table1Trans/nothing/x")
    f = example("forest", trees=4)
    with pytest.raises(GeometryError, match="ambiguous: 4 nodes") as e:
        f.find("crown")
    assert "WORLD/forest/patch_0_0/tree_0/crown" in str(e.value)
    assert f.find("WORLD/forest/patch_0_0/tree_1/crown") == f.children(f.find("tree_1"))[1]
    with pytest.raises(GeometryError, match="unique among siblings"):
        g.add("lampTrans", "top1Trans")
    with pytest.raises(GeometryError, match="index 99 is out of range"):
        g.path(99)
    with pytest.raises(GeometryError, match="meshes: 'top'"):
        g.add("x", mesh="nope")


def test_mesh_instances_colors_and_normal_matrix():
    g = example("table")
    inst = g.mesh_instances()
    legs = inst["leg"]
    assert [g.name(i) for i in legs] == ["leg1Trans", "leg2Trans", "leg3Trans", "leg4Trans"]
    assert sum(len(v) for v in inst.values()) == sum(g.mesh_of(i) is not None for i in range(g.n_nodes))
    # legs inherit table1Trans's color, the top has its own, WORLD gets the default grey
    np.testing.assert_array_equal(g.color(legs[0]), (0.55, 0.35, 0.2))
    np.testing.assert_array_equal(g.color("top1Trans"), (0.62, 0.42, 0.25))
    np.testing.assert_array_equal(g.color("lampBase"), (0.8, 0.2, 0.2))
    np.testing.assert_array_equal(g.color(0), (0.7, 0.7, 0.72))
    s = SceneGraph()
    s.add_mesh("c", cube())
    k = s.add("n", transform=Transform(scale=(2.0, 1.0, 1.0)), mesh="c")
    n = s.normal_matrix(k) @ np.array([1.0, 1.0, 0.0])
    # a tangent (2, -1, 0) of the stretched 45° plane stays orthogonal to the mapped normal
    assert abs(n @ (s.world(k)[:3, :3] @ np.array([1.0, -1.0, 0.0]))) < 1e-12


def test_examples_params_and_errors():
    a = example("table", lamp_arm=0.0).world(example("table").find("lampHead"))
    b = example("table", lamp_arm=40.0)
    assert not np.allclose(a, b.world(b.find("lampHead")))
    s0, s1 = example("solar", time=0.0), example("solar", time=0.3)
    e = s0.find("earth")
    assert not np.allclose(s0.world(e)[:3, 3], s1.world(e)[:3, 3])
    # the moon orbits the earth: its distance to it stays the orbit radius
    for s in (s0, s1):
        d = s.world(s.find("moon"))[:3, 3] - s.world(s.find("earthTrans"))[:3, 3]
        assert abs(np.linalg.norm(d) - 0.6) < 1e-12
    r = example("robot", joints=(0, 0, 0))
    np.testing.assert_allclose(r.world(r.find("effector"))[:3, 3], [0, 0, 0.2 + 0.3 + 0.8 + 0.7])
    f = example("forest")
    assert f.n_triangles() <= 1_000_000 and len(f.mesh_instances()["crown"]) == 10_000
    assert len(f.children(f.find("forest"))) == 100
    with pytest.raises(GeometryError, match="'table', 'solar', 'robot', 'forest'"):
        example("city")
    with pytest.raises(GeometryError, match="valid: lamp_base, lamp_arm, lamp_head"):
        example("table", angle=3)
    with pytest.raises(GeometryError, match="joints"):
        example("robot", joints=5)
