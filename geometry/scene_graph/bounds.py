"""Hierarchical bounds of a scene graph: each node's world AABB, each subtree's, bounding spheres.

A node's box is its mesh's local AABB carried to world space. Transforming the 8 corners and
taking min/max equals, in closed form, centre' = M c + t and half-extent' = |M| e (Arvo 1990,
"Transforming axis-aligned bounding boxes", Graphics Gems), which is what is computed: one
(N, 3, 3) product instead of 8 corner transforms. `exact=True` transforms every vertex instead
(tight under rotation). A subtree's box is the smallest box holding the node's own box and its
children's subtree boxes, reduced bottom-up one depth level at a time (the course's hierarchical
bounds). Nodes with nothing to bound get NaN boxes. Results are cached per graph version.
"""

from __future__ import annotations

import numpy as np

from .graph import SceneGraph

# vertices transformed per chunk when exact: bounds the (nodes, V, 3) temporary to ~48 MB
_EXACT_CHUNK = 2_000_000


def _mesh_boxes(graph: SceneGraph, keys: list[str]) -> tuple[np.ndarray, np.ndarray]:
    lo = np.array([graph.meshes[k].positions.min(axis=0) if graph.meshes[k].n_vertices else [np.nan] * 3
                   for k in keys]).reshape(-1, 3)
    hi = np.array([graph.meshes[k].positions.max(axis=0) if graph.meshes[k].n_vertices else [np.nan] * 3
                   for k in keys]).reshape(-1, 3)
    return lo, hi


