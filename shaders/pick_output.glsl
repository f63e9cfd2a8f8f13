// The pick pass's two attachments (viewer/picking.py), shared by meshes (pick.glsl) and GPU
// patches (patch.glsl with PICK): the number of what covers the pixel + 1 (0 is nothing;
// gl_PrimitiveID counts the triangles or patches of one draw call, so each call adds its first)
// and four floats about the point there.

uniform int u_first_triangle;
layout(location = 0) out ivec4 out_id;
layout(location = 1) out vec4 out_position;
#ifdef INSTANCED
flat in int v_first_face;  // an instance's faces are numbered from its own first (pick.glsl)
#endif

void write_pick(vec4 value) {
#ifdef INSTANCED
    out_id = ivec4(gl_PrimitiveID + v_first_face + 1, 0, 0, 1);
#else
    out_id = ivec4(gl_PrimitiveID + u_first_triangle + 1, 0, 0, 1);
#endif
    out_position = value;
}
