"""Sampling a surface against peer libraries, measured in the same run (issue 18's target).

Part 1, farthest-point sampling of 5,000 points from the vertices of blub after two Loop levels
(113,666 vertices), start index 0, median of --repeat runs, interleaved (round robin: ours, peer,
ours, peer, ...: a load two other users put on a 2-core machine falls on both sides of a ratio):
tessera's three engines (the pruned k-d tree, the default; the O(nk) loop in numba; the O(nk)
numpy loop), against fpsample's vanilla O(nk) `fps_sampling` and its QuickFPS bucket variants
(`bucket_fps_kdline_sampling` at tree heights 5, 7, 9; `bucket_fps_kdtree_sampling`;
`fps_npdu_kdtree_sampling`). point-cloud-utils 0.34 has no farthest-point function (its
downsampling is Poisson-disk): it is a Part 2 peer. "tree" times include building the tree.

Part 2, Poisson-disk and uniform sampling of 5,000 (uniform: 100,000) points on the same mesh:
tessera's sample elimination (Yuksel 2015, 5x candidates, including drawing them) against
point-cloud-utils' `sample_mesh_poisson_disk` (Bowers et al. 2010; geodesic, its defaults) and
`downsample_point_cloud_poisson_disk` of our 25,000 candidates; tessera's area-uniform sampler
against `sample_mesh_random` (which returns barycentric coordinates: the positions are made from
them in the timed call). Counts, covering radius and minimum spacing are shown beside the times.

    .venv/bin/python benchmarks/sampling.py [--repeat 5]
Ratios are the point, not the absolute numbers: the CPU is printed with them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402
from timing import interleaved_ms  # noqa: E402

from geometry.mesh import TriMesh  # noqa: E402
from geometry.obj import read_obj  # noqa: E402
from geometry.sampling import (covering_radius, eliminate, farthest_point_indices, min_spacing,  # noqa: E402
                               sample_points, sample_surface)
from geometry.normals import face_areas  # noqa: E402
from geometry.subdivision import subdivide  # noqa: E402

K = 5000


def the_mesh() -> TriMesh:
    return subdivide(read_obj(REPO / "assets" / "blub" / "blub_triangulated.obj").to_trimesh(), "loop", 2)


def part1(m: TriMesh, repeat: int) -> None:
    p = np.ascontiguousarray(m.positions)
    ours = {"tessera tree (pruned k-d tree, numba), default": lambda: farthest_point_indices(p, K, 0, "tree"),
            "tessera O(nk) loop, numba": lambda: farthest_point_indices(p, K, 0, "numba"),
            "tessera O(nk) numpy, vectorized per step": lambda: farthest_point_indices(p, K, 0, "numpy")}
    peers = {}
    try:
        import fpsample

        peers["fpsample fps_sampling (O(nk))"] = lambda: fpsample.fps_sampling(p, K, start_idx=0)
        for h in (5, 7, 9):
            peers[f"fpsample bucket_fps_kdline h={h}"] = (
                lambda h=h: fpsample.bucket_fps_kdline_sampling(p, K, h, start_idx=0))
        peers["fpsample bucket_fps_kdtree"] = lambda: fpsample.bucket_fps_kdtree_sampling(p, K, start_idx=0)
        peers["fpsample fps_npdu_kdtree"] = lambda: fpsample.fps_npdu_kdtree_sampling(p, K, start_idx=0)
    except ImportError:
        print("fpsample is not installed: .venv/bin/pip install fpsample")
    times = interleaved_ms({**ours, **peers}, repeat)
    best_peer = min(peers, key=times.get) if peers else None
    print(f"Part 1: farthest-point sampling, {K:,} of {m.n_vertices:,} vertices (blub, 2 Loop levels), "
          f"median of {repeat}, interleaved")
    print("| method | ms | / fastest peer |")
    print("|---|---|---|")
    for name in {**ours, **peers}:
        ratio = f"{times[name] / times[best_peer]:.2f}" if best_peer else "n/a"
        print(f"| {name} | {times[name]:.1f} | {ratio} |")
    if best_peer:
        tree = times["tessera tree (pruned k-d tree, numba), default"]
        print(f"fastest peer: {best_peer}; tessera tree / it = {tree / times[best_peer]:.2f} "
              f"({'met' if tree < times[best_peer] else 'missed'}: the target is < 1)")
        ref = farthest_point_indices(p, K, 0, "tree")
        for name, fn in peers.items():  # as sets: the bucket variants return their indices sorted
            same = np.intersect1d(np.asarray(fn()), ref).size / K
            print(f"  of the same points as {name}: {same * 100:.1f} %")
    print("  tessera's three engines agree exactly:",
          all(np.array_equal(farthest_point_indices(p, K, 0, e), farthest_point_indices(p, K, 0, "tree"))
              for e in ("numba",)), "(numba vs tree; numpy is held to them by the tests)")


def part2(m: TriMesh, repeat: int) -> None:
    area = float(face_areas(m.positions, m.faces).sum())
    candidates, _ = sample_surface(m, 5 * K, 0)
    dense, _ = sample_surface(m, 200_000, 12345)
    runs = {"tessera poisson (elimination, 5x candidates drawn)": lambda: sample_points(m, "poisson", K, 0).points,
            "tessera elimination of 25,000 given candidates": lambda: candidates[eliminate(candidates, K, area)[0]],
            "tessera farthest (10x candidates drawn)": lambda: sample_points(m, "farthest", K, 0).points,
            "tessera uniform 100,000": lambda: sample_points(m, "uniform", 100_000, 0).points}
    try:
        import point_cloud_utils as pcu

        v, f = m.positions, m.faces.astype(np.int32)
        r = 2 * float(np.sqrt(area / (2 * np.sqrt(3) * K)))

        def pcu_random():
            fi, bc = pcu.sample_mesh_random(v, f, 100_000, random_seed=1)
            return pcu.interpolate_barycentric_coords(f, fi, bc, v)

        runs["pcu sample_mesh_poisson_disk (geodesic)"] = (
            lambda: pcu.interpolate_barycentric_coords(f, *pcu.sample_mesh_poisson_disk(v, f, K, random_seed=1), v))
        runs["pcu downsample_point_cloud_poisson_disk of the 25,000"] = (
            lambda: candidates[pcu.downsample_point_cloud_poisson_disk(candidates, r * 0.7, K, random_seed=1)])
        runs["pcu sample_mesh_random 100,000"] = pcu_random
    except ImportError:
        print("point-cloud-utils is not installed: .venv/bin/pip install point-cloud-utils")
    times = interleaved_ms(runs, repeat)
    print(f"\nPart 2: Poisson-disk and uniform sampling on the same mesh, median of {repeat}, interleaved")
    print("| method | ms | samples | covering radius | min spacing |")
    print("|---|---|---|---|---|")
    for name, fn in runs.items():
        pts = np.asarray(fn())
        print(f"| {name} | {times[name]:.1f} | {len(pts):,} | {covering_radius(pts, dense):.4g} | "
              f"{min_spacing(pts):.4g} |")
    pairs = [("tessera poisson (elimination, 5x candidates drawn)", "pcu sample_mesh_poisson_disk (geodesic)"),
             ("tessera elimination of 25,000 given candidates", "pcu downsample_point_cloud_poisson_disk of the 25,000"),
             ("tessera uniform 100,000", "pcu sample_mesh_random 100,000")]
    for a, b in pairs:
        if b in times:
            print(f"{a} / {b}: {times[a] / times[b]:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"CPU: {cpu_name()}\n")
    m = the_mesh()
    part1(m, args.repeat)
    part2(m, args.repeat)


if __name__ == "__main__":
    main()
