// The fractal terrain tessellated on the GPU (viewer/terrain_gpu.py): the tile is cut into square
// patches of C x C grid cells, each drawn as one quad patch of its four corners. The control stage
// picks each edge's tessellation level from its size on screen (a power of two up to C), the
// evaluation stage computes the height of every vertex with the CPU's lattice hash
// (terrain_noise.glsl), its normal by the CPU's central differences at the grid spacing, and
// its colour by the CPU's height and slope bands (viewer/scenes/terrain.py).
//
// Every vertex is a grid sample: with power-of-two levels l <= C, equal spacing puts the
// tessellated vertices at multiples of C / l samples, which the evaluation rounds to the
// integer sample. So the GPU's vertices are the CPU heightfield's vertices (height, normal and
// colour), and at full detail its triangles are the CPU's too (the quads domain splits a cell
// along the same diagonal).
//
// No cracks (Moreton 2001, "Watertight tessellation using forward differencing"): an edge's level
// is a function of its two end points only, written symmetrically, so the two patches that share
// it compute the same level and the same vertices along it; the inner levels are free.

#if defined VERTEX_SHADER || defined TESS_EVALUATION_SHADER
#include "terrain_noise.glsl"
#endif

#if defined VERTEX_SHADER

in vec2 in_corner;  // grid sample of a patch corner (integer-valued)
uniform vec2 u_sample_origin;  // the tile's first sample in the lattice (tile * 2^n)
uniform vec2 u_world_origin;
uniform float u_spacing;
uniform float u_height_scale;  // height / peak
out Control { vec3 pos; vec2 g; } vout;

void main() {
    // the corner's real height: the control stage measures edges on screen with it
    vout.pos = vec3(u_world_origin + in_corner * u_spacing, u_height_scale * raw_height(in_corner + u_sample_origin));
    vout.g = in_corner;
}

#elif defined TESS_CONTROL_SHADER

layout(vertices = 4) out;
in Control { vec3 pos; vec2 g; } cin[];
out Control { vec3 pos; vec2 g; } cout[];
uniform mat4 u_view;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform float u_lod_pixels;  // target length of a triangle edge on screen; 0: full detail
uniform float u_cells;       // C: grid cells along a patch side, the highest level
uniform float u_height_bound;  // |z| <= this everywhere (the scene's height)

// The level of the edge a-b: its length over its depth, in pixels, over the target, rounded to the
// nearest power of two in [1, C] (in log scale: triangle edges within a factor sqrt 2 of the
// target; rounding up would draw twice the vertices on average). Symmetric in a and b, so both
// patches on the edge agree bit for bit. The length in 3D, not projected: relief seen edge-on
// (a ridge against the sky) keeps its detail.
float edge_level(vec3 a, vec3 b) {
    if (u_lod_pixels <= 0.0) return u_cells;
    vec4 mid = u_proj * (u_view * vec4((a + b) * 0.5, 1.0));
    // clip w is the depth (perspective) or 1 (orthographic); near the eye, full detail
    float w = max(mid.w, 1e-4);
    float pixels = length(b - a) * u_proj[1][1] * 0.5 * u_viewport.y / w;
    float level = exp2(floor(log2(max(pixels / u_lod_pixels, 1.0)) + 0.5));
    return min(level, u_cells);
}

// Whether the patch's box (its corners' x y, z within the height bound) lies outside one plane
// of the view frustum: it would draw nothing.
bool outside() {
    vec4 c[8];
    for (int i = 0; i < 8; ++i) {
        vec3 p = vec3(cin[i & 3].pos.xy, (i < 4) ? -u_height_bound : u_height_bound);
        c[i] = u_proj * (u_view * vec4(p, 1.0));
    }
    for (int axis = 0; axis < 3; ++axis) {
        bool below = true, above = true;
        for (int i = 0; i < 8; ++i) {
            below = below && c[i][axis] < -c[i].w;
            above = above && c[i][axis] > c[i].w;
        }
        if (below || above) return true;
    }
    return false;
}

void main() {
    cout[gl_InvocationID].pos = cin[gl_InvocationID].pos;
    cout[gl_InvocationID].g = cin[gl_InvocationID].g;
    if (gl_InvocationID == 0) {
        if (outside()) {
            gl_TessLevelOuter[0] = gl_TessLevelOuter[1] = gl_TessLevelOuter[2] = gl_TessLevelOuter[3] = 0.0;
            gl_TessLevelInner[0] = gl_TessLevelInner[1] = 0.0;
        } else {
            // corners 0 1 2 3 at (u, v) = (0,0) (1,0) (1,1) (0,1); outer 0..3: u=0, v=0, u=1, v=1
            float left = edge_level(cin[0].pos, cin[3].pos), bottom = edge_level(cin[0].pos, cin[1].pos);
            float right = edge_level(cin[1].pos, cin[2].pos), top = edge_level(cin[3].pos, cin[2].pos);
#if defined UNMATCHED_EDGES
            // test-only: every edge at the patch's own level, as a naive per-patch LOD would;
            // neighbours at different levels then leave T-junctions and cracks
            left = bottom = right = top = max(max(left, right), max(bottom, top));
#endif
            gl_TessLevelOuter[0] = left;
            gl_TessLevelOuter[1] = bottom;
            gl_TessLevelOuter[2] = right;
            gl_TessLevelOuter[3] = top;
            gl_TessLevelInner[0] = max(bottom, top);
            gl_TessLevelInner[1] = max(left, right);
        }
    }
}

#elif defined TESS_EVALUATION_SHADER

