"""Property: every `tessera` invocation exits 0 with its complete outputs, or exits 2 with one line
on stderr naming the problem and leaves the folder as it was; never a traceback, never a hang.

argv comes from a grammar: commands render / gallery / scenes, `--set section.key=value` from the
real parameter declarations with mutated keys and values (huge numbers, unicode digits, NUL bytes,
nesting), `--size`, `--samples`, `--out` with odd extensions and paths, and `--settings` pointing
at generated JSON files (broken ones included) or at things that are no file (a folder, a FIFO).
Each example runs `viewer.cli.main` in-process in a fresh folder; renders are tiny (`--size` is
added unless the example tests it). Derandomized, so CI sees the same examples every run.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import signal
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st
from PIL import Image

from viewer.cli import main
from viewer.gallery import all_presets
from viewer.images import IMAGE_FORMATS
from viewer.params import Color, Numbers, Points2D, specs
from viewer.scenes import SCENES
from viewer.settings import SHARED, Settings

pytestmark = pytest.mark.skipif(not hasattr(signal, "setitimer") or not hasattr(os, "mkfifo"),
                                reason="the hang watchdog needs SIGALRM, the fixtures a FIFO")

SECTIONS = {**{name: scene.Params for name, scene in SCENES.items()}, **SHARED}
SPECS = {section: {s.name: s for s in specs(cls)} for section, cls in SECTIONS.items()}

# what a mutated value may be: huge numbers, non-ASCII digits, NUL bytes, separators, nesting
MUTANTS = ["", " ", "9" * 5000, "-" + "9" * 5000, "1" + "0" * 400, "1e309", "-1e309", "1e-400", "nan", "NaN",
           "inf", "-inf", "0x10", "1_000", "+1", "-0", "1.", ".5", "1e2", "٦", "٦٤", "６４", "²", "⅕", "\x00",
           "1\x00", "a=b", "=", "1,2,3;", ";;", ",", ";", "1,2;3", "1;2", "1,,2", "#", "#gggggg", "#ffffffff",
           "#FFF", "true\n", "x\ny", "\t1", "😀", "x" * 5000, "0" * 100 + "1", "[1]", "{}", "null", "None",
           "[" * 200 + "]" * 200, "1," * 300, "0,0;" * 300]

OBJS = {  # generated OBJ files for subdivision.mesh (the OBJ readers' input)
    "tri.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n",
    "quad.obj": "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    "empty.obj": "",
    "noface.obj": "v 0 0 0\nv 1 0 0\n",
    "badindex.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    "zeroindex.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    "negindex.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n",
    "hugeindex.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + "9" * 5000 + "\n",
    "nan.obj": "v nan 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n",
    "hugecoord.obj": "v 1e400 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "unicode.obj": "v ٠ ٠ ٠\nv ١ 0 0\nv 0 1 0\nf ١ ٢ ٣\n",
    "nul.obj": "v 0 0 0\x00\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "short.obj": "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
    "slashes.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//9\n",
    "degenerate.obj": "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\nf 1 1 1\n",
    "binary.obj": "\udcff\udcfe v 1 2 3\n",
}

SETTINGS_TARGETS = ["s.json", "old.json", "missing.json", "dir", "pipe", "file", "big.json", "", "s.json\x00x",
                    "x" * 300 + ".json"]
OUT_NAMES = ["a.png", "a.jpg", "a.JPEG", "a.bmp", "a.tif", "a.tiff", "a.webp", "a.json", "a.gif", "a", "a.png.json",
             ".png", "a b.png", "ü.png", "a\x00.png", "x" * 300 + ".png", "new/deeper/a.png", "file/a.png", "dir",
             "folder.png", "blocked.png", "old.png", "pipe.png", "", "-", "dir/a.jpg"]
GALLERY_OUTS = ["g", "new/g", "g.png", "file", "dir", "file/g", "folder.png", "g\x00", ""]
GOOD_SIZES = ["16x16", "24x16", "16X24", " 20 x 20 ", "16×16"]
BAD_SIZES = ["9" * 4400 + "x10", "10x" + "9" * 30, "٦٤x٦٤", "６４x６４", "0x0", "8x8", "16x16x16", "", "x", "16x",
             "-16x16", "1e2x16", "16\x00x16", "8192x8193", "99999x16", "16,16"]
SAMPLES = ["0", "1", "2", "4", "8", "16", "3", "-1", "٤", "9" * 5000, "", "4.0", "\x00", " 4 "]

TEMPORARY = re.compile(r"^\..*\.(tmp|old)-[0-9a-f]{8}$")  # viewer.images' temporary names


# -- values and keys ------------------------------------------------------------------------

def _fmt_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple):
        if value and isinstance(value[0], tuple):
            return "; ".join(",".join(repr(c) for c in p) for p in value)
        return ",".join(repr(c) for c in value)
    return str(value)


def valid_value(spec, clean: bool = False):
    """A value the declaration takes, no heavier than the default (big grids and levels are slow);
    a mesh may also be a broken OBJ file unless `clean`."""
    if spec.choices:
        return st.sampled_from([str(c) for c in spec.choices])
    if spec.type is bool:
        return st.sampled_from(["true", "false", "TRUE", "yes", "off", "1", "0"])
    if spec.type is int:
        hi = spec.default if spec.min is None or spec.default >= spec.min else spec.min
        lo = spec.min if spec.min is not None else hi - 3
        return st.integers(int(lo), int(hi)).map(str)
    if spec.type is float:
        return st.floats(spec.min, spec.max, allow_nan=False).map(repr)
    if spec.type == Color:
        return st.one_of(st.tuples(*[st.integers(0, 255)] * 3).map(lambda c: "#%02x%02x%02x" % c),
                         st.tuples(*[st.floats(0, 1)] * 3).map(lambda c: ",".join(map(repr, c))))
    if spec.type in (Numbers, Points2D):
        return st.just(_fmt_value(spec.default))
    if spec.name == "mesh":
        good = ["cube", "tetrahedron", "octahedron", "tri.obj", "quad.obj"]
        return st.sampled_from(good if clean else good + [*OBJS, "missing.obj", "dir.obj", "pipe.obj"])
    return st.just(str(spec.default))


def typed_mutant(spec):
    """Near misses for this kind of value: the inputs a parser of numbers, colors or lists gets wrong."""
    if spec.type in (int, float):
        lo, hi = spec.min if spec.min is not None else 0, spec.max if spec.max is not None else 1
        near = [repr(hi + 1), repr(lo - 1), f"{hi:g}1", "nan", "inf", "-inf", "1e309", "1e-400", "9" * 5000,
                "٦", "６", "1_0", "0x1f", "0b1", " 1 ", "1.5" if spec.type is int else "1,5", "--1", "1e2"]
        return st.sampled_from([str(c) + "." for c in spec.choices or ()] + near)
    if spec.type is bool:
        return st.sampled_from(["tru", "True ", "yes\x00", "٠", "2", "-1", "on\n"])
    if spec.choices:
        c = str(spec.choices[0])
        return st.sampled_from([c.upper(), c + " x", c[:-1], c + "\x00", "", c * 200])
    if spec.type == Color:
        return st.sampled_from(["#fff", "#ffffff00", "nan,0,0", "inf,0,0", "1,1", "1,1,1,1", "٠,٠,٠", "2,0,0",
                                "#٠٠٠٠٠٠", "1e400,0,0", "0,0,0;"])
    if spec.type in (Numbers, Points2D):
        pair = "0,0" if spec.type == Points2D else "0"
        return st.sampled_from(["nan," * 3 + "0", "1e400", "٠,٠", ";".join([pair] * 70), ",".join(["0.5"] * 70),
                                "0,0;1", "0,0,0;1,1,1", "1;;2", "0,0;" * 2000, "[[0,0]]", ""])
    return st.sampled_from(["", "\x00", "x" * 5000, "missing.obj", "pipe.obj", "dir.obj", "file", "/dev/null",
                            "new/../tri.obj", "tri.obj\x00", "TRI.OBJ"])


def not_a_plain_number(spec, value: str) -> bool:
    """A number (or numbers) spelled with anything but ASCII, or with Python's digit separators: it
    must be refused, so the value that was meant is never silently read as another."""
    numeric = spec.type in (int, float, Color, Numbers, Points2D)
    return numeric and (not value.isascii() or "_" in value)


def must_be_refused(argv: list[str]) -> str | None:
    """Why this argv must not succeed, where the grammar knows better than the exit code."""
    for option, value in zip(argv, argv[1:]):
        if option == "--samples" and not_a_plain_number(SPECS["render"]["samples"], value):
            return f"--samples {value!r}"
        if option == "--set" and "=" in value:
            lhs, text = value.split("=", 1)
            section, _, key = lhs.partition(".")
            spec = SPECS.get(section, {}).get(key)
            if spec is not None and not_a_plain_number(spec, text):
                return f"--set {value!r}"
    return None


@st.composite
def assignment(draw, scene: str | None = None, clean: bool = False):
    """`section.key=value`: a real key and value when `clean`, else mostly real keys with real or
    mutated values, sometimes a broken key or no `=`."""
    sections = [scene, *SHARED] if scene else list(SECTIONS)
    section = draw(st.sampled_from(sections))
    key = draw(st.sampled_from(sorted(SPECS[section])))
    spec = SPECS[section][key]
    if clean:
        return f"{section}.{key}={draw(valid_value(spec, clean=True))}"
    value = draw(st.one_of(valid_value(spec), typed_mutant(spec), typed_mutant(spec), st.sampled_from(MUTANTS),
                           st.text(max_size=8)))
    lhs = draw(st.sampled_from([f"{section}.{key}"] * 6 + [f"{section.upper()}.{key}", f"{section}.{key}.x",
                                f"{section}.", f".{key}", section, f"{section}.bogus", f"{section}.{key}\x00",
                                f"sphère.{key}", f" {section} . {key} "]))
    return draw(st.sampled_from([f"{lhs}={value}"] * 8 + [lhs, f"{lhs}=={value}", f"{lhs} {value}"]))


# -- settings files -------------------------------------------------------------------------

def _deep(n: int) -> str:
    return "[" * n + "]" * n


JSON_RAW = [b"", b"{", b"[]", b"null", b"\xff\xfe{}", b"\xef\xbb\xbf{}", b'{"scene": "sphere"}\x00',
            b'{"scene": "sphere", "sphere": ' + _deep(100_000).encode() + b"}", _deep(100_000).encode(),
            b'{"scene": "sphere", "render": {"width": ' + b"9" * 5000 + b"}}",
            b'{"scene": "sphere", "camera": {"azimuth": 1e400}}', b'{"scene": "sphere", "camera": {"fov": NaN}}',
            b'{"scene": "sphere", "scene": "teapot"}', b'{"scene": ["sphere"]}', b'"sphere"']
JSON_MUTANTS = [None, True, False, -1, 0, 10**30, 1e300, -1e300, 1.5, "", "٦٤", "x" * 5000, "\x00", [], {}, [[[]]],
                [1, 2, 3], {"a": {"b": {"c": 1}}}, "nan", "true", "#ff0000", [[0.0, 0.0]], [0.1, 0.2, 0.3]]


@st.composite
def settings_json(draw) -> bytes:
    if draw(st.integers(0, 3)) == 0:
        return draw(st.sampled_from(JSON_RAW))
    scene = draw(st.sampled_from(list(SCENES)))
    data = Settings.default(scene).with_override("render.width=16").with_override("render.height=16").to_json_dict()
    for _ in range(draw(st.sampled_from([0, 0, 1, 1, 2, 3]))):
        where = draw(st.sampled_from(["top", "section", "value"]))
        section = draw(st.sampled_from([scene, *SHARED]))
        if where == "top":
            key = draw(st.sampled_from(["tessera", "scene", section, "bogus"]))
            if draw(st.booleans()):
                data.pop(key, None)
            else:
                data[key] = draw(st.sampled_from(JSON_MUTANTS + ["teacup", "sphere", 2]))
        elif where == "section":
            data[section] = draw(st.sampled_from(JSON_MUTANTS))
        elif isinstance(data.get(section), dict):
            key = draw(st.sampled_from(sorted(SPECS[section]) + ["bogus"]))
            data[section][key] = draw(st.sampled_from(JSON_MUTANTS))
    text = json.dumps(data, indent=draw(st.sampled_from([None, 2])))
    if draw(st.integers(0, 9)) == 0:
        text = text[: draw(st.integers(0, len(text)))]
    return text.encode("utf-8", "surrogatepass")


# -- invocations ----------------------------------------------------------------------------

CLEAN_OUTS = ["a.png", "a.jpg", "a.JPEG", "a.bmp", "a.tif", "a.webp", "a b.png", "ü.png", "new/deeper/a.png",
              "old.png", "dir/a.jpg"]


def picker(draw, clean: bool):
    """pick(good, bad): one of the good choices in a clean example, of either list otherwise."""
    return lambda good, bad: draw(st.sampled_from(good if clean else good + bad))


@st.composite
def render_argv(draw) -> list[str]:
    """Half of them clean (every part valid: they should succeed), half with mutated parts."""
    clean = draw(st.booleans())
    pick = picker(draw, clean)
    argv = ["render"]
    options: list[list[str]] = []
    if draw(st.booleans()):
        target = pick(["old.json", "s.json"], ["s.json"] * 4 + SETTINGS_TARGETS)
        options.append(["--settings", target])
        scene = pick([None, "sphere"] if target == "old.json" else [None], [*SCENES, "Sphere", "teacup", ""])
    else:
        scene = pick(list(SCENES), [None, "Sphere", "teacup", "", "sph\x00ere", "—"])
    if scene is not None:
        argv.append(scene)
    real = scene if scene in SCENES else "sphere" if clean and options else None
    for a in draw(st.lists(assignment(real, clean), max_size=3)):
        options.append(["--set", a])
    options.append(["--size", pick(GOOD_SIZES, BAD_SIZES)])
    if draw(st.booleans()):
        options.append(["--samples", pick(SAMPLES[:6], SAMPLES[6:])])
    if draw(st.integers(0, 5)):
        options.append(["--out", pick(CLEAN_OUTS, [n for n in OUT_NAMES if n not in CLEAN_OUTS])])
    if draw(st.integers(0, 5)) == 0:
        options.append(["--no-settings"])
    if not clean and draw(st.integers(0, 7)) == 0:
        options.append(draw(st.sampled_from([["--bogus"], ["--size"], ["--backend", "vulkan"], ["--", "x"],
                                             ["--set"], ["extra"]])))
    for option in draw(st.permutations(options)):
        argv += option
    if not clean and draw(st.integers(0, 7)) == 0:
        argv = draw(st.sampled_from([["--set", "sphere.latitudes=5"], ["--scene", "sphere"]])) + argv
    return argv


@st.composite
def gallery_argv(draw) -> list[str]:
    clean = draw(st.booleans())
    pick = picker(draw, clean)
    argv = ["gallery", "--size", pick(["16x16"], BAD_SIZES[:4])]
    if draw(st.integers(0, 4)):
        argv += ["--out", pick(["g", "new/g", "dir"], [o for o in GALLERY_OUTS if o not in ("g", "new/g", "dir")])]
    for a in draw(st.lists(assignment(draw(st.sampled_from(["display", "camera"])) if clean else None, clean),
                           max_size=2)):
        argv += ["--set", a]
    if draw(st.booleans()):
        argv += ["--samples", pick(SAMPLES[:6], SAMPLES[6:])]
    return argv


scenes_argv = st.sampled_from([["scenes"], ["scenes", "extra"], ["scenes", "--bogus"], ["scenes", "--help"]])


# -- the fixture folder and what changed in it ----------------------------------------------

def make_folder(root: Path, settings_bytes: bytes) -> None:
    (root / "dir").mkdir()
    (root / "folder.png").mkdir()
    (root / "blocked.json").mkdir()
    (root / "file").write_text("a file, not a folder\n")
    (root / "old.png").write_bytes(b"the old image")
    Settings.default("sphere").save(root / "old.json")
    (root / "s.json").write_bytes(settings_bytes)
    (root / "big.json").write_bytes(b'{"scene": "sphere", "sphere": {}}' + b" " * (2 << 20))
    os.mkfifo(root / "pipe")
    os.mkfifo(root / "pipe.png")
    os.mkfifo(root / "pipe.obj")
    (root / "dir.obj").mkdir()
    for name, text in OBJS.items():
        (root / name).write_bytes(text.encode("utf-8", "surrogateescape"))


def snapshot(root: Path) -> dict[str, tuple]:
    found = {}
    for folder, dirs, files in os.walk(root):
        for name in dirs + files:
            p = Path(folder) / name
            st_ = os.lstat(p)
            rel = str(p.relative_to(root))
            if stat.S_ISREG(st_.st_mode):
                found[rel] = ("file", hashlib.blake2b(p.read_bytes(), digest_size=16).hexdigest())
            else:
                found[rel] = ("dir" if stat.S_ISDIR(st_.st_mode) else "other",)
    return found


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang("no answer within the watchdog's time: a hang")


@contextmanager
def invoked(capsys, argv: list[str], settings_bytes: bytes, watchdog_s: float):
    """main(argv) run in a fresh folder, under a watchdog that turns a hang into a failure:
    yields (exit code, stdout, stderr, files before, files after, the folder)."""
    capsys.readouterr()
    with tempfile.TemporaryDirectory(prefix="tessera-prop-") as tmp:
        root = Path(tmp)
        make_folder(root, settings_bytes)
        before = snapshot(root)
        cwd, previous = os.getcwd(), signal.signal(signal.SIGALRM, _alarm)
        os.chdir(root)
        signal.setitimer(signal.ITIMER_REAL, watchdog_s)
        try:
            code = main(argv)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
            os.chdir(cwd)
        out, err = capsys.readouterr()
        yield code, out, err, before, snapshot(root), root


def check_failure(err: str, before: dict, after: dict) -> None:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("tessera: error: ") and err.endswith("\n"), err
    assert len(lines[0]) < 1000, f"an error line of {len(lines[0])} characters: long values are not shortened"
    assert after == before, f"a failed command changed files: {sorted(set(after.items()) ^ set(before.items()))}"


def check_settings_file(path: Path, image_size: tuple[int, int]) -> None:
    text = path.read_text(encoding="utf-8")

    def no_constant(name):
        raise AssertionError(f"{path.name} holds {name}: not JSON")

    json.loads(text, parse_constant=no_constant)
    again = Settings.load(path)
    assert again.to_json() == text  # what was written reads back as the same settings
    assert (again.render.width, again.render.height) == image_size


def changed(before: dict, after: dict) -> set[str]:
    return {k for k, v in after.items() if before.get(k) != v}


TABLE_SCENES = {"resample", "sampling"}  # scenes whose render also writes a table (SceneGeometry.table)


def rendered_scene(argv: list[str], root: Path) -> str:
    """The scene a successful render drew: the one named, else the settings file's."""
    if len(argv) > 1 and not argv[1].startswith("--"):
        return argv[1]
    return json.loads((root / argv[argv.index("--settings") + 1]).read_text())["scene"]


