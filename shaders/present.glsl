// Copies a finished image (the 3D view, cached) onto the window pixel for pixel: texelFetch at
// the fragment's own pixel, offset by the view's corner; a full-viewport triangle.

#if defined VERTEX_SHADER

#include "fullscreen.glsl"

void main() {
    vec2 p = fullscreen_corner();
    gl_Position = vec4(p, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

uniform sampler2D u_image;
uniform ivec2 u_origin;  // the viewport's lower-left corner in window pixels
out vec4 frag_color;

void main() {
    frag_color = texelFetch(u_image, ivec2(gl_FragCoord.xy) - u_origin, 0);
}

#endif
