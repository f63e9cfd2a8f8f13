// One color over the whole viewport: a full-viewport triangle, no blending. Fills the panel's
// column (cheaper on a software rasterizer than a scissored clear or imgui's blended window quad).

#if defined VERTEX_SHADER

#include "fullscreen.glsl"

void main() {
    vec2 p = fullscreen_corner();
    gl_Position = vec4(p, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_color;
out vec4 frag_color;

void main() {
    frag_color = vec4(u_color, 1.0);
}

#endif
