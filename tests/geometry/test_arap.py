"""As-rigid-as-possible editing (Sorkine & Alexa 2007): rigid motions cost nothing, the energy
never rises over iterations, libigl's arap (spokes energy, cotangent weights) as a peer, edge
lengths kept where naive Laplacian editing shrinks them, and clear errors."""

from __future__ import annotations

from functools import lru_cache
import numpy as np
import pytest

from geometry.deformation import ARAP_PRESETS, ArapSolver, arap_energy, arap_preset, bar, laplacian_editing, rotations
from geometry.errors import GeometryError
from geometry.laplacian import cotangent_laplacian
from geometry.mesh import TriMesh

@lru_cache(maxsize=None)
def small_bar() -> TriMesh:
    return bar(40, 4, 4)


@lru_cache(maxsize=None)
def short_bar() -> TriMesh:
    # small enough that a rigid motion propagates from the ends to the middle in few iterations
    return bar(12, 3, 3)


@lru_cache(maxsize=None)
def jittered_bar() -> TriMesh:
    # irregular triangles: cotangent weights of every size, some negative (obtuse pairs)
    m = bar(20, 3, 3)
    return TriMesh(m.positions + np.random.default_rng(0).normal(scale=0.02, size=m.positions.shape), m.faces)


def rigid(seed=0):
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    return q, rng.normal(size=3)


def edge_change(mesh: TriMesh, p: np.ndarray) -> np.ndarray:
    """(E,) relative change of every edge's length."""
    e = mesh.edges()
    rest = np.linalg.norm(mesh.positions[e[:, 0]] - mesh.positions[e[:, 1]], axis=1)
    return np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1) / rest - 1


def test_rigid_motion_of_the_handles_without_fixed_vertices_gives_the_moved_mesh_at_zero_energy():
    m = short_bar()
    r, t = rigid(1)  # a turn of 104°
    moved = m.positions @ r.T + t
    x = m.positions[:, 0]
    handles = np.flatnonzero(np.abs(x) > 0.8 * x.max())  # both ends, nothing fixed
    s = ArapSolver(m, [], handles)
    res = s.solve(moved[handles], iterations=800)
    scale = float(np.abs(m.positions).max())
    assert res.energies[0] > 1.0  # the rest pose with moved handles is far from rigid
    assert res.energies[-1] <= 1e-20 * res.energies[0]
    assert np.abs(res.positions - moved).max() <= 1e-9 * scale
    # the best rotations of the result are the motion's rotation everywhere
    assert np.abs(res.rotations - r).max() <= 1e-6
    # from the moved mesh itself: zero energy at once, and it stays put
    res0 = s.solve(moved[handles], iterations=3, initial=moved)
    assert np.all(res0.energies <= 1e-24 + 1e-20 * float((m.positions ** 2).sum()))
    assert np.abs(res0.positions - moved).max() <= 1e-12 * scale


def test_rigid_motion_of_fixed_and_handle_vertices_together():
    m = short_bar()
    r, t = rigid(2)
    moved = m.positions @ r.T + t
    fixed, handles, _ = arap_preset("bend", m)
    s = ArapSolver(m, fixed, handles)
    res = s.solve(moved[handles], iterations=800, fixed_positions=moved[fixed])
    assert res.energies[-1] <= 1e-20 * res.energies[0]
    assert np.abs(res.positions - moved).max() <= 1e-9 * float(np.abs(m.positions).max())
    # the fixed vertices left at rest instead: a real deformation, non-zero energy
    assert s.solve(moved[handles], iterations=20).energies[-1] > 1e-3


@pytest.mark.parametrize("preset", sorted(ARAP_PRESETS))
def test_energy_decreases_monotonically(preset):
    m = small_bar()
    fixed, handles, target = arap_preset(preset, m)
    e = ArapSolver(m, fixed, handles).solve(target, iterations=60).energies
    # each local and global step can only lower E; rounding allows a last-digit wobble at convergence
    assert np.all(np.diff(e) <= 1e-12 * e[0])
    assert e[-1] < 0.1 * e[0]


def test_energy_function_equals_the_solver_energies():
    m = small_bar()
    fixed, handles, target = arap_preset("twist", m)
    res = ArapSolver(m, fixed, handles).solve(target, iterations=7)
    w = cotangent_laplacian(m)
    assert arap_energy(m.positions, res.positions, res.rotations, w) == pytest.approx(res.energies[-1], rel=1e-12)
    # other rotations give more energy: the solver's are the minimizers
    assert arap_energy(m.positions, res.positions, np.broadcast_to(np.eye(3), res.rotations.shape), w) > \
        res.energies[-1] * 1.01


