"""Sweeps (geometry/sweep.py, geometry/sweep_frames.py): rotation-minimizing frames against Frenet
frames, the cylinder's closed form, twist and taper, ear-clipped caps, closed-form counts."""

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.meshcheck import mesh_stats
from geometry.sweep import PATHS, extrude, path, polygon_area, ring_layout, section, sweep, sweep_counts
from geometry.sweep_frames import frame_twist, frames_frenet, frames_rmf


def _orthonormal_error(f):
    return np.abs(f @ f.transpose(0, 2, 1) - np.eye(3)).max()


@pytest.mark.parametrize("name", PATHS)
@pytest.mark.parametrize("kind", ["frenet", "rmf"])
def test_frames_are_right_handed_orthonormal_with_t_along_the_path(name, kind):
    p, d1, d2 = path(name, 200)
    f = frames_frenet(p, d1, d2) if kind == "frenet" else frames_rmf(p, d1, (1.0, 0.3, -0.2))
    assert _orthonormal_error(f) < 1e-12
    assert np.allclose(np.linalg.det(f), 1.0, atol=1e-12)
    assert np.abs(f[:, 0] - d1 / np.linalg.norm(d1, axis=1, keepdims=True)).max() < 1e-12


def test_rmf_has_no_angular_velocity_about_the_tangent_and_frenet_turns_with_the_torsion():
    """On the helix (a cos t, a sin t, c t) the Frenet frame turns about T at the torsion
    τ = c / (a² + c²) per unit length; an RMF does not turn about T at all (Bishop 1975)."""
    a, pitch = 0.8, 0.6
    c = pitch / (2 * np.pi)
    k = 400
    p, d1, d2 = path("helix", k, radius=a, pitch=pitch, turns=2.0)
    ds = np.sqrt(a * a + c * c) * (4 * np.pi / (k - 1))  # arc length per step
    for kind, expected in (("frenet", c / (a * a + c * c)), ("rmf", 0.0)):
        f = frames_frenet(p, d1, d2) if kind == "frenet" else frames_rmf(p, d1, frames_frenet(p, d1, d2)[0, 1])
        n, b = f[:, 1], f[:, 2]
        # ω · T = (dN/ds) · B, by central differences
        omega_t = np.einsum("ij,ij->i", (n[2:] - n[:-2]) / (2 * ds), b[1:-1])
        assert np.abs(omega_t - expected).max() < 1e-3 * max(expected, 1.0), kind
        twist = frame_twist(f)
        assert np.abs(twist[1:] - expected * ds).max() < 1e-4, kind


def test_frenet_flips_at_the_inflection_and_rmf_does_not():
    p, d1, d2 = path("inflection", 128)
    frenet, rmf = frames_frenet(p, d1, d2), frames_rmf(p, d1, frames_frenet(p, d1, d2)[0, 1])
    tf, tr = frame_twist(frenet), frame_twist(rmf)
    flip = int(np.argmax(np.abs(tf)))
    assert abs(abs(tf[flip]) - np.pi) < 1e-6  # a half turn about T in one step...
    assert 0.45 < flip / 127 < 0.55  # ...at the S-curve's inflection t = 1/2
    assert np.abs(np.delete(tf, flip)).max() < 1e-6  # planar: no torsion anywhere else
    assert np.abs(tr).max() < 1e-6  # RMF: no turn about T anywhere
    # the planar curve's RMF keeps B on the plane's normal, as Frenet does before the flip
    assert np.abs(np.abs(rmf[:, 2, 2]) - 1).max() < 1e-12
    assert np.sign(frenet[0, 2, 2]) != np.sign(frenet[-1, 2, 2])


def test_rmf_of_a_line_is_constant_and_keeps_the_first_normal():
    p, d1, _ = path("line", 50)
    f = frames_rmf(p, d1, (1.0, 2.0, 5.0))
    assert np.abs(f[:, 1] - [1 / np.sqrt(5), 2 / np.sqrt(5), 0.0]).max() < 1e-14
    assert np.abs(frame_twist(f)).max() == 0.0


