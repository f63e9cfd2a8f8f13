"""A scene graph as one triangle mesh in world space, for drawing, picking and export: every mesh
node's triangles transformed by its world matrix (positions by M, normals by the inverse
transpose of M's upper 3x3).

The mesh is laid out mesh by mesh (all instances of the first mesh, then of the second, ...),
each mesh's instances in depth-first order. A mesh referenced by many nodes is transformed for
all of them in one batched product and written as one contiguous block, so flattening a forest
of 10,000 trees costs a few large array operations, not one per tree; and the nodes a cull
keeps (culling.py), taken in this order, merge into few index ranges (`face_runs`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry.normals import face_normals, split_facets, vertex_normals

CREASE_DEGREES = 40.0  # a mesh with a corner bent further than this (a box) is shaded flat


@dataclass
class Flattened:
    positions: np.ndarray  # (V, 3) world space
    normals: np.ndarray  # (V, 3) unit, world space
    colors: np.ndarray  # (V, 3) each node's colour on its vertices
    faces: np.ndarray  # (F, 3) int64
    face_node: np.ndarray  # (F,) the node each face belongs to
    local_face: np.ndarray  # (F,) the face's index in its node's mesh
    vertex_node: np.ndarray  # (V,) the node each vertex belongs to
    local_vertex: np.ndarray  # (V,) the vertex's index in its node's mesh (before a flat split)
    mesh_nodes: np.ndarray  # (M,) the mesh nodes in the order their faces are laid out
    face_start: np.ndarray  # (M,) first face of each mesh node (ascending)
    face_count: np.ndarray  # (M,)


def _render_form(mesh):
    """(positions, faces, normals, vertex_of) of one mesh in its own space: smooth vertex normals,
    or split per face where the mesh has creases (a box's corners would look rounded)."""
    p, f = np.asarray(mesh.positions, np.float64), np.asarray(mesh.faces, np.int64)
    if len(f) == 0:
        return p, f, np.zeros_like(p), np.arange(len(p))
    vn = vertex_normals(p, f, weighting="angle")
    fn = face_normals(p, f)
    cos = np.einsum("fkj,fj->fk", vn[f], fn)
    if cos.min() < np.cos(np.radians(CREASE_DEGREES)):
        sp, sf, sn = split_facets(p, f)
        return sp, sf, sn, f.reshape(-1)
    return p, f, vn, np.arange(len(p))


@dataclass
class Block:
    """One mesh and the nodes that draw it, as the world mesh lays them out: its faces for the
    k-th node are faces first_face + k F ... first_face + (k + 1) F - 1 of the world mesh."""

    key: str
    nodes: np.ndarray  # (K,) in depth-first order
    positions: np.ndarray  # the mesh's render form, in its own space
    faces: np.ndarray
    normals: np.ndarray
    vertex_of: np.ndarray  # render-form vertex -> the mesh's vertex (a flat split repeats them)
    first_face: int
    first_vertex: int


def layout(graph) -> list[Block]:
    """The world mesh's layout, mesh by mesh (the first drawn first), each mesh's nodes depth
    first: what flatten() fills in, and what instanced drawing numbers its faces by, so that a
    picked face means the same either way."""
    order = graph.preorder()[0]
    instances = graph.mesh_instances()  # mesh key -> its nodes
    position = np.empty(graph.n_nodes, np.int64)
    position[order] = np.arange(len(order))
    blocks, f0, v0 = [], 0, 0
    for key in sorted(instances, key=lambda k: position[instances[k]].min()):
        nodes = np.asarray(instances[key], np.int64)
        nodes = nodes[np.argsort(position[nodes], kind="stable")]
        p, f, n, vertex_of = _render_form(graph.meshes[key])
        blocks.append(Block(key, nodes, p, f, n, vertex_of, f0, v0))
        f0, v0 = f0 + len(nodes) * len(f), v0 + len(nodes) * len(p)
    return blocks


def flatten(graph, world: np.ndarray | None = None, blocks: list[Block] | None = None) -> Flattened:
    """All mesh nodes of `graph` in world space (`world`: the graph's world matrices, (N, 4, 4),
    and `blocks` its layout, when the caller has them)."""
    world = graph.world_all() if world is None else world
    colors_all = graph.colors()
    blocks = [(b.nodes, (b.positions, b.faces, b.normals, b.vertex_of)) for b in (blocks or layout(graph))]
    n_verts = [len(nodes) * len(form[0]) for nodes, form in blocks]
    n_faces = [len(nodes) * len(form[1]) for nodes, form in blocks]
    V, F = sum(n_verts), sum(n_faces)
    out = Flattened(np.empty((V, 3)), np.empty((V, 3)), np.empty((V, 3)), np.empty((F, 3), np.int64),
                    np.empty(F, np.int64), np.empty(F, np.int64), np.empty(V, np.int64), np.empty(V, np.int64),
                    np.concatenate([b[0] for b in blocks]) if blocks else np.zeros(0, np.int64),
                    np.zeros(0, np.int64), np.zeros(0, np.int64))
    v0 = f0 = 0
    starts, counts = [], []
    for (nodes, (p, f, n, vertex_of)), nv, nf in zip(blocks, n_verts, n_faces):
        k = len(nodes)
        m = world[nodes]  # (K, 4, 4)
        lin = m[:, :3, :3]
        vs, fs = slice(v0, v0 + nv), slice(f0, f0 + nf)
        out.positions[vs] = (np.matmul(p[None], lin.transpose(0, 2, 1)) + m[:, None, :3, 3]).reshape(-1, 3)
        nm = np.linalg.inv(lin).transpose(0, 2, 1)  # inverse transpose: normals stay normal under scale
        wn = np.matmul(n[None], nm.transpose(0, 2, 1)).reshape(-1, 3)
        wn /= np.maximum(np.linalg.norm(wn, axis=1, keepdims=True), 1e-300)
        out.normals[vs] = wn
        out.colors[vs] = np.repeat(colors_all[nodes], len(p), axis=0)
        out.vertex_node[vs] = np.repeat(nodes, len(p))
        out.local_vertex[vs] = np.tile(vertex_of, k)
        tris = f[None, :, :] + (v0 + len(p) * np.arange(k))[:, None, None]
        mirrored = np.linalg.det(lin) < 0  # a reflection turns the winding; turn it back
        tris[mirrored] = tris[mirrored][:, :, ::-1]
        out.faces[fs] = tris.reshape(-1, 3)
        out.face_node[fs] = np.repeat(nodes, len(f))
        out.local_face[fs] = np.tile(np.arange(len(f)), k)  # a flat split keeps the faces' order
        starts.append(f0 + len(f) * np.arange(k))
        counts.append(np.full(k, len(f)))
        v0, f0 = v0 + nv, f0 + nf
    if blocks:
        out.face_start, out.face_count = np.concatenate(starts), np.concatenate(counts)
    return out


def face_runs(visible: np.ndarray, start: np.ndarray, count: np.ndarray) -> np.ndarray:
    """(K, 2) [first face, face count) of the maximal runs of consecutive visible mesh nodes
    (in Flattened.mesh_nodes order, whose faces follow one another)."""
    visible = np.asarray(visible, bool)
    if not visible.any():
        return np.zeros((0, 2), np.int64)
    v = np.concatenate([[False], visible, [False]])
    begin = np.flatnonzero(v[1:-1] & ~v[:-2])
    end = np.flatnonzero(v[1:-1] & ~v[2:])
    first = start[begin]
    return np.stack([first, start[end] + count[end] - first], axis=1)
