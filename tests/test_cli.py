"""The `tessera` command as a user runs it: outputs, and one-line errors with exit code 2."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from imagecompare import compare, load
from viewer.cli import main
from viewer.settings import Settings

REPO = Path(__file__).resolve().parents[1]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_scenes_lists_every_parameter(capsys):
    code, out, _ = run(capsys, "scenes")
    assert code == 0
    for key in ("sphere.latitudes", "sphere.layout", "shapes.shape", "display.strip_colors", "render.samples"):
        assert key in out
    assert "[1, 256]" in out and "one of strips, list" in out


def test_render_writes_png_of_requested_size(capsys, tmp_path):
    out_png = tmp_path / "s.png"
    code, out, _ = run(capsys, "render", "sphere", "--set", "sphere.latitudes=6", "--set", "sphere.normals=facet",
                       "--set", "display.strip_colors=true", "--size", "200x120", "--samples", "4", "--out", str(out_png))
    assert code == 0
    assert Image.open(out_png).size == (200, 120)
    assert "strip + fan indices" in out and "list indices" in out


def test_settings_file_reproduces_image(capsys, tmp_path):
    first = tmp_path / "a.png"
    code, _, _ = run(capsys, "render", "shapes", "--set", "shapes.shape=icosahedron", "--set", "camera.azimuth=70",
                     "--size", "96x96", "--out", str(first))
    assert code == 0
    again = tmp_path / "again.png"
    code, _, _ = run(capsys, "render", "--settings", str(first.with_suffix(".json")), "--out", str(again))
    assert code == 0
    assert np.array_equal(load(first), load(again))
    # ...and a different setting on top of the file gives a different picture
    other = tmp_path / "other.png"
    run(capsys, "render", "--settings", str(first.with_suffix(".json")), "--set", "camera.azimuth=10", "--out", str(other))
    assert not compare(load(other), load(first)).matches
    run(capsys, "render", "sphere", "--size", "32x32", "--no-settings", "--out", str(tmp_path / "bare.png"))
    assert (tmp_path / "bare.png").exists() and not (tmp_path / "bare.json").exists()


@pytest.mark.parametrize(
    "argv, words",
    [
        (["render", "sphere", "--set", "sphere.latitudez=3"], ["unknown key", "latitudes"]),
        (["render", "sphere", "--set", "sphere.latitudes=-3"], ["sphere.latitudes", "[1, 256]"]),
        (["render", "sphere", "--size", "800by600"], ["--size", "WIDTHxHEIGHT"]),
        (["render", "sphere", "--size", "8x6"], ["render.width", "[16, 8192]"]),
        (["render", "teacup"], ["unknown scene 'teacup'", "shapes, sphere"]),
        (["render", "sphere", "--out", "/proc/nope/x.png"], ["cannot write", "/proc"]),
        (["render", "--settings", "/nonexistent/s.json"], ["/nonexistent/s.json", "cannot read"]),
        (["render", "sphere", "--backend", "vulkan"], ["vulkan", "auto, egl, osmesa"]),
        (["render"], ["scene name or --settings"]),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, words):
    if "--out" not in argv:
        argv = argv + ["--out", str(tmp_path / "x.png")]
    code, out, err = run(capsys, *argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tessera: error:"), err
    for w in words:
        assert w in lines[0]
    assert "Traceback" not in err
    assert not (tmp_path / "x.png").exists()


def test_info_lists_both_backends(capsys):
    code, out, _ = run(capsys, "info")
    assert code == 0
    assert out.startswith("egl ") and "\nosmesa " in out
    assert "OpenGL 4." in out and "tessellation" in out


def test_console_entry_point_runs_as_module(tmp_path):
    """`python -m viewer` is the same program as the `tessera` script (and errors cleanly)."""
    proc = subprocess.run([sys.executable, "-m", "viewer", "render", "sphere", "--set", "sphere.bogus=1"],
                          capture_output=True, text=True, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": str(REPO)})
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr


def test_gallery_writes_presets_settings_and_contact_sheet(capsys, tmp_path):
    code, out, _ = run(capsys, "gallery", "--out", str(tmp_path), "--size", "64x64")
    assert code == 0
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert "gallery.png" in pngs and "sphere-strips.png" in pngs
    settings = json.loads((tmp_path / "sphere-strips.json").read_text())
    assert settings["scene"] == "sphere" and settings["display"]["strip_colors"] is True
    assert Image.open(tmp_path / "gallery.png").size[0] == 4 * 64


@pytest.mark.parametrize("display", [None, ":4242"])
def test_main_job_without_a_usable_display_renders_the_gallery(tmp_path, display):
    """`tessera` with no display, or one glfw cannot open, says so in one line and renders out/."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    if display:
        env["DISPLAY"] = display
    proc = subprocess.run([sys.executable, "-m", "viewer"], capture_output=True, text=True, cwd=tmp_path,
                          env={**env, "PYTHONPATH": str(REPO)}, timeout=300)
    assert proc.returncode == 0, proc.stderr
    first = proc.stdout.splitlines()[0]
    assert first.startswith("tessera: ") and "rendering the gallery offscreen into out/" in first
    assert ("no display" in first) if display is None else ("cannot open a window" in first)
    assert (tmp_path / "out" / "gallery.png").exists()
    assert "Traceback" not in proc.stderr


