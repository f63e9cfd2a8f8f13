"""Half-edge connectivity and mesh checks: shipped assets against PROVENANCE, hand-made broken
meshes, half-edge invariants, and components against scipy."""

import re
from pathlib import Path

import numpy as np
import pytest

from geometry.connectivity import connected_components, edge_table
from geometry.connectivity.halfedge import HalfEdgeMesh
from geometry.meshcheck import mesh_stats
from geometry.obj import read_obj
from geometry.mesh import TriMesh
from geometry.polymesh import PolyMesh
from geometry.primitives import cube, grid, icosahedron, icosphere, tetrahedron

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def topology_rows():
    """file, components, boundary edges, watertight, manifold, χ, genus (None when not listed)."""
    rows = []
    for line in (ASSETS / "PROVENANCE.md").read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 8 or not cells[0].endswith(".obj"):
            continue
        watertight, manifold = (c.strip() == "yes" for c in cells[5].split("/"))
        chi = re.match(r"(-?\d+)(?:\s*\(g(\d+)\))?", cells[6])
        genus = int(chi.group(2)) if chi.group(2) else None
        rows.append(pytest.param(cells[0], int(cells[3].split()[0]), int(cells[4]), watertight, manifold,
                                 int(chi.group(1)), genus, id=cells[0]))
    return rows


@pytest.mark.parametrize("name, comps, boundary, watertight, manifold, chi, genus", topology_rows())
def test_asset_topology_matches_provenance(name, comps, boundary, watertight, manifold, chi, genus):
    s = mesh_stats(read_obj(ASSETS / name))
    assert s.n_components == comps
    assert s.n_boundary_edges == boundary
    assert s.is_closed == watertight and s.is_manifold == manifold
    assert s.euler_characteristic == chi
    if genus is not None:
        assert s.genus == genus
    # PROVENANCE: no degenerate faces, no inconsistent orientation, only suzanne repeats positions
    assert len(s.degenerate_faces) == 0 and s.is_consistently_oriented
    assert len(s.duplicated_vertices) == (2 if name == "suzanne.obj" else 0)
    assert len(s.unreferenced_vertices) == 0


def test_bob_is_a_torus_and_suzanne_has_four_holes():
    bob = mesh_stats(read_obj(ASSETS / "bob" / "bob_tri.obj"))
    assert bob.genus == 1 and bob.euler_characteristic == 0
    suz = mesh_stats(read_obj(ASSETS / "suzanne.obj"))
    # head with two eye sockets (χ = 2 - 2 = 0) and two open eyeballs (discs, χ = 1 each)
    assert suz.n_boundary_loops == 4 and suz.component_genus == [0, 0, 0]
    assert suz.duplicated_vertices.tolist() == [[14, 113], [15, 114]]


def quad_torus(nu=8, nv=6, R=1.0, r=0.4, shift=(0.0, 0.0, 0.0)):
    u, v = np.meshgrid(np.arange(nu) * 2 * np.pi / nu, np.arange(nv) * 2 * np.pi / nv, indexing="ij")
    p = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    q = np.stack([i * nv + j, (i + 1) % nu * nv + j, (i + 1) % nu * nv + (j + 1) % nv, i * nv + (j + 1) % nv], -1)
    return PolyMesh.from_faces(p.reshape(-1, 3) + shift, q.reshape(-1, 4))


def disjoint(*meshes):
    p, fi, sz, off = [], [], [], 0
    for m in meshes:
        m = m if isinstance(m, PolyMesh) else PolyMesh.from_trimesh(m)
        p.append(m.positions), fi.append(m.face_indices + off), sz.append(m.face_sizes)
        off += m.n_vertices
    return PolyMesh(np.concatenate(p), np.concatenate(fi), np.concatenate(sz))


@pytest.mark.parametrize(
    "mesh, chi, genus, comps",
    [
        (tetrahedron(), 2, 0, 1),
        (icosphere(2), 2, 0, 1),
        (quad_torus(), 0, 1, 1),
        (disjoint(quad_torus(), quad_torus(shift=(5, 0, 0))), 0, 2, 2),
        (disjoint(cube(), icosahedron(), tetrahedron()), 6, 0, 3),
    ],
    ids=["tetrahedron", "icosphere", "torus", "two-tori", "three-spheres"],
)
def test_euler_genus_components_of_closed_surfaces(mesh, chi, genus, comps):
    s = mesh_stats(mesh)
    assert (s.euler_characteristic, s.genus, s.n_components) == (chi, genus, comps)
    assert s.is_closed and s.is_manifold and s.n_boundary_loops == 0