layout(quads, equal_spacing, ccw) in;
in Control { vec3 pos; vec2 g; } cin[];
out Vertex {
    vec3 pos;
    vec3 normal;
#if COLOR_MODE == 3
    vec3 color;
#endif
} vout;
uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_cells;
uniform float u_last;          // the last sample's index, 2^n
uniform vec2 u_sample_origin;
uniform vec2 u_world_origin;
uniform float u_spacing;
uniform float u_inv_spacing;      // float32(1 / s): one-sided differences on the border
uniform float u_half_inv_spacing; // float32(0.5 / s): central differences inside
uniform float u_inv_peak;
uniform float u_height;
#if COLOR_MODE == 3
// viewer/scenes/terrain.py, terrain_colors: bands (lo, 1 / (hi - lo)) in float32 as there
uniform vec2 u_band_sand, u_band_rock, u_band_snow, u_band_snow_slope, u_band_steep;
uniform float u_water_level;
uniform vec3 u_water_color, u_sand_color, u_grass_color, u_rock_color, u_snow_color;
#endif
#if defined PICK
out vec3 v_world;
#endif
#if defined CAPTURE
// Test-only: every evaluated vertex appended to a buffer, to compare with the CPU heightfield.
layout(std430, binding = 0) buffer Captured { uint count; float data[]; };
uniform int u_first_patch;  // gl_PrimitiveID restarts in each draw call
#endif

float height_at(vec2 g) { return u_height * (u_inv_peak * raw_height(g + u_sample_origin)); }

float band(float x, vec2 b) { return clamp((x - b.x) * b.y, 0.0, 1.0); }

void main() {
    // the grid sample under this vertex (exact with power-of-two levels; rounding guards it)
    vec2 g = floor(cin[0].g + gl_TessCoord.xy * u_cells + 0.5);
    float h = u_inv_peak * raw_height(g + u_sample_origin);
    float z = u_height * h;
    // central differences as geometry/terrain/heightfield.py's vertex_buffer: one-sided on the border
    vec2 lo = max(g - 1.0, 0.0), hi = min(g + 1.0, u_last);
    float zl = lo.x < g.x ? height_at(vec2(lo.x, g.y)) : z;
    float zr = hi.x > g.x ? height_at(vec2(hi.x, g.y)) : z;
    float zb = lo.y < g.y ? height_at(vec2(g.x, lo.y)) : z;
    float zt = hi.y > g.y ? height_at(vec2(g.x, hi.y)) : z;
    float gx = (zr - zl) * (hi.x - lo.x > 1.5 ? u_half_inv_spacing : u_inv_spacing);
    float gy = (zt - zb) * (hi.y - lo.y > 1.5 ? u_half_inv_spacing : u_inv_spacing);
    float nz = 1.0 / sqrt(gx * gx + gy * gy + 1.0);
    vec3 n = vec3(-gx * nz, -gy * nz, nz);
    vec3 world = vec3(u_world_origin + g * u_spacing, z);
#if COLOR_MODE == 3
    vec3 color = u_sand_color + (u_grass_color - u_sand_color) * band(h, u_band_sand);
    color = color + (u_rock_color - color) * band(h, u_band_rock);
    color = color + (u_snow_color - color) * (band(h, u_band_snow) * band(nz, u_band_snow_slope));
    color = color + (u_rock_color - color) * (1.0 - band(nz, u_band_steep));
    if (h < u_water_level) color = color * 0.55 + u_water_color * 0.45;  // tinted under water
    vout.color = color;
#endif
#if defined CAPTURE
    uint k = atomicAdd(count, 1u);
    data[12u * k + 0u] = float(gl_PrimitiveID + u_first_patch);
    data[12u * k + 1u] = g.x;
    data[12u * k + 2u] = g.y;
    data[12u * k + 3u] = world.x;
    data[12u * k + 4u] = world.y;
    data[12u * k + 5u] = world.z;
    data[12u * k + 6u] = n.x;
    data[12u * k + 7u] = n.y;
    data[12u * k + 8u] = n.z;
#if COLOR_MODE == 3
    data[12u * k + 9u] = color.r;
    data[12u * k + 10u] = color.g;
    data[12u * k + 11u] = color.b;
#endif
#endif
#if defined PICK
    v_world = world;
#endif
    vec4 p = u_view * vec4(world, 1.0);
    vout.pos = p.xyz;
    vout.normal = mat3(u_view) * n;
    gl_Position = u_proj * p;
}

#elif defined GEOMETRY_SHADER
#include "surface_wire.glsl"
#elif defined FRAGMENT_SHADER && defined PICK
// The pick pass: the CPU mesh's triangle under the pixel, from the point's grid cell (cell
// (i, j) holds triangles 2 (j (N-1) + i) below its a-c diagonal and + 1 above, as
// geometry/terrain/heightfield.py's grid_faces), and the point.
#include "pick_output.glsl"
in Vertex { vec3 pos; vec3 normal; } fin;
in vec3 v_world;
uniform vec2 u_world_origin;
uniform float u_inv_spacing;
uniform float u_last;

void main() {
    vec2 q = (v_world.xy - u_world_origin) * u_inv_spacing;
    vec2 cell = clamp(floor(q), 0.0, u_last - 1.0);
    vec2 f = q - cell;
    int face = 2 * (int(cell.y) * int(u_last) + int(cell.x)) + (f.y > f.x ? 1 : 0);
    out_id = ivec4(face + 1, 0, 0, 1);
    out_position = vec4(v_world, 1.0);
}
#elif defined FRAGMENT_SHADER
#include "surface_fragment.glsl"
#endif
