// Bézier evaluation shared by the curve and patch shaders (the GPU twins of geometry/bezier).

// Cubic Bernstein basis B_0..B_3 at t and its derivative.
vec4 bernstein3(float t) {
    float s = 1.0 - t;
    return vec4(s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t);
}

vec4 bernstein3_derivative(float t) {
    float s = 1.0 - t;
    return vec4(-3.0 * s * s, 3.0 * s * (s - 2.0 * t), 3.0 * t * (2.0 * s - t), 3.0 * t * t);
}
