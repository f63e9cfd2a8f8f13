"""GL backends: EGL and OSMesa give the same pictures; failures are one clear message."""

from __future__ import annotations

import ctypes.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cases import CASES
from imagecompare import compare, load
from viewer import context
from viewer.errors import ContextError

REPO = Path(__file__).resolve().parents[1]


def _tessera(*args, env=None, cwd=None):
    return subprocess.run([sys.executable, "-m", "viewer", *args], capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, "PYTHONPATH": str(REPO), **(env or {})}, timeout=120)


def _require_osmesa():
    if ctypes.util.find_library("OSMesa") is None:
        if os.environ.get("CI"):
            pytest.fail("libOSMesa is missing in CI: .ci/run must install libosmesa6")
        pytest.skip("libOSMesa not installed (apt-get install libosmesa6)")


@pytest.mark.parametrize("name", ["sphere-strip-colors", "icosahedron-wireframe"])
def test_osmesa_matches_egl(name, offscreen, tmp_path):
    _require_osmesa()
    case = CASES[name]
    settings = case.settings()
    settings.save(tmp_path / "case.json")
    proc = _tessera("render", "--settings", str(tmp_path / "case.json"), "--backend", "osmesa",
                    "--out", str(tmp_path / "osmesa.png"))
    assert proc.returncode == 0, proc.stderr
    assert "(osmesa," in proc.stdout
    egl, _ = offscreen.render(settings)
    result = compare(load(tmp_path / "osmesa.png"), egl)
    assert result.matches, f"OSMesa and {offscreen.backend} differ on {result.fraction:.2%} of pixels"


def test_environment_variable_selects_backend(tmp_path):
    _require_osmesa()
    proc = _tessera("render", "shapes", "--size", "32x32", "--out", str(tmp_path / "o.png"),
                    env={"TESSERA_GL_BACKEND": "osmesa"})
    assert proc.returncode == 0 and "(osmesa," in proc.stdout, proc.stderr
    bad = _tessera("render", "shapes", "--out", str(tmp_path / "b.png"), env={"TESSERA_GL_BACKEND": "metal"})
    assert bad.returncode == 2 and "TESSERA_GL_BACKEND='metal'" in bad.stderr and "egl, osmesa" in bad.stderr


def test_no_working_backend_names_the_packages(monkeypatch):
    def broken(name):
        raise ContextError(f"{name} is broken here")

    monkeypatch.setattr(context, "_create", broken)
    with pytest.raises(ContextError) as err:
        context.create_context("auto")
    msg = str(err.value)
    assert "egl is broken" in msg and "osmesa is broken" in msg
    assert "libegl1" in msg and "libegl-mesa0" in msg and "libosmesa6" in msg


def test_describe_reports_what_tessera_needs(offscreen):
    info = context.describe(offscreen.ctx)
    assert info["version_code"] >= context.MIN_GL
    assert info["tessellation"] and info["geometry_shaders"] and info["max_samples"] >= 1
