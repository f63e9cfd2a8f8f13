"""Exact CPU ray picking through a scene graph: which node, face and point a ray hits first.

Two stages. The hierarchy prunes: the ray is tested against subtree boxes by the slab method
(Kay & Kajiya 1986, "Ray tracing complex scenes"), one depth level at a time, descending only
into subtrees it enters. The candidate nodes' triangles are then intersected by the
Möller–Trumbore test (Möller & Trumbore 1997, "Fast, minimum storage ray/triangle intersection"),
vectorized over (candidate nodes x faces) of one mesh at a time, in the node's local space:
the ray is carried there by the inverse world matrix, o' = W⁻¹o, d' = W⁻¹d, which keeps the ray
parameter, so t stays the world distance along the unit world direction. Candidates are visited
nearest box first and stop once the best hit is nearer than the next box. Triangles are two-sided
(a click selects what it sees, whatever the winding).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from .bounds import _subtree_raw, node_boxes
from .graph import SceneGraph

_BATCH = 64  # candidates per Möller–Trumbore batch: big enough to vectorize, small enough to stop early


@dataclass
class Hit:
    """The first hit: node index and path, face index in the node's mesh, distance t along the
    unit direction, world position, and barycentric weights of the face's 3 vertices."""

    node: int
    path: str
    face: int
    t: float
    position: np.ndarray
    barycentric: np.ndarray


def _ray(origin, direction) -> tuple[np.ndarray, np.ndarray]:
    o = np.asarray(origin, dtype=np.float64).reshape(-1)
    d = np.asarray(direction, dtype=np.float64).reshape(-1)
    if o.shape != (3,) or d.shape != (3,) or not (np.isfinite(o).all() and np.isfinite(d).all()):
        raise GeometryError(f"ray origin and direction must be 3 finite numbers each, got {origin!r}, {direction!r}")
    n = np.linalg.norm(d)
    if n == 0:
        raise GeometryError("ray direction (0, 0, 0) has no direction")
    return o, d / n


def slab(lo: np.ndarray, hi: np.ndarray, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(t_enter, hit) of the ray o + t d (t >= 0) with each box; boxes are padded by a relative
    1e-9 so a hit on a box face is never lost to rounding (Kay & Kajiya 1986)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        pad = 1e-9 * (np.abs(lo) + np.abs(hi) + (hi - lo)) + 1e-300
        inv = 1.0 / d
        t1 = (lo - pad - o) * inv
        t2 = (hi + pad - o) * inv
        # an axis the ray is parallel to: inside the slab -> no constraint, outside -> a miss
        par = d == 0
        if par.any():
            inside = (o >= lo - pad) & (o <= hi + pad)
            t1[:, par] = np.where(inside[:, par], -np.inf, np.inf)
            t2[:, par] = np.where(inside[:, par], np.inf, -np.inf)
        tmin = np.minimum(t1, t2).max(axis=1)
        tmax = np.maximum(t1, t2).min(axis=1)
    hit = (tmin <= tmax) & (tmax >= 0)
    return np.maximum(tmin, 0.0), hit


def _triangles(graph: SceneGraph, key: str):
    def build():
        m = graph.meshes[key]
        v0 = m.positions[m.faces[:, 0]]
        return v0, m.positions[m.faces[:, 1]] - v0, m.positions[m.faces[:, 2]] - v0
    return graph.cached(("mt", key, id(graph.meshes[key])), build, structural=True)


def moller_trumbore(o, d, v0, e1, e2):
    """Batched two-sided Möller–Trumbore: rays (n, 3) x triangles (F, 3) -> t, u, v (n, F), t = inf on a miss."""
    p = np.cross(d[:, None, :], e2[None])
    det = np.einsum("fk,nfk->nf", e1, p)
    tv = o[:, None, :] - v0[None]
    q = np.cross(tv, e1[None])
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        u = np.einsum("nfk,nfk->nf", tv, p) * inv
        v = np.einsum("nk,nfk->nf", d, q) * inv
        t = np.einsum("fk,nfk->nf", e2, q) * inv
        # relative determinant floor: the ray lies in the triangle's plane below it
        scale = np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1) * np.linalg.norm(d, axis=1)[:, None]
        ok = (np.abs(det) > 1e-12 * scale) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0)
    return np.where(ok, t, np.inf), u, v


