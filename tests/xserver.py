"""A private Xvfb for window tests: started by the test itself, its DISPLAY handed to children."""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path


def require(tool: str) -> str:
    """The tool's path; in CI a missing tool fails the test, elsewhere it skips with the reason."""
    import pytest

    path = shutil.which(tool)
    if path is None:
        if os.environ.get("CI"):
            pytest.fail(f"{tool} is missing in CI: .ci/run must install it")
        pytest.skip(f"{tool} not installed (apt-get install xvfb xdotool)")
    return path


class Xvfb:
    def __init__(self, width=1600, height=1000):
        xvfb = require("Xvfb")
        read_fd, write_fd = os.pipe()
        self.proc = subprocess.Popen(
            [xvfb, "-displayfd", str(write_fd), "-screen", "0", f"{width}x{height}x24", "-nolisten", "tcp",
             "-noreset"],  # Xvfb otherwise resets when its last client leaves, between the driver's windows
            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        os.close(write_fd)
        deadline = time.monotonic() + 20
        number = b""
        with os.fdopen(read_fd, "rb") as pipe:
            while not number.endswith(b"\n") and time.monotonic() < deadline:
                chunk = pipe.read(1)
                if not chunk:
                    break
                number += chunk
        if not number.strip():
            self.stop()
            raise RuntimeError("Xvfb did not report a display number")
        self.display = f":{number.decode().strip()}"

    def stop(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def run_driver(script, out) -> dict:
    """Run a window driver script (tests/window_*driver.py) on a private Xvfb with real input
    (xdotool); its results.json. The driver runs in its own process: the window's GLX context
    and the tests' EGL context stay apart."""
    import json
    import sys

    require("xdotool")
    server = Xvfb()
    try:
        env = {**os.environ, "DISPLAY": server.display}
        env.pop("WAYLAND_DISPLAY", None)
        proc = subprocess.run([sys.executable, str(script), str(out)], env=env, capture_output=True, text=True,
                              timeout=300)
    finally:
        server.stop()
    assert proc.returncode == 0, f"driver failed:\n{proc.stdout}\n{proc.stderr}"
    return json.loads((out / "results.json").read_text())


def driver_fixture(script: str, folder: str):
    """A module-scoped pytest fixture `driven`: (its output folder, results) of the window driver
    tests/`script` run once (run_driver) for all the tests of a module."""
    import pytest

    @pytest.fixture(scope="module")
    def driven(tmp_path_factory):
        out = tmp_path_factory.mktemp(folder)
        return out, run_driver(Path(__file__).resolve().parent / script, out)

    return driven
