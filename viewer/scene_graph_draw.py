"""The scenegraph scene's triangles: the graph as one world-space mesh (geometry/scene_graph/
flatten.py), culled per frame into runs of its triangles; or each shared mesh once, drawn once per
node with instanced rendering (viewer/instancing.py), culled per frame into the instances drawn.
Either way picks, the stats and `tessera export` see the same world mesh and face numbers."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from geometry.mesh import TriMesh
from geometry.meshcheck import mesh_stats
from geometry.scene_graph import SceneGraph
from geometry.scene_graph.culling import cull, frustum_planes
from geometry.scene_graph.flatten import Flattened, face_runs, flatten, layout
from viewer.scenes.base import Draw, Instances, SceneGeometry, Source

SELECTED_TINT = 0.45  # how far the selected subtree's colour moves toward SELECTED_COLOR


def _origin(graph: SceneGraph, world_mesh):
    """(kind, index) of the world mesh -> the node it belongs to (what a pick shows);
    world_mesh() is the flattened graph."""
    def origin(kind: str, index: int) -> str | None:
        flat = world_mesh()
        if kind == "face" and 0 <= index < len(flat.face_node):
            node = int(flat.face_node[index])
            return f"node {graph.path(node)}, face {int(flat.local_face[index])} of mesh {graph.mesh_of(node)!r}"
        if kind == "vertex" and 0 <= index < len(flat.vertex_node):
            node = int(flat.vertex_node[index])
            return f"node {graph.path(node)}, vertex {int(flat.local_vertex[index])} of mesh {graph.mesh_of(node)!r}"
        return None  # an edge lies in one node too, but a pick names its faces

    return origin


def _fields(graph: SceneGraph, world_mesh):
    """(kind, index) -> the picked element's node path and its index in the node's own mesh."""
    def fields(kind: str, index: int) -> dict:
        flat = world_mesh()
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


def _node_culler(graph: SceneGraph):
    """view, proj (row-vector, as the renderer has them) -> (visible (N,) mask of mesh nodes,
    stats): the hierarchical cull of geometry/scene_graph/culling.py."""
    def run(view: np.ndarray, proj: np.ndarray):
        view_proj = (np.asarray(view, np.float64) @ np.asarray(proj, np.float64)).T  # column convention
        result = cull(graph, frustum_planes(view_proj))
        n_mesh = sum(len(nodes) for nodes in graph.mesh_instances().values())
        drawn = result.drawn
        return np.asarray(result.visible, bool), {
            "nodes drawn / culled": f"{drawn:,} / {n_mesh - drawn:,} "
                                    f"({result.culled_subtrees:,} subtrees skipped, {result.tested:,} boxes tested)"}

    return run


def _culler(graph: SceneGraph, flat: Flattened):
    """The node cull as runs of the world mesh's faces (the flattened drawing)."""
    nodes = _node_culler(graph)

    def run(view: np.ndarray, proj: np.ndarray):
        visible, stats = nodes(view, proj)
        return face_runs(visible[flat.mesh_nodes], flat.face_start, flat.face_count), stats

    return run


def tinted(colors: np.ndarray, mask: np.ndarray, color) -> np.ndarray:
    """`colors` with the rows of `mask` moved SELECTED_TINT of the way to `color`."""
    out = np.array(colors, np.float64)
    out[mask] = out[mask] * (1 - SELECTED_TINT) + np.asarray(color) * SELECTED_TINT
    return out


def closed_surfaces(graph: SceneGraph, world: np.ndarray, blocks) -> bool:
    """Whether back faces can be skipped: every mesh drawn is closed and oriented outward (the
    mesh core's checks, once per distinct mesh) and no node mirrors it (det > 0), so a triangle
    facing away is always behind a front face of its own surface."""
    for b in blocks:
        mesh = graph.meshes[b.key]
        if not _outward_closed(mesh):
            return False
        if len(b.nodes) and not (np.linalg.det(world[b.nodes][:, :3, :3]) > 0).all():
            return False
    return True


_CLOSED: dict[int, tuple[TriMesh, bool]] = {}  # id -> (the mesh, kept so its id is not reused; verdict)


def _outward_closed(mesh: TriMesh) -> bool:
    hit = _CLOSED.get(id(mesh))
    if hit is None or hit[0] is not mesh:
        if len(_CLOSED) > 64:
            _CLOSED.clear()
        stats = mesh_stats(mesh)
        hit = _CLOSED[id(mesh)] = (mesh, stats.is_closed and stats.is_consistently_oriented and mesh.signed_volume() > 0)
    return hit[1]


def world_geometry(graph: SceneGraph, name: str, instancing: bool, culling: bool,
                   selected: int | None, selected_color) -> SceneGeometry:
    """The graph's triangles as a SceneGeometry, flattened or instanced (the selected node's
    subtree tinted), with the Source that picks, the stats and export see."""
    world = graph.world_all()
    blocks = layout(graph)
    subtree = np.zeros(graph.n_nodes, bool)
    if selected is not None:
        subtree[graph.subtree(selected)] = True
    lazy = lru_cache(maxsize=1)(lambda: flatten(graph, world, blocks))  # the world mesh, on first need
    if not instancing:
        flat = lazy()
        colors = tinted(flat.colors, subtree[flat.vertex_node], selected_color)
        geometry = SceneGeometry(flat.positions, flat.normals, [Draw("triangles", flat.faces)], colors=colors)
        geometry.cull = _culler(graph, flat) if culling else None
    else:
        node_colors = tinted(graph.colors(), subtree, selected_color)
        offsets = np.cumsum([0] + [len(b.positions) for b in blocks])
        geometry = SceneGeometry(
            np.concatenate([b.positions for b in blocks]) if blocks else np.zeros((0, 3)),
            np.concatenate([b.normals for b in blocks]) if blocks else np.zeros((0, 3)),
            [Draw("triangles", b.faces + o) for b, o in zip(blocks, offsets)])
        geometry.instances = Instances(
            models=[world[b.nodes] for b in blocks], colors=[node_colors[b.nodes] for b in blocks],
            nodes=[b.nodes for b in blocks],
            first_face=[b.first_face + len(b.faces) * np.arange(len(b.nodes)) for b in blocks],
            world_faces=lambda: lazy().faces, cull=_node_culler(graph) if culling else None)
    geometry.closed = closed_surfaces(graph, world, blocks)
    geometry.source = Source(lambda: TriMesh(lazy().positions, lazy().faces), name=name,
                             origin=_origin(graph, lazy), fields=_fields(graph, lazy), ray=_ray(graph),
                             writers={".gltf": _writer(graph), ".glb": _writer(graph)})
    return geometry


def _writer(graph: SceneGraph):
    """`tessera export scenegraph --out scene.glb`: the graph itself, nodes, shared meshes and
    colours (geometry/scene_graph/gltf.py; written whole or not at all)."""
    def write(path) -> str:
        from geometry.scene_graph.gltf import save_gltf

        save_gltf(graph, path)
        return f"{graph.n_nodes:,} nodes, {len(graph.meshes)} meshes, {graph.n_triangles():,} triangles"

    return write
