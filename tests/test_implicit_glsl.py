"""The GLSL compiled from an SDF tree (viewer/implicit_glsl.py) equals the numpy evaluator
(geometry/implicit/sdf.py) at random points: shaders/sdf_capture.glsl writes sdf(p) of every
vertex into a storage buffer, read back and compared, as the Bézier capture tests do."""

from __future__ import annotations

import re

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.implicit import (EXAMPLES, Box, Capsule, Cylinder, Difference, Intersection, Plane, Rotate, RoundBox,
                               Scale, SmoothDifference, SmoothIntersection, SmoothUnion, Sphere, Tanglecube, Torus,
                               Translate, Union, evaluate, example, gradient, lipschitz)
from geometry.implicit import kernels as sdf_module
from viewer.implicit_glsl import GLSL_FUNCTION, MARKER, SDF_PRELUDE, glsl_sdf, with_sdf
from viewer.resources import program_sources

PRIMITIVES = {
    "sphere": Sphere(0.7),
    "box": Box((0.5, 0.8, 0.3)),
    "round_box": RoundBox((0.6, 0.5, 0.7), 0.2),
    "torus": Torus(0.8, 0.25),
    "torus-x": Torus(0.7, 0.2, "x"),
    "cylinder": Cylinder(0.4, 0.9),
    "cylinder-z": Cylinder(0.3, 0.6, "z"),
    "capsule": Capsule((-0.4, 0.1, 0.2), (0.5, -0.3, 0.1), 0.25),
    "plane": Plane((1.0, 2.0, -0.5), 0.3),
    "tanglecube": Tanglecube(0.5),
}
A, B = Translate(Sphere(0.6), (0.3, 0.0, 0.0)), Rotate(Box((0.4, 0.5, 0.6)), (1.0, 1.0, 0.0), 30.0)
OPERATORS = {
    "union": Union((A, B, Cylinder(0.2, 1.0, "x"))),
    "intersection": Intersection((A, B)),
    "difference": Difference(A, B),
    "smooth_union": SmoothUnion((A, B), 0.3),
    "smooth_intersection": SmoothIntersection((A, B), 0.25),
    "smooth_difference": SmoothDifference(A, B, 0.2),
    "translate": Translate(Torus(0.5, 0.2, "z"), (0.1, -0.2, 0.3)),
    "rotate": Rotate(Cylinder(0.3, 0.7), (0.2, -1.0, 0.4), 73.0),
    "scale": Scale(RoundBox((0.5, 0.4, 0.3), 0.1), 1.7),
    "nested": Scale(Rotate(Translate(SmoothUnion((A, B), 0.4), (0.1, 0.2, 0.3)), (0, 0, 1), 45.0), 0.8),
}


