"""Deformation kernels (issue 17) against their peers, measured in the same run.

Part 1, FFD (Sederberg & Parry 1986): 100k points of a 5x5x5-control-point lattice (shape
(4, 4, 4)), "twist" preset; ours (ffd_kernel.py: compiled, chunks of 256 points through the
whole chain) against the numpy form (ffd_numpy: separable bases, BLAS products per 512 points)
and the formula as a user writes it first (the (N, 125) tensor-product weight matrix times the
control points).

Part 2, ARAP (Sorkine & Alexa 2007) on the bar 160 x 16 x 16 (10,754 vertices), "bend" preset:
one iteration (local + global, factorization cached) against libigl's arap_solve with
max_iter = 1 (spokes energy, the same constraints); the compiled local step (local_step.py)
against its numpy form; the local step's rotations (Jacobi on the stack, polar.py; compiled, one
matrix at a time, local_step.py) against numpy.linalg.svd on the stack; the factorization after
a handle-set change (`with_constraints`) against libigl's arap_precomputation (which also builds
its operators).

Every row of a part is interleaved with the others (round robin), so a load that other users put
on a 2-core machine falls on both sides of a ratio alike. One thing it does not even out: the
numpy FFD's per-block product goes to OpenBLAS, whose thread pool waits for descheduled workers
when the cores are oversubscribed (measured 10 ms single-threaded, 28-130 ms threaded under a
load of 3-4 on 2 cores); run with OPENBLAS_NUM_THREADS=1 as well, the header prints the setting.
The compiled kernels call no BLAS. Each row prints the median, and the best of the runs after it.

    .venv/bin/python benchmarks/deform.py [--repeat 15]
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
from timing import interleaved_median_best_ms as interleaved  # noqa: E402

from geometry.bezier.curves import bernstein  # noqa: E402
from geometry.deformation import ArapSolver, Lattice, arap_preset, bar, ffd, ffd_preset, local_coordinates  # noqa: E402
from geometry.deformation.ffd import ffd_numpy  # noqa: E402
from geometry.deformation.local_step import rotations_compiled  # noqa: E402
from geometry.deformation.polar import rotations, rotations_svd  # noqa: E402

FFD_TARGET_MS, ITER_TARGET_MS, FACTOR_TARGET_MS = 10.0, 20.0, 200.0


def table(title: str, rows: list[tuple[str, str, float | None]], times: dict[str, float],
          best: dict[str, float]) -> None:
    """rows: (name, peer or '', target ms or None); the target is judged on the median."""
    print(title)
    print("| method | ms (best) | target | peer | peer ms (best) | ours / peer (best) |")
    print("|---|---|---|---|---|---|")
    for name, peer, target in rows:
        t, b = times[name], best[name]
        tgt = f"≤ {target:g} ({'met' if t <= target else 'missed'})" if target else ""
        if peer:
            pt, pb = times.get(peer), best.get(peer)
            print(f"| {name} | {t:.2f} ({b:.2f}) | {tgt} | {peer} | {pt:.2f} ({pb:.2f}) | {t / pt:.2f} ({b / pb:.2f}) |"
                  if pt else f"| {name} | {t:.2f} ({b:.2f}) | {tgt} | {peer} | missing | n/a |")
        else:
            print(f"| {name} | {t:.2f} ({b:.2f}) | {tgt} | | | |")
    print()


def part_ffd(repeat: int) -> None:
    rng = np.random.default_rng(0)
    pts = rng.random((100_000, 3)) * [2.0, 1.0, 0.5]
    lat = Lattice.around(pts, (4, 4, 4))
    c = ffd_preset("twist", lat)

    def naive():
        s = local_coordinates(lat, pts)
        w = np.einsum("ni,nj,nk->nijk", bernstein(4, s[:, 0]), bernstein(4, s[:, 1]), bernstein(4, s[:, 2]))
        return w.reshape(len(pts), -1) @ c.reshape(-1, 3)

    assert np.allclose(naive(), ffd(lat, c, pts))
    fns = {"tessera ffd (compiled), 100k points, 5x5x5 control points": lambda: ffd(lat, c, pts),
           "tessera ffd_numpy (numpy + BLAS blocks)": lambda: ffd_numpy(lat, c, pts),
           "naive (N, 125) weights @ control": naive}
    times, best = interleaved(fns, repeat)
    names = list(fns)
    table(f"Part 1: FFD, median of {repeat} (best)",
          [(names[0], names[1], FFD_TARGET_MS), (names[0], names[2], None), (names[1], names[2], None)], times, best)


def part_arap(repeat: int) -> None:
    m = bar(160, 16, 16)
    fixed, handles, target = arap_preset("bend", m)
    solver = ArapSolver(m, fixed, handles)
    p = solver.solve(target, iterations=5).positions  # a pose mid-drag, not the rest pose
    o = solver.ops
    pt = p.T
    cov = np.empty((m.n_vertices, 3, 3))
    ed = [x[o.a] - x[o.b] for x in pt]
    for i in range(3):
        for j in range(3):
            cov[:, i, j] = o.unsigned @ (o.we[i] * ed[j])
    rows = {"tessera ARAP iteration (local + global, cached LU)": lambda: solver.iterate(p, target),
            "tessera local step alone (compiled)": lambda: solver.local_step(p),
            "tessera local step, numpy form": lambda: solver.local_step_numpy(p),
            "tessera rotations (Jacobi stack)": lambda: rotations(cov),
            "tessera rotations (compiled, per matrix)": lambda: rotations_compiled(cov),
            "numpy.linalg.svd stack + reflection fix": lambda: rotations_svd(cov),
            "tessera factorization after a handle-set change":
            lambda: solver.with_constraints(fixed[: len(fixed) // 2], handles)}
    peers = {}
    try:
        import igl

        data = igl.ARAPData()
        data.energy = igl.ARAP_ENERGY_TYPE_SPOKES
        data.max_iter = 1
        b = np.concatenate([fixed, handles]).astype(np.int32)
        bc = np.concatenate([m.positions[fixed], target])
        igl.arap_precomputation(m.positions, m.faces, 3, b, data)
        b2 = np.concatenate([fixed[: len(fixed) // 2], handles]).astype(np.int32)

        def igl_pre():
            d = igl.ARAPData()
            d.energy = igl.ARAP_ENERGY_TYPE_SPOKES
            igl.arap_precomputation(m.positions, m.faces, 3, b2, d)

        rows["libigl arap_solve, max_iter=1"] = lambda: igl.arap_solve(bc, data, p)
        rows["libigl arap_precomputation"] = igl_pre
        peers = {"tessera ARAP iteration (local + global, cached LU)": "libigl arap_solve, max_iter=1",
                 "tessera factorization after a handle-set change": "libigl arap_precomputation"}
    except ImportError:
        pass
    times, best = interleaved(rows, repeat)
    targets = {"tessera ARAP iteration (local + global, cached LU)": ITER_TARGET_MS,
               "tessera factorization after a handle-set change": FACTOR_TARGET_MS}
    peers["tessera rotations (Jacobi stack)"] = "numpy.linalg.svd stack + reflection fix"
    peers["tessera rotations (compiled, per matrix)"] = "numpy.linalg.svd stack + reflection fix"
    peers["tessera local step alone (compiled)"] = "tessera local step, numpy form"
    table(f"Part 2: ARAP, bar {m.n_vertices:,} vertices, {m.n_faces:,} faces, {len(fixed)} fixed, "
          f"{len(handles)} handles, median of {repeat}",
          [(name, peers.get(name, ""), targets.get(name)) for name in rows], times, best)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args()
    import os

    blas = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    print(f"CPU: {cpu_name()}; numpy {np.__version__}; OPENBLAS_NUM_THREADS={blas}; "
          f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores\n")
    part_ffd(args.repeat)
    part_arap(args.repeat)


if __name__ == "__main__":
    main()
