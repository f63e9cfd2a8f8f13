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

from ..regular_file import NotRegularFile, read_regular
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


def _read_file(path: str) -> bytes:
    """The bytes of the regular file at `path` (see geometry/regular_file.py), or ObjError."""
    try:
        return read_regular(path)
    except NotRegularFile as e:
        target = os.path.realpath(path)
        link = f" (a link to {target})" if target != os.path.abspath(path) else ""
        raise ObjError(f"is {e.kind}{link}, not a regular file", path) from None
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
