// Normal vectors as short lines: at each corner (vertex normals) or at each triangle's
// centroid (facet normals), drawn over the same index ranges as the surface.

#if defined VERTEX_SHADER

in vec3 in_position;
in vec3 in_normal;
out Vertex { vec3 pos; vec3 normal; } vout;

void main() {
    vout.pos = in_position;
    vout.normal = in_normal;
}

#elif defined GEOMETRY_SHADER

layout(triangles) in;
layout(line_strip, max_vertices = 6) out;
in Vertex { vec3 pos; vec3 normal; } vin[];
uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_length;
uniform bool u_flat;

void segment(vec3 p, vec3 n) {
    gl_Position = u_proj * u_view * vec4(p, 1.0);
    EmitVertex();
    gl_Position = u_proj * u_view * vec4(p + u_length * n, 1.0);
    EmitVertex();
    EndPrimitive();
}

void main() {
    if (u_flat) {
        // GL hands strip triangles to this stage with their winding restored, so this is outward.
        vec3 c = cross(vin[1].pos - vin[0].pos, vin[2].pos - vin[0].pos);
        if (dot(c, c) > 0.0) segment((vin[0].pos + vin[1].pos + vin[2].pos) / 3.0, normalize(c));
    } else {
        for (int i = 0; i < 3; ++i) segment(vin[i].pos, normalize(vin[i].normal));
    }
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_line_color;
out vec4 frag_color;

void main() {
    frag_color = vec4(u_line_color, 1.0);
}

#endif
