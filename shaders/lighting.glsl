// Shared shading: two lights in view space (a head light at the eye and a key light from the
// upper left), Blinn-Phong, computed in linear RGB and encoded to sRGB at the end.

const vec3 KEY_DIR = normalize(vec3(-0.55, 0.65, 0.55));

vec3 to_linear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 to_srgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

// n: unit normal facing the viewer, pos: view-space position, albedo: linear RGB
vec3 shade(vec3 n, vec3 pos, vec3 albedo) {
    vec3 v = normalize(-pos);
    vec3 color = 0.10 * albedo;
    vec3 dirs[2] = vec3[2](v, KEY_DIR);
    float strength[2] = float[2](0.55, 0.60);
    for (int i = 0; i < 2; ++i) {
        vec3 l = dirs[i];
        float diffuse = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
        color += strength[i] * (diffuse * albedo + 0.25 * specular);
    }
    return color;
}

// A distinct, calm color per strip / fan / triangle id (golden-ratio hue steps).
vec3 id_color(int id) {
    float h = fract(float(id) * 0.61803399 + 0.13);
    vec3 k = clamp(abs(fract(h + vec3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0);
    return mix(vec3(1.0), k, 0.55) * 0.92;
}