def _capture(ctx, node, points: np.ndarray, defines=None) -> np.ndarray:
    """The (N, 4) floats the capture shader writes for each of `points` (N, 3)."""
    import moderngl

    src = program_sources("sdf_capture.glsl", defines, ("vertex_shader", "fragment_shader"), version=430)
    src["vertex_shader"] = with_sdf(src["vertex_shader"], node)
    prog = ctx.program(**src)
    vbo = ctx.buffer(points.astype(np.float32).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f", "in_position")])
    out = ctx.buffer(reserve=16 * len(points))
    out.bind_to_storage_buffer(0)
    fbo = ctx.simple_framebuffer((8, 8))
    fbo.use()
    vao.render(moderngl.POINTS, vertices=len(points))
    got = np.frombuffer(out.read(), np.float32).reshape(-1, 4)
    for obj in (vao, vbo, out, fbo, prog):
        obj.release()
    return got


def gpu_sdf(ctx, node, points: np.ndarray) -> np.ndarray:
    """sdf(p) from the compiled GLSL at each of `points` (N, 3), float32 in, float32 out."""
    got = _capture(ctx, node, points)
    # the shader saw these points: compare the numpy value at the float32 point it read
    assert np.array_equal(got[:, :3], points.astype(np.float32))
    return got[:, 3].astype(np.float64)


def _check(ctx, node, seed: int, box: float = 1.5):
    pts = np.random.default_rng(seed).uniform(-box, box, size=(4096, 3))
    want = evaluate(node, pts.astype(np.float32).astype(np.float64))
    got = gpu_sdf(ctx, node, pts)
    # 1e-5 absolute for distances (|f| ~ 1); an algebraic node reaches |f| ~ 50 here, where float32's
    # 24 bits alone are 3e-6: 1e-5 relative to max(1, |f|) for those
    tol = 1e-5 if lipschitz(node) is not None else 1e-5 * np.maximum(1.0, np.abs(want))
    assert (np.abs(got - want) < tol).all()


@pytest.mark.parametrize("name", sorted(PRIMITIVES))
def test_each_primitive_in_glsl_equals_numpy(offscreen, name):
    _check(offscreen.ctx, PRIMITIVES[name], 1)


@pytest.mark.parametrize("name", sorted(OPERATORS))
def test_each_operator_and_transform_in_glsl_equals_numpy(offscreen, name):
    _check(offscreen.ctx, OPERATORS[name], 2)


@pytest.mark.parametrize("name", EXAMPLES)
def test_each_example_in_glsl_equals_numpy(offscreen, name):
    _check(offscreen.ctx, example(name), 3, box=2.0 if name != "quartic" else 1.5)


def test_a_wrong_glsl_formula_is_caught(offscreen):
    """The capture can fail: a prelude with one formula changed disagrees with numpy."""
    import viewer.implicit_glsl as g

    broken = g.SDF_PRELUDE.replace("return length(p) - r;", "return length(p) - 1.001 * r;")
    assert broken != g.SDF_PRELUDE
    original = g.SDF_PRELUDE
    g.SDF_PRELUDE = broken
    try:
        pts = np.random.default_rng(4).uniform(-1, 1, size=(256, 3))
        got = gpu_sdf(offscreen.ctx, Sphere(0.7), pts)
    finally:
        g.SDF_PRELUDE = original
    assert np.abs(got - evaluate(Sphere(0.7), pts.astype(np.float32).astype(np.float64))).max() > 1e-4


def test_every_node_kind_has_its_glsl_twin_named_in_the_numpy_docstring():
    defined = set(re.findall(r"^float (\w+)\(", SDF_PRELUDE, re.MULTILINE))
    assert set(GLSL_FUNCTION.values()) <= defined
    for fn in defined:  # the numpy kernel of the same name exists and names it as its twin
        kernel = getattr(sdf_module, fn)
        assert f"GLSL twin: {fn}" in kernel.__doc__


def test_glsl_sdf_defines_sdf_and_flags_non_distances():
    text = glsl_sdf(example("csg-classic"))
    assert "float sdf(vec3 p)" in text and "SDF_IS_DISTANCE = true" in text
    assert "SDF_IS_DISTANCE = false" in glsl_sdf(example("quartic"))
    assert "float scene(vec3 p)" in glsl_sdf(Sphere(1.0), name="scene")
    with pytest.raises(GeometryError, match="exactly one line"):
        with_sdf("void main() {}", Sphere(1.0))
    assert MARKER not in with_sdf(f"#version 430\n{MARKER}\nvoid main() {{}}\n", Sphere(1.0))


@pytest.mark.parametrize("name", ["csg-classic", "blend", "torus"])
def test_the_glsl_gradient_equals_numpy_central_differences(offscreen, name):
    """sdf_gradient(p, h), the raymarcher's normal, is geometry.implicit.gradient at the same step
    (float32 differences of step 1e-3 carry ~1e-4 of rounding, hence the tolerance)."""
    node = example(name)
    pts = np.random.default_rng(5).uniform(-1.5, 1.5, size=(2048, 3))
    got = _capture(offscreen.ctx, node, pts, {"GRADIENT": "1e-3"})[:, :3].astype(np.float64)
    want = gradient(node, pts.astype(np.float32).astype(np.float64), h=1e-3)
    assert np.abs(got - want).max() < 2e-3
    if name == "torus":  # an exact distance: unit normals off its medial axis (the y axis, the core circle)
        far = (np.hypot(pts[:, 0], pts[:, 2]) > 0.05) & (np.abs(evaluate(node, pts) + 0.35) > 0.05)
        assert np.abs(np.linalg.norm(got[far], axis=1) - 1).max() < 2e-3


def test_appending_after_a_prototype_compiles(offscreen):
    """The raymarcher's way: its fragment stage declares `float sdf(vec3 p);` and the prelude and
    glsl_sdf are appended at the end (no #pragma needed)."""
    vs = "#version 430 core\nvoid main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }\n"
    fs = ("#version 430 core\nout vec4 c;\nfloat sdf(vec3 p);\n"
          "void main() { c = vec4(sdf(vec3(gl_FragCoord.xy, 0.0))); }\n")
    prog = offscreen.ctx.program(vertex_shader=vs, fragment_shader=fs + SDF_PRELUDE + glsl_sdf(example("blend")))
    prog.release()
