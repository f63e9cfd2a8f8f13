"""glTF 2.0 scenes (.gltf and .glb) to and from a SceneGraph.

Written through pygltflib's document model and GLB packing; read by walking the parsed JSON
(gltf_buffers.py), because pygltflib's decoder costs ~1 ms per glTF object (4 s for a 500-tree
forest) where a direct walk takes milliseconds.

What is read (Khronos glTF 2.0 specification, sections 3.5 nodes, 3.6 buffers and accessors,
3.7 meshes, 3.9 materials): the default scene's node tree (its roots become children of
WORLD), TRS or matrix transforms, triangle primitives (mode 4, and strips and fans, mode 5 and
6, expanded to triangles as OpenGL does), and each material's baseColorFactor as the node's
color. Coordinates are kept as in the file (glTF is Y-up, matrices column-major). Skins,
animations, cameras, textures, morph targets and point/line primitives are reported once each
in the warnings and otherwise ignored. A broken file (not glTF, truncated GLB, missing buffer,
an accessor reading past its buffer) is a GeometryError naming the file and what is wrong.

What is written: every node but WORLD (unless WORLD has a transform of its own) with its TRS or
matrix, one glTF mesh per (mesh, color) pair over shared accessors (instancing survives), colors
as materials and, exactly, as node extras; the file goes to a temporary name first and is renamed
into place, so a failed save never leaves a half-written file.
"""

from __future__ import annotations

import base64
import os
import tempfile
from pathlib import Path

import numpy as np
import pygltflib

from ..errors import GeometryError
from ..mesh import TriMesh, fan_to_triangles, strip_to_triangles
from .graph import ROOT, SceneGraph
from .gltf_buffers import _MODES, _Document, _Obj, _Reader, _read_container
from .transform import Transform

_COLOR_EXTRA = "tessera_color"


def load_gltf(path) -> tuple[SceneGraph, list[str]]:
    """Load a .gltf or .glb scene: (graph, warnings about the parts that were ignored)."""
    path = Path(path)
    raw, blob = _read_container(path)
    where = str(path)
    try:
        return _load(raw, blob, where, path.parent)
    except (TypeError, AttributeError, KeyError, ValueError, IndexError) as exc:
        # a property of the wrong JSON type somewhere (a number where an array belongs, ...)
        raise GeometryError(f"{where}: malformed glTF ({type(exc).__name__}: {exc})") from None


