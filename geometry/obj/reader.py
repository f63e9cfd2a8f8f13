"""Reading OBJ: the tier chain. Each fast tier either reads a file exactly as the reference
reader does or raises NotHandled, and only then does the next one try; the reference reader
(`reference`) takes what both decline and reports every error at its line.

1. `blocks`: files laid out as exporters write them, a run of lines at a time;
2. `vectorized`: any other layout, by per-byte array operations;
3. `reference`: line by line; errors and rare forms.

Both fast tiers earn their place (benchmarks/obj.py, second table): on exporters' files tier 1
is about 1.8x as fast as tier 2, and on the layouts tier 1 declines tier 2 is 4-6x as fast as
the reference reader.
"""

from __future__ import annotations

import os
import stat

from . import blocks, reference, vectorized
from .fast import NotHandled
from .mesh import ObjError, ObjMesh


def parse_obj(data, path=None) -> ObjMesh:
    """Parse OBJ bytes (or str). Raises ObjError naming `path` and the line for any problem."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    data = bytes(data)
    path = None if path is None else str(path)
    # Only the deliberate hand-over is caught: anything else a fast tier raises is a bug in it.
    try:
        return blocks.parse_blocks(data, path)
    except NotHandled:
        pass
    try:
        return vectorized.parse_vectorized(data, path)
    except NotHandled:
        pass
    return reference.parse_reference(data, path)


_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _regular(mode: int, path: str) -> None:
    """ObjError unless `mode` is a regular file's: /dev/zero would be read until memory runs
    out, a FIFO would block until something writes to it."""
    if not stat.S_ISREG(mode):
        kind = next((name for is_kind, name in _KINDS if is_kind(mode)), "a special file")
        target = os.path.realpath(path)
        link = f" (a link to {target})" if target != os.path.abspath(path) else ""
        raise ObjError(f"is {kind}{link}, not a regular file", path)


def _read_file(path: str) -> bytes:
    """The bytes of the regular file at `path` (links followed). Checked before opening, and
    again on the open file, which O_NONBLOCK opens without waiting for a FIFO's writer, in case
    the path was replaced in between."""
    try:
        _regular(os.stat(path).st_mode, path)
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
        with open(fd, "rb") as fh:
            _regular(os.fstat(fd).st_mode, path)
            return fh.read()
    except OSError as e:
        raise ObjError(f"cannot read the file: {e.strerror or e}", path) from None


def read_obj(source) -> ObjMesh:
    """Read an OBJ file from a path, a binary file object, or bytes. A path must name a regular
    file (or a link to one); anything else is refused before it is read."""
    if isinstance(source, (bytes, bytearray, memoryview)):
        return parse_obj(source)
    if hasattr(source, "read"):
        data = source.read()
        return parse_obj(data, getattr(source, "name", None))
    path = os.fspath(source)
    return parse_obj(_read_file(path), path)
