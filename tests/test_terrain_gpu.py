"""The terrain evaluated in the tessellation shaders equals the CPU heightfield (geometry/terrain):
every vertex the TES emits, captured into a storage buffer, is a grid vertex of the CPU path
with its height, normal and colour; the consistency properties of the lattice hash (another
resolution, another level of detail, the neighbouring tile) hold on the GPU; shared patch edges
get the same vertices from both sides (no cracks); and the pictures of both paths agree."""

from __future__ import annotations

import dataclasses

import moderngl
import numpy as np
import pytest

from geometry import terrain as T
from imagecompare import compare
from viewer.export import export_mesh
from viewer.resources import program_sources
from viewer.scenes.base import GpuTerrain
from viewer.scenes.terrain import TerrainScene
from viewer.settings import Settings
from viewer import terrain_gpu as TG

FLOATS = 12  # per captured vertex: patch, gx, gy, x, y, z, nx, ny, nz, r, g, b


def capture(ctx, t: GpuTerrain, view=None, proj=None, viewport=(0, 0, 64, 64), lod=0.0, **defines) -> np.ndarray:
    """(K, 12) for every vertex the evaluation shader emitted (see FLOATS)."""
    src = program_sources("terrain_gpu.glsl", {**TG.program_defines(t, 3), "CAPTURE": 1, **defines}, TG.STAGES,
                          version=430)
    prog = ctx.program(**src)
    tb = TG.TerrainBuffers(ctx, t)
    capacity = 2 * len(tb.corners) // 4 * (TG.PATCH_CELLS + 1) ** 2
    buf = ctx.buffer(reserve=4 + 4 * FLOATS * capacity)
    buf.write(np.zeros(1, np.uint32).tobytes())
    buf.bind_to_storage_buffer(0)
    fbo = ctx.simple_framebuffer(viewport[2:])
    fbo.use()
    eye = np.eye(4, dtype=np.float32)
    tb.draw(prog, eye if view is None else view, eye if proj is None else proj, viewport, lod)
    count = int(np.frombuffer(buf.read(4), np.uint32)[0])
    out = np.frombuffer(buf.read(4 * FLOATS * count, offset=4), np.float32).reshape(count, FLOATS).copy()
    for b in (buf, fbo, prog):
        b.release()
    tb.release()
    return out


def gpu_terrain(p) -> GpuTerrain:
    return TerrainScene().build(p).terrain


def params(**values):
    return dataclasses.replace(Settings.default("terrain").params, evaluation="gpu", **values)


def cpu_vertices(p) -> tuple[np.ndarray, np.ndarray]:
    """The CPU path's vertex buffer (x y z nx ny nz) and colours, without the water."""
    g = TerrainScene().build(dataclasses.replace(p, evaluation="cpu", water=False))
    return np.column_stack([g.positions, g.normals]), g.colors