def check_success_render(argv, err, before, after, root) -> None:
    assert must_be_refused(argv) is None, f"accepted {must_be_refused(argv)}"
    assert all(line.startswith("tessera: note: ") for line in err.splitlines()), err
    new = changed(before, after)
    assert not any(TEMPORARY.match(Path(p).name) for p in after), sorted(after)
    images = [p for p in new if Path(p).suffix.lower() in IMAGE_FORMATS]
    assert len(images) == 1, sorted(new)
    image = root / images[0]
    if "--out" in argv:
        assert Path(argv[argv.index("--out") + 1]) == Path(images[0])
    with Image.open(image) as im:
        assert im.format == IMAGE_FORMATS[image.suffix.lower()], (image, im.format)
        size = im.size
    expected = {images[0]} | ({str(Path(images[0]).with_suffix(".json"))} if "--no-settings" not in argv else set())
    if rendered_scene(argv, root) in TABLE_SCENES:  # and its table beside it, as CSV
        expected.add(str(Path(images[0]).with_suffix(".csv")))
    made = {str(Path(images[0]).parent)} | {str(p) for p in Path(images[0]).parents}
    assert new - made == expected, sorted(new)
    if "--no-settings" not in argv:
        check_settings_file(image.with_suffix(".json"), size)


@settings(max_examples=700, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow, HealthCheck.data_too_large])
@given(argv=st.one_of(render_argv(), render_argv(), render_argv(), scenes_argv), settings_bytes=settings_json())
def test_render_and_scenes_exit_0_with_outputs_or_2_with_one_line(capsys, argv, settings_bytes):
    with invoked(capsys, argv, settings_bytes, watchdog_s=5) as (code, out, err, before, after, root):
        assert code in (0, 2), (code, err)
        event(f"{argv[0]} exit {code}")
        if code == 2:
            check_failure(err, before, after)
        elif argv[0] == "render":
            check_success_render(argv, err, before, after, root)
        else:
            assert after == before and err == ""
            assert all(name in out for name in SCENES) or "usage:" in out


