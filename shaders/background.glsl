// A full-screen triangle at the far plane with a vertical gradient, drawn after the scene with
// depth test <=, so it only fills the pixels the scene left empty.

#if defined VERTEX_SHADER

#include "fullscreen.glsl"

out float v_height;

void main() {
    vec2 p = fullscreen_corner();
    v_height = p.y * 0.5 + 0.5;
    gl_Position = vec4(p, 1.0, 1.0);  // depth 1.0: the cleared value
}

#elif defined FRAGMENT_SHADER

in float v_height;
uniform vec3 u_top;
uniform vec3 u_bottom;
out vec4 frag_color;

void main() {
    frag_color = vec4(mix(u_bottom, u_top, v_height), 1.0);
}

#endif