def test_a_scene_that_disagrees_with_the_settings_file_is_an_error_for_render_and_the_window(
        capsys, tmp_path, monkeypatch):
    """The same input, the same answer: exit 2 with one line, before any window or image."""
    settings = tmp_path / "s.json"
    Settings.default("sphere").save(settings)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("DISPLAY", raising=False)  # the window path would render the gallery instead
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    for argv in (["render", "curve", "--settings", str(settings), "--out", str(tmp_path / "x.png")],
                 ["--scene", "curve", "--settings", str(settings)]):
        code, out, err = run(capsys, *argv)
        lines = err.strip().splitlines()
        assert code == 2 and len(lines) == 1 and lines[0].startswith("tessera: error:"), (argv, err)
        assert "'curve' conflicts with" in lines[0] and "scene 'sphere'" in lines[0]
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "out").exists()
    # the file's own scene beside it is fine
    code, _, _ = run(capsys, "render", "sphere", "--settings", str(settings), "--size", "32x32",
                     "--out", str(tmp_path / "ok.png"))
    assert code == 0


def test_samples_above_the_context_are_clamped_with_one_note_and_recorded(capsys, tmp_path, offscreen):
    top = offscreen.ctx.max_samples
    if top >= 16:
        pytest.skip("this context has 16 samples")
    out_png = tmp_path / "s.png"
    code, _, err = run(capsys, "render", "sphere", "--samples", "16", "--size", "64x64", "--out", str(out_png))
    assert code == 0
    used = max(n for n in (0, 1, 2, 4, 8, 16) if n <= top)
    assert err.strip().splitlines() == [
        f"tessera: note: render.samples=16 is more than this GL context allows ({top}); drawing with {used}"]
    assert json.loads(out_png.with_suffix(".json").read_text())["render"]["samples"] == used
    again = tmp_path / "again.png"  # the written settings reproduce the image, without a note
    code, _, err = run(capsys, "render", "--settings", str(out_png.with_suffix(".json")), "--out", str(again))
    assert code == 0 and err == ""
    assert np.array_equal(load(out_png), load(again))


@pytest.mark.parametrize("argv", [["--scene", "sphere", "render", "shapes"], ["--set", "sphere.latitudes=5", "gallery"],
                                  ["--settings", "s.json", "render"]])
