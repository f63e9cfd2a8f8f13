"""Discrete curvatures: Gauss–Bonnet on the shipped meshes and on surfaces with boundary, the
sphere's closed forms, libigl's angle defect, and the boundary exclusion."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.curvature import (angle_defect, gaussian_curvature, mean_curvature, mean_curvature_normal,
                                principal_curvatures, principal_directions, total_curvature)
from geometry.grid import grid_triangles
from geometry.mesh import TriMesh
from geometry.meshcheck import mesh_stats
from geometry.obj import read_obj
from geometry.primitives import grid, icosphere

ASSETS = Path(__file__).resolve().parents[2] / "assets"
CLOSED = {"bunny": "bunny.obj", "spot": "spot/spot_triangulated.obj", "bob": "bob/bob_tri.obj",
          "blub": "blub/blub_triangulated.obj"}


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_gauss_bonnet_on_every_shipped_mesh(name):
    m = read_obj(ASSETS / CLOSED[name]).to_trimesh()
    stats = mesh_stats(m)
    assert stats.is_closed
    tc = total_curvature(m)
    assert tc.boundary == 0.0
    assert abs(tc.total - 2 * np.pi * stats.euler_characteristic) < 1e-9
    # the closed forms the issue names: bob is a torus, spot a sphere
    assert {"bob": 0, "spot": 2}.get(name, stats.euler_characteristic) == stats.euler_characteristic
    igl = pytest.importorskip("igl")
    assert np.abs(angle_defect(m) - igl.gaussian_curvature(m.positions, m.faces)).max() < 1e-12


def cap(mesh: TriMesh, z: float) -> TriMesh:
    """The faces of `mesh` whose centroids lie above height z (a disc on a sphere)."""
    keep = mesh.positions[mesh.faces].mean(axis=1)[:, 2] > z
    return TriMesh(mesh.positions, mesh.faces[keep])


def test_gauss_bonnet_with_boundary_uses_geodesic_curvature():
    # a spherical cap (a disc, χ = 1): the interior bends, the boundary turns; together 2π
    c = cap(icosphere(3), 0.3)
    tc = total_curvature(c)
    assert abs(tc.total - 2 * np.pi) < 1e-9
    assert tc.interior > 0.5 and tc.boundary > 0.5  # both terms carry weight: neither is ignored
    # unused vertices (the rest of the sphere) add nothing and are NaN pointwise
    assert np.isnan(gaussian_curvature(c)[c.positions[:, 2] < -0.5]).all()
    # an annulus (χ = 0): the two boundary loops' turning cancels the interior
    ring = cap(icosphere(3), -0.4)
    ring = TriMesh(ring.positions, ring.faces[ring.positions[ring.faces].mean(axis=1)[:, 2] < 0.6])
    assert abs(total_curvature(ring).total) < 1e-9
    # a flat grid: no Gaussian curvature inside, a square's 2π of turning on the border
    g = total_curvature(grid(5, 7))
    assert abs(g.interior) < 1e-12 and abs(g.boundary - 2 * np.pi) < 1e-12


def test_sphere_curvatures_within_two_percent_everywhere():
    radius = 2.0
    s = icosphere(5, radius)
    h, k = mean_curvature(s), gaussian_curvature(s)
    assert np.all(np.abs(h * radius - 1) < 0.02)
    assert np.all(np.abs(k * radius**2 - 1) < 0.02)
    k1, k2 = principal_curvatures(s)
    assert np.all(np.abs(k1 * radius - 1) < 0.02) and np.all(np.abs(k2 * radius - 1) < 0.02)
    assert np.all(k1 >= k2)
    # the mean curvature normal points outward, along the position on a sphere
    hn = mean_curvature_normal(s)
    cos = np.einsum("ij,ij->i", hn, s.positions) / np.linalg.norm(hn, axis=1) / radius
    assert cos.min() > 0.999


def test_mean_curvature_sign_follows_orientation_and_shape():
    s = icosphere(3)
    flipped = TriMesh(s.positions, s.faces[:, ::-1])
    assert np.all(mean_curvature(s) > 0) and np.all(mean_curvature(flipped) < 0)
    # a half cylinder of radius 1: principal curvatures 1/r and 0, Gaussian curvature 0
    theta, z = np.meshgrid(np.linspace(0, np.pi, 41), np.linspace(0, 2, 21))
    p = np.stack([np.cos(theta).ravel(), np.sin(theta).ravel(), z.ravel()], axis=1)
    cyl = TriMesh(p, grid_triangles(40, 20, paired=False))
    k1, k2 = principal_curvatures(cyl)
    inside = ~np.isnan(k1)
    assert inside.sum() == 39 * 19
    big = np.maximum(np.abs(k1[inside]), np.abs(k2[inside]))
    small = np.minimum(np.abs(k1[inside]), np.abs(k2[inside]))
    assert np.allclose(big, 1, atol=0.02) and np.allclose(small, 0, atol=0.02)
    assert np.allclose(gaussian_curvature(cyl)[inside], 0, atol=1e-9)


def test_boundary_vertices_are_excluded():
    g = grid(4, 4)
    i, j = np.arange(25) % 5, np.arange(25) // 5
    border = (i == 0) | (i == 4) | (j == 0) | (j == 4)
    for values in (gaussian_curvature(g), mean_curvature(g)):
        assert np.isnan(values[border]).all()
        assert np.allclose(values[~border], 0, atol=1e-12)
    d = angle_defect(g)
    corners = [0, 4, 20, 24]
    assert np.allclose(d[corners], np.pi / 2)  # a square's corner turns by π/2


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between the lines of unit vectors a and b (a direction's sign is arbitrary)."""
    return np.degrees(np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", a, b)), 0.0, 1.0)))


def torus(big=3.0, small=1.0, nu=120, nv=48):
    """A torus of tube radius `small` around a circle of radius `big`, with its (u, v) angles."""
    f = grid_triangles(nu, nv, paired=False)
    i, j = f % (nu + 1), f // (nu + 1)
    f = (j % nv) * nu + (i % nu)  # close the grid's seams
    u, v = (a.ravel() for a in np.meshgrid(np.arange(nu) * 2 * np.pi / nu, np.arange(nv) * 2 * np.pi / nv))
    p = np.stack([(big + small * np.cos(v)) * np.cos(u), (big + small * np.cos(v)) * np.sin(u), small * np.sin(v)], 1)
    return TriMesh(p, f), u, v


def test_principal_directions_on_a_cylinder_are_the_circumference_and_the_axis():
    radius = 2.0
    theta, z = np.meshgrid(np.linspace(0, np.pi, 41), np.linspace(0, 2, 21))
    p = np.stack([radius * np.cos(theta).ravel(), radius * np.sin(theta).ravel(), z.ravel()], axis=1)
    cyl = TriMesh(p, grid_triangles(40, 20, paired=False))
    fr = principal_directions(cyl)
    inside = ~np.isnan(fr.k1)
    assert inside.sum() == 39 * 19 and np.isnan(fr.d1[~inside]).all()
    circumference = np.stack([-np.sin(theta).ravel(), np.cos(theta).ravel(), np.zeros(theta.size)], axis=1)
    axis = np.tile([0.0, 0.0, 1.0], (len(p), 1))
    assert _angle_deg(fr.d1[inside], circumference[inside]).max() < 1.0
    assert _angle_deg(fr.d2[inside], axis[inside]).max() < 1.0
    assert np.abs(fr.k2[inside]).max() < 1e-6
    # k1 = 1/R away from the border (the border's normals lean over its one-sided fans, which the
    # first ring in sees: there k1 is low, by up to a quarter here)
    i, j = np.arange(len(p)) % 41, np.arange(len(p)) // 41
    deep = (i >= 2) & (i <= 38) & (j >= 2) & (j <= 18)
    assert np.abs(fr.k1[deep] * radius - 1).max() < 0.01
    assert np.all(fr.k1[inside] * radius > 0.7) and np.all(fr.k1[inside] * radius < 1.01)
    # the other orientation: the normals turn, the curvatures change sign and swap
    back = principal_directions(TriMesh(p, grid_triangles(40, 20, paired=False)[:, ::-1]))
    assert np.allclose(back.k1[inside], -fr.k2[inside], atol=1e-9)
    assert np.allclose(back.k2[inside], -fr.k1[inside], atol=1e-9)


def test_principal_directions_on_a_sphere_are_orthonormal_and_tangent():
    radius = 2.0
    s = icosphere(5, radius)
    fr = principal_directions(s)
    # Max's normals are exact on a sphere, and so is the tensor fit: κ1 = κ2 = 1/R
    assert np.abs(fr.k1 * radius - 1).max() < 1e-9 and np.abs(fr.k2 * radius - 1).max() < 1e-9
    assert np.all(fr.k1 >= fr.k2)
    n = s.positions / radius
    for d in (fr.d1, fr.d2):
        assert np.abs(np.linalg.norm(d, axis=1) - 1).max() < 1e-12
        assert np.abs(np.einsum("ij,ij->i", d, n)).max() < 1e-9  # tangent
    assert np.abs(np.einsum("ij,ij->i", fr.d1, fr.d2)).max() < 1e-12
    assert np.allclose(np.linalg.det(np.stack([fr.d1, fr.d2, n], axis=1)), 1.0, atol=1e-9)  # right-handed


def test_principal_curvatures_on_a_torus_against_the_closed_form_and_libigl():
    """Tube radius r = 1 around R = 3: κ = 1/r across the tube, cos v / (R + r cos v) along it
    (negative on the inside, where K < 0)."""
    m, u, v = torus()
    fr = principal_directions(m)
    tube, ring = np.full(len(u), 1.0), np.cos(v) / (3.0 + np.cos(v))
    assert np.abs(fr.k1 - tube).max() < 0.005 and np.abs(fr.k2 - ring).max() < 0.005
    along_ring = np.stack([-np.sin(u), np.cos(u), np.zeros_like(u)], axis=1)
    across = np.stack([-np.sin(v) * np.cos(u), -np.sin(v) * np.sin(u), np.cos(v)], axis=1)
    assert _angle_deg(fr.d2, along_ring).max() < 0.5 and _angle_deg(fr.d1, across).max() < 0.5
    # the H ± √(H² − K) values agree with the tensor's
    k1, k2 = principal_curvatures(m)
    assert np.abs(k1 - fr.k1).max() < 0.005 and np.abs(k2 - fr.k2).max() < 0.005
    igl = pytest.importorskip("igl")
    pd1, pd2, pv1, pv2, bad = igl.principal_curvature(m.positions, m.faces)
    assert len(bad) == 0
    # libigl's quadric fit (5-ring): the same directions within a degree, values within 0.1
    assert _angle_deg(fr.d1, pd1).max() < 1.0 and _angle_deg(fr.d2, pd2).max() < 1.0
    assert np.abs(fr.k1 - pv1).max() < 0.1 and np.abs(fr.k2 - pv2).max() < 0.1
    # and ours is the closer of the two to the closed form
    assert np.abs(fr.k1 - tube).max() < np.abs(pv1 - tube).max()


def test_principal_directions_exclude_the_boundary_and_see_a_plane_as_flat():
    g = grid(4, 4)
    fr = principal_directions(g)
    i, j = np.arange(25) % 5, np.arange(25) // 5
    border = (i == 0) | (i == 4) | (j == 0) | (j == 4)
    assert np.isnan(fr.k1[border]).all() and np.isnan(fr.d2[border]).all()
    assert np.allclose(fr.k1[~border], 0, atol=1e-12) and np.allclose(fr.k2[~border], 0, atol=1e-12)
    assert np.abs(fr.d1[~border, 2]).max() < 1e-12  # in the plane
