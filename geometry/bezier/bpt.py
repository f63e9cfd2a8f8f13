"""Reader for the BPT Bézier patch format (as shipped in assets/teapot.bpt).

The format is line-based ASCII:

    P               number of patches (>= 1)
    m n             per patch: its degrees (>= 1 each), then
    x y z           (m + 1)(n + 1) control points, row-major: m + 1 rows of n + 1 points

A patch becomes an (m + 1, n + 1, 3) float64 grid P[i, j] read in file order;
`patches` gives the parameterisation (u along a row, v across the rows).
Blank lines are skipped. Anything else that does not fit, including bytes
that are not ASCII text, numbers that are not finite, missing or extra lines,
raises BPTError naming the file and line and saying what was expected.
"""

from __future__ import annotations

import os
import re

import numpy as np

from ..errors import GeometryError

# At most 9 digits: int() refuses strings of over 4300 digits with a ValueError of its own.
_INT = re.compile(r"[0-9]{1,9}")
# Plain decimal numbers only: float() would also take 'nan', 'inf', '1_0' and non-ASCII digits.
# Written without ambiguous repeats, so a long line of digits cannot make the match backtrack.
_FLOAT = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


class BPTError(GeometryError):
    """A BPT file that cannot be read; `source` and `line` (1-based, None for the whole file) say where."""

    def __init__(self, source: str, line: int | None, message: str):
        self.source, self.line, self.reason = source, line, message
        where = f"{source}:{line}" if line is not None else source
        super().__init__(f"{where}: {message}")


def _lines(data: bytes, source: str):
    """(line number, tokens) of the non-blank lines."""
    for no, raw in enumerate(data.split(b"\n"), start=1):
        try:
            text = raw.decode("ascii")
        except UnicodeDecodeError as exc:
            raise BPTError(
                source, no, f"byte 0x{raw[exc.start]:02x} at column {exc.start + 1} is not ASCII text"
            ) from None
        tokens = text.split()
        if tokens:
            yield no, tokens


def _ints(source, no, tokens, count: int, what: str) -> list[int]:
    if len(tokens) != count or not all(_INT.fullmatch(t) for t in tokens):
        raise BPTError(source, no, f"expected {what}, got {' '.join(tokens)!r}")
    return [int(t) for t in tokens]


def parse_bpt(data: bytes | str, source: str = "<bpt>") -> list[np.ndarray]:
    """The patches in BPT text `data`, each an (m + 1, n + 1, 3) float64 grid in file order."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    lines = _lines(bytes(data), source)
    last = 0

    def take(what: str):
        nonlocal last
        item = next(lines, None)
        if item is None:
            raise BPTError(source, None, f"the file ends after line {last}, expected {what}")
        last = item[0]
        return item

    no, tokens = take("the number of patches")
    (count,) = _ints(source, no, tokens, 1, "the number of patches, one integer >= 1 (at most 9 digits)")
    if count < 1:
        raise BPTError(source, no, "the number of patches must be >= 1, got 0")
    patches = []
    for k in range(count):
        no, tokens = take(f"the degrees 'm n' of patch {k + 1} of {count}")
        m, n = _ints(
            source, no, tokens, 2, f"the degrees 'm n' of patch {k + 1}, two integers >= 1 (at most 9 digits)"
        )
        if m < 1 or n < 1:
            raise BPTError(source, no, f"patch {k + 1} has degrees {m} {n}, but each must be >= 1")
        need = (m + 1) * (n + 1)
        rows = []  # grown line by line, never preallocated: the degrees may be absurd
        for r in range(need):
            no, tokens = take(f"point {r + 1} of {need} ('x y z') of patch {k + 1}")
            if len(tokens) != 3 or not all(_FLOAT.fullmatch(t) for t in tokens):
                raise BPTError(
                    source,
                    no,
                    f"expected point {r + 1} of patch {k + 1} as three decimal numbers 'x y z', "
                    f"got {' '.join(tokens)!r}",
                )
            xyz = [float(t) for t in tokens]
            if not np.isfinite(xyz).all():
                raise BPTError(
                    source, no, f"point {r + 1} of patch {k + 1} overflows to infinity: {' '.join(tokens)!r}"
                )
            rows.append(xyz)
        patches.append(np.array(rows, dtype=np.float64).reshape(m + 1, n + 1, 3))
    extra = next(lines, None)
    if extra is not None:
        raise BPTError(source, extra[0], f"unexpected data after the {count} patches the file declares")
    return patches


def read_bpt(path) -> list[np.ndarray]:
    """The patches of a BPT file (see `parse_bpt`); a file that cannot be read is a BPTError too."""
    source = os.fspath(path)
    try:
        with open(source, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise BPTError(source, None, f"cannot read the file: {exc.strerror or exc}") from None
    return parse_bpt(data, source)
