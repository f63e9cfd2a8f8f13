"""OBJ reader against hostile input (issue 10): paths that are no regular file, statements with
absurdly many fields, integers past int()'s digit limit, a UTF-8 byte order mark, and tokens
too long to quote whole. Each gives a short ObjError (or, for the BOM, the mesh) in every tier."""

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from geometry.obj import ObjError, blocks, parse_obj, read_obj, reference, values, vectorized
from geometry.obj.fast import NotHandled
from test_obj import TABBED, TRI, assert_same, check_mutated

REPO = Path(__file__).resolve().parents[2]
MAX_MESSAGE = 200
BOM = b"\xef\xbb\xbf"
TIERS = (parse_obj, blocks.parse_blocks, vectorized.parse_vectorized, reference.parse_reference)


def _error(data, path="bad.obj") -> ObjError:
    with pytest.raises(ObjError) as info:
        parse_obj(data, path)
    assert len(str(info.value)) <= MAX_MESSAGE, str(info.value)
    return info.value


# ---------------------------------------------------------------------------------------------
# paths that are not regular files

# Read in a child process, so that a regression (reading /dev/zero without end, blocking on a
# FIFO) fails the test on its memory limit or timeout instead of taking the machine down.
_CHILD = """
import json, resource, sys
resource.setrlimit(resource.RLIMIT_AS, (1 << 32, 1 << 32))
from geometry.obj import ObjError, read_obj
try:
    read_obj(sys.argv[1])
except ObjError as e:
    print(json.dumps([e.path, e.line, e.reason, str(e)]))
"""


def _read_in_child(path):
    env = dict(os.environ, PYTHONPATH=str(REPO), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", _CHILD, str(path)], cwd=REPO, env=env,
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 0 and r.stdout, r.stderr[-2000:]
    return json.loads(r.stdout)


@pytest.mark.skipif(not (os.path.exists("/dev/zero") and hasattr(os, "symlink")), reason="needs /dev/zero")
def test_a_link_to_dev_zero_is_refused(tmp_path):
    link = tmp_path / "z.obj"
    link.symlink_to("/dev/zero")
    path, line, reason, message = _read_in_child(link)
    assert (path, line) == (str(link), None)
    assert reason == "is a character device (a link to /dev/zero), not a regular file"
    assert message.startswith(f"{link}: ")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs os.mkfifo")
def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "f.obj"
    os.mkfifo(fifo)
    path, line, reason, _ = _read_in_child(fifo)
    assert (path, line) == (str(fifo), None)
    assert "is a FIFO, not a regular file" in reason


def test_a_directory_is_refused(tmp_path):
    with pytest.raises(ObjError, match="is a folder, not a regular file") as info:
        read_obj(tmp_path)
    assert info.value.path == str(tmp_path) and info.value.line is None


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="needs symlinks")
def test_a_link_to_a_regular_file_still_reads(tmp_path):
    (tmp_path / "t.obj").write_bytes(TRI + b"f 1 2 3\n")
    (tmp_path / "l.obj").symlink_to(tmp_path / "t.obj")
    assert read_obj(tmp_path / "l.obj").face_vertices.tolist() == [0, 1, 2]


# ---------------------------------------------------------------------------------------------
# a statement with far more fields than it can take fails before its numbers are parsed

@pytest.mark.parametrize("kw, n", [(b"v", 8), (b"vt", 4), (b"vn", 4)])
def test_a_huge_vertex_line_fails_fast_with_the_short_lines_message(monkeypatch, kw, n):
    short = _error(TRI + kw + b" 1" * n + b"\n")
    assert short.line == 4
    huge = 5_000_000
    data = TRI + kw + b" 1" * huge + b"\n" + TRI  # 10 MB on line 4, exporters' layout around it
    parsed = []

    def counting_float(x):  # the reference reader's number parser, counted
        parsed.append(x)
        return float(x)

    monkeypatch.setattr(values, "float", counting_float, raising=False)
    t = time.perf_counter()
    err = _error(data)
    assert time.perf_counter() - t < 5.0  # loose: the invariants are the message, line, count
    assert err.line == 4
    assert err.reason == short.reason.replace(f"got {n} numbers", f"got {huge} numbers")
    assert len(parsed) <= 9  # the numbers of the three good lines before it, none of line 4's
    for tier in (blocks.parse_blocks, vectorized.parse_vectorized):
        with pytest.raises(NotHandled):
            tier(data)


# ---------------------------------------------------------------------------------------------
# integers past int()'s 4,300-digit limit

NINES = b"9" * 5000


@pytest.mark.parametrize(
    "statement, pattern",
    [
        (b"f 1 2 " + NINES, r"vertex index 9{20}\.\.\. \(5000 digits\) in 'f' is out of range"),
        (b"f 1 2 -" + NINES, r"vertex index -9{20}\.\.\. \(5000 digits\) in 'f' is out of range"),
        (b"l 1 " + NINES, r"vertex index 9{20}\.\.\. \(5000 digits\) in 'l' is out of range"),
        (b"f 1/" + NINES + b" 2/1 3/1", r"texture coordinate index 9{20}\.\.\. \(5000 digits\) in 'f'"),
        (b"f 1//" + NINES + b" 2//1 3//1", r"normal index 9{20}\.\.\. \(5000 digits\) in 'f'"),
        (b"l 1/" + NINES + b" 2/1", r"texture coordinate index 9{20}\.\.\. \(5000 digits\) in 'l'"),
        (b"s " + NINES, r"bad smoothing group '9{40}\.\.\.'"),
        (b"s -" + NINES, r"bad smoothing group '-9{39}\.\.\.'"),
    ],
    ids=["f", "f-negative", "l", "f-vt", "f-vn", "l-vt", "s", "s-negative"],
)
def test_integers_beyond_the_digit_limit_are_obj_errors(statement, pattern):
    data = TRI + b"vt 0 0\nvn 0 0 1\n" + statement + b"\n"
    err = _error(data)
    assert err.line == 6
    assert re.search(pattern, err.reason), err.reason


