"""Surfaces of revolution (geometry/revolve.py): the exact torus and sphere, closed-form counts,
boundaries of open and closed angles, strips per ring and fans at the poles, exact normals."""

import numpy as np
import pytest

from geometry.bezier.rational import circle, rational_derivative, rational_evaluate
from geometry.errors import GeometryError
from geometry.meshcheck import mesh_stats
from geometry.revolve import PROFILES, profile, revolve, revolve_counts

R_MAJOR, R_MINOR = 1.0, 0.35


def _torus_profile(per_arc: int):
    """The rational circle sampled here, independently of `profile("torus")`."""
    t = np.linspace(0.0, 1.0, per_arc + 1)[:-1]
    arcs = circle(R_MINOR, (R_MAJOR, 0.0), arcs=4)
    pts = np.concatenate([rational_evaluate(b, w, t) for b, w in arcs])
    tan = np.concatenate([rational_derivative(b, w, t) for b, w in arcs])
    return pts, tan


@pytest.mark.parametrize("segments,angle", [(64, 360.0), (37, 360.0), (20, 250.0)])
def test_the_rational_circle_revolves_to_an_exact_torus(segments, angle):
    pts, tan = _torus_profile(16)
    m = revolve(pts, segments, angle, tangents=tan)
    x = m.positions
    rho = np.hypot(x[:, 0], x[:, 1])
    # distance to the tube's centre circle (radius R in the z = 0 plane) is the tube radius
    assert np.abs(np.hypot(rho - R_MAJOR, x[:, 2]) - R_MINOR).max() <= 1e-12
    expected = np.column_stack([(rho - R_MAJOR) * x[:, 0] / rho, (rho - R_MAJOR) * x[:, 1] / rho, x[:, 2]]) / R_MINOR
    assert np.abs(m.normals - expected).max() <= 1e-12
    # and the faces turn the way the normals point (outward)
    tri = m.to_trimesh()
    p = tri.positions[tri.faces]
    fn = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert (np.einsum("ij,ij->i", fn, m.normals[tri.faces].sum(axis=1)) > 0).all()
    assert tri.signed_volume() > 0


def test_the_torus_preset_is_the_rational_circle_and_closes():
    pts, tan = profile("torus", 65, major=R_MAJOR, minor=R_MINOR)
    assert len(pts) == 65 and np.abs(pts[0] - pts[-1]).max() < 1e-12
    m = revolve((pts, tan), 32)
    s = mesh_stats(m.to_trimesh())
    assert s.is_closed and s.genus == 1 and s.is_consistently_oriented
    assert m.to_trimesh().n_vertices == 64 * 32  # the repeated end sample and the seam are shared
    # the closed torus' volume converges to 2 π² R a² from below (inscribed polyhedron)
    fine = revolve(profile("torus", 257, major=R_MAJOR, minor=R_MINOR), 256).to_trimesh().signed_volume()
    exact = 2 * np.pi**2 * R_MAJOR * R_MINOR**2
    assert 0 < exact - fine < 1e-3 * exact


@pytest.mark.parametrize("samples,segments", [(9, 8), (33, 24), (64, 3)])
def test_the_sphere_profile_gives_a_sphere_with_fans_at_both_poles(samples, segments):
    radius = 1.7
    m = revolve(profile("sphere", samples, radius=radius), segments)
    assert np.abs(np.linalg.norm(m.positions, axis=1) - radius).max() <= 1e-12
    assert len(m.fans) == 2
    south, north = m.positions[m.fans[0][0]], m.positions[m.fans[1][0]]
    assert np.array_equal(south, [0.0, 0.0, -radius]) and np.array_equal(north, [0.0, 0.0, radius])
    # exact normals of a sphere are the positions over the radius
    assert np.abs(m.normals - m.positions / radius).max() <= 1e-12
    s = mesh_stats(m.to_trimesh())
    assert s.is_closed and s.genus == 0 and s.n_boundary_loops == 0


