"""Mesh simplification against peer libraries, measured in the same run on the same inputs.

Part 1, the 81,920-face icosphere (level 6) to 8,192 faces, median of --repeat rounds in which
every method runs once (a busy machine slows them all alike; CPU time is printed too): tessera's
QEM, Melax and vertex clustering against fast-simplification, pyfqmr, libigl's decimate,
pymeshlab's quadric edge collapse and pymeshlab's clustering (at the same cell size as ours).
Each result's error is the symmetric Hausdorff distance (tessera's surface_distance, as a
fraction of the bounding-box diagonal), so speed is compared at the error it buys.

Part 2, the numba-vs-numpy question: the same QEM as a numpy-only batched scheme (independent
sets of cheapest legal edges per pass, geometry/connectivity/collapse.py: the multiple-choice
idea of Wu & Kobbelt 2002 made deterministic) against the compiled priority-queue loop.

Part 3, the progressive mesh of a 100,000-face torus: build time, level extraction (median of
101 random levels), memory against the input mesh; peak memory of QEM itself.

Part 4, numba's first-call compile (a fresh cache directory) and a later start (cache hit).

Part 5, the cost of carrying an OBJ file's UVs per corner (wedges, seams kept) on spot.

    .venv/bin/python benchmarks/simplify.py [--repeat 5] [--parts 12345]
Ratios are the point, not the absolute numbers: the CPU is printed with them.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402
from timing import median_ms  # noqa: E402

from geometry.connectivity import edge_table, tri_next  # noqa: E402
from geometry.connectivity.collapse import collapse_edges, independent_edges, link_condition  # noqa: E402
from geometry.mesh import TriMesh  # noqa: E402
from geometry.primitives import icosphere  # noqa: E402
from geometry.simplification import simplify, topology_report  # noqa: E402
from geometry.simplification._prepare import compact, prepare  # noqa: E402
from geometry.simplification.progressive import ProgressiveMesh  # noqa: E402
from geometry.simplification.qem import vertex_quadrics  # noqa: E402
from geometry.surface_distance import surface_distance  # noqa: E402

TARGET = 8192


def peers(m: TriMesh, grid_cell: float):
    """name -> callable returning a TriMesh; those whose package is missing are skipped."""
    out = {}
    f32 = m.faces.astype(np.int32)
    try:
        import fast_simplification as fs

        out["fast-simplification"] = lambda: TriMesh(*fs.simplify(m.positions, f32, 1 - TARGET / m.n_faces))
    except ImportError:
        pass
    try:
        import pyfqmr

        def fq():
            s = pyfqmr.Simplify()
            s.setMesh(m.positions, f32)
            s.simplify_mesh(target_count=TARGET, verbose=False)
            v, f, _ = s.getMesh()
            return TriMesh(v, f)

        out["pyfqmr"] = fq
    except ImportError:
        pass
    try:
        import igl

        def ig():
            r = igl.decimate(m.positions, m.faces, TARGET)
            # (U, G, J, I) in libigl 2.6's bindings; (success, U, G, J, I) in older ones
            v, f = (r[0], r[1]) if len(r) == 4 else (r[1], r[2])
            return TriMesh(v, f)

        out["libigl decimate"] = ig
    except ImportError:
        pass
    try:
        import pymeshlab

        def pml(clustering=False):
            ms = pymeshlab.MeshSet()
            ms.add_mesh(pymeshlab.Mesh(m.positions, f32))
            if clustering:
                ms.meshing_decimation_clustering(threshold=pymeshlab.PureValue(grid_cell))
            else:
                ms.meshing_decimation_quadric_edge_collapse(targetfacenum=TARGET, preservenormal=True)
            r = ms.current_mesh()
            return TriMesh(r.vertex_matrix(), r.face_matrix())

        out["pymeshlab quadric edge collapse"] = pml
        out["pymeshlab clustering"] = lambda: pml(True)
    except ImportError:
        pass
    return out


def qem_batched(mesh: TriMesh, target: int) -> TriMesh:
    """QEM in numpy only: per pass, every edge's cost and point at once, then an independent set
    of the cheapest legal edges collapsed together (no flip test: that needs the new positions
    of every face at once, one more pass of the same size)."""
    p = mesh.positions.copy()
    f = mesh.faces.copy()
    n = len(p)
    q = vertex_quadrics(prepare(mesh, "qem"), 100.0)
    while len(f) > target:
        table = edge_table(f.reshape(-1), np.full(len(f), 3), n, tri_next(len(f)))
        e = table.edges
        qs = q[e[:, 0]] + q[e[:, 1]]
        a = qs[:, [0, 1, 2, 1, 4, 5, 2, 5, 7]].reshape(-1, 3, 3)
        det = np.linalg.det(a)
        tr = np.trace(a, axis1=1, axis2=2) / 3
        ok = np.abs(det) > 1e-10 * tr**3
        x = (p[e[:, 0]] + p[e[:, 1]]) / 2
        x[ok] = np.linalg.solve(a[ok], -qs[ok][:, [3, 6, 8]][:, :, None])[:, :, 0]
        h = np.concatenate([x, np.ones((len(x), 1))], axis=1)
        full = qs[:, [0, 1, 2, 3, 1, 4, 5, 6, 2, 5, 7, 8, 3, 6, 8, 9]].reshape(-1, 4, 4)
        cost = np.einsum("ei,eij,ej->e", h, full, h)
        cand = np.flatnonzero(link_condition(f, n, table))
        if cand.size == 0:
            break
        pick = independent_edges(e, cand, cost, n)
        pick = pick[np.argsort(cost[pick], kind="stable")][: max(1, (len(f) - target) // 2)]
        p[e[pick, 0]] = x[pick]
        q[e[pick, 0]] += q[e[pick, 1]]
        f, _ = collapse_edges(f, n, e[pick])
    return compact(p, f)[0]


def error(m, out) -> float:
    return surface_distance(m, out, 50_000).hausdorff


def interleaved_ms(runs: dict, repeat: int) -> tuple[dict, dict, dict]:
    """Median wall and CPU (thread) milliseconds of every callable, timed in rounds (each run
    once per round, after one untimed warm-up each) so that a busy machine slows all of them
    alike, and each one's last result."""
    out = {name: fn() for name, fn in runs.items()}
    wall = {name: [] for name in runs}
    cpu = {name: [] for name in runs}
    for _ in range(repeat):
        for name, fn in runs.items():
            c, t = time.thread_time(), time.perf_counter()
            out[name] = fn()
            wall[name].append((time.perf_counter() - t) * 1e3)
            cpu[name].append((time.thread_time() - c) * 1e3)
    med = lambda d: {k: float(np.median(v)) for k, v in d.items()}  # noqa: E731
    return med(wall), med(cpu), out


