// Sphere tracing (Hart 1996) of an implicit surface f(p) = 0 given as a signed distance: a
// full-screen triangle, and per pixel a ray from the eye marched by steps of f(p) (never past
// the surface, since |f| is at most the distance to it) inside the scene's box. The function
// `sdf` is appended to this fragment stage by viewer/renderer.py, generated from the same CSG
// tree as the numpy evaluator (viewer/implicit_glsl.py). Normals are the SDF's gradient by
// central differences; the hit writes its depth, so overlays and the background compose with it
// as with a mesh.

#if defined VERTEX_SHADER

#include "fullscreen.glsl"

out vec2 v_ndc;

void main() {
    v_ndc = fullscreen_corner();
    gl_Position = vec4(v_ndc, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

#include "lighting.glsl"

in vec2 v_ndc;
uniform mat4 u_view;
uniform mat4 u_proj;
uniform mat4 u_inv_view_proj;  // (proj · view)^-1: clip space back to the world
uniform vec3 u_box_lo;
uniform vec3 u_box_hi;
uniform vec3 u_color;
uniform int u_steps;
uniform float u_epsilon;  // a hit: f below this fraction of the box's diagonal
uniform float u_step;  // 1 for a distance; less where f is not one (an algebraic surface)
out vec4 frag_color;

float sdf(vec3 p);  // appended

vec3 world_at(float z) {
    vec4 p = u_inv_view_proj * vec4(v_ndc, z, 1.0);
    return p.xyz / p.w;
}

vec3 gradient(vec3 p, float h) {
    vec2 e = vec2(h, 0.0);
    return vec3(sdf(p + e.xyy) - sdf(p - e.xyy), sdf(p + e.yxy) - sdf(p - e.yxy), sdf(p + e.yyx) - sdf(p - e.yyx));
}

void main() {
    vec3 origin = world_at(-1.0);
    vec3 dir = normalize(world_at(1.0) - origin);
    // the ray's part inside the box (slab test): marching starts at the box, not at the eye
    vec3 inv = 1.0 / dir;
    vec3 t_a = (u_box_lo - origin) * inv, t_b = (u_box_hi - origin) * inv;
    vec3 t_min = min(t_a, t_b), t_max = max(t_a, t_b);
    float t0 = max(max(max(t_min.x, t_min.y), t_min.z), 0.0);
    float t1 = min(min(t_max.x, t_max.y), t_max.z);
    if (t0 > t1) discard;
    float t = t0;
    float scale = length(u_box_hi - u_box_lo);
    bool hit = false;
    float h = 1e-3 * scale;
    for (int i = 0; i < u_steps; ++i) {
        vec3 q = origin + t * dir;
        float d = sdf(q);
        if (u_step < 1.0) {
            // not a distance (an algebraic surface): f / |grad f| estimates it to first order
            d /= max(length(gradient(q, h)) / (2.0 * h), 1e-6);
        }
        if (abs(d) < u_epsilon * scale) { hit = true; break; }
        t += max(d, 0.0) * u_step + (d < 0.0 ? u_epsilon * scale : 0.0);
        if (t > t1) break;
    }
    if (!hit) discard;
    vec3 p = origin + t * dir;
    vec3 n = normalize(gradient(p, h));
    vec3 nv = mat3(u_view) * n;  // the view matrix is rigid
    if (nv.z < 0.0) nv = -nv;  // seen from inside a thin part: light the side facing us
    frag_color = vec4(to_display(shade(nv, to_linear(u_color))), 1.0);
    vec4 clip = u_proj * u_view * vec4(p, 1.0);
    gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);
}

#endif
