"""Implicit surfaces: grid evaluation of the CSG preset, our marching tetrahedra against
scikit-image's marching cubes (Lewiner et al. 2003, compiled) on the same grid, and polygonize.

The target (issue 18): our marching at 128³ ≤ skimage.measure.marching_cubes on the same grid plus
our grid evaluation, i.e. polygonize ≤ what a user pays who evaluates with us and meshes with
skimage. Every row of a table is interleaved with the others (round robin), so a load on the
shared machine falls on both sides of a ratio alike; medians of --repeat rounds.

    .venv/bin/python benchmarks/implicit.py [--repeat 7] [--example csg-classic]
    .venv/bin/python benchmarks/implicit.py --raymarch [--repeat 7]

--raymarch times a sphere-traced frame at 1280×720 instead (offscreen, the window's renderer, a
frame including the read-back) for csg-classic and blend, with shadows and ambient occlusion off
and on, single-sampled (the window's pass while the view moves, at full size) and 4× MSAA (the
still image and the goldens' setting).
Ratios are the point, not the absolute numbers: the CPU is printed with them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402
from timing import interleaved_ms  # noqa: E402

from geometry.implicit import (EXAMPLES, example, grid_points, marching_cubes, padded_bounds,  # noqa: E402
                               polygonize, sample_grid)
from geometry.implicit.dual_contouring import dual_contour  # noqa: E402


def grid_of(node, resolution):
    lo, hi = padded_bounds(node)
    return grid_points(lo, hi, resolution)


def raymarch(repeat: int) -> None:
    from viewer.offscreen import OffscreenRenderer
    from viewer.scenes.implicit import ImplicitParams
    from viewer.settings import Settings

    off = OffscreenRenderer()
    lighting = {"plain": {"shadows": 0.0, "ao": 0}, "shadows + AO": {}}  # {}: the defaults
    has = {f for f in ImplicitParams.__dataclass_fields__}
    rows, meshes = {}, []
    for name in ("csg-classic", "blend"):
        for light, values in lighting.items():
            for samples in (0, 4):
                s = Settings.default("implicit").with_values("implicit", example=name,
                                                            **{k: v for k, v in values.items() if k in has})
                s = s.with_values("render", width=1280, height=720, samples=samples)
                mesh = off.build(s)
                meshes.append(mesh)
                rows[f"{name}, {light}, {'MSAA 4' if samples else 'no MSAA'}"] = (
                    lambda m=mesh, s=s: off.draw(m, s))
    times = interleaved_ms(rows, repeat, warmup=2)
    print(f"CPU: {cpu_name()}; GL: {off.ctx.info['GL_RENDERER']}; 1280x720, median of {repeat} interleaved rounds\n")
    print("| frame | ms | fps |")
    print("|---|---|---|")
    for label, ms in times.items():
        print(f"| {label} | {ms:.1f} | {1000 / ms:.1f} |")
    for mesh in meshes:
        mesh.release()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--example", default="csg-classic", choices=EXAMPLES)
    ap.add_argument("--raymarch", action="store_true", help="time raymarched frames at 1280x720 instead")
    args = ap.parse_args()
    if args.raymarch:
        raymarch(args.repeat)
        return
    node = example(args.example)
    print(f"CPU: {cpu_name()}; {args.example}; median of {args.repeat} interleaved rounds\n")

    rows = {}
    grids = {}
    for res in (64, 128):
        origin, h, shape = grid_of(node, res)
        grids[res] = (origin, h, shape, sample_grid(node, origin, h, shape))
        rows[f"grid evaluation {res}³"] = (lambda o=origin, h=h, s=shape: sample_grid(node, o, h, s))
    origin, h, shape, f = grids[128]
    rows["tessera marching tetrahedra 128³"] = lambda: marching_cubes(f, h, origin)
    try:
        from skimage.measure import marching_cubes as sk_marching_cubes

        rows["skimage marching_cubes 128³"] = lambda: sk_marching_cubes(f, 0.0, spacing=(h, h, h))
    except ImportError:
        print("scikit-image is not installed: no peer rows (pip install scikit-image)\n")
    rows["tessera polygonize 128³ (evaluation + marching)"] = lambda: polygonize(node, 128)
    rows["tessera dual contouring 128³ (evaluation + QEF)"] = lambda: dual_contour(node, 128)
    times = interleaved_ms(rows, args.repeat)

    ours = marching_cubes(f, h, origin)
    print(f"grid {shape}, our mesh {ours.n_vertices:,} vertices, {ours.n_faces:,} faces")
    sk = times.get("skimage marching_cubes 128³")
    if sk:
        v, fa, _, _ = sk_marching_cubes(f, 0.0, spacing=(h, h, h))
        print(f"skimage mesh {len(v):,} vertices, {len(fa):,} faces\n")
    print("| step | ms | / skimage marching | / (skimage + grid evaluation) |")
    print("|---|---|---|---|")
    budget = (sk + times["grid evaluation 128³"]) if sk else None
    for name, ms in times.items():
        r1 = f"{ms / sk:.2f}" if sk else "n/a"
        r2 = f"{ms / budget:.2f}" if budget and "128" in name else ""
        print(f"| {name} | {ms:.1f} | {r1} | {r2} |")
    if sk:
        mc = times["tessera marching tetrahedra 128³"]
        verdict = "met" if mc <= budget else "missed"
        print(f"\ntarget: marching 128³ ({mc:.1f} ms) <= skimage ({sk:.1f}) + grid evaluation "
              f"({times['grid evaluation 128³']:.1f}) = {budget:.1f} ms: {verdict}")


if __name__ == "__main__":
    main()
