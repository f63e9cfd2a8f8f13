"""What the scenegraph scene draws over its nodes and tells about them: each subtree's box or
sphere coloured by depth, the selected node's box, its path and matrices, and the rows of the
panel's tree."""

from __future__ import annotations

import numpy as np

from geometry.scene_graph import SceneGraph
from geometry.scene_graph.bounds import bounding_spheres, subtree_boxes
from geometry.scene_graph.transform import decompose
from viewer.node_edits import quaternion_euler
from viewer.scenes.base import Lines

# subtree boxes by depth, from the root's colour to the leaves' (interpolated for deeper trees)
DEPTH_COLORS = ((0.10, 0.10, 0.45), (0.20, 0.35, 0.75), (0.15, 0.60, 0.70), (0.35, 0.70, 0.35),
                (0.85, 0.65, 0.15), (0.85, 0.35, 0.15), (0.70, 0.15, 0.45))
SELECTED_COLOR = (1.0, 0.55, 0.0)
TREE_ROWS = 400  # nodes the panel's tree lists (a forest has 30,000; the rest are summarized)


_BOX_EDGES = np.array([(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)])


def box_segments(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(12 K * 2, 3) endpoints of the edges of K axis-aligned boxes, for a "lines" overlay."""
    return box_corners(lo, hi)[:, _BOX_EDGES].reshape(-1, 3)


def box_corners(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(K, 8, 3) the corners of K axis-aligned boxes, corner c at (bit 2, bit 1, bit 0) of c."""
    bits = np.array([[(c >> 2) & 1, (c >> 1) & 1, c & 1] for c in range(8)], bool)  # (8, 3)
    return np.where(bits[None], hi[:, None, :], lo[:, None, :])  # (K, 8, 3)


def _circles(center: np.ndarray, radius: np.ndarray, segments: int = 24) -> np.ndarray:
    """Three great circles of each sphere, as "lines" endpoints."""
    t = np.linspace(0, 2 * np.pi, segments + 1)
    c, s = np.cos(t), np.sin(t)
    rings = [np.stack([c, s, 0 * t], 1), np.stack([c, 0 * t, s], 1), np.stack([0 * t, c, s], 1)]
    out = []
    for ring in rings:
        pts = center[:, None, :] + radius[:, None, None] * ring[None]  # (K, S+1, 3)
        out.append(np.stack([pts[:, :-1], pts[:, 1:]], axis=2).reshape(-1, 3))
    return np.concatenate(out)


def depth_color(d: int, deepest: int) -> tuple[float, float, float]:
    """Depth d of 0..deepest along the DEPTH_COLORS ramp (the root's end to the leaves')."""
    ramp = np.asarray(DEPTH_COLORS)
    t = d / max(deepest, 1) * (len(ramp) - 1)
    k = min(int(t), len(ramp) - 2)
    return tuple(float(c) for c in ramp[k] + (ramp[k + 1] - ramp[k]) * (t - k))


def bounds_lines(graph: SceneGraph, kind: str, exact: bool) -> list[Lines]:
    """Each subtree's box (or sphere), one overlay per depth so each has its colour in the legend."""
    depth = np.asarray(graph.depth)
    if kind == "boxes":
        lo, hi = subtree_boxes(graph, exact=exact)
        ok = np.isfinite(lo).all(axis=1) & np.isfinite(hi).all(axis=1)
    else:
        center, radius = bounding_spheres(graph, exact=exact)
        ok = np.isfinite(center).all(axis=1) & np.isfinite(radius) & (radius > 0)
    out = []
    levels = [d for d in range(int(depth.max(initial=0)) + 1) if (ok & (depth == d)).any()]
    for d in levels:
        rows = np.flatnonzero(ok & (depth == d))
        points = box_segments(lo[rows], hi[rows]) if kind == "boxes" else _circles(center[rows], radius[rows])
        # the legend names the ramp's two ends; the depths between take the colours between
        label = f"depth {d} {kind}" + (" (the root's)" if d == 0 else "") if d in (levels[0], levels[-1]) else ""
        out.append(Lines(points, mode="lines", color=depth_color(d, levels[-1]), width=1.2 if d else 1.8,
                         label=label, show_hidden=True))
    return out


def selected_lines(graph: SceneGraph, node: int, exact: bool) -> list[Lines]:
    lo, hi = subtree_boxes(graph, exact=exact)
    if not (np.isfinite(lo[node]).all() and np.isfinite(hi[node]).all()):
        return []
    return [Lines(box_segments(lo[node : node + 1], hi[node : node + 1]), mode="lines", color=SELECTED_COLOR,
                  width=2.5, label=f"selected: {graph.name(node)}")]


def _matrix_text(m: np.ndarray) -> str:
    return " | ".join(" ".join(f"{v:7.3f}" for v in row) for row in np.asarray(m)[:3])


def node_info(graph: SceneGraph, node: int, exact: bool) -> dict[str, str]:
    """The selected node: path, mesh, local TRS, local and world matrices (top 3 rows), bounds."""
    lo, hi = subtree_boxes(graph, exact=exact)
    info = {"selected": graph.path(node),
            "selected mesh": graph.mesh_of(node) or "none (a transform node)",
            "local t / r° / s": " / ".join(" ".join(f"{v:.4g}" for v in part) for part in local_trs(graph, node)),
            "local matrix": _matrix_text(graph.local_matrix(node)),
            "world matrix": _matrix_text(graph.world(node))}
    if np.isfinite(lo[node]).all():
        info["subtree box"] = ("(" + ", ".join(f"{v:.3g}" for v in lo[node]) + ") - ("
                               + ", ".join(f"{v:.3g}" for v in hi[node]) + ")")
    return info


def local_trs(graph: SceneGraph, node: int) -> tuple:
    """(translation, XYZ Euler degrees, scale) of a node's local transform, as the editor shows them."""
    local = graph.local(node)
    trs = local if local.is_trs else decompose(local.to_matrix())
    return tuple(trs.translation), quaternion_euler(trs.rotation), tuple(trs.scale)


def tree_rows(graph: SceneGraph, selected: int | None) -> dict:
    """The panel's tree: rows (depth, name, path, has children) depth first, at most
    TREE_ROWS of them (the selected node and its ancestors always in), how many were left out,
    and the selected node's path, local translation, rotation (XYZ degrees) and scale, and its
    and its parent's world matrices, for the editor and the gizmo."""
    order, position, _ = graph.preorder()
    keep = [*graph.ancestors(selected), selected] if selected is not None else []
    # the first TREE_ROWS in depth-first order and the way to the selection, in that order: a
    # forest's 30,000 nodes are never walked one by one in Python
    shown = np.union1d(np.arange(min(TREE_ROWS, len(order))), position[np.asarray(keep, np.int64)])
    rows = [(int(graph.depth[i]), graph.name(i), graph.path(i), bool(graph.children(i)))
            for i in (int(order[k]) for k in shown)]
    chosen = None
    if selected is not None:
        t, r, s = local_trs(graph, selected)
        parent = graph.parent(selected)
        chosen = {"path": graph.path(selected), "t": t, "r": r, "s": s, "world": graph.world(selected).copy(),
                  "parent_world": graph.world(parent).copy() if parent >= 0 else np.eye(4)}
    return {"rows": tuple(rows), "hidden": graph.n_nodes - len(rows), "selected": chosen}
