"""The mesh core against trimesh, and batched edge collapse against an in-place mutable mesh.

Part 1, connectivity of the same triangle meshes (icosphere 82k and 328k faces), same run:
unique edges, face adjacency, vertex one-rings, and consistent orientation of a mesh with
30 % of its faces flipped; tessera's connectivity package vs trimesh (a fresh Trimesh per call,
so nothing comes from its cache).

Part 2, the design question for simplification: collapse the shortest edges of a 20k-face
icosphere down to 2,000 faces, keeping it manifold, (a) in batches: link condition and an
independent set for all edges at once, collapse, rebuild the connectivity (tessera's
connectivity.collapse); (b) one collapse at a time on a mutable mesh (Python sets for vertex
-> faces, a heap of edge lengths, the same link condition by set intersection): the classic
sequential form. Reported as collapses per second and their ratio.

    .venv/bin/python benchmarks/connectivity.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import heapq
import platform
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_ms  # noqa: E402

from geometry.connectivity import edge_table, face_adjacency, one_rings, tri_next  # noqa: E402
from geometry.connectivity.collapse import collapse_edges, independent_edges, link_condition  # noqa: E402
from geometry.connectivity.orientation import orient_consistently  # noqa: E402
from geometry.mesh import TriMesh  # noqa: E402
from geometry.meshcheck import mesh_stats  # noqa: E402
from geometry.primitives import icosphere  # noqa: E402


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def table(faces, n):
    return edge_table(faces.reshape(-1), np.full(len(faces), 3), n, tri_next(len(faces)))


def part1(repeat: int) -> None:
    try:
        import trimesh
    except ImportError:
        trimesh = None
    try:
        import networkx  # noqa: F401  (trimesh's fix_winding needs it)
        has_networkx = True
    except ImportError:
        has_networkx = False
    print("| mesh | operation | tessera ms | trimesh ms | trimesh / tessera |")
    print("|---|---|---|---|---|")
    for level in (6, 7):
        m = icosphere(level)
        p, f, v = m.positions, m.faces, m.n_vertices
        rng = np.random.default_rng(0)
        messy = f.copy()
        flip = rng.random(len(f)) < 0.3
        messy[flip] = messy[flip][:, ::-1]
        sizes = np.full(len(f), 3)

        def fresh(faces=f):
            return trimesh.Trimesh(p, faces, process=False)

        def fix(faces=messy):
            t = fresh(faces)
            trimesh.repair.fix_winding(t)
            return t.faces

        rows = [
            ("unique edges", lambda: table(f, v).edges, lambda: fresh().edges_unique),
            ("face adjacency", lambda: face_adjacency(table(f, v), sizes), lambda: fresh().face_adjacency),
            ("vertex one-rings", lambda: one_rings(table(f, v).edges, v), lambda: fresh().vertex_neighbors),
            ("orient 30 % flipped", lambda: orient_consistently(TriMesh(p, messy)), fix if has_networkx else None),
            ("all mesh checks", lambda: mesh_stats(TriMesh(p, f)), None),
        ]
        for name, ours, peer in rows:
            t_ours = median_ms(ours, repeat)
            t_peer = median_ms(peer, max(1, repeat // 2)) if peer and trimesh else float("nan")
            print(f"| icosphere {len(f):,} | {name} | {t_ours:.1f} | {t_peer:.1f} | {t_peer / t_ours:.1f}x |")


def batched(p, faces, target):
    p = p.copy()
    n = len(p)
    collapses = 0
    while len(faces) > target:
        t = table(faces, n)
        cost = np.linalg.norm(p[t.edges[:, 0]] - p[t.edges[:, 1]], axis=1)
        safe = np.flatnonzero(link_condition(faces, n, t))
        chosen = independent_edges(t.edges, safe, cost, n)
        # this pass takes only as many as the target still needs, cheapest first
        chosen = chosen[np.argsort(cost[chosen], kind="stable")][: max((len(faces) - target) // 2, 1)]
        e = t.edges[chosen]
        p[e[:, 0]] = (p[e[:, 0]] + p[e[:, 1]]) / 2
        faces, _ = collapse_edges(faces, n, e)
        collapses += len(e)
    return p, faces, collapses


def sequential(p, faces, target):
    """One collapse at a time on a mutable mesh: the form a priority-queue simplifier edits."""
    p = p.copy()
    faces = [list(f) for f in faces.tolist()]
    alive = [True] * len(faces)
    vf = [set() for _ in range(len(p))]
    for i, f in enumerate(faces):
        for x in f:
            vf[x].add(i)

    def ring(x):
        return {y for i in vf[x] for y in faces[i]} - {x}

    heap = [(float(np.linalg.norm(p[a] - p[b])), a, b) for a, b in table(np.array(faces), len(p)).edges.tolist()]
    heapq.heapify(heap)
    n_faces, collapses = len(faces), 0
    while n_faces > target and heap:
        _, a, b = heapq.heappop(heap)
        shared = vf[a] & vf[b]
        if not shared:
            continue  # the edge is gone
        ra, rb = ring(a), ring(b)
        opposite = {y for i in shared for y in faces[i]} - {a, b}
        if (ra & rb) != opposite or len(shared) != 2:
            continue  # link condition (closed mesh)
        c, d = opposite
        cd_faces = vf[c] & vf[d]
        if any(a in faces[i] for i in cd_faces) and any(b in faces[i] for i in cd_faces):
            continue
        p[a] = (p[a] + p[b]) / 2
        for i in shared:
            alive[i] = False
            for x in faces[i]:
                vf[x].discard(i)
        for i in vf[b]:
            faces[i] = [a if x == b else x for x in faces[i]]
            vf[a].add(i)
        vf[b] = set()
        n_faces -= 2
        collapses += 1
        for y in ring(a):
            heapq.heappush(heap, (float(np.linalg.norm(p[a] - p[y])), min(a, y), max(a, y)))
    return p, np.array([f for f, ok in zip(faces, alive) if ok]), collapses


def part2(repeat: int) -> None:
    m = icosphere(5)
    target = 2000
    print()
    print(f"| collapse to {target:,} faces from {m.n_faces:,} | ms | collapses | collapses / s | result |")
    print("|---|---|---|---|---|")
    rates = {}
    for name, fn in (("batched (tessera)", batched), ("sequential mutable (Python)", sequential)):
        out = {}

        def run():
            out["r"] = fn(m.positions, m.faces, target)

        ms = median_ms(run, repeat if fn is batched else max(1, repeat // 2), warmup=0)
        p, faces, k = out["r"]
        s = mesh_stats(TriMesh(p, faces))
        ok = "manifold, genus 0" if s.is_manifold and s.genus == 0 else "BROKEN"
        rates[name] = k / (ms / 1e3)
        print(f"| {name} | {ms:.0f} | {k:,} | {rates[name]:,.0f} | {len(faces):,} faces, {ok} |")
    r = rates["batched (tessera)"] / rates["sequential mutable (Python)"]
    print(f"\nbatched / sequential collapse rate: {r:.1f}x")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"CPU: {cpu_name()}; numpy {np.__version__}\n")
    part1(args.repeat)
    part2(args.repeat)


if __name__ == "__main__":
    main()
