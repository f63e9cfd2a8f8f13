"""Surfaces of revolution and sweeps at 512 x 512 samples against trimesh, measured in the same run.

What a slider move regenerates (issue 16's budget: one frame at 30 Hz, 33 ms): the profile or the
path sampled, the mesh's positions, exact (revolve) or sampled (sweep) normals, and the strips,
one per ring. "cold" clears the cached strips (and the sweep's cap triangulation) first (a change
of segments, samples or section); "warm" keeps them (a move of the angle, the twist, the taper, the path's shape). The scene rows are
the whole `build()` the viewer runs, Draw objects and stats included.

Peers: trimesh.creation.revolve on the same (r, z) polyline with 512 sections (no normals are
computed at creation; trimesh makes them lazily: one row adds them), and
trimesh.creation.sweep_polygon on the same circle and helix (its frames are its own: slice planes
at the averaged segment directions), which needs shapely for its polygon (reported missing when
shapely is not installed; `pip install --no-deps --target DIR shapely` and PYTHONPATH=DIR give it
to this script without touching the project's environment). Every run of a part is
interleaved with its peers (round robin), so a load that other users put on a 2-core machine
falls on both sides of a ratio alike.

    .venv/bin/python benchmarks/surfaces.py [--repeat 9]
Ratios are the point, not the absolute numbers: the CPU is printed with them.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402

from geometry import revolve as revolve_module  # noqa: E402
from geometry import sweep as sweep_module  # noqa: E402
from timing import interleaved_ms  # noqa: E402
from geometry.revolve import profile, revolve  # noqa: E402
from geometry.sweep import extrude, path, section, sweep  # noqa: E402

TARGET_MS = 33.0  # one frame at 30 Hz
N = 512


def cold(fn):
    """fn with the strips recomputed, as after a change of segments or samples."""
    def run():
        revolve_module._topology.cache_clear()
        sweep_module._tube_strips.cache_clear()
        sweep_module._cap_triangles.cache_clear()
        return fn()
    return run


def rows_revolve() -> list[tuple[str, callable, str]]:
    vase = profile("vase", N)

    def ours(name):
        return lambda: revolve(profile(name, N if name != "torus" else N + 1), N)

    peer = "trimesh revolve vase (process=False)"
    rows = [(f"tessera revolve vase {N} x {N} (profile + mesh + exact normals), warm", ours("vase"), peer),
            (f"tessera revolve vase {N} x {N}, cold", cold(ours("vase")), peer),
            (f"tessera revolve vase {N} x {N}, warm, against trimesh's default", ours("vase"),
             "trimesh revolve vase (default: process=True merges the pole)"),
            (f"tessera revolve vase {N} x {N}, warm, against trimesh + its normals", ours("vase"),
             "trimesh revolve vase (process=False) + vertex_normals"),
            (f"tessera revolve torus {N + 1} x {N} (rational circle), warm", ours("torus"),
             "trimesh revolve torus (process=False)"),
            (f"tessera revolve vase {N} x {N}, 270°, warm", lambda: revolve(profile("vase", N), N, 270.0),
             "trimesh revolve vase 270° (process=False)")]
    try:
        from viewer.scenes.revolve import RevolveParams, RevolveScene

        params = dataclasses.replace(RevolveParams(), profile="vase", samples=N, segments=N)
        rows.append((f"RevolveScene.build vase {N} x {N} (exact normals)", lambda: RevolveScene().build(params), ""))
    except ImportError:
        pass
    try:
        import trimesh

        torus = profile("torus", N + 1)[0]
        raw = {"process": False}
        rows += [("trimesh revolve vase (process=False)", lambda: trimesh.creation.revolve(vase[0], sections=N, **raw), ""),
                 ("trimesh revolve vase (default: process=True merges the pole)",
                  lambda: trimesh.creation.revolve(vase[0], sections=N), ""),
                 ("trimesh revolve vase (process=False) + vertex_normals",
                  lambda: trimesh.creation.revolve(vase[0], sections=N, **raw).vertex_normals, ""),
                 ("trimesh revolve torus (process=False)", lambda: trimesh.creation.revolve(torus, sections=N, **raw), ""),
                 ("trimesh revolve vase 270° (process=False)",
                  lambda: trimesh.creation.revolve(vase[0], angle=np.radians(270.0), sections=N, **raw), "")]
    except ImportError:
        pass
    return rows


def rows_sweep() -> list[tuple[str, callable, str]]:
    circle = section("circle", N)

    def ours(name, frames, caps=True):
        def run():
            p, d1, d2 = path(name, N)
            return sweep(circle, p, d1, d2, frames, caps=caps)
        return run

    peer = "trimesh sweep_polygon helix, capped"
    rows = [(f"tessera sweep circle {N} along helix {N}, RMF, capped, warm", ours("helix", "rmf"), peer),
            (f"tessera sweep circle {N} along helix {N}, RMF, capped, cold", cold(ours("helix", "rmf")), peer),
            (f"tessera sweep circle {N} along helix {N}, Frenet, capped, warm", ours("helix", "frenet"), peer),
            (f"tessera sweep circle {N} along helix {N}, RMF, no caps, warm", ours("helix", "rmf", False),
             "trimesh sweep_polygon helix, no caps"),
            (f"tessera sweep circle {N} along the inflection S {N}, RMF, warm", ours("inflection", "rmf"), ""),
            (f"tessera extrude circle {N}, {N} rings, twist 180°, taper 0.5", lambda: extrude(circle, 1.0, N, 180.0, 0.5),
             "")]
    try:
        from viewer.scenes.sweep import SweepParams, SweepScene

        params = dataclasses.replace(SweepParams(), path="helix", section="circle", samples=N, section_points=N)
        rows.append((f"SweepScene.build helix x circle {N} x {N}", lambda: SweepScene().build(params), ""))
    except ImportError:
        pass
    try:
        import shapely.geometry
        import trimesh

        poly = shapely.geometry.Polygon(circle)
        helix = path("helix", N)[0]
        rows += [("trimesh sweep_polygon helix, capped", lambda: trimesh.creation.sweep_polygon(poly, helix), ""),
                 ("trimesh sweep_polygon helix, no caps",
                  lambda: trimesh.creation.sweep_polygon(poly, helix, cap=False), "")]
    except ImportError:
        pass
    return rows


def part(title: str, rows, repeat: int) -> None:
    times = interleaved_ms({name: fn for name, fn, _ in rows}, repeat)
    print(f"{title}, median of {repeat}, interleaved; budget {TARGET_MS:.0f} ms")
    print("| method | ms | within budget | peer | peer ms | ours / peer |")
    print("|---|---|---|---|---|---|")
    for name, _, peer in rows:
        ok = "yes" if times[name] <= TARGET_MS else "no"
        if peer and peer in times:
            print(f"| {name} | {times[name]:.1f} | {ok} | {peer} | {times[peer]:.1f} | {times[name] / times[peer]:.2f} |")
        elif peer:
            print(f"| {name} | {times[name]:.1f} | {ok} | {peer} | missing | n/a |")
    for name, _, peer in rows:
        if not peer:
            print(f"| {name} | {times[name]:.1f} | {'yes' if times[name] <= TARGET_MS else 'no'} | | | |")
    missing = {peer for _, _, peer in rows if peer and peer not in times}
    for peer in sorted(missing):
        print(f"(missing: {peer}: " + ("shapely is not installed" if "sweep_polygon" in peer else "not importable") + ")")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args()
    print(f"CPU: {cpu_name()}\n")
    part(f"Revolution, {N} profile samples x {N} segments", rows_revolve(), args.repeat)
    print()
    part(f"Sweep, {N} path samples x {N} section points", rows_sweep(), args.repeat)


if __name__ == "__main__":
    main()