def part1(repeat: int) -> dict:
    m = icosphere(6)
    # our clustering grid giving about TARGET faces, and pymeshlab's at the same cell size
    grid = 36
    cell = 2.0 / grid
    runs = {
        "tessera qem (numba)": lambda: simplify(m, "qem", TARGET),
        "tessera qem, area-weighted planes": lambda: simplify(m, "qem", TARGET, weighting="area"),
        "tessera melax (numba)": lambda: simplify(m, "melax", TARGET),
        "tessera clustering, barycenter": lambda: simplify(m, "clustering", 0, grid=grid),
        "tessera clustering, quadric": lambda: simplify(m, "clustering", 0, grid=grid, representative="quadric"),
    }
    runs.update(peers(m, cell))
    times, cpu, results = interleaved_ms(runs, repeat)
    base = times["tessera qem (numba)"]
    print(f"Part 1: icosphere {m.n_faces:,} faces -> {TARGET:,}, median of {repeat} rounds (every method once "
          "per round)")
    print("| method | ms | cpu ms | / tessera qem | faces | Hausdorff / diag | RMS / diag | genus | manifold |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, t in times.items():
        r = results[name]
        d, rep = surface_distance(m, r, 50_000), topology_report(r)
        print(f"| {name} | {t:.0f} | {cpu[name]:.0f} | {t / base:.2f} | {r.n_faces:,} | {d.hausdorff:.5f} | "
              f"{d.rms:.6f} | {rep.genus} | {rep.is_manifold} |")
    ratios = [f"{other}: {base / times[other]:.2f} (cpu {cpu['tessera qem (numba)'] / cpu[other]:.2f})"
              for other in ("fast-simplification", "pyfqmr", "libigl decimate", "pymeshlab quadric edge collapse")
              if other in times]
    print("tessera qem / " + "; ".join(ratios))
    melax = times["tessera melax (numba)"]
    print(f"tessera melax / tessera qem: {melax / base:.2f}")
    # where tessera's QEM time goes: the input checks and arrays, the quadrics, the loop
    from geometry.simplification.qem import run_qem

    t_prep = median_ms(lambda: prepare(m, "qem"), repeat)
    t_quad = median_ms(lambda: vertex_quadrics(prepare(m, "qem"), 100.0), repeat) - t_prep
    loops = []
    for _ in range(repeat):  # the loop edits its arrays: a fresh preparation each time, untimed
        p = prepare(m, "qem")
        t = time.perf_counter()
        run_qem(p, TARGET)
        loops.append((time.perf_counter() - t) * 1e3)
    t_run = float(np.median(loops))
    print(f"tessera qem breakdown: manifold/orientation checks and arrays {t_prep:.0f} ms, "
          f"quadrics about {max(t_quad, 0):.0f} ms, quadrics + queue loop {t_run:.0f} ms")
    peak = _peak_rss_delta("icosphere(6)", "TARGET")
    in_bytes = m.positions.nbytes + m.faces.nbytes
    print(f"tessera qem peak memory above the loaded input (fresh process): {peak / in_bytes:.2f}x the input mesh "
          f"({peak / 2**20:.1f} MiB, input {in_bytes / 2**20:.1f} MiB)")
    return times


def part2(repeat: int) -> None:
    m = icosphere(6)
    out = {}
    tn = median_ms(lambda: out.__setitem__("n", simplify(m, "qem", TARGET)), repeat)
    tb = median_ms(lambda: out.__setitem__("b", qem_batched(m, TARGET)), max(1, repeat // 2))
    print(f"\nPart 2: QEM, numba priority queue vs numpy batches (independent sets), {m.n_faces:,} -> {TARGET:,}")
    print("| variant | ms | faces | Hausdorff / diag | manifold |")
    print("|---|---|---|---|---|")
    for name, t, key in (("numba priority queue", tn, "n"), ("numpy batched", tb, "b")):
        r = out[key]
        print(f"| {name} | {t:.0f} | {r.n_faces:,} | {error(m, r):.5f} | {topology_report(r).is_manifold} |")
    print(f"numpy batched / numba: {tb / tn:.1f}x the time")


def torus(n_major=250, n_minor=200, r_major=1.0, r_minor=0.35) -> TriMesh:
    """A torus of 2 * n_major * n_minor triangles (100,000 by default), genus 1."""
    i, j = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    u, v = 2 * np.pi * i.ravel() / n_major, 2 * np.pi * j.ravel() / n_minor
    rr = r_major + r_minor * np.cos(v)
    p = np.stack([rr * np.cos(u), rr * np.sin(u), r_minor * np.sin(v)], axis=1)
    a = (i * n_minor + j).ravel()
    b = (((i + 1) % n_major) * n_minor + j).ravel()
    c = (((i + 1) % n_major) * n_minor + (j + 1) % n_minor).ravel()
    d = (i * n_minor + (j + 1) % n_minor).ravel()
    return TriMesh(p, np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]))


def _pm_bytes(pm: ProgressiveMesh) -> int:
    arrays = [pm.vertex_order, pm.parent, pm.positions0, pm.faces, pm._hist_off, pm._hist_step,
              pm._hist_pos, pm.face_counts]
    return sum(a.nbytes for a in arrays)


def part3(repeat: int) -> None:
    m = torus()
    in_bytes = m.positions.nbytes + m.faces.nbytes
    print(f"\nPart 3: progressive mesh of a torus, {m.n_faces:,} faces")
    print("| method | build ms | level_arrays ms (median, 101 levels) | level() TriMesh ms | PM memory / input |")
    print("|---|---|---|---|---|")
    rng = np.random.default_rng(0)
    for method in ("melax", "qem"):
        t = time.perf_counter()
        pm = ProgressiveMesh(m, method)
        build = (time.perf_counter() - t) * 1e3
        levels = rng.integers(pm.n_min_faces, pm.n_max_faces + 1, 101)
        pm.level(pm.n_max_faces // 2)  # the first call loads the compiled extraction from numba's cache
        ta, tl = [], []
        for k in levels:
            t = time.perf_counter()
            pm.level_arrays(int(k))
            ta.append(time.perf_counter() - t)
            t = time.perf_counter()
            pm.level(int(k))
            tl.append(time.perf_counter() - t)
        full = median_ms(lambda: pm.level_arrays(pm.n_max_faces), repeat)
        print(f"| {method} | {build:.0f} | {np.median(ta) * 1e3:.2f} (full mesh {full:.2f}, worst "
              f"{max(ta) * 1e3:.2f}) | {np.median(tl) * 1e3:.2f} | {_pm_bytes(pm) / in_bytes:.2f} |")
    peak = _peak_rss_delta("torus()", "m.n_faces // 10")
    print(f"QEM peak memory above the loaded input (fresh process, {m.n_faces:,} faces): "
          f"{peak / in_bytes:.2f}x the input mesh ({peak / 2**20:.1f} MiB, input {in_bytes / 2**20:.1f} MiB)")


_PEAK = r"""
import sys, numpy as np
sys.path.insert(0, {repo!r}); sys.path.insert(0, {bench!r})
from simplify import torus, TARGET
from geometry.simplification import simplify
from geometry.primitives import icosphere
simplify(icosphere(2), "qem", 100)  # compiled code loaded before measuring
m = {mesh}
def rss(field):
    for line in open("/proc/self/status"):
        if line.startswith(field):
            return int(line.split()[1]) * 1024
open("/proc/self/clear_refs", "w").write("5")  # reset the peak to the current size
before = rss("VmRSS:")
simplify(m, "qem", {target})
print(rss("VmHWM:") - before)
"""


def _peak_rss_delta(mesh: str, target: str) -> int:
    """Peak resident memory of simplify(mesh, "qem", target) above the process's size with the
    mesh loaded (both given as code), in a fresh process: the issue's working memory."""
    code = _PEAK.format(repo=str(REPO), bench=str(Path(__file__).resolve().parent), mesh=mesh, target=target)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return int(r.stdout.strip().splitlines()[-1])


_COMPILE = r"""
import sys, time
sys.path.insert(0, {repo!r})
t = time.perf_counter()
from geometry.primitives import icosphere
from geometry.simplification import simplify
from geometry.simplification.progressive import ProgressiveMesh
from geometry.surface_distance import surface_distance
m = icosphere(2)
for method in ("qem", "melax"):
    ProgressiveMesh(m, method).level(100)
surface_distance(m, simplify(m, "qem", 100), 1000)
print(time.perf_counter() - t)
"""


def part4() -> None:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        code = _COMPILE.format(repo=str(REPO))
        times = [float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                      check=True).stdout.strip().splitlines()[-1]) for _ in range(2)]
    print(f"\nPart 4: numba, import + first use of every kernel: {times[0]:.1f} s with an empty cache "
          f"(compiling), {times[1]:.1f} s in a later process (cache=True hit)")


