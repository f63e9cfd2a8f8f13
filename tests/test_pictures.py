"""What every picture must get right, whatever the goldens say (issue 11, item 8): each tile
frames everything it draws, overlays included; nets behind a surface show faintly instead of
stopping mid-surface; a dense wireframe does not turn the mesh black; overlays have a legend
that the 2D content stays clear of; the contact sheet says what each preset sets."""

from __future__ import annotations

import numpy as np
import pytest

from viewer.gallery import all_presets, contact_sheet, preset_summary
from viewer.gpu import GpuMesh
from viewer.legend import LegendEntry, legend_entries, legend_image, legend_viewport
from viewer.scenes.base import Draw, Lines, SceneGeometry
from viewer.scenes import SCENES
from viewer.settings import Settings
from viewer.view2d import View2D

WHITE = np.array([255, 255, 255])


def _white(scene: str, preset: str, size: int = 120) -> Settings:
    s = Settings.preset(scene, preset).with_values("render", width=size, height=size, samples=0)
    return s.with_values("display", background="white")


@pytest.mark.parametrize("scene, preset", all_presets())
def test_every_tile_frames_everything_it_draws(offscreen, scene, preset):
    """The outermost ring of pixels is background: nothing drawn (terrain corners, normal
    vectors, cages) runs off the tile. (A preset whose camera is inside the scene says so.)"""
    if preset in SCENES[scene].unframed_presets:
        image, _ = offscreen.render(_white(scene, preset))
        ring = np.concatenate([image[0], image[-1], image[:, 0], image[:, -1]]).astype(int)
        assert (np.abs(ring - WHITE).max(axis=1) > 12).any()  # it does run off: else it should not say so
        return
    image, _ = offscreen.render(_white(scene, preset))
    ring = np.concatenate([image[0], image[-1], image[:, 0], image[:, -1]]).astype(int)
    off = np.abs(ring - WHITE).max(axis=1) > 12
    assert not off.any(), f"{off.sum()} border pixels drawn on"


def test_a_rational_construction_is_framed_too(offscreen):
    """The semicircle's construction reaches towards its point at infinity, beyond the control
    points' box: at the default t it is framed as well, at a t near 1 it runs off the view."""
    tip = lambda t: offscreen.render(_white("curve", "semicircle").with_values("curve", t=t))[0]  # noqa: E731
    for image, inside in ((tip(0.3), True), (tip(0.97), False)):
        ring = np.concatenate([image[0], image[-1], image[:, 0], image[:, -1]]).astype(int)
        assert (np.abs(ring - WHITE).max(axis=1) > 12).any() != inside


def _quad_and_segments(z_segment: float, show_hidden: bool = True) -> SceneGeometry:
    """A unit square at z = 0 facing +z, and a red segment across it at height z_segment."""
    square = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=float)
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    segment = Lines([[-0.6, 0, z_segment], [0.6, 0, z_segment]], "lines", (1.0, 0.0, 0.0), 6.0, show_hidden=show_hidden)
    frame = np.array([[-1.2, -1.2, -0.5], [1.2, 1.2, 0.5]])
    return SceneGeometry(square, normals, [Draw("triangles", [0, 1, 2, 0, 2, 3])], lines=[segment], frame=frame)


def _draw(offscreen, geometry: SceneGeometry) -> np.ndarray:
    settings = Settings.default("shapes").with_values("render", width=96, height=96, samples=0)
    settings = settings.with_values("camera", azimuth=-90.0, elevation=89.0)  # looking down at the square
    mesh = GpuMesh(offscreen.ctx, geometry)
    try:
        return offscreen.draw(mesh, settings).astype(int)
    finally:
        mesh.release()


def test_a_net_behind_a_surface_shows_faintly(offscreen):
    front = _draw(offscreen, _quad_and_segments(+0.3))[48, 48]
    behind = _draw(offscreen, _quad_and_segments(-0.3))[48, 48]
    surface = _draw(offscreen, _quad_and_segments(-0.3, show_hidden=False))[48, 48]
    assert front[0] > 240 and front[1] < 20 and front[2] < 20  # in front: the full colour
    assert surface[0] < 230  # hidden and not shown: the surface alone
    # behind: the surface with some of the red over it (about 30 %), not the red, not the surface
    assert behind[0] - surface[0] > 15 and behind[1] < surface[1] - 15
    assert behind[1] > 60


