"""Bézier curves and patches evaluated on the GPU equal geometry/bezier (float64) at the same
parameters. The shaders' CAPTURE variants append every evaluated point to a storage buffer."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.bezier import evaluate, patch_point, rational_evaluate
from geometry.errors import GeometryError
from geometry.bezier import PiecewiseCubic
from viewer.resources import program_sources
from viewer.scenes.base import CURVE_MAX_POINTS
from viewer.scenes.curve import CurveScene
from viewer.scenes.patches import teapot_patches
from viewer.settings import Settings


def _captured(ctx, capacity: int, floats: int):
    buf = ctx.buffer(reserve=4 + 4 * floats * capacity)
    buf.write(np.zeros(1, np.uint32).tobytes())
    buf.bind_to_storage_buffer(0)
    return buf


def _read(buf, floats):
    count = int(np.frombuffer(buf.read(4), np.uint32)[0])
    return np.frombuffer(buf.read(4 * floats * count, offset=4), np.float32).reshape(count, floats)


def gpu_patch_points(ctx, control: np.ndarray, level: int) -> np.ndarray:
    """(K, 6): patch id, u, v, x, y, z for every vertex the TES evaluated."""
    src = program_sources("patch.glsl", {"CAPTURE": 1},
                          ("vertex_shader", "tess_control_shader", "tess_evaluation_shader", "fragment_shader"),
                          version=430)
    prog = ctx.program(**src)
    prog["u_level"].value = float(level)
    prog["u_view"].write(np.eye(4, dtype=np.float32).tobytes())
    prog["u_proj"].write(np.eye(4, dtype=np.float32).tobytes())
    vbo = ctx.buffer(control.astype(np.float32).reshape(-1, 3).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f", "in_position")])
    buf = _captured(ctx, 6 * len(control) * (level + 1) ** 2, 6)
    fbo = ctx.simple_framebuffer((8, 8))
    fbo.use()
    ctx.patch_vertices = 16
    vao.render(__import__("moderngl").PATCHES)
    return _read(buf, 6)


@pytest.mark.parametrize("level", [1, 5, 16])
def test_tessellation_shader_equals_cpu_on_random_patches(offscreen, level):
    rng = np.random.default_rng(level)
    control = rng.uniform(-2, 2, size=(6, 4, 4, 3))
    got = gpu_patch_points(offscreen.ctx, control, level)
    assert len(got) >= len(control) * (level + 1) ** 2  # every grid vertex evaluated at least once
    pid = got[:, 0].astype(int)
    want = np.stack([patch_point(control[p], u, v) for p, u, v in zip(pid, got[:, 1], got[:, 2])])
    assert np.abs(got[:, 3:] - want).max() < 1e-5
    # the domain was covered: all (u, v) of the regular grid appear
    grid = {(round(u * level), round(v * level)) for u, v in got[:, 1:3]}
    assert len(grid) == (level + 1) ** 2


def test_tessellation_shader_equals_cpu_on_the_teapot(offscreen):
    control = teapot_patches()
    got = gpu_patch_points(offscreen.ctx, control, 8)
    pid = got[:, 0].astype(int)
    assert set(pid) == set(range(32))
    want = np.stack([patch_point(control[p], u, v) for p, u, v in zip(pid, got[:, 1], got[:, 2])])
    assert np.abs(got[:, 3:] - want).max() < 1e-5


def gpu_curve_points(ctx, homogeneous: np.ndarray, samples: int) -> np.ndarray:
    """(samples, 4): t, x, y, z from the curve vertex shader."""
    import moderngl

    src = program_sources("curve.glsl", {"CAPTURE": 1}, ("vertex_shader", "fragment_shader"), version=430)
    src["fragment_shader"] = "#version 430 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
    prog = ctx.program(**src)
    block = np.zeros((CURVE_MAX_POINTS, 4), np.float32)
    block[: len(homogeneous)] = homogeneous
    ubo = ctx.buffer(block.tobytes())
    ubo.bind_to_uniform_block(0)
    prog["Control"].binding = 0
    prog["u_count"].value = len(homogeneous)
    prog["u_samples"].value = samples
    prog["u_view"].write(np.eye(4, dtype=np.float32).tobytes())
    prog["u_proj"].write(np.eye(4, dtype=np.float32).tobytes())
    buf = _captured(ctx, samples, 4)
    fbo = ctx.simple_framebuffer((8, 8))
    fbo.use()
    ctx.vertex_array(prog, []).render(moderngl.POINTS, vertices=samples)
    got = _read(buf, 4)
    return got[np.argsort(got[:, 0])]


@pytest.mark.parametrize("degree", [1, 2, 3, 5, 8, 12, 16, CURVE_MAX_POINTS - 1])
def test_curve_shader_equals_cpu(offscreen, degree):
    rng = np.random.default_rng(degree)
    points = rng.uniform(-1, 1, size=(degree + 1, 3))
    got = gpu_curve_points(offscreen.ctx, np.column_stack([points, np.ones(degree + 1)]), 97)
    assert len(got) == 97
    want = evaluate(points, got[:, 0].astype(np.float64))
    assert np.abs(got[:, 1:] - want).max() < 1e-5
    assert np.allclose(got[:, 0], np.linspace(0, 1, 97), atol=1e-6)


def test_rational_curve_shader_equals_cpu_and_draws_the_circle(offscreen):
    from geometry.bezier import semicircle, to_homogeneous

    points, weights = semicircle(1.0)
    h = to_homogeneous(np.column_stack([points, np.zeros(3)]), weights)
    got = gpu_curve_points(offscreen.ctx, h, 65)
    interior = got[1:-1]  # t in (0, 1): the point at infinity only enters as a direction
    want = rational_evaluate(np.column_stack([points, np.zeros(3)]), weights, interior[:, 0].astype(np.float64))
    assert np.abs(interior[:, 1:] - want).max() < 1e-5
    assert np.abs(np.linalg.norm(got[:, 1:3], axis=1) - 1.0).max() < 1e-5


def test_tessellated_triangle_count_is_what_the_stats_say(offscreen):
    """The GPU generates exactly the 2 L^2 triangles per patch the panel reports."""
    s = Settings.default("teapot").with_values("teapot", tess_level=7).with_values("render", width=64, height=64)
    mesh = offscreen.build(s)
    query = offscreen.ctx.query(primitives=True)
    target = offscreen.target((64, 64), 0)
    target.fbo.use()
    with query:
        offscreen.renderer.draw(mesh, s.display, s.camera, (0, 0, 64, 64))
    assert mesh.stats["tessellated triangles"] == 32 * 2 * 49
    assert query.primitives >= 32 * 2 * 49  # plus the background triangle
    assert query.primitives - 32 * 2 * 49 <= 1
    mesh.release()


def test_curve_scene_rejects_what_it_cannot_draw():
    scene = CurveScene()
    p = Settings.default("curve").params
    import dataclasses

    with pytest.raises(GeometryError, match="curve.points.*3k \\+ 1"):
        scene.build(dataclasses.replace(p, kind="piecewise"))  # 5 points
    with pytest.raises(GeometryError, match="curve.weights"):
        scene.build(dataclasses.replace(p, kind="rational", weights=(1.0, 2.0)))
    with pytest.raises(GeometryError, match="at most 32"):
        scene.build(dataclasses.replace(p, points=tuple((float(i), 0.0) for i in range(33))))


def test_dragging_a_piecewise_handle_keeps_the_joint_c1():
    import dataclasses

    from viewer.scenes.curve import PIECEWISE_POINTS

    p = dataclasses.replace(Settings.default("curve").params, kind="piecewise", points=PIECEWISE_POINTS, continuity="C1")
    moved = CurveScene.move_handle(p, 2, (0.3, 2.0))  # the handle before joint 1
    curve = PiecewiseCubic(np.array(moved.points), ("C1", "C1"))
    assert moved.points[2] == (0.3, 2.0)
    assert curve.joint_continuity(1, tol=1e-5) == "C1"
    assert moved.points != p.points
