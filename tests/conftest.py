from __future__ import annotations

import os
import tempfile

import pytest

# The window remembers its panel width and recent files in a preferences file; tests (and the
# window driver they start) keep theirs in a folder of their own, never the user's ~/.config.
os.environ.setdefault("TESSERA_CONFIG_DIR", tempfile.mkdtemp(prefix="tessera-test-config-"))


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", help="rewrite tests/golden/*.png from the current renderer")


@pytest.fixture(scope="session")
def _offscreen_session():
    """One standalone GL context for the whole run (the backend $TESSERA_GL_BACKEND asks for, else auto)."""
    from viewer.offscreen import OffscreenRenderer

    renderer = OffscreenRenderer(os.environ.get("TESSERA_GL_BACKEND"))
    yield renderer
    renderer.release()


@pytest.fixture
def offscreen(_offscreen_session):
    """The session's renderer with its context current (other tests may have made their own)."""
    from viewer.context import activate

    activate(_offscreen_session.ctx)
    yield _offscreen_session


@pytest.fixture
def make_gui(offscreen):
    """make_gui(size) -> (ctx, renderer, target): an imgui context with our moderngl imgui renderer
    and an offscreen target of `size`, released after the test (the panel tests draw into it)."""
    from imgui_bundle import imgui

    from viewer.imgui_renderer import ImguiRenderer
    from viewer.offscreen import RenderTarget

    made = []

    def make(size):
        imgui.create_context()
        io = imgui.get_io()
        io.set_ini_filename("")
        io.display_size = size
        made.append((ImguiRenderer(offscreen.ctx), RenderTarget(offscreen.ctx, size, 0)))
        return (offscreen.ctx, *made[-1])

    yield make
    for renderer, target in made:
        target.release()
        renderer.release()
        imgui.destroy_context()


@pytest.fixture
def update_golden(request) -> bool:
    return request.config.getoption("--update-golden")
