"""Scene builds on the worker thread: a user error is a message for the panel; a bug keeps the
window alive but is not swallowed (the full traceback on stderr, the error in the panel)."""

from __future__ import annotations

import time

import pytest

from geometry.errors import GeometryError
from viewer.builder import BuildFailed, SceneBuilder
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
