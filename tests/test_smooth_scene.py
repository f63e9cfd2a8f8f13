"""The smooth scene (issue 14): the issue's commands, shrinkage measured, operators reused."""

from __future__ import annotations

import dataclasses

import pytest

from test_cli import run
from viewer.scenes.smooth import SmoothParams, SmoothScene, noisy
from viewer.scenes.subdivision import mesh_key
from viewer.settings import Settings


@pytest.mark.parametrize("argv", [
    ["--set", "smooth.mesh=bunny", "--set", "smooth.noise=0.01", "--set", "smooth.method=taubin",
     "--set", "smooth.iterations=20"],
    ["--set", "smooth.method=spectral", "--set", "smooth.eigenvectors=50"],
    ["--set", "smooth.color=mean-curvature"],
])
def test_the_issue_s_commands_work_verbatim(capsys, tmp_path, argv):
    out = tmp_path / "t.png"
    code, _, err = run(capsys, "render", "smooth", *argv, "--size", "96x96", "--out", str(out))
    assert code == 0, err
    assert out.exists()


def _volume(**values) -> float:
    g = SmoothScene().build(dataclasses.replace(SmoothParams(), **values))
    return float(g.info["volume vs the noisy mesh"].rstrip(" %"))


def test_laplacian_shrinks_and_taubin_keeps_the_volume():
    """On the 2.5k-vertex bunny over 50 iterations (the geometry tests hold Taubin to 1 % on a
    fine sphere; a coarse mesh's lowest frequencies are slightly amplified)."""
    laplacian, taubin = _volume(method="laplacian", iterations=50), _volume(method="taubin", iterations=50)
    assert laplacian < -5 and abs(taubin) < abs(laplacian) / 5


def test_a_slider_reuses_the_noisy_mesh_s_operators():
    SmoothScene().build(SmoothParams())
    misses = noisy.cache_info().misses
    for iterations in (5, 10, 30):
        SmoothScene().build(dataclasses.replace(SmoothParams(), iterations=iterations, lam=0.4))
    assert noisy.cache_info().misses == misses


def test_curvature_colour_and_chart():
    g = SmoothScene().build(Settings.preset("smooth", "mean-curvature").params)
    assert g.color_by == "mean curvature"
    assert {q.name for q in g.source.quantities()} >= {"mean curvature", "gaussian curvature"}
    g = SmoothScene().build(SmoothParams())
    assert [s.label for s in g.chart.series] == ["laplacian", "taubin", "implicit"]
    assert len(g.chart.x) == SmoothParams().iterations + 1


def test_a_slider_preview_leaves_the_chart_for_when_it_rests():
    p = SmoothParams()
    assert SmoothScene.preview(p).chart is False and SmoothScene().build(SmoothScene.preview(p)).chart is None
    assert SmoothScene().build(p).chart is not None


def test_the_explicit_preset_reports_divergence_and_the_implicit_one_stays_finite():
    """The same large step (5 squared mean edge lengths, cotangent weights): forward Euler is
    stopped and says so, its picture still finite; backward Euler stays bounded."""
    import numpy as np

    ex = SmoothScene().build(Settings.preset("smooth", "explicit-large-step").params)
    im = SmoothScene().build(Settings.preset("smooth", "implicit-large-step").params)
    assert ex.info["stability"].startswith("diverged after 2 iterations")
    assert im.info["stability"] == "finite after 1 iteration"
    size = np.ptp(noisy(*mesh_key("bunny"), 0.2, 1)[0].positions, axis=0).max()
    for g in (ex, im):
        assert np.isfinite(g.positions).all() and np.isfinite(g.normals).all()
    # the shown explicit iterate (the last within the bound) is already well out of shape; the
    # implicit result stays inside the noisy mesh's box
    assert np.ptp(ex.positions, axis=0).max() > 2 * size
    assert np.ptp(im.positions, axis=0).max() <= size
    # umbrella weights, step 1: p + Lp is the one-ring average, which forward Euler takes stably
    # (L's eigenvalues lie in [-2, 0]); so it runs to the end and says so
    small = dataclasses.replace(Settings.preset("smooth", "explicit-large-step").params, weights="uniform", step=1.0)
    g = SmoothScene().build(small)
    assert g.info["stability"] == "finite after 10 iterations"
