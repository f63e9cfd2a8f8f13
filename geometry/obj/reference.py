"""The reference reader: one logical line at a time, in plain Python.

It defines the format (the rules are in `values`, the text rules in `text`) and is the only
reader that reports errors, each as an `ObjError` naming the file and the line (a continued
line at its first physical line). The fast tiers must give exactly its result; parse_obj
runs it only for what they hand over (errors and rare layouts), so it favours clarity.
"""

from __future__ import annotations

from .assemble import Attributes, assemble
from .mesh import ObjError, ObjMesh
from .text import blank_comments, join_continuations, strip_bom
from .values import STATEMENTS, BadValue, coordinates, corner, corner_count, show


class _Reader:
    """The arrays of one file, as lists, grown statement by statement."""

    def __init__(self):
        self.numbers = {b"v": ([], []), b"vt": ([], []), b"vn": ([], [])}  # (values, per-line counts)
        self.sizes, self.cv, self.ct, self.cn = [], [], [], []
        self.line_sizes, self.lv = [], []
        self.attributes = Attributes()

    def defined(self, kw: bytes) -> int:
        return len(self.numbers[kw][1])

    def statement(self, kw: bytes, args) -> None:
        if kw in self.numbers:
            x = coordinates(kw, args)
            values, counts = self.numbers[kw]
            values.extend(x)
            counts.append(len(x))
        elif kw in (b"f", b"l"):
            corner_count(kw, len(args))
            nv, nt, nn = self.defined(b"v"), self.defined(b"vt"), self.defined(b"vn")
            for token in args:
                v, t, n = corner(kw, token, nv, nt, nn)
                if kw == b"f":
                    self.cv.append(v), self.ct.append(t), self.cn.append(n)
                else:
                    self.lv.append(v)
            (self.sizes if kw == b"f" else self.line_sizes).append(len(args))
        elif not self.attributes.read(kw, args, len(self.sizes)):
            raise BadValue(f"unknown statement {show(kw)}; valid: {STATEMENTS}")

    def result(self, path) -> ObjMesh:
        return assemble(
            path, self.attributes, v=self.numbers[b"v"], vt=self.numbers[b"vt"], vn=self.numbers[b"vn"],
            face_sizes=self.sizes, face_vertices=self.cv, face_texcoords=self.ct, face_normals=self.cn,
            line_sizes=self.line_sizes, line_vertices=self.lv,
        )


def parse_reference(data: bytes, path=None) -> ObjMesh:
    """Read OBJ bytes line by line; ObjError at the first broken line."""
    data = strip_bom(data)
    text = blank_comments(join_continuations(data))
    reader = _Reader()
    number, offset = 1, 0
    for line in text.split(b"\n"):
        tokens = line.split()
        if tokens:
            try:
                reader.statement(tokens[0], tokens[1:])
            except BadValue as e:
                raise ObjError(e.reason, path, number) from None
        end = offset + len(line) + 1
        # the newlines a continuation blanked still count as lines (the text keeps offsets)
        number += data.count(b"\n", offset, end)
        offset = end
    return reader.result(path)