def test_window_options_before_a_command_are_refused_not_ignored(argv, capsys):
    assert main(argv + ["--out", "never.png"] if argv[-1] != "gallery" else argv + ["--out", "never"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "the window's options; put them after it" in err[0]


# -- hardening (issue 10): bad input gets one line, nothing hangs, nothing is half-written ----------

def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tessera: error:") and "Traceback" not in err, err
    return lines[0]


def files_in(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.mark.parametrize("size", ["9" * 4400 + "x10", "10x" + "9" * 30, "٦٤x٦٤", "６４x６４", "64x٦٤", "1e2x64"])
def test_size_takes_ascii_digits_only(capsys, tmp_path, size):
    code, _, err = run(capsys, "render", "sphere", "--size", size, "--out", str(tmp_path / "x.png"))
    assert code == 2
    line = one_error_line(err)
    assert "--size" in line and "e.g. 800x600" in line and len(line) < 200
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("ext, fmt", [(".png", "PNG"), (".jpg", "JPEG"), (".JPEG", "JPEG"), (".bmp", "BMP"),
                                      (".tif", "TIFF"), (".tiff", "TIFF"), (".webp", "WEBP")])
def test_the_image_is_written_in_the_format_its_extension_names(capsys, tmp_path, ext, fmt):
    from viewer.images import IMAGE_FORMATS

    if ext.lower() not in IMAGE_FORMATS:
        pytest.skip(f"this Pillow cannot write {fmt}")
    out_img = tmp_path / f"a{ext}"
    code, out, _ = run(capsys, "render", "sphere", "--size", "32x24", "--out", str(out_img))
    assert code == 0 and out.startswith(str(out_img))
    with Image.open(out_img) as im:
        assert im.format == fmt and im.size == (32, 24) and im.mode == "RGB"
    assert Settings.load(tmp_path / "a.json").render.width == 32
    assert files_in(tmp_path) == sorted([out_img.name, "a.json"])


@pytest.mark.parametrize("name", ["a.json", "a.JSON", "a.gif", "a.txt", "a", "a.png.json", ".png"])
@pytest.mark.parametrize("no_settings", [False, True])
def test_an_extension_that_is_no_image_format_is_refused_with_the_valid_ones(capsys, tmp_path, name, no_settings):
    code, _, err = run(capsys, "render", "sphere", "--size", "32x32", "--out", str(tmp_path / name),
                       *(["--no-settings"] if no_settings else []))
    assert code == 2
    line = one_error_line(err)
    assert "valid: .png, .jpg, .jpeg, .bmp" in line
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("out", ["g.png", "g.json", "g.JPG"])
def test_gallery_out_is_a_folder_not_an_image_name(capsys, tmp_path, out):
    code, _, err = run(capsys, "gallery", "--out", str(tmp_path / out), "--size", "16x16")
    assert code == 2 and "expected a folder" in one_error_line(err)
    assert files_in(tmp_path) == []


def test_gallery_out_that_is_a_file_is_refused(capsys, tmp_path):
    (tmp_path / "g").write_text("a file")
    code, _, err = run(capsys, "gallery", "--out", str(tmp_path / "g"), "--size", "16x16")
    assert code == 2 and "is a file, not a folder" in one_error_line(err)
    assert files_in(tmp_path) == ["g"]


def test_a_settings_file_that_cannot_be_written_leaves_no_image_and_keeps_the_old_one(capsys, tmp_path):
    (tmp_path / "a.json").mkdir()
    (tmp_path / "a.png").write_bytes(b"the old picture")
    code, _, err = run(capsys, "render", "sphere", "--size", "32x32", "--out", str(tmp_path / "a.png"))
    assert code == 2 and "a.json: it is a folder" in one_error_line(err)
    assert (tmp_path / "a.png").read_bytes() == b"the old picture"
    assert files_in(tmp_path) == ["a.json", "a.png"]


def test_outputs_are_renamed_into_place_together_or_not_at_all(tmp_path, monkeypatch):
    """A rename that fails at the very end (the second of two) undoes the first; temporaries go."""
    from viewer import images
    from viewer.errors import TesseraError

    (tmp_path / "a.png").write_bytes(b"old png")
    (tmp_path / "a.json").write_text("old json")
    real_replace, calls = os.replace, []

    def replace(src, dst):
        calls.append((Path(src).name, Path(dst).name))
        if Path(dst).name == "a.json" and Path(src).name.startswith(".a.json.tmp"):
            raise OSError(28, "No space left on device")
        return real_replace(src, dst)

    monkeypatch.setattr(images.os, "replace", replace)
    with pytest.raises(TesseraError, match="cannot write .*a.json: No space left on device"):
        images.save_image(np.zeros((16, 16, 3), np.uint8), tmp_path / "a.png", Settings.default("sphere"))
    assert (tmp_path / "a.png").read_bytes() == b"old png" and (tmp_path / "a.json").read_text() == "old json"
    assert files_in(tmp_path) == ["a.json", "a.png"]
    assert any(dst == "a.png" for _, dst in calls)  # the image had been put in place, then taken back


def test_a_failed_gallery_leaves_nothing_and_removes_the_folder_it_made(capsys, tmp_path, monkeypatch):
    from viewer.errors import TesseraError
    from viewer.offscreen import OffscreenRenderer

    real, count = OffscreenRenderer.render, []

    def render(self, settings):
        count.append(1)
        if len(count) == 5:
            raise TesseraError("preset five cannot be built")
        return real(self, settings)

    monkeypatch.setattr(OffscreenRenderer, "render", render)
    out = tmp_path / "new" / "gallery"
    code, _, err = run(capsys, "gallery", "--out", str(out), "--size", "16x16")
    assert code == 2 and "preset five" in one_error_line(err)
    assert files_in(tmp_path) == []


def test_missing_folders_are_created_and_the_help_says_so(capsys, tmp_path):
    out_png = tmp_path / "new" / "deeper" / "x.png"
    code, _, _ = run(capsys, "render", "sphere", "--size", "16x16", "--out", str(out_png))
    assert code == 0 and out_png.exists() and out_png.with_suffix(".json").exists()
    assert main(["render", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert "missing folders are created" in help_text and ".jpg/.jpeg" in help_text


def test_an_output_in_a_file_where_a_folder_should_be_is_refused_before_rendering(capsys, tmp_path):
    (tmp_path / "f").write_text("a file")
    code, _, err = run(capsys, "render", "sphere", "--out", str(tmp_path / "f" / "x.png"))
    assert code == 2 and "is a file, not a folder" in one_error_line(err)


@pytest.mark.parametrize("argv", [["render", "--size"], ["render", "sphere", "--bogus"], ["paint"],
                                  ["render", "sphere", "--set", "sphere.layout=a\nb"]])
def test_usage_errors_are_one_line_and_returned_not_raised(capsys, tmp_path, argv):
    code, _, err = run(capsys, *argv, "--out", str(tmp_path / "x.png")) if argv[-1] != "--size" else run(capsys, *argv)
    assert code == 2
    one_error_line(err)
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("argv", [["scenes"], ["gallery", "--size", "16x16", "--out", "g"]])
def test_a_closed_pipe_ends_the_command_quietly(tmp_path, argv):
    """`tessera scenes | head -1`: the reader is gone before we write; no traceback, SIGPIPE's status,
    and whatever the command writes to files is written whole."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        proc = subprocess.run([sys.executable, "-m", "viewer", *argv], stdout=write_end, stderr=subprocess.PIPE,
                              text=True, cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(REPO)}, timeout=120)
    finally:
        os.close(write_end)
    assert proc.stderr == "" and proc.returncode == 141
    if argv[0] == "gallery":
        assert (tmp_path / "g" / "gallery.png").exists() and (tmp_path / "g" / "sphere-strips.json").exists()


# -- the wording a new user meets (issue 11, item 10) ---------------------------------------

def _scene_rows(out: str) -> list[str]:
    return [line for line in out.splitlines() if line.startswith("    ")]


def test_scenes_prints_values_as_the_input_takes_them_in_aligned_columns(capsys):
    code, out, _ = run(capsys, "scenes")
    assert code == 0
    rows = _scene_rows(out)
    assert "True" not in out and "False" not in out  # the input format is true/false
    assert any(r.split()[:3] == ["display.wireframe", "=", "false"] for r in rows)
    assert "[0, 2147483647]" in out and "e+09" not in out  # an integer bound is written whole
    mesh = next(r for r in rows if "subdivision.mesh " in r)
    assert "the path of a file" in mesh and "a number" not in mesh
    # every row's "=" and its value column start where every other row's do
    assert len({r.index(" = ") for r in rows}) == 1
    value_col = {len(r) - len(r[r.index(" = ") + 3:].lstrip(" ")) for r in rows}
    describe = {r.index(d) for r in rows for d in ("an integer", "a number", "one of", "true or false", "a color")
                if d in r and r.index(d) > r.index(" = ")}
    assert len(value_col) == 1 and len(describe) == 1


def test_scenes_with_a_name_lists_that_scene_and_the_shared_sections(capsys):
    code, out, _ = run(capsys, "scenes", "sphere")
    assert code == 0
    assert "sphere.latitudes" in out and "display.wireframe" in out
    assert "terrain." not in out and "curve." not in out
    code, _, err = run(capsys, "scenes", "sphre")
    assert code == 2 and "did you mean sphere?" in err


def test_samples_help_names_every_accepted_value(capsys):
    code, out, _ = run(capsys, "render", "--help")
    assert code == 0
    assert "0, 1, 2, 4, 8 or 16" in " ".join(out.split())


@pytest.mark.parametrize("assignment, words", [
    ("sphere.latitude=6", ["did you mean sphere.latitudes?"]),
    ("spere.latitudes=6", ["did you mean sphere?"]),
    ("sphere.zzz=6", ["valid keys"]),
])
def test_a_mistyped_name_gets_a_did_you_mean(capsys, tmp_path, assignment, words):
    code, _, err = run(capsys, "render", "sphere", "--set", assignment, "--out", str(tmp_path / "x.png"))
    assert code == 2
    for w in words:
        assert w in err
    if "zzz" in assignment:
        assert "did you mean" not in err


@pytest.mark.parametrize("text", ["1,2;3", "1,2;300,3"])
def test_bad_points_echo_the_text_typed_not_a_python_tuple(capsys, tmp_path, text):
    code, _, err = run(capsys, "render", "curve", "--set", f"curve.points={text}", "--out", str(tmp_path / "x.png"))
    assert code == 2
    assert repr(text) in err and "((" not in err and "1.0" not in err


def test_version(capsys):
    from importlib.metadata import version

    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"tessera {version('tessera')}"


def test_info_names_the_backend_auto_chose(capsys, monkeypatch):
    import viewer.context as context

    monkeypatch.delenv("TESSERA_GL_BACKEND", raising=False)
    answers = {"egl": {"works": False, "error": "no EGL"},
               "osmesa": {"works": True, "renderer": "r", "version": "4.5", "max_samples": 4, "tessellation": True,
                          "geometry_shaders": True, "compute": True}}
    monkeypatch.setattr(context, "probe", lambda name: answers[name])
    code, out, _ = run(capsys, "info")
    assert code == 0 and "selected: auto, which gives osmesa" in out
    code, out, _ = run(capsys, "--backend", "egl", "info")
    assert "selected: egl, which fails" in out


def test_render_reports_what_the_gpu_draws_as_the_window_does(tmp_path, capsys):
    # the curve is evaluated in the vertex shader and the teapot tessellated: no indexed triangles
    for scene in ("curve", "teapot"):
        assert main(["render", scene, "--size", "32x32", "--out", str(tmp_path / f"{scene}.png")]) == 0
        line = capsys.readouterr().out
        assert "vertices 0" not in line and "draw calls 0" not in line
        assert "indices none (drawn unindexed)" in line or scene == "teapot"
