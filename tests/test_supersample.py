"""The window's still image of a dense mesh on a software rasterizer: drawn at twice the size and
averaged down 2x2 instead of multisampled (viewer/progressive.py, SUPERSAMPLE), the same picture
as `tessera render`'s MSAA one but at the silhouette, lines as wide; sparse meshes and GPUs keep MSAA."""

from __future__ import annotations

import numpy as np
import pytest

from imagecompare import compare
from viewer import progressive
from viewer.offscreen import RenderTarget
from viewer.progressive import REFINE_AFTER_S, ProgressiveView
from viewer.settings import Settings

SIZE = (320, 240)


@pytest.fixture
def view(offscreen):
    v = ProgressiveView(offscreen.ctx, offscreen.renderer)
    yield v
    v.release()


def _sphere(latitudes: int, **display) -> Settings:
    s = Settings.default("sphere").with_values("sphere", latitudes=latitudes, longitudes=2 * latitudes)
    return s.with_values("display", **display).with_values("render", width=SIZE[0], height=SIZE[1], samples=4)


def _still(offscreen, view, settings: Settings) -> np.ndarray:
    """The view's still image (two frames: one moving, the refine after REFINE_AFTER_S)."""
    mesh = offscreen.build(settings)
    screen = RenderTarget(offscreen.ctx, SIZE, 0)
    try:
        for now in (0.0, REFINE_AFTER_S + 0.01):
            view.draw(screen.fbo, mesh, settings.display, settings.camera, (0, 0, *SIZE), 4, now)
        assert view.last_pass == "refine"
        return screen.read().copy()
    finally:
        screen.release()
        mesh.release()


def test_a_dense_mesh_s_still_image_is_supersampled_and_is_the_msaa_render(offscreen, view):
    for display in ({}, {"background": "white"}):
        s = _sphere(256, **display)  # 262k triangles in 77k pixels: only the silhouette differs, the sample patterns
        image = _still(offscreen, view, s)
        assert view.supersampled and "supersampled 2x2" in view.stats()["view"]
        assert compare(image, offscreen.render(s)[0]).matches, display


def test_the_average_is_one_of_each_2x2_block_not_a_corner_of_it(offscreen, view, monkeypatch):
    """The twin: the same supersampled image presented unaveraged (each pixel one corner of its
    2x2 block, NEAREST) is not the MSAA picture."""
    s = _sphere(256)
    monkeypatch.setattr(view, "_blit", lambda screen, viewport: _nearest_blit(view, screen, viewport))
    assert not compare(_still(offscreen, view, s), offscreen.render(s)[0]).matches


def _averaged(offscreen, mesh, s: Settings, scale: float) -> np.ndarray:
    """`mesh` drawn at twice the size with `pixel_scale` scale, averaged 2x2 (as progressive.py)."""
    big = RenderTarget(offscreen.ctx, (2 * SIZE[0], 2 * SIZE[1]), 0)
    try:
        big.fbo.use()
        offscreen.renderer.draw(mesh, s.display, s.camera, (0, 0, *big.size), pixel_scale=scale)
        a = big.read().astype(np.float64)
    finally:
        big.release()
    return (a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2]) / 4


def test_pixel_widths_are_kept_at_twice_the_size(offscreen):
    """Renderer.draw's pixel_scale: overlay lines (the subdivision cage) drawn at twice the size
    with pixel_scale 2 and averaged 2x2 put down as much ink as the MSAA lines of the view's size
    (their width times their length); without it, half (the twin). Ink: how far the lines move
    the pixels from the same picture without them. (A wireframe computed in the fragment shader
    is not multisampled at all, so it is not compared: supersampled, its lines come out smoother.)"""
    base = Settings.default("subdivision").with_values("subdivision", level=2) \
        .with_values("render", width=SIZE[0], height=SIZE[1], samples=4)
    ink = {}
    meshes = {cage: offscreen.build(base.with_values("subdivision", cage=cage)) for cage in (True, False)}
    try:
        for m in meshes.values():
            m.legend = ()  # its own size in pixels: progressive.py draws it after, at the view's
        msaa = [offscreen.draw(meshes[c], base).astype(np.float64) for c in (True, False)]
        ink["msaa"] = np.abs(msaa[0] - msaa[1]).sum()
        for scale in (2.0, 1.0):
            with_cage, without = (_averaged(offscreen, meshes[c], base, scale) for c in (True, False))
            ink[scale] = np.abs(with_cage - without).sum()
    finally:
        for m in meshes.values():
            m.release()
    assert abs(ink[2.0] / ink["msaa"] - 1) < 0.1, ink
    assert ink[1.0] / ink["msaa"] < 0.7, ink  # the twin: half as wide


def _nearest_blit(view, screen, viewport):
    texture = view._target.texture
    texture.filter = (progressive.moderngl.NEAREST, progressive.moderngl.NEAREST)
    screen.use()
    view.ctx.viewport = viewport
    view._upscale["u_origin"].value = (0.0, 0.0)
    view._upscale["u_size"].value = (float(viewport[2]), float(viewport[3]))
    texture.use(0)
    view._upscale_vao.render(progressive.moderngl.TRIANGLES, vertices=3)


def test_a_sparse_mesh_or_a_gpu_keeps_msaa_exactly(offscreen, view, monkeypatch):
    s = _sphere(12)
    assert np.array_equal(_still(offscreen, view, s), offscreen.render(s)[0]) and not view.supersampled
    monkeypatch.setattr(progressive, "SOFTWARE", ("no such renderer",))
    dense = _sphere(256)
    assert np.array_equal(_still(offscreen, view, dense), offscreen.render(dense)[0]) and not view.supersampled
