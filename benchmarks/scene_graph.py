"""Scene graph world transforms and CPU picking (issue 15) against trimesh's scene graph, same run.

Part 1, world transforms: the forest example with 3,333 trees (10,037 nodes: WORLD, the forest
node, 36 patches, and per tree a tree node with trunk and crown children), after an edit of the
root (every node recomputed) and after an edit of one leaf (one crown). The peer is trimesh's
`trimesh.scene.transforms.SceneGraph` holding the same tree (nodes named by path, since trimesh
names are global): `update` one edge, then `get` every node's world matrix (trimesh's own cache
is cleared by an update). Ours and the peer's runs alternate, so a noisy machine hits both alike.
Also the full 10,000-tree forest (30,102 nodes).

Part 2, one CPU pick in a 25,000-tree forest (1,000,000 triangles): rays through random pixels
of a 1280x720 view over the forest, median per pick; against a flat pick (the same vectorized
Möller–Trumbore over all 1M world-space triangles, no hierarchy), to show what the hierarchy saves.
trimesh's ray picking needs rtree or embree (neither installed here). Part 1b: pyrender's node
poses (Scene.set_pose, get_pose) on the same tree, when pyrender is installed (the bench extras).

Part 3, frame times of the 10,000-tree forest seen from among the trees: culling on and off,
instanced and as one world-space mesh (offscreen, the window's renderer).

    .venv/bin/python benchmarks/scene_graph.py [--repeat 31]
Ratios are the point, not the absolute numbers: the CPU is printed with them.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402

from geometry.scene_graph import Transform, camera_ray, example, ray_pick  # noqa: E402
from geometry.scene_graph.raypick import moller_trumbore  # noqa: E402

ROOT_MS, LEAF_MS, PICK_MS = 5.0, 0.5, 2.0  # the targets


def _ms(fn) -> float:
    t = time.perf_counter()
    fn()
    return (time.perf_counter() - t) * 1e3


def trimesh_graph(g):
    from trimesh.scene.transforms import SceneGraph as TrimeshGraph

    tg = TrimeshGraph(base_frame=g.path(0))
    for i in range(1, g.n_nodes):
        tg.update(frame_from=g.path(g.parent(i)), frame_to=g.path(i), matrix=g.local_matrix(i))
    return tg


def part1(repeat: int) -> None:
    rows = []
    for trees in (3333, 10_000):
        g = example("forest", trees=trees)
        g.world_all()
        leaf = g.children(g.find(f"tree_{trees // 2}"))[1]
        paths = g.paths()[1:]
        rng = np.random.default_rng(0)
        angles = rng.uniform(0, 360, repeat + 1)

        def ours_root(k):
            g.set_local(0, Transform.from_axis_angle((0, 0, 1), angles[k]))
            return g.world_all()

        def ours_leaf(k):
            g.set_local(leaf, Transform((0.0, 0.0, 1.5 + angles[k] * 1e-3)))
            return g.world_all()

        peer = None
        try:
            tg = trimesh_graph(g)
            top = g.path(1)  # trimesh's base frame has no transform of its own: edit the forest node
            leaf_path = g.path(leaf)
            leaf_parent = g.path(g.parent(leaf))

            def peer_root(k):
                tg.update(frame_from=g.path(0), frame_to=top, matrix=Transform.from_axis_angle(
                    (0, 0, 1), angles[k]).to_matrix())
                return [tg.get(p)[0] for p in paths]

            def peer_leaf(k):
                tg.update(frame_from=leaf_parent, frame_to=leaf_path,
                          matrix=Transform((0.0, 0.0, 1.5 + angles[k] * 1e-3)).to_matrix())
                return [tg.get(p)[0] for p in paths]

            # the peer computes the same matrices
            ours_root(0), peer_root(0)
            w = g.world_all()
            got = np.array(peer_root(0))
            ours_root(0)
            err = float(np.abs(got - w[1:]).max())
            peer = (peer_root, peer_leaf, err)
        except ImportError:
            pass
        times = {k: [] for k in ("root", "leaf", "peer_root", "peer_leaf")}
        for k in range(repeat):  # alternate ours and the peer's
            times["root"].append(_ms(lambda: ours_root(k)))
            if peer:
                times["peer_root"].append(_ms(lambda: peer[0](k)))
            times["leaf"].append(_ms(lambda: ours_leaf(k)))
            if peer:
                times["peer_leaf"].append(_ms(lambda: peer[1](k)))
        med = {k: float(np.median(v)) if v else float("nan") for k, v in times.items()}
        rows.append((g.n_nodes, med, peer[2] if peer else None))
    print(f"Part 1: world transforms of every node after one edit, median of {repeat} (alternating runs)")
    print("| nodes | edit | tessera ms | target ms | trimesh SceneGraph ms | tessera / trimesh |")
    print("|---|---|---|---|---|---|")
    for n, med, err in rows:
        for edit, target in (("root", ROOT_MS), ("leaf", LEAF_MS)):
            ours, theirs = med[edit], med[f"peer_{edit}"]
            print(f"| {n:,} | {edit} | {ours:.3f} | {target:g} | {theirs:.1f} | {ours / theirs:.4f} |")
    for n, _, err in rows:
        if err is not None:
            print(f"(trimesh and tessera world matrices agree to {err:.1e} on {n:,} nodes)")


def part1_pyrender(repeat: int) -> None:
    """pyrender's node transforms on the same 10,037-node tree: after an edit of the forest node
    (set_pose), every node's world pose by Scene.get_pose (its networkx path walk), against ours."""
    import os

    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")  # pyrender imports PyOpenGL; no window is opened
    try:
        import pyrender
    except Exception as exc:  # not installed, or no GL platform to import against
        print(f"\n(pyrender: skipped, {type(exc).__name__}: {exc})")
        return
    g = example("forest", trees=3333)
    scene = pyrender.Scene()
    nodes = [pyrender.Node(name=g.path(0), matrix=g.local_matrix(0))]
    scene.add_node(nodes[0])
    for i in range(1, g.n_nodes):
        nodes.append(pyrender.Node(name=g.path(i), matrix=g.local_matrix(i)))
        scene.add_node(nodes[i], parent_node=nodes[g.parent(i)])
    angles = np.random.default_rng(1).uniform(0, 360, repeat + 1)
    ours, theirs = [], []
    for k in range(max(repeat // 10, 3)):  # pyrender's walk takes about a second: fewer rounds
        m = Transform.from_axis_angle((0, 0, 1), angles[k]).to_matrix()
        ours.append(_ms(lambda: (g.set_local(1, Transform.from_matrix(m)), g.world_all())))
        theirs.append(_ms(lambda: (scene.set_pose(nodes[1], m), [scene.get_pose(n) for n in nodes])))
    w = g.world_all()
    err = max(float(np.abs(scene.get_pose(nodes[i]) - w[i]).max()) for i in range(0, g.n_nodes, 97))
    print(f"\nPart 1b: the same after a root edit against pyrender {pyrender.__version__} (Scene.set_pose, get_pose "
          f"of every node), median of {len(ours)}")
    print("| nodes | tessera ms | pyrender ms | tessera / pyrender |")
    print("|---|---|---|---|")
    print(f"| {g.n_nodes:,} | {np.median(ours):.2f} | {np.median(theirs):.0f} | {np.median(ours) / np.median(theirs):.4f} |")
    print(f"(pyrender and tessera world matrices agree to {err:.1e} on every 97th node)")


def flat_triangles(g):
    tris, owner = [], []
    for key, nodes in g.mesh_instances().items():
        m = g.meshes[key]
        w = g.world_all()[nodes]
        p = np.einsum("nij,vj->nvi", w[:, :3, :3], m.positions) + w[:, None, :3, 3]
        tris.append(p[:, m.faces].reshape(-1, 3, 3))
        owner.append(np.repeat(nodes, m.n_faces))
    return np.concatenate(tris), np.concatenate(owner)


def part2(repeat: int) -> None:
    import pyrr

    g = example("forest", trees=25_000)  # 40 triangles a tree: 1M triangles
    g.world_all()
    width, height = 1280, 720
    proj = pyrr.matrix44.create_perspective_projection(50.0, width / height, 0.1, 500.0, dtype=np.float64).T
    view = pyrr.matrix44.create_look_at(np.array([-70.0, -70.0, 45.0]), np.array([-20.0, -20.0, 0.0]),
                                        np.array([0.0, 0.0, 1.0]), dtype=np.float64).T
    inv = np.linalg.inv(proj @ view)
    rng = np.random.default_rng(1)
    rays = [camera_ray(inv, x, y, width, height) for x, y in zip(rng.uniform(0, width, repeat),
                                                                  rng.uniform(0, height, repeat))]
    ray_pick(g, *rays[0])  # warm the caches (subtree boxes, triangle edges): a viewer keeps them
    tris, owner = flat_triangles(g)
    v0, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]

    def flat(o, d):
        t, _, _ = moller_trumbore(o[None], d[None], v0, e1, e2)
        return owner[int(np.argmin(t[0]))] if np.isfinite(t).any() else None

    # ours first, each ray 3 times (median): the flat pick's 1M-triangle temporaries would
    # otherwise evict the caches between our runs and time the allocator, not the pick
    ours, hits, first = [], 0, {}
    for k, (o, d) in enumerate(rays):
        runs = []
        for _ in range(3):
            t = time.perf_counter()
            h = ray_pick(g, o, d)
            runs.append((time.perf_counter() - t) * 1e3)
        ours.append(float(np.median(runs)))
        first[k] = h.node if h else None
        hits += h is not None
    # a pick right after an edit pays for the bounds (recomputed for the whole graph)
    leaf = g.children(g.find("tree_5000"))[1]
    after_edit = []
    for k, (o, d) in enumerate(rays[:9]):
        g.set_local(leaf, Transform((0.0, 0.0, 1.5 + 1e-3 * k)))
        t = time.perf_counter()
        ray_pick(g, o, d)
        after_edit.append((time.perf_counter() - t) * 1e3)
    theirs, agree = [], 0
    for k, (o, d) in enumerate(rays[:7]):  # the flat pick is slow: a few suffice
        t = time.perf_counter()
        f = flat(o, d)
        theirs.append((time.perf_counter() - t) * 1e3)
        agree += first[k] == f
    print(f"\nPart 2: one CPU pick, forest of {g.n_nodes:,} nodes and {g.n_triangles():,} triangles, "
          f"rays through random pixels of {width}x{height} ({hits} of {repeat} hit), median")
    print("| pick | ms | target ms |")
    print("|---|---|---|")
    print(f"| tessera ray_pick (subtree boxes, then Möller–Trumbore) | {np.median(ours):.3f} | {PICK_MS:g} |")
    print(f"| tessera ray_pick, 90th percentile of {repeat} | {np.percentile(ours, 90):.3f} | |")
    print(f"| tessera ray_pick right after a leaf edit (world + bounds updated) | {np.median(after_edit):.1f} | |")
    print(f"| flat Möller–Trumbore over all world triangles ({len(theirs)} rays) | {np.median(theirs):.1f} | |")
    print(f"hierarchical / flat: {np.median(ours) / np.median(theirs):.4f}; same node on {agree} of {len(theirs)}")
    print("trimesh ray picking: skipped (needs rtree or embree, not installed); "
          "pyrender: skipped (no offline wheel)")


def part3(repeat: int) -> None:
    """Frame times of the 10,000-tree forest from among the trees (the forest-inside preset, where
    the frustum leaves about 40 % of the trees out), 1280x720, no MSAA, as the window draws a
    moving view: culling on and off, instanced and as one world-space mesh. The four kinds of
    frame alternate, so a noisy machine hits each alike."""
    from viewer.offscreen import OffscreenRenderer
    from viewer.settings import Settings

    renderer = OffscreenRenderer(None)
    kinds = [(c, i) for i in (True, False) for c in (True, False)]
    meshes, times = {}, {k: [] for k in kinds}
    base = Settings.preset("scenegraph", "forest-inside").with_values("render", width=1280, height=720, samples=0)
    for culling, instancing in kinds:
        s = base.with_values("scenegraph", culling=culling, instancing=instancing)
        meshes[(culling, instancing)] = (renderer.build(s), s)
    for _ in range(max(repeat // 4, 3)):
        for kind in kinds:
            mesh, s = meshes[kind]
            renderer.draw(mesh, s)  # the first of each pair warms the caches; the second is timed
            t0 = time.perf_counter()
            renderer.draw(mesh, s)
            times[kind].append((time.perf_counter() - t0) * 1e3)
    floor = np.median(times[(False, False)])
    print(f"\nPart 3: frame time, forest of 10,000 trees (400,000 triangles) from among the trees, 1280x720, "
          f"median of {len(times[kinds[0]])} ({renderer.backend}; a frame includes reading the image back)\n")
    print("| drawing | culling | ms | fps | / world mesh without culling |")
    print("|---|---|---|---|---|")
    for culling, instancing in kinds:
        ms = np.median(times[(culling, instancing)])
        stats = meshes[(culling, instancing)][0].stats.get("nodes drawn / culled", "")
        print(f"| {'instanced' if instancing else 'world mesh'} | {'on: ' + stats.split(' (')[0] if culling else 'off'} "
              f"| {ms:.1f} | {1e3 / ms:.0f} | {ms / floor:.2f} |")
    for mesh, _ in meshes.values():
        mesh.release()
    renderer.release()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=31)
    args = ap.parse_args()
    print(f"CPU: {cpu_name()}\n")
    part1(args.repeat)
    part1_pyrender(args.repeat)
    part2(args.repeat)
    part3(args.repeat)


if __name__ == "__main__":
    main()
