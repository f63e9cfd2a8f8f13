"""Checks and statistics of polygon meshes, on top of the mesh core (geometry/connectivity/).

Reported rather than raised, for a stats panel and for tests:
- counts V, E, F and χ = V − E + F. V counts the vertices faces use: a file's unused `v` lines
  are reported on their own (`unreferenced_vertices`) and left out of V, χ and the genus, so
  the numbers describe the surface and not the file;
- components (through shared edges), boundary edges and loops, closedness;
- two kinds of non-manifold vertex, each named for what it counts: endpoints of an edge with
  more than two faces (`non_manifold_edge_vertices`), and vertices whose faces form several
  fans (`multi_fan_vertices`, a bow-tie's centre); a mesh is manifold when it has neither and
  no edge of more than two faces;
- orientation: edges whose two faces run them the same way (`inconsistent_edges`: the file
  disagrees with itself, which orient_consistently repairs) versus components that no choice
  of orientation can fix (`non_orientable_components`, a Möbius strip);
- genus per component, from χ = 2 − 2g − b for a connected orientable surface with b boundary
  loops; None where a component is not an orientable manifold;
- duplicated vertices, degenerate faces, extraordinary vertices, valence and face-size
  histograms.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .connectivity import connected_components
from .connectivity.halfedge import HalfEdgeMesh
from .connectivity.orientation import orient_faces
from .polymesh import PolyMesh

# a face whose Newell area vector is this small relative to its perimeter squared has no area
_DEGENERATE_AREA = 1e-12


@dataclass
class MeshStats:
    """What `mesh_stats` finds; arrays list the offending elements, counts are ints."""

    n_vertices: int  # vertices used by faces (the V of χ)
    n_edges: int
    n_faces: int
    euler_characteristic: int  # V − E + F over the vertices faces use
    n_components: int
    n_boundary_edges: int
    n_boundary_loops: int
    genus: int | None  # sum over components; None when some component is not an orientable manifold
    component_genus: list
    is_closed: bool
    is_manifold: bool
    is_orientable: bool
    is_consistently_oriented: bool
    non_manifold_edges: np.ndarray  # (k, 2) edges of more than two faces
    non_manifold_edge_vertices: np.ndarray  # endpoints of those edges
    multi_fan_vertices: np.ndarray  # vertices whose faces form more than one fan
    inconsistent_edges: np.ndarray  # (k, 2) edges two faces run in the same direction
    non_orientable_components: int
    duplicated_vertices: np.ndarray  # (k, 2): vertex j repeats the position of vertex i < j
    degenerate_faces: np.ndarray
    unreferenced_vertices: np.ndarray
    extraordinary_vertices: np.ndarray
    regular_valence: tuple  # (interior, boundary)
    valence_histogram: dict = field(default_factory=dict)
    face_size_histogram: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """Plain numbers for a stats panel; the keys say what each one counts."""
        return {
            "V (used by faces)": self.n_vertices,
            "E": self.n_edges,
            "F": self.n_faces,
            "χ = V − E + F": self.euler_characteristic,
            "genus": self.genus,
            "components": self.n_components,
            "boundary edges": self.n_boundary_edges,
            "boundary loops": self.n_boundary_loops,
            "unused vertices": len(self.unreferenced_vertices),
            "non-manifold edges (> 2 faces)": len(self.non_manifold_edges),
            "vertices on non-manifold edges": len(self.non_manifold_edge_vertices),
            "vertices with several fans": len(self.multi_fan_vertices),
            "inconsistently oriented edges": len(self.inconsistent_edges),
            "non-orientable components": self.non_orientable_components,
            "duplicated vertices": len(self.duplicated_vertices),
            "degenerate faces": len(self.degenerate_faces),
            "extraordinary vertices": len(self.extraordinary_vertices),
            "valences": dict(self.valence_histogram),
            "face sizes": dict(self.face_size_histogram),
        }


def _duplicated_vertices(p: np.ndarray) -> np.ndarray:
    if len(p) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    # + 0.0 turns -0.0 into 0.0, so rows compare by value and not by bit pattern
    _, first, inverse = np.unique(p + 0.0, axis=0, return_index=True, return_inverse=True)
    rep = first[inverse.reshape(-1)]
    dup = np.flatnonzero(rep != np.arange(len(p)))
    return np.stack([rep[dup], dup], axis=1)


def _degenerate_faces(poly: PolyMesh) -> np.ndarray:
    if poly.n_faces == 0:
        return np.zeros(0, dtype=np.int64)
    fi, cf = poly.face_indices, poly.corner_face
    # a repeated vertex: next to itself (all a triangle can do), or anywhere in a bigger face
    repeated = cf[fi == fi[poly.corner_next]]
    big = np.flatnonzero(poly.face_sizes[cf] > 3)
    if big.size:
        key = cf[big] * max(poly.n_vertices, 1) + fi[big]
        key.sort()
        repeated = np.concatenate([repeated, key[1:][key[1:] == key[:-1]] // max(poly.n_vertices, 1)])
    area2 = poly.area_vectors()
    p, q = poly.positions[fi], poly.positions[fi[poly.corner_next]]
    perim = np.bincount(cf, weights=np.linalg.norm(q - p, axis=1), minlength=poly.n_faces)
    flat = np.linalg.norm(area2, axis=1) <= _DEGENERATE_AREA * perim**2
    return np.union1d(repeated, np.flatnonzero(flat)).astype(np.int64)


def mesh_stats(mesh) -> MeshStats:
    """Counts and checks for the stats panel; reports problems instead of raising."""
    he = mesh if isinstance(mesh, HalfEdgeMesh) else HalfEdgeMesh(mesh)
    poly = he.mesh
    n_all, e, f = he.n_vertices, he.n_edges, he.n_faces
    val = he.valence()
    referenced = np.zeros(n_all, dtype=bool)
    referenced[poly.face_indices] = True
    v = int(np.count_nonzero(referenced))

    non_manifold_e = np.flatnonzero(he.edge_face_count > 2)
    nm_edge_vertices = np.unique(he.edges[non_manifold_e])
    fans = he.vertex_fans()
    multi_fan = np.flatnonzero(fans > 1)
    n_boundary_edges = int(np.count_nonzero(he.edge_face_count == 1))
    n_loops, loop_label = he.boundary_loop_labels()
    orient = orient_faces(poly, he.table, outward=False)

    _, vlabel = connected_components(n_all, he.edges[:, 0], he.edges[:, 1])
    comp_ids, comp_of_vertex = np.unique(vlabel[referenced], return_inverse=True)
    n_comp = len(comp_ids)
    # χ and boundary loops per component, to get each component's genus
    remap = np.full(n_all, -1, dtype=np.int64)
    remap[referenced] = comp_of_vertex.reshape(-1)
    vc = np.bincount(remap[referenced], minlength=n_comp)
    ec = np.bincount(remap[he.edges[:, 0]], minlength=n_comp) if e else np.zeros(n_comp, int)
    face_comp = remap[poly.face_indices[poly.face_offsets[:-1]]] if f else np.zeros(0, int)
    fc = np.bincount(face_comp, minlength=n_comp)
    bc = np.zeros(n_comp, dtype=np.int64)
    if n_loops:
        loop_vertex = np.zeros(n_loops, dtype=np.int64)
        loop_vertex[loop_label] = he.origin[he.n_inner :]
        bc = np.bincount(remap[loop_vertex], minlength=n_comp)
    chi_c = vc - ec + fc
    # a component gets a genus when it is an orientable 2-manifold (its file may still disagree
    # with itself on orientation: that is repairable and does not change the surface)
    bad = np.zeros(n_comp, dtype=bool)
    bad[remap[he.edges[non_manifold_e, 0]]] = True
    bad[remap[multi_fan]] = True
    bad[face_comp[~orient.orientable[orient.component]]] = True
    twice_g = 2 - chi_c - bc
    comp_genus = [None if bad[i] or twice_g[i] % 2 else int(twice_g[i] // 2) for i in range(n_comp)]
    genus = None if any(g is None for g in comp_genus) else int(sum(comp_genus))

    tri_only = poly.n_faces > 0 and poly.is_triangles
    reg = (6, 4) if tri_only else (4, 3)
    on_boundary = he.boundary_vertex_mask()
    expected = np.where(on_boundary, reg[1], reg[0])
    extraordinary = np.flatnonzero(referenced & (fans <= 1) & (val != expected))
    vals, counts = np.unique(val[referenced], return_counts=True)

    return MeshStats(
        n_vertices=v,
        n_edges=e,
        n_faces=f,
        euler_characteristic=v - e + f,
        n_components=n_comp,
        n_boundary_edges=n_boundary_edges,
        n_boundary_loops=n_loops,
        genus=genus,
        component_genus=comp_genus,
        is_closed=n_boundary_edges == 0,
        is_manifold=len(non_manifold_e) == 0 and len(multi_fan) == 0,
        is_orientable=orient.n_non_orientable == 0,
        is_consistently_oriented=len(he.inconsistent_edges) == 0,
        non_manifold_edges=he.edges[non_manifold_e],
        non_manifold_edge_vertices=nm_edge_vertices,
        multi_fan_vertices=multi_fan,
        inconsistent_edges=he.edges[he.inconsistent_edges],
        non_orientable_components=orient.n_non_orientable,
        duplicated_vertices=_duplicated_vertices(poly.positions),
        degenerate_faces=_degenerate_faces(poly),
        unreferenced_vertices=np.flatnonzero(~referenced),
        extraordinary_vertices=extraordinary,
        regular_valence=reg,
        valence_histogram={int(a): int(b) for a, b in zip(vals, counts)},
        face_size_histogram=poly.face_size_histogram(),
    )