def _load(raw: dict, blob, where: str, folder: Path) -> tuple[SceneGraph, list[str]]:
    g = _Document(raw)
    r = _Reader(g, where, folder, blob)
    warnings: list[str] = []
    seen: set[str] = set()

    def warn(kind: str, msg: str):
        if kind not in seen:
            seen.add(kind)
            warnings.append(msg)

    for kind, items in (("skins", g.skins), ("animations", g.animations), ("cameras", g.cameras),
                        ("textures", g.textures), ("images", g.images)):
        if items:
            warn(kind, f"{len(items)} {kind} ignored (not supported)")
    if raw.get("extensionsRequired"):
        warn("ext", f"required extensions not supported: {', '.join(raw['extensionsRequired'])}")

    sg = SceneGraph()
    mesh_keys: dict[tuple, str] = {}  # (POSITION accessor, indices accessor, mode) -> our key

    def color_of(mat) -> tuple | None:
        if mat is None:
            return None
        if not isinstance(mat, int) or not 0 <= mat < len(g.materials):
            r.fail(f"material {mat!r} does not exist (the file has {len(g.materials)} materials)")
        m = g.materials[mat]
        pbr = m.pbrMetallicRoughness
        if pbr is not None and pbr.baseColorTexture is not None:
            warn("textures", "base color textures ignored (the material's baseColorFactor is used)")
        f = pbr.baseColorFactor if pbr is not None and pbr.baseColorFactor else [1.0, 1.0, 1.0, 1.0]
        return tuple(float(x) for x in f[:3])

    def primitive_mesh(mi: int, k: int, prim) -> str | None:
        mode = 4 if prim.mode is None else prim.mode
        if mode not in (4, 5, 6):
            warn(f"mode{mode}", f"primitives of mode {mode} ({_MODES.get(mode, 'unknown')}) skipped: triangles only")
            return None
        if prim.targets:
            warn("targets", "morph targets ignored")
        pos_acc = getattr(prim.attributes, "POSITION", None)
        what = f"mesh {mi} primitive {k}"
        if pos_acc is None:
            r.fail(f"{what} has no POSITION attribute")
        key_id = (pos_acc, prim.indices, mode)
        if key_id in mesh_keys:
            return mesh_keys[key_id]
        pos = r.accessor(pos_acc, f"{what} POSITION")
        if pos.shape[1] != 3:
            r.fail(f"{what} POSITION accessor {pos_acc} is not VEC3")
        if prim.indices is None:
            idx = np.arange(len(pos), dtype=np.int64)
        else:
            idx = r.accessor(prim.indices, f"{what} indices")
            if idx.shape[1] != 1 or not np.issubdtype(idx.dtype, np.integer):
                r.fail(f"{what} indices accessor {prim.indices} must be unsigned integer SCALAR")
            idx = idx.ravel().astype(np.int64)
        if mode == 4:
            if len(idx) % 3:
                r.fail(f"{what}: {len(idx)} triangle indices, not a multiple of 3")
            faces = idx.reshape(-1, 3)
        else:
            faces = (strip_to_triangles if mode == 5 else fan_to_triangles)(idx)
        try:
            mesh = TriMesh(pos, faces)
        except GeometryError as exc:
            r.fail(f"{what}: {exc}")
        name = g.meshes[mi].name or f"mesh{mi}"
        key = name if len(g.meshes[mi].primitives) == 1 else f"{name}/{k}"
        base, n = key, 1
        while key in sg.meshes:
            key, n = f"{base}_{n}", n + 1
        sg.add_mesh(key, mesh)
        mesh_keys[key_id] = key
        return key

    scenes = g.scenes
    if scenes:
        si = g.scene if isinstance(g.scene, int) and 0 <= g.scene < len(scenes) else 0
        if len(scenes) > 1:
            warn("scenes", f"{len(scenes)} scenes in the file: scene {si} loaded")
        roots = list(scenes[si].nodes or [])
    else:
        child = {c for n in g.nodes for c in (n.children or [])}
        roots = [i for i in range(len(g.nodes)) if i not in child]
    visited: set[int] = set()
    stack = [(i, 0) for i in reversed(roots)]
    while stack:
        ni, parent = stack.pop()
        if not isinstance(ni, int) or not 0 <= ni < len(g.nodes):
            r.fail(f"node {ni!r} does not exist (the file has {len(g.nodes)} nodes)")
        if ni in visited:
            r.fail(f"node {ni} is reached twice: glTF nodes must form a tree (no shared children or cycles)")
        visited.add(ni)
        node = g.nodes[ni]
        if node.skin is not None:
            warn("skin", "skinned meshes are drawn unskinned (skins ignored)")
        try:
            if node.matrix is not None and list(node.matrix) != [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]:
                # column-major: the 16 numbers are the matrix's columns
                t = Transform.from_matrix(np.asarray(node.matrix, dtype=np.float64).reshape(4, 4).T)
            else:
                t = Transform(tuple(node.translation or (0.0, 0.0, 0.0)), tuple(node.rotation or (0.0, 0.0, 0.0, 1.0)),
                              tuple(node.scale or (1.0, 1.0, 1.0)))
        except (GeometryError, ValueError, TypeError) as exc:
            r.fail(f"node {ni} ({node.name!r}) has a bad transform: {exc}")
        name = (node.name or f"node{ni}").replace("/", "_")
        if any(sg.name(c) == name for c in sg.children(parent)):
            warn("names", "duplicate sibling node names made unique with the node index")
            name = f"{name}_{ni}"
        extra = getattr(node.extras, _COLOR_EXTRA) if isinstance(node.extras, _Obj) else None
        if extra is not None and not (isinstance(extra, list) and len(extra) == 3):
            extra = None  # someone else's extras: the material decides
        keys, colors = [], []
        if node.mesh is not None:
            if not isinstance(node.mesh, int) or not 0 <= node.mesh < len(g.meshes):
                r.fail(f"node {ni} references mesh {node.mesh!r}, but the file has {len(g.meshes)} meshes")
            for k, prim in enumerate(g.meshes[node.mesh].primitives):
                key = primitive_mesh(node.mesh, k, prim)
                if key is not None:
                    keys.append(key)
                    colors.append(color_of(prim.material))
        color = tuple(extra) if extra is not None else (colors[0] if colors else None)
        i = sg.add(name, parent, t, mesh=keys[0] if keys else None, color=color)
        # more primitives than one: child nodes with the same frame, one per primitive
        for k in range(1, len(keys)):
            sg.add(f"{name}_primitive{k}", i, mesh=keys[k], color=colors[k])
        if len(keys) > 1:
            warn("prims", "meshes with several primitives became one child node per extra primitive")
        for c in reversed(node.children or []):
            stack.append((c, i))
    return sg, warnings


# ---------------------------------------------------------------------- writing
def _pack(chunks: list[bytes], data: bytes) -> int:
    """Append `data` 4-byte aligned (spec 3.6.2.4); returns its offset."""
    off = sum(len(c) for c in chunks)
    pad = -off % 4
    if pad:
        chunks.append(b"\x00" * pad)
        off += pad
    chunks.append(data)
    return off