def _poles_and_closed(name):
    return {"vase": (1, False), "torus": (0, True), "sphere": (2, False), "terrain": (0, False)}[name]


@pytest.mark.parametrize("name", PROFILES)
@pytest.mark.parametrize("angle", [360.0, 90.0, 271.5])
@pytest.mark.parametrize("segments", [3, 16])
def test_vertex_face_strip_and_fan_counts_match_the_closed_forms(name, angle, segments):
    pts, tan = profile(name, 17)
    k = len(pts)
    m = revolve((pts, tan), segments, angle)
    tri = m.to_trimesh()
    poles, closed = _poles_and_closed(name)
    # independent of revolve_counts: a ring per distinct sample off the axis, one vertex per pole
    distinct = k - 1 if closed else k
    cols = segments if angle == 360.0 else segments + 1
    bands = distinct if closed else distinct - 1
    assert len(m.positions) == (distinct - poles) * cols + poles
    assert tri.n_faces == 2 * segments * (bands - poles) + segments * poles
    assert len(m.strips) == bands - poles and len(m.fans) == poles
    assert all(len(s) == 2 * (segments + 1) for s in m.strips)  # one strip per ring band
    c = revolve_counts(k, segments, angle, poles, closed)
    assert (c["V"], c["F"], c["strips"], c["fans"]) == (len(m.positions), tri.n_faces, len(m.strips), len(m.fans))


@pytest.mark.parametrize("name,full_loops,open_loops", [
    ("torus", 0, 2),  # a full turn closes the torus; a partial one leaves the two end circles
    ("sphere", 0, 1),  # the two cut meridians meet at the poles: one loop
    ("vase", 1, 1),  # the lip; cut open, the lip arc and the two meridians make one loop
    ("terrain", 2, 1),  # the two end circles; cut open, one loop around the sheet
])
def test_a_partial_angle_opens_the_mesh_and_a_full_turn_leaves_only_the_profile_ends(name, full_loops, open_loops):
    pts, tan = profile(name, 21)
    full = mesh_stats(revolve((pts, tan), 12, 360.0).to_trimesh())
    cut = mesh_stats(revolve((pts, tan), 12, 200.0).to_trimesh())
    assert full.n_boundary_loops == full_loops and cut.n_boundary_loops == open_loops
    assert full.is_manifold and cut.is_manifold and full.is_consistently_oriented and cut.is_consistently_oriented
    # the cut adds the two meridians to the boundary: K - 1 edges each (one per band)
    assert cut.n_boundary_edges - full.n_boundary_edges == 2 * (len(pts) - 1)


def test_a_torus_cut_open_has_exactly_two_boundary_loops_of_the_profile_s_size():
    pts, tan = profile("torus", 33)
    s = mesh_stats(revolve((pts, tan), 10, 180.0).to_trimesh())
    assert s.n_boundary_loops == 2 and s.n_boundary_edges == 2 * 32


def test_strips_are_rings_and_the_seam_is_shared_for_a_full_turn():
    m = revolve(profile("terrain", 9), 12)
    for s in m.strips:
        upper, lower = s[0::2], s[1::2]
        assert upper[0] == upper[-1] and lower[0] == lower[-1]  # wraps to the first column
        assert np.ptp(m.positions[upper, 2]) == 0 and np.ptp(m.positions[lower, 2]) == 0  # one ring each
    open_ = revolve(profile("terrain", 9), 12, 180.0)
    assert open_.strips[0][0] != open_.strips[0][-2]


def test_normals_come_from_the_profile_s_derivative():
    # a cone r = 1 - z/2: tangent (-1/2, 1) everywhere, normal (cos, sin, 1/2) / |.|
    z = np.linspace(0.0, 1.0, 5)
    pts = np.column_stack([1.0 - z / 2, z])
    m = revolve(pts, 7, tangents=np.tile([-0.5, 1.0], (5, 1)))
    phi = np.arctan2(m.positions[:, 1], m.positions[:, 0])
    expected = np.column_stack([np.cos(phi), np.sin(phi), np.full(len(phi), 0.5)]) / np.sqrt(1.25)
    assert np.abs(m.normals - expected).max() < 1e-14
    # a wrong derivative gives wrong normals: the test above is not vacuous
    bent = revolve(pts, 7, tangents=np.tile([0.0, 1.0], (5, 1)))
    assert np.abs(bent.normals - expected).max() > 0.1