def test_a_dense_wireframe_does_not_turn_the_mesh_black(offscreen):
    """The bunny has 70k faces: at 160 px its triangles are about a pixel, and lines a pixel
    wide on each would cover it. They fade with the triangles' size on screen."""
    base = Settings.preset("subdivision", "bunny-loop").with_values("render", width=160, height=160, samples=0)
    base = base.with_values("display", background="white")
    wired, _ = offscreen.render(base.with_values("display", wireframe=True))
    plain, _ = offscreen.render(base)
    covered = np.abs(plain.astype(int) - WHITE).max(axis=-1) > 12
    lum = lambda im: im.astype(float) @ [0.2126, 0.7152, 0.0722]  # noqa: E731
    assert lum(wired)[covered].mean() > 0.75 * lum(plain)[covered].mean()
    # while on a coarse mesh the lines stay full strength
    coarse = Settings.preset("shapes", "icosahedron").with_values("render", width=160, height=160, samples=0)
    image, _ = offscreen.render(coarse)
    assert (lum(image) < 40).sum() > 300  # dark line pixels


def test_the_legend_lists_each_labelled_overlay_once_in_order():
    g = SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)), [], lines=[
        Lines([[0, 0, 0], [1, 0, 0]], "lines", (1, 0, 0), label="net"),
        Lines([[0, 0, 0]], "points", (1, 0, 0), label="net"),
        Lines([[0, 0, 0], [1, 1, 0]], "lines", (0, 0, 1)),
        Lines([[0, 0, 0]], "points", (0, 1, 0), label="points")])
    assert legend_entries(g) == (LegendEntry("net", (1.0, 0.0, 0.0), "line"), LegendEntry("points", (0.0, 1.0, 0.0), "points"))
    one, two = legend_image(legend_entries(g)[:1]), legend_image(legend_entries(g))
    assert two.shape[0] > one.shape[0] and one.shape[2] == 4
    assert legend_image(()).size == 0


def test_the_2d_content_stays_clear_of_its_legend(offscreen):
    """The curve scene's legend sits top-left; the view frames the curve below it, so no control
    point (red) and no curve pixel (blue) lies under the legend's box."""
    settings = Settings.default("curve").with_values("render", width=340, height=340, samples=0)
    mesh = offscreen.build(settings)
    try:
        image = offscreen.draw(mesh, settings).astype(int)
        x, y, w, h = legend_viewport((0, 0, 340, 340), mesh.legend_size)
        view = View2D.of_mesh(settings.camera, mesh, (0, 0, 340, 340))
    finally:
        mesh.release()
    assert w > 60 and h > 60  # the curve scene has a legend of several rows
    top = 340 - (y + h)  # legend_viewport is in GL coordinates (y up)
    box = image[top: top + h, x: x + w]
    handles = view.to_window(SCENES["curve"].handles(settings.params))
    inside = (handles[:, 0] > x - 6) & (handles[:, 0] < x + w + 6) & (handles[:, 1] > top - 6) & (handles[:, 1] < top + h + 6)
    assert not inside.any() and (handles[:, 1] < 340).all()
    # the legend itself is drawn: its box is mostly white, unlike the gradient behind it
    assert (box.min(axis=-1) > 235).mean() > 0.5


def test_contact_sheet_labels_say_what_each_preset_sets():
    assert preset_summary("terrain", "ridged") == "algorithm=ridged, height=0.45"
    assert preset_summary("curve", "construction") == "defaults"
    assert preset_summary("curve", "piecewise").startswith("kind=piecewise, points=10 points")
    tiles = [("a: b", "x=1", np.zeros((64, 64, 3), np.uint8))] * 3
    sheet = np.asarray(contact_sheet(tiles, columns=3))
    label = sheet[64:, :64]
    assert (label.min(axis=-1) < 128).sum() > 30  # both lines of text are drawn under the tile


def test_a_thumbnail_has_no_legend_and_keeps_its_room(offscreen):
    """Below about 2.5x the legend's size the view leaves it out, and frames the curve in the
    whole view (no room kept for a legend that is not drawn)."""
    mesh = offscreen.build(Settings.default("curve"))
    try:
        big, small = (0, 0, 400, 400), (0, 0, 200, 200)
        assert legend_viewport(big, mesh.legend_size) is not None
        assert legend_viewport(small, mesh.legend_size) is None
        cam = Settings.default("curve").camera
        top = lambda view: View2D.of_mesh(cam, mesh, view).to_window(np.array([[0.1, 1.1]]))[0, 1] / view[3]  # noqa: E731
        assert top(small) < 0.3 and top(big) > top(small) + 0.1  # the top control point, as a fraction of the view's height
    finally:
        mesh.release()
