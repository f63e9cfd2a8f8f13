"""Smoothing filters: trimesh's Taubin as a peer, fixed boundaries, planes stay planes, shrinkage
measured by volume, implicit stability where the explicit step diverges, the spectral basis."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.obj import read_obj
from geometry.primitives import grid, icosphere
from geometry.smoothing import (SmoothingOperators, add_noise, eigenvector, implicit_fairing, laplacian_smooth,
                                mean_edge_length, pass_band, spectral_smooth, taubin_smooth)

ASSETS = Path(__file__).resolve().parents[2] / "assets"

FILTERS = {
    "laplacian uniform": lambda m: laplacian_smooth(m, 0.5, 20),
    "laplacian cotangent": lambda m: laplacian_smooth(m, 0.5, 20, "cotangent"),
    "taubin": lambda m: taubin_smooth(m, iterations=20),
    "taubin cotangent": lambda m: taubin_smooth(m, iterations=20, weights="cotangent"),
    "implicit cotangent": lambda m: implicit_fairing(m, 0.05, 3),
    "implicit uniform": lambda m: implicit_fairing(m, 2.0, 3, "uniform"),
    "spectral": lambda m: spectral_smooth(m, 10),
}


def test_uniform_taubin_equals_trimesh():
    trimesh = pytest.importorskip("trimesh")
    m = read_obj(ASSETS / "spot" / "spot_triangulated.obj").to_trimesh()
    # trimesh counts single steps (even: +lamb, odd: −nu) and takes nu as a magnitude, so our
    # 5 λ|μ iterations are its 10; spot is closed, so its unpinned operator matches our fixed one
    ref = trimesh.smoothing.filter_taubin(trimesh.Trimesh(m.positions, m.faces, process=False),
                                          lamb=0.5, nu=0.53, iterations=10)
    ours = taubin_smooth(m, 0.5, -0.53, 5)
    assert np.abs(ours.mesh.positions - ref.vertices).max() < 1e-10
    assert np.abs(ours.mesh.positions - m.positions).max() > 1e-3  # it did move


def tilted_jittered_grid():
    """A grid jittered inside its plane, then tilted: smoothing moves it, a plane must hold it."""
    g = grid(12, 12)
    rng = np.random.default_rng(3)
    p = g.positions.copy()
    inner = (np.abs(p[:, 0]) < 0.99) & (np.abs(p[:, 1]) < 0.99)
    p[inner, :2] += rng.uniform(-0.05, 0.05, (inner.sum(), 2))
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return TriMesh(p @ q.T + [0.3, -1.0, 2.0], g.faces), q[:, 2]


@pytest.mark.parametrize("name", sorted(FILTERS))
def test_boundary_fixed_and_plane_stays_plane(name):
    m, normal = tilted_jittered_grid()
    out = FILTERS[name](m)
    border = np.abs(grid(12, 12).positions[:, :2]).max(axis=1) > 0.99
    assert np.array_equal(out.mesh.positions[border], m.positions[border])
    moved = np.abs(out.mesh.positions - m.positions).max()
    # the umbrella moves the jitter around inside the plane; the cotangent Laplacian of a flat
    # mesh is zero (linear precision, Pinkall & Polthier 1993), so those filters leave it be
    assert moved > 1e-3 if "cotangent" not in name else moved < 1e-12
    height = (out.mesh.positions - m.positions[0]) @ normal
    assert np.abs(height).max() < 1e-12
    assert out.volumes is None and out.volume_change is None  # an open mesh has no volume
    # the noisy version is smoothed back toward the plane (boundary fixed, so it can get there)
    noisy = add_noise(m, 0.5, seed=1)
    before = np.abs((noisy.positions - m.positions[0]) @ normal).max()
    after = np.abs((FILTERS[name](noisy).mesh.positions - m.positions[0]) @ normal).max()
    assert before > 0.01 and after < 0.6 * before


def test_shrinkage_laplacian_vs_taubin_vs_implicit():
    s = icosphere(5)
    ops = SmoothingOperators(s)
    lap = laplacian_smooth(s, 0.5, 50, ops=ops)
    tau = taubin_smooth(s, 0.5, -0.53, 50, ops=ops)
    imp = implicit_fairing(s, 1e-3, 50, ops=ops)
    for r in (lap, tau, imp):
        assert len(r.volumes) == 51 and r.volumes[0] == pytest.approx(s.signed_volume(), rel=1e-12)
        assert r.volumes[-1] == pytest.approx(r.mesh.signed_volume(), rel=1e-12)
    assert np.all(np.diff(lap.volumes) < 0) and lap.volume_change[-1] < -0.04  # shrinks every iteration
    assert np.all(np.diff(imp.volumes) < 0) and imp.volume_change[-1] < -0.04
    assert np.abs(tau.volume_change).max() < 0.01


def test_implicit_large_step_stays_finite_where_explicit_diverges():
    s = add_noise(icosphere(3), 0.3, seed=2)
    ops = SmoothingOperators(s)
    t = 1.0  # an area: the sphere's is 4π, the mixed areas ~0.02, so t/A_i ~ 50
    imp = implicit_fairing(s, t, 5, ops=ops)
    assert np.isfinite(imp.mesh.positions).all()
    assert np.linalg.norm(imp.mesh.positions, axis=1).max() < 1.5  # finite and no larger
    # the explicit step with the same t: p + t M⁻¹ L p, five times
    p = s.positions.copy()
    for _ in range(5):
        p = p + t * (ops.cotangent @ p) / ops.areas[:, None]
    assert np.linalg.norm(p, axis=1).max() > 1e6
    # the umbrella version: (I − tL) p' = p is stable at t = 10, p + 10 L p is not
    assert np.isfinite(implicit_fairing(s, 10.0, 5, "uniform", ops=ops).mesh.positions).all()
    q = s.positions.copy()
    for _ in range(5):
        q = q + 10.0 * (ops.uniform @ q)
    assert np.linalg.norm(q, axis=1).max() > 1e3


def test_factorization_and_eigenpairs_are_cached(monkeypatch):
    s = add_noise(icosphere(3), 0.3, seed=6)
    ops = SmoothingOperators(s, eigen_block=30)
    assert ops.implicit_solver(0.1, "cotangent") is ops.implicit_solver(0.1, "cotangent")
    assert ops.implicit_solver(0.1, "cotangent") is not ops.implicit_solver(0.2, "cotangent")
    import scipy.sparse.linalg as sla

    calls = []
    real = sla.eigsh
    monkeypatch.setattr(sla, "eigsh", lambda *a, **k: calls.append(k["k"]) or real(*a, **k))
    a = spectral_smooth(s, 20, ops=ops)
    b = spectral_smooth(s, 5, ops=ops)
    c = spectral_smooth(s, 30, ops=ops)
    assert calls == [30]  # one solve of the whole block serves every k up to it
    spectral_smooth(s, 31, ops=ops)
    assert calls == [30, 31]
    # an M-orthogonal projection: its M-norm error can only fall as k grows
    err = [np.sqrt((ops.areas[:, None] * (r.mesh.positions - s.positions) ** 2).sum()) for r in (b, a, c)]
    assert err[0] > err[1] > err[2]


def test_spectral_one_harmonic_is_the_centroid_and_eigenvectors_display():
    s = add_noise(icosphere(2), 0.2, seed=4)
    ops = SmoothingOperators(s, eigen_block=10)
    r = spectral_smooth(s, 1, ops=ops)
    centroid = (ops.areas[:, None] * s.positions).sum(axis=0) / ops.areas.sum()
    assert np.abs(r.mesh.positions - centroid).max() < 1e-10
    v0, v3 = eigenvector(s, 0, ops=ops), eigenvector(s, 3, ops=ops)
    assert np.ptp(v0) < 1e-10 and np.ptp(v3) > 0.1
    assert abs(v3 @ (ops.areas * v0)) < 1e-10


def test_noise_is_seeded_along_normals_and_scaled_by_edge_length():
    from geometry.normals import vertex_normals

    s = icosphere(3)
    a, b = add_noise(s, 0.25, seed=7), add_noise(s, 0.25, seed=7)
    assert np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, add_noise(s, 0.25, seed=8).positions)
    d = a.positions - s.positions
    n = vertex_normals(s.positions, s.faces)
    assert np.abs(np.cross(d, n)).max() < 1e-14  # along the normal
    size = np.linalg.norm(d, axis=1)
    h = mean_edge_length(s)
    e = s.edges()
    assert h == pytest.approx(np.linalg.norm(s.positions[e[:, 0]] - s.positions[e[:, 1]], axis=1).mean(), rel=1e-12)
    assert size.max() <= 0.25 * h and size.max() > 0.2 * h
    assert np.array_equal(add_noise(s, 0.0).positions, s.positions)


def test_pass_band_and_parameter_errors():
    assert pass_band(0.5, -0.53) == pytest.approx(2 - 1 / 0.53)
    s = icosphere(1)
    with pytest.raises(GeometryError, match="lam"):
        laplacian_smooth(s, 1.2)
    with pytest.raises(GeometryError, match="mu"):
        taubin_smooth(s, 0.5, -0.4)
    with pytest.raises(GeometryError, match="weights"):
        laplacian_smooth(s, 0.5, 3, "cotan")
    with pytest.raises(GeometryError, match="another mesh"):
        taubin_smooth(s, ops=SmoothingOperators(icosphere(1)))
    with pytest.raises(GeometryError, match="amount"):
        add_noise(s, -0.1)
    with pytest.raises(GeometryError, match="same faces"):
        SmoothingOperators(s).with_positions(TriMesh(s.positions, s.faces[:, ::-1]))


def test_with_positions_shares_connectivity_and_rebuilds_geometry():
    s = icosphere(3)
    ops = SmoothingOperators(s)
    uniform = ops.uniform
    noisy = add_noise(s, 0.3, seed=5, ops=ops)
    ops2 = ops.with_positions(noisy)
    assert ops2.mesh is noisy and ops2.uniform is uniform
    assert abs(ops2.cotangent - ops.cotangent).max() > 1e-3
    r = taubin_smooth(noisy, iterations=10, ops=ops2)
    assert np.abs(r.mesh.positions - taubin_smooth(noisy, iterations=10).mesh.positions).max() == 0


def test_explicit_flow_is_forward_euler_stable_below_two_over_lambda_max():
    """explicit_flow is p + t M⁻¹ L p step by step; Desbrun et al. 1999, §4: stable for
    t < 2/λ_max of −M⁻¹L, divergent above, where implicit fairing with the same t is not."""
    import scipy.sparse.linalg as sla

    from geometry.smoothing import explicit_flow

    s = add_noise(icosphere(3), 0.3, seed=2)
    ops = SmoothingOperators(s)
    # λ_max of −M⁻¹L from the symmetric M^-1/2 (−L) M^-1/2 (same spectrum)
    d = 1 / np.sqrt(ops.areas)
    lam_max = sla.eigsh(-(d[:, None] * ops.cotangent.toarray() * d[None, :]), k=1, which="LA")[0][0]
    limit = 2 / lam_max
    below = explicit_flow(s, 0.9 * limit, 200, ops=ops)
    assert below.diverged_at is None and np.linalg.norm(below.mesh.positions, axis=1).max() < 1.2
    # the closed form of three steps, written out
    p = s.positions.copy()
    for _ in range(3):
        p = p + 0.9 * limit * (ops.cotangent @ p) / ops.areas[:, None]
    assert np.abs(explicit_flow(s, 0.9 * limit, 3, ops=ops).mesh.positions - p).max() < 1e-12
    above = explicit_flow(s, 1.5 * limit, 200, ops=ops)
    k = above.diverged_at
    assert k is not None and 1 < k < 200
    # stopped before the bound: the shown iterate is iteration k − 1, finite, and k − 1 volumes
    q = s.positions.copy()
    for _ in range(k - 1):
        q = q + 1.5 * limit * (ops.cotangent @ q) / ops.areas[:, None]
    assert np.isfinite(above.mesh.positions).all() and np.allclose(above.mesh.positions, q, rtol=1e-9, atol=1e-9)
    assert len(above.volumes) == k
    # a large step: forward diverges at once, backward (implicit fairing) stays finite and bounded
    assert explicit_flow(s, 1.0, 5, ops=ops).diverged_at <= 2
    assert np.linalg.norm(implicit_fairing(s, 1.0, 5, ops=ops).mesh.positions, axis=1).max() < 1.5
    # umbrella weights: forward Euler of (I + tL) is stable up to t = 1 (eigenvalues in [−2, 0])
    assert explicit_flow(s, 1.0, 100, "uniform", ops=ops).diverged_at is None
    assert explicit_flow(s, 1.5, 100, "uniform", ops=ops).diverged_at is not None
