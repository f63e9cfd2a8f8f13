// The terrain's fractal heights in GLSL: a port of geometry/terrain (hash.py, noise.py,
// fractal.py) for the tessellation evaluation shader, evaluated at integer grid samples so that
// every vertex is a vertex of the CPU heightfield (viewer/terrain_gpu.py sets the uniforms).
//
// Lattice hash: PCG of Jarzynski & Olano 2020, nested as pcg(x + pcg(y + pcg(key + pcg(seed)))),
// bit for bit the CPU's (uint arithmetic wraps modulo 2^32 in both). The two inner calls are the
// same for a whole octave: the CPU passes them as u_octave_key[k].
//
// Lattice coordinates: octave k reads the noise at x = g c_k + d_k, g the integer grid sample,
// c_k = f_k 2^-n, d_k the octave shift (Roberts 2018). x reaches f_k 2^-n g ~ 10^7 at the
// highest settings, far past float32's integer range for a useful fraction, so c_k arrives split
// in four 11-bit pieces (u_octave_scale[k], 44 bits of it): g < 2^13, so each product g c_i is
// exact in float32, and its floor and fraction are too; the cell index is summed in int, the
// fractions in float. The cell and the fraction then equal the CPU's float64 ones within about
// 1e-6 (1e-7 at the default settings, where c_k is a power of two). No doubles: GL 4.1 has them,
// but not every 4.1 driver runs them (macOS), and they are slow on most GPUs.

#define MAX_OCTAVES 16
uniform uint u_octave_key[MAX_OCTAVES];   // pcg(stream_key(GRADIENT, k) + pcg(seed))
uniform vec4 u_octave_scale[MAX_OCTAVES]; // c_k = f_k 2^-n in four exact pieces
uniform vec2 u_octave_shift[MAX_OCTAVES]; // octave_shift(k), in [0, 1)
uniform float u_octave_weight[MAX_OCTAVES]; // fBm: a_k / sum a; ridged: a_k times the range map
uniform int u_octaves;
uniform vec2 u_gradients[256];            // noise.GRADIENTS_X/Y in float32 (Perlin 2002's fixed set)
#if ALGORITHM == 1
uniform float u_ridge_offset;
uniform float u_ridge_gain;
#endif

uint pcg(uint v) {
    uint s = v * 747796405u + 2891336453u;
    uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
}

// Integer cell and fraction of g c + d for an integer-valued g (|g| < 2^13).
void lattice(float g, vec4 c, float d, out int cell, out float frac) {
    vec4 p = g * c;      // exact: 13 x 11 bits
    vec4 f = floor(p);   // exact
    vec4 r = p - f;      // exact, in [0, 1)
    float s = (r.x + d) + (r.y + (r.z + r.w));  // in [0, 5): its floor carries into the cell
    float carry = floor(s);
    cell = int(f.x) + int(f.y) + int(f.z) + int(f.w) + int(carry);
    frac = s - carry;
}

float fade(float t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Gradient noise (Perlin 2002) of octave k at grid sample g, in [-1, 1].
float gradient_noise(vec2 g, int k) {
    int ix, iy;
    float u, v;
    lattice(g.x, u_octave_scale[k], u_octave_shift[k].x, ix, u);
    lattice(g.y, u_octave_scale[k], u_octave_shift[k].y, iy, v);
    uint h0 = pcg(uint(iy) + u_octave_key[k]);
    uint h1 = pcg(uint(iy + 1) + u_octave_key[k]);
    vec2 g00 = u_gradients[pcg(uint(ix) + h0) >> 24u];
    vec2 g10 = u_gradients[pcg(uint(ix + 1) + h0) >> 24u];
    vec2 g01 = u_gradients[pcg(uint(ix) + h1) >> 24u];
    vec2 g11 = u_gradients[pcg(uint(ix + 1) + h1) >> 24u];
    float c00 = g00.x * u + g00.y * v;
    float c10 = g10.x * (u - 1.0) + g10.y * v;
    float c01 = g01.x * u + g01.y * (v - 1.0);
    float c11 = g11.x * (u - 1.0) + g11.y * (v - 1.0);
    float su = fade(u), sv = fade(v);
    float n0 = c00 + su * (c10 - c00);
    float n1 = c01 + su * (c11 - c01);
    return n0 + sv * (n1 - n0);
}

// The generator's raw height at grid sample g, in [-1, 1] (before the scene's peak scaling).
float raw_height(vec2 g) {
#if ALGORITHM == 0
    // fBm (Musgrave): sum_k a_k noise_k / sum_k a_k
    float acc = 0.0;
    for (int k = 0; k < u_octaves; ++k) acc += u_octave_weight[k] * gradient_noise(g, k);
    return acc;
#else
    // ridged multifractal (Musgrave): signal_k = weight_k (offset - |n_k|)^2, weight from the
    // octave before, clamped to [0, 1]; the weights fold in the affine map to [-1, 1]
    float acc = 0.0, weight = 1.0;
    for (int k = 0; k < u_octaves; ++k) {
        float s = u_ridge_offset - abs(gradient_noise(g, k));
        s *= s;
        s *= weight;
        acc += u_octave_weight[k] * s;
        weight = clamp(s * u_ridge_gain, 0.0, 1.0);
    }
    return acc - 1.0;
#endif
}
