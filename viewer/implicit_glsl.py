"""GLSL from an SDF tree (geometry/implicit/sdf.py): a fixed prelude of one function per primitive
and operator, and `float sdf(vec3 p)` compiled from the tree with its constants inlined.

Pure string generation (no GL import). Each GLSL function below is the twin of the numpy kernel
of the same name in geometry/implicit/sdf.py: the same formula (Quilez's distance functions; the
polynomial smooth minimum), kept side by side so one definition serves both evaluators.

Use in a fragment shader: put the line `#pragma tessera_sdf` where the definitions belong (after
#version, before the code that calls sdf) and pass the stage's source through `with_sdf(source,
node)`; the line is replaced by SDF_PRELUDE and `float sdf(vec3 p)`. A tree edit changes the
inlined constants, so it is a recompile of the program.
"""

from __future__ import annotations

import re

from geometry.errors import GeometryError
from geometry.implicit.sdf import (AXIS_SWIZZLE, Box, Capsule, Cylinder, Difference, Intersection, Node, Plane,
                                   Rotate, RoundBox, Scale, SmoothDifference, SmoothIntersection, SmoothUnion,
                                   Sphere, Tanglecube, Torus, Translate, Union)
from geometry.implicit.evaluate import lipschitz

MARKER = "#pragma tessera_sdf"

SDF_PRELUDE = """\
// SDF primitives and operators: twins of the numpy kernels in geometry/implicit/sdf.py.
float sd_sphere(vec3 p, float r) { return length(p) - r; }
float sd_box(vec3 p, vec3 b) {
    vec3 q = abs(p) - b;
    return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
}
float sd_round_box(vec3 p, vec3 b, float r) { return sd_box(p, b - r) - r; }
float sd_torus(vec3 p, float major, float minor) {
    vec2 q = vec2(length(p.xz) - major, p.y);
    return length(q) - minor;
}
float sd_cylinder(vec3 p, float r, float h) {
    vec2 d = vec2(length(p.xz) - r, abs(p.y) - h);
    return min(max(d.x, d.y), 0.0) + length(max(d, 0.0));
}
float sd_capsule(vec3 p, vec3 a, vec3 b, float r) {
    vec3 pa = p - a, ba = b - a;
    float h = clamp(dot(pa, ba) / dot(ba, ba), 0.0, 1.0);
    return length(pa - ba * h) - r;
}
float sd_plane(vec3 p, vec3 n, float h) { return dot(p, n) - h; }
float sd_tanglecube(vec3 p, float s, float c) {  // algebraic, not a distance
    vec3 q = p / s;
    vec3 q2 = q * q;
    vec3 t = q2 * q2 - 5.0 * q2;
    return t.x + t.y + t.z + c;
}
float op_union(float a, float b) { return min(a, b); }
float op_intersection(float a, float b) { return max(a, b); }
float op_difference(float a, float b) { return max(a, -b); }
float op_smooth_union(float a, float b, float k) {
    if (k <= 0.0) return min(a, b);
    float h = max(k - abs(a - b), 0.0) / k;
    return min(a, b) - h * h * k * 0.25;
}
float op_smooth_intersection(float a, float b, float k) { return -op_smooth_union(-a, -b, k); }
float op_smooth_difference(float a, float b, float k) { return op_smooth_intersection(a, -b, k); }
"""

# the GLSL function each node kind calls (tests check each one is defined in the prelude)
GLSL_FUNCTION = {Sphere: "sd_sphere", Box: "sd_box", RoundBox: "sd_round_box", Torus: "sd_torus",
                 Cylinder: "sd_cylinder", Capsule: "sd_capsule", Plane: "sd_plane", Tanglecube: "sd_tanglecube",
                 Union: "op_union", Intersection: "op_intersection", Difference: "op_difference",
                 SmoothUnion: "op_smooth_union", SmoothIntersection: "op_smooth_intersection",
                 SmoothDifference: "op_smooth_difference"}


def _f(x: float) -> str:
    s = repr(float(x))  # shortest round trip; '1e-05' and '2.0' are both GLSL float literals
    return s if ("." in s or "e" in s) else s + ".0"


def _v(v) -> str:
    return f"vec3({', '.join(_f(c) for c in v)})"


