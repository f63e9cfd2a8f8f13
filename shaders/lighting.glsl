// Shared shading: a head light at the eye and a key light from the upper left, both in view
// space, Blinn-Phong. Lighting is done in (approximately) linear RGB: colors are squared on the
// way in and square-rooted on the way out (gamma 2 instead of sRGB's 2.2 — far cheaper on a
// software rasterizer and visually the same here).

const vec3 KEY_DIR = normalize(vec3(-0.55, 0.65, 0.55));

vec3 to_linear(vec3 c) { return c * c; }
vec3 to_display(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }

float specular32(float x) {  // x^32 by repeated squaring: no pow() per pixel
    x *= x; x *= x; x *= x; x *= x;
    return x * x;
}

// n: unit view-space normal facing the viewer; albedo: linear RGB.
// The viewer is taken at infinity (fixed-function OpenGL's default, LOCAL_VIEWER off): the view
// vector is +z everywhere, so both half vectors are constants and no per-pixel normalize remains.
const vec3 VIEW_DIR = vec3(0.0, 0.0, 1.0);
const vec3 KEY_HALF = normalize(KEY_DIR + VIEW_DIR);

vec3 shade(vec3 n, vec3 albedo) {
    float head = max(n.z, 0.0);  // head light: l = v = +z, so its half vector is +z too
    float key = max(dot(n, KEY_DIR), 0.0);
    float spec = 0.14 * specular32(head) + (key > 0.0 ? 0.16 * specular32(max(dot(n, KEY_HALF), 0.0)) : 0.0);
    return albedo * (0.10 + 0.55 * head + 0.60 * key) + spec;
}

// A distinct, calm color per strip / fan / triangle id (golden-ratio hue steps).
vec3 id_color(int id) {
    float h = fract(float(id) * 0.61803399 + 0.13);
    vec3 k = clamp(abs(fract(h + vec3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0);
    return mix(vec3(1.0), k, 0.55) * 0.92;
}
