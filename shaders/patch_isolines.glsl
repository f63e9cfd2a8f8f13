// Isoparametric lines of bicubic patches, tessellated on the GPU over the isolines domain:
// gl_TessCoord.y picks the line, x runs along it. u_lines lines per patch and direction; with
// u_swap the lines run along v (u constant) instead of along u.

#if defined VERTEX_SHADER
#include "patch_vertex.glsl"

#elif defined TESS_CONTROL_SHADER

layout(vertices = 16) out;
in Control { vec3 pos; } cin[];
out Control { vec3 pos; } cout[];
uniform float u_lines;
uniform float u_segments;

void main() {
    cout[gl_InvocationID].pos = cin[gl_InvocationID].pos;
    if (gl_InvocationID == 0) {
        gl_TessLevelOuter[0] = u_lines;
        gl_TessLevelOuter[1] = u_segments;
    }
}

#elif defined TESS_EVALUATION_SHADER

#include "bezier.glsl"
layout(isolines, equal_spacing) in;
in Control { vec3 pos; } cin[];
uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_lines;
uniform bool u_swap;
uniform float u_depth_bias;

void main() {
    // Lines come at y = k / n for k < n; stretch so the last one lies on the far edge.
    float along = gl_TessCoord.x;
    float across = u_lines > 1.0 ? gl_TessCoord.y * u_lines / (u_lines - 1.0) : 0.0;
    float u = u_swap ? across : along, v = u_swap ? along : across;
    vec4 bu = bernstein3(u), bv = bernstein3(v);
    vec3 s = vec3(0.0);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            s += bv[i] * bu[j] * cin[4 * i + j].pos;
    gl_Position = u_proj * u_view * vec4(s, 1.0);
    gl_Position.z -= u_depth_bias * gl_Position.w;
}

#elif defined GEOMETRY_SHADER
#include "wide_lines.glsl"
#elif defined FRAGMENT_SHADER
#include "lines_fragment.glsl"
#endif