def _own_boxes(graph: SceneGraph, exact: bool, nodes: np.ndarray | None = None):
    """(lo, hi) with +inf/-inf for nodes without a mesh (so min/max reductions ignore them);
    for all nodes, or only for `nodes` (rows in that order)."""
    world = graph.world_all()
    keys, midx = graph.mesh_index()
    if nodes is None:
        nodes = np.arange(graph.n_nodes)
    lo = np.full((len(nodes), 3), np.inf)
    hi = np.full((len(nodes), 3), -np.inf)
    rows = np.flatnonzero(midx[nodes] >= 0)
    if len(rows) == 0:
        return lo, hi
    if not exact:
        mlo, mhi = graph.cached(("mesh_boxes",), lambda: _mesh_boxes(graph, keys), structural=True)
        sel = nodes[rows]
        c = (mlo + mhi)[midx[sel]] / 2
        e = (mhi - mlo)[midx[sel]] / 2
        m = world[sel, :3, :3]
        wc = np.einsum("nij,nj->ni", m, c) + world[sel, :3, 3]
        we = np.einsum("nij,nj->ni", np.abs(m), e)
        lo[rows] = wc - we
        hi[rows] = wc + we
    else:
        for j, key in enumerate(keys):
            mine = rows[midx[nodes[rows]] == j]
            p = graph.meshes[key].positions
            if len(mine) == 0 or len(p) == 0:
                continue
            step = max(1, _EXACT_CHUNK // len(p))
            for s in range(0, len(mine), step):
                part = mine[s: s + step]
                w = world[nodes[part]]
                q = np.einsum("nij,vj->nvi", w[:, :3, :3], p) + w[:, None, :3, 3]
                lo[part] = q.min(axis=1)
                hi[part] = q.max(axis=1)
    # a mesh with no vertices bounds nothing
    bad = np.isnan(lo).any(axis=1)
    lo[bad], hi[bad] = np.inf, -np.inf
    return lo, hi


def _public(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    empty = ~(lo <= hi).all(axis=1)
    lo, hi = lo.copy(), hi.copy()
    lo[empty] = np.nan
    hi[empty] = np.nan
    lo.flags.writeable = False
    hi.flags.writeable = False
    return lo, hi


def _children_by_parent(graph: SceneGraph):
    """Per depth level >= 1: (nodes sorted by parent, segment starts, the segments' parents)."""
    def build():
        par = graph.parents
        out = []
        for idx in graph.levels()[1:]:
            s = idx[np.argsort(par[idx], kind="stable")]
            p = par[s]
            starts = np.flatnonzero(np.r_[True, p[1:] != p[:-1]])
            out.append((s, starts, p[starts]))
        return out
    return graph.cached("children_by_parent", build, structural=True)


def _child_csr(graph: SceneGraph):
    """(children sorted by parent, first child position, child count) per node, for gathering
    the children of any subset of nodes at once."""
    def build():
        par = graph.parents
        kids = np.argsort(par[1:], kind="stable") + 1
        count = np.bincount(par[1:], minlength=graph.n_nodes)
        start = np.concatenate([[0], np.cumsum(count)[:-1]])
        return kids, start, count
    return graph.cached("child_csr", build, structural=True)


def _reduce_children(graph: SceneGraph, nodes: np.ndarray, olo, ohi, slo, shi) -> None:
    """slo/shi[nodes] = own box joined with their children's subtree boxes (children done first)."""
    kids, start, count = _child_csr(graph)
    slo[nodes] = olo[nodes]
    shi[nodes] = ohi[nodes]
    has = nodes[count[nodes] > 0]
    if len(has) == 0:
        return
    c = count[has]
    seg = np.concatenate([[0], np.cumsum(c)[:-1]])
    # the children of every node of `has`, segment after segment
    gather = kids[np.repeat(start[has] - seg, c) + np.arange(c.sum())]
    slo[has] = np.minimum(slo[has], np.minimum.reduceat(slo[gather], seg, axis=0))
    shi[has] = np.maximum(shi[has], np.maximum.reduceat(shi[gather], seg, axis=0))


def _raw(graph: SceneGraph, exact: bool):
    """(own lo, own hi, subtree lo, subtree hi), +-inf where empty, kept up to date incrementally:
    after local edits only the edited subtrees' own boxes and the subtree boxes of those nodes
    and their ancestors are recomputed (a gizmo drag on one tree of the forest stays cheap)."""
    key = ("bounds_raw", bool(exact))
    hit = graph._cache.get(key)
    if hit is not None and hit[0] == graph.version:
        return hit[1]
    edits = graph.edited_since(hit[0]) if hit is not None else None
    if edits is not None and hit[2] == graph.structure_version:
        olo, ohi, slo, shi = hit[1]
        order, pos, size = graph.preorder()
        roots = sorted(set(edits))
        moved = np.unique(np.concatenate([order[pos[r]: pos[r] + size[r]] for r in roots])) if roots else \
            np.zeros(0, np.int64)
        if len(moved) <= graph.n_nodes // 4:
            olo[moved], ohi[moved] = _own_boxes(graph, exact, moved)
            up = {a for r in roots for a in graph.ancestors(r)}
            redo = np.union1d(moved, np.fromiter(up, dtype=np.int64, count=len(up)))
            d = graph.depth[redo]
            for level in range(int(d.max()) if len(d) else -1, -1, -1):  # children before parents
                _reduce_children(graph, redo[d == level], olo, ohi, slo, shi)
            graph._cache[key] = (graph.version, hit[1], graph.structure_version)
            return hit[1]
    olo, ohi = _own_boxes(graph, exact)
    slo, shi = olo.copy(), ohi.copy()
    # deepest level first, so a child's subtree box is complete before its parent reads it
    for s, starts, parents in reversed(_children_by_parent(graph)):
        slo[parents] = np.minimum(slo[parents], np.minimum.reduceat(slo[s], starts, axis=0))
        shi[parents] = np.maximum(shi[parents], np.maximum.reduceat(shi[s], starts, axis=0))
    graph._cache[key] = (graph.version, (olo, ohi, slo, shi), graph.structure_version)
    return olo, ohi, slo, shi


def _subtree_raw(graph: SceneGraph, exact: bool):
    return _raw(graph, exact)[2:]


def node_boxes(graph: SceneGraph, exact: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi), each (N, 3): world AABB of every node's own mesh (NaN rows for nodes without one).

    Corner boxes by Arvo 1990 (equal to transforming the mesh box's 8 corners); exact: all vertices."""
    return graph.cached(("node_boxes", bool(exact)), lambda: _public(*_raw(graph, exact)[:2]))


def subtree_boxes(graph: SceneGraph, exact: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi), each (N, 3): smallest AABB of the node's own box and its children's subtree boxes.

    NaN rows for subtrees without any mesh."""
    return graph.cached(("subtree_boxes", bool(exact)), lambda: _public(*_raw(graph, exact)[2:]))


def bounding_spheres(graph: SceneGraph, exact: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(centre (N, 3), radius (N,)) of a sphere holding each node's subtree (NaN where empty).

    Own sphere: the mesh box centre carried to world, radius = farthest vertex from it times the
    largest column norm of the world 3x3 (the most any direction is stretched). A subtree's
    sphere is centred on its subtree box; its radius is the smaller of the box's half diagonal and
    max over its own and its children's spheres of (distance to the centre + their radius),
    reduced bottom-up like the boxes. Both are upper bounds, so the sphere always encloses."""
    def build():
        n = graph.n_nodes
        world = graph.world_all()
        keys, midx = graph.mesh_index()
        slo, shi = _raw(graph, exact)[2:]
        centre = (slo + shi) / 2
        box_r = np.linalg.norm(shi - slo, axis=1) / 2
        own_c = np.full((n, 3), np.nan)
        own_r = np.full(n, -np.inf)
        nodes = np.flatnonzero(midx >= 0)
        if len(nodes):
            mc, mr = [], []
            for k in keys:
                p = graph.meshes[k].positions
                c = (p.min(axis=0) + p.max(axis=0)) / 2 if len(p) else np.zeros(3)
                mc.append(c)
                mr.append(np.sqrt(((p - c) ** 2).sum(axis=1)).max() if len(p) else -np.inf)
            mc, mr = np.array(mc), np.array(mr)
            w = world[nodes]
            own_c[nodes] = np.einsum("nij,nj->ni", w[:, :3, :3], mc[midx[nodes]]) + w[:, :3, 3]
            stretch = np.linalg.norm(w[:, :3, :3], axis=1).max(axis=1)
            own_r[nodes] = mr[midx[nodes]] * stretch
        # radius needed around each subtree centre to hold the node's own sphere
        with np.errstate(invalid="ignore"):
            need = np.where(np.isfinite(own_r), np.linalg.norm(own_c - centre, axis=1) + own_r, -np.inf)
        sub_r = need.copy()  # radius about `centre` holding the subtree so far
        for s, starts, parents in reversed(_children_by_parent(graph)):
            # a child's subtree sphere (centre[s], r[s]) fits in radius |centre[s] - centre[p]| + r[s]
            r_child = np.minimum(sub_r[s], box_r[s])
            with np.errstate(invalid="ignore"):
                reach = np.where(np.isfinite(r_child), np.linalg.norm(centre[s] - centre[graph.parents[s]], axis=1)
                                 + r_child, -np.inf)
            sub_r[parents] = np.maximum(sub_r[parents], np.maximum.reduceat(reach, starts))
        radius = np.minimum(sub_r, box_r)
        empty = ~np.isfinite(radius) | ~np.isfinite(centre).all(axis=1)
        centre = centre.copy()
        centre[empty] = np.nan
        radius[empty] = np.nan
        return centre, radius
    return graph.cached(("spheres", bool(exact)), build)