@pytest.mark.parametrize("axis,column", [("x", 0), ("y", 1), ("z", 2)])
def test_the_axis_is_the_profile_s_z(axis, column):
    pts, tan = profile("vase", 17)
    m = revolve((pts, tan), 9, axis=axis)
    other = [c for c in range(3) if c != column]
    assert np.allclose(np.sort(m.positions[:, column]), np.sort(np.repeat(pts[1:, 1], 9).tolist() + [0.0]))
    assert np.allclose(np.hypot(*m.positions[:, other].T)[:9 * 16], np.repeat(pts[1:, 0], 9))
    assert m.to_trimesh().signed_volume() == pytest.approx(revolve((pts, tan), 9).to_trimesh().signed_volume())


def test_a_callable_profile_is_sampled():
    def half_circle(t):
        a = np.pi * (t - 0.5)
        return np.column_stack([np.cos(a), np.sin(a)]), np.column_stack([-np.sin(a), np.cos(a)]) * np.pi
    m = revolve(half_circle, 8, samples=11)
    assert len(m.fans) == 2 and len(m.strips) == 8
    assert np.abs(np.linalg.norm(m.positions, axis=1) - 1).max() < 1e-12


@pytest.mark.parametrize("kwargs,match", [
    ({"angle_degrees": 0.0}, "angle_degrees"),
    ({"angle_degrees": 361.0}, "angle_degrees"),
    ({"segments": 2}, "segments"),
    ({"axis": "w"}, "axis"),
])
def test_bad_arguments_raise_clear_errors(kwargs, match):
    with pytest.raises(GeometryError, match=match):
        revolve(profile("vase", 9), **{"segments": 8, **kwargs})


def test_bad_profiles_raise_clear_errors():
    with pytest.raises(GeometryError, match="r >= 0"):
        revolve(np.array([(0.5, 0.0), (-0.2, 1.0)]), 8)
    with pytest.raises(GeometryError, match="touches the axis"):
        revolve(np.array([(0.5, 0.0), (0.0, 0.5), (0.5, 1.0)]), 8)
    with pytest.raises(GeometryError, match="shape"):
        revolve(np.zeros((4, 3)), 8)
    with pytest.raises(GeometryError, match="profile"):
        profile("cone", 9)
    with pytest.raises(GeometryError, match="minor"):
        profile("torus", 9, major=1.0, minor=1.5)


def test_terrain_profile_is_seeded_and_offset_from_the_axis():
    a, _ = profile("terrain", 65, seed=3)
    b, _ = profile("terrain", 65, seed=3)
    c, _ = profile("terrain", 65, seed=4)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert a[:, 0].min() > 0.5


@pytest.mark.parametrize("name", ["vase", "torus", "sphere"])
def test_preset_tangents_are_the_derivative_of_the_points(name):
    """The smooth presets' tangents (their normals' source) against central differences of a fine
    sampling: they agree in direction to O(h²) (the torus and sphere join arcs at equal speeds
    only in direction, so speeds are not compared)."""
    pts, tan = profile(name, 4001)
    fd = (pts[2:] - pts[:-2])
    unit = tan[1:-1] / np.linalg.norm(tan[1:-1], axis=1, keepdims=True)
    fd_unit = fd / np.linalg.norm(fd, axis=1, keepdims=True)
    inner = np.ones(len(fd), dtype=bool)
    if name != "vase":  # a joint between arcs: the central difference straddles two parameterisations
        inner &= np.linalg.norm(fd_unit - unit, axis=1) < 1e-2
        assert inner.mean() > 0.99
    assert np.abs(fd_unit - unit)[inner].max() < 1e-5