def test_rotations_fix_reflections():
    rng = np.random.default_rng(3)
    cov = rng.normal(size=(500, 3, 3))
    r = rotations(cov)
    assert np.allclose(r @ r.transpose(0, 2, 1), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(r), 1.0)
    # R maximizes tr(R S): no other rotation (here: random ones) does better
    q = rotations(rng.normal(size=(500, 3, 3)))
    assert np.all(np.einsum("nij,nji->n", r, cov) >= np.einsum("nij,nji->n", q, cov) - 1e-12)
    assert (np.linalg.det(cov) < 0).any()  # the fix was exercised


def test_jacobi_rotations_equal_numpy_svd_with_the_reflection_fix():
    from geometry.deformation.local_step import rotations_compiled
    from geometry.deformation.polar import rotations_svd
    rng = np.random.default_rng(4)
    cov = rng.normal(size=(2000, 3, 3))
    cov[:300, :, 2] = 0  # rank 2: a flat one-ring, σ_3 = 0
    cov[300:400] = np.diag([2.0, 2.0, 0.0])  # rank 2 with σ_1 = σ_2: the eigenvectors are not unique
    cov[400:500] = np.diag([1.0, 1.0, -1.0])  # a mirror: the fix must turn it into a rotation
    cov[500:600] = np.diag([1.0, 1 + 1e-9, 1 - 1e-9])  # nearly repeated singular values
    cov[600:610] = 0  # rank 0 and rank 1: the SVD's own choice
    cov[610:620] = np.outer([1.0, 2.0, 3.0], [1.0, 0.0, 0.0])
    cov[620:700] *= 1e-30  # tiny and huge scales
    cov[700:800] *= 1e30
    assert np.abs(rotations(cov) - rotations_svd(cov)).max() <= 1e-9
    # the compiled one-matrix kernel the solver's local step runs (local_step.py), on the same stack
    assert np.abs(rotations_compiled(cov) - rotations_svd(cov)).max() <= 1e-9
    # on ARAP's own covariances (a bent bar's), as in the solver
    m = small_bar()
    fixed, handles, target = arap_preset("bend", m)
    res = ArapSolver(m, fixed, handles).solve(target, iterations=3)
    s = ArapSolver(m, fixed, handles)
    o = s.ops
    ed = res.positions[o.a] - res.positions[o.b]
    c = (o.unsigned @ (o.we.T[:, :, None] * ed[:, None, :]).reshape(-1, 9)).reshape(-1, 3, 3)
    assert np.abs(rotations(c) - rotations_svd(c)).max() <= 1e-9
    assert np.abs(res.rotations - rotations_svd(c)).max() <= 1e-9


@pytest.mark.parametrize("mesh", [small_bar, jittered_bar])
def test_compiled_local_step_equals_the_numpy_one(mesh):
    m = mesh()
    fixed, handles, target = arap_preset("twist", m)
    s = ArapSolver(m, fixed, handles)
    p = s.solve(target, iterations=2).positions
    (r1, e1, b1), (r2, e2, b2) = s.local_step(p), s.local_step_numpy(p)
    assert np.abs(r1 - r2).max() <= 1e-9
    assert abs(e1 - e2) <= 1e-9 * e2
    assert np.abs(b1 - b2).max() <= 1e-9 * np.abs(b2).max()
    assert e1 > 1e-3  # a real deformation, not the rest pose


def _libigl(m: TriMesh, fixed, handles, target, iterations):
    igl = pytest.importorskip("igl")
    data = igl.ARAPData()
    data.energy = igl.ARAP_ENERGY_TYPE_SPOKES  # Sorkine & Alexa's energy (the default is spokes and rims)
    data.max_iter = iterations
    b = np.concatenate([fixed, handles]).astype(np.int32)
    bc = np.concatenate([m.positions[fixed], target])
    igl.arap_precomputation(m.positions, m.faces, 3, b, data)
    u0 = m.positions.copy()
    u0[b] = bc
    return igl.arap_solve(bc, data, u0)


@pytest.mark.parametrize("mesh, preset", [("bar", "bend"), ("bar", "twist"), ("jittered", "bend"),
                                          ("jittered", "twist"), ("jittered", "lift")])
def test_converged_result_matches_libigl(mesh, preset):
    m = small_bar() if mesh == "bar" else jittered_bar()
    fixed, handles, target = arap_preset(preset, m)
    iterations = 400
    ours = ArapSolver(m, fixed, handles).solve(target, iterations=iterations)
    ref = _libigl(m, fixed, handles, target, iterations)
    # converged: the last ten iterations no longer move the energy
    assert ours.energies[-11] - ours.energies[-1] <= 1e-8 * ours.energies[-1]
    # libigl fits its rotations with a single-precision 3x3 SVD, so agreement stops near 1e-7
    assert np.abs(ours.positions - ref).max() <= 1e-6 * np.abs(ref).max()
    # and the deformation is not trivial
    assert np.abs(ours.positions - m.positions).max() > 0.1 * np.abs(m.positions).max()


