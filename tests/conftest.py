from __future__ import annotations

import os
import pytest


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
def update_golden(request) -> bool:
    return request.config.getoption("--update-golden")
