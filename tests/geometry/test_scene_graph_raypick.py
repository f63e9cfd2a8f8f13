"""CPU ray picking through the hierarchy (issue 15) against a brute-force intersection of every
world-space triangle of every node."""

import numpy as np
import pyrr
import pytest

from geometry.errors import GeometryError
from geometry.scene_graph import EXAMPLES, Transform, example
from geometry.scene_graph.bounds import subtree_boxes
from geometry.scene_graph import raypick
from geometry.scene_graph.raypick import camera_ray, ray_pick

SMALL = {"forest": {"trees": 100}}


def world_triangles(g):
    """(T, 3, 3) world triangles, with the node and face of each."""
    tris, nodes, faces = [], [], []
    for i in range(g.n_nodes):
        key = g.mesh_of(i)
        if key is None:
            continue
        m = g.meshes[key]
        w = g.world(i)
        p = m.positions @ w[:3, :3].T + w[:3, 3]
        tris.append(p[m.faces])
        nodes.append(np.full(m.n_faces, i))
        faces.append(np.arange(m.n_faces))
    return np.concatenate(tris), np.concatenate(nodes), np.concatenate(faces)


def brute_force(tris, o, d):
    """t of the ray with every triangle by solving [e1 e2 -d] [u v t]^T = o - p0 (Cramer-free)."""
    e1 = tris[:, 1] - tris[:, 0]
    e2 = tris[:, 2] - tris[:, 0]
    a = np.stack([e1, e2, np.broadcast_to(-d, e1.shape)], axis=2)
    ok = np.abs(np.linalg.det(a)) > 1e-12 * np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
    t = np.full(len(tris), np.inf)
    sol = np.linalg.solve(a[ok], (o - tris[ok, 0])[..., None])[..., 0]
    u, v, tt = sol.T
    hit = (u >= -1e-12) & (v >= -1e-12) & (u + v <= 1 + 1e-12) & (tt >= 0)
    t[np.flatnonzero(ok)[hit]] = tt[hit]
    return t


@pytest.mark.parametrize("name,batch", [(n, None) for n in EXAMPLES] + [("forest", 2)])
def test_pick_equals_brute_force(name, batch, monkeypatch):
    if batch is not None:  # tiny batches: the nearest-box-first early exit decides across many of them
        monkeypatch.setattr(raypick, "_BATCH", batch)
    g = example(name, **SMALL.get(name, {}))
    tris, nodes, faces = world_triangles(g)
    slo, shi = subtree_boxes(g)
    c = (slo[0] + shi[0]) / 2
    r = np.linalg.norm(shi[0] - slo[0]) / 2
    rng = np.random.default_rng(11)
    hits = 0
    for k in range(60):
        o = c + rng.normal(size=3) / np.sqrt(3) * 1.5 * r
        if k % 4 == 3:  # a random direction: mostly misses
            target = o + rng.normal(size=3)
        else:  # aim at a random point of a random triangle
            w = rng.dirichlet(np.ones(3))
            target = w @ tris[rng.integers(len(tris))]
        d = target - o
        d /= np.linalg.norm(d)
        t = brute_force(tris, o, d)
        h = ray_pick(g, o, d)
        if not np.isfinite(t).any():
            assert h is None
            continue
        hits += 1
        j = int(np.argmin(t))
        assert h is not None, f"missed {g.path(int(nodes[j]))} face {faces[j]}"
        assert abs(h.t - t[j]) <= 1e-9 * (1 + t[j])
        if (h.node, h.face) != (nodes[j], faces[j]):
            # a tie (an edge shared by two faces, or touching meshes): our face must be as near
            mine = np.flatnonzero((nodes == h.node) & (faces == h.face))[0]
            assert abs(t[mine] - t[j]) <= 1e-9 * (1 + t[j])
        assert h.path == g.path(h.node)
        tri = tris[np.flatnonzero((nodes == h.node) & (faces == h.face))[0]]
        np.testing.assert_allclose(h.position, o + h.t * d, atol=1e-9 * (1 + h.t))
        np.testing.assert_allclose(h.barycentric @ tri, h.position, atol=1e-8 * (1 + r))
        assert (h.barycentric >= -1e-12).all() and abs(h.barycentric.sum() - 1) < 1e-12
    assert hits >= 30


def test_pick_sees_edits_and_distance_is_in_world_units():
    g = example("robot", joints=(0, 0, 0))
    # the effector's gripper top is at z = 2.0 + 0.08; from above, straight down
    h = ray_pick(g, (0, 0, 10), (0, 0, -3))
    assert g.name(h.node) == "effector" and abs(h.t - (10 - 2.08)) < 1e-12
    g.set_local("joint1", Transform.from_axis_angle((0, 1, 0), 90.0, translation=(0, 0, 0.3)))
    h = ray_pick(g, (0, 0, 10), (0, 0, -1))
    assert g.name(h.node) != "effector"
    assert ray_pick(g, (0, 0, 10), (0, 0, 1)) is None
    with pytest.raises(GeometryError, match="no direction"):
        ray_pick(g, (0, 0, 0), (0, 0, 0))


def test_camera_ray_projects_back_to_the_pixel():
    width, height = 640, 480
    proj = pyrr.matrix44.create_perspective_projection(50.0, width / height, 0.1, 50.0, dtype=np.float64).T
    view = pyrr.matrix44.create_look_at(np.array([3.0, -4.0, 2.0]), np.zeros(3), np.array([0, 0, 1.0]),
                                        dtype=np.float64).T
    vp = proj @ view
    for x, y in [(0.5, 0.5), (320, 240), (600.25, 33.0), (10, 470)]:
        o, d = camera_ray(np.linalg.inv(vp), x, y, width, height)
        for s in (0.0, 1.0, 7.0):
            clip = vp @ np.r_[o + s * d, 1.0]
            ndc = clip[:3] / clip[3]
            assert abs((ndc[0] + 1) / 2 * width - x) < 1e-7
            assert abs((1 - ndc[1]) / 2 * height - y) < 1e-7  # y down from the top-left
            if s == 0.0:  # the origin is on the near plane
                assert abs(ndc[2] + 1) < 1e-9
    # the centre of the window looks at the target
    o, d = camera_ray(np.linalg.inv(vp), 320, 240, width, height)
    np.testing.assert_allclose(d, -np.array([3.0, -4.0, 2.0]) / np.linalg.norm([3.0, -4.0, 2.0]), atol=1e-12)
