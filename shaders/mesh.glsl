// Indexed meshes drawn as triangle lists, strips or fans. With WIREFRAME defined, a geometry
// shader adds barycentric coordinates per triangle, so the overlay works on every primitive mode.
#include "lighting.glsl"

#if defined WIREFRAME
#define FRAG_BLOCK WireVertex
#else
#define FRAG_BLOCK Vertex
#endif

#if defined VERTEX_SHADER

in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_view;
uniform mat4 u_proj;
out Vertex { vec3 pos; vec3 normal; } vout;

void main() {
    vec4 p = u_view * vec4(in_position, 1.0);
    vout.pos = p.xyz;
    vout.normal = mat3(u_view) * in_normal;  // the view matrix is rigid: no inverse transpose needed
    gl_Position = u_proj * p;
}

#elif defined GEOMETRY_SHADER

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in Vertex { vec3 pos; vec3 normal; } vin[];
out WireVertex { vec3 pos; vec3 normal; vec3 bary; } vout;

void main() {
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        vout.pos = vin[i].pos;
        vout.normal = vin[i].normal;
        vout.bary = vec3(i == 0, i == 1, i == 2);
        EmitVertex();
    }
    EndPrimitive();
}

#elif defined FRAGMENT_SHADER

in FRAG_BLOCK {
    vec3 pos;
    vec3 normal;
#if defined WIREFRAME
    vec3 bary;
#endif
} fin;

uniform bool u_flat;        // facet normal from screen-space derivatives of the position
uniform int u_color_mode;   // 0: base color, 1: per draw call (u_draw_id), 2: per triangle
uniform int u_draw_id;
uniform vec3 u_color;       // sRGB
uniform vec3 u_wire_color;  // sRGB
uniform float u_wire_width; // pixels
out vec4 frag_color;

void main() {
    vec3 n;
    if (u_flat) {
        // The derivative cross product always faces the viewer, front or back face alike.
        n = normalize(cross(dFdx(fin.pos), dFdy(fin.pos)));
    } else {
        n = normalize(fin.normal);
        if (!gl_FrontFacing) n = -n;  // two-sided lighting for open meshes
    }
    vec3 albedo = u_color;
    if (u_color_mode == 1) albedo = id_color(u_draw_id);
    else if (u_color_mode == 2) albedo = id_color(gl_PrimitiveID);
    vec3 color = to_srgb(shade(n, fin.pos, to_linear(albedo)));
#if defined WIREFRAME
    vec3 d = fwidth(fin.bary);
    vec3 a = smoothstep(d * (u_wire_width - 0.5), d * (u_wire_width + 0.5), fin.bary);
    color = mix(u_wire_color, color, min(min(a.x, a.y), a.z));
#endif
    frag_color = vec4(color, 1.0);
}

#endif
