"""Doo-Sabin speed against our Catmull-Clark on the same inputs, in the same run:

  the 2048-quad torus (benchmarks/subdivision.py's) to level 4: 524k faces either way;
  target Doo-Sabin <= 0.3 s, "as Catmull-Clark"
  Spot's control cage (quads, triangles, pentagons) to level 4, and the bunny (5k triangles)
  to level 2, for the non-quad path

The two schemes are timed alternately (DS, CC, DS, CC, ...) after a warm-up, so a busy machine
slows both alike; the table gives both medians and the median of the per-pair ratios.
Memory: tracemalloc's peak while one call runs, over the size of the mesh it returns.

    .venv/bin/python benchmarks/doo_sabin.py [--repeat 9]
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
from subdivision import peak_ratio, torus  # noqa: E402

from geometry.obj import read_obj  # noqa: E402
from geometry.subdivision import subdivide  # noqa: E402


def alternate(fns, repeat: int) -> list[list[float]]:
    """Seconds of each fn, run in turn `repeat` times after one untimed round."""
    for fn in fns:
        fn()
    times = [[] for _ in fns]
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            t = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t)
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args()
    cases = [
        ("torus 2048 quads, L4", torus(), 4, "<= 0.3 s"),
        ("spot cage 180 polys, L4", read_obj(REPO / "assets" / "spot" / "spot_control_mesh.obj").to_polymesh(), 4, ""),
        ("bunny 5k triangles, L2", read_obj(REPO / "assets" / "bunny.obj").to_trimesh(), 2, ""),
    ]
    print(f"{'case':26s} {'DS faces':>9s} {'Doo-Sabin':>10s} {'CC faces':>9s} {'Catmull-Clark':>14s} "
          f"{'DS/CC':>6s} {'DS peak/out':>11s}  target")
    for name, mesh, level, target in cases:
        ds = lambda m=mesh, lv=level: subdivide(m, "doo-sabin", lv)  # noqa: E731
        cc = lambda m=mesh, lv=level: subdivide(m, "catmull-clark", lv)  # noqa: E731
        t_ds, t_cc = alternate([ds, cc], args.repeat)
        ratio = float(np.median(np.array(t_ds) / np.array(t_cc)))
        print(f"{name:26s} {ds().n_faces:9,d} {np.median(t_ds) * 1e3:7.0f} ms {cc().n_faces:9,d} "
              f"{np.median(t_cc) * 1e3:11.0f} ms {ratio:6.2f} {peak_ratio(ds):10.2f}x  {target}")


if __name__ == "__main__":
    main()