def test_a_circle_swept_along_a_line_is_a_cylinder():
    radius, length, s, k = 0.4, 3.0, 40, 7
    sec = section("circle", s, radius=radius)
    p, d1, d2 = path("line", k, length=length)
    sw = sweep(sec, p, d1, d2, "rmf", caps=False)
    x = sw.mesh.positions
    assert np.abs(np.hypot(x[:, 0], x[:, 1]) - radius).max() < 1e-14
    assert np.allclose(np.unique(np.round(x[:, 2], 12)), np.linspace(0, length, k))
    radial = np.column_stack([x[:, 0], x[:, 1], np.zeros(len(x))]) / radius
    assert np.abs(sw.mesh.normals - radial).max() < 1e-12
    tri = sw.to_trimesh()
    # lateral area of the inscribed prism: S chords of length 2 r sin(π/S), times the length
    area = 0.5 * np.linalg.norm(np.cross(*(tri.positions[tri.faces[:, i]] - tri.positions[tri.faces[:, 0]]
                                           for i in (1, 2))), axis=1).sum()
    assert area == pytest.approx(s * 2 * radius * np.sin(np.pi / s) * length, rel=1e-12)
    st = mesh_stats(tri)
    assert st.n_boundary_loops == 2 and st.genus == 0 and st.is_consistently_oriented


def test_capped_extrusion_encloses_the_prism_s_volume():
    sec = section("star", radius=0.5)
    sw = extrude(sec, height=2.0)
    assert sw.to_trimesh().signed_volume() == pytest.approx(polygon_area(sec) * 2.0, rel=1e-12)


@pytest.mark.parametrize("twist,taper", [(90.0, 1.0), (0.0, 0.4), (-135.0, 1.8), (720.0, 0.5)])
def test_twist_and_taper_closed_forms(twist, taper):
    sec = section("star", radius=0.3)
    k = 33
    sw = extrude(sec, height=1.5, samples=k, twist_degrees=twist, taper=taper, caps=False)
    x = sw.mesh.positions.reshape(k, sw.ring_size, 3)
    sec = sec[sw.ring_source]  # the star's corners are creases: each appears twice in a ring
    a = np.radians(twist)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    assert np.abs(x[-1, :, :2] - taper * sec @ rot.T).max() < 1e-14  # last ring: turned, scaled
    assert np.abs(x[0, :, :2] - sec).max() < 1e-15  # first ring: the section itself
    assert np.allclose(x[-1, :, 2], 1.5)
    mid = (k - 1) // 2  # half way: half the twist, half the taper
    h = a / 2
    rot_h = np.array([[np.cos(h), -np.sin(h)], [np.sin(h), np.cos(h)]])
    assert np.abs(x[mid, :, :2] - (1 + taper) / 2 * sec @ rot_h.T).max() < 1e-14


@pytest.mark.parametrize("name", PATHS)
def test_the_star_cap_keeps_the_star_s_area_and_no_triangle_is_flipped(name):
    sec = section("star", radius=0.3, arms=7, inner=0.35)
    p, d1, d2 = path(name, 40)
    sw = sweep(sec, p, d1, d2, "rmf", twist_degrees=40.0, taper=0.6)
    pos = sw.mesh.positions
    n = len(sec)
    assert len(sw.caps) == 2 * (n - 2)
    for caps, normal, scale in ((sw.caps[: n - 2], -sw.frames[0, 0], 1.0), (sw.caps[n - 2:], sw.frames[-1, 0], 0.6)):
        t = pos[caps]
        cross = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        signed = cross @ normal / 2
        assert (signed > 0).all()  # every triangle faces out of its end
        assert signed.sum() == pytest.approx(polygon_area(sec) * scale**2, rel=1e-12)
        assert np.abs(sw.mesh.normals[np.unique(caps)] - normal).max() == 0.0  # flat cap shading


def test_a_fan_would_fold_the_star_so_the_caps_are_ear_clipped():
    sec = section("star")
    fan = np.stack([np.zeros(len(sec) - 2, int), np.arange(1, len(sec) - 1), np.arange(2, len(sec))], axis=1)
    t = sec[fan]
    turn = (t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1]) - (t[:, 1, 1] - t[:, 0, 1]) * (t[:, 2, 0] - t[:, 0, 0])
    assert (turn < 0).any()  # the naive fan from a tip has flipped triangles: the test above can fail


