// Sphere tracing (Hart 1996) of an implicit surface f(p) = 0 given as a signed distance: a
// full-screen triangle, and per pixel a ray from the eye marched by steps of f(p) (never past
// the surface, since |f| is at most the distance to it) inside the scene's box. The function
// `sdf` is appended to this fragment stage by viewer/renderer.py, generated from the same CSG
// tree as the numpy evaluator (viewer/implicit_glsl.py). Normals are the SDF's gradient by
// central differences; the hit writes its depth, so overlays and the background compose with it
// as with a mesh.
//
// Optional lighting terms, both marching the same f: soft shadows of the key light (Quilez 2010,
// "penumbra shadows", with his 2018 refinement of the estimate from consecutive steps) and
// ambient occlusion from a few samples along the normal (Quilez; Evans 2006, "Fast approximations
// for global illumination on dynamic scenes"). Silhouettes are antialiased where the target is
// multisampled: MSAA alone does not help, as one fragment decides every sample of its pixel. A
// ray that misses closely covers the share of the pixel's samples (gl_SampleMask) that its
// distance to the surface against the pixel's footprint gives (cone tracing's coverage:
// Amanatides 1984), and a hit where the surface turns away sends a second ray half a pixel
// toward the silhouette to find its own share; the resolve blends them with what is behind.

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
uniform float u_shadow_k;  // soft shadows' sharpness (Quilez's k: a light about 1/k radians wide), with SHADOWS
uniform int u_ao_steps;  // ambient occlusion samples along the normal, with AMBIENT_OCCLUSION
out vec4 frag_color;

const int SHADOW_STEPS = 64;
// a hit whose normal faces the viewer less than this (the cosine) may lie on a silhouette: about
// half a pixel from it on a curve of radius 16 pixels or more
const float SILHOUETTE_FACING = 0.25;
// shade()'s weight of the key light in lighting.glsl: the shadow dims that term only
// (tests/test_implicit_lighting.py checks lighting.glsl still says so)
const float KEY_WEIGHT = 0.75;

float sdf(vec3 p);  // appended

vec3 world_at(vec2 ndc, float z) {
    vec4 p = u_inv_view_proj * vec4(ndc, z, 1.0);
    return p.xyz / p.w;
}

vec3 gradient(vec3 p, float h) {
    vec2 e = vec2(h, 0.0);
    return vec3(sdf(p + e.xyy) - sdf(p - e.xyy), sdf(p + e.yxy) - sdf(p - e.yxy), sdf(p + e.yyx) - sdf(p - e.yyx));
}

// f where it is a distance; else (NOT_A_DISTANCE, the renderer's define) f / |grad f|, which
// estimates the distance to first order. A define, not a branch on u_step: every call inlines
// the tree, and the gradient's six more copies at each would multiply the compile time
float distance_at(vec3 q, float h) {
#if defined NOT_A_DISTANCE
    return sdf(q) / max(length(gradient(q, h)) / (2.0 * h), 1e-6);
#else
    return sdf(q);
#endif
}

// where the ray origin + t dir leaves the box (slab test): (t enter, t exit)
vec2 box_span(vec3 origin, vec3 dir) {
    vec3 inv = 1.0 / dir;
    vec3 t_a = (u_box_lo - origin) * inv, t_b = (u_box_hi - origin) * inv;
    vec3 t_min = min(t_a, t_b), t_max = max(t_a, t_b);
    return vec2(max(max(max(t_min.x, t_min.y), t_min.z), 0.0), min(min(t_max.x, t_max.y), t_max.z));
}

// How much of the key light p sees: march toward it; the nearest miss d at distance t, seen from
// p, covers about k·d/t of a light of angular size 1/k. The 2018 estimate intersects the spheres
// of two consecutive steps, which removes the banding of taking d at the step points alone.
float soft_shadow(vec3 p, vec3 l, float start, float eps, float h) {
    float t_exit = box_span(p, l).y;
    float res = 1.0, t = start, previous = 1e20;
    for (int i = 0; i < SHADOW_STEPS && t < t_exit; ++i) {
        float d = distance_at(p + t * l, h);
        if (d < eps) return 0.0;
        float y = d * d / (2.0 * previous);
        res = min(res, u_shadow_k * sqrt(max(d * d - y * y, 0.0)) / max(t - y, 1e-6));
        previous = d;
        t += max(d * u_step, eps);
    }
    res = clamp(res, 0.0, 1.0);
    return res * res * (3.0 - 2.0 * res);
}

// 1 in the open, less in creases and holes: samples at growing heights along the normal, each
// short of its height by what nearby surface takes away, nearer ones weighing more; heights
// in `unit`, a quarter of the box's diagonal, so the picture does not depend on the tree's scale
float ambient_occlusion(vec3 p, vec3 n, float unit, float h) {
    float occ = 0.0, w = 1.0;
    for (int i = 0; i < u_ao_steps; ++i) {
        float height = unit * (0.01 + 0.15 * float(i) / float(max(u_ao_steps - 1, 1)));
        occ += w * clamp(height - distance_at(p + height * n, h), 0.0, height);  // a sample inside counts as touching
        w *= 0.9;
    }
    return clamp(1.0 - 15.0 * occ / (unit * float(u_ao_steps)), 0.0, 1.0);  // Quilez's 1 - 3 occ for 5 samples
}

