"""Hierarchical view-frustum culling of a scene graph against its subtree boxes.

The six planes come straight from the view-projection matrix (Gribb & Hartmann 2001, "Fast
extraction of viewing frustum planes from the world-view-projection matrix"): with column
vectors and OpenGL clip space, -w <= x, y, z <= w gives the planes row3 ± row0, row3 ± row1,
row3 ± row2, each a·x + b·y + c·z + d >= 0 inside. A box is outside when its corner farthest
along a plane's normal (the "p-vertex") is behind that plane, and fully inside when even the
nearest corner (the "n-vertex") is in front of all six (Greene 1994, "Detecting intersection of
a rectangular solid and a convex polyhedron"). The test is conservative: a box is dropped only
when one plane separates it, so a box that touches the frustum is never culled (a few boxes
near the frustum's edges are kept though outside: they cost a draw, never a missing pixel).

The walk goes down one depth level at a time, vectorized over the level: a child of a culled
node is culled untested, a child of a node fully inside is inside untested, and only children
of straddling nodes are tested.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from .bounds import _subtree_raw, node_boxes
from .graph import SceneGraph

_OUT, _STRADDLE, _IN = 0, 1, 2


@dataclass
class CullResult:
    """visible: (N,) bool, mesh nodes to draw; tested: box tests done; culled_subtrees: tested
    boxes found outside; culled_nodes: nodes in those subtrees (all skipped)."""

    visible: np.ndarray
    tested: int
    culled_subtrees: int
    culled_nodes: int

    @property
    def drawn(self) -> int:
        return int(self.visible.sum())


def frustum_planes(view_proj) -> np.ndarray:
    """(6, 4) planes (left, right, bottom, top, near, far) of a column-convention view-projection,
    normals pointing inwards and normalized, so p·n + d is a signed distance (Gribb & Hartmann 2001)."""
    m = np.asarray(view_proj, dtype=np.float64)
    if m.shape != (4, 4):
        raise GeometryError(f"view_proj must be a (4, 4) matrix, got shape {m.shape}")
    if not np.isfinite(m).all():
        raise GeometryError("view_proj has non-finite entries (a degenerate camera?)")
    r = m
    planes = np.stack([r[3] + r[0], r[3] - r[0], r[3] + r[1], r[3] - r[1], r[3] + r[2], r[3] - r[2]])
    norm = np.linalg.norm(planes[:, :3], axis=1, keepdims=True)
    if (norm == 0).any():
        raise GeometryError("view_proj is degenerate: a frustum plane has no normal")
    return planes / norm


def classify_boxes(lo: np.ndarray, hi: np.ndarray, planes: np.ndarray) -> np.ndarray:
    """Per box: 0 outside (one plane separates it), 1 straddling, 2 fully inside; empty (NaN) boxes are 0."""
    n = planes[:, :3]
    d = planes[:, 3]
    c = (lo + hi) / 2
    e = (hi - lo) / 2
    # distance of the centre and the box's reach along each normal: p-vertex = c·n + e·|n|
    dc = c @ n.T + d
    reach = e @ np.abs(n).T
    with np.errstate(invalid="ignore"):
        out = (dc + reach < 0).any(axis=1) | np.isnan(dc).any(axis=1)
        inside = (dc - reach >= 0).all(axis=1)
    return np.where(out, _OUT, np.where(inside, _IN, _STRADDLE))


def cull(graph: SceneGraph, planes, exact: bool = False) -> CullResult:
    """Which mesh nodes to draw for the frustum `planes` (from frustum_planes), hierarchically."""
    planes = np.asarray(planes, dtype=np.float64)
    if planes.shape != (6, 4):
        raise GeometryError(f"planes must have shape (6, 4) (from frustum_planes), got {planes.shape}")
    slo, shi = _subtree_raw(graph, exact)
    n = graph.n_nodes
    par = graph.parents
    state = np.empty(n, dtype=np.int8)
    state[0] = classify_boxes(slo[:1], shi[:1], planes)[0]
    tested = 1
    culled = [np.array([0])] if state[0] == _OUT else []
    for idx in graph.levels()[1:]:
        ps = state[par[idx]]
        state[idx] = ps  # culled and fully-inside parents pass their state down untested
        t = idx[ps == _STRADDLE]
        if len(t):
            st = classify_boxes(slo[t], shi[t], planes)
            state[t] = st
            tested += len(t)
            # only non-empty subtrees count as culled work
            out = t[(st == _OUT) & np.isfinite(slo[t, 0])]
            if len(out):
                culled.append(out)
    keys, midx = graph.mesh_index()
    _, _, size = graph.preorder()
    visible = (midx >= 0) & (state != _OUT)
    # a straddling node with children: its subtree box overlaps, its own mesh box may not
    # (a leaf's own box is its subtree box, already tested)
    strad = np.flatnonzero(visible & (state == _STRADDLE) & (size > 1))
    if len(strad):
        olo, ohi = node_boxes(graph, exact)
        own = classify_boxes(olo[strad], ohi[strad], planes)
        visible[strad[own == _OUT]] = False
        tested += len(strad)
    culled = np.concatenate(culled) if culled else np.zeros(0, dtype=np.int64)
    return CullResult(visible, int(tested), int(len(culled)), int(size[culled].sum()))
