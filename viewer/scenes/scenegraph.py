"""The `scenegraph` scene: the course's scene-graph slides live. A tree of named nodes with local
transforms (geometry/scene_graph/), each shared mesh drawn once per node with instanced rendering
(or the whole graph as one world-space mesh), culled every frame against the view frustum by the
hierarchical boxes (viewer/scene_graph_draw.py); the bounds as an overlay coloured by depth, a
selected node with its path, local and world matrices and bounds (viewer/scene_graph_overlays.py);
its local translation, rotation and scale edited through `scenegraph.edits`; glTF 2.0 files.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from geometry.errors import GeometryError
from geometry.scene_graph import EXAMPLES, SceneGraph, Transform, example
from geometry.scene_graph.bounds import node_boxes, subtree_boxes
from geometry.scene_graph.examples import TREE_DETAILS
from geometry.scene_graph.transform import decompose
from viewer.errors import SettingsError
from viewer.node_edits import KEY as EDITS_KEY
from viewer.node_edits import euler_quaternion, parse_edits
from viewer.params import Not, Numbers, param
from viewer.scene_graph_draw import world_geometry
from viewer.scene_graph_overlays import SELECTED_COLOR, bounds_lines, box_corners, node_info, selected_lines, tree_rows
from viewer.scenes.base import Scene, SceneGeometry

BOUNDS = ("none", "boxes", "spheres")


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
                        help="Solar system: years (the earth orbits once a year); the panel's play button moves it",
                        visible_when={"example": "solar"})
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
    tree_detail: str = param("full", choices=TREE_DETAILS, label="tree meshes",
                             help="Forest: the shared tree meshes, full (40 triangles a tree), coarse (16) or coarsest (8); "
                                  "the window draws coarse ones while the view moves and its frames are slow",
                             visible_when={"example": "forest"})
    tree_fraction: float = param(1.0, min=0.05, max=1.0, step=0.05, label="trees drawn",
                                 help="Forest, instanced: the share of the trees drawn, spread evenly over the "
                                      "forest; the window draws half while the view moves and frames are slow",
                                 visible_when={"example": "forest", "instancing": True})
    bounds: str = param("none", choices=BOUNDS,
                        help="Each subtree's bounding box (or sphere), the smallest enclosing its children's, "
                             "coloured by depth")
    exact_bounds: bool = param(False, help="Boxes around every transformed vertex, not the meshes' 8 box corners")
    culling: bool = param(True, help="Skip the subtrees whose box lies outside the view frustum")
    instancing: bool = param(True, help="Draw each shared mesh once per node with instanced rendering "
                                        "(off: one world-space mesh, which normal vectors and colouring by a "
                                        "quantity need)")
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
        graph = _forest(p.trees, p.tree_detail)
    return graph, [], p.example


@lru_cache(maxsize=2)
def _forest(trees: int, detail: str) -> SceneGraph:
    return example("forest", trees=trees, detail=detail)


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


FRAME_NODES = 2000  # up to this many mesh nodes, the camera frames each node's box; beyond, the whole box


def frame_points(graph: SceneGraph) -> np.ndarray | None:
    """What the camera frames, drawn instanced or not alike: the corners of every mesh node's
    world box (close around the table's legs and lamp), or of the whole graph's box for large
    graphs (the forest: a square anyway)."""
    lo, hi = node_boxes(graph)
    ok = np.isfinite(lo).all(axis=1)
    if not ok.any():
        return None
    if ok.sum() > FRAME_NODES:
        lo, hi = subtree_boxes(graph)
        lo, hi, ok = lo[:1], hi[:1], np.ones(1, bool)
    return box_corners(lo[ok], hi[ok]).reshape(-1, 3)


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

    @staticmethod
    def picked(p: SceneGraphParams, fields: dict) -> SceneGraphParams:
        """A click on a node selects it, as its row in the panel's tree does."""
        node = fields.get("node")
        return dataclasses.replace(p, node=node) if node and node != p.node else p

    def build(self, p: SceneGraphParams) -> SceneGeometry:
        graph, warnings, name = base_graph(p)
        graph = editable(graph, p)
        if p.file:  # before the edits: an edit of WORLD itself wins
            graph.set_local(0, Transform.from_axis_angle((1, 0, 0), 90.0 if p.up == "y" else 0.0))
        edited = apply_edits(graph, p.edits)
        selected = selected_node(graph, p.node)
        geometry = world_geometry(graph, name, p.instancing, p.culling, selected, SELECTED_COLOR)
        n_mesh = sum(len(nodes) for nodes in graph.mesh_instances().values())
        geometry.info.update({
            "nodes": f"{graph.n_nodes:,} ({n_mesh:,} with a mesh, {len(graph.meshes)} distinct meshes)",
            "triangles in the world": f"{graph.n_triangles():,}",
            "drawing": (f"instanced: {len(geometry.draws)} meshes, each drawn once per node" if p.instancing
                        else "one world-space mesh")})
        if p.example == "forest" and not p.file and p.tree_fraction < 1.0 and geometry.instances is not None:
            geometry.instances.fraction = p.tree_fraction  # a spread share of the instances (viewer/instancing.py)
            geometry.info["trees drawn"] = f"{p.tree_fraction:.0%}, spread evenly"
        geometry.frame = frame_points(graph)
        if edited:
            geometry.info["edited"] = ", ".join(graph.path(i) for i in edited)
        if not p.file and p.example == "robot":  # the chain's point: where its end is in the world
            effector = graph.world(graph.find("effector"))[:3, 3]
            geometry.info["end effector (world)"] = "(" + ", ".join(f"{v:.4f}" for v in effector) + ")"
        if warnings:
            geometry.info["glTF"] = "; ".join(warnings)
        if p.bounds != "none":
            geometry.lines += bounds_lines(graph, p.bounds, p.exact_bounds)
        if selected is not None:
            geometry.info.update(node_info(graph, selected, p.exact_bounds))
            geometry.lines += selected_lines(graph, selected, p.exact_bounds)
        geometry.tree = tree_rows(graph, selected)
        if geometry.frame is not None and geometry.lines:  # the overlays are framed too
            geometry.frame = np.concatenate([geometry.frame, *(line.positions for line in geometry.lines)])
        return geometry
