"""Fast tier 1: OBJ files laid out as exporters write them, one run of lines at a time.

Runs of `v x y z`, `vt u v`, `vn i j k` and `f ...` lines, single spaces, are each parsed as
one bytes block: a "skeleton" of the block (its digits deleted) proves the layout, e.g.
`f // // //\\n` on every line, and numpy's number parser reads the rest. No Python code
runs per v / vt / vn / f line; the few other lines (o, g, usemtl, s, mtllib, l) are read
one by one. Any other layout, and any error, raises NotHandled (see `fast`).
"""

from __future__ import annotations

import re

import numpy as np

from .assemble import Attributes, assemble
from .fast import NotHandled, parse_numbers, resolve
from .mesh import ObjMesh
from .text import blank_comments, strip_bom
from .values import ARITY, BadValue, corner, corner_count

_KW_TO_SPACE = bytes.maketrans(b"vtn", b"   ")
# 'f' -> '0': a zero marks where each face starts (0 is never a valid OBJ index)
_FACE_TO_INTS = bytes.maketrans(b"f/", b"0 ")
_BLOCK_END = {kw: re.compile(rb"\n(?!" + kw + rb" )") for kw in (b"v", b"vt", b"vn", b"f")}
_FIELDS = {"v": 1, "v/vt": 2, "v//vn": 2, "v/vt/vn": 3}


def _float_block(blk: bytes, kw: bytes) -> np.ndarray:
    """(lines, k) numbers of a run of `kw` lines that all hold k numbers, single-spaced."""
    sk = blk.translate(None, b"0123456789.eE+-")
    end = sk.find(b"\n") + 1
    k = end - len(kw) - 1
    if k not in ARITY[kw] or sk[:end] != kw + b" " * k + b"\n" or len(sk) % end:
        raise NotHandled
    n = len(sk) // end
    if sk != sk[:end] * n:
        raise NotHandled
    # The skeleton leaves each token only number characters; the parser and the finiteness
    # check decide whether they make one number ("1-2" or "e" do not).
    values = parse_numbers(blk.translate(_KW_TO_SPACE), np.float64, k * n)
    if not np.isfinite(values).all():
        raise NotHandled
    return values.reshape(n, k)


