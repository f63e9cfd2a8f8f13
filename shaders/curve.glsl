// A rational Bézier curve evaluated in the vertex shader from gl_VertexID: vertex k of the draw is
// the point at t = k / (samples - 1), by de Casteljau on homogeneous control points (w x, w y,
// w z, w), so weights, and w = 0 points at infinity, need no special case.
// Why gl_VertexID rather than an isolines tessellator: any sample count (tessellation levels stop
// at 64), no patch-size limit on the degree (patches hold at most 32 points), and one simple stage
// that the GPU-equals-CPU test can capture.
// MAX_POINTS is 32 (degree 31): Mesa's llvmpipe (22.3) miscompiles this loop over a local array of
// more than 32 vec4 (every sample comes out as the first control point).

#if defined VERTEX_SHADER

#define MAX_POINTS 32
layout(std140) uniform Control { vec4 points[MAX_POINTS]; };
uniform int u_count;    // control points: degree + 1
uniform int u_samples;  // >= 1; a single sample sits at t = 0
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_position;

#if defined CAPTURE
// Test-only: every evaluated point appended to a buffer, to compare with geometry/bezier.
layout(std430, binding = 0) buffer Captured { uint count; float data[]; };
#endif

void main() {
    float t = u_samples > 1 ? float(gl_VertexID) / float(u_samples - 1) : 0.0;
    vec4 b[MAX_POINTS];
    for (int i = 0; i < u_count; ++i) b[i] = points[i];
    for (int r = 1; r < u_count; ++r)
        for (int i = 0; i < u_count - r; ++i)
            b[i] = mix(b[i], b[i + 1], t);
    v_position = b[0].xyz / b[0].w;
#if defined CAPTURE
    uint k = atomicAdd(count, 1u);
    data[4u * k + 0u] = t;
    data[4u * k + 1u] = v_position.x;
    data[4u * k + 2u] = v_position.y;
    data[4u * k + 3u] = v_position.z;
#endif
    gl_Position = u_proj * u_view * vec4(v_position, 1.0);
}

#elif defined GEOMETRY_SHADER
#include "wide_lines.glsl"
#elif defined FRAGMENT_SHADER
#include "lines_fragment.glsl"
#endif
