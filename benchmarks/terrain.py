"""Terrain regeneration time per algorithm and size, and fBm against peer noise libraries.

Part 1, per algorithm at 257^2, 513^2 and 1025^2 (median of --repeat runs):
  heights   the generator at its defaults (ridged also at 8 octaves)
  buffer    height scale, central-difference normals and the interleaved float32
            x y z nx ny nz array that glBufferData takes (terrain.vertex_buffer)
  total     heights + buffer; target at 513^2: <= 33 ms, so dragging a slider stays >= 30 fps
  facet     (information) the unshared flat-shading buffer, 6x the vertices
The index buffer (grid_faces / grid_strips) depends on the size only and is cached.

Part 2, fBm of 6 octaves of 2-D gradient noise (lacunarity 2, gain 0.5) on a 513^2 grid:
  tessera          terrain.fbm (gradient and value noise)
  noise            noise.pnoise2(x, y, octaves=6) called per sample (the package has no array API)
  pyfastnoiselite  FastNoiseLite Perlin + FBm, gen_from_coords on prebuilt float32 coordinates
  opensimplex      opensimplex.noise2array, one call per octave, summed
Peers run in a child process of --peer-python (default: this python); n/a where not installed.
Target: tessera faster than the fastest peer.

Part 4 (--gpu-only runs it alone), a 1025^2 terrain (size 10) orbiting, offscreen 1280x720
single-sampled (the window's moving frames): terrain.evaluation=cpu against =gpu at several
levels of detail (terrain.lod_pixels; 0 = every grid cell), the camera turned 2 degrees a frame,
each frame timed to a glFinish; the configurations interleaved over --rounds, best median kept.

    .venv/bin/python benchmarks/terrain.py [--repeat 7] [--peer-python /path/to/python] [--gpu-only]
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
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402
from timing import median_ms  # noqa: E402
TARGET_MS = 33.0
PEER_N = 513
OCTAVES = 6


# ---------------------------------------------------------------- peers (child process)


def peer_worker(n: int, repeat: int) -> dict:
    """Time the peers on an n x n grid; returns {name: ms or None}. Runs under --peer-python."""
    out: dict = {}
    freq = 8.0 / (n - 1)  # 8 cycles over the grid, like tessera's frequency=8 per tile
    t = np.arange(n) * freq
    try:
        import noise

        def run_noise():
            z = np.empty((n, n))
            for j in range(n):
                y = float(t[j])
                row = z[j]
                for i in range(n):
                    row[i] = noise.pnoise2(float(t[i]), y, octaves=OCTAVES, persistence=0.5, lacunarity=2.0)
            return z

        out["noise.pnoise2 per sample"] = median_ms(run_noise, max(1, repeat // 4), warmup=0)
    except ImportError:
        out["noise.pnoise2 per sample"] = None
    try:
        from pyfastnoiselite.pyfastnoiselite import FastNoiseLite, FractalType, NoiseType

        f = FastNoiseLite(1)
        f.noise_type = NoiseType.NoiseType_Perlin
        f.fractal_type = FractalType.FractalType_FBm
        f.fractal_octaves = OCTAVES
        f.fractal_lacunarity = 2.0
        f.fractal_gain = 0.5
        f.frequency = freq
        x, y = np.meshgrid(np.arange(n, dtype=np.float32), np.arange(n, dtype=np.float32))
        coords = np.ascontiguousarray(np.stack([x.ravel(), y.ravel()]))
        out["pyfastnoiselite"] = median_ms(lambda: f.gen_from_coords(coords), repeat)
    except ImportError:
        out["pyfastnoiselite"] = None
    try:
        import opensimplex

        opensimplex.seed(1)

        def run_os():
            z = np.zeros((n, n))
            for k in range(OCTAVES):
                z += 0.5**k * opensimplex.noise2array(t * 2**k, t * 2**k)
            return z

        out["opensimplex noise2array"] = median_ms(run_os, 1, warmup=0)
    except ImportError:
        out["opensimplex noise2array"] = None
    return out


def run_peers(python: str, n: int, repeat: int) -> dict:
    cmd = [python, str(Path(__file__).resolve()), "--peer-worker", str(n), "--repeat", str(repeat)]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    except (OSError, subprocess.TimeoutExpired) as e:
        print(f"peers: {python} failed: {e}", file=sys.stderr)
        return {}
    if res.returncode != 0:
        print(f"peers: {python} failed:\n{res.stderr}", file=sys.stderr)
        return {}
    return json.loads(res.stdout.strip().splitlines()[-1])


# ---------------------------------------------------------------- tessera


def cases():
    from geometry import terrain as T

    return [
        ("diamond-square", lambda n: T.diamond_square(n, seed=1)),
        ("square-square", lambda n: T.square_square(n, seed=1)),
        ("fbm (6 oct)", lambda n: T.fbm(n, seed=1)),
        ("fbm value (6 oct)", lambda n: T.fbm(n, seed=1, basis="value")),
        ("ridged (6 oct)", lambda n: T.ridged(n, seed=1)),
        ("ridged (8 oct)", lambda n: T.ridged(n, seed=1, octaves=8)),
    ]


def bench_algorithms(sizes, repeat):
    from geometry import terrain as T

    rows = []
    for name, gen in cases():
        for n in sizes:
            spacing = 2.0 / 2**n
            z = gen(n)
            buf = T.vertex_buffer(0.4 * z, spacing, (-1.0, -1.0))
            heights = median_ms(lambda: gen(n), repeat)
            buffer = median_ms(lambda: T.vertex_buffer(0.4 * z, spacing, (-1.0, -1.0), out=buf), repeat)
            facet = median_ms(lambda: T.facet_vertex_buffer(0.4 * z, spacing, (-1.0, -1.0)), max(1, repeat // 3))
            rows.append((name, 2**n + 1, heights, buffer, heights + buffer, facet))
    return rows


def bench_tessera_fbm(repeat):
    from geometry import terrain as T

    n = int(np.log2(PEER_N - 1))
    kw = dict(octaves=OCTAVES, H=1.0, frequency=8.0, seed=1)  # gain 2**-1 = 0.5
    return {
        "tessera fbm (gradient)": median_ms(lambda: T.fbm(n, **kw), repeat),
        "tessera fbm (value)": median_ms(lambda: T.fbm(n, basis="value", **kw), repeat),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 9, 10], help="size exponents n (grid 2^n + 1)")
    ap.add_argument("--peer-python", default=sys.executable, help="python with noise, pyfastnoiselite, opensimplex")
    ap.add_argument("--peer-worker", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--gpu-only", action="store_true", help="only part 4: CPU against GPU evaluation frames")
    ap.add_argument("--rounds", type=int, default=3, help="part 4: interleaved rounds (best median kept)")
    ap.add_argument("--frames", type=int, default=15, help="part 4: frames per configuration and round")
    args = ap.parse_args(argv)
    if args.gpu_only:
        sys.path.insert(0, str(REPO))
        for row in bench_gpu(args.rounds, args.frames):
            print(row)
        return 0

    if args.peer_worker is not None:
        print(json.dumps(peer_worker(args.peer_worker, args.repeat)))
        return 0

    sys.path.insert(0, str(REPO))
    print("Part 1: regeneration per algorithm (ms, median of %d)" % args.repeat)
    print(f"{'algorithm':<20}{'grid':>7}{'heights':>10}{'buffer':>9}{'total':>9}{'vs 33 ms':>10}{'facet buf':>11}")
    for name, size, h, b, tot, facet in bench_algorithms(args.sizes, args.repeat):
        mark = f"{tot / TARGET_MS:>9.2f}x" if size == 513 else f"{'':>10}"
        print(f"{name:<20}{size:>5}^2{h:>10.1f}{b:>9.1f}{tot:>9.1f}{mark}{facet:>11.1f}")
    print("  (ratio column: total / 33 ms target at 513^2; <= 1.00 meets it)")

    print(f"\nPart 2: fBm, {OCTAVES} octaves of 2-D gradient noise, {PEER_N}^2 samples (ms)")
    ours = bench_tessera_fbm(args.repeat)
    peers = run_peers(args.peer_python, PEER_N, args.repeat)
    names = ["noise.pnoise2 per sample", "pyfastnoiselite", "opensimplex noise2array"]
    results = {**ours, **{k: peers.get(k) for k in names}}
    fastest_peer = min((v for k, v in results.items() if k in names and v is not None), default=None)
    for k, v in results.items():
        if v is None:
            print(f"  {k:<28}{'n/a':>10}")
        else:
            rel = f"{v / fastest_peer:>8.2f}x fastest peer" if fastest_peer else ""
            print(f"  {k:<28}{v:>10.1f}  {rel}")
    if fastest_peer:
        ok = ours["tessera fbm (gradient)"] < fastest_peer
        print(f"  target (gradient fBm faster than the fastest peer): {'met' if ok else 'NOT met'}")
    else:
        print("  no peer installed: pass --peer-python")

    print("\nPart 3: the terrain scene in the viewer (ms, median): build (heights, float32 vertex buffer,")
    print("  colors) + upload (VBO, IBO), and one 1280x720 single-sampled frame of it on this GL")
    for row in bench_scene(args.repeat):
        print("  " + row)
    print()
    for row in bench_gpu(args.rounds, args.frames):
        print(row)
    return 0


def bench_gpu(rounds: int, frames: int, size: int = 10, lods=(0.0, 2.0, 4.0, 8.0)):
    """Part 4: frame times of the CPU and GPU paths on the same terrain and orbit."""
    import os

    from viewer import orbit
    from viewer.gpu import GpuMesh
    from viewer.offscreen import OffscreenRenderer
    from viewer.scenes.terrain import TerrainScene
    from viewer.settings import Settings

    r = OffscreenRenderer()
    base = Settings.default("terrain").with_values("terrain", size=size).with_values("camera", elevation=35.0)
    base = base.with_values("render", width=1280, height=720, samples=0)
    configs = [("cpu", None)] + [("gpu", lod) for lod in lods]
    meshes, builds = {}, {}
    for ev, lod in configs:
        s = base.with_values("terrain", evaluation=ev, **({} if lod is None else {"lod_pixels": lod}))
        t0 = time.perf_counter()
        meshes[ev, lod] = (s, GpuMesh(r.ctx, TerrainScene().build(s.params)))
        r.ctx.finish()
        builds[ev, lod] = 1e3 * (time.perf_counter() - t0)
    target = r.target((1280, 720), 0)
    best: dict = {}
    for _ in range(rounds):
        for key in configs:  # interleaved: the machine's load shifts between rounds
            s, mesh = meshes[key]
            cam = s.camera
            times = []
            for k in range(frames + 2):
                cam = orbit.orbit(cam, 2.0, 0.0)
                target.fbo.use()
                r.ctx.finish()
                t = time.perf_counter()
                r.renderer.draw(mesh, s.display, cam, (0, 0, 1280, 720))
                r.ctx.finish()
                if k >= 2:  # the first frames compile and warm up
                    times.append(1e3 * (time.perf_counter() - t))
            best[key] = min(best.get(key, np.inf), float(np.median(times)))
    cpu = best["cpu", None]
    yield (f"Part 4: {2**size + 1}^2 terrain orbiting, 1280x720 single-sampled, {r.ctx.info['GL_RENDERER']}, "
           f"{cpu_name()} ({os.cpu_count()} cores); median of {frames} frames, best of {rounds} interleaved rounds")
    yield f"  {'evaluation':<24}{'build ms':>10}{'frame ms':>10}{'vs cpu':>9}"
    for key in configs:
        ev, lod = key
        name = "cpu" if lod is None else f"gpu, lod_pixels={lod:g}"
        yield f"  {name:<24}{builds[key]:>10.0f}{best[key]:>10.1f}{cpu / best[key]:>8.2f}x"
    for _, mesh in meshes.values():
        mesh.release()
    r.release()


def bench_scene(repeat: int):
    try:
        from viewer.gpu import GpuMesh
        from viewer.offscreen import OffscreenRenderer
        from viewer.scenes.terrain import TerrainScene
        from viewer.settings import Settings
    except ImportError as exc:
        yield f"viewer not importable ({exc})"
        return
    r = OffscreenRenderer()
    yield f"{'algorithm':<16}{'grid':>7}{'build':>9}{'upload':>9}{'b + u':>9}{'frame':>9}"
    for name in ("fbm", "ridged", "diamond-square", "square-square"):
        for size in (7, 8, 9):
            s = Settings.default("terrain").with_values("terrain", algorithm=name, size=size)
            s = s.with_values("render", width=1280, height=720, samples=0)
            builds, uploads, frames = [], [], []
            for _ in range(repeat):
                t0 = time.perf_counter()
                geometry = TerrainScene().build(s.params)
                t1 = time.perf_counter()
                mesh = GpuMesh(r.ctx, geometry)
                r.ctx.finish()
                t2 = time.perf_counter()
                r.draw(mesh, s)
                t3 = time.perf_counter()
                mesh.release()
                builds.append(t1 - t0), uploads.append(t2 - t1), frames.append(t3 - t2)
            b, u, f = (1e3 * float(np.median(x)) for x in (builds, uploads, frames))
            n = 2**size + 1
            yield f"{name:<16}{n:>5}^2{b:>9.1f}{u:>9.1f}{b + u:>9.1f}{f:>9.1f}"
    r.release()


if __name__ == "__main__":
    sys.exit(main())
