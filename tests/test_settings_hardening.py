"""Bad settings input found by fuzzing: each gets one short SettingsError line naming the file or
key, nothing hangs or reads without end, and relative paths in a file mean the file's own folder."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from viewer.errors import SettingsError
from viewer.params import shown
from viewer.scenes.subdivision import BUILT_IN, base_mesh
from viewer.settings import MAX_SETTINGS_BYTES, Settings

REPO = Path(__file__).resolve().parents[1]
LINE = 200  # the longest error line a user should see


def _limited_memory():
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))  # a regression fails, it cannot eat the machine


def tessera(*argv: str, timeout: float = 60) -> subprocess.CompletedProcess:
    """The CLI in its own process: a read that blocks or never ends is a failed test, not a hung suite."""
    return subprocess.run([sys.executable, "-m", "viewer.cli", *argv], cwd=REPO, capture_output=True, text=True,
                          timeout=timeout, preexec_fn=_limited_memory if os.name == "posix" else None)


@pytest.fixture
def no_hang():
    """In-process guard: SIGALRM interrupts a blocking open() or read() after 10 s."""
    if not hasattr(signal, "SIGALRM"):
        pytest.skip("needs SIGALRM")

    def stop(*_):
        raise TimeoutError("blocked")

    old = signal.signal(signal.SIGALRM, stop)
    signal.alarm(10)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def error_of(fn, *args, **kwargs) -> str:
    """The SettingsError message `fn` raises: one line, at most LINE characters."""
    with pytest.raises(SettingsError) as err:
        fn(*args, **kwargs)
    message = str(err.value)
    assert "\n" not in message and len(message) <= LINE, f"{len(message)} characters: {message[:300]}"
    return message


def write(path: Path, data: dict | str | bytes) -> Path:
    if isinstance(data, dict):
        data = json.dumps(data)
    path.write_bytes(data if isinstance(data, bytes) else data.encode("utf-8"))
    return path


# 1. not a regular file; too large

@pytest.mark.skipif(not hasattr(os, "mkfifo") or not os.path.exists("/dev/zero"), reason="needs FIFOs and /dev/zero")
@pytest.mark.parametrize("kind, words", [("fifo", "a FIFO"), ("device", "a character device"),
                                         ("link to device", "a character device"), ("folder", "a folder")])
def test_the_cli_refuses_a_settings_path_that_is_not_a_regular_file(tmp_path, kind, words):
    path = tmp_path / "s.json"
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "device":
        path = Path("/dev/zero")
    else:
        path.symlink_to("/dev/zero")
    done = tessera("render", "--settings", str(path), "--out", str(tmp_path / "x.png"))
    assert done.returncode == 2, done.stderr[-500:]
    assert done.stderr.count("\n") == 1 and done.stderr.startswith(f"tessera: error: {path}: ")
    assert "not a regular file" in done.stderr and words in done.stderr


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_file_swapped_for_a_fifo_after_the_check_neither_blocks_nor_is_read(tmp_path, monkeypatch, no_hang):
    """The stat before opening sees a regular file; the file opened is a FIFO (the race): fstat refuses it."""
    regular = write(tmp_path / "regular.json", {"scene": "sphere"})
    fifo = tmp_path / "s.json"
    os.mkfifo(fifo)
    real_stat = os.stat
    monkeypatch.setattr(os, "stat", lambda p, *a, **k: real_stat(regular if str(p) == str(fifo) else p, *a, **k))
    assert "a FIFO" in error_of(Settings.load, fifo)


def test_a_settings_file_over_the_size_limit_is_refused(tmp_path):
    path = write(tmp_path / "big.json", '{"scene": "sphere"}' + " " * MAX_SETTINGS_BYTES)
    message = error_of(Settings.load, path)
    assert str(path) in message and "too large" in message and "1 MiB" in message
    write(path, '{"scene": "sphere"}' + " " * (MAX_SETTINGS_BYTES - 19))  # exactly the limit is fine
    assert Settings.load(path).scene == "sphere"


# 2. huge values: the length is checked first, and every shown value is short

def test_a_huge_list_in_a_settings_file_is_a_short_error_at_once(tmp_path):
    n = (MAX_SETTINGS_BYTES - 100) // 2
    path = write(tmp_path / "w.json", '{"scene": "curve", "curve": {"weights": [' + ",".join(["1"] * n) + "]}}")
    t0 = time.perf_counter()
    message = error_of(Settings.load, path)
    assert time.perf_counter() - t0 < 2.0
    assert "curve.weights" in message and f"({n} items)" in message and "0 to 64 numbers" in message


@pytest.mark.parametrize("form", ["with_values", "with_override"])
def test_a_huge_list_set_directly_is_a_short_error_at_once(form):
    n = 5_000_000
    s = Settings.default("curve")
    t0 = time.perf_counter()
    if form == "with_values":
        message = error_of(s.with_values, "curve", weights=(1.0,) * n)
    else:
        message = error_of(s.with_override, "curve.weights=" + ",".join(["1"] * n))
    assert time.perf_counter() - t0 < 1.0
    assert "curve.weights" in message and "0 to 64 numbers" in message


@pytest.mark.parametrize("text", [
    '{"scene": "sphere", "sphere": {"KEY": 1}}',            # an unknown key
    '{"scene": "KEY"}',                                      # an unknown scene
    '{"scene": "sphere", "KEY": {}}',                        # an unknown section
    '{"scene": "sphere", "sphere": {"normals": "KEY"}}',     # not one of the choices
    '{"scene": "sphere", "tessera": "KEY"}',                 # the format version
    '{"scene": "sphere", "display": {"color": ["KEY", 0, 0]}}',
])
def test_long_text_in_a_settings_file_is_shown_shortened(tmp_path, monkeypatch, text):
    monkeypatch.chdir(tmp_path)  # the error line's length is the shown value's, not pytest's folder name's
    path = write(Path("s.json"), text.replace("KEY", "x" * 100_000))
    assert error_of(Settings.load, path).startswith("s.json: ")


@pytest.mark.parametrize("assignment", ["sphere.normals=" + "x" * 10**5, "x" * 10**5 + ".key=1",
                                        "sphere." + "x" * 10**5 + "=1", "x" * 10**5])
def test_long_text_in_set_is_shown_shortened(assignment):
    error_of(Settings.default("sphere").with_override, assignment)


def test_long_names_of_presets_scenes_and_files_are_shown_shortened(tmp_path):
    error_of(Settings.preset, "sphere", "x" * 10**5)
    error_of(Settings.default, "x" * 10**5)
    long = tmp_path / ("d" * 200) / ("e" * 200) / "s.json"
    message = error_of(Settings.load, long)
    assert message.endswith("s.json: cannot read settings (No such file or directory)")


def test_shown_is_short_and_never_builds_the_whole_repr():
    assert shown("abc") == "'abc'" and shown(12) == "12" and shown(Path("/a/b.json")) == "/a/b.json"
    assert shown((1.0, 2.0)) == "(1.0, 2.0)"
    assert len(shown(list(range(10**6)))) <= 60 and "(1000000 items)" in shown(list(range(10**6)))
    assert "(100000 characters)" in shown("x" * 10**5)
    assert shown(10**5000) == "an integer of 5001 digits"
    assert shown(Path("a\0b\nc")) == "a\\x00b\\nc"
    assert len(shown([[[[[[[[1]]]]]]]] * 100)) <= 60


# 3. integers over Python's 4300-digit limit

@pytest.mark.parametrize("key, value", [("sphere", {"latitudes": "HUGE"}), ("camera", {"azimuth": "HUGE"}),
                                        ("curve", {"weights": ["HUGE"]}), ("tessera", "HUGE")])
def test_an_integer_over_4300_digits_in_a_settings_file_is_a_settings_error(tmp_path, key, value):
    scene = "curve" if key == "curve" else "sphere"
    text = json.dumps({"scene": scene, key: value}).replace('"HUGE"', "9" * 5000)
    path = write(tmp_path / "s.json", text)
    message = error_of(Settings.load, path)
    assert str(path) in message and "an integer of 5000 digits" in message
    if key != "tessera":
        assert f"{key}.{next(iter(value))}" in message


@pytest.mark.parametrize("assignment", ["sphere.latitudes=", "camera.azimuth=", "render.samples=", "curve.weights=1,"])
def test_an_integer_over_4300_digits_in_set_is_a_settings_error(assignment):
    scene = "curve" if assignment.startswith("curve") else "sphere"
    message = error_of(Settings.default(scene).with_override, assignment + "9" * 5000)
    assert assignment.split("=")[0] in message


def test_a_huge_python_integer_given_directly_is_a_settings_error():
    message = error_of(Settings.default("sphere").with_values, "render", width=10**5000)
    assert "render.width: an integer of 5001 digits is not valid" in message


# 4. files that are not JSON text, nested too deep, NUL characters in paths

@pytest.mark.parametrize("data, words", [
    (b"[" * 100_000, ["nested too deeply"]),
    ('{"scene": "sphere", "display": {"background": "gradient"}}\n{"\xff'.encode("latin-1"), [":2:", "not UTF-8", "0xff"]),
    ('{"scene": "sphere"}'.encode("utf-16"), ["UTF-16", "UTF-8"]),
    ('{"scene": "sphere"}'.encode("utf-16-le"), ["NUL", "UTF-8"]),
])
def test_bytes_that_are_not_json_text_get_one_line_naming_the_file(tmp_path, data, words):
    path = write(tmp_path / "s.json", data)
    message = error_of(Settings.load, path)
    assert message.startswith(str(path))
    for w in words:
        assert w in message


def test_a_utf8_byte_order_mark_is_fine(tmp_path):
    assert Settings.load(write(tmp_path / "s.json", '{"scene": "sphere"}'.encode("utf-8-sig"))).scene == "sphere"


def test_a_nul_in_a_path_is_a_settings_error(tmp_path):
    path = write(tmp_path / "s.json", {"scene": "subdivision", "subdivision": {"mesh": "a\0b.obj"}})
    message = error_of(Settings.load, path)
    assert str(path) in message and "subdivision.mesh" in message and "NUL" in message
    assert "NUL" in error_of(Settings.default("subdivision").with_override, "subdivision.mesh=a\0b.obj")
    message = error_of(Settings.load, str(tmp_path / "s\0.json"))
    assert "s\\x00.json" in message and "NUL" in message


# 5. plain ASCII decimal numbers only; the format version is an integer

@pytest.mark.parametrize("assignment", ["camera.azimuth=1_0", "sphere.latitudes=1_0", "sphere.latitudes=٦٤",
                                        "camera.azimuth=٦٤", "camera.azimuth=１.５", "curve.weights=1_0,2",
                                        "curve.points=0,0; 1_0,1", "display.color=#١٢٣٤٥٦", "display.color=0_0,0,0",
                                        "camera.azimuth=infinity"])
def test_only_plain_ascii_decimal_numbers_are_numbers(assignment):
    scene = "curve" if assignment.startswith("curve") else "sphere"
    assert "is not valid" in error_of(Settings.default(scene).with_override, assignment)


@pytest.mark.parametrize("assignment, value", [("camera.azimuth=-1.5e1", -15.0), ("camera.azimuth=+.5", 0.5),
                                               ("camera.azimuth= 7. ", 7.0), ("sphere.latitudes=+12", 12)])
def test_plain_numbers_still_parse(assignment, value):
    s = Settings.default("sphere").with_override(assignment)
    section, key = assignment.split("=")[0].split(".")
    assert getattr(s.section(section), key) == value


@pytest.mark.parametrize("version", ["true", "1.0", '"1"'])
def test_the_format_version_must_be_the_integer(tmp_path, version):
    path = write(tmp_path / "s.json", '{"tessera": %s, "scene": "sphere"}' % version)
    assert "settings format" in error_of(Settings.load, path)
    assert Settings.load(write(path, '{"tessera": 1, "scene": "sphere"}')).scene == "sphere"


# 6. relative paths in a settings file mean its own folder

OCTAHEDRON = "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n" \
             "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n"


def test_a_relative_mesh_in_a_settings_file_is_read_from_the_files_folder(tmp_path, monkeypatch):
    folder = tmp_path / "shot"
    (folder / "meshes").mkdir(parents=True)
    (folder / "meshes" / "o.obj").write_text(OCTAHEDRON)
    write(folder / "s.json", {"scene": "subdivision", "subdivision": {"mesh": "meshes/o.obj"}})
    monkeypatch.chdir(tmp_path)
    assert Settings.load("shot/s.json").params.mesh == str(folder.resolve() / "meshes" / "o.obj")


@pytest.mark.parametrize("name", BUILT_IN)
def test_built_in_mesh_names_are_not_paths(tmp_path, name):
    (tmp_path / name).write_text(OCTAHEDRON)  # a file of that name beside the settings changes nothing
    path = write(tmp_path / "s.json", {"scene": "subdivision", "subdivision": {"mesh": name}})
    assert Settings.load(path).params.mesh == name
    Settings.load(path).save(path)
    assert json.loads(path.read_text())["subdivision"]["mesh"] == name


def test_absolute_and_home_paths_are_kept(tmp_path):
    for mesh in ("/elsewhere/o.obj", "~/o.obj"):
        path = write(tmp_path / "s.json", {"scene": "subdivision", "subdivision": {"mesh": mesh}})
        assert Settings.load(path).params.mesh == mesh


def test_saved_paths_are_relative_inside_the_files_folder_and_absolute_outside(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "shots" / "meshes").mkdir(parents=True)
    s = Settings.default("subdivision")
    cases = {"shots/meshes/o.obj": "meshes/o.obj",      # under the JSON's folder: relative to it
             "other/o.obj": str(tmp_path / "other" / "o.obj"),  # elsewhere: absolute
             str(tmp_path / "shots" / "o.obj"): "o.obj"}
    for mesh, written in cases.items():
        s.with_values("subdivision", mesh=mesh).save("shots/s.json")
        assert json.loads(Path("shots/s.json").read_text())["subdivision"]["mesh"] == written
        assert json.loads(s.with_values("subdivision", mesh=mesh).to_json("shots/s.json"))["subdivision"]["mesh"] \
            == written
    # without the file it goes to, every path is absolute: it reproduces from anywhere
    assert json.loads(s.with_values("subdivision", mesh="m.obj").to_json())["subdivision"]["mesh"] \
        == str(tmp_path / "m.obj")


def test_a_screenshot_folder_moved_with_its_mesh_still_reproduces_it(tmp_path, monkeypatch):
    shots = tmp_path / "shots"
    shots.mkdir()
    (shots / "o.obj").write_text(OCTAHEDRON)
    monkeypatch.chdir(tmp_path)
    Settings.default("subdivision").with_override("subdivision.mesh=shots/o.obj").save(shots / "s.json")
    moved = tmp_path / "elsewhere" / "moved"
    moved.parent.mkdir()
    shots.rename(moved)
    monkeypatch.chdir(moved.parent)
    loaded = Settings.load(moved / "s.json")
    assert loaded.params.mesh == str(moved.resolve() / "o.obj")
    assert len(base_mesh(loaded.params.mesh).face_sizes) == 8
    loaded.save(moved / "s.json")  # and saved again where it is, it stays relative
    assert json.loads((moved / "s.json").read_text())["subdivision"]["mesh"] == "o.obj"


def test_a_settings_file_through_a_symlink_reads_paths_beside_the_real_file(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "real" / "o.obj").write_text(OCTAHEDRON)
    write(tmp_path / "real" / "s.json", {"scene": "subdivision", "subdivision": {"mesh": "o.obj"}})
    (tmp_path / "link.json").symlink_to(tmp_path / "real" / "s.json")
    assert Settings.load(tmp_path / "link.json").params.mesh == str((tmp_path / "real").resolve() / "o.obj")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_saving_over_a_fifo_is_refused_without_blocking(tmp_path, no_hang):
    fifo = tmp_path / "s.json"
    os.mkfifo(fifo)
    assert "not a regular file" in error_of(Settings.default("sphere").save, fifo)
