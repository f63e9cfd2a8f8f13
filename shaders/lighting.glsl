// Shared shading, in view space so the picture does not depend on the world's orientation:
// a key light above and to the left of the viewer, a weaker fill from the lower right, and a
// sky/ground hemisphere term on the view-space up axis, Blinn-Phong highlight on the key only.
// No light sits at the eye: faces symmetric about the view direction (a cube's top and sides
// seen corner-on) would get the same shade and facets would vanish. Lighting is done in
// (approximately) linear RGB: colors are squared on the way in and square-rooted on the way out
// (gamma 2 instead of sRGB's 2.2 — far cheaper on a software rasterizer and visually the same).

const vec3 KEY_DIR = normalize(vec3(-0.6, 0.7, 0.6));
const vec3 FILL_DIR = normalize(vec3(0.6, -0.2, 0.8));

vec3 to_linear(vec3 c) { return c * c; }
vec3 to_display(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }

float specular32(float x) {  // x^32 by repeated squaring: no pow() per pixel
    x *= x; x *= x; x *= x; x *= x;
    return x * x;
}

// n: unit view-space normal facing the viewer; albedo: linear RGB.
// The viewer is taken at infinity (fixed-function OpenGL's default, LOCAL_VIEWER off): the view
// vector is +z everywhere, so the half vector is a constant and no per-pixel normalize remains.
const vec3 VIEW_DIR = vec3(0.0, 0.0, 1.0);
const vec3 KEY_HALF = normalize(KEY_DIR + VIEW_DIR);

vec3 shade(vec3 n, vec3 albedo) {
    float key = max(dot(n, KEY_DIR), 0.0);
    float fill = max(dot(n, FILL_DIR), 0.0);
    float sky = 0.5 + 0.5 * n.y;  // hemisphere: 1 facing up, 0 facing down
    float spec = key > 0.0 ? 0.12 * specular32(max(dot(n, KEY_HALF), 0.0)) : 0.0;
    return albedo * (0.05 + 0.20 * sky + 0.75 * key + 0.18 * fill) + spec;
}

// A distinct, calm color per strip / fan / triangle id (golden-ratio hue steps).
vec3 id_color(int id) {
    float h = fract(float(id) * 0.61803399 + 0.13);
    vec3 k = clamp(abs(fract(h + vec3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0);
    return mix(vec3(1.0), k, 0.55) * 0.92;
}