// Sphere-trace origin + t dir inside the box from t = t0 to t1: 1 where it hits (t there), 0
// where it leaves the box, -1 where it runs out of steps inside it. `nearest`: its closest miss
// in pixels (the pixel's width at t is footprint.x + t footprint.y), at t_nearest.
int trace(vec3 origin, vec3 dir, float t0, float t1, vec2 footprint, float eps, float h,
          out float t, out float nearest, out float t_nearest) {
    t = t0;
    nearest = 1e20;
    t_nearest = t0;
    for (int i = 0; i < u_steps; ++i) {
        float d = distance_at(origin + t * dir, h);
        if (abs(d) < eps) return 1;
        float pixels = d / (footprint.x + t * footprint.y);
        if (pixels < nearest) { nearest = pixels; t_nearest = t; }
        t += max(d, 0.0) * u_step + (d < 0.0 ? eps : 0.0);
        if (t > t1) return 0;
    }
    return -1;
}

void main() {
    vec3 origin = world_at(v_ndc, -1.0);
    vec3 dir = normalize(world_at(v_ndc, 1.0) - origin);
    // a pixel's width at distance t along the ray (footprint.x + t footprint.y) and its size in
    // NDC, before any branch so the derivatives are the neighbours' (the same code runs for all four)
    vec2 footprint = vec2(length(dFdx(origin)) + length(dFdy(origin)), length(dFdx(dir)) + length(dFdy(dir))) * 0.5;
    vec2 pixel_ndc = vec2(dFdx(v_ndc.x), dFdy(v_ndc.y));
    vec2 span = box_span(origin, dir);  // marching starts at the box, not at the eye
    if (span.x > span.y) discard;
    float scale = length(u_box_hi - u_box_lo);
    float eps = u_epsilon * scale;
    float h = 1e-3 * scale;
    float t, nearest, t_nearest;
    int result = trace(origin, dir, span.x, span.y, footprint, eps, h, t, nearest, t_nearest);
    // out of steps inside the box (-1): a ray grazing the surface, creeping along it (steps
    // shrink with f), not one that misses; taken as a hit rather than left as a hole in the
    // surface, though not quite on it, so neither shadowed nor occluded (a shadow ray or an
    // occlusion sample from there may start in the surface; nor are the near misses below)
    bool on_surface = result == 1;
    gl_SampleMask[0] = -1;  // every sample (once written on one path, it must be on all)
    if (result == 0) {
        // a miss within half a pixel covers the part of the pixel the surface reaches into
        int covered = int(round(clamp(0.5 - nearest, 0.0, 1.0) * float(gl_NumSamples)));
        if (covered == 0) discard;  // single-sampled: a miss is a miss, as without this
        gl_SampleMask[0] = (1 << covered) - 1;
        t = t_nearest;
    }
    vec3 p = origin + t * dir;
    vec3 n = normalize(gradient(p, h));
    mat3 rot = mat3(u_view);  // the view matrix is rigid
    vec3 nv = rot * n;
    if (nv.z < 0.0) { nv = -nv; n = -n; }  // seen from inside a thin part: light the side facing us
#if defined SILHOUETTE_COVERAGE
    // (compiled in for multisampled targets only: the renderer's define; even untaken, the
    // second trace would cost single-sampled frames a fifth)
    if (on_surface && gl_NumSamples > 1 && nv.z < SILHOUETTE_FACING) {
        // a hit where the surface turns away: the silhouette may run through this pixel. The ray
        // half a pixel further toward it (the normal's direction on the screen) tells: if that
        // one misses by d pixels, the silhouette is 0.5 - d from the centre and the pixel is
        // 1 - d covered (a straight edge across it)
        vec2 ndc = v_ndc + normalize(nv.xy + 1e-9) * 0.5 * pixel_ndc;
        vec3 o2 = world_at(ndc, -1.0);
        vec3 d2 = normalize(world_at(ndc, 1.0) - o2);
        vec2 span2 = box_span(o2, d2);
        float t2, nearest2 = 1.0, t_nearest2;
        if (span2.x > span2.y || trace(o2, d2, span2.x, span2.y, footprint, eps, h, t2, nearest2, t_nearest2) == 0) {
            int covered = int(round(clamp(1.0 - nearest2, 0.5, 1.0) * float(gl_NumSamples)));
            gl_SampleMask[0] = (1 << covered) - 1;
        }
    }
#endif

    vec3 albedo = to_linear(u_color);
    vec3 color = shade(nv, albedo);
#if defined SHADOWS || defined AMBIENT_OCCLUSION
    // compiled in only when asked (the renderer's defines): on a software rasterizer even a
    // branch not taken costs a third of the frame. shade() = albedo (ambient + KEY_WEIGHT key)
    // + the key's specular, which is shade(n, 0): so the key's part separates without restating
    // the rest of the lighting
    float key = max(dot(nv, KEY_DIR), 0.0);
    vec3 direct = albedo * (KEY_WEIGHT * key) + shade(nv, vec3(0.0));
    vec3 ambient = color - direct;
    float visible = 1.0, open = 1.0;
#if defined SHADOWS
    if (key > 0.0 && on_surface) {
        vec3 light = transpose(rot) * KEY_DIR;  // the key light in the world (it moves with the view)
        // starting a little off the surface: the first steps there are tiny, and the most of the cost
        visible = soft_shadow(p + n * (2.0 * eps), light, 0.01 * scale, eps, h);
    }
#endif
#if defined AMBIENT_OCCLUSION
    if (on_surface) open = ambient_occlusion(p, n, 0.25 * scale, h);
#endif
    color = ambient * open + direct * visible;
#endif
    frag_color = vec4(to_display(color), 1.0);
    vec4 clip = u_proj * u_view * vec4(p, 1.0);
    gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);
}

#endif
