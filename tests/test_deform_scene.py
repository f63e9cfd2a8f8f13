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