class _Compiler:
    def __init__(self):
        self.lines: list[str] = []
        self.count = 0

    def fresh(self, prefix: str) -> str:
        self.count += 1
        return f"{prefix}{self.count}"

    def emit(self, node: Node, p: str) -> str:
        """Statements computing `node` at the vec3 expression `p`; returns the float variable."""
        call = self._primitive(node, p)
        d = self.fresh("d")
        if call is not None:
            self.lines.append(f"float {d} = {call};")
            return d
        if isinstance(node, (Union, Intersection, SmoothUnion, SmoothIntersection)):
            fn = GLSL_FUNCTION[type(node)]
            k = f", {_f(node.k)}" if isinstance(node, (SmoothUnion, SmoothIntersection)) else ""
            acc = self.emit(node.children[0], p)
            for c in node.children[1:]:
                acc = f"{fn}({acc}, {self.emit(c, p)}{k})"
            self.lines.append(f"float {d} = {acc};")
        elif isinstance(node, (Difference, SmoothDifference)):
            a, b = self.emit(node.a, p), self.emit(node.b, p)
            k = f", {_f(node.k)}" if isinstance(node, SmoothDifference) else ""
            self.lines.append(f"float {d} = {GLSL_FUNCTION[type(node)]}({a}, {b}{k});")
        elif isinstance(node, (Translate, Rotate, Scale)):
            q = self.fresh("p")
            if isinstance(node, Translate):
                self.lines.append(f"vec3 {q} = {p} - {_v(node.offset)};")
                self.lines.append(f"float {d} = {self.emit(node.child, q)};")
            elif isinstance(node, Rotate):
                m = node.matrix  # R^T p; GLSL's mat3 takes columns, and R^T's columns are R's rows
                cols = ", ".join(_v(m[i]) for i in range(3))
                self.lines.append(f"vec3 {q} = mat3({cols}) * {p};")
                self.lines.append(f"float {d} = {self.emit(node.child, q)};")
            else:
                s = _f(node.factor)
                self.lines.append(f"vec3 {q} = {p} / {s};")
                self.lines.append(f"float {d} = {s} * {self.emit(node.child, q)};")
        else:
            raise GeometryError(f"no GLSL for {type(node).__name__}")
        return d

    @staticmethod
    def _primitive(node: Node, p: str) -> str | None:
        if isinstance(node, Sphere):
            return f"sd_sphere({p}, {_f(node.radius)})"
        if isinstance(node, Box):
            return f"sd_box({p}, {_v(node.half)})"
        if isinstance(node, RoundBox):
            return f"sd_round_box({p}, {_v(node.half)}, {_f(node.radius)})"
        if isinstance(node, Torus):
            return f"sd_torus(({p}).{AXIS_SWIZZLE[node.axis]}, {_f(node.major)}, {_f(node.minor)})"
        if isinstance(node, Cylinder):
            return f"sd_cylinder(({p}).{AXIS_SWIZZLE[node.axis]}, {_f(node.radius)}, {_f(node.half_height)})"
        if isinstance(node, Capsule):
            return f"sd_capsule({p}, {_v(node.a)}, {_v(node.b)}, {_f(node.radius)})"
        if isinstance(node, Plane):
            return f"sd_plane({p}, {_v(node.unit_normal)}, {_f(node.offset)})"
        if isinstance(node, Tanglecube):
            return f"sd_tanglecube({p}, {_f(node.scale)}, {_f(node.c)})"
        return None


def glsl_sdf(node: Node, name: str = "sdf") -> str:
    """`float <name>(vec3 p)` evaluating the tree, `vec3 <name>_gradient(vec3 p, float h)` (central
    differences of step h) and `const bool <NAME>_IS_DISTANCE` (false where a step of |f| may
    cross the surface, e.g. an algebraic node: step f / |∇f| there). Needs SDF_PRELUDE before it."""
    if not isinstance(node, Node):
        raise GeometryError(f"glsl_sdf needs an SDF node, got {type(node).__name__}")
    c = _Compiler()
    result = c.emit(node, "p")
    body = "".join(f"    {line}\n" for line in c.lines)
    flag = "true" if lipschitz(node) is not None else "false"
    # ∇f by central differences, as geometry.implicit.gradient takes it: the shading normal is
    # normalize(<name>_gradient(p, h)), h about a pixel's footprint (1e-3 at unit scale)
    gradient = (f"vec3 {name}_gradient(vec3 p, float h) {{\n"
                f"    vec2 e = vec2(h, 0.0);\n"
                f"    return vec3({name}(p + e.xyy) - {name}(p - e.xyy), {name}(p + e.yxy) - {name}(p - e.yxy),\n"
                f"                {name}(p + e.yyx) - {name}(p - e.yyx)) / (2.0 * h);\n}}\n")
    return (f"const bool {name.upper()}_IS_DISTANCE = {flag};\n"
            f"float {name}(vec3 p) {{\n{body}    return {result};\n}}\n" + gradient)


def with_sdf(source: str, node: Node, name: str = "sdf") -> str:
    """`source` with its `#pragma tessera_sdf` line replaced by SDF_PRELUDE and glsl_sdf(node)."""
    lines = source.split("\n")
    hits = [i for i, line in enumerate(lines) if line.strip() == MARKER]
    if len(hits) != 1:
        raise GeometryError(f"the shader must have exactly one line {MARKER!r}, found {len(hits)}")
    i = hits[0]
    # keep compiler messages pointing at the file's lines: number what follows as it was numbered
    number = i + 2  # 1-based, of the line after the marker
    for j in range(i - 1, -1, -1):
        m = re.match(r"\s*#line\s+(\d+)", lines[j])
        if m:
            number = int(m.group(1)) + (i - j)
            break
    return "\n".join(lines[:i] + [SDF_PRELUDE + glsl_sdf(node, name) + f"#line {number}"] + lines[i + 1:])