def test_open_grid_reports_its_boundary_loop():
    nx, ny = 5, 3
    g = grid(nx, ny)
    s = mesh_stats(g)
    assert s.n_boundary_edges == 2 * (nx + ny) and s.n_boundary_loops == 1
    assert s.euler_characteristic == 1 and s.genus == 0 and not s.is_closed and s.is_manifold
    (loop,) = HalfEdgeMesh(g).boundary_loops()
    sides = np.sort(g.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    edges, count = np.unique(sides, axis=0, return_counts=True)
    assert sorted(loop.tolist()) == np.unique(edges[count == 1]).tolist()
    # consecutive loop vertices are boundary edges, traversed against the faces' orientation
    directed = {tuple(f[[k, (k + 1) % 3]]) for f in g.faces for k in range(3)}
    for a, b in zip(loop, np.roll(loop, -1)):
        assert (b, a) in directed and (a, b) not in directed


def test_hand_made_non_manifold_edge_is_reported():
    # three triangles on edge (0, 1): a "book" with three pages
    p = np.array([(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1)], dtype=float)
    m = TriMesh(p, [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    s = mesh_stats(m)
    assert s.non_manifold_edges.tolist() == [[0, 1]]
    assert not s.is_manifold and s.genus is None
    # the three pages form one fan at each end of the spine: only the edge's endpoints count
    assert s.non_manifold_edge_vertices.tolist() == [0, 1] and len(s.multi_fan_vertices) == 0
    he = HalfEdgeMesh(m)
    assert he.edge_face_count[np.flatnonzero((he.edges == [0, 1]).all(1))[0]] == 3


def test_bowtie_vertex_is_non_manifold():
    p = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (-1, 0, 0), (-1, -1, 0)], dtype=float)
    s = mesh_stats(TriMesh(p, [(0, 1, 2), (0, 3, 4)]))
    assert s.multi_fan_vertices.tolist() == [0] and len(s.non_manifold_edges) == 0
    assert len(s.non_manifold_edge_vertices) == 0
    assert not s.is_manifold and s.genus is None and s.n_components == 1


def test_flipped_face_makes_inconsistent_edges():
    c = cube()
    faces = c.faces.copy()
    faces[0] = faces[0, ::-1]
    s = mesh_stats(TriMesh(c.positions, faces))
    assert len(s.inconsistent_edges) == 3 and not s.is_consistently_oriented
    # the surface is still an orientable sphere: only the file disagrees with itself
    assert s.is_orientable and s.is_manifold and s.genus == 0
    assert s.is_closed  # every edge still has two faces


def test_duplicates_degenerate_and_unreferenced():
    p = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (-0.0, 0, 0), (2, 0, 0), (9, 9, 9)], dtype=float)
    faces = [(0, 1, 2), (3, 2, 1), (0, 1, 4), (1, 1, 2)]  # (0, 1, 4) is flat: collinear points
    s = mesh_stats(PolyMesh.from_faces(p, faces))
    assert s.duplicated_vertices.tolist() == [[0, 3]]  # -0.0 equals 0.0
    assert s.degenerate_faces.tolist() == [2, 3]
    assert s.unreferenced_vertices.tolist() == [5]


def test_valences_and_extraordinary_vertices():
    ico = mesh_stats(icosahedron())
    assert ico.valence_histogram == {5: 12} and len(ico.extraordinary_vertices) == 12
    sphere = mesh_stats(icosphere(3))
    assert sphere.valence_histogram == {5: 12, 6: 630} and len(sphere.extraordinary_vertices) == 12
    torus = mesh_stats(quad_torus())
    assert torus.regular_valence == (4, 3) and len(torus.extraordinary_vertices) == 0
    g = mesh_stats(grid(4, 4))
    # the grid's two corners on its diagonal have valence 2 and the other two 3: all irregular
    assert g.regular_valence == (6, 4) and len(g.extraordinary_vertices) == 4
    cage = mesh_stats(read_obj(ASSETS / "spot" / "spot_control_mesh.obj"))
    assert cage.face_size_histogram == {3: 4, 4: 160, 5: 16}
    assert sum(cage.valence_histogram.values()) == 188


def _random_mesh(seed):
    rng = np.random.default_rng(seed)
    m = icosphere(2)
    keep = rng.random(m.n_faces) > 0.15  # holes, so there are boundary loops
    sizes = [3] * int(keep.sum())
    return PolyMesh(m.positions, m.faces[keep].ravel(), np.array(sizes))


@pytest.mark.parametrize("mesh", [_random_mesh(0), _random_mesh(1), quad_torus(), grid(3, 2),
                                  PolyMesh.from_faces(np.eye(3).tolist() + [[1, 1, 1], [0, 0, 0]],
                                                      [[0, 1, 3], [0, 3, 4, 2]])],
                         ids=["holes0", "holes1", "torus", "grid", "mixed"])
