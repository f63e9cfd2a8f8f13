"""The installed wheel finds its shaders and assets and renders, away from the checkout."""

from __future__ import annotations

import os
import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from PIL import Image

REPO = Path(__file__).resolve().parents[1]


def _run(*cmd, cwd=None, env=None):
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env, timeout=300)
    assert proc.returncode == 0, f"{' '.join(map(str, cmd))}\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    pytest.importorskip("hatchling", reason="building the wheel offline needs hatchling (pip install -e '.[test]')")
    out = tmp_path_factory.mktemp("dist")
    _run(sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(REPO))
    (path,) = out.glob("tessera-*.whl")
    return path


def test_wheel_carries_shaders_and_assets(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "viewer/_data/shaders/mesh.glsl" in names
    assert "viewer/_data/assets/PROVENANCE.md" in names and "viewer/_data/assets/teapot.bpt" in names
    assert "geometry/primitives.py" in names
    assert not any(n.startswith("tests/") for n in names)


def test_installed_wheel_renders(wheel, tmp_path):
    venv = tmp_path / "venv"
    _run(sys.executable, "-m", "venv", "--without-pip", str(venv))
    purelib = next((venv / "lib").glob("python*/site-packages"))
    # Dependencies come from this environment's site-packages (no download); tessera from the wheel.
    (purelib / "deps.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    _run(sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "-q", "--no-deps", str(wheel))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    where = _run(str(venv / "bin" / "python"), "-c", "import viewer, viewer.resources as r; print(viewer.__file__); print(r.shader_dir())",
                 cwd=tmp_path, env=env).stdout.split()
    assert all(str(purelib) in w for w in where), where
    png = tmp_path / "wheel.png"
    _run(str(venv / "bin" / "tessera"), "render", "sphere", "--size", "64x48", "--out", str(png), cwd=tmp_path, env=env)
    assert Image.open(png).size == (64, 48)
