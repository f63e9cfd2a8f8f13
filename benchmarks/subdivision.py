"""Subdivision speed and memory against peers, same inputs, same run:

  Loop           82k-face icosphere -> 328k faces (1 level) and -> 1.3M (2 levels),
                 tessera vs trimesh.remesh.subdivide_loop (if trimesh imports)
  Catmull-Clark  2048-quad torus to level 4 (524k quads), tessera vs pyOpenSubdiv
                 (CATMARK), if it imports here or in --peer-python
  Doo-Sabin      the same torus to level 4 (524k faces); against Catmull-Clark in
                 benchmarks/doo_sabin.py (alternating runs)
  the other schemes on the same inputs, for reference (no peer)

Times are medians of --repeat runs. Memory: tracemalloc's peak while one call runs,
over the size of the mesh it returns. Targets: Loop >= 3x faster than trimesh at the
same output; Catmull-Clark level 4 of the torus <= 0.3 s; peak <= 3x the output.

    .venv/bin/python benchmarks/subdivision.py [--repeat 5] [--peer-python /path/to/python]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_ms  # noqa: E402

from geometry.polymesh import PolyMesh  # noqa: E402
from geometry.primitives import icosphere  # noqa: E402
from geometry.subdivision import subdivide  # noqa: E402


def torus(nu=64, nv=32, major=1.0, minor=0.4) -> PolyMesh:
    """nu x nv quads (2048 by default) on a torus, CCW seen from outside."""
    u, v = np.meshgrid(np.arange(nu) * 2 * np.pi / nu, np.arange(nv) * 2 * np.pi / nv, indexing="ij")
    r = major + minor * np.cos(v)
    p = np.stack([r * np.cos(u), r * np.sin(u), minor * np.sin(v)], -1)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    q = np.stack([i * nv + j, (i + 1) % nu * nv + j, (i + 1) % nu * nv + (j + 1) % nv, i * nv + (j + 1) % nv], -1)
    return PolyMesh.from_faces(p.reshape(-1, 3), q.reshape(-1, 4))


def median_s(fn, repeat: int) -> float:
    return median_ms(fn, repeat) / 1e3


def nbytes(mesh) -> int:
    arrays = [mesh.positions] + ([mesh.faces] if hasattr(mesh, "faces") else [mesh.face_indices, mesh.face_sizes])
    return sum(a.nbytes for a in arrays)


def peak_ratio(fn) -> float:
    tracemalloc.start()
    tracemalloc.reset_peak()
    base = tracemalloc.get_traced_memory()[0]
    out = fn()
    peak = tracemalloc.get_traced_memory()[1] - base
    tracemalloc.stop()
    return peak / nbytes(out)


_OSD_SCRIPT = """
import json, sys, time
import numpy as np
from pyOpenSubdiv.pysubdivision import pysubdivide
d = np.load(sys.argv[1])
p, fi, fs = d["p"].tolist(), d["fi"].tolist(), d["fs"].tolist()
faces, o = [], 0
for n in fs:
    faces.append(fi[o:o + n]); o += n
level, repeat = int(sys.argv[2]), int(sys.argv[3])
times = []
for _ in range(repeat):
    t = time.perf_counter(); r = pysubdivide(level, p, faces, fi, fs); times.append(time.perf_counter() - t)
print(json.dumps({"s": sorted(times)[len(times) // 2], "faces": len(r["faces"])}))
"""


def opensubdiv_s(mesh: PolyMesh, level: int, repeat: int, python: str | None):
    """Median seconds of pyOpenSubdiv's pysubdivide (its ctypes wrapper included), or None."""
    exe = python or sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mesh.npz"
        np.savez(path, p=mesh.positions, fi=mesh.face_indices, fs=mesh.face_sizes)
        r = subprocess.run([exe, "-c", _OSD_SCRIPT, str(path), str(level), str(repeat)], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["faces"] == mesh.n_corners * 4 ** (level - 1)
    return out["s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--peer-python", help="a python with pyOpenSubdiv (and/or trimesh) installed")
    args = ap.parse_args()
    try:
        from trimesh.remesh import subdivide_loop
    except ImportError:
        subdivide_loop = None

    sphere = icosphere(6)  # 81,920 triangles
    ring = torus()  # 2,048 quads
    rows = []

    def row(name, ours_fn, peer_fn, peer_name, target=None, repeat=args.repeat):
        t_ours = median_s(ours_fn, repeat)
        t_peer = median_s(peer_fn, max(1, repeat // 2)) if peer_fn else None
        ratio = peak_ratio(ours_fn)
        rows.append((name, ours_fn().n_faces, t_ours, peer_name, t_peer, ratio, target))

    for levels in (1, 2):
        peer = None
        if subdivide_loop is not None:
            peer = lambda lv=levels: subdivide_loop(sphere.positions, sphere.faces, iterations=lv)  # noqa: E731
        row(f"Loop, icosphere 82k x{levels}", lambda lv=levels: subdivide(sphere, "loop", lv), peer, "trimesh",
            "speed-up >= 3x")
    t_osd = opensubdiv_s(ring, 4, max(1, args.repeat // 2), args.peer_python)
    t_ours = median_s(lambda: subdivide(ring, "catmull-clark", 4), args.repeat)
    rows.append(("Catmull-Clark, torus 2048 q, L4", 2048 * 4**4, t_ours, "pyOpenSubdiv", t_osd,
                 peak_ratio(lambda: subdivide(ring, "catmull-clark", 4)), "<= 0.3 s"))
    row("Doo-Sabin, torus 2048 q, L4", lambda: subdivide(ring, "doo-sabin", 4), None, "", "<= 0.3 s")
    for scheme in ("midpoint", "butterfly", "sqrt3"):
        row(f"{scheme}, icosphere 82k x1", lambda s=scheme: subdivide(sphere, s, 1), None, "", None)
    row("Catmull-Clark, icosphere 82k x1", lambda: subdivide(sphere, "catmull-clark", 1), None, "", None)

    print(f"{'case':34s} {'faces out':>10s} {'tessera':>10s} {'peer':>13s} {'peer time':>10s} {'speed-up':>9s} "
          f"{'peak/out':>9s}  target")
    for name, faces, t, peer, tp, ratio, target in rows:
        tp_s = f"{tp * 1e3:8.0f} ms" if tp is not None else "       n/a"
        up = f"{tp / t:8.1f}x" if tp is not None else "      n/a"
        print(f"{name:34s} {faces:10,d} {t * 1e3:7.0f} ms {peer or '-':>13s} {tp_s} {up} {ratio:8.2f}x  {target or ''}")
    print("memory target: peak <= 3x the output mesh (tracemalloc)")


if __name__ == "__main__":
    main()
