// Geometry stage shared by every lit surface (meshes, tessellated patches) when WIREFRAME is
// defined: passes each triangle through and adds barycentric coordinates for the overlay.
// Input: the `Vertex` block (view-space pos, normal, and color with COLOR_MODE 3); output:
// `WireVertex`.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in Vertex {
    vec3 pos;
    vec3 normal;
#if COLOR_MODE == 3
    vec3 color;
#endif
} vin[];
out WireVertex {
    vec3 pos;
    vec3 normal;
#if COLOR_MODE == 3
    vec3 color;
#endif
    vec3 bary;
} vout;

void main() {
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        vout.pos = vin[i].pos;
        vout.normal = vin[i].normal;
#if COLOR_MODE == 3
        vout.color = vin[i].color;
#endif
        vout.bary = vec3(i == 0, i == 1, i == 2);
        EmitVertex();
    }
    EndPrimitive();
}
