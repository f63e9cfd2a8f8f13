// Geometry stage for overlays: core-profile GL has no wide lines, so each line segment becomes a
// screen-space quad u_width pixels wide (with POINTS defined: each point a u_width square that the
// fragment stage rounds). Output `corner` in [-1, 1] across the quad.

uniform vec2 u_viewport;  // pixels
uniform float u_width;    // pixels

#if defined POINTS
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
out vec2 corner;

void main() {
    vec4 p = gl_in[0].gl_Position;
    vec2 half_size = vec2(u_width) / u_viewport * p.w;  // u_width / 2 pixels in clip units is this
    for (int i = 0; i < 4; ++i) {
        corner = vec2(i & 1, i >> 1) * 2.0 - 1.0;
        gl_Position = p + vec4(corner * half_size, 0.0, 0.0);
        EmitVertex();
    }
    EndPrimitive();
}

#else
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
out vec2 corner;

void main() {
    vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
    vec2 sa = a.xy / a.w * u_viewport, sb = b.xy / b.w * u_viewport;  // twice the pixel coordinates
    vec2 d = sb - sa;
    d = dot(d, d) > 1e-12 ? normalize(d) : vec2(1.0, 0.0);
    vec2 offset = vec2(-d.y, d.x) * u_width / u_viewport;  // half the width, in NDC
    for (int i = 0; i < 4; ++i) {
        vec4 p = (i < 2) ? a : b;
        corner = vec2(float(i >> 1), (i & 1) == 0 ? -1.0 : 1.0);
        gl_Position = p + vec4(offset * corner.y * p.w, 0.0, 0.0);
        EmitVertex();
    }
    EndPrimitive();
}
#endif
