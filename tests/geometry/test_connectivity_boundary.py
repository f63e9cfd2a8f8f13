"""The mesh core's sort-only edge counts and boundary vertices (`edge_counts`,
`boundary_vertex_mask`) against its argsort-based `edge_table`, trimesh's grouping as a peer, and
closed forms (a grid's border, a cap of a sphere)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.connectivity import boundary_vertex_mask, edge_counts, edge_table, sorted_side_keys, tri_next
from geometry.obj import read_obj
from geometry.primitives import grid, icosphere

ASSETS = Path(__file__).resolve().parents[2] / "assets"
FILES = ["bunny.obj", "spot/spot_triangulated.obj", "bob/bob_tri.obj", "blub/blub_triangulated.obj", "suzanne.obj"]


def reference(faces: np.ndarray, n: int):
    """edges, face_count and the boundary mask the way edge_table gives them."""
    t = edge_table(faces.reshape(-1), np.full(len(faces), 3), n, tri_next(len(faces)))
    mask = np.zeros(n, dtype=bool)
    mask[t.edges[t.face_count == 1].ravel()] = True
    return t.edges, t.face_count, mask


def hand_made() -> dict[str, tuple[np.ndarray, int]]:
    s = icosphere(2)
    top = s.faces[s.positions[s.faces].mean(axis=1)[:, 2] > 0.3]  # a cap; the other vertices unused
    flipped = s.faces.copy()
    flipped[::7] = flipped[::7, ::-1]  # inconsistent orientation: interior edges run the same way
    fan3 = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])  # edge (0, 1) has three faces
    return {"cap with unused vertices": (top, s.n_vertices), "inconsistent orientation": (flipped, s.n_vertices),
            "three faces on an edge": (fan3, 6), "one triangle": (np.array([[2, 0, 1]]), 3),
            "a face twice": (np.array([[0, 1, 2], [0, 1, 2]]), 3), "no faces": (np.zeros((0, 3), np.int64), 4),
            "grid": (grid(5, 3).faces, 24),
            "a face repeating a vertex": (np.array([[0, 0, 1], [0, 1, 2], [2, 1, 3]]), 4)}


CASES = {**{f: None for f in FILES}, **hand_made()}


@pytest.mark.parametrize("name", sorted(CASES))
def test_sort_only_counts_and_boundary_equal_the_edge_table(name):
    if CASES[name] is None:
        m = read_obj(ASSETS / name).to_trimesh()
        faces, n = m.faces, m.n_vertices
    else:
        faces, n = CASES[name]
    edges, count, mask = reference(faces, n)
    e2, c2 = edge_counts(faces, n)
    assert np.array_equal(e2, edges) and np.array_equal(c2, count)
    assert e2.dtype == edges.dtype and c2.dtype == count.dtype
    b = boundary_vertex_mask(faces, n)
    assert b.dtype == bool and b.shape == (n,) and np.array_equal(b, mask)
    keys = sorted_side_keys(faces, n)
    assert np.array_equal(boundary_vertex_mask(faces, n, keys), mask)
    assert np.array_equal(edge_counts(faces, n, keys)[1], count)


def test_boundary_closed_forms():
    # a 6 x 4 cell grid: 7 x 5 vertices, of which 2·7 + 2·3 = 20 lie on the border
    g = grid(6, 4)
    b = boundary_vertex_mask(g.faces, g.n_vertices)
    i, j = np.arange(35) % 7, np.arange(35) // 7
    assert np.array_equal(b, (i == 0) | (i == 6) | (j == 0) | (j == 4))
    # a closed mesh has none; the three-face edge is not a boundary, its fins' other edges are
    s = icosphere(3)
    assert not boundary_vertex_mask(s.faces, s.n_vertices).any()
    assert boundary_vertex_mask(np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]), 5).tolist() == [True] * 5
    closed_fan = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [1, 0, 5]])  # (0, 1) four times; rest once
    assert boundary_vertex_mask(closed_fan, 6).tolist() == [True] * 6
    # a tetrahedron without its face (0, 3, 2): the hole's three vertices, not the apex 1
    tet = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3]])
    assert boundary_vertex_mask(tet, 4).tolist() == [True, False, True, True]


@pytest.mark.parametrize("name", ["bunny.obj", "suzanne.obj"])
def test_boundary_equals_trimesh(name):
    trimesh = pytest.importorskip("trimesh")
    m = read_obj(ASSETS / name).to_trimesh()
    t = trimesh.Trimesh(m.positions, m.faces, process=False)
    once = trimesh.grouping.group_rows(t.edges_sorted, require_count=1)
    ref = np.zeros(m.n_vertices, dtype=bool)
    ref[t.edges_sorted[once].ravel()] = True
    assert np.array_equal(boundary_vertex_mask(m.faces, m.n_vertices), ref)


@pytest.mark.parametrize("name", ["spot/spot_triangulated.obj", "cap with unused vertices", "grid", "no faces"])
def test_closed_rings_are_the_one_rings_with_the_vertex_itself(name):
    from geometry.connectivity import one_rings
    from geometry.connectivity.rings import closed_rings

    if CASES[name] is None:
        m = read_obj(ASSETS / name).to_trimesh()
        faces, n = m.faces, m.n_vertices
    else:
        faces, n = CASES[name]
    edges = edge_counts(faces, n)[0]
    ring, closed = one_rings(edges, n), closed_rings(edges, n)
    assert np.array_equal(closed.counts(), ring.counts() + 1)
    # row v of the closed ring: the one-ring with v inserted in order (a vertex with no edges: v alone)
    ref = np.sort(np.concatenate([ring.rows() * n + ring.indices, np.arange(n) * (n + 1)]))
    assert np.array_equal(closed.rows() * n + closed.indices, ref)
    assert all(np.all(np.diff(closed.row(v)) > 0) for v in range(0, n, max(n // 50, 1)))


def test_sorted_side_keys_are_edge_keys_sorted_on_both_sides_of_the_int32_limit():
    """Below 46,341 vertices the keys are formed in int32; above, in int64: both must equal the
    sorted edge_keys of the sides (a key near 2^31 must not wrap)."""
    from geometry.connectivity import edge_keys

    rng = np.random.default_rng(5)
    for n in (10, 46_340, 46_341, 100_000):
        faces = rng.integers(0, n, (500, 3))
        faces[0] = [n - 1, n - 2, n - 3]  # the largest keys
        ref = np.sort(edge_keys(faces.reshape(-1), faces[:, [1, 2, 0]].reshape(-1), n))
        keys = sorted_side_keys(faces, n)
        assert keys.dtype == np.int64 and np.array_equal(keys, ref)
    # compact keys: int32 while they fit, the same values
    small = rng.integers(0, 1000, (300, 3))
    compact = sorted_side_keys(small, 1000, compact=True)
    assert compact.dtype == np.int32 and np.array_equal(compact, sorted_side_keys(small, 1000))
    assert np.array_equal(boundary_vertex_mask(small, 1000, compact), boundary_vertex_mask(small, 1000))
    assert sorted_side_keys(faces, 100_000, compact=True).dtype == np.int64
