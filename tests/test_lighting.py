"""Lighting and framing that must hold whatever the goldens say: facets are told apart by their
shade, and a shape is framed by its bounding sphere (issue 11, item 2)."""

from __future__ import annotations

import itertools

import numpy as np

from viewer import camera
from viewer.scenes import get_scene
from viewer.settings import Settings

SIZE = 256
LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709


def render(offscreen, settings: Settings) -> np.ndarray:
    return offscreen.render(settings.with_values("render", width=SIZE, height=SIZE, samples=4))[0]


def project(settings: Settings, points: np.ndarray) -> np.ndarray:
    """Pixel (column, row from the top) of each world point, with the camera the renderer uses."""
    center, radius = get_scene(settings.scene)().build(settings.params).bounding_sphere()
    view, proj = camera.matrices(settings.camera, center, radius, 1.0)
    clip = np.c_[points, np.ones(len(points))] @ view.astype(np.float64) @ proj.astype(np.float64)
    ndc = clip[:, :2] / clip[:, 3:]
    return np.c_[(ndc[:, 0] + 1) / 2 * SIZE, (1 - ndc[:, 1]) / 2 * SIZE]


def silhouette(offscreen, settings: Settings) -> np.ndarray:
    """Pixels the shape covers: those that do not change with the background color."""
    white = render(offscreen, settings.with_values("display", background="white"))
    black = render(offscreen, settings.with_values("display", background="black"))
    return (white == black).all(axis=2)


def test_the_three_visible_faces_of_the_default_cube_differ_in_luminance(offscreen):
    s = Settings.default("shapes")
    assert s.params.shape == "cube" and s.params.normals == "facet"
    eye, _ = camera.eye_and_target(s.camera, np.zeros(3), 1.0)
    normals = np.vstack([np.eye(3), -np.eye(3)])
    visible = normals[(normals @ eye) > 0.5]  # face centres at n / 2 for the unit cube
    assert len(visible) == 3
    image = render(offscreen, s)
    luminance = []
    for col, row in project(s, visible / 2).round().astype(int):
        patch = image[row - 3 : row + 4, col - 3 : col + 4].reshape(-1, 3).astype(np.float64)
        assert np.ptp(patch, axis=0).max() <= 2, "a face of the facet-shaded cube is not one flat shade"
        luminance.append(float(np.median(patch @ LUMA)))
    for a, b in itertools.combinations(luminance, 2):
        assert abs(a - b) >= 20, f"visible faces' luminance {luminance} (of 255): two differ by less than 20"
    assert max(luminance) < 235 and min(luminance) > 40, f"{luminance}: a face is blown out or black"


def test_the_tetrahedron_is_framed_in_the_centre_of_the_picture(offscreen):
    mask = silhouette(offscreen, Settings.preset("shapes", "tetrahedron"))
    rows, cols = np.nonzero(mask)
    centroid = np.array([cols.mean(), rows.mean()]) / SIZE
    assert np.abs(centroid - 0.5).max() < 0.06, f"silhouette centroid at {centroid} of the image"
    assert mask.mean() > 0.15, f"the tetrahedron covers only {mask.mean():.1%} of the image"
