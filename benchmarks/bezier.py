"""Teapot tessellation per frame: all 32 bicubic patches at levels 8, 16, 32, 64.

numpy pos    geometry.bezier's separable evaluation, positions only (two matrix products)
numpy full   geometry.bezier.tessellate: positions, robust unit normals, triangle indices (cached per level)
geomdl       geomdl 5 (pure Python B-spline library), positions only, one Surface per patch,
             if it imports here or in --geomdl-python; its points are checked against ours
GPU frame    the teapot scene tessellated in the shaders (TCS + TES over quads), drawn at 1280x720
             and read back, single-sampled (as the window draws while the view moves) / MSAA 4
CPU frame    numpy full + upload of the same triangles + the same draw and readback: the cost of a
             frame in which the level (or a control point) changed
CPU draw     the uploaded CPU triangles drawn again: the cost of a frame in which nothing changed

  .venv/bin/python benchmarks/bezier.py [--frames 30] [--geomdl-python /path/to/python]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_ms  # noqa: E402

from geometry.bezier import bernstein, read_bpt, stack_patches, tessellate  # noqa: E402

TEAPOT = REPO / "assets" / "teapot.bpt"
LEVELS = (8, 16, 32, 64)
SIZE = (1280, 720)


def numpy_positions(c: np.ndarray, level: int) -> np.ndarray:
    """Only the points, (P, L+1, L+1, 3): what the GPU's evaluation shader computes before shading."""
    t = np.linspace(0.0, 1.0, level + 1)
    bu, bv = bernstein(c.shape[2] - 1, t), bernstein(c.shape[1] - 1, t)
    a = np.matmul(bu, c).reshape(len(c), c.shape[1], -1)
    return np.matmul(bv, a).reshape(len(c), level + 1, level + 1, 3)


def bench_numpy(c: np.ndarray, level: int, frames: int) -> dict:
    return {
        "pos_ms": median_ms(lambda: numpy_positions(c, level), frames),
        "full_ms": median_ms(lambda: tessellate(c, level), frames),
    }


def geomdl_positions(c: np.ndarray, level: int) -> np.ndarray:
    """The same grid with geomdl: a clamped single-span B-spline surface is the Bézier patch."""
    from geomdl import BSpline

    out = []
    for grid in c:
        s = BSpline.Surface()
        s.degree_u = s.degree_v = 3
        # geomdl's u is its slow index: our file rows (v), so its (u, v) grid is our [iv, iu] order
        s.ctrlpts_size_u = s.ctrlpts_size_v = 4
        s.ctrlpts = grid.reshape(-1, 3).tolist()
        s.knotvector_u = s.knotvector_v = [0, 0, 0, 0, 1, 1, 1, 1]
        s.sample_size = level + 1
        s.evaluate()
        out.append(s.evalpts)
    return np.array(out).reshape(len(c), level + 1, level + 1, 3)


def bench_geomdl(level: int, frames: int) -> dict:
    c = stack_patches(read_bpt(TEAPOT))
    times = []
    pts = None
    for _ in range(frames):
        t = time.perf_counter()
        pts = geomdl_positions(c, level)
        times.append(time.perf_counter() - t)
    err = float(np.abs(pts - numpy_positions(c, level)).max())
    return {"ms": float(np.median(times) * 1e3), "max_err": err}


def gl_frames(level: int, frames: int) -> dict | None:
    """GPU tessellation vs CPU evaluation + upload, per frame, via the teapot scene itself."""
    try:
        from viewer.offscreen import OffscreenRenderer
        from viewer.settings import Settings
    except ImportError:
        return None
    r = OffscreenRenderer()
    base = Settings.default("teapot").with_values("render", width=SIZE[0], height=SIZE[1], samples=0)
    out = {}
    for evaluation in ("gpu", "cpu"):
        s = base.with_values("teapot", tess_level=level, evaluation=evaluation)
        mesh = r.build(s)
        out[f"{evaluation}_draw"] = median_ms(lambda: r.draw(mesh, s), frames)
        if evaluation == "gpu":
            msaa = s.with_values("render", samples=min(4, r.ctx.max_samples))
            out["gpu_msaa"] = median_ms(lambda: r.draw(mesh, msaa), frames)
        mesh.release()

    cpu = base.with_values("teapot", tess_level=level, evaluation="cpu")

    def rebuild_and_draw():
        m = r.build(cpu)  # numpy evaluation + upload
        r.draw(m, cpu)
        m.release()

    out["cpu_frame"] = median_ms(rebuild_and_draw, frames)
    r.release()
    return out


def _geomdl_child(python: str, level: int, frames: int) -> dict | str:
    cmd = [python, __file__, "--child-geomdl", str(level), "--frames", str(frames)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"n/a ({exc})"[:40]
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        return "n/a (" + ((proc.stderr.strip().splitlines() or ["failed"])[-1])[:40] + ")"
    return json.loads(lines[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=30, help="timed repetitions for numpy (median)")
    ap.add_argument("--geomdl-frames", type=int, default=3, help="timed repetitions for geomdl (median)")
    ap.add_argument("--geomdl-python", default=sys.executable, help="a Python that has geomdl and numpy")
    ap.add_argument("--no-geomdl", action="store_true")
    ap.add_argument("--child-geomdl", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child_geomdl:
        print(json.dumps(bench_geomdl(args.child_geomdl, args.frames)))
        return

    c = stack_patches(read_bpt(TEAPOT))
    print(
        f"teapot, {len(c)} bicubic patches, median ms per evaluation "
        f"({args.frames} numpy runs, {args.geomdl_frames} geomdl)"
    )
    head = f"{'level':>5} {'triangles':>9} {'vertices':>8} {'numpy pos':>10} {'numpy full':>10} "
    head += f"{'geomdl':>10} {'ratio':>8} {'max err':>8}"
    print(head)
    gl_rows = {}
    for level in LEVELS:
        n = bench_numpy(c, level, args.frames)
        g = "skipped" if args.no_geomdl else _geomdl_child(args.geomdl_python, level, args.geomdl_frames)
        gl_rows[level] = gl_frames(level, args.frames)
        tris, verts = len(c) * 2 * level**2, len(c) * (level + 1) ** 2
        if isinstance(g, dict):
            gcols = f"{g['ms']:>10.1f} {g['ms'] / n['pos_ms']:>7.0f}x {g['max_err']:>8.1e}"
        else:
            gcols = f"{g:>28}"
        print(f"{level:>5} {tris:>9} {verts:>8} {n['pos_ms']:>10.3f} {n['full_ms']:>10.3f} {gcols}")
    if all(v is not None for v in gl_rows.values()):
        print(f"\nper frame at {SIZE[0]}x{SIZE[1]}, draw + readback (ms)")
        print(f"{'level':>5} {'GPU frame':>10} {'GPU MSAA4':>10} {'CPU frame':>10} {'CPU draw':>10}  faster when the level changes")
        for level, row in gl_rows.items():
            winner = "GPU" if row["gpu_draw"] < row["cpu_frame"] else "CPU"
            print(f"{level:>5} {row['gpu_draw']:>10.2f} {row['gpu_msaa']:>10.2f} {row['cpu_frame']:>10.2f} "
                  f"{row['cpu_draw']:>10.2f}  {winner} ({row['cpu_frame'] / row['gpu_draw']:.2f}x)")


if __name__ == "__main__":
    main()
