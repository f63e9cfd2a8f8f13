// Fragment stage for overlays drawn by wide_lines.glsl: a flat color; points are made round.

in vec2 corner;
uniform vec3 u_color;
out vec4 frag_color;

void main() {
#if defined POINTS
    if (dot(corner, corner) > 1.0) discard;
#endif
    frag_color = vec4(u_color, 1.0);
}
