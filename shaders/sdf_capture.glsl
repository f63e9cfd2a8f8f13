// Test-only: sdf(p) of a tree compiled by viewer/implicit_glsl.py at each vertex's point, written to
// a storage buffer (x, y, z, f per point, in vertex order) to compare with the numpy evaluator.
// With GRADIENT defined, the 4 floats are instead sdf_gradient(p, GRADIENT) and f.
#if defined VERTEX_SHADER
#pragma tessera_sdf
in vec3 in_position;
layout(std430, binding = 0) buffer Captured { float data[]; };

void main() {
    uint k = uint(gl_VertexID);
#if defined GRADIENT
    vec3 written = sdf_gradient(in_position, GRADIENT);
#else
    vec3 written = in_position;
#endif
    data[4u * k + 0u] = written.x;
    data[4u * k + 1u] = written.y;
    data[4u * k + 2u] = written.z;
    data[4u * k + 3u] = sdf(in_position);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER
out vec4 f_color;
void main() { f_color = vec4(1.0); }
#endif
