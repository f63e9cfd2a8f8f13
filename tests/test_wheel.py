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


def test_a_foreign_geometry_package_is_named_in_one_line(tmp_path):
    # tessera installs top-level `geometry` and `viewer`; a `geometry` from another distribution
    # that shadows ours must be reported, not half-imported
    fake = tmp_path / "geometry"
    fake.mkdir()
    (fake / "__init__.py").write_text("")
    code = "import viewer"
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{REPO}"}
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode != 0
    assert f"finds {fake / '__init__.py'}" in r.stderr and "its own virtual environment" in r.stderr
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    ok = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(REPO)},
                        capture_output=True, text=True, cwd=elsewhere)
    assert ok.returncode == 0, ok.stderr
