"""Whether the window's back buffer still holds the last frame after a swap.

OpenGL leaves the back buffer's content undefined after a swap; what a driver does is a property
of its swap: a copy keeps it (Mesa's software rasterizers, llvmpipe and softpipe, present by
copying the back buffer out and keep it), an exchange gives the buffer of one or two frames
before, a compositor's may give anything. Damage tracking relies on knowing which (EGL's
EGL_BUFFER_PRESERVED swap behaviour, the EXT_buffer_age extensions), and GLX on llvmpipe
advertises neither: its GLX_SWAP_METHOD_OML is "undefined". So it is asked of the buffer itself:
three swaps of three clears one step apart in the lowest bit of a channel (invisible), then
the first pixel is read. A copy shows the third colour, an exchange the second (two buffers)
or first (three), anything else something else; only the third means kept.

The panel uses it (panel_cache.py): a panel unchanged since the frame on screen is then not drawn
or copied at all, its pixels are already there.
"""

from __future__ import annotations

import moderngl

# the three probe colours, 8-bit: one step apart in red, near the panel's grey
_PROBE = ((0.20, 0.20, 0.20), (0.20 + 1 / 255, 0.20, 0.20), (0.20 + 2 / 255, 0.20, 0.20))


def back_buffer_kept(ctx: moderngl.Context, swap) -> bool:
    """Whether the bound window framebuffer keeps its content through `swap()` (the window's
    swap_buffers): the probe above. Costs three swaps, once per window."""
    screen = ctx.screen
    screen.use()
    ctx.scissor = None
    for rgb in _PROBE:
        ctx.clear(*rgb, 1.0)
        swap()
    screen.use()
    red = screen.read(viewport=(0, 0, 1, 1), components=3)[0]
    return red == round(_PROBE[-1][0] * 255)
