"""What an edge-collapse simplification returns: the mesh, and the collapse sequence behind it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ._engine import replay_attributes
from ._prepare import compact
from .wedges import carry_corner_attributes, representatives


@dataclass(eq=False)
class CollapseRecord:
    """The collapses in the order they were made: step s merged removed[s] into kept[s], which
    moved to position[s]; cost[s] is the method's cost; faces_removed[s] is 2 inside, 1 on a
    boundary; face_death[f] the step at which input face f vanished (int32 max: never)."""

    n_vertices: int
    n_edges: int
    n_faces: int
    kept: np.ndarray
    removed: np.ndarray
    cost: np.ndarray
    position: np.ndarray
    t: np.ndarray  # where position lies along the edge, 0 at kept, 1 at removed
    faces_removed: np.ndarray
    face_death: np.ndarray

    @property
    def n_steps(self) -> int:
        return len(self.kept)

    def counts(self) -> dict:
        """V, E, F and χ before step 0 and after every step ((S + 1,) arrays each). A collapse
        removes 1 vertex, 1 + (common neighbours) edges and its shared faces: inside, 1, 3, 2."""
        s = np.arange(self.n_steps + 1)
        df = np.concatenate([[0], np.cumsum(self.faces_removed)])
        # edges lost = the collapsed edge + one per common neighbour (= per shared face, the link condition)
        de = np.concatenate([[0], np.cumsum(1 + self.faces_removed)])
        v, e, f = self.n_vertices - s, self.n_edges - de, self.n_faces - df
        return {"V": v, "E": e, "F": f, "chi": v - e + f}


@dataclass(eq=False)
class Decimation:
    """A simplified mesh, the original id of each of its vertices, attributes carried along:
    per vertex (attributes, along each collapsed edge) and per corner (corner_attributes, name ->
    (values (W, d), index (F, 3)), wedges.py)."""

    mesh: TriMesh
    vertex_ids: np.ndarray
    record: CollapseRecord
    attributes: dict = field(default_factory=dict)
    corner_attributes: dict = field(default_factory=dict)


def check_attributes(attributes, n_vertices: int) -> dict:
    out = {}
    for name, a in (attributes or {}).items():
        arr = np.array(a, dtype=np.float64)
        if arr.ndim == 1:
            arr = arr[:, None]
        if arr.ndim != 2 or len(arr) != n_vertices:
            raise GeometryError(f"attribute {name!r} must have one row per vertex ({n_vertices}), "
                                f"got shape {np.shape(a)}")
        out[name] = arr
    return out


def finish(positions, faces, t_alive, record: CollapseRecord, attributes: dict, original: TriMesh | None = None,
           corner_attributes: dict | None = None) -> Decimation:
    mesh, ids = compact(positions, faces[t_alive])
    carried = {}
    for name, a in attributes.items():
        carried[name] = replay_attributes(a.copy(), record.kept, record.removed, record.t)[ids]
    corners = {}
    if corner_attributes:
        out_of = np.full(len(positions), -1, dtype=np.int64)
        out_of[ids] = np.arange(len(ids))
        rep = representatives(len(positions), record.kept, record.removed)
        corners = carry_corner_attributes(original.positions, original.faces, rep, out_of, np.flatnonzero(t_alive),
                                          mesh.positions, mesh.faces, corner_attributes)
    return Decimation(mesh, ids, record, carried, corners)
