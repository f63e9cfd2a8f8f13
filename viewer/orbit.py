"""Mouse gestures -> camera parameters: orbit, pan, zoom, re-frame (pure functions, no GL)."""

from __future__ import annotations

import dataclasses
import math

from viewer.camera import framing_distance
from viewer.params import spec_of
from viewer.settings import CameraParams

DEGREES_PER_PIXEL = 0.4
ZOOM_PER_STEP = 0.9


def _clamped(cam: CameraParams, **values) -> CameraParams:
    for key, value in values.items():
        spec = spec_of(CameraParams, key, "camera")
        values[key] = min(max(value, spec.min), spec.max)
    return dataclasses.replace(cam, **values)


def orbit(cam: CameraParams, dx: float, dy: float) -> CameraParams:
    """Left-drag: drag right turns the scene right (azimuth down), drag up tilts it towards you."""
    azimuth = (cam.azimuth - dx * DEGREES_PER_PIXEL + 180.0) % 360.0 - 180.0
    return _clamped(cam, azimuth=azimuth, elevation=cam.elevation + dy * DEGREES_PER_PIXEL)


def pan(cam: CameraParams, dx: float, dy: float, view_height: float) -> CameraParams:
    """Right/middle-drag: the point under the cursor (at the target's depth) follows the cursor."""
    distance_in_radii = framing_distance(cam, 1.0) * cam.distance
    radii_per_pixel = 2.0 * math.tan(math.radians(cam.fov) / 2) * distance_in_radii / max(view_height, 1.0)
    return _clamped(cam, pan_x=cam.pan_x - dx * radii_per_pixel, pan_y=cam.pan_y + dy * radii_per_pixel)


def zoom(cam: CameraParams, steps: float) -> CameraParams:
    """Wheel: each step up moves 10 % closer."""
    return _clamped(cam, distance=cam.distance * ZOOM_PER_STEP**steps)


def reframe(cam: CameraParams) -> CameraParams:
    """Double-click: centre the bounding sphere and fit it again, keeping the view direction."""
    return dataclasses.replace(cam, pan_x=0.0, pan_y=0.0, distance=1.0)