def part5(repeat: int) -> None:
    from geometry.obj import read_obj
    from geometry.simplification import decimate

    obj = read_obj(REPO / "assets" / "spot" / "spot_triangulated.obj")
    corners = obj.to_polymesh().triangulate_corners()
    m = TriMesh(obj.positions, obj.face_vertices[corners])
    uv = {"uv": (obj.texcoords[:, :2], obj.face_texcoords[corners])}
    target = m.n_faces // 10
    runs = {"qem, no attributes": lambda: decimate(m, "qem", target),
            "qem, uv wedges, seams kept": lambda: decimate(m, "qem", target, corner_attributes=uv),
            "qem, uv wedges, seam_weight=0": lambda: decimate(m, "qem", target, corner_attributes=uv, seam_weight=0.0)}
    times, cpu, out = interleaved_ms(runs, repeat)
    print(f"\nPart 5: spot {m.n_faces:,} -> {target:,} faces with its UVs carried per corner (wedges.py; no peer: "
          "pymeshlab's texture-aware collapse refuses these wedges, 'some faces without texture')")
    print("| variant | ms | cpu ms | wedges / vertices | Hausdorff / diag |")
    print("|---|---|---|---|---|")
    for name, t in times.items():
        d = out[name]
        w = len(d.corner_attributes["uv"][0]) if d.corner_attributes else d.mesh.n_vertices
        print(f"| {name} | {t:.1f} | {cpu[name]:.1f} | {w:,} / {d.mesh.n_vertices:,} | {error(m, d.mesh):.5f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--parts", default="12345", help="which parts to run, e.g. 1 or 13")
    args = ap.parse_args()
    import numba

    print(f"CPU: {cpu_name()} ({os.cpu_count()} cores); numpy {np.__version__}, numba {numba.__version__}\n")
    for key, part in (("1", part1), ("2", part2), ("3", part3), ("5", part5)):
        if key in args.parts:
            part(args.repeat)
    if "4" in args.parts:
        part4()


if __name__ == "__main__":
    main()
