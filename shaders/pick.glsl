// The pick pass: which drawn triangle covers each pixel, and the surface point there. Drawn with
// the same matrices as the picture, into an integer attachment (the triangle's number in drawing
// order + 1; 0 is nothing) and a float one (the point in model space). gl_PrimitiveID counts the
// triangles of one draw call, strips and fans included, so each call adds its first number.

#if defined VERTEX_SHADER

in vec3 in_position;
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_position;
#ifdef INSTANCED
// per instance: the node's world matrix and the number of its first face in the world mesh
in mat4 in_model;
in int in_first_face;
flat out int v_first_face;
#endif

void main() {
#ifdef INSTANCED
    v_position = (in_model * vec4(in_position, 1.0)).xyz;  // world space: the world mesh's
    v_first_face = in_first_face;
#else
    v_position = in_position;
#endif
    gl_Position = u_proj * u_view * vec4(v_position, 1.0);
}

#elif defined FRAGMENT_SHADER

#include "pick_output.glsl"
in vec3 v_position;

void main() {
    write_pick(vec4(v_position, 1.0));  // the surface point, model space
}

#endif
