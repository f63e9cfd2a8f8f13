// Scales a moving frame drawn at a fraction of the view's pixels (viewer/progressive.py) up to the
// view: one bilinear sample of the small image per window pixel; a full-viewport triangle.

#if defined VERTEX_SHADER

#include "fullscreen.glsl"

void main() {
    vec2 p = fullscreen_corner();
    gl_Position = vec4(p, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

uniform sampler2D u_image;
uniform vec2 u_origin;  // the viewport's lower-left corner in window pixels
uniform vec2 u_size;    // the viewport's size in window pixels
out vec4 frag_color;

void main() {
    frag_color = texture(u_image, (gl_FragCoord.xy - u_origin) / u_size);
}

#endif
