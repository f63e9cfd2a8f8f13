// Indexed meshes drawn as triangle lists, strips or fans. With WIREFRAME defined, a geometry
// shader adds barycentric coordinates per triangle, so the overlay works on every primitive mode.

#if defined VERTEX_SHADER

in vec3 in_position;
in vec3 in_normal;
#ifdef INSTANCED
in mat4 in_model;  // per instance: the node's world matrix (viewer/scenes/scenegraph.py)
in mat3 in_normal_matrix;  // per instance: its inverse transpose, made once on the CPU, not per vertex
#endif
#if COLOR_MODE == 3
in vec3 in_color;  // per vertex, or per instance when INSTANCED
#elif COLOR_MODE == 4
uniform sampler2D u_colors;  // a quantity's colour per drawn vertex, QUANTITY_ROW to a row
#endif
uniform mat4 u_view;
uniform mat4 u_proj;
out Vertex {
    vec3 pos;
    vec3 normal;
#if COLOR_MODE == 3 || COLOR_MODE == 4
    vec3 color;
#endif
} vout;

void main() {
#ifdef INSTANCED
    vec4 p = u_view * (in_model * vec4(in_position, 1.0));
    // normals by the inverse transpose: a scaled node's normals stay normal to its surface
    vec3 normal = in_normal_matrix * in_normal;
#else
    vec4 p = u_view * vec4(in_position, 1.0);
    vec3 normal = in_normal;
#endif
    vout.pos = p.xyz;
#if COLOR_MODE == 3
    vout.color = in_color;
#elif COLOR_MODE == 4
    vout.color = texelFetch(u_colors, ivec2(gl_VertexID % QUANTITY_ROW, gl_VertexID / QUANTITY_ROW), 0).rgb;
#endif
    vout.normal = mat3(u_view) * normal;  // the view matrix is rigid: no inverse transpose needed
    gl_Position = u_proj * p;
}

#elif defined GEOMETRY_SHADER
#include "surface_wire.glsl"
#elif defined FRAGMENT_SHADER
#include "surface_fragment.glsl"
#endif
