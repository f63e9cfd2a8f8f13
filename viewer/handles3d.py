"""Points dragged in the 3D view (an FFD lattice's control points, an ARAP handle): the handle
nearest the pointer on screen, and where the pointer puts it — on the plane through the handle
that faces the camera, so a drag moves it parallel to the screen, as in every 3D editor.

Matrices are the renderer's row-vector (view, proj) (Renderer.matrices); window points are
pixels from the top left of the view.
"""

from __future__ import annotations

import numpy as np


def project(points: np.ndarray, view: np.ndarray, proj: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(K, 3) world points -> (K, 3): x, y pixels from the top left, and clip w (> 0 in front)."""
    h = np.column_stack([np.asarray(points, np.float64).reshape(-1, 3), np.ones(len(points))])
    clip = h @ (np.asarray(view, np.float64) @ np.asarray(proj, np.float64))
    w = clip[:, 3]
    safe = np.where(np.abs(w) > 1e-12, w, 1e-12)
    x = (clip[:, 0] / safe + 1) / 2 * size[0]
    y = (1 - clip[:, 1] / safe) / 2 * size[1]
    return np.column_stack([x, y, w])


def pick(points: np.ndarray, view, proj, size, x: float, y: float, radius: float) -> int | None:
    """The handle whose projection is nearest (x, y) within `radius` pixels, in front of the
    camera; the nearest to the camera when several are as close."""
    if not len(points):
        return None
    s = project(points, view, proj, size)
    d = np.hypot(s[:, 0] - x, s[:, 1] - y)
    d[s[:, 2] <= 0] = np.inf  # behind the eye
    best = int(np.argmin(d + 1e-9 * s[:, 2]))
    return best if d[best] <= radius else None


def drag_to(anchor, view, proj, size, x: float, y: float) -> np.ndarray:
    """Where the pointer at (x, y) puts a handle that was at `anchor`: the point under it on the
    plane through the anchor facing the camera (normal along the view direction)."""
    vp = np.asarray(view, np.float64) @ np.asarray(proj, np.float64)
    inv = np.linalg.inv(vp)
    ndc = np.array([2 * x / size[0] - 1, 1 - 2 * y / size[1]])
    near = np.array([ndc[0], ndc[1], -1.0, 1.0]) @ inv
    far = np.array([ndc[0], ndc[1], 1.0, 1.0]) @ inv
    near, far = near[:3] / near[3], far[:3] / far[3]
    direction = far - near
    # the camera looks down -z of the view space: that axis in world space is the plane normal
    normal = np.linalg.inv(np.asarray(view, np.float64))[2, :3]
    anchor = np.asarray(anchor, np.float64)
    denom = direction @ normal
    if abs(denom) < 1e-12:
        return anchor
    t = ((anchor - near) @ normal) / denom
    return near + t * direction


class WindowHandles:
    """The window's side: a press on a handle of the scene on screen (Scene.handles3d) starts a
    drag of it, and each drag event moves it (Scene.move_handle3d, an edit of the settings)."""

    def __init__(self, app, radius: float = 9.0):
        self.app, self.radius = app, radius
        self._anchor: np.ndarray | None = None

    def _matrices(self):
        from viewer.renderer import Renderer

        app = self.app
        settings = app.session.settings
        left, _, w, h = app.view_viewport()
        view, proj = Renderer.matrices(app.mesh, settings.display, settings.camera, (0, 0, w, h))
        return view, proj, (w, h), left, app._scale()

    def pick(self, x: float, y: float) -> int | None:
        """The 3D handle under window point (x, y), if the scene has any."""
        from viewer.scenes import SCENES

        app = self.app
        if app.mesh is None or app.mesh.view_2d:
            return None
        points = SCENES[app.session.settings.scene].handles3d(app.session.settings.params)
        if not len(points):
            return None
        view, proj, size, left, scale = self._matrices()
        index = pick(points, view, proj, size, x * scale - left, y * scale, self.radius * scale)
        self._anchor = None if index is None else np.asarray(points[index], np.float64)
        return index

    def drag(self, index: int, x: float, y: float) -> None:
        if self._anchor is None:
            return
        from viewer.scenes import SCENES

        app = self.app
        view, proj, size, left, scale = self._matrices()
        target = drag_to(self._anchor, view, proj, size, x * scale - left, y * scale)
        scene = SCENES[app.session.settings.scene]
        app.session.edit_scene(lambda p: scene.move_handle3d(p, index, tuple(float(v) for v in target)))
