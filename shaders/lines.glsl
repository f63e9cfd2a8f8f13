// Overlay polylines and points given by the CPU (control polygons, nets, constructions, hulls).

#if defined VERTEX_SHADER

in vec3 in_position;
uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_depth_bias;  // pulls overlays slightly towards the eye so they win over surfaces

void main() {
    gl_Position = u_proj * u_view * vec4(in_position, 1.0);
    gl_Position.z -= u_depth_bias * gl_Position.w;
}

#elif defined GEOMETRY_SHADER
#include "wide_lines.glsl"
#elif defined FRAGMENT_SHADER
#include "lines_fragment.glsl"
#endif
