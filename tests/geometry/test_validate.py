"""geometry.validate: what each check accepts, what it refuses, and the message it gives."""

import re

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.validate import Range, all_finite, choice, float_array, integer, number, positive


def refused(call, message):
    with pytest.raises(GeometryError, match=re.escape(message)):
        call()


def test_integer():
    assert integer(np.int64(3), "n", 1, 5) == 3 and type(integer(np.int64(3), "n", 1, 5)) is int
    assert integer(10**30, "n") == 10**30
    refused(lambda: integer(0, "n", 1, 5), "n must be an integer in 1..5, got 0")
    refused(lambda: integer(6, "n", 1, 5), "n must be an integer in 1..5, got 6")
    refused(lambda: integer(-1, "k"), "k must be an integer >= 0, got -1")
    for bad in (True, 2.0, "2", None, np.float64(2)):
        with pytest.raises(GeometryError, match="must be an integer"):
            integer(bad, "n", 0, 5)


def test_number_and_positive():
    assert number(-2, "t") == -2.0 and type(number(np.float32(0.5), "t")) is float
    assert positive(np.float32(0.5), "s") == 0.5
    for bad in (float("nan"), float("inf"), 10**400, True, "1", None):
        refused(lambda: number(bad, "t"), f"t must be a finite number, got {bad!r}")
    for bad in (0, 0.0, -1e-300, float("nan"), float("inf"), 10**400, False):
        refused(lambda: positive(bad, "size"), f"size must be a positive finite number, got {bad!r}")


def test_choice():
    assert choice("value", "basis", ("gradient", "value")) == "value"
    refused(lambda: choice("simplex", "basis", ("gradient", "value")), "basis must be one of 'gradient', 'value', got 'simplex'")
    refused(lambda: choice(1, "basis", ("gradient", "value")), "got 1")


def test_range_has_a_type_message_and_a_range_message():
    r, f = Range(4, 10, integer=True), Range(0.0, 2.0)
    assert r.check("n", 7) == 7 and f.check("H", 1) == 1.0 and type(f.check("H", 1)) is float
    refused(lambda: r.check("n", 8.0), "n must be an integer in 4..10, got 8.0")
    refused(lambda: r.check("n", True), "n must be an integer in 4..10, got True")
    refused(lambda: r.check("n", 3), "n = 3 is out of range: valid is 4..10")
    refused(lambda: r.check("n", 10**400), "is out of range: valid is 4..10")  # no OverflowError
    refused(lambda: f.check("H", "1"), "H must be a number in [0, 2], got '1'")
    refused(lambda: f.check("H", float("nan")), "H = nan is out of range: valid is [0, 2]")
    refused(lambda: f.check("H", 2.5), "H = 2.5 is out of range: valid is [0, 2]")
    assert r.check_pair("tile", (4, 10)) == (4, 10)
    refused(lambda: r.check_pair("tile", 5), "tile must be a pair of integers in 4..10, got 5")
    refused(lambda: r.check_pair("tile", (4, 11)), "tile[1] = 11 is out of range")


def test_float_array():
    a = float_array([[1, 2], [3, 4]], "p")
    assert a.dtype == np.float64 and a.tolist() == [[1.0, 2.0], [3.0, 4.0]]
    with pytest.raises(GeometryError, match=r"^p must be an \(N, 3\) array of numbers: "):
        float_array([["a", 1, 2]], "p", "an (N, 3) array")
    with pytest.raises(GeometryError, match="q must be an array of numbers"):
        float_array([[1, 2], [3]], "q")  # ragged


def test_all_finite_names_the_first_bad_item():
    p = np.zeros((4, 3))
    assert all_finite(p, "p") is p
    p[2, 1], p[3, 0] = np.nan, np.inf
    refused(lambda: all_finite(p, "p"), "p[2] = (0.0, nan, 0.0) is not finite")
    grid = np.zeros((2, 3, 2))
    grid[1, 2, 0] = -np.inf
    refused(lambda: all_finite(grid, "control"), "control[1, 2] = (-inf, 0.0) is not finite")
    z = np.zeros((3, 4))
    z[1, 3] = np.inf
    refused(lambda: all_finite(z, "heights", item_ndim=0), "heights[1, 3] = inf is not finite")