@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(argv=gallery_argv())
def test_gallery_exits_0_with_every_file_or_2_with_nothing(capsys, argv):
    # the watchdog catches a hang, it is no time limit: 115 presets take 10-30 s on 2 cores
    with invoked(capsys, argv, b"{}", watchdog_s=90) as (code, out, err, before, after, root):
        assert code in (0, 2), (code, err)
        event(f"{argv[0]} exit {code}")
        if code == 2:
            check_failure(err, before, after)
        else:
            check_success_gallery(argv, err, before, after, root)


def check_success_gallery(argv, err, before, after, root) -> None:
    assert all(line.startswith("tessera: note: ") for line in err.splitlines()), err
    folder = Path(argv[argv.index("--out") + 1]) if "--out" in argv else Path("out")
    new = changed(before, after)
    expected = {str(folder / f"{s}-{p}{ext}") for s, p in all_presets() for ext in (".png", ".json")}
    expected.add(str(folder / "gallery.png"))
    assert expected <= new and not any(TEMPORARY.match(Path(p).name) for p in after)
    assert new - expected <= {str(folder), *map(str, folder.parents)}, sorted(new - expected)
    for s, p in all_presets()[:3]:
        png = root / folder / f"{s}-{p}.png"
        with Image.open(png) as im:
            check_settings_file(png.with_suffix(".json"), im.size)
