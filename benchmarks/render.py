"""Frame time (render + readback) at 1024x768 of an 81,920-triangle icosphere, same camera:

  tessera      our renderer (background pass, Blinn-Phong, two lights), via OffscreenRenderer
  bare         the floor: one Lambert program, one indexed draw, resolve, read — plain moderngl
  pyrender     pyrender's OffscreenRenderer (EGL), if it imports (or --pyrender-python PATH)

Each contender runs in its own process (GL libraries are not mixed in one process), at MSAA 0 and 4.
Prints a table and tessera's ratio to the floor; target: <= 1.3x at equal MSAA.

    .venv/bin/python benchmarks/render.py [--frames 60] [--pyrender-python /path/to/python]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_ms  # noqa: E402

SIZE = (1024, 768)
LEVEL = 6  # icosphere level: 20 * 4^6 = 81920 triangles


def bench_tessera(samples: int, frames: int) -> float:
    from viewer.offscreen import OffscreenRenderer
    from viewer.settings import Settings

    r = OffscreenRenderer("egl")
    s = Settings.default("shapes").with_values("shapes", shape="icosphere", icosphere_level=LEVEL, normals="vertex")
    s = s.with_values("render", width=SIZE[0], height=SIZE[1], samples=samples)
    mesh = r.build(s)
    assert mesh.stats["triangles"] == 20 * 4**LEVEL
    return median_ms(lambda: r.draw(mesh, s), frames, warmup=5)


BARE_VS = """#version 410 core
in vec3 in_position; in vec3 in_normal; uniform mat4 u_mvp; out vec3 v_normal;
void main() { v_normal = in_normal; gl_Position = u_mvp * vec4(in_position, 1.0); }"""
BARE_FS = """#version 410 core
in vec3 v_normal; out vec4 color;
void main() { color = vec4(vec3(max(dot(normalize(v_normal), normalize(vec3(0.3, 0.5, 0.8))), 0.0)), 1.0); }"""


def bench_bare(samples: int, frames: int) -> float:
    import moderngl

    from geometry.normals import vertex_normals
    from geometry.primitives import icosphere

    ctx = moderngl.create_context(standalone=True, backend="egl", require=410)
    mesh = icosphere(LEVEL)
    normals = vertex_normals(mesh.positions, mesh.faces, "angle")
    vbo = ctx.buffer(np.hstack([mesh.positions, normals]).astype("f4").tobytes())
    ibo = ctx.buffer(mesh.faces.astype("u4").tobytes())
    prog = ctx.program(vertex_shader=BARE_VS, fragment_shader=BARE_FS)
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_position", "in_normal")], index_buffer=ibo, index_element_size=4)
    from viewer.camera import matrices
    from viewer.settings import CameraParams

    view, proj = matrices(CameraParams(), np.zeros(3), 1.0, SIZE[0] / SIZE[1])  # tessera's default camera
    prog["u_mvp"].write((view @ proj).astype("f4").tobytes())
    ms = samples if samples > 1 else 0
    fbo = ctx.framebuffer(ctx.renderbuffer(SIZE, 4, samples=ms), ctx.depth_renderbuffer(SIZE, samples=ms))
    resolve = ctx.framebuffer(ctx.renderbuffer(SIZE, 4)) if ms else fbo
    ctx.enable(moderngl.DEPTH_TEST)

    def frame():
        fbo.use()
        fbo.clear(0.9, 0.9, 0.9, 1.0)
        vao.render(moderngl.TRIANGLES)
        if ms:
            ctx.copy_framebuffer(resolve, fbo)
        resolve.read(components=3, alignment=1)

    return median_ms(frame, frames, warmup=5)


def bench_pyrender(samples: int, frames: int) -> float:
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import pyrender
    import trimesh

    if samples not in (0, 4):
        raise SystemExit("pyrender renders with its own fixed multisampling")
    m = trimesh.creation.icosphere(LEVEL)
    scene = pyrender.Scene()
    scene.add(pyrender.Mesh.from_trimesh(m))
    pose = np.eye(4)
    pose[2, 3] = 3.5
    scene.add(pyrender.PerspectiveCamera(yfov=0.7), pose=pose)
    scene.add(pyrender.DirectionalLight(intensity=3.0), pose=pose)
    r = pyrender.OffscreenRenderer(*SIZE)
    return median_ms(lambda: r.render(scene), frames, warmup=5)


CONTENDERS = {"tessera": bench_tessera, "bare": bench_bare, "pyrender": bench_pyrender}


def _run_child(name: str, samples: int, frames: int, python: str) -> float | str:
    cmd = [python, __file__, "--child", name, "--samples", str(samples), "--frames", str(frames)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        err = (proc.stderr.strip().splitlines() or ["failed"])[-1]
        return f"n/a ({err[:60]})"
    return json.loads(lines[-1])["ms"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--rounds", type=int, default=2, help="interleaved rounds; the best median counts (machine noise)")
    ap.add_argument("--pyrender-python", default=sys.executable, help="a Python that has pyrender (default: this one)")
    ap.add_argument("--child", choices=sorted(CONTENDERS), help=argparse.SUPPRESS)
    ap.add_argument("--samples", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps({"ms": CONTENDERS[args.child](args.samples, args.frames)}))
        return

    print(f"render + readback, {SIZE[0]}x{SIZE[1]}, icosphere {20 * 4**LEVEL} triangles, median of {args.frames} frames (ms)")
    print(f"{'contender':<10} {'MSAA 0':>10} {'MSAA 4':>10}")
    results: dict[str, list] = {name: ["—", "—"] for name in CONTENDERS}
    for _ in range(args.rounds):
        for name in CONTENDERS:
            python = args.pyrender_python if name == "pyrender" else sys.executable
            for i, s in enumerate((0, 4)):
                if name == "pyrender" and s == 0:
                    continue  # pyrender has no MSAA switch
                ms = _run_child(name, s, args.frames, python)
                best = results[name][i]
                if not isinstance(best, float) or (isinstance(ms, float) and ms < best):
                    results[name][i] = ms
    for name, row in results.items():
        print(f"{name:<10} " + " ".join(f"{v:>10.2f}" if isinstance(v, float) else f"{v:>10}" for v in row))
    for i, s in enumerate((0, 4)):
        ours, floor = results["tessera"][i], results["bare"][i]
        if isinstance(ours, float) and isinstance(floor, float):
            print(f"tessera / bare floor at MSAA {s}: {ours / floor:.2f}x (target <= 1.30x)")


if __name__ == "__main__":
    main()
