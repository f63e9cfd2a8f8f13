"""The `scenegraph` scene: the course's scene-graph slides live. A tree of named nodes with local
transforms (geometry/scene_graph/), drawn as one world-space mesh whose subtrees are contiguous
runs of triangles, so that the hierarchical view-frustum cull of each frame draws a few index
ranges; hierarchical bounds as an overlay coloured by depth; a selected node with its path,
local and world matrices and bounds; its local translation, rotation and scale edited through
`scenegraph.edits`; glTF 2.0 scenes from a file.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.scene_graph import EXAMPLES, SceneGraph, Transform, example
from geometry.scene_graph.bounds import bounding_spheres, subtree_boxes
from geometry.scene_graph.culling import cull, frustum_planes
from geometry.scene_graph.flatten import Flattened, face_runs, flatten
from geometry.scene_graph.transform import decompose
from viewer.errors import SettingsError
from viewer.node_edits import KEY as EDITS_KEY
from viewer.node_edits import euler_quaternion, parse_edits, quaternion_euler
from viewer.params import Not, Numbers, param
from viewer.scenes.base import Draw, Lines, Scene, SceneGeometry, Source

BOUNDS = ("none", "boxes", "spheres")
# subtree boxes by depth, from the root's colour to the leaves' (interpolated for deeper trees)
DEPTH_COLORS = ((0.10, 0.10, 0.45), (0.20, 0.35, 0.75), (0.15, 0.60, 0.70), (0.35, 0.70, 0.35),
                (0.85, 0.65, 0.15), (0.85, 0.35, 0.15), (0.70, 0.15, 0.45))
SELECTED_COLOR = (1.0, 0.55, 0.0)
SELECTED_TINT = 0.45  # how far the selected subtree's colour moves toward SELECTED_COLOR
TREE_ROWS = 400  # nodes the panel's tree lists (a forest has 20,000; the rest are summarized)


@dataclass(frozen=True)
class SceneGraphParams:
    example: str = param("table", choices=EXAMPLES,
                         help="The course's table with a lamp, a solar system, a robot arm, or a forest of "
                              "10,000 instanced trees")
    file: str = param("", path=True, help="A glTF 2.0 scene (.gltf or .glb) to show instead of the example")
    up: str = param("y", choices=("y", "z"), label="file's up axis",
                    help="glTF scenes are y-up (the format says so); the view is z-up, so WORLD turns them 90° about x",
                    visible_when={"file": Not("")})
    time: float = param(0.0, min=0.0, max=100.0, step=0.05,
                        help="Solar system: days of orbits and spins", visible_when={"example": "solar"})
    lamp_base: float = param(-70.0, min=-180.0, max=180.0, step=1.0, label="lamp base °",
                             help="Table: the lamp's turn about its base", visible_when={"example": "table"})
    lamp_arm: float = param(-35.0, min=-90.0, max=90.0, step=1.0, label="lamp arm °",
                            help="Table: the lamp arm's joint angle", visible_when={"example": "table"})
    lamp_head: float = param(60.0, min=-120.0, max=120.0, step=1.0, label="lamp head °",
                             help="Table: the lamp head's joint angle", visible_when={"example": "table"})
    joints: Numbers = param((30.0, -40.0, 55.0, 25.0), min=-180.0, max=180.0, length=(1, 8),
                            help="Robot: the joint angles, base first (degrees)", visible_when={"example": "robot"})
    trees: int = param(10000, min=1, max=40000, step=100, help="Forest: the number of trees (instances)",
                       visible_when={"example": "forest"})
    bounds: str = param("none", choices=BOUNDS,
                        help="Each subtree's bounding box (or sphere), the smallest enclosing its children's, "
                             "coloured by depth")
    exact_bounds: bool = param(False, help="Boxes around every transformed vertex, not the meshes' 8 box corners")
    culling: bool = param(True, help="Skip the subtrees whose box lies outside the view frustum")
    node: str = param("", help="The selected node: its path (WORLD/...) or a unique name; a click in the view "
                               "with picking on (P) or a row of the tree selects one")
    edits: str = param("", help="Local transforms set by hand: 'node: t=x,y,z r=x,y,z s=k; ...' "
                                "(r: degrees about x, then y, then z)")


@lru_cache(maxsize=4)
def _loaded(path: str, stamp: float):
    from geometry.scene_graph.gltf import load_gltf

    return load_gltf(path)


def base_graph(p: SceneGraphParams) -> tuple[SceneGraph, list[str], str]:
    """(the graph of the example or file, warnings, its name). The file's and the forest's
    graphs are cached: copy one before editing it (`editable`)."""
    if p.file:
        path = Path(p.file).expanduser()
        if not path.is_file():
            raise SettingsError(f"scenegraph.file: {path} is not a file; give a .gltf or .glb file")
        graph, warnings = _loaded(str(path), path.stat().st_mtime)
        return graph, list(warnings), path.stem
    if p.example == "table":
        graph = example("table", lamp_base=p.lamp_base, lamp_arm=p.lamp_arm, lamp_head=p.lamp_head)
    elif p.example == "solar":
        graph = example("solar", time=p.time)
    elif p.example == "robot":
        graph = example("robot", joints=tuple(p.joints))
    else:
        graph = _forest(p.trees)
    return graph, [], p.example


@lru_cache(maxsize=2)
def _forest(trees: int) -> SceneGraph:
    return example("forest", trees=trees)


def editable(graph: SceneGraph, p: SceneGraphParams) -> SceneGraph:
    """`graph`, or a copy of it where it is a cached one and `p` edits it (meshes shared)."""
    if not p.edits.strip() or not (p.file or p.example == "forest"):
        return graph
    import copy

    return copy.deepcopy(graph, memo={id(m): m for m in graph.meshes.values()})


def apply_edits(graph: SceneGraph, text: str) -> list[int]:
    """Set the local TRS of each node `text` names; the edited nodes."""
    edited = []
    for edit in parse_edits(text):
        try:
            i = graph.find(edit.node)
        except GeometryError as exc:
            raise SettingsError(f"{EDITS_KEY}: {exc}") from None
        local = graph.local(i)
        trs = local if local.is_trs else decompose(local.to_matrix())
        graph.set_local(i, Transform(
            translation=edit.translation if edit.translation is not None else trs.translation,
            rotation=tuple(euler_quaternion(edit.rotation)) if edit.rotation is not None else trs.rotation,
            scale=edit.scale if edit.scale is not None else trs.scale))
        edited.append(i)
    return edited


def selected_node(graph: SceneGraph, node: str) -> int | None:
    if not node:
        return None
    try:
        return graph.find(node)
    except GeometryError as exc:
        raise SettingsError(f"scenegraph.node: {exc}") from None


class SceneGraphScene(Scene):
    name = "scenegraph"
    title = "Scene graphs: named paths, world transforms, hierarchical bounds, culling, picking"
    Params = SceneGraphParams
    presets = {
        "table": {},
        "table-bounds": {"scenegraph": {"bounds": "boxes"}},
        "table-selected": {"scenegraph": {"node": "lampArm"}},
        # the arm bent by hand (scenegraph.edits): its subtree, the head, follows it
        "table-edited": {"scenegraph": {"node": "lampArm", "edits": "lampArm: t=0,0,0.03 r=0,-75,0"}},
        "solar": {"scenegraph": {"example": "solar", "time": 3.5}},
        "robot": {"scenegraph": {"example": "robot"}},
        "forest": {"scenegraph": {"example": "forest"}},
        # from among the trees: most of the forest is behind or beside the camera, and culled
        "forest-inside": {"scenegraph": {"example": "forest"}, "camera": {"elevation": 14.0, "distance": 0.3}},
        "forest-bounds": {"scenegraph": {"example": "forest", "trees": 400, "bounds": "boxes"}},
    }

    # a view from inside the forest runs off every side of the picture: that is its point
    unframed_presets = ("forest-inside",)

    def build(self, p: SceneGraphParams) -> SceneGeometry:
        graph, warnings, name = base_graph(p)
        graph = editable(graph, p)
        if p.file:  # before the edits: an edit of WORLD itself wins
            graph.set_local(0, Transform.from_axis_angle((1, 0, 0), 90.0 if p.up == "y" else 0.0))
        edited = apply_edits(graph, p.edits)
        selected = selected_node(graph, p.node)
        world = graph.world_all()
        flat = flatten(graph, world)
        colors = flat.colors
        if selected is not None:
            verts = np.isin(flat.vertex_node, graph.subtree(selected))
            colors = colors.copy()
            colors[verts] = colors[verts] * (1 - SELECTED_TINT) + np.asarray(SELECTED_COLOR) * SELECTED_TINT
        info = {"nodes": f"{graph.n_nodes:,} ({len(flat.mesh_nodes):,} with a mesh, {len(graph.meshes)} distinct "
                         f"meshes: instancing)",
                "triangles in the world": f"{len(flat.faces):,}"}
        if edited:
            info["edited"] = ", ".join(graph.path(i) for i in edited)
        for w in warnings:
            info.setdefault("glTF", w)
        geometry = SceneGeometry(flat.positions, flat.normals, [Draw("triangles", flat.faces)], colors=colors,
                                 info=info, source=Source(TriMesh(flat.positions, flat.faces), name=name,
                                                          origin=_origin(graph, flat), fields=_fields(graph, flat),
                                                          ray=_ray(graph)))
        if p.bounds != "none":
            geometry.lines += bounds_lines(graph, p.bounds, p.exact_bounds)
        if selected is not None:
            geometry.info.update(node_info(graph, selected, p.exact_bounds))
            geometry.lines += selected_lines(graph, selected, p.exact_bounds)
        if p.culling:
            geometry.cull = _culler(graph, flat)
        geometry.tree = tree_rows(graph, selected)
        if len(warnings) > 1:
            geometry.info["glTF warnings"] = "; ".join(warnings)
        return geometry


def _origin(graph: SceneGraph, flat: Flattened):
    """(kind, index) of the world mesh -> the node it belongs to (what a pick shows)."""
    def origin(kind: str, index: int) -> str | None:
        if kind == "face" and 0 <= index < len(flat.face_node):
            node = int(flat.face_node[index])
            return f"node {graph.path(node)}, face {int(flat.local_face[index])} of mesh {graph.mesh_of(node)!r}"
        if kind == "vertex" and 0 <= index < len(flat.vertex_node):
            node = int(flat.vertex_node[index])
            return f"node {graph.path(node)}, vertex {int(flat.local_vertex[index])} of mesh {graph.mesh_of(node)!r}"
        return None  # an edge lies in one node too, but a pick names its faces

    return origin


def _fields(graph: SceneGraph, flat: Flattened):
    """(kind, index) -> the picked element's node path and its index in the node's own mesh."""
    def fields(kind: str, index: int) -> dict:
        if kind == "face" and 0 <= index < len(flat.face_node):
            return {"node": graph.path(int(flat.face_node[index])), "node_face": int(flat.local_face[index])}
        if kind == "vertex" and 0 <= index < len(flat.vertex_node):
            return {"node": graph.path(int(flat.vertex_node[index])), "node_vertex": int(flat.local_vertex[index])}
        return {}

    return fields


def _ray(graph: SceneGraph):
    """The exact CPU pick through the hierarchy (boxes, then Möller–Trumbore on the candidates)."""
    def ray(origin: np.ndarray, direction: np.ndarray) -> dict:
        from geometry.scene_graph.raypick import ray_pick

        hit = ray_pick(graph, origin, direction)
        if hit is None:
            return {"node": None}
        return {"node": hit.path, "face": int(hit.face), "t": round(float(hit.t), 6),
                "position": [round(float(v), 6) for v in hit.position]}

    return ray


def _culler(graph: SceneGraph, flat: Flattened):
    """view, proj (row-vector, as the renderer has them) -> (face runs (K, 2) [first, count),
    stats): the mesh nodes whose boxes meet the frustum, merged into runs of the world mesh."""
    def run(view: np.ndarray, proj: np.ndarray):
        view_proj = (np.asarray(view, np.float64) @ np.asarray(proj, np.float64)).T  # column convention
        result = cull(graph, frustum_planes(view_proj))
        visible = np.asarray(result.visible)[flat.mesh_nodes]
        runs = face_runs(visible, flat.face_start, flat.face_count)
        drawn = int(visible.sum())
        stats = {"nodes drawn / culled": f"{drawn:,} / {len(visible) - drawn:,} "
                                         f"({result.culled_subtrees:,} subtrees skipped, {result.tested:,} boxes tested)"}
        return runs, stats

    return run


_BOX_EDGES = np.array([(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)])


def box_segments(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(12 K * 2, 3) endpoints of the edges of K axis-aligned boxes, for a "lines" overlay."""
    return _corners(lo, hi)[:, _BOX_EDGES].reshape(-1, 3)


def _corners(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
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
    """The panel's tree: rows (depth, name, path, has children, selected) depth first, at most
    TREE_ROWS of them (the selected node and its ancestors always in), how many were left out,
    and the selected node's path, local translation, rotation (XYZ degrees) and scale, and its
    and its parent's world matrices, for the editor and the gizmo."""
    order = graph.preorder()[0]
    rows = []
    keep = set(graph.ancestors(selected)) | {selected} if selected is not None else set()
    for i in order:
        i = int(i)
        if len(rows) >= TREE_ROWS and i not in keep:
            continue
        rows.append((int(graph.depth[i]), graph.name(i), graph.path(i), bool(graph.children(i)), i == selected))
    chosen = None
    if selected is not None:
        t, r, s = local_trs(graph, selected)
        parent = graph.parent(selected)
        chosen = {"path": graph.path(selected), "t": t, "r": r, "s": s, "world": graph.world(selected).copy(),
                  "parent_world": graph.world(parent).copy() if parent >= 0 else np.eye(4)}
    return {"rows": tuple(rows), "hidden": graph.n_nodes - len(rows), "selected": chosen}
