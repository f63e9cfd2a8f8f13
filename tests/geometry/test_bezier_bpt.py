"""BPT patch files: the teapot, patch layout, and a BPTError (never another exception) for bad input."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geometry.bezier import BPTError, parse_bpt, read_bpt
from geometry.errors import GeometryError

TEAPOT = Path(__file__).resolve().parents[2] / "assets" / "teapot.bpt"


def test_teapot_file():
    patches = read_bpt(TEAPOT)
    assert len(patches) == 32
    assert all(p.shape == (4, 4, 3) and p.dtype == np.float64 for p in patches)
    # row-major: the first patch's second line of points is its first row's second point
    lines = TEAPOT.read_text().splitlines()
    np.testing.assert_array_equal(patches[0][0, 1], [float(x) for x in lines[3].split()])
    np.testing.assert_array_equal(patches[0][1, 0], [float(x) for x in lines[6].split()])
    np.testing.assert_array_equal(patches[31][3, 3], [float(x) for x in lines[-1].split()])
    assert read_bpt(str(TEAPOT))[5].tobytes() == patches[5].tobytes()


def test_mixed_degrees_blank_lines_and_crlf():
    text = (
        "2\r\n\r\n2 1\r\n"
        + "".join(f"{i} {i + 0.5} -{i}e-1\r\n" for i in range(6))
        + "1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n\n"
    )
    a, b = parse_bpt(text, "mixed.bpt")
    assert a.shape == (3, 2, 3) and b.shape == (2, 2, 3)
    np.testing.assert_array_equal(a[2, 1], [5.0, 5.5, -0.5])  # point 6 = row 2, column 1
    np.testing.assert_array_equal(b[1, 1], [1, 1, 1])


GOOD = "1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"


@pytest.mark.parametrize(
    "data, line, words",
    [
        (b"", None, "ends after line 0"),
        (b"\n\n", None, "number of patches"),
        (b"x\n", 1, "number of patches"),
        (b"-1\n", 1, "number of patches"),
        (b"0\n", 1, ">= 1"),
        (b"1 2\n", 1, "one integer"),
        (b"2\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n", None, "degrees 'm n' of patch 2 of 2"),
        (b"1\n3\n", 2, "degrees"),
        (b"1\n0 3\n", 2, "each must be >= 1"),
        (b"1\n1 1.5\n", 2, "two integers"),
        (b"1\n1 1\n0 0 0\n1 0 0\n0 1 0\n", None, "point 4 of 4"),
        (b"1\n1 1\n0 0 0\n1 0\n0 1 0\n1 1 0\n", 4, "three decimal numbers"),
        (b"1\n1 1\n0 0 0\n1 0 0 7\n0 1 0\n1 1 0\n", 4, "three decimal numbers"),
        (b"1\n1 1\n0 0 0\n1 0 nan\n0 1 0\n1 1 0\n", 4, "'1 0 nan'"),
        (b"1\n1 1\n0 0 0\n1 0 inf\n0 1 0\n1 1 0\n", 4, "decimal"),
        (b"1\n1 1\n0 0 0\n1 0 1e999\n0 1 0\n1 1 0\n", 4, "infinity"),
        (b"1\n1 1\n0 0 0\n1,0,0\n0 1 0\n1 1 0\n", 4, "three decimal"),
        (b"1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n5 5 5\n", 7, "unexpected data after the 1 patches"),
        (b"1\n1 1\n0 0 \xff\n", 3, "byte 0xff at column 5"),
        (b"1\n1 1\n0 0 0\x00\n", 3, "three decimal"),
        ("1\n1 1\n0 0 ٣\n".encode(), 3, "not ASCII"),
        (b"1\n999999999 99999999\n0 0 0\n", None, "point 2 of 100000000000000000"),
        (b"1\n99999999999 1\n", 2, "at most 9 digits"),
        (b"1" * 5000 + b"\n", 1, "at most 9 digits"),
        (b"1\n1 1\n" + b"1" * 100000 + b"x 0 0\n", 3, "three decimal"),
    ],
)
def test_malformed_files_name_the_line_and_the_problem(data, line, words):
    with pytest.raises(BPTError) as err:
        parse_bpt(data, "bad.bpt")
    e = err.value
    assert isinstance(e, GeometryError)
    assert e.source == "bad.bpt" and e.line == line
    assert str(e).startswith(f"bad.bpt:{line}: " if line else "bad.bpt: ")
    assert words in str(e)


def test_unreadable_files(tmp_path):
    with pytest.raises(BPTError, match="cannot read"):
        read_bpt(tmp_path / "missing.bpt")
    with pytest.raises(BPTError, match="cannot read"):
        read_bpt(tmp_path)  # a directory
    (tmp_path / "ok.bpt").write_text(GOOD)
    assert read_bpt(tmp_path / "ok.bpt")[0].shape == (2, 2, 3)


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(st.binary(max_size=200))
def test_random_bytes_raise_only_bpt_errors(data):
    try:
        patches = parse_bpt(data, "fuzz.bpt")
    except BPTError as e:
        assert str(e).startswith("fuzz.bpt")
    else:
        assert all(np.isfinite(p).all() for p in patches)


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(st.data())
def test_damaged_teapot_raises_only_bpt_errors(data):
    raw = bytearray(TEAPOT.read_bytes())
    for _ in range(data.draw(st.integers(1, 4))):
        kind = data.draw(st.sampled_from(["flip", "cut", "insert", "delete"]))
        at = data.draw(st.integers(0, len(raw) - 1))
        if kind == "flip":
            raw[at] = data.draw(st.integers(0, 255))
        elif kind == "cut":
            del raw[at:]
        elif kind == "insert":
            raw[at:at] = data.draw(st.binary(min_size=1, max_size=8))
        else:
            del raw[at : at + data.draw(st.integers(1, 40))]
        if not raw:
            raw = bytearray(b" ")
    try:
        patches = parse_bpt(bytes(raw), "teapot.bpt")
    except BPTError as e:
        assert e.line is None or 1 <= e.line <= raw.count(b"\n") + 1
    else:
        assert all(np.isfinite(p).all() and p.shape[2] == 3 for p in patches)


def test_long_lines_are_fast():
    import time

    start = time.perf_counter()
    for junk in (b"1" * 200000 + b"x", b"1." + b"1" * 200000 + b"e", b"9" * 200000):
        with pytest.raises(BPTError):
            parse_bpt(b"1\n1 1\n" + junk + b" 0 0\n", "long.bpt")
    assert time.perf_counter() - start < 1.0