@pytest.mark.parametrize("name,creases", [("circle", 0), ("square", 4), ("star", 10)])
@pytest.mark.parametrize("caps", [True, False])
def test_counts_match_the_closed_forms_and_the_surface_is_outward(name, creases, caps):
    sec = section(name, 12)  # the 12-gon turns 30° per corner: below the 45° crease angle
    k = 21
    p, d1, d2 = path("helix", k)
    sw = sweep(sec, p, d1, d2, "frenet", caps=caps)
    s = len(sec)
    r = s + creases
    tri = sw.to_trimesh()
    assert sw.ring_size == r
    assert len(sw.mesh.positions) == k * r + (2 * s if caps else 0)
    assert tri.n_faces == 2 * r * (k - 1) + (2 * (s - 2) if caps else 0) == sw.n_faces
    assert len(sw.mesh.strips) == k - 1 and all(len(x) == 2 * (r + 1) for x in sw.mesh.strips)
    c = sweep_counts(k, s, caps, creases)
    assert (c["V"], c["F"], c["strips"]) == (len(sw.mesh.positions), tri.n_faces, len(sw.mesh.strips))
    pos = tri.positions[tri.faces]
    fn = np.cross(pos[:, 1] - pos[:, 0], pos[:, 2] - pos[:, 0])
    area = np.linalg.norm(fn, axis=1)
    flat = area < 1e-12 * area.max()
    assert flat.sum() == 2 * creases * (k - 1)  # the zero-width quads at the creases, nothing else
    assert (np.einsum("ij,ij->i", fn, sw.mesh.normals[tri.faces].sum(axis=1))[~flat] > 0).all()
    if caps:
        assert tri.signed_volume() > 0


def test_creased_corners_keep_each_side_flat():
    """A square along a line: every ring vertex has the normal of the side it belongs to, so
    the sides shade flat; without creases the corners get the average of two sides."""
    sec = section("square", radius=0.5)
    p, d1, d2 = path("line", 5)
    sw = sweep(sec, p, d1, d2, caps=False)
    assert sw.ring_size == 8 and list(sw.ring_source) == [0, 0, 1, 1, 2, 2, 3, 3]
    ring = sw.mesh.normals[: sw.ring_size]
    # corners at 45°, 135°, ...: corner 0's incoming side is the right one (+x), its outgoing the top (+y)
    sides = np.array([[1, 0, 0], [0, 1, 0], [0, 1, 0], [-1, 0, 0], [-1, 0, 0], [0, -1, 0], [0, -1, 0], [1, 0, 0]])
    # a line's RMF starts at an arbitrary normal: compare in the frame's (N, B) coordinates
    f = sw.frames[0]
    local = np.column_stack([ring @ f[1], ring @ f[2], ring @ f[0]])
    assert np.abs(local - sides).max() < 1e-12
    smooth = sweep(sec, p, d1, d2, caps=False, crease_degrees=None)
    assert smooth.ring_size == 4
    corner = smooth.mesh.normals[0]
    assert abs(corner @ f[1]) == pytest.approx(np.sqrt(0.5)) and abs(corner @ f[2]) == pytest.approx(np.sqrt(0.5))
    src, tan = ring_layout(section("circle", 8))  # 45° turns: not above the crease angle
    assert len(src) == 8


def test_a_clockwise_section_is_reversed_to_face_outward():
    sec = section("circle", 16)
    p, d1, d2 = path("line", 3)
    a = sweep(sec, p, d1, d2).to_trimesh().signed_volume()
    b = sweep(sec[::-1], p, d1, d2).to_trimesh().signed_volume()
    assert a > 0 and b == pytest.approx(a)


def test_frenet_sweep_pinches_at_the_inflection_and_rmf_does_not():
    """What the lesson shows: across the flip, ring k's vertex s faces ring k+1's opposite vertex."""
    sec = section("star")
    p, d1, d2 = path("inflection", 64)
    gaps = {}
    for kind in ("frenet", "rmf"):
        sw = sweep(sec, p, d1, d2, kind, caps=False)
        x = sw.mesh.positions.reshape(64, sw.ring_size, 3)
        gaps[kind] = np.linalg.norm(np.diff(x, axis=0), axis=2).max()
    assert gaps["frenet"] > 0.5 and gaps["rmf"] < 0.2


@pytest.mark.parametrize("call,match", [
    (lambda: sweep(np.zeros((2, 2)), *path("line", 3)), "section"),
    (lambda: sweep(section("circle"), *path("line", 3), frames="bishop"), "frames"),
    (lambda: sweep(section("circle"), *path("line", 3), taper=0.0), "taper"),
    (lambda: sweep(section("circle"), *path("line", 3)[:2], frames="frenet"), "second derivatives"),
    (lambda: path("spiral", 10), "path"),
    (lambda: section("hexagon"), "section"),
    (lambda: section("star", inner=1.2), "inner"),
    (lambda: frames_rmf(np.zeros((3, 3)), np.zeros((3, 3))), "no direction"),
])
def test_bad_arguments_raise_clear_errors(call, match):
    with pytest.raises(GeometryError, match=match):
        call()
