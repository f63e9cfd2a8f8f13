"""Laplacian operators against libigl (cotmatrix, massmatrix Voronoi) and trimesh (umbrella), and
the cotangent Laplacian's spectrum on a sphere against the spherical harmonics' l(l+1)/R²."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.laplacian import (cotangent_laplacian, cotangent_operators, mass_matrix, normalized, topology,
                                uniform_laplacian, vertex_areas, vertex_flags)
from geometry.mesh import TriMesh
from geometry.obj import read_obj
from geometry.primitives import grid, icosphere
from geometry.smoothing import SmoothingOperators

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SHIPPED = {"bunny": "bunny.obj", "spot": "spot/spot_triangulated.obj", "bob": "bob/bob_tri.obj",
           "blub": "blub/blub_triangulated.obj"}


@lru_cache(maxsize=None)
def shipped(name: str) -> TriMesh:
    return read_obj(ASSETS / SHIPPED[name]).to_trimesh()


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_cotangent_laplacian_and_mass_equal_libigl(name):
    igl = pytest.importorskip("igl")
    m = shipped(name)
    lap, areas = cotangent_operators(m)
    ref_l = igl.cotmatrix(m.positions, m.faces)
    ref_m = igl.massmatrix(m.positions, m.faces, igl.MASSMATRIX_TYPE_VORONOI).diagonal()
    # relative to the largest entry: the bunny's areas are ~1e-4, an absolute 1e-10 would be lax
    assert abs(lap - ref_l).max() <= 1e-10 * abs(ref_l).max()
    assert np.abs(areas - ref_m).max() <= 1e-10 * ref_m.max()
    # the standalone functions agree with the shared pass
    assert abs(cotangent_laplacian(m) - lap).max() == 0
    assert np.array_equal(mass_matrix(m).diagonal(), areas)


def test_mixed_area_takes_the_obtuse_rule_and_tiles_the_surface():
    # one obtuse triangle of area 1: the obtuse corner gets half, the others a quarter each
    m = TriMesh([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 0.5, 0.0]], [[0, 1, 2]])
    assert np.allclose(vertex_areas(m), [0.25, 0.25, 0.5])
    # an acute one: the circumcentric pieces, which differ from the barycentric thirds
    a = TriMesh([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.3, 0.9, 0.0]], [[0, 1, 2]])
    assert not np.allclose(vertex_areas(a), vertex_areas(a, "barycentric"))
    s = shipped("spot")
    total = 0.5 * np.linalg.norm(np.cross(*(s.positions[s.faces[:, k]] - s.positions[s.faces[:, 0]]
                                             for k in (1, 2))), axis=1).sum()
    assert vertex_areas(s).sum() == pytest.approx(total, rel=1e-12)
    assert vertex_areas(s, "barycentric").sum() == pytest.approx(total, rel=1e-12)


def test_uniform_laplacian_equals_trimesh_umbrella():
    trimesh = pytest.importorskip("trimesh")
    m = shipped("spot")
    ref = trimesh.smoothing.laplacian_calculation(trimesh.Trimesh(m.positions, m.faces, process=False))
    ours = uniform_laplacian(m)
    assert np.abs(ours @ m.positions - (ref @ m.positions - m.positions)).max() < 1e-12
    assert np.abs(ours.sum(axis=1)).max() < 1e-14


def test_fixed_rows_are_zero_and_boundary_comes_from_the_core():
    g = grid(4, 3)
    t = topology(g)
    # a 5 x 4 vertex grid: 14 of its 20 vertices lie on the border
    assert t.boundary.sum() == 14 and not t.unused.any()
    lap = uniform_laplacian(g, t.boundary)
    assert np.all(np.abs(lap[t.boundary]).sum(axis=1) == 0)
    assert np.all(lap.diagonal()[~t.boundary] == -1)
    cot = normalized(cotangent_laplacian(g), t.boundary)
    assert np.all(np.abs(cot[t.boundary]).sum(axis=1) == 0)
    assert np.allclose(cot.diagonal()[~t.boundary], -1) and np.allclose(cot.sum(axis=1), 0)


def test_sphere_spectrum_is_spherical_harmonics():
    radius = 2.0
    ops = SmoothingOperators(icosphere(5, radius), eigen_block=25)
    vals, vecs = ops.eigenpairs(25)
    # l = 0..4 with multiplicity 2l+1 each: 25 eigenvalues in order
    expected = np.concatenate([np.full(2 * l + 1, l * (l + 1) / radius**2) for l in range(5)])
    assert abs(vals[0]) < 1e-8
    assert np.all(np.abs(vals[1:] - expected[1:]) <= 0.02 * expected[1:])
    gram = vecs.T @ (ops.areas[:, None] * vecs)
    assert np.abs(gram - np.eye(25)).max() < 1e-8
    # the eigenpairs satisfy −Lφ = λMφ
    assert np.abs(-ops.cotangent @ vecs - ops.areas[:, None] * vecs * vals).max() < 1e-8


def test_bad_inputs_raise_geometry_errors():
    with pytest.raises(GeometryError, match="TriMesh"):
        cotangent_laplacian(np.zeros((3, 3)))
    with pytest.raises(GeometryError, match="no faces"):
        uniform_laplacian(TriMesh(np.zeros((3, 3)), np.zeros((0, 3), dtype=np.int64)))
    with pytest.raises(GeometryError, match="voronoi"):
        mass_matrix(grid(2, 2), "lumped")
    # three triangles on one edge: not a manifold
    fin = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.0]], [[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(GeometryError, match=r"edge \(0, 1\) has more than two faces"):
        topology(fin)
    with pytest.raises(GeometryError, match=r"edge \(0, 1\) has more than two faces"):
        vertex_flags(fin)  # the curvatures' sort-only path refuses it the same way


@pytest.mark.parametrize("name", sorted(SHIPPED) + ["cap", "grid"])
def test_vertex_flags_equal_the_topology_s(name):
    if name == "cap":
        s = icosphere(3)
        m = TriMesh(s.positions, s.faces[s.positions[s.faces].mean(axis=1)[:, 2] > 0.3])  # unused vertices too
    else:
        m = grid(6, 3) if name == "grid" else shipped(name)
    t, fl = topology(m), vertex_flags(m)
    assert np.array_equal(fl.boundary, t.boundary) and np.array_equal(fl.unused, t.unused)
    assert (t.boundary.any() or t.unused.any()) == (name in ("cap", "grid"))


@pytest.mark.parametrize("name", ["bunny", "cap", "grid"])
def test_uniform_laplacian_csr_equals_a_coo_build(name):
    """The direct CSR build against the textbook COO one (duplicates summed, zeros eliminated):
    the same stored entries, bit for bit, with fixed and unused rows empty."""
    import scipy.sparse as sp

    if name == "cap":
        s = icosphere(3)
        m = TriMesh(s.positions, s.faces[s.positions[s.faces].mean(axis=1)[:, 2] > 0.3])
    else:
        m = grid(6, 3) if name == "grid" else shipped(name)
    t, n = topology(m), m.n_vertices
    a, b = t.edges[:, 0], t.edges[:, 1]
    for fixed in (None, t.boundary):
        rows, cols = np.concatenate([a, b, np.arange(n)]), np.concatenate([b, a, np.arange(n)])
        deg = np.bincount(np.concatenate([a, b]), minlength=n)
        live = (deg > 0) & (True if fixed is None else ~fixed)
        val = np.where(rows == cols, -1.0, 1.0 / np.maximum(deg[rows], 1)) * live[rows]
        ref = sp.coo_matrix((val, (rows, cols)), shape=(n, n)).tocsr()
        ref.eliminate_zeros()
        ours = uniform_laplacian(m, fixed, t)
        assert np.array_equal(ours.indptr, ref.indptr) and np.array_equal(ours.indices, ref.indices)
        assert np.array_equal(ours.data, ref.data)
        assert ours.has_canonical_format


def test_uniform_laplacian_with_a_face_repeating_a_vertex():
    """Its self-loop edge takes the COO path: still a row-stochastic average minus the identity."""
    m = TriMesh(np.random.default_rng(1).random((4, 3)), [[0, 1, 2], [0, 0, 3]])
    lap = uniform_laplacian(m)
    assert lap.has_canonical_format and np.abs(lap.sum(axis=1)).max() < 1e-15
    assert np.allclose(lap.toarray()[3], [1, 0, 0, -1]) and np.allclose(lap.toarray()[1], [0.5, -1, 0.5, 0])


@pytest.mark.parametrize("name", ["bunny", "cap"])
def test_kept_operators_equal_a_fresh_build_bit_for_bit(name):
    """SmoothingOperators at new positions (with_positions) places the cotangent weights through
    the connectivity's CotangentPattern: the same CSR arrays and areas as cotangent_operators."""
    if name == "cap":
        s = icosphere(3)
        m = TriMesh(s.positions, s.faces[s.positions[s.faces].mean(axis=1)[:, 2] > 0.3])
    else:
        m = shipped(name)
    ops0 = SmoothingOperators(m)
    moved = TriMesh(m.positions + np.random.default_rng(2).normal(0, 1e-3, m.positions.shape), m.faces)
    for ops, mesh in ((ops0, m), (ops0.with_positions(moved), moved)):
        lap, areas = cotangent_operators(mesh)
        ours = ops.cotangent
        assert np.array_equal(ours.indptr, lap.indptr) and np.array_equal(ours.indices, lap.indices)
        assert np.array_equal(ours.data, lap.data) and np.array_equal(ops.areas, areas)
    assert "pattern" in ops0._shared  # the second one did take the pattern path
    # a caller pruning its matrix in place leaves the pattern intact for the next build
    pruned = ops0.with_positions(moved).cotangent
    pruned.data[::7] = 0.0
    pruned.eliminate_zeros()
    assert np.array_equal(ops0.with_positions(moved).cotangent.indices, cotangent_operators(moved)[0].indices)