CASES = {
    "fbm": dict(size=6),
    "ridged": dict(algorithm="ridged", size=6, ridge_offset=0.9, height=0.45),
    # frequencies that are not powers of two: the shader's split scales carry the fraction
    "fbm-odd": dict(size=5, lacunarity=2.35, frequency=3.25, octaves=9, roughness=0.4, seed=2**31 - 5),
    "ridged-odd": dict(algorithm="ridged", size=7, lacunarity=1.85, frequency=5.5, octaves=7, seed=77),
    # every octave at full weight, the finest at 16 * 4^11 cells per tile (x ~ 10^7 lattice units)
    "fbm-extreme": dict(size=4, lacunarity=4.0, frequency=16.0, octaves=12, roughness=0.0),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_tes_vertices_are_the_cpu_heightfield(offscreen, name):
    p = params(**CASES[name])
    t = gpu_terrain(p)
    got = capture(offscreen.ctx, t)
    n = 2**p.size + 1
    gi, gj = got[:, 1].astype(int), got[:, 2].astype(int)
    assert np.array_equal(got[:, 1:3], np.round(got[:, 1:3]))  # every vertex a grid sample
    assert len(set(zip(gi, gj))) == n * n  # at full detail, all of them
    vertices, colors = cpu_vertices(p)
    k = gj * n + gi
    assert np.abs(got[:, 3:6] - vertices[k, :3]).max() < 1e-5  # positions (heights) within 1e-5
    # normals: central differences divide the heights' float32 rounding by 2 s
    assert np.abs(got[:, 6:9] - vertices[k, 3:]).max() < 2e-4
    assert np.abs(got[:, 9:12] - colors[k]).max() < 2e-3  # the colour ramps multiply that by 5


def test_tes_heights_between_octave_cells_equal_fbm_at(offscreen):
    """Against the direct per-point form (fbm_at) at the GPU's own vertex positions."""
    p = params(size=7, lacunarity=2.2, frequency=1.75, octaves=8)
    t = gpu_terrain(p)
    got = capture(offscreen.ctx, t)
    a = t.arguments
    x, y = (got[:, k].astype(np.float64) / 2**p.size for k in (1, 2))
    want = T.fbm_at(x, y, octaves=a["octaves"], lacunarity=a["lacunarity"], H=a["H"], frequency=a["frequency"],
                    seed=a["seed"])
    assert np.abs(got[:, 5] - p.height * want / t.peak).max() < 1e-5


def _by_sample(got) -> dict:
    return {(int(a), int(b)): tuple(row) for a, b, row in zip(got[:, 1], got[:, 2], got[:, 3:9])}


def test_internal_consistency_on_the_gpu(offscreen):
    """A grid point's vertex does not depend on the level of detail it was drawn at, nor on the
    resolution: the 65^2 grid's vertices are every other vertex of the 129^2 grid, same bits."""
    p = params(size=7)
    t = gpu_terrain(p)
    full = _by_sample(capture(offscreen.ctx, t))
    view, proj = _grazing(offscreen, p)
    coarse = capture(offscreen.ctx, t, view, proj, (0, 0, 256, 256), lod=12.0)
    samples = {(int(a), int(b)) for a, b in coarse[:, 1:3]}
    assert 0 < len(samples) < len(full) / 2  # the view drew fewer vertices
    for key, row in _by_sample(coarse).items():
        assert row == full[key]
    half = capture(offscreen.ctx, dataclasses.replace(t, size_exp=6))
    for (a, b), row in _by_sample(half).items():
        assert row[2] == full[2 * a, 2 * b][2]  # heights, bitwise (normals: another spacing)


def test_external_consistency_on_the_gpu(offscreen):
    """The neighbouring tile's border is this tile's border, bitwise, and both equal the CPU's tiles."""
    p = params(size=5, octaves=7)
    t = gpu_terrain(p)
    here = capture(offscreen.ctx, t)
    right = capture(offscreen.ctx, dataclasses.replace(t, tile=(1, 0)))
    last = 2**p.size
    a = {int(r[2]): r[5] for r in here if r[1] == last}
    b = {int(r[2]): r[5] for r in right if r[1] == 0}
    assert len(a) == last + 1 and a == b
    cpu = T.fbm(p.size, tile=(1, 0), **{k: v for k, v in t.arguments.items()})
    gi, gj = right[:, 1].astype(int), right[:, 2].astype(int)
    assert np.abs(right[:, 5] - p.height * cpu[gj, gi] / t.peak).max() < 1e-5


def _grazing(offscreen, p, elevation=6.0, distance=0.45):
    s = Settings.default("terrain").with_values("camera", elevation=elevation, distance=distance)
    mesh = offscreen.build(s.with_values("terrain", **{f.name: getattr(p, f.name) for f in dataclasses.fields(p)}))
    view, proj = offscreen.renderer.matrices(mesh, s.display, s.camera, (0, 0, 256, 256))
    mesh.release()
    return view, proj


def shared_edge_mismatches(got, cells: int) -> int:
    """Over every side shared by two patches, the vertices one patch put there and the other did
    not (a T-junction: the crack of a naive per-patch level of detail)."""
    sides: dict = {}
    for row in got:
        gx, gy = float(row[1]), float(row[2])
        if gx % cells == 0 and gy % cells:
            key = ("x", gx, int(gy // cells))
        elif gy % cells == 0 and gx % cells:
            key = ("y", gy, int(gx // cells))
        else:
            continue  # inside a patch, or a patch corner (every patch has its corners)
        sides.setdefault(key, {}).setdefault(int(row[0]), set()).add((gx, gy, float(row[5])))
    bad = 0
    for per_patch in sides.values():
        if len(per_patch) == 2:
            a, b = per_patch.values()
            bad += len(a ^ b)
    return bad


@pytest.mark.parametrize("unmatched", [False, True])
def test_shared_patch_sides_get_the_same_vertices(offscreen, unmatched):
    """Crack-free by construction: an edge's level depends on its two ends only. The naive
    variant (each patch at its own level on every side) shows what the check catches."""
    p = params(size=8)
    t = gpu_terrain(p)
    view, proj = _grazing(offscreen, p)
    got = capture(offscreen.ctx, t, view, proj, (0, 0, 256, 256), lod=6.0,
                  **({"UNMATCHED_EDGES": 1} if unmatched else {}))
    patches = {round(float(v)) for v in got[:, 0]}
    assert 10 < len(patches) < 256  # many patches drawn, some culled
    per_patch = np.bincount(got[:, 0].astype(int))
    assert len(set(per_patch[per_patch > 0])) >= 3  # at several levels of detail
    bad = shared_edge_mismatches(got, TG.PATCH_CELLS)
    assert (bad > 0) if unmatched else (bad == 0)


def test_no_holes_in_a_view_filled_with_terrain(offscreen):
    """From above the tile, close in, the terrain fills the view: any background pixel is a crack.
    The same view drawn with unmatched edge levels has some."""
    s = Settings.default("terrain").with_values("terrain", evaluation="gpu", size=8, water=False, lod_pixels=8.0)
    s = s.with_values("camera", elevation=70.0, distance=0.2).with_values("display", background="black")
    s = s.with_values("render", width=256, height=256, samples=0)
    image, _ = offscreen.render(s)
    assert (image.max(axis=-1) == 0).sum() == 0
    mesh = offscreen.build(s)
    naive = offscreen.ctx.program(**program_sources(
        "terrain_gpu.glsl", {**TG.program_defines(mesh.terrain.terrain, 3), "UNMATCHED_EDGES": 1}, TG.STAGES))
    try:
        target = offscreen.target((256, 256), 0)
        target.fbo.use()
        offscreen.ctx.viewport = (0, 0, 256, 256)
        offscreen.ctx.enable(moderngl.DEPTH_TEST)
        offscreen.ctx.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        view, proj = offscreen.renderer.matrices(mesh, s.display, s.camera, (0, 0, 256, 256))
        mesh.terrain.draw(naive, view, proj, (0, 0, 256, 256))
        assert (target.read().max(axis=-1) == 0).sum() > 0
    finally:
        naive.release()
        mesh.release()


@pytest.mark.parametrize("algorithm,lod", [("fbm", 0.0), ("ridged", 0.0)])
def test_gpu_and_cpu_pictures_agree(offscreen, algorithm, lod):
    """Within the goldens' tolerance. The vertices are the same; the quads domain splits some cells
    along the other diagonal (its pattern is symmetric about the patch centre), so grids with cells
    of several pixels differ along silhouettes: 513^2 in 200 pixels keeps them under a pixel. Coarser
    levels of detail (triangles of 4 px) lose the fine relief: a different picture."""
    s = Settings.default("terrain").with_values("terrain", algorithm=algorithm, size=9, lod_pixels=lod)
    s = s.with_values("camera", elevation=35.0).with_values("render", width=200, height=200, samples=0)
    cpu, _ = offscreen.render(s)
    gpu, stats = offscreen.render(s.with_values("terrain", evaluation="gpu"))
    assert stats["evaluation"].startswith("GPU")
    assert compare(gpu, cpu).matches
    other, _ = offscreen.render(s.with_values("terrain", evaluation="gpu", seed=5))
    assert not compare(other, cpu).matches  # the comparison sees a different terrain


def test_diamond_square_stays_on_the_cpu_and_says_so():
    """Diamond-square is recursive (a sample needs its coarser levels), so no shader evaluates it
    per vertex: the panel hides terrain.evaluation for it, and a settings file or --set that asks
    for the GPU gets the CPU terrain with a note naming the algorithms the GPU takes."""
    from viewer.params import specs

    p = params(algorithm="diamond-square", size=5)
    g = TerrainScene().build(p)
    assert g.terrain is None and len(g.positions) == 33 * 33 + 4
    assert "GPU evaluates fbm and ridged" in g.info["evaluation"]
    evaluation = {s.name: s for s in specs(type(p))}["evaluation"]
    assert not evaluation.applies(p) and evaluation.applies(dataclasses.replace(p, algorithm="ridged"))


def test_export_writes_the_cpu_mesh(tmp_path):
    from geometry.obj import read_obj

    s = Settings.default("terrain").with_values("terrain", evaluation="gpu", size=5)
    mesh = read_obj(export_mesh(s, tmp_path / "t.obj"))
    cpu = TerrainScene().build(dataclasses.replace(s.params, evaluation="cpu")).source.get_mesh()
    assert np.array_equal(mesh.positions, cpu.positions)
    assert np.array_equal(mesh.face_vertices.reshape(-1, 3), cpu.faces)


def test_picking_names_the_cpu_mesh_face_under_the_pixel(offscreen):
    from viewer.picking import pick_scene

    """The GPU pass writes the CPU face whose grid cell holds the point: at full detail the face the
    CPU picture has there (the triangles may be split along the other diagonal: then the point is
    the GPU surface's, on the other triangle of the same cell); the water is not the terrain's."""
    s = Settings.default("terrain").with_values("terrain", size=5).with_values(
        "camera", elevation=60.0).with_values("render", width=128, height=128, samples=0)
    gpu_settings = s.with_values("terrain", evaluation="gpu", lod_pixels=0.0)
    hits = 0
    for x, y in ((64, 64), (40, 70), (90, 50), (64, 90)):
        cpu = pick_scene(offscreen, s, x, y, "face")
        gpu = pick_scene(offscreen, gpu_settings, x, y, "face")
        assert (cpu is None) == (gpu is None)
        if cpu is not None:
            hits += 1
            assert gpu.index // 2 == cpu.index // 2  # the same cell
            assert np.allclose(gpu.point, cpu.point, atol=2e-3)
    assert hits >= 2
    assert pick_scene(offscreen, gpu_settings, 2, 2, "face") is None  # the background


def test_display_variants_draw_on_the_gpu_terrain(offscreen):
    """Facet shading, the wireframe and per-patch colours (display.strip_colors) compile and show."""
    s = Settings.default("terrain").with_values("terrain", evaluation="gpu", size=6).with_values(
        "camera", elevation=35.0).with_values("render", width=128, height=128, samples=0)
    plain, _ = offscreen.render(s)
    for other in (s.with_values("terrain", normals="facet"), s.with_values("display", wireframe=True),
                  s.with_values("display", strip_colors=True)):
        image, _ = offscreen.render(other)
        assert not compare(image, plain).matches


def test_the_gpu_build_needs_no_preview_and_frames_the_tile():
    p = params(size=10)
    assert TerrainScene.preview(p) is p  # its build is the CPU heights' peak: no mesh, no upload
    g = TerrainScene().build(dataclasses.replace(p, size=6))
    assert g.terrain.max_triangles == 2 * 64 * 64 == g.n_triangles - 2  # plus the water quad
    assert np.allclose(g.framed_points()[:, :2], [[-1, -1], [1, 1]])
