"""Laplacians, curvature and smoothing against peer libraries, measured in the same run.

Part 1, the 81,920-face icosphere (level 6), median of --repeat runs: the cotangent Laplacian and
mixed Voronoi mass matrix (libigl cotmatrix + massmatrix), the angle defect (libigl
gaussian_curvature, the same quantity; our Gaussian curvature divides it by the mixed areas too),
principal curvatures and directions (libigl principal_curvature, a quadric fit, against our
per-face tensors, Rusinkiewicz 2004; and our H ± √(H² − K) values alone), 10 iterations of
uniform Taubin (trimesh filter_taubin counts single steps: our 5 λ|μ iterations are its 10;
pymeshlab's stepsmoothnum counts λ|μ pairs, so 10 of ours) and of explicit Laplacian smoothing
(trimesh filter_laplacian). Our "cold" times build every operator; trimesh builds its own inside
the call.

Every run of a part is interleaved with its peers (round robin: ours, peer, ours, peer, ...), so a
load that two other users put on a 2-core machine falls on both sides of a ratio alike.

Part 2, the slider: what a scene pays to regenerate when a slider moves on a ~43k-face mesh (bob
after one Loop subdivision) and on the 82k icosphere, with `SmoothingOperators` kept per mesh;
and the smooth scene's own build (SmoothScene.build of the slider preview, the mesh swapped for
these) for a noise and an iterations move, beside the noise path the scene had before (fresh
operators for every noisy mesh, a volume per iteration).

Part 3, spectral: k = 100 eigenpairs of the bunny, scipy's eigsh on the generalized problem (the
peer a user writes first) against ours (cold, then a k move served from the cache).

    .venv/bin/python benchmarks/smooth.py [--repeat 5]
Ratios are the point, not the absolute numbers: the CPU is printed with them.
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
from connectivity import cpu_name  # noqa: E402
from timing import interleaved_ms, median_ms  # noqa: E402

from geometry.curvature import (angle_defect, gaussian_curvature, principal_curvatures,  # noqa: E402
                                principal_directions)
from geometry.laplacian import cotangent_operators  # noqa: E402
from geometry.mesh import TriMesh  # noqa: E402
from geometry.obj import read_obj  # noqa: E402
from geometry.primitives import icosphere  # noqa: E402
from geometry.smoothing import (SmoothingOperators, add_noise, implicit_fairing, laplacian_smooth,  # noqa: E402
                                spectral_smooth, taubin_smooth)
from geometry.subdivision import subdivide  # noqa: E402

TARGET_MS = 33.0  # one frame at 30 Hz: the slider's budget


def rows_part1(m: TriMesh) -> list[tuple[str, callable, str]]:
    """(name, callable, peer it is compared with or '') for every run of part 1."""
    ops = SmoothingOperators(m)
    _ = ops.uniform  # the cached rows below reuse the edges, the boundary and the operator
    rows = [("tessera cotangent L + mass (one pass)", lambda: cotangent_operators(m), "libigl cotmatrix + massmatrix"),
            ("tessera angle defect (with boundary test)", lambda: angle_defect(m), "libigl gaussian_curvature"),
            ("tessera Gaussian curvature (angle defect / mixed area)", lambda: gaussian_curvature(m),
             "libigl gaussian_curvature"),
            ("tessera principal curvatures + directions (tensor)", lambda: principal_directions(m),
             "libigl principal_curvature"),
            ("tessera principal curvatures (H, K), no directions", lambda: principal_curvatures(m),
             "libigl principal_curvature"),
            ("tessera Taubin 5 λ|μ it. (10 steps), cold", lambda: taubin_smooth(m, 0.5, -0.53, 5, volumes=False),
             "trimesh filter_taubin 10 it."),
            ("tessera Taubin 5 λ|μ it. (10 steps), operators cached",
             lambda: taubin_smooth(m, 0.5, -0.53, 5, ops=ops, volumes=False),
             "trimesh filter_taubin 10 it., operator passed in"),
            ("tessera angle defect, topology cached", lambda: angle_defect(m, ops.topo), "libigl gaussian_curvature"),
            ("tessera Laplacian 10 it., cold", lambda: laplacian_smooth(m, 0.5, 10, volumes=False),
             "trimesh filter_laplacian 10 it.")]
    try:
        import igl

        v, f = m.positions, m.faces
        rows += [("libigl cotmatrix + massmatrix",
                  lambda: (igl.cotmatrix(v, f), igl.massmatrix(v, f, igl.MASSMATRIX_TYPE_VORONOI)), ""),
                 ("libigl cotmatrix", lambda: igl.cotmatrix(v, f), ""),
                 ("libigl massmatrix", lambda: igl.massmatrix(v, f, igl.MASSMATRIX_TYPE_VORONOI), ""),
                 ("libigl gaussian_curvature", lambda: igl.gaussian_curvature(v, f), ""),
                 ("libigl principal_curvature", lambda: igl.principal_curvature(v, f), "")]
    except ImportError:
        pass
    try:
        import trimesh

        def tm():
            return trimesh.Trimesh(m.positions, m.faces, process=False)

        op = trimesh.smoothing.laplacian_calculation(tm())
        rows += [("trimesh filter_taubin 10 it.", lambda: trimesh.smoothing.filter_taubin(tm(), 0.5, 0.53, 10), ""),
                 ("trimesh filter_taubin 10 it., operator passed in",
                  lambda: trimesh.smoothing.filter_taubin(tm(), 0.5, 0.53, 10, laplacian_operator=op), ""),
                 ("trimesh filter_laplacian 10 it.", lambda: trimesh.smoothing.filter_laplacian(tm(), 0.5, 10), "")]
    except ImportError:
        pass
    try:
        import pymeshlab

        def pml():
            ms = pymeshlab.MeshSet()
            ms.add_mesh(pymeshlab.Mesh(m.positions, m.faces.astype(np.int32)))
            ms.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=10)
            return ms.current_mesh().vertex_matrix()

        rows.append(("pymeshlab Taubin 10 steps (incl. mesh copy in)", pml, ""))
    except ImportError:
        pass
    return rows


def part1(repeat: int) -> None:
    m = icosphere(6)
    rows = rows_part1(m)
    times = interleaved_ms({name: fn for name, fn, _ in rows}, repeat)
    print(f"Part 1: icosphere {m.n_faces:,} faces, {m.n_vertices:,} vertices, median of {repeat}")
    print("| method | ms | peer | peer ms | ours / peer |")
    print("|---|---|---|---|---|")
    for name, _, peer in rows:
        if peer:
            pt = times.get(peer)
            ratio = f"{times[name] / pt:.2f}" if pt else "n/a"
            print(f"| {name} | {times[name]:.1f} | {peer} | {pt:.1f} | {ratio} |" if pt else
                  f"| {name} | {times[name]:.1f} | {peer} | missing | n/a |")
    for name, _, peer in rows:
        if not peer:
            print(f"| {name} | {times[name]:.1f} | | | |")


def slider_rows(m: TriMesh, repeat: int) -> list[tuple[str, float]]:
    """What each slider move costs with the operators of the (noisy) mesh cached."""
    ops0 = SmoothingOperators(m)
    noisy = add_noise(m, 0.2, 0, ops=ops0)
    ops = ops0.with_positions(noisy)
    # warm every cache the moves below read
    taubin_smooth(noisy, ops=ops, weights="cotangent")
    implicit_fairing(noisy, 1e-4, 1, ops=ops)

    def noise_move(weights: str):
        # a new noise amount: new positions, the connectivity caches kept, new cotangent weights
        n2 = add_noise(m, 0.3, 0, ops=ops0)
        return taubin_smooth(n2, iterations=10, weights=weights, ops=ops0.with_positions(n2))

    rows = {"operators cold (topology, uniform L, cotangent L + M)":
            lambda: (lambda o: (o.uniform, o.cotangent_step))(SmoothingOperators(noisy)),
            "Taubin 10 λ|μ it. uniform, cached (iterations / λ slider)":
            lambda: taubin_smooth(noisy, 0.5, -0.53, 10, ops=ops),
            "Taubin 10 λ|μ it. cotangent, cached":
            lambda: taubin_smooth(noisy, iterations=10, weights="cotangent", ops=ops),
            "Laplacian 10 it. uniform, cached": lambda: laplacian_smooth(noisy, 0.5, 10, ops=ops),
            "noise slider: noise + Taubin 10 λ|μ it. uniform": lambda: noise_move("uniform"),
            "noise slider: noise + Taubin 10 λ|μ it. cotangent": lambda: noise_move("cotangent"),
            "implicit 1 step, new t (factorization)":
            lambda: implicit_fairing(noisy, float(np.random.uniform(1e-5, 1e-3)), 1, ops=ops),
            "implicit 5 steps, cached t": lambda: implicit_fairing(noisy, 1e-4, 5, ops=ops)}
    rows.update(scene_rows(m))
    return list(interleaved_ms(rows, repeat).items())


def scene_rows(m: TriMesh) -> dict[str, callable]:
    """The smooth scene's own build while a slider moves (its preview: no chart), on mesh m, and
    the noise path it had before (a fresh SmoothingOperators for the mesh in add_noise and for
    every noisy mesh, a volume per iteration) beside it. The scene is pointed at m by replacing
    its mesh lookup for the run."""
    import dataclasses
    import itertools

    import viewer.scenes.smooth as scene
    from viewer.scenes.shading import triangle_list_geometry

    key = f"bench-{id(m)}"
    scene.original_mesh = lambda name, stamp: m if name == key else _real_original(name, stamp)
    scene.mesh_key = lambda name: (name, 0.0) if name == key else _real_mesh_key(name)
    base = scene.SmoothScene.preview(scene.SmoothParams(mesh=key))
    fresh = itertools.count(1)  # every noise move a new amount: a miss of the scene's noisy-mesh cache

    def build(**values):
        return scene.SmoothScene().build(dataclasses.replace(base, **values))

    def old_noise_move(weights: str):
        noisy = add_noise(m, 0.2 + 1e-6 * next(fresh), base.seed)
        r = taubin_smooth(noisy, base.lam, base.mu, base.iterations, weights, ops=SmoothingOperators(noisy))
        return triangle_list_geometry(r.mesh.positions, r.mesh.faces, "vertex", "area")

    it = base.iterations
    return {f"scene: noise move, Taubin {it} it. uniform": lambda: build(noise=0.2 + 1e-6 * next(fresh)),
            f"scene: noise move, Taubin {it} it. cotangent":
            lambda: build(noise=0.2 + 1e-6 * next(fresh), weights="cotangent"),
            f"before: noise move, Taubin {it} it. uniform": lambda: old_noise_move("uniform"),
            f"before: noise move, Taubin {it} it. cotangent": lambda: old_noise_move("cotangent"),
            "scene: iterations move, Taubin uniform": lambda: build(iterations=int(np.random.randint(10, 31))),
            "scene: iterations move, Taubin cotangent":
            lambda: build(iterations=int(np.random.randint(10, 31)), weights="cotangent")}


def scene_iterations() -> int:
    from viewer.scenes.smooth import SmoothParams

    return SmoothParams().iterations


def _real_original(name, stamp):
    from viewer.scenes.simplify_input import original_mesh

    return original_mesh(name, stamp)


def _real_mesh_key(name):
    from viewer.scenes.subdivision import mesh_key

    return mesh_key(name)


def part2(repeat: int) -> None:
    bob = subdivide(read_obj(REPO / "assets" / "bob" / "bob_tri.obj").to_trimesh(), "loop", 1)
    meshes = {f"bob + 1 Loop level ({bob.n_faces:,} faces)": bob, "icosphere 6 (81,920 faces)": icosphere(6)}
    results = {name: slider_rows(m, repeat) for name, m in meshes.items()}
    names = list(results)
    print(f"\nPart 2: a slider move with SmoothingOperators cached (volume history on; the scene's rows: its "
          f"stats' two volumes), median of {repeat}, interleaved; budget {TARGET_MS:.0f} ms")
    print("| move | " + " | ".join(f"{n} ms" for n in names) + " |")
    print("|---|" + "---|" * len(names))
    for i, (label, _) in enumerate(results[names[0]]):
        print(f"| {label} | " + " | ".join(f"{results[n][i][1]:.1f}" for n in names) + " |")
    for n in names:
        r = dict(results[n])
        for w in ("uniform", "cotangent"):
            it = scene_iterations()
            new, old = (r[f"{k}: noise move, Taubin {it} it. {w}"] for k in ("scene", "before"))
            print(f"{n}: scene noise move {w} / before: {new / old:.2f}")


def part3() -> None:
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla

    bunny = read_obj(REPO / "assets" / "bunny.obj").to_trimesh()
    lap, areas = cotangent_operators(bunny)

    def peer():
        return sla.eigsh(-lap, k=100, M=sp.diags(areas), sigma=-1e-8, which="LM")

    def ours_cold():
        return spectral_smooth(bunny, 100, ops=SmoothingOperators(bunny))

    t = interleaved_ms({"peer": peer, "cold": ours_cold}, 3)
    t_peer, t_cold = t["peer"], t["cold"]
    ops = SmoothingOperators(bunny)
    t0 = time.perf_counter()
    spectral_smooth(bunny, 100, ops=ops)
    first = (time.perf_counter() - t0) * 1e3
    t_move = median_ms(lambda: spectral_smooth(bunny, int(np.random.randint(1, 101)), ops=ops), 20)
    print(f"\nPart 3: spectral low-pass, bunny {bunny.n_vertices:,} vertices, k = 100 (median of 3, interleaved)")
    print("| run | ms |")
    print("|---|---|")
    print(f"| scipy eigsh, generalized (−L, M), 100 pairs (peer) | {t_peer:.0f} |")
    print(f"| tessera spectral_smooth k=100, cold (operators + eigsh) | {t_cold:.0f} |")
    print(f"| tessera first solve on a kept SmoothingOperators | {first:.0f} |")
    print(f"| tessera k slider move after it (median of 20) | {t_move:.1f} |")
    print(f"ours cold / peer: {t_cold / t_peer:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"CPU: {cpu_name()}\n")
    part1(args.repeat)
    part2(args.repeat)
    part3()


if __name__ == "__main__":
    main()
