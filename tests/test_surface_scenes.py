"""The revolve and sweep scenes (issue 16), built directly: counts against the closed forms, strips
per ring, overlays, presets, and clear errors for bad values. The issue's two commands run with
the scenes registered for the test only (the registry itself is not ours to change)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.mesh import fan_to_triangles, strip_to_triangles
from viewer.errors import SettingsError
from viewer.params import from_dict
from viewer.scenes.revolve import RevolveParams, RevolveScene
from viewer.scenes.sweep import SweepParams, SweepScene


def _triangles(g) -> int:
    n = 0
    for d in g.draws:
        if d.mode == "triangle_strip":
            n += len(strip_to_triangles(d.indices))
        elif d.mode == "triangle_fan":
            n += len(fan_to_triangles(d.indices))
        else:
            n += len(d.indices) // 3
    return n


def _revolve(**values):
    return RevolveScene().build(dataclasses.replace(RevolveParams(), **values))


def _sweep(**values):
    return SweepScene().build(dataclasses.replace(SweepParams(), **values))


@pytest.mark.parametrize("angle", [360.0, 270.0])
def test_revolve_vase_counts_match_the_closed_forms(angle):
    k, n = 64, 48
    g = _revolve(profile="vase", segments=n, angle=angle, samples=k)
    cols = n if angle == 360.0 else n + 1
    # the vase's foot touches the axis (one fan), its lip is open
    assert len(g.positions) == (k - 1) * cols + 1
    assert _triangles(g) == 2 * n * (k - 2) + n
    modes = [d.mode for d in g.draws]
    assert modes == ["triangle_fan"] + ["triangle_strip"] * (k - 2)
    assert all(len(d.indices) == 2 * (n + 1) for d in g.draws[1:])  # one strip per ring
    assert g.info["V"].startswith(f"{len(g.positions)} = ")
    assert g.info["F"].startswith(f"{_triangles(g)} = ")


def test_revolve_sphere_has_a_fan_at_each_end_and_the_torus_none():
    s = _revolve(profile="sphere", samples=13, segments=24)
    assert [d.mode for d in s.draws][0] == [d.mode for d in s.draws][-1] == "triangle_fan"
    assert np.abs(np.linalg.norm(s.positions, axis=1) - 1).max() < 1e-12
    t = _revolve(profile="torus", samples=33, segments=16)
    assert {d.mode for d in t.draws} == {"triangle_strip"} and len(t.positions) == 32 * 16


def test_revolve_overlays_show_the_profile_in_the_plane_x_0_and_the_axis():
    g = _revolve(profile="vase", samples=20)
    labels = [line.label for line in g.lines]
    assert any("profile" in lb for lb in labels) and any("axis" in lb for lb in labels)
    curve = next(line for line in g.lines if "profile" in line.label)
    assert len(curve.positions) == 20 and np.all(curve.positions[:, 0] == 0)
    assert _revolve(show_profile=False).lines == []


@pytest.mark.parametrize("normals", ["exact", "vertex", "facet"])
def test_revolve_normals_modes(normals):
    g = _revolve(profile="torus", samples=17, segments=12, normals=normals)
    assert g.flat == (normals == "facet")
    assert np.allclose(np.linalg.norm(g.normals, axis=1), 1.0)
    exact = _revolve(profile="torus", samples=17, segments=12).normals
    if normals == "vertex":  # averaged normals differ from the exact ones, a little
        assert 1e-6 < np.abs(g.normals - exact).max() < 0.2


def test_sweep_counts_and_caps():
    k = 50
    g = _sweep(path="helix", section="star", frames="rmf", samples=k)
    s, r = 10, 20  # a five-armed star; every corner is a crease, doubled in the ring
    assert len(g.positions) == k * r + 2 * s
    assert _triangles(g) == 2 * r * (k - 1) + 2 * (s - 2)
    strips = [d for d in g.draws if d.mode == "triangle_strip"]
    assert len(strips) == k - 1 and all(len(d.indices) == 2 * (r + 1) for d in strips)
    assert g.draws[-1].mode == "triangles" and len(g.draws[-1].indices) == 3 * 2 * (s - 2)
    assert g.info["V"].startswith(f"{len(g.positions)} = ") and g.info["F"].startswith(f"{_triangles(g)} = ")
    assert "closed form" not in g.info
    open_ = _sweep(path="helix", section="star", samples=k, caps=False)
    assert all(d.mode == "triangle_strip" for d in open_.draws) and len(open_.positions) == k * r


def test_sweep_frames_overlay_is_three_rgb_line_sets():
    g = _sweep(path="inflection", section="square", show_frames=True, samples=30)
    assert [line.label for line in g.lines] == ["T (tangent)", "N (normal)", "B (binormal)"]
    assert [line.color[i] == max(line.color) for i, line in enumerate(g.lines)] == [True] * 3
    assert all(len(line.positions) == 2 * 30 for line in g.lines)
    assert _sweep().lines == [] and _sweep().chart is None


def test_the_twist_chart_shows_frenet_s_half_turn_and_rmf_s_none():
    def turned(frames):
        return np.array(_sweep(path="inflection", frames=frames, samples=64, show_frames=True).chart.series[0].values)
    frenet, rmf = turned("frenet"), turned("rmf")
    assert len(frenet) == 64 and abs(abs(frenet[-1]) - 180.0) < 0.01 and abs(frenet[0]) < 1e-9
    assert np.abs(rmf).max() < 0.01


def test_sweep_reports_the_frenet_flip_and_rmf_s_absence():
    def turn(frames):
        text = _sweep(path="inflection", section="star", frames=frames, samples=64).info["frame turn about T"]
        return float(text.split()[1].rstrip("°"))
    assert turn("frenet") == pytest.approx(180.0, abs=0.01)
    assert turn("rmf") < 0.01


def test_the_presets_build_and_differ():
    built = {}
    for scene in (RevolveScene, SweepScene):
        for name, preset in scene.presets.items():
            g = scene().build(from_dict(scene.Params, preset.get(scene.name, {}), scene.name))
            assert _triangles(g) > 0 and np.isfinite(g.positions).all() and "closed form" not in g.info
            built[(scene.name, name)] = g.positions
    assert set(RevolveScene.presets) == {"vase", "torus", "sphere", "terrain", "half-vase", "goblet"}
    assert set(SweepScene.presets) == {"helix", "inflection-frenet", "inflection-rmf", "extrude-twist"}
    a, b = built[("sweep", "inflection-frenet")], built[("sweep", "inflection-rmf")]
    assert a.shape == b.shape and not np.allclose(a, b)


@pytest.mark.parametrize("scene,values,match", [
    (RevolveScene, {"profile": "cone"}, "revolve.profile"),
    (RevolveScene, {"angle": 400.0}, "revolve.angle"),
    (RevolveScene, {"segments": 2}, "revolve.segments"),
    (SweepScene, {"frames": "bishop"}, "sweep.frames"),
    (SweepScene, {"taper": 0.0}, "sweep.taper"),
    (SweepScene, {"section": "hexagon"}, "sweep.section"),
])
def test_bad_settings_name_the_key_and_what_is_valid(scene, values, match):
    with pytest.raises(SettingsError, match=match):
        from_dict(scene.Params, values, scene.name)


def test_a_bad_value_given_to_build_directly_is_a_geometry_error():
    with pytest.raises(GeometryError, match="profile"):
        _revolve(profile="cone")
    with pytest.raises(GeometryError, match="frames"):
        _sweep(frames="bishop")
    with pytest.raises(GeometryError, match="taper"):
        _sweep(taper=-1.0)


@pytest.mark.parametrize("argv", [
    ["revolve", "--set", "revolve.profile=vase", "--set", "revolve.segments=48", "--set", "revolve.angle=270"],
    ["sweep", "--set", "sweep.path=helix", "--set", "sweep.section=star", "--set", "sweep.frames=rmf"],
    ["sweep", "--set", "sweep.path=inflection", "--set", "sweep.frames=frenet", "--set", "sweep.show_frames=true"],
])
def test_the_issue_s_commands_work_verbatim(capsys, tmp_path, argv):
    from test_cli import run

    out = tmp_path / "t.png"
    code, _, err = run(capsys, "render", *argv, "--size", "96x96", "--out", str(out))
    assert code == 0, err
    assert out.exists() and out.stat().st_size > 0


def test_a_curve_profile_from_the_curve_scene_revolves_exactly():
    """A rational quadratic quarter circle (the curve scene's rational kind) from the axis to the
    equator, turned about z: a hemisphere, every vertex at radius 1."""
    import dataclasses

    from viewer.scenes.revolve import RevolveParams, RevolveScene

    w = float(np.sqrt(0.5))
    p = dataclasses.replace(RevolveParams(), profile="curve", curve_kind="rational",
                            curve_points=((0.0, 1.0), (1.0, 1.0), (1.0, 0.0)), curve_weights=(1.0, w, 1.0),
                            samples=33, segments=24)
    g = RevolveScene().build(p)
    assert np.abs(np.linalg.norm(g.positions, axis=1) - 1.0).max() < 1e-12
    normals_out = np.einsum("ij,ij->i", g.normals, g.positions)  # exact normals of a sphere: radial
    assert np.abs(np.abs(normals_out) - 1.0).max() < 1e-6
    # their side follows the profile's direction (to its right in the (r, z) plane): pole to
    # equator faces inward, the same arc from the equator up faces out
    reverse = dataclasses.replace(p, curve_points=p.curve_points[::-1])
    g2 = RevolveScene().build(reverse)
    assert np.sign(normals_out).mean() == -np.sign(np.einsum("ij,ij->i", g2.normals, g2.positions)).mean()


def test_a_bspline_profile_is_the_de_boor_curve():
    import dataclasses

    from geometry.bezier.bspline import de_boor
    from geometry.bezier.bspline_knots import open_uniform_knots
    from viewer.scenes.revolve import RevolveParams, curve_profile

    p = dataclasses.replace(RevolveParams(), profile="curve")
    points, tangents = curve_profile(p)
    control = np.asarray(p.curve_points)
    knots = open_uniform_knots(len(control), p.curve_degree)
    u = np.linspace(knots[p.curve_degree], knots[len(control)], 2001)
    dense = de_boor(control, knots, p.curve_degree, u)
    nearest = np.min(np.linalg.norm(points[:, None] - dense[None], axis=2), axis=1)
    assert nearest.max() < 2e-3  # every sample on the curve (to the dense reference's spacing)
    assert np.allclose(points[0], control[0]) and np.allclose(points[-1], control[-1])  # clamped ends
