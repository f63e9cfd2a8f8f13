"""The deform scene (issue 17): the issue's commands, lattice points and handles dragged as
settings, ARAP keeping edge lengths where Laplacian editing does not."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from geometry.errors import GeometryError
from test_cli import run
from viewer.scenes.deform import DeformParams, DeformScene, parse_moved


@pytest.mark.parametrize("argv", [
    ["--set", "deform.method=ffd", "--set", "deform.mesh=spot", "--set", "deform.lattice=4,4,4", "--set",
     "deform.preset=bend"],
    ["--set", "deform.method=arap", "--set", "deform.mesh=bar", "--set", "deform.preset=twist"],
])
def test_the_issue_s_commands_work_verbatim(capsys, tmp_path, argv):
    out = tmp_path / "d.png"
    code, _, err = run(capsys, "render", "deform", *argv, "--size", "96x96", "--out", str(out))
    assert code == 0, err
    assert out.exists()


def _p(**values) -> DeformParams:
    return dataclasses.replace(DeformParams(), **values)


def test_a_dragged_lattice_point_is_a_setting_that_moves_the_mesh_near_it():
    p = _p(preset="none", lattice=(2.0, 2.0, 2.0))
    rest = DeformScene().build(p)
    assert np.allclose(rest.positions, rest.source.get_mesh().positions)  # no preset: the identity
    handles = DeformScene.handles3d(p)
    assert handles.shape == (27, 3)
    corner = handles[26]  # lattice point (2, 2, 2)
    q = DeformScene.move_handle3d(p, 26, tuple(corner + [0.3, 0.0, 0.0]))
    assert parse_moved(q.moved, (2, 2, 2)).keys() == {(2, 2, 2)}
    moved = DeformScene().build(q)
    shift = np.linalg.norm(moved.positions - rest.positions, axis=1)
    d = np.linalg.norm(rest.positions - corner, axis=1)
    assert shift.max() > 1e-3
    assert shift[d < np.percentile(d, 10)].mean() > 3 * shift[d > np.percentile(d, 90)].mean()
    assert np.allclose(DeformScene.handles3d(q)[26], corner + [0.3, 0.0, 0.0])


def test_the_arap_handle_is_dragged_as_an_offset_and_keeps_edges_better_than_laplacian_editing():
    p = _p(method="arap", mesh="bar", preset="bend")
    g = DeformScene().build(p)
    centre = DeformScene.handles3d(p)[0]
    q = DeformScene.move_handle3d(p, 0, tuple(centre + [0.0, 0.0, 0.25]))
    assert np.allclose(q.handle, (0.0, 0.0, 0.25))
    h = DeformScene().build(q)
    assert np.allclose(DeformScene.handles3d(q)[0], centre + [0.0, 0.0, 0.25])
    mean = lambda key, geo: float(geo.info[key].split()[1])  # noqa: E731 ("mean 1.63 %, max ...")
    for geo in (g, h):
        assert mean("edge length change, ARAP", geo) < mean("edge length change, Laplacian editing", geo)
    energies = g.chart.series[0].values
    assert all(b <= a + 1e-12 for a, b in zip(energies, energies[1:]))  # monotone, as the method promises


@pytest.mark.parametrize("values, words", [
    (dict(preset="lift"), "for method=ffd"),
    (dict(method="arap", mesh="bar", preset="taper"), "for method=arap"),
    (dict(lattice=(2.5, 2.0, 2.0)), "whole numbers"),
    (dict(lattice=(2.0, 2.0, 2.0), moved="9,0,0: 1,2,3"), "out of the lattice"),
    (dict(moved="1,1: 0,0,0"), "deform.moved entry 1"),
])
def test_bad_settings_say_which_key(values, words):
    with pytest.raises(GeometryError, match=words):
        DeformScene().build(_p(**values))


def test_the_handles_remembered_for_the_window_stay_few_over_a_long_drag():
    from viewer.scenes import deform

    p = _p(preset="none", lattice=(1.0, 1.0, 1.0))
    for k in range(deform.HANDLES_KEPT + 10):  # a drag: a new lattice position each step
        p = dataclasses.replace(p, moved=f"1,1,1: {1.0 + 0.01 * k},1,1")
        DeformScene().build(p)
    assert len(deform._HANDLES) <= deform.HANDLES_KEPT
    assert len(DeformScene.handles3d(p)) == 8  # the last build's, which the view shows


def _arap(**values) -> DeformParams:
    return _p(method="arap", mesh="spot", preset="lift", **values)


def test_a_click_with_a_pick_mode_adds_a_region_and_the_solver_constrains_exactly_its_vertices():
    from geometry.deformation.regions import region
    from viewer.scenes import deform

    p = _arap(pick="handle", radius=0.2)
    q = DeformScene.picked(p, {"vertex": 1453})  # the snout
    assert q.handles == "1453:0.2" and q.fixed == ""
    q = DeformScene.picked(dataclasses.replace(q, pick="fixed", radius=0.1), {"vertex": 577})  # a hoof
    q = DeformScene.picked(q, {"vertex": 289})
    assert q.fixed == "577:0.1; 289:0.1" and q.handles == "1453:0.2"
    g = DeformScene().build(q)
    mesh = deform.rest_mesh(*deform.mesh_key("spot"))
    long_side = float(np.ptp(mesh.positions, axis=0).max())
    solver = deform._solver(*deform.mesh_key("spot"), q.weights, q.fixed, q.handles)
    handles = region(mesh, [1453], [0.2 * long_side])
    fixed = region(mesh, [577, 289], [0.1 * long_side, 0.1 * long_side])
    assert solver.handles.tolist() == handles.tolist()
    assert solver.fixed.tolist() == fixed.tolist()
    # the result: fixed vertices at rest, the handle region moved rigidly, the rest in between
    assert np.abs(g.positions[fixed] - mesh.positions[fixed]).max() <= 1e-12
    moved = g.positions[handles] - mesh.positions[handles]
    assert np.linalg.norm(moved, axis=1).min() > 0.1
    d = lambda x: np.linalg.norm(x[:, None] - x[None], axis=-1)  # noqa: E731
    assert np.abs(d(g.positions[handles]) - d(mesh.positions[handles])).max() <= 1e-9  # rigid
    assert "picked regions" in g.info["fixed / handle vertices"]
    # the preset's end regions are something else: another solver, another picture
    ends = DeformScene().build(_arap())
    assert np.abs(ends.positions - g.positions).max() > 0.05


def test_no_pick_mode_or_the_ffd_method_ignores_clicks_and_the_button_clears_the_regions():
    p = _arap(handles="1453:0.2", fixed="577:0.1")
    assert DeformScene.picked(p, {"vertex": 10}) == p  # pick = none
    assert DeformScene.picked(dataclasses.replace(p, pick="fixed"), {}) == dataclasses.replace(p, pick="fixed")
    f = _p(pick="fixed")
    assert DeformScene.picked(f, {"vertex": 10}) == f  # FFD: picking only inspects
    [button] = DeformScene.buttons(p)
    cleared = DeformScene.press(p, button)
    assert cleared.fixed == "" and cleared.handles == ""
    assert DeformScene.buttons(cleared) == ()


def test_a_vertex_in_both_a_fixed_and_a_handle_region_is_a_handle():
    from viewer.scenes import deform

    p = _arap(fixed="1453:0.3", handles="1453:0.1")
    solver = deform._solver(*deform.mesh_key("spot"), p.weights, p.fixed, p.handles)
    assert not np.isin(solver.handles, solver.fixed).any()
    assert 1453 in solver.handles.tolist() and len(solver.fixed) > 0
    DeformScene().build(p)


def test_the_picked_vertex_comes_from_the_arap_mesh_s_pick_fields():
    g = DeformScene().build(_arap())
    fields = g.source.fields
    assert fields("vertex", 12) == {"vertex": 12}
    assert fields("face", 0) == {"vertex": int(g.source.get_mesh().faces[0][0])}
    assert fields("edge", 0) == {}


@pytest.mark.parametrize("values, words", [
    (dict(fixed="12"), r"deform.fixed entry 1 \('12'\): write 'vertex:radius'"),
    (dict(handles="5:0.1; x:0.2"), "deform.handles entry 2"),
    (dict(handles="99999:0.1"), r"valid: 0\.\.2929"),
    (dict(fixed="3:1.5"), "radius must be in 0..1"),
])
def test_bad_regions_say_which_key_and_what_is_valid(values, words):
    with pytest.raises(GeometryError, match=words):
        DeformScene().build(_arap(**values))


def test_bad_pick_mode_is_refused_by_the_settings():
    from viewer.settings import Settings

    with pytest.raises(Exception, match="none, fixed, handle"):
        Settings.preset("deform", "arap-bend").with_values("deform", pick="move")


def test_a_new_handle_set_refactors_once_and_shares_the_mesh_operators_while_drags_reuse_it():
    from viewer.scenes import deform

    name, stamp = deform.mesh_key("spot")
    a = deform._solver(name, stamp, "cotangent", "577:0.1", "1453:0.2")
    assert deform._solver(name, stamp, "cotangent", "577:0.1", "1453:0.2") is a  # cached per handle set
    b = deform._solver(name, stamp, "cotangent", "577:0.1", "1453:0.1")
    assert b is not a and b.ops is a.ops  # a re-factorization, the weights and Laplacian kept
    assert len(b.handles) < len(a.handles)
    ends = deform._solver(name, stamp, "cotangent", "", "")
    assert ends.ops is a.ops and "picked" not in DeformScene().build(_arap()).info["fixed / handle vertices"]
    # dragging the handle (deform.handle) or the amount slider changes no handle set
    p = _arap(fixed="577:0.1", handles="1453:0.2")
    before = deform._solver.cache_info().misses
    DeformScene().build(dataclasses.replace(p, handle=(0.0, 0.1, 0.0)))
    DeformScene().build(dataclasses.replace(p, amount=0.5))
    assert deform._solver.cache_info().misses == before
