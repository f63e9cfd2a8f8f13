"""Reading a file only if it is a regular file, so that no input can block or never end.

/dev/zero (or a link to it) would be read until memory runs out, and a FIFO blocks until
something writes to it. The path is checked before it is opened, and the open file again
(opened with O_NONBLOCK, which does not wait for a FIFO's writer) in case the path was
replaced in between. The OBJ reader and the settings loader both read through here and turn
the two signals below into their own one-line errors.
"""

from __future__ import annotations

import os
import stat

NO_WAIT = getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)  # O_BINARY: Windows
_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


class NotRegularFile(Exception):
    """The path names something other than a regular file; `kind` says what ("a FIFO")."""

    def __init__(self, kind: str):
        super().__init__(kind)
        self.kind = kind


class FileTooLarge(Exception):
    """The file holds more than the reader's limit of bytes."""


def irregular_kind(mode: int) -> str | None:
    """None for a regular file's st_mode, else what it is ("a folder", "a FIFO", ...)."""
    if stat.S_ISREG(mode):
        return None
    return next((name for is_kind, name in _KINDS if is_kind(mode)), "a special file")


def _check(mode: int) -> None:
    kind = irregular_kind(mode)
    if kind is not None:
        raise NotRegularFile(kind)


def read_regular(path, limit: int | None = None) -> bytes:
    """The bytes of the regular file at `path` (links followed), or NotRegularFile; with `limit`,
    FileTooLarge past that many bytes (checked on the size and on what is read, as a file may
    grow and /proc reports size 0). OSError and ValueError (a NUL in the path) pass through."""
    st = os.stat(path)
    _check(st.st_mode)
    if limit is not None and st.st_size > limit:
        raise FileTooLarge(st.st_size)
    fd = os.open(path, os.O_RDONLY | NO_WAIT)
    with open(fd, "rb") as f:
        _check(os.fstat(fd).st_mode)
        data = f.read() if limit is None else f.read(limit + 1)
    if limit is not None and len(data) > limit:
        raise FileTooLarge(len(data))
    return data
