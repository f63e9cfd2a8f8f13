"""The topology cases the mesh core must get right, on small exact meshes: inconsistently oriented
faces, non-convex polygons, unused vertices, and the two kinds of non-manifold vertex; plus
consistent orientation, and the core's tables against a peer library."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.connectivity import edge_table, face_adjacency, one_rings, vertex_faces
from geometry.connectivity.halfedge import HalfEdgeMesh
from geometry.connectivity.orientation import orient_consistently, orient_faces
from geometry.obj import parse_obj
from geometry.mesh import TriMesh
from geometry.meshcheck import mesh_stats
from geometry.polymesh import PolyMesh
from geometry.primitives import cube, grid, icosphere, octahedron

SQUARE = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], dtype=float)


# -- 1. inconsistently oriented faces are not non-manifold ------------------------------------

def test_flipped_square_has_one_boundary_loop_and_is_manifold():
    m = TriMesh(SQUARE, [(0, 1, 2), (0, 3, 2)])  # the second triangle runs the wrong way
    s = mesh_stats(m)
    assert s.n_boundary_loops == 1 and s.n_boundary_edges == 4
    assert len(s.multi_fan_vertices) == 0 and len(s.non_manifold_edge_vertices) == 0
    assert s.is_manifold and s.is_orientable and not s.is_consistently_oriented
    assert s.inconsistent_edges.tolist() == [[0, 2]]
    assert s.genus == 0 and s.euler_characteristic == 1
    (loop,) = HalfEdgeMesh(m).boundary_loops()
    assert sorted(loop.tolist()) == [0, 1, 2, 3]
    # consecutive loop vertices are the square's sides, never its diagonal
    sides = {frozenset(p) for p in [(0, 1), (1, 2), (2, 3), (3, 0)]}
    assert {frozenset(p) for p in zip(loop.tolist(), np.roll(loop, -1).tolist())} == sides


def test_the_consistent_square_is_the_same_apart_from_orientation():
    good, bad = mesh_stats(TriMesh(SQUARE, [(0, 1, 2), (0, 2, 3)])), mesh_stats(TriMesh(SQUARE, [(0, 1, 2), (0, 3, 2)]))
    assert good.is_consistently_oriented and not bad.is_consistently_oriented
    for key in ("n_boundary_loops", "n_boundary_edges", "euler_characteristic", "genus", "is_manifold"):
        assert getattr(good, key) == getattr(bad, key), key


def test_orient_consistently_repairs_the_square_keeping_the_first_face():
    fixed, info = orient_consistently(TriMesh(SQUARE, [(0, 1, 2), (0, 3, 2)]))
    assert info.flip.tolist() == [False, True] and info.n_non_orientable == 0
    assert fixed.faces.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert mesh_stats(fixed).is_consistently_oriented


@pytest.mark.parametrize("seed", range(5))
def test_orient_consistently_undoes_random_flips_and_turns_closed_parts_outward(seed):
    rng = np.random.default_rng(seed)
    a, b = icosphere(2), octahedron()
    # two closed components, the second one inside out, then random faces flipped in both
    p = np.concatenate([a.positions, b.positions + 5.0])
    faces = np.concatenate([a.faces, b.faces[:, ::-1] + a.n_vertices])
    flip = rng.random(len(faces)) < 0.4
    messy = faces.copy()
    messy[flip] = messy[flip][:, ::-1]
    assert not mesh_stats(TriMesh(p, messy)).is_consistently_oriented
    fixed, info = orient_consistently(TriMesh(p, messy))
    s = mesh_stats(fixed)
    assert s.is_consistently_oriented and info.closed.all() and info.n_components == 2
    # every face is back as in the outward original (the same cyclic order)
    original = np.concatenate([a.faces, b.faces + a.n_vertices])
    def canon(f):
        return np.array([np.roll(t, -int(np.argmin(t))) for t in f])
    assert np.array_equal(canon(fixed.faces), canon(original))
    assert TriMesh(a.positions, fixed.faces[: a.n_faces]).signed_volume() > 0


def test_open_mesh_is_oriented_like_its_first_face_and_polygons_keep_their_first_corner():
    g = grid(3, 2)
    faces = g.faces.copy()
    faces[[0, 4]] = faces[[0, 4]][:, ::-1]  # face 0 itself flipped: the grid then faces -z
    fixed, info = orient_consistently(TriMesh(g.positions, faces), outward=True)
    assert not info.closed.any() and mesh_stats(fixed).is_consistently_oriented
    assert fixed.faces[0].tolist() == faces[0].tolist()  # open: nothing says which side is out
    poly = PolyMesh.from_faces(SQUARE.tolist() + [[2, 0, 0], [2, 1, 0]], [[0, 1, 2, 3], [1, 2, 5, 4]])
    fixed_poly, info = orient_consistently(poly)
    assert info.flip.tolist() == [False, True]
    assert fixed_poly.face(1).tolist() == [1, 4, 5, 2]  # (a, b, c, d) -> (a, d, c, b)


def _moebius(n=12):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    p = []
    for s in (-0.3, 0.3):
        p.append(np.stack([(1 + s * np.cos(t / 2)) * np.cos(t), (1 + s * np.cos(t / 2)) * np.sin(t),
                           s * np.sin(t / 2)], 1))
    p = np.concatenate(p)
    faces = []
    for i in range(n):
        j = (i + 1) % n
        a, b, c, d = i, j, n + j, n + i
        if j == 0:  # the half twist: the strip's sides swap where it closes
            b, c = n, 0
        faces += [(a, b, c), (a, c, d)]
    return TriMesh(p, faces)


def test_a_moebius_strip_is_non_orientable_and_left_as_it_is():
    m = _moebius()
    s = mesh_stats(m)
    assert s.non_orientable_components == 1 and not s.is_orientable and s.genus is None
    assert s.is_manifold and s.n_boundary_loops == 1  # one boundary circle, twice around
    fixed, info = orient_consistently(m)
    assert info.n_non_orientable == 1 and not info.flip.any()
    assert np.array_equal(fixed.faces, m.faces)


# -- 3. unused vertices are counted apart from V, χ and the genus ---------------------------

def test_unused_vertices_are_left_out_of_chi():
    o = octahedron()
    text = "".join(f"v {x} {y} {z}\n" for x, y, z in o.positions.tolist())
    text += "v 9 9 9\nv 8 8 8\nv 7 7 7\nv 6 6 6\n"  # four `v` lines no face uses
    text += "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in o.faces.tolist())
    s = mesh_stats(parse_obj(text.encode(), "unused.obj"))
    assert len(s.unreferenced_vertices) == 4 and s.unreferenced_vertices.tolist() == [6, 7, 8, 9]
    assert (s.n_vertices, s.n_edges, s.n_faces) == (6, 12, 8)
    assert s.euler_characteristic == 2 and s.genus == 0  # not 6 (= 10 − 12 + 8)
    assert s.summary()["unused vertices"] == 4 and s.summary()["χ = V − E + F"] == 2


# -- 4. two meanings of "non-manifold vertex", each under its own name ----------------------

def test_book_edge_and_bowtie_vertex_are_told_apart():
    # a book: three triangles on the spine (0, 1); and, apart from it, a bow-tie at vertex 5
    p = np.array([(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1),
                  (5, 0, 0), (6, 0, 0), (6, 1, 0), (4, 0, 0), (4, -1, 0)], dtype=float)
    m = TriMesh(p, [(0, 1, 2), (1, 0, 3), (0, 1, 4), (5, 6, 7), (5, 8, 9)])
    s = mesh_stats(m)
    assert s.non_manifold_edges.tolist() == [[0, 1]]
    assert s.non_manifold_edge_vertices.tolist() == [0, 1]  # the spine's ends...
    assert s.multi_fan_vertices.tolist() == [5]  # ...form one fan each; the bow-tie two
    summary = s.summary()
    assert summary["vertices on non-manifold edges"] == 2 and summary["vertices with several fans"] == 1
    assert not s.is_manifold and s.genus is None


# -- the core's tables against trimesh ------------------------------------------------------

def test_edges_adjacency_and_rings_match_trimesh():
    trimesh = pytest.importorskip("trimesh")
    m = icosphere(3)
    t = trimesh.Trimesh(m.positions, m.faces, process=False)
    et = edge_table(m.faces.reshape(-1), np.full(m.n_faces, 3), m.n_vertices)
    assert np.array_equal(et.edges, t.edges_unique[np.lexsort(t.edges_unique.T[::-1])])
    ours = face_adjacency(et, np.full(m.n_faces, 3))
    theirs = np.sort(t.face_adjacency, axis=1)
    assert {tuple(x) for x in ours.tolist()} == {tuple(x) for x in theirs.tolist()}
    rings = one_rings(et.edges, m.n_vertices)
    assert all(sorted(rings.row(v).tolist()) == sorted(t.vertex_neighbors[v]) for v in range(m.n_vertices))
    vf = vertex_faces(m.faces.reshape(-1), np.repeat(np.arange(m.n_faces), 3), m.n_vertices)
    for v in range(0, m.n_vertices, 37):
        assert sorted(vf.row(v).tolist()) == sorted(x for x in t.vertex_faces[v] if x >= 0)


def test_orientation_components_follow_manifold_edges():
    c = cube()
    two = TriMesh(np.concatenate([c.positions, c.positions + 3]), np.concatenate([c.faces, c.faces + 8]))
    info = orient_faces(PolyMesh.from_trimesh(two))
    assert info.n_components == 2 and info.closed.all() and not info.flip.any()
    assert info.component.tolist() == [0] * 12 + [1] * 12