def test_halfedge_invariants(mesh):
    he = HalfEdgeMesh(mesh)
    h = np.arange(he.n_halfedges)
    paired = he.twin >= 0
    assert (he.twin[he.twin[paired]] == h[paired]).all()
    assert (he.origin[he.twin[paired]] == he.target[paired]).all()
    assert (he.target == he.origin[he.next]).all()
    assert (he.prev[he.next] == h).all()
    inner = h < he.n_inner
    assert (he.face[he.next[inner]] == he.face[inner]).all() and (he.face[~inner] == -1).all()
    # each undirected edge: its half-edges name it
    assert (np.sort(he.edges[he.edge], axis=1) == np.sort(np.stack([he.origin, he.target], 1), axis=1)).all()
    # one-rings agree with a plain set construction
    offsets, nbrs = he.vertex_neighbors()
    sets = [set() for _ in range(he.n_vertices)]
    for a, b in he.edges.tolist():
        sets[a].add(b), sets[b].add(a)
    rings = [sorted(nbrs[offsets[v] : offsets[v + 1]].tolist()) for v in range(he.n_vertices)]
    assert rings == [sorted(s) for s in sets]
    assert he.valence().tolist() == [len(s) for s in sets]
    # edge -> faces: each face listed for an edge really has that edge
    ef = he.edge_faces()
    for e, (a, b) in enumerate(he.edges.tolist()):
        for f in ef[e][ef[e] >= 0]:
            ring = he.mesh.face(f).tolist()
            assert {a, b} <= set(ring)
    # boundary loops: the vertex lists cover the boundary half-edges
    loops = he.boundary_loops()
    assert sum(len(loop) for loop in loops) == he.n_halfedges - he.n_inner
    assert len(loops) == he.boundary_loop_labels()[0]


def test_edge_table_groups_corners_by_edge():
    m = PolyMesh.from_trimesh(icosphere(1))
    et = edge_table(m.face_indices, m.face_sizes, m.n_vertices)
    assert (et.face_count == 2).all() and et.n_edges == 120
    a, b = m.face_indices, m.face_indices[m.corner_next]
    assert (np.sort(np.stack([a, b], 1), 1) == et.edges[et.corner_edge]).all()
    grouped = et.corner_edge[et.order]
    assert (np.diff(grouped) >= 0).all() and (grouped[et.start] == np.arange(et.n_edges)).all()


def test_connected_components_closed_forms():
    n, labels = connected_components(10, [0, 1, 5, 7], [1, 2, 6, 7])
    assert n == 7  # {0,1,2}, {5,6}, {7}, and 3, 4, 8, 9 alone
    assert labels[0] == labels[1] == labels[2] and labels[5] == labels[6] and len(set(labels.tolist())) == 7
    # a long path in shuffled order still becomes one component
    rng = np.random.default_rng(3)
    perm = rng.permutation(5000)
    n, labels = connected_components(5000, perm[:-1], perm[1:])
    assert n == 1 and (labels == 0).all()
    assert connected_components(0, [], [])[0] == 0


def test_connected_components_match_scipy():
    sparse = pytest.importorskip("scipy.sparse")
    csgraph = pytest.importorskip("scipy.sparse.csgraph")
    rng = np.random.default_rng(11)
    for _ in range(20):
        n = int(rng.integers(1, 400))
        k = int(rng.integers(0, 2 * n))
        a, b = rng.integers(0, n, k), rng.integers(0, n, k)
        ours_n, ours = connected_components(n, a, b)
        g = sparse.coo_matrix((np.ones(k), (a, b)), shape=(n, n))
        ref_n, ref = csgraph.connected_components(g, directed=False)
        assert ours_n == ref_n
        # same partition: labels correspond one to one
        pairs = set(zip(ours.tolist(), ref.tolist()))
        assert len(pairs) == ref_n


def _fans_by_search(faces, n_vertices):
    """Fans per vertex by a plain graph search: faces around v are neighbours when they share
    another vertex besides v (an edge at v), whatever their orientation."""
    around = [[] for _ in range(n_vertices)]
    for f, tri in enumerate(faces.tolist()):
        for v in tri:
            around[v].append(f)
    out = []
    for v, fs in enumerate(around):
        rest = {f: set(faces[f].tolist()) - {v} for f in fs}
        seen, fans = set(), 0
        for f in fs:
            if f in seen:
                continue
            fans += 1
            stack = [f]
            while stack:
                g = stack.pop()
                if g in seen:
                    continue
                seen.add(g)
                stack += [h for h in fs if h not in seen and rest[h] & rest[g]]
        out.append(fans)
    return np.array(out)


def test_vertex_fans_agree_with_a_graph_search_on_glued_and_flipped_meshes():
    # union-find over corner links (vertex_fans) against a plain search, on meshes with holes,
    # vertices glued into bowties and edges of three or more faces, and randomly flipped faces
    rng = np.random.default_rng(0)
    for _ in range(25):
        ico = icosphere(2)
        faces = ico.faces[rng.random(ico.n_faces) > 0.5 * rng.random()]
        remap = np.arange(ico.n_vertices)
        for a, b in rng.integers(0, ico.n_vertices, (3, 2)):
            remap[remap == b] = a
        faces = remap[faces]
        faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])]
        flip = rng.random(len(faces)) < 0.3
        faces[flip] = faces[flip][:, ::-1]
        he = HalfEdgeMesh(TriMesh(ico.positions, faces))
        assert np.array_equal(he.vertex_fans(), _fans_by_search(faces, ico.n_vertices))