def test_leading_zeros_past_the_digit_limit_still_read_in_every_tier():
    zeros = b"0" * 5000
    data = TRI + b"s " + zeros + b"7\nf 1 2 " + zeros + b"3\nl -" + zeros + b"1 1\n"
    ref = reference.parse_reference(data)
    assert ref.face_vertices.tolist() == [0, 1, 2] and ref.face_smoothing.tolist() == [7]
    assert ref.line_vertices.tolist() == [2, 0]
    assert_same(parse_obj(data), ref)
    check_mutated(data)


@pytest.mark.parametrize("number", [b"0." + b"0" * 5000 + b"1", b"1" + b"0" * 300 + b"." + b"5" * 5000,
                                    b"1e-" + b"0" * 5000 + b"3"])
def test_floats_with_thousands_of_digits_agree_in_every_tier(number):
    data = b"v 1 2 " + number + b"\n" + TRI + b"f 1 2 3\n"
    check_mutated(data)
    assert parse_obj(data).positions[0, 2] == float(number)


def test_a_float_past_the_range_is_a_short_error():
    err = _error(b"v 1 2 " + NINES + b".5\n")
    assert err.line == 1 and "overflows to infinity" in err.reason


# ---------------------------------------------------------------------------------------------
# a UTF-8 byte order mark at the start is skipped, by every tier alike

@pytest.mark.parametrize("body", [TRI + b"f 1 2 3\n", TABBED, b"o x\r\nv 0 0 0\r\n", b""],
                         ids=["exporter-layout", "tabbed", "crlf", "empty"])
def test_a_leading_byte_order_mark_is_skipped(body):
    want = reference.parse_reference(body, "b.obj")
    for tier in TIERS:
        try:
            tier(body)
        except NotHandled:  # a fast tier that declines the file declines it with a BOM too
            pytest.raises(NotHandled, tier, BOM + body)
            continue
        assert_same(tier(BOM + body, "b.obj"), want)
    assert_same(parse_obj(BOM.decode("utf-8") + body.decode(), "b.obj"), want)
    check_mutated(BOM + body)


def test_a_byte_order_mark_keeps_line_numbers_and_is_no_statement_elsewhere():
    assert _error(BOM + b"v 0 0 0\nv 1 2\n").line == 2
    err = _error(TRI + BOM + b"v 1 2 3\n")
    assert err.line == 4 and "unknown statement" in err.reason


# ---------------------------------------------------------------------------------------------
# every message is short: tokens are quoted shortened

LONG = b"x" * 10_000
CONTROL = b"\x00" * 60
WIDE = "\u00e9".encode() * 100 + b"\xff" * 100


@pytest.mark.parametrize(
    "data",
    [
        pytest.param(LONG + b" 1\n", id="long-statement"),
        pytest.param(CONTROL + b" 1\n", id="control-statement"),
        pytest.param(WIDE + b"\n", id="non-ascii-statement"),
        pytest.param(b"\t" + CONTROL + b"\n", id="indented-control-statement"),
        pytest.param(b"v 1 2 " + LONG + b"\n", id="long-number"),
        pytest.param(b"v 1 2 " + CONTROL + b"\n", id="control-number"),
        pytest.param(b"v 1 2 3" + WIDE + b"\n", id="non-ascii-number"),
        pytest.param(b"v 1 2 " + b"-inf" * 1000 + b"\n", id="long-infinity"),
        pytest.param(b"v 1 2 nan" + CONTROL + b"\n", id="nan-and-control"),
        pytest.param(TRI + b"f 1 2 " + LONG + b"\n", id="long-index"),
        pytest.param(TRI + b"f 1 2 " + CONTROL + b"\n", id="control-index"),
        pytest.param(TRI + b"f 1 2 3/" + WIDE + b"\n", id="non-ascii-index"),
        pytest.param(TRI + b"f 1 2 " + b"1/" * 5000 + b"\n", id="long-corner"),
        pytest.param(TRI + b"l 1 " + b"1/1/" * 3000 + b"\n", id="long-line-corner"),
        pytest.param(TRI + b"s " + LONG + b"\n", id="long-smoothing"),
        pytest.param(TRI + b"s " + CONTROL + b"\n", id="control-smoothing"),
        pytest.param(TRI + b"s 1 " + LONG + b"\n", id="smoothing-arguments"),
    ],
)
def test_every_error_message_is_short(data):
    err = _error(data, "bad.obj")
    assert err.line is not None and str(err).startswith(f"bad.obj:{err.line}: ")
    assert "\x00" not in str(err)  # control bytes are shown escaped
    _error(data, None)


def test_a_shown_token_is_its_start_and_says_it_is_cut():
    assert values.show(b"abc") == "'abc'"
    assert values.show(LONG) == "'" + "x" * 40 + "...'"
    shown = values.show(CONTROL)
    assert len(shown) <= 50 and shown.startswith("'\\x00") and shown.endswith("...'")
