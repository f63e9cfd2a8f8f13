"""Progressive meshes (Hoppe 1996): the collapse sequence computed once, any level extracted.

Layout (Melax 1998's "collapse map", measured against alternatives in benchmarks/simplify.py):
vertices are renumbered by removal time, survivors of the whole sequence first and the first
vertex removed last, so the level after s collapses uses exactly the first V − s vertices: a
prefix of the vertex buffer. Faces are sorted by the step at which they vanish, latest first,
so a level's faces are a prefix of the face buffer too. A corner of a surviving face points
at an input vertex; at level s it shows the first vertex of the chain v → parent[v] →
parent[parent[v]] ... (the vertex each one was merged into, always earlier in the buffer)
inside the prefix. Positions: a collapse may move the kept vertex (QEM's optimal point), so
each vertex keeps its list of (step, position) and a level takes the last one before it.

Extraction is one compiled pass over the level's faces and vertices: no re-simplification.
A geomorph (Hoppe 1996) between a coarse and a fine level moves every fine vertex from
the position of its coarse representative to its own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..connectivity import edge_table, tri_next
from ..errors import GeometryError
from ..mesh import TriMesh
from . import decimate
from ._prepare import prepare
from .melax import melax_edge_costs
from .qem import DEFAULT_WEIGHTING, qem_edge_costs, vertex_quadrics


@njit(cache=True)
def _representatives(corners, m, parent, out):
    # follow each vertex's merge chain until it lands inside the level's vertex prefix
    for i in range(len(corners)):
        v = corners[i]
        while v >= m:
            v = parent[v]
        out[i] = v


@njit(cache=True)
def _level_positions(m, s, pos0, hist_off, hist_step, hist_pos, out):
    for i in range(m):
        lo, hi = hist_off[i], hist_off[i + 1]
        # the last entry with step < s (positions after the collapses already made)
        while lo < hi:
            mid = (lo + hi) >> 1
            if hist_step[mid] < s:
                lo = mid + 1
            else:
                hi = mid
        if lo > hist_off[i]:
            out[i, 0], out[i, 1], out[i, 2] = hist_pos[lo - 1, 0], hist_pos[lo - 1, 1], hist_pos[lo - 1, 2]
        else:
            out[i, 0], out[i, 1], out[i, 2] = pos0[i, 0], pos0[i, 1], pos0[i, 2]


@dataclass(frozen=True)
class Collapse:
    """The next collapse from a level: vertex `removed` merges into `kept` (ids in the level's
    vertex buffer), with the method's cost."""

    removed: int
    kept: int
    cost: float


@dataclass(eq=False)
class Geomorph:
    """Fine-level faces over positions moving from the coarse level's (t = 0) to the fine's (1)."""

    faces: np.ndarray
    coarse_positions: np.ndarray
    fine_positions: np.ndarray

    def at(self, t: float) -> np.ndarray:
        t = float(t)
        if not 0.0 <= t <= 1.0:
            raise GeometryError(f"geomorph parameter t must lie in [0, 1], got {t}")
        return self.coarse_positions + t * (self.fine_positions - self.coarse_positions)


