// The corners of one triangle that covers the whole viewport, from gl_VertexID 0, 1, 2 (no
// vertex buffer): (-1, -1), (3, -1), (-1, 3).
vec2 fullscreen_corner() {
    return vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
}
