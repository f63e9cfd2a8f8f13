"""The scene graph: named nodes in a tree, local transforms, cached world transforms, shared meshes.

The course's model: every node has a local transform relative to its parent, and its
model-to-world matrix is the product of the locals on the path from the root,
world(i) = world(parent(i)) @ local(i) (column vectors). The root is the node "WORLD".

Storage is structure-of-arrays so that world transforms are computed in batches: nodes are
appended (a parent always has a smaller index than its children), locals and worlds live in
(N, 4, 4) arrays, and a recompute is one batched matmul per depth level over the dirty nodes
only (all of a level's parents are final before the level is computed). Editing a local marks
exactly that node's subtree dirty: the subtree is a contiguous slice of the preorder, so marking
costs O(subtree), and a leaf edit recomputes one matrix.
"""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from .paths import ROOT, not_found
from .transform import Transform, _vector

DEFAULT_COLOR = (0.7, 0.7, 0.72)
_MAX_EDIT_LOG = 4096


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v


class SceneGraph:
    """A tree of named nodes rooted at "WORLD", with meshes shared by key (instancing)."""

    def __init__(self):
        self.meshes: dict[str, TriMesh] = {}
        self._names: list[str] = []
        self._paths: list[str] = []
        self._children: list[list[int]] = []
        self._mesh: list[str | None] = []
        self._color: list[tuple | None] = []
        self._transforms: list[Transform] = []
        self._path_index: dict[str, int] = {}
        self._by_name: dict[str, list[int]] = {}
        cap = 64
        self._parent = np.full(cap, -1, dtype=np.int64)
        self._depth = np.zeros(cap, dtype=np.int64)
        self._local = np.zeros((cap, 4, 4))
        self._world = np.zeros((cap, 4, 4))
        self._n = 0
        self._all_dirty = True
        self._dirty_roots: list[int] = []
        # `version` changes with every edit (for caches of bounds and the like); `structure_version`
        # only when nodes, meshes or colors change (preorder, levels, instances, colors)
        self.version = 0
        self.structure_version = 0
        self._cache: dict = {}
        # (version, node) of each set_local since `_log_floor`, so caches of per-node data
        # (bounds) can update just the edited subtrees; structural edits reset it
        self._edits: list[tuple[int, int]] = []
        self._log_floor = 0
        self._add_node(ROOT, -1, Transform(), None, None)

    # ------------------------------------------------------------------ building
    def add_mesh(self, key: str, mesh: TriMesh) -> str:
        """Register `mesh` under `key`; nodes reference it by key (many nodes: instancing)."""
        if not isinstance(key, str) or not key:
            raise GeometryError(f"mesh key must be a non-empty string, got {key!r}")
        if not isinstance(mesh, TriMesh):
            raise GeometryError(f"mesh {key!r} must be a TriMesh, got {type(mesh).__name__}")
        self.meshes[key] = mesh
        self._bump(structure=True)
        return key

    def add(self, name: str, parent="WORLD", transform: Transform | None = None, mesh: str | None = None,
            color=None) -> int:
        """Add a child of `parent` (path, unique name or index); returns the new node's index."""
        p = self._node_arg(parent, "parent")
        if not isinstance(name, str) or not name or "/" in name:
            raise GeometryError(f"node name must be a non-empty string without '/', got {name!r}")
        for c in self._children[p]:
            if self._names[c] == name:
                raise GeometryError(
                    f"node name {name!r} is already used by a child of {self._paths[p]!r}: "
                    "names must be unique among siblings")
        if transform is None:
            transform = Transform()
        elif not isinstance(transform, Transform):
            raise GeometryError(f"transform of {name!r} must be a Transform, got {type(transform).__name__}")
        if mesh is not None and mesh not in self.meshes:
            raise GeometryError(self._missing_mesh(mesh, name))
        if color is not None:
            color = _vector(color, 3, f"color of {name!r}")
        return self._add_node(name, p, transform, mesh, color)

    def _missing_mesh(self, key, name) -> str:
        valid = ", ".join(repr(k) for k in self.meshes) or "none yet (add_mesh first)"
        return f"node {name!r} references mesh {key!r}, which is not in the graph; meshes: {valid}"

    def _add_node(self, name, parent, transform, mesh, color) -> int:
        i = self._n
        if i == len(self._parent):
            self._grow()
        self._n += 1
        path = name if parent < 0 else self._paths[parent] + "/" + name
        self._names.append(name)
        self._paths.append(path)
        self._children.append([])
        self._mesh.append(mesh)
        self._color.append(color)
        self._transforms.append(transform)
        self._path_index[path] = i
        self._by_name.setdefault(name, []).append(i)
        self._parent[i] = parent
        self._depth[i] = 0 if parent < 0 else self._depth[parent] + 1
        self._local[i] = transform.to_matrix()
        if parent >= 0:
            self._children[parent].append(i)
        if not self._all_dirty:
            self._dirty_roots.append(i)
        self._bump(structure=True)
        return i

    def _grow(self):
        cap = 2 * len(self._parent)
        for attr, fill in (("_parent", -1), ("_depth", 0)):
            a = np.full(cap, fill, dtype=np.int64)
            a[: self._n] = getattr(self, attr)[: self._n]
            setattr(self, attr, a)
        for attr in ("_local", "_world"):
            a = np.zeros((cap, 4, 4))
            a[: self._n] = getattr(self, attr)[: self._n]
            setattr(self, attr, a)

    def _bump(self, structure: bool = False):
        self.version += 1
        if structure:
            self.structure_version += 1
            self._edits.clear()
            self._log_floor = self.version

    def edited_since(self, version: int) -> list[int] | None:
        """Nodes whose local transform was set after `version`, or None when that is unknown
        (a structural edit since, or too many edits to keep): then every node may have moved."""
        if version < self._log_floor:
            return None
        return [i for v, i in self._edits if v > version]

    # ------------------------------------------------------------------ lookup
    @property
    def n_nodes(self) -> int:
        return self._n

    @property
    def depth(self) -> np.ndarray:
        """(N,) int64 depth of every node (0 for WORLD), read-only."""
        return _readonly(self._depth[: self._n])

    @property
    def parents(self) -> np.ndarray:
        """(N,) int64 parent of every node (-1 for WORLD), read-only."""
        return _readonly(self._parent[: self._n])

    def find(self, path_or_name) -> int:
        """Index of a node by full path ("WORLD/a/b") or by a bare name unique in the whole graph."""
        if not isinstance(path_or_name, str):
            raise GeometryError(f"node path must be a string, got {path_or_name!r}")
        key = path_or_name
        i = self._path_index.get(key)
        if i is not None:
            return i
        if "/" not in key and len(self._by_name.get(key, ())) == 1:
            return self._by_name[key][0]
        raise GeometryError(not_found(self, key))

    def _node_arg(self, node, what: str = "node") -> int:
        if isinstance(node, (int, np.integer)) and not isinstance(node, bool):
            if not 0 <= node < self._n:
                raise GeometryError(f"{what} index {int(node)} is out of range: valid is 0..{self._n - 1}")
            return int(node)
        return self.find(node)

    def path(self, i) -> str:
        return self._paths[self._node_arg(i)]

    def name(self, i) -> str:
        return self._names[self._node_arg(i)]

    def parent(self, i) -> int:
        return int(self._parent[self._node_arg(i)])

    def children(self, i) -> list[int]:
        return list(self._children[self._node_arg(i)])

    def mesh_of(self, i) -> str | None:
        return self._mesh[self._node_arg(i)]

    def paths(self) -> list[str]:
        """Every node's path, by index."""
        return list(self._paths)

    def color(self, i) -> np.ndarray:
        """(3,) color of node i: its own, else the nearest ancestor's, else DEFAULT_COLOR."""
        return self.colors()[self._node_arg(i)].copy()

    def own_color(self, i):
        """The color set on node i itself, or None."""
        return self._color[self._node_arg(i)]

    def set_color(self, i, color) -> None:
        i = self._node_arg(i)
        self._color[i] = None if color is None else _vector(color, 3, f"color of {self._paths[i]!r}")
        self._bump(structure=True)

    def colors(self) -> np.ndarray:
        """(N, 3) inherited colors of all nodes (read-only), propagated level by level."""
        def build():
            n = self._n
            own = np.array([c is not None for c in self._color])
            col = np.tile(np.asarray(DEFAULT_COLOR), (n, 1))
            if own.any():
                col[own] = np.array([c for c in self._color if c is not None])
            par = self._parent[:n]
            for idx in self.levels()[1:]:
                inherit = idx[~own[idx]]
                col[inherit] = col[par[inherit]]
            return _readonly(col)
        return self.cached("colors", build, structural=True)

    def mesh_index(self) -> tuple[list[str], np.ndarray]:
        """(keys, (N,) int64 index into keys or -1) of every node's mesh."""
        def build():
            keys = list(self.meshes)
            pos = {k: j for j, k in enumerate(keys)}
            idx = np.array([pos[m] if m is not None else -1 for m in self._mesh], dtype=np.int64)
            return keys, _readonly(idx)
        return self.cached("mesh_index", build, structural=True)

    def mesh_instances(self) -> dict[str, np.ndarray]:
        """For each mesh key the (sorted) node indices that draw it, for instanced drawing."""
        def build():
            keys, idx = self.mesh_index()
            return {k: np.flatnonzero(idx == j) for j, k in enumerate(keys)}
        return {k: v.copy() for k, v in self.cached("instances", build, structural=True).items()}

    # ------------------------------------------------------------------ structure caches
    def cached(self, key, build, structural: bool = False):
        """build() cached until the next edit (or, with structural, the next structural edit)."""
        stamp = self.structure_version if structural else self.version
        hit = self._cache.get(key)
        if hit is not None and hit[0] == stamp:
            return hit[1]
        value = build()
        self._cache[key] = (stamp, value)
        return value

    def levels(self) -> list[np.ndarray]:
        """Node indices per depth: levels()[d] holds every node at depth d (sorted)."""
        def build():
            d = self._depth[: self._n]
            order = np.argsort(d, kind="stable")
            cuts = np.flatnonzero(np.diff(d[order])) + 1
            return np.split(order, cuts)
        return self.cached("levels", build, structural=True)

    def preorder(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(order, position, size): depth-first preorder, each node's place in it, and subtree sizes.

        Node i's subtree is order[position[i] : position[i] + size[i]]."""
        def build():
            n = self._n
            order = np.empty(n, dtype=np.int64)
            k = 0
            stack = [0]
            # one Python pass per structural change, never per frame
            while stack:
                i = stack.pop()
                order[k] = i
                k += 1
                stack.extend(reversed(self._children[i]))
            pos = np.empty(n, dtype=np.int64)
            pos[order] = np.arange(n)
            size = np.ones(n, dtype=np.int64)
            par = self._parent[:n]
            for idx in self.levels()[:0:-1]:  # deepest level first: children before parents
                np.add.at(size, par[idx], size[idx])
            return order, pos, size
        return self.cached("preorder", build, structural=True)

    def subtree(self, i) -> np.ndarray:
        """Indices of node i and all its descendants, in preorder."""
        i = self._node_arg(i)
        order, pos, size = self.preorder()
        return order[pos[i]: pos[i] + size[i]].copy()

    def ancestors(self, i) -> list[int]:
        """Indices from node i's parent up to WORLD."""
        i = self._node_arg(i)
        out = []
        p = int(self._parent[i])
        while p >= 0:
            out.append(p)
            p = int(self._parent[p])
        return out

    # ------------------------------------------------------------------ transforms
    def local(self, i) -> Transform:
        return self._transforms[self._node_arg(i)]

    def local_matrix(self, i) -> np.ndarray:
        return self._local[self._node_arg(i)].copy()

    def set_local(self, i, transform: Transform) -> None:
        """Replace node i's local transform; only i's subtree's world transforms go stale."""
        i = self._node_arg(i)
        if not isinstance(transform, Transform):
            raise GeometryError(f"transform of {self._paths[i]!r} must be a Transform, got {type(transform).__name__}")
        self._local[i] = transform.to_matrix()
        self._transforms[i] = transform
        if not self._all_dirty:
            if i == 0:
                self._all_dirty = True
                self._dirty_roots.clear()
            else:
                self._dirty_roots.append(i)
        self._bump()
        self._edits.append((self.version, i))
        if len(self._edits) > _MAX_EDIT_LOG:
            self._log_floor = self._edits[-1][0]
            self._edits.clear()

    def world_all(self) -> np.ndarray:
        """(N, 4, 4) world matrices of all nodes: a read-only view of the cache, so later edits show
        through it; copy it to keep a snapshot."""
        self._update()
        return _readonly(self._world[: self._n])

    def world(self, i) -> np.ndarray:
        """(4, 4) model-to-world matrix of node i: world(parent) @ local."""
        i = self._node_arg(i)
        self._update()
        return self._world[i].copy()

    def normal_matrix(self, i) -> np.ndarray:
        """(3, 3) inverse transpose of the world matrix's upper 3x3: maps normals to world space."""
        w = self.world(i)[:3, :3]
        try:
            return np.linalg.inv(w).T
        except np.linalg.LinAlgError:
            raise GeometryError(f"node {self.path(i)!r} has a singular world matrix (a zero scale): "
                                "its normals are undefined") from None

    def _update(self) -> None:
        if self._all_dirty:
            self._all_dirty = False
            self._dirty_roots.clear()
            self._world[0] = self._local[0]
            par = self._parent
            for idx in self.levels()[1:]:
                self._world[idx] = np.matmul(self._world[par[idx]], self._local[idx])
            return
        if not self._dirty_roots:
            return
        roots = self._dirty_roots
        self._dirty_roots = []
        order, pos, size = self.preorder()
        if len(roots) == 1:
            r = roots[0]
            nodes = order[pos[r]: pos[r] + size[r]]
        else:
            nodes = np.unique(np.concatenate([order[pos[r]: pos[r] + size[r]] for r in set(roots)]))
        if len(nodes) == 1:
            i = int(nodes[0])
            self._world[i] = self._world[self._parent[i]] @ self._local[i]
            return
        d = self._depth[nodes]
        s = np.argsort(d, kind="stable")
        nodes, d = nodes[s], d[s]
        cuts = np.flatnonzero(np.diff(d)) + 1
        par = self._parent
        for idx in np.split(nodes, cuts):
            self._world[idx] = np.matmul(self._world[par[idx]], self._local[idx])

    # ------------------------------------------------------------------ summaries
    def n_triangles(self) -> int:
        """Triangles drawn: each node's mesh counted once per referencing node."""
        return int(sum(self.meshes[m].n_faces for m in self._mesh if m is not None))

    def __len__(self) -> int:
        return self._n

    def __repr__(self) -> str:
        return f"SceneGraph({self._n} nodes, {len(self.meshes)} meshes, {self.n_triangles()} triangles)"