def save_gltf(graph: SceneGraph, path) -> Path:
    """Write `graph` as .gltf (JSON with an embedded base64 buffer) or .glb (by the extension)."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in (".gltf", ".glb"):
        raise GeometryError(f"cannot save a scene graph as {path}: the extension must be .gltf or .glb")
    g = pygltflib.GLTF2(asset=pygltflib.Asset(generator="tessera scene_graph", version="2.0"))
    chunks: list[bytes] = []
    prim_of: dict[str, tuple[int, int]] = {}  # mesh key -> (POSITION accessor, indices accessor)
    used = sorted({graph.mesh_of(i) for i in range(graph.n_nodes)} - {None}, key=list(graph.meshes).index)
    for key in used:
        m = graph.meshes[key]
        pos = m.positions.astype("<f4")
        idx = m.faces.astype("<u4")
        for arr, target in ((pos, 34962), (idx, 34963)):
            off = _pack(chunks, arr.tobytes())
            g.bufferViews.append(pygltflib.BufferView(buffer=0, byteOffset=off, byteLength=arr.nbytes, target=target))
        pv, iv = len(g.bufferViews) - 2, len(g.bufferViews) - 1
        g.accessors.append(pygltflib.Accessor(bufferView=pv, componentType=5126, count=len(pos), type="VEC3",
                                              min=pos.min(axis=0).tolist() if len(pos) else None,
                                              max=pos.max(axis=0).tolist() if len(pos) else None))
        g.accessors.append(pygltflib.Accessor(bufferView=iv, componentType=5125, count=idx.size, type="SCALAR"))
        prim_of[key] = (len(g.accessors) - 2, len(g.accessors) - 1)
    materials: dict[tuple, int] = {}
    meshes: dict[tuple, int] = {}
    colors = graph.colors()

    def mesh_for(key: str, color: tuple) -> int:
        if color not in materials:
            materials[color] = len(g.materials)
            g.materials.append(pygltflib.Material(
                pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(baseColorFactor=[*color, 1.0],
                                                                    metallicFactor=0.0, roughnessFactor=0.8),
                name=f"color{len(g.materials)}"))
        if (key, color) not in meshes:
            meshes[(key, color)] = len(g.meshes)
            pa, ia = prim_of[key]
            g.meshes.append(pygltflib.Mesh(name=key, primitives=[pygltflib.Primitive(
                attributes=pygltflib.Attributes(POSITION=pa), indices=ia, mode=4, material=materials[color])]))
        return meshes[(key, color)]

    world_local = graph.local(0)
    write_root = not np.array_equal(world_local.to_matrix(), np.eye(4))
    index_of: dict[int, int] = {}
    order = graph.preorder()[0]
    for i in order.tolist():
        if i == 0 and not write_root:
            continue
        t = graph.local(i)
        node = pygltflib.Node(name=graph.name(i))
        if t.matrix is not None:
            node.matrix = np.asarray(t.matrix, dtype=np.float64).T.reshape(-1).tolist()
        else:
            if t.translation != (0.0, 0.0, 0.0):
                node.translation = list(t.translation)
            if t.rotation != (0.0, 0.0, 0.0, 1.0):
                node.rotation = list(t.rotation)
            if t.scale != (1.0, 1.0, 1.0):
                node.scale = list(t.scale)
        key = graph.mesh_of(i)
        if key is not None:
            node.mesh = mesh_for(key, tuple(float(c) for c in colors[i]))
        own = graph.own_color(i)
        if own is not None:
            node.extras = {_COLOR_EXTRA: list(own)}
        index_of[i] = len(g.nodes)
        g.nodes.append(node)
        p = graph.parent(i)
        if p in index_of:
            g.nodes[index_of[p]].children.append(index_of[i])
    roots = [index_of[0]] if write_root else [index_of[c] for c in graph.children(0)]
    g.scenes = [pygltflib.Scene(name=ROOT, nodes=roots)]
    g.scene = 0
    blob = b"".join(chunks)
    blob += b"\x00" * (-len(blob) % 4)
    if blob:
        g.buffers = [pygltflib.Buffer(byteLength=len(blob))]
    if ext == ".glb":
        g.set_binary_blob(blob)
        payload = b"".join(g.save_to_bytes())
    else:
        if blob:
            g.buffers[0].uri = "data:application/octet-stream;base64," + base64.b64encode(blob).decode("ascii")
        payload = g.gltf_to_json().encode("utf-8")
    _write_atomic(path, payload)
    return path


def _write_atomic(path: Path, payload: bytes) -> None:
    """Write to a temporary file beside `path`, then rename: readers see the old file or the new one."""
    folder = path.parent if str(path.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise GeometryError(f"cannot save {path}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(payload)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a saved scene is an ordinary file
        os.replace(tmp, path)
    except OSError as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise GeometryError(f"cannot save {path}: {exc.strerror or exc}") from None
