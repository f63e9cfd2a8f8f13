"""OBJ reading speed against peers, on files generated here (nothing is downloaded):

  tessera      geometry.obj.parse_obj: full syntax (v/vt/vn, polygons, groups, errors)
  bare numpy   the floor: a reader that only knows this file's exact `v` and `f` lines
  trimesh      trimesh.load(..., file_type="obj", process=False, force="mesh"), if installed

Files: a Loop-subdivided icosphere (10,242 vertices, 20,480 triangles) with per-vertex
`vt` and `vn`, `f v/vt/vn` corners, a header, `o`, `usemtl` and `s` lines, written
(a) at full precision (shortest round-trip floats, tessera's writer) and (b) Blender-style
with 6 decimals, and (c) 3ds Max-style (`v  x y z`, a blank ending each line), which the
fastest tier declines; and (d) a quad-dominant polygon file (Catmull-Clark of Spot's cage).
Prints MB/s (median of --repeat runs) and tessera's ratio to each peer; target >= 100 MB/s.
A second table times each reader tier alone (see geometry/obj/reader.py).

    python benchmarks/obj.py [--repeat 15]
"""

from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_ms  # noqa: E402

from geometry.obj import ObjMesh, format_obj, parse_obj, read_obj  # noqa: E402
from geometry.obj.blocks import parse_blocks  # noqa: E402
from geometry.obj.fast import NotHandled  # noqa: E402
from geometry.obj.reference import parse_reference  # noqa: E402
from geometry.obj.vectorized import parse_vectorized  # noqa: E402
from geometry.primitives import icosphere  # noqa: E402
from geometry.subdivision import catmull_clark_subdivide, loop_subdivide  # noqa: E402


def sphere_obj(precision: int | None) -> bytes:
    m = loop_subdivide(icosphere(4), 1)
    p = m.positions
    n = p / np.linalg.norm(p, axis=1, keepdims=True)
    uv = np.stack([np.arctan2(n[:, 1], n[:, 0]) / (2 * np.pi) + 0.5, np.arccos(np.clip(n[:, 2], -1, 1)) / np.pi], 1)
    corners = m.faces.reshape(-1)
    obj = ObjMesh(
        positions=p,
        face_sizes=np.full(m.n_faces, 3, dtype=np.int64),
        face_vertices=corners,
        texcoords=np.column_stack([uv, np.zeros(len(uv))]),
        normals=n,
        face_texcoords=corners,
        face_normals=corners,
        objects=["sphere"],
        face_objects=np.zeros(m.n_faces, dtype=np.int64),
        materials=["default"],
        face_materials=np.zeros(m.n_faces, dtype=np.int64),
        face_smoothing=np.ones(m.n_faces, dtype=np.int64),
        mtllibs=["sphere.mtl"],
    )
    if precision is None:
        return format_obj(obj)
    # Blender's layout: fixed decimals
    f = lambda rows, kw: "".join(f"{kw} " + " ".join(f"{x:.{precision}f}" for x in r) + "\n" for r in rows.tolist())  # noqa: E731
    c = (corners + 1).reshape(-1, 3).tolist()
    faces = "".join("f " + " ".join(f"{i}/{i}/{i}" for i in tri) + "\n" for tri in c)
    text = "# Blender-style\nmtllib sphere.mtl\no sphere\n" + f(p, "v") + f(uv, "vt") + f(n, "vn")
    return (text + "usemtl default\ns 1\n" + faces).encode()


def max_style(data: bytes) -> bytes:
    """The same file laid out as 3ds Max writes it: two blanks after `v`, one ending each line."""
    return data.replace(b"\nv ", b"\nv  ").replace(b"\n", b" \n")


def polygon_obj() -> bytes:
    cage = read_obj(REPO / "assets" / "spot" / "spot_control_mesh.obj").to_polymesh()
    return format_obj(catmull_clark_subdivide(cage, 3), precision=7)  # 11,712 quads


def bare_numpy(data: bytes):
    """Only what these files hold: `v x y z` and `f a/b/c a/b/c a/b/c` (or `f a b c d`)."""
    lines = data.split(b"\n")
    v = b" ".join(line[2:] for line in lines if line.startswith(b"v "))
    f = b" ".join(line[2:] for line in lines if line.startswith(b"f "))
    positions = np.fromstring(v, sep=" ").reshape(-1, 3)
    ints = np.fromstring(f.replace(b"/", b" "), dtype=np.int64, sep=" ")
    per = 3 if b"/" in f[:64] else 1
    return positions, ints[::per] - 1


def median_s(fn, repeat: int) -> float:
    return median_ms(fn, repeat) / 1e3


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args()
    try:
        import trimesh
    except ImportError:
        trimesh = None

    files = {
        "sphere v/vt/vn, full precision": sphere_obj(None),
        "sphere v/vt/vn, 6 decimals": sphere_obj(6),
        "sphere v/vt/vn, 3ds Max-style": max_style(sphere_obj(6)),
        "Spot CC-3 quads, 7 digits": polygon_obj(),
    }
    print(f"{'file':34s} {'MB':>5s} {'tessera':>9s} {'bare numpy':>11s} {'trimesh':>9s}   tessera / bare, / trimesh")
    for name, data in files.items():
        ours = parse_obj(data)
        positions, _ = bare_numpy(data)
        assert np.array_equal(positions, ours.positions)
        mb = len(data) / 1e6
        t_ours = median_s(lambda d=data: parse_obj(d), args.repeat)
        t_bare = median_s(lambda d=data: bare_numpy(d), args.repeat)
        rates = [mb / t_ours, mb / t_bare]
        if trimesh is not None:
            t_tri = median_s(
                lambda d=data: trimesh.load(io.BytesIO(d), file_type="obj", process=False, force="mesh"),
                max(3, args.repeat // 3),
            )
            rates.append(mb / t_tri)
        cells = [f"{r:6.0f} MB/s" for r in rates] + (["      n/a"] if trimesh is None else [])
        ratios = f"{rates[0] / rates[1]:.2f}x" + (f", {rates[0] / rates[2]:.2f}x" if trimesh is not None else ", n/a")
        print(f"{name:34s} {mb:5.2f} {cells[0]:>9s} {cells[1]:>11s} {cells[2]:>9s}   {ratios}")
    print("target: tessera >= 100 MB/s on the full syntax")
    print()
    tiers = {"1 blocks": parse_blocks, "2 vectorized": parse_vectorized, "reference": parse_reference}
    print(f"{'file':34s} " + " ".join(f"{t:>13s}" for t in tiers) + "   (each tier alone; - = declines)")
    for name, data in files.items():
        cells = []
        for fn in tiers.values():
            try:
                fn(data)
            except NotHandled:
                cells.append(f"{'-':>13s}")
                continue
            cells.append(f"{len(data) / 1e6 / median_s(lambda d=data, f=fn: f(d), max(3, args.repeat // 3)):8.0f} MB/s")
        print(f"{name:34s} " + " ".join(cells))
    print(f"python {sys.executable}, numpy {np.__version__}")


if __name__ == "__main__":
    main()