def _face_block(blk: bytes):
    """Corner fields (C, fields per corner), face sizes and the corner form of a run of `f`
    lines whose corners all have one form: v, v/vt, v//vn or v/vt/vn."""
    sk = blk.translate(None, b"0123456789-")
    if sk.translate(None, b"f /\n"):
        raise NotHandled
    n_lines = sk.count(b"\n")
    if sk.count(b"f") != n_lines:
        raise NotHandled
    slashes = sk.count(b"/")
    per_token = 0
    if slashes:
        if b"///" in sk or b"  " in sk or b" \n" in sk:
            raise NotHandled  # a corner with 3 slashes, or one without any among corners with
        per_token = 2 if b"//" in sk else 1
        if per_token == 2 and (b" / " in sk or b" /\n" in sk):
            raise NotHandled  # one slash among corners with two
    a = None
    if b"-" in blk:
        # a minus only where an index starts and before a digit, so it reads as a sign
        a = np.frombuffer(blk, dtype=np.uint8)
        m = a == 45
        before_ok = (a[:-1] <= 32) | (a[:-1] == 47)
        after_digit = (a[1:] >= 48) & (a[1:] <= 57)
        if (m[1:] & ~before_ok).any() or (m[:-1] & ~after_digit).any():
            raise NotHandled
    values = parse_numbers(blk.translate(_FACE_TO_INTS), np.int64)
    # Every line starts with its marker 0 and no index is 0, so the zeros are the face starts.
    n_values = len(values)
    uniform = n_values % n_lines == 0 and not values[:: n_values // n_lines].any()
    if uniform and np.count_nonzero(values) == n_values - n_lines:
        x = values.reshape(n_lines, -1)[:, 1:]  # all faces have the same number of fields
        fields = np.full(n_lines, x.shape[1], dtype=np.int64)
    else:
        is_mark = values == 0
        marks = np.flatnonzero(is_mark)
        if len(marks) != n_lines or marks[0] != 0:
            raise NotHandled
        fields = np.diff(np.append(marks, n_values)) - 1
        x = values[~is_mark]
    n_fields = int(fields.sum())
    # An empty field ("/2/3", "1/2/", "1//3") gives one number fewer, so the total tells the
    # forms apart; only a v//vn file needs the byte-level check that no other field is empty.
    n_tokens = slashes // max(per_token, 1)
    if per_token == 0:
        form = "v"
    elif per_token == 1 and n_fields == 2 * n_tokens:
        form = "v/vt"
    elif per_token == 2 and n_fields == 3 * n_tokens:
        form = "v/vt/vn"
    elif per_token == 2 and n_fields == 2 * n_tokens:
        a = np.frombuffer(blk, dtype=np.uint8) if a is None else a
        sl, ws = a == 47, a <= 32
        if (sl[1:] & ws[:-1]).any() or (sl[:-1] & ws[1:]).any():
            raise NotHandled
        form = "v//vn"
    else:
        raise NotHandled
    fpc = _FIELDS[form]
    if (fields % fpc).any():
        raise NotHandled
    sizes = fields // fpc
    if (sizes < 3).any():
        raise NotHandled
    return x.reshape(-1, fpc), sizes, form


def _blocks(data: bytes):
    """(kind, bytes) for each run of `v `, `vt `, `vn `, `f ` lines, and (b"", line) for other lines."""
    pos, n = 0, len(data)
    while pos < n:
        head = data[pos : pos + 3]
        kw = b"vt" if head == b"vt " else b"vn" if head == b"vn " else head[:1] if head[:2] in (b"v ", b"f ") else None
        if kw is None:
            end = data.find(b"\n", pos) + 1
            yield b"", data[pos:end]
        else:
            end = _BLOCK_END[kw].search(data, pos).start() + 1
            yield kw, data[pos:end]
        pos = end


def _cat(parts, dtype) -> np.ndarray:
    if len(parts) == 1:
        return parts[0]
    return np.concatenate(parts) if parts else np.zeros(0, dtype=dtype)


def parse_blocks(data: bytes, path=None) -> ObjMesh:
    """Tier 1 (see above); raises NotHandled for any other layout or for any error."""
    data = strip_bom(data)
    if b"\\" in data:
        raise NotHandled  # continuations: tier 2 joins them
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n")
    if not data.endswith(b"\n"):
        data += b"\n"
    numbers = {b"v": ([], []), b"vt": ([], []), b"vn": ([], [])}  # (values, per-line counts) per run
    defined = dict.fromkeys(numbers, 0)
    fv, ft, fn, sizes = [], [], [], []
    lsizes, lverts = [], []
    n_faces = 0
    attributes = Attributes()
    for kind, blk in _blocks(data):
        # Blanked run by run, not over the whole file, so that a header comment costs no copy.
        blk = blank_comments(blk)
        if kind in numbers:
            x = _float_block(blk, kind)
            values, counts = numbers[kind]
            values.append(x.reshape(-1))
            counts.append(np.full(len(x), x.shape[1], dtype=np.int64))
            defined[kind] += len(x)
        elif kind == b"f":
            x, sz, form = _face_block(blk)
            absent = np.full(len(x), -1, dtype=np.int64)
            fv.append(resolve(x[:, 0], defined[b"v"]))
            ft.append(resolve(x[:, 1], defined[b"vt"]) if form in ("v/vt", "v/vt/vn") else absent)
            fn.append(resolve(x[:, -1], defined[b"vn"]) if form in ("v//vn", "v/vt/vn") else absent)
            sizes.append(sz)
            n_faces += len(sz)
        else:
            tokens = blk.split()
            if not tokens:
                continue
            kw, args = tokens[0], tokens[1:]
            try:
                if kw == b"l":
                    corner_count(kw, len(args))
                    lverts.extend(corner(kw, t, defined[b"v"], defined[b"vt"], 0)[0] for t in args)
                    lsizes.append(len(args))
                elif not attributes.read(kw, args, n_faces):
                    raise NotHandled  # an error, or v / f lines laid out unusually: tier 2 decides
            except BadValue:
                raise NotHandled from None  # the reference reader reports it at its line
    return assemble(
        path, attributes,
        **{kw.decode(): (_cat(v, np.float64), _cat(c, np.int64)) for kw, (v, c) in numbers.items()},
        face_sizes=_cat(sizes, np.int64), face_vertices=_cat(fv, np.int64),
        face_texcoords=_cat(ft, np.int64), face_normals=_cat(fn, np.int64),
        line_sizes=lsizes, line_vertices=lverts,
    )