@pytest.mark.parametrize("preset, arap_max, naive_min", [("bend", 0.15, 0.4), ("twist", 0.05, 0.2)])
def test_bent_bar_keeps_edge_lengths_where_naive_laplacian_editing_does_not(preset, arap_max, naive_min):
    # bend: a quarter circle of radius 4/(π/2) ≈ 2.55 stretches the outer faces of a 0.5-thick bar
    # by ≈ 0.25/2.55 ≈ 10 % however it is done, so ARAP's bound is 15 %; measured 13.9 % (RMS 3.2 %)
    # against naive editing's 57.6 % (RMS 6.2 %); twist: ARAP 3.3 % (RMS 1.4 %) against naive 29.9 % (RMS 4.0 %)
    m = small_bar()
    fixed, handles, target = arap_preset(preset, m)
    res = ArapSolver(m, fixed, handles).solve(target, iterations=100)
    naive = laplacian_editing(m, fixed, handles, target)
    a, n = np.abs(edge_change(m, res.positions)), np.abs(edge_change(m, naive))
    assert a.max() <= arap_max
    assert n.max() >= naive_min
    assert np.sqrt((a ** 2).mean()) < 0.6 * np.sqrt((n ** 2).mean())
    # naive editing shrinks edges: δ keeps its rest direction while the handle turns
    assert edge_change(m, naive).min() <= -naive_min / 2


def test_new_handle_set_refactors_and_matches_a_fresh_solver():
    m = small_bar()
    fixed, handles, target = arap_preset("twist", m)
    s = ArapSolver(m, fixed[: len(fixed) // 2], handles)
    s2 = s.with_constraints(fixed, handles)
    assert s2.ops is s.ops  # the mesh's weights and incidence are shared
    a = s2.solve(target, iterations=5).positions
    b = ArapSolver(m, fixed, handles).solve(target, iterations=5).positions
    assert np.array_equal(a, b)
    # a drag: the next frame starts from the last one and keeps the factorization
    nxt = s2.solve(target + [0.0, 0.1, 0.0], iterations=5, initial=a)
    assert np.abs(nxt.positions[handles] - (target + [0.0, 0.1, 0.0])).max() == 0


def test_constraints_are_met_exactly():
    m = small_bar()
    fixed, handles, target = arap_preset("lift", m)
    p = ArapSolver(m, fixed, handles).solve(target, iterations=3).positions
    assert np.array_equal(p[fixed], m.positions[fixed]) and np.array_equal(p[handles], target)


def test_bad_input_is_a_geometry_error():
    m = small_bar()
    fixed, handles, target = arap_preset("bend", m)
    with pytest.raises(GeometryError, match="both fixed and a handle"):
        ArapSolver(m, fixed, np.concatenate([handles, fixed[:1]]))
    with pytest.raises(GeometryError, match=r"handles\[1\] = 674 is out of range: valid vertex indices are 0..673"):
        ArapSolver(m, fixed, [0, m.n_vertices])
    with pytest.raises(GeometryError, match="fixed.* is out of range"):
        ArapSolver(m, [-1], handles)
    with pytest.raises(GeometryError, match="more than once"):
        ArapSolver(m, fixed, [handles[0], handles[0]])
    with pytest.raises(GeometryError, match="integer vertex indices"):
        ArapSolver(m, fixed, [0.5, 1.5])
    s = ArapSolver(m, fixed, handles)
    with pytest.raises(GeometryError, match=rf"handle_positions must have shape \({len(handles)}, 3\)"):
        s.solve(target[:-1])
    with pytest.raises(GeometryError, match="handle_positions must have shape"):
        s.solve(target[:, :2])
    with pytest.raises(GeometryError, match="not finite"):
        s.solve(target * np.nan)
    with pytest.raises(GeometryError, match="no fixed or handle vertex"):
        ArapSolver(m, [], [])
    with pytest.raises(GeometryError, match="weights must be one of"):
        ArapSolver(m, fixed, handles, weights="mean value")
    with pytest.raises(GeometryError, match="iterations must be an integer"):
        s.solve(target, iterations=-1)
    # two bars, handles on one only: the other's position is undetermined
    two = TriMesh(np.concatenate([m.positions, m.positions + 10]), np.concatenate([m.faces, m.faces + m.n_vertices]))
    with pytest.raises(GeometryError, match=f"containing vertex {m.n_vertices} has no fixed or handle"):
        ArapSolver(two, fixed, handles)