def ray_pick(graph: SceneGraph, origin, direction) -> Hit | None:
    """First hit of the ray origin + t·direction (t >= 0) with any node's mesh, or None."""
    o, d = _ray(origin, direction)
    slo, shi = _subtree_raw(graph, False)
    n = graph.n_nodes
    par = graph.parents
    alive = np.zeros(n, dtype=bool)
    alive[0] = slab(slo[:1], shi[:1], o, d)[1][0]
    if not alive[0]:
        return None
    for idx in graph.levels()[1:]:
        c = idx[alive[par[idx]]]
        if len(c) == 0:
            break
        alive[c] = slab(slo[c], shi[c], o, d)[1]
    keys, midx = graph.mesh_index()
    cand = np.flatnonzero(alive & (midx >= 0))
    if len(cand) == 0:
        return None
    olo, ohi = node_boxes(graph)
    tnear, hit = slab(olo[cand], ohi[cand], o, d)
    cand, tnear = cand[hit], tnear[hit]
    order = np.argsort(tnear, kind="stable")
    cand, tnear = cand[order], tnear[order]
    world = graph.world_all()
    best = (np.inf, -1, -1, 0.0, 0.0)  # t, node, face, u, v
    for s in range(0, len(cand), _BATCH):
        if tnear[s] > best[0]:
            break  # every remaining box starts beyond the best hit
        batch = cand[s: s + _BATCH]
        batch = batch[tnear[s: s + _BATCH] <= best[0]]
        bm = midx[batch]
        for j in np.unique(bm):
            nodes = batch[bm == j]
            inv = np.linalg.inv(world[nodes])
            lo_ = np.einsum("nij,j->ni", inv[:, :3, :3], o) + inv[:, :3, 3]
            ld = np.einsum("nij,j->ni", inv[:, :3, :3], d)
            v0, e1, e2 = _triangles(graph, keys[j])
            t, u, v = moller_trumbore(lo_, ld, v0, e1, e2)
            k = int(np.argmin(t))
            a, f = divmod(k, t.shape[1])
            if t[a, f] < best[0]:
                best = (float(t[a, f]), int(nodes[a]), f, float(u[a, f]), float(v[a, f]))
    t, node, face, u, v = best
    if node < 0:
        return None
    return Hit(node, graph.path(node), face, t, o + t * d, np.array([1.0 - u - v, u, v]))


def camera_ray(inv_view_proj, x, y, width, height) -> tuple[np.ndarray, np.ndarray]:
    """(origin on the near plane, unit direction) in world space through window point (x, y).

    (x, y) are window coordinates with (0, 0) the top-left corner and y down, as a window reports
    the cursor; the centre of pixel (i, j) is (i + 0.5, j + 0.5). OpenGL clip space (z in -1..1)."""
    m = np.asarray(inv_view_proj, dtype=np.float64)
    if m.shape != (4, 4):
        raise GeometryError(f"inv_view_proj must be a (4, 4) matrix, got shape {m.shape}")
    if not np.isfinite(m).all():
        raise GeometryError("inv_view_proj has non-finite entries (a degenerate camera?)")
    if not (width > 0 and height > 0):
        raise GeometryError(f"viewport size must be positive, got {width} x {height}")
    nx = 2.0 * x / width - 1.0
    ny = 1.0 - 2.0 * y / height
    near = m @ np.array([nx, ny, -1.0, 1.0])
    far = m @ np.array([nx, ny, 1.0, 1.0])
    near, far = near[:3] / near[3], far[:3] / far[3]
    d = far - near
    return near, d / np.linalg.norm(d)
