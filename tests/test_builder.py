"""Scene builds on the worker thread: a user error is a message for the panel; a bug keeps the
window alive but is not swallowed (the full traceback on stderr, the error in the panel)."""

from __future__ import annotations

import re
import threading
import time

import pytest

from geometry.errors import GeometryError
from viewer.builder import BuildFailed, SceneBuilder
from viewer.scenes.base import report_progress
from viewer.scenes.sphere import SphereScene
from viewer.settings import Settings


def build(builder: SceneBuilder, key: tuple):
    for _ in range(500):
        mesh = builder.mesh(key)
        if mesh is not None:
            return mesh
        time.sleep(0.01)
    raise AssertionError("the build never finished")


@pytest.fixture
def builder(offscreen):
    b = SceneBuilder(offscreen.ctx)
    yield b
    b.release()


def key(**values):
    return "sphere", Settings.default("sphere").with_values("sphere", **values).params


def test_a_build_is_cached_on_the_gpu(builder):
    k = key(latitudes=5)
    mesh = build(builder, k)
    assert builder.cached(k) and builder.mesh(k) is mesh and not builder.pending


def test_a_user_error_is_the_message_alone(builder, monkeypatch, capfd):
    def fails(self, params):
        raise GeometryError("sphere: this build fails on purpose")

    monkeypatch.setattr(SphereScene, "build", fails)
    with pytest.raises(BuildFailed, match="^sphere: this build fails on purpose$"):
        build(builder, key(latitudes=6))
    assert "Traceback" not in capfd.readouterr().err
    assert not builder.pending


def test_a_bug_shows_in_the_panel_and_its_traceback_on_stderr(builder, monkeypatch, capfd):
    def buggy(self, params):
        return {}["no such key"]

    monkeypatch.setattr(SphereScene, "build", buggy)
    with pytest.raises(BuildFailed) as info:
        build(builder, key(latitudes=7))
    assert "internal error building 'sphere': KeyError" in str(info.value) and "stderr" in str(info.value)
    err = capfd.readouterr().err
    assert "Traceback" in err and "in buggy" in err and "KeyError: 'no such key'" in err
    monkeypatch.undo()
    assert build(builder, key(latitudes=7)) is not None  # the builder goes on working


def test_closing_does_not_wait_for_a_build_stuck_on_a_file(offscreen, monkeypatch):
    """A build blocked in a read (a FIFO, a dead network share) must not keep the window from
    closing: release returns at once and the stuck thread does not hold the process."""
    import threading

    from viewer import builder as builder_module

    stuck = threading.Event()
    timer = threading.Timer(3.0, stuck.set)  # so that a failing run ends rather than hangs
    timer.start()
    monkeypatch.setattr(builder_module, "_build", lambda key: stuck.wait() and None)
    b = SceneBuilder(offscreen.ctx)
    assert b.mesh(key(latitudes=9)) is None and b.pending
    t0 = time.perf_counter()
    b.release()
    waited = time.perf_counter() - t0
    stuck.set()
    timer.cancel()
    assert waited < 1.0
    assert all(t.daemon for t in threading.enumerate() if t.name.startswith("tessera-build"))


def test_a_scene_with_nothing_to_draw_uploads_and_draws_nothing(builder, offscreen, monkeypatch):
    """Zero vertices, empty draw calls and overlays: no empty GPU buffer, and the view is just
    the background (moderngl refuses empty buffers: "the buffer cannot be empty")."""
    import numpy as np

    from viewer.offscreen import RenderTarget
    from viewer.scenes.base import Draw, Lines, SceneGeometry

    def empty(self, params):
        return SceneGeometry(np.zeros((0, 3)), np.zeros((0, 3)),
                             [Draw("triangles", np.zeros(0, int)), Draw("triangle_strip", [])],
                             lines=[Lines(np.zeros((0, 3)), "lines"), Lines(np.zeros((0, 3)), "points")])

    monkeypatch.setattr(SphereScene, "build", empty)
    mesh = build(builder, key(latitudes=11))
    assert mesh.stats["triangles"] == 0 and mesh.stats["vertices"] == 0
    settings = Settings.default("sphere").with_values("display", wireframe=True, normal_vectors=True)
    target = RenderTarget(offscreen.ctx, (32, 32), 0)
    try:
        target.fbo.use()
        offscreen.renderer.draw(mesh, settings.display, settings.camera, (0, 0, 32, 32))
        image = target.read()
    finally:
        target.release()
    assert (image == image[:, :1]).all()  # the vertical background gradient alone
    # an empty draw call beside a real one is left out; the real one is drawn
    monkeypatch.setattr(SphereScene, "build", lambda self, p: SceneGeometry(
        np.eye(3), np.ones((3, 3)), [Draw("triangles", []), Draw("triangles", [0, 1, 2])]))
    mesh = build(builder, key(latitudes=12))
    assert len(mesh.ranges) == 1 and mesh.stats["triangles"] == 1


def test_a_slow_build_shows_the_levels_it_has_done(builder, monkeypatch):
    """A scene reporting its way (report_progress) shows "level 3 of 5" and the fraction done."""
    reached = [threading.Event() for _ in range(3)]
    go = [threading.Event() for _ in range(3)]
    real = SphereScene.build

    def by_levels(self, params):
        for step, done in enumerate((0, 2, 5)):
            report_progress(done, 5)
            reached[step].set()
            assert go[step].wait(10)
        return real(self, params)

    monkeypatch.setattr(SphereScene, "build", by_levels)
    k = key(latitudes=9)

    def status_after(step):
        assert reached[step].wait(10)
        assert builder.mesh(k) is None
        return builder.status, builder.progress

    builder.mesh(k)  # starts the build
    status, progress = status_after(0)
    assert re.fullmatch(r"building sphere: level 1 of 5 \.\.\. \d+\.\d s", status) and progress == 0.0
    go[0].set()
    status, progress = status_after(1)
    assert status.startswith("building sphere: level 3 of 5 ... ") and progress == pytest.approx(0.4)
    go[1].set()
    status, progress = status_after(2)
    assert status.startswith("building sphere: 5 levels done, finishing ... ") and progress == 1.0
    go[2].set()
    assert build(builder, k) is not None
    assert builder.status is None and builder.progress is None


def test_progress_outside_the_builder_is_a_no_op():
    report_progress(1, 2)  # the CLI and the tests build scenes with nobody listening
    assert SphereScene().build(key(latitudes=5)[1]).n_triangles > 0


def test_a_build_without_reports_shows_its_elapsed_time(builder, monkeypatch):
    started, go = threading.Event(), threading.Event()
    real = SphereScene.build

    def slow(self, params):
        started.set()
        assert go.wait(10)
        return real(self, params)

    monkeypatch.setattr(SphereScene, "build", slow)
    k = key(latitudes=11)
    builder.mesh(k)
    assert started.wait(10) and builder.mesh(k) is None
    assert re.fullmatch(r"building sphere \.\.\. \d+\.\d s", builder.status) and builder.progress is None
    go.set()
    assert build(builder, k) is not None