class ProgressiveMesh:
    """Hoppe 1996's progressive mesh of `mesh` for method "melax" or "qem" (options as for
    simplify): levels from the base mesh M0 (where no legal collapse is left) to the input Mn."""

    def __init__(self, mesh: TriMesh, method: str = "melax", **options):
        self.method, self.options = method, dict(options)
        d = decimate(mesh, method, 0, **options)
        rec = self.record = d.record
        n, steps = mesh.n_vertices, rec.n_steps
        alive = np.ones(n, dtype=bool)
        alive[rec.removed] = False
        order = np.concatenate([np.flatnonzero(alive), rec.removed[::-1]])
        rank = np.empty(n, dtype=np.int64)
        rank[order] = np.arange(n)
        self.vertex_order = order  # buffer slot -> input vertex
        self.parent = np.arange(n, dtype=np.int64)
        self.parent[rank[rec.removed]] = rank[rec.kept]
        self.positions0 = mesh.positions[order]
        fo = np.argsort(-rec.face_death, kind="stable")  # never-dying faces (int32 max) first
        self.faces = rank[mesh.faces[fo]]
        # history of moved positions per buffer slot, in step order
        key = rank[rec.kept]
        h = np.argsort(key, kind="stable")
        self._hist_off = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(key, minlength=n), out=self._hist_off[1:])
        self._hist_step = h.astype(np.int64)  # steps are 0..S-1 in record order
        self._hist_pos = rec.position[h]
        self.n_steps = steps
        # faces alive after s collapses, s = 0..S
        self.face_counts = mesh.n_faces - np.concatenate([[0], np.cumsum(rec.faces_removed)])
        self._q0 = None

    @property
    def n_max_faces(self) -> int:
        return int(self.face_counts[0])

    @property
    def n_min_faces(self) -> int:
        return int(self.face_counts[-1])

    def steps_for(self, target_faces: int) -> int:
        """Collapses made to reach at most target_faces faces (as simplify stops), capped at M0."""
        # face_counts does not increase: the first s with face_counts[s] <= target, by bisection
        s = int(np.searchsorted(-self.face_counts, -int(target_faces), side="left"))
        return min(s, self.n_steps)

    def level_arrays(self, target_faces: int) -> tuple[np.ndarray, np.ndarray]:
        """(positions (m, 3), faces (f, 3)) of the level with at most target_faces faces."""
        return self._arrays(self.steps_for(target_faces))

    def _arrays(self, s: int):
        m = len(self.positions0) - s
        nf = int(self.face_counts[s])
        faces = np.empty((nf, 3), dtype=np.int64)
        _representatives(self.faces[:nf].reshape(-1), m, self.parent, faces.reshape(-1))
        pos = np.empty((m, 3))
        _level_positions(m, s, self.positions0, self._hist_off, self._hist_step, self._hist_pos, pos)
        return pos, faces

    def level(self, target_faces: int) -> TriMesh:
        """The level as a TriMesh (its vertex buffer keeps the unused vertices of the prefix)."""
        return TriMesh(*self.level_arrays(target_faces))

    def geomorph(self, coarse_faces: int, fine_faces: int) -> Geomorph:
        """Interpolation from the coarse level to the fine one (coarse_faces <= fine_faces)."""
        sc, sf = self.steps_for(coarse_faces), self.steps_for(fine_faces)
        if sc < sf:
            raise GeometryError(f"geomorph: coarse_faces ({coarse_faces}) must not exceed fine_faces ({fine_faces})")
        pc, _ = self._arrays(sc)
        pf, ff = self._arrays(sf)
        rep = np.empty(len(pf), dtype=np.int64)
        _representatives(np.arange(len(pf)), len(pc), self.parent, rep)
        return Geomorph(ff, pc[rep], pf)

    def next_collapse(self, target_faces: int) -> Collapse | None:
        """The collapse that leads from this level to the next coarser one, or None at M0."""
        s = self.steps_for(target_faces)
        if s >= self.n_steps:
            return None
        r = self.record
        m = len(self.positions0) - s
        return Collapse(m - 1, int(np.flatnonzero(self.vertex_order == r.kept[s])[0]), float(r.cost[s]))

    def edge_costs(self, target_faces: int) -> tuple[np.ndarray, np.ndarray]:
        """((E, 2) edges, (E,) cost) of the level's edges by the method's cost: QEM's with the
        quadrics accumulated so far, Melax's cheaper direction (for a heatmap)."""
        pos, faces = self.level_arrays(target_faces)
        level = TriMesh(pos, faces)
        if self.method == "qem":
            if self._q0 is None:  # the input's quadrics, once: a level's are sums of them
                prep = prepare(TriMesh(self.positions0, self.faces), "qem")
                self._q0 = vertex_quadrics(prep, float(self.options.get("boundary_weight", 100.0)),
                                           self.options.get("weighting", DEFAULT_WEIGHTING))
            rep = np.empty(len(self._q0), dtype=np.int64)
            _representatives(np.arange(len(self._q0)), len(pos), self.parent, rep)
            q = np.zeros((len(pos), 10))
            np.add.at(q, rep, self._q0)
            edges = edge_table(faces.reshape(-1), np.full(len(faces), 3), len(pos), tri_next(len(faces))).edges
            return edges, qem_edge_costs(q, pos, edges)
        return melax_edge_costs(level)
