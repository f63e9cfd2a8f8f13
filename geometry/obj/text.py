"""OBJ text below the statement level: line continuations and comments.

Wavefront OBJ (Appendix B1 of the Advanced Visualizer manual): a line ending in a backslash
continues on the next line, and a comment runs from a `#` to the end of its line. Here the
`#` must start a token: one inside a token (`1#2`) stays part of it, so such a number is an
error rather than a silently shortened line. Each physical line's final backslash joins it
to the next; a backslash before it is an ordinary byte. Both functions keep every byte's
offset, so the reference reader can still count physical lines in their result.
A UTF-8 byte order mark, which some editors write at the start of a file, is no part of it.
"""

from __future__ import annotations

import re

import numpy as np

WS = b" \t\r\x0b\x0c"  # what bytes.split() splits on, less the newline
BOM = b"\xef\xbb\xbf"
# A backslash with only blanks after it on its physical line; the group is its newline, if any.
_CONTINUATION = re.compile(rb"\\[" + re.escape(WS) + rb"]*(\n|\Z)")


def byte_class(chars: bytes) -> np.ndarray:
    """A 256-entry lookup table, True for the given bytes (index it with uint8 arrays)."""
    t = np.zeros(256, dtype=bool)
    t[np.frombuffer(chars, dtype=np.uint8)] = True
    return t


IS_WS = byte_class(WS)
IS_DELIM = byte_class(WS + b"\n")  # what ends a token
_LOOP_MAX = 64  # more "#" than this: find comments with array operations instead of a loop


def strip_bom(data: bytes) -> bytes:
    """`data` without a leading UTF-8 byte order mark. Every tier calls it first, so they agree;
    it holds no newline, so line numbers stay."""
    return data[len(BOM) :] if data.startswith(BOM) else data


def join_continuations(data: bytes) -> bytes:
    """Blank each line-ending backslash (only blanks after it) and its newline, so the next
    line joins this one. A loop over the continuations, which are rare (none in exporters'
    files); the regular expression looks past each backslash only as far as its blanks go, so
    a line of many backslashes costs its length, not its length times their number."""
    if b"\\" not in data:
        return data
    buf = bytearray(data)
    for m in _CONTINUATION.finditer(data):
        buf[m.start()] = 32
        if m.group(1):
            buf[m.end() - 1] = 32
    return bytes(buf)


def blank_comments(data: bytes) -> bytes:
    """`data` with every comment (a `#` that starts a token, up to its newline) made spaces.
    Run it after `join_continuations`, so a comment runs to the end of its logical line."""
    at = data.find(b"#")
    if at < 0:
        return data
    view, pieces, done, seen = memoryview(data), [], 0, 0
    while at >= 0:
        seen += 1
        if seen > _LOOP_MAX:
            return _blank_many(data)
        end = data.find(b"\n", at)
        end = len(data) if end < 0 else end
        if at == 0 or IS_DELIM[data[at - 1]]:
            pieces += [view[done:at], b" " * (end - at)]
            done = end
            at = data.find(b"#", end)
        else:
            at = data.find(b"#", at + 1)  # inside a token: look further along the line
    if not pieces:
        return data
    pieces.append(view[done:])
    return b"".join(pieces)  # one copy; the views are not copied


def _blank_many(data: bytes) -> bytes:
    """blank_comments by array operations, for text with many '#'. Each comment adds +1 at
    its '#' and -1 at its newline; the running sum is positive exactly on commented bytes."""
    a = np.frombuffer(data, dtype=np.uint8)
    h = np.flatnonzero(a == 35)
    h = h[(h == 0) | IS_DELIM[a[np.maximum(h - 1, 0)]]]
    if not h.size:
        return data
    nl = np.append(np.flatnonzero(a == 10), len(a))
    ends = nl[np.searchsorted(nl, h)]
    mark = np.zeros(len(a) + 1, dtype=np.int32)
    np.add.at(mark, h, 1)
    np.add.at(mark, ends, -1)
    out = a.copy()
    out[np.cumsum(mark[:-1]) > 0] = 32
    return out.tobytes()
