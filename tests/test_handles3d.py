"""Dragging points in the 3D view (viewer/handles3d.py): picking the handle under the pointer and
moving it on the plane that faces the camera."""

from __future__ import annotations

import numpy as np

from viewer import camera
from viewer.handles3d import drag_to, pick, project
from viewer.settings import CameraParams

SIZE = (640, 480)


def _matrices(azimuth=30.0, elevation=20.0):
    cam = CameraParams(azimuth=azimuth, elevation=elevation)
    view, proj = camera.matrices(cam, np.zeros(3), 1.0, SIZE[0] / SIZE[1])
    return view.astype(np.float64), proj.astype(np.float64)


def test_a_handle_dragged_to_where_it_is_stays_put_and_moves_with_the_pointer():
    view, proj = _matrices()
    rng = np.random.default_rng(1)
    for anchor in rng.uniform(-0.5, 0.5, (20, 3)):
        x, y, _ = project(anchor[None], view, proj, SIZE)[0]
        assert np.allclose(drag_to(anchor, view, proj, SIZE, x, y), anchor, atol=1e-9)
        moved = drag_to(anchor, view, proj, SIZE, x + 25, y - 10)
        mx, my, _ = project(moved[None], view, proj, SIZE)[0]
        assert np.allclose([mx, my], [x + 25, y - 10], atol=1e-6)  # it lands under the pointer
        depth = lambda p: (np.append(p, 1.0) @ view)[2]  # noqa: E731 (view-space z)
        assert abs(depth(moved) - depth(anchor)) < 1e-6  # on the plane facing the camera (float32 matrices)


def test_pick_finds_the_nearest_handle_within_the_radius_and_none_far_away():
    view, proj = _matrices(azimuth=120.0)
    points = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.5, 0.3]])
    s = project(points, view, proj, SIZE)
    for k in range(3):
        assert pick(points, view, proj, SIZE, s[k, 0] + 2, s[k, 1] - 2, 8.0) == k
    far = s[:, :2].max(axis=0) + 200
    assert pick(points, view, proj, SIZE, far[0], far[1], 8.0) is None
    assert pick(np.zeros((0, 3)), view, proj, SIZE, 0, 0, 8.0) is None
