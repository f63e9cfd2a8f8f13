"""Camera gestures (pure) and the window's progressive 3D view (single-sampled while moving)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from imagecompare import compare
from viewer import orbit
from viewer.offscreen import RenderTarget
from viewer.progressive import REFINE_AFTER_S, ProgressiveView
from viewer.settings import CameraParams, Settings


def test_orbit_turns_and_clamps():
    cam = CameraParams(azimuth=170.0, elevation=80.0)
    moved = orbit.orbit(cam, dx=-50, dy=100)
    assert moved.azimuth == pytest.approx(170.0 + 50 * orbit.DEGREES_PER_PIXEL - 360.0)  # wraps into [-180, 180)
    assert moved.elevation == 89.0  # clamped to the declared range


def test_pan_moves_target_against_the_drag_and_scales_with_distance():
    cam = CameraParams()
    right = orbit.pan(cam, dx=100, dy=0, view_height=600)
    down = orbit.pan(cam, dx=0, dy=100, view_height=600)
    assert right.pan_x < 0 and right.pan_y == 0
    assert down.pan_y > 0
    far = orbit.pan(dataclasses.replace(cam, distance=2.0), dx=100, dy=0, view_height=600)
    assert far.pan_x == pytest.approx(2 * right.pan_x)


def test_zoom_and_reframe():
    cam = CameraParams()
    closer = orbit.zoom(cam, 3)
    assert closer.distance == pytest.approx(orbit.ZOOM_PER_STEP**3)
    assert orbit.zoom(cam, -1000).distance == 20.0  # clamped
    assert orbit.reframe(dataclasses.replace(closer, pan_x=1.0, azimuth=12.0)) == dataclasses.replace(cam, azimuth=12.0)


@pytest.fixture
def view(offscreen):
    v = ProgressiveView(offscreen.ctx, offscreen.renderer)
    yield v
    v.release()


def test_progressive_passes(offscreen, view):
    settings = Settings.default("sphere").with_values("render", width=96, height=96, samples=4)
    mesh = offscreen.build(settings)
    screen = RenderTarget(offscreen.ctx, (96, 96), 0)
    try:
        def draw(s, now):
            view.draw(screen.fbo, mesh, s.display, s.camera, (0, 0, 96, 96), 4, now)
            return view.last_pass, screen.read().copy()

        p0, fast = draw(settings, 0.0)
        p1, _ = draw(settings, REFINE_AFTER_S / 2)
        p2, refined = draw(settings, REFINE_AFTER_S + 0.01)
        p3, cached = draw(settings, REFINE_AFTER_S + 0.5)
        moved = settings.with_values("camera", azimuth=0.0)
        p4, _ = draw(moved, REFINE_AFTER_S + 0.6)
        assert [p0, p1, p2, p3, p4] == ["fast", "fast", "refine", "cached", "fast"]
        # the refined image is exactly what `tessera render` gives; the fast one is its single-sampled twin
        reference = offscreen.draw(mesh, settings)
        aliased = offscreen.draw(mesh, settings.with_values("render", samples=0))
        assert np.array_equal(refined, reference) and np.array_equal(cached, reference)
        assert np.array_equal(fast, aliased)
        assert not np.array_equal(fast, refined) and compare(fast, refined).fraction < 0.05
    finally:
        screen.release()
        mesh.release()
