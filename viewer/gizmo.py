"""The selected scene-graph node's translate / rotate / scale gizmo in the 3D view (ImGuizmo, from
imgui-bundle), drawn over the picture in the window only (screenshots show the scene alone).

The gizmo moves the node's world matrix W; the node's new local transform is
parent_world⁻¹ · W, written as the node's entry of `scenegraph.edits` like the panel's fields,
so a gizmo edit is a setting like any other (saved with a screenshot, undone in the panel).
While the pointer is over the gizmo or drags it, the view does not orbit.
"""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui
from imgui_bundle import imguizmo

from geometry.scene_graph.transform import decompose
from viewer.actions import Action, ActionKind
from viewer.node_edits import quaternion_euler, set_edit
from viewer.renderer import Renderer

G = imguizmo.im_guizmo
OPERATIONS = {"translate": G.OPERATION.translate, "rotate": G.OPERATION.rotate, "scale": G.OPERATION.scale}


def _column_major(m: np.ndarray) -> G.Matrix16:
    """A column-convention 4x4 as ImGuizmo reads it (16 floats, column-major)."""
    return G.Matrix16(np.asarray(m, np.float64).T.reshape(-1).tolist())


def local_from_world(world: np.ndarray, parent_world: np.ndarray) -> tuple:
    """(translation, XYZ Euler degrees, scale) of the local transform that puts a node whose
    parent is at `parent_world` at `world`."""
    trs = decompose(np.linalg.solve(np.asarray(parent_world, np.float64), np.asarray(world, np.float64)))
    return tuple(trs.translation), quaternion_euler(trs.rotation), tuple(trs.scale)


class NodeGizmo:
    def __init__(self, app):
        self.app = app
        self.operation = "translate"  # the panel's choice (TreePanel)
        self._shown = False  # drawn in the last frame: only then can the pointer be on it

    def captures_mouse(self) -> bool:
        """The pointer is on the gizmo (or drags it): a press there is the gizmo's, not an orbit."""
        return self._shown and (G.is_over() or G.is_using())

    def draw(self) -> list[Action]:
        """Call between imgui.new_frame() and imgui.render(): the gizmo of the selected node, if
        any, and the edit it makes this frame."""
        app = self.app
        mesh = app.mesh
        tree = mesh.tree if mesh is not None else None
        selected = tree.get("selected") if tree else None
        params = app.session.settings.params
        self._shown = selected is not None and hasattr(params, "edits") and self.operation in OPERATIONS
        if not self._shown:
            return []
        G.begin_frame()
        left, _, w, h = app.view_viewport()
        scale = app._scale()
        G.set_drawlist(imgui.get_background_draw_list())  # under the panel, over the picture
        G.set_rect(left / scale, 0.0, w / scale, h / scale)
        settings = app.session.settings
        view, proj = Renderer.matrices(mesh, settings.display, settings.camera, (0, 0, w, h))
        # pyrr's row-vector matrices, read row by row, are the column-major arrays ImGuizmo takes
        world = _column_major(selected["world"])
        changed = G.manipulate(G.Matrix16(view.astype(np.float64).reshape(-1).tolist()),
                               G.Matrix16(proj.astype(np.float64).reshape(-1).tolist()),
                               OPERATIONS[self.operation], G.MODE.local, world)
        if not changed:
            return []
        new_world = np.asarray(world.values, np.float64).reshape(4, 4).T
        t, r, s = local_from_world(new_world, selected["parent_world"])
        return [Action(ActionKind.SET, settings.scene, "edits", set_edit(params.edits, selected["path"], t, r, s))]
