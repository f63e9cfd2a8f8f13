"""Wavefront OBJ meshes: a vectorized reader, a line-by-line reference reader, and a writer.

Read: `v x y z [w]` or `v x y z r g b` (per-vertex colours), `vt u [v [w]]`,
`vn x y z`, `f` with corners `v`, `v/vt`, `v//vn` or `v/vt/vn` and polygons of any
size (kept as polygons), negative (relative) indices, `l` polylines, and the
statements `o`, `g`, `usemtl`, `mtllib`, `s` (recorded per face; the .mtl file is
never opened, so a missing one is no error). Comments start with a `#` at the start
of a token, `\\` at the end of a line continues it, CRLF line ends are fine.
Free-form geometry statements (`vp`, `curv`, `surf`, ...) and `p` are counted and
otherwise ignored. An index must refer to an element defined on an earlier line.

Reading is tiered, and every tier gives the same arrays bit for bit:

1. files laid out as exporters write them (runs of `v`, `vt`, `vn`, `f` lines, single
   spaces) are parsed one run at a time as a bytes block, its layout proven by a
   "skeleton" of the block with the digits deleted;
2. any other layout is parsed with per-byte array operations over the whole file;
3. the line-by-line reference reader defines the format; it reads what the fast tiers
   decline (an error, or a rare form) and raises every `ObjError`, at its line.

Numbers always go through numpy's C parser (`np.fromstring`, correctly rounded),
after checks that make it see each token as exactly one number. Tiers 1 and 2 run no
Python code per line; tier 3 does, and runs only for errors and unusual files.
"""

from __future__ import annotations

import io
import os
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from .errors import GeometryError
from .mesh import TriMesh, as_positions
from .polymesh import PolyMesh, as_polymesh


class ObjError(GeometryError):
    """A problem in an OBJ file: `.path` (or None), `.line` (1-based, or None) and `.reason`."""

    def __init__(self, reason: str, path=None, line=None):
        self.path = None if path is None else str(path)
        self.line = line
        self.reason = reason
        where = self.path or "<obj data>"
        if line is not None:
            where += f":{line}"
        super().__init__(f"{where}: {reason}")


IGNORED_STATEMENTS = frozenset(
    b"vp p cstype deg bmat step curv curv2 surf parm trim hole scrv sp end con mg lod "
    b"usemap maplib shadow_obj trace_obj ctech stech bevel c_interp d_interp call csh".split()
)
_STATEMENTS = "v, vt, vn, f, l, o, g, s, usemtl, mtllib (free-form statements such as vp, curv, surf are ignored)"


@dataclass(eq=False)
class ObjMesh:
    """Everything read from an OBJ file. Corner tables are flat, face by face, zero-based;
    -1 in face_texcoords / face_normals means the corner has none."""

    positions: np.ndarray  # (V, 3)
    face_sizes: np.ndarray  # (F,)
    face_vertices: np.ndarray  # (C,)
    texcoords: np.ndarray  # (T, 3): u, v, w; v and w default to 0
    normals: np.ndarray  # (N, 3), as written in the file (not normalized)
    face_texcoords: np.ndarray  # (C,)
    face_normals: np.ndarray  # (C,)
    vertex_weights: np.ndarray | None = None  # (V,) w of `v x y z w`, 1 where absent
    vertex_colors: np.ndarray | None = None  # (V, 3), only when every `v` line has r g b
    line_sizes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    line_vertices: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    groups: list = field(default_factory=list)
    face_groups: np.ndarray | None = None  # (F,) index into groups, -1 before any `g`
    objects: list = field(default_factory=list)
    face_objects: np.ndarray | None = None
    materials: list = field(default_factory=list)
    face_materials: np.ndarray | None = None
    face_smoothing: np.ndarray | None = None  # (F,) smoothing group, 0 = off
    mtllibs: list = field(default_factory=list)
    ignored: dict = field(default_factory=dict)  # statement -> number of lines skipped
    path: str | None = None

    @property
    def n_vertices(self) -> int:
        return len(self.positions)

    @property
    def n_faces(self) -> int:
        return len(self.face_sizes)

    def to_polymesh(self) -> PolyMesh:
        return PolyMesh(self.positions, self.face_vertices, self.face_sizes)

    def to_trimesh(self) -> TriMesh:
        """Fan triangulation (PolyMesh.triangulate)."""
        return self.to_polymesh().to_trimesh()


# ---------------------------------------------------------------------------------------------
# The reference reader: one logical line at a time. It defines the format and reports errors.

_WS = b" \t\r\x0b\x0c"
_FLOAT_RE = re.compile(rb"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
_INDEX_RE = re.compile(rb"-?[0-9]+\Z")
_NOT_FINITE_RE = re.compile(rb"[+-]?(?:nan|inf|infinity)\Z", re.IGNORECASE)


def _logical_lines(data: bytes):
    """(first physical line number, text) per logical line, `\\` continuations joined."""
    pending, first = None, 0
    for number, line in enumerate(data.split(b"\n"), start=1):
        stripped = line.rstrip(_WS)
        if pending is not None:
            line = pending + b" " + line
            stripped = line.rstrip(_WS)
        else:
            first = number
        if stripped.endswith(b"\\"):
            pending = stripped[:-1]
            continue
        pending = None
        yield first, line
    if pending is not None:
        yield first, pending


def _show(token: bytes) -> str:
    text = token[:40].decode("utf-8", "replace")
    return repr(text + ("..." if len(token) > 40 else ""))


def _name(tokens) -> str:
    return b" ".join(tokens).decode("utf-8", "replace")


class _Reference:
    def __init__(self, path):
        self.path = path
        self.pos, self.weights, self.colors, self.n_color = [], [], [], 0
        self.tex, self.nrm = [], []
        self.sizes, self.cv, self.ct, self.cn = [], [], [], []
        self.lsizes, self.lv = [], []
        self.names = {"g": ({}, []), "o": ({}, []), "usemtl": ({}, [])}
        self.current = {"g": -1, "o": -1, "usemtl": -1}
        self.smooth, self.face_smooth = 0, []
        self.mtllibs, self.ignored = [], {}

    def fail(self, line, reason):
        raise ObjError(reason, self.path, line)

    def floats(self, line, kw, tokens):
        out = []
        for t in tokens:
            if not _FLOAT_RE.match(t):
                if _NOT_FINITE_RE.match(t):
                    self.fail(line, f"'{kw}' coordinate {_show(t)} is not finite; coordinates must be finite numbers")
                self.fail(line, f"unparsable number {_show(t)} in '{kw}' (expected a decimal like 1.5, -2e-3)")
            x = float(t)
            if not np.isfinite(x):
                self.fail(line, f"'{kw}' coordinate {_show(t)} overflows to infinity; coordinates must be finite")
            out.append(x)
        return out

    def index(self, line, kw, token, what, count):
        if not _INDEX_RE.match(token):
            self.fail(line, f"bad {what} index {_show(token)} in '{kw}': expected a non-zero integer")
        i = int(token)
        if i == 0:
            self.fail(line, f"{what} index 0 in '{kw}': OBJ indices start at 1 (or -1 for the last one)")
        j = i - 1 if i > 0 else count + i
        if not 0 <= j < count:
            plural = "vertices" if what == "vertex" else what + "s"
            self.fail(
                line,
                f"{what} index {i} in '{kw}' is out of range: {count} {plural} are defined before this "
                f"line (valid: 1..{count} or -1..-{count})" if count else
                f"{what} index {i} in '{kw}' refers to a {what}, but none is defined before this line",
            )
        return j

    def corner(self, line, kw, token):
        parts = token.split(b"/")
        if len(parts) > 3 or parts[0] == b"" or (len(parts) >= 2 and parts[-1] == b""):
            self.fail(line, f"bad corner {_show(token)} in '{kw}': expected v, v/vt, v//vn or v/vt/vn")
        v = self.index(line, kw, parts[0], "vertex", len(self.pos))
        t = self.index(line, kw, parts[1], "texture coordinate", len(self.tex)) if len(parts) >= 2 and parts[1] else -1
        n = self.index(line, kw, parts[2], "normal", len(self.nrm)) if len(parts) == 3 else -1
        return v, t, n

    def statement(self, line, tokens):
        kw, args = tokens[0], tokens[1:]
        if kw == b"v":
            x = self.floats(line, "v", args)
            if len(x) not in (3, 4, 6):
                self.fail(line, f"'v' needs x y z, x y z w or x y z r g b; got {len(x)} numbers")
            self.pos.append(x[:3])
            self.weights.append(x[3] if len(x) == 4 else 1.0)
            self.colors.append(x[3:6] if len(x) == 6 else (0.0, 0.0, 0.0))
            self.n_color += len(x) == 6
        elif kw == b"vt":
            x = self.floats(line, "vt", args)
            if not 1 <= len(x) <= 3:
                self.fail(line, f"'vt' needs u, u v or u v w; got {len(x)} numbers")
            self.tex.append(x + [0.0] * (3 - len(x)))
        elif kw == b"vn":
            x = self.floats(line, "vn", args)
            if len(x) != 3:
                self.fail(line, f"'vn' needs x y z; got {len(x)} numbers")
            self.nrm.append(x)
        elif kw == b"f":
            if len(args) < 3:
                self.fail(line, f"face has {len(args)} vertices; a face needs at least 3")
            for t in args:
                v, t_, n = self.corner(line, "f", t)
                self.cv.append(v), self.ct.append(t_), self.cn.append(n)
            self.sizes.append(len(args))
            self.face_smooth.append(self.smooth)
            for k in self.current:
                self.names[k][1].append(self.current[k])
        elif kw == b"l":
            if len(args) < 2:
                self.fail(line, f"line has {len(args)} vertices; an 'l' needs at least 2")
            for t in args:
                if t.count(b"/") > 1:
                    self.fail(line, f"bad corner {_show(t)} in 'l': expected v or v/vt")
                self.lv.append(self.corner(line, "l", t)[0])
            self.lsizes.append(len(args))
        elif kw in (b"g", b"o", b"usemtl"):
            key = kw.decode()
            name = _name(args) or ("default" if kw == b"g" else "")
            ids = self.names[key][0]
            self.current[key] = ids.setdefault(name, len(ids))
        elif kw == b"s":
            if len(args) != 1:
                self.fail(line, "'s' needs one smoothing group: an integer, 'on' or 'off'")
            a = args[0].lower()
            if a in (b"off", b"on"):
                self.smooth = int(a == b"on")
            elif _INDEX_RE.match(a) and abs(int(a)) < 2**62:
                self.smooth = int(a)
            else:
                self.fail(line, f"bad smoothing group {_show(args[0])}: expected an integer, 'on' or 'off'")
        elif kw == b"mtllib":
            self.mtllibs.extend(t.decode("utf-8", "replace") for t in args)
        elif kw in IGNORED_STATEMENTS:
            k = kw.decode()
            self.ignored[k] = self.ignored.get(k, 0) + 1
        else:
            self.fail(line, f"unknown statement {_show(kw)}; valid: {_STATEMENTS}")

    def result(self) -> ObjMesh:
        def arr(x, shape, dtype=np.float64):
            return np.array(x, dtype=dtype).reshape(shape)

        nv = len(self.pos)
        tables = {}
        for key, (ids, per_face) in self.names.items():
            tables[key] = (list(ids), arr(per_face, (-1,), np.int64))
        return ObjMesh(
            positions=arr(self.pos, (nv, 3)),
            face_sizes=arr(self.sizes, (-1,), np.int64),
            face_vertices=arr(self.cv, (-1,), np.int64),
            texcoords=arr(self.tex, (-1, 3)),
            normals=arr(self.nrm, (-1, 3)),
            face_texcoords=arr(self.ct, (-1,), np.int64),
            face_normals=arr(self.cn, (-1,), np.int64),
            vertex_weights=arr(self.weights, (nv,)) if any(w != 1.0 for w in self.weights) else None,
            vertex_colors=arr(self.colors, (nv, 3)) if nv and self.n_color == nv else None,
            line_sizes=arr(self.lsizes, (-1,), np.int64),
            line_vertices=arr(self.lv, (-1,), np.int64),
            groups=tables["g"][0],
            face_groups=tables["g"][1],
            objects=tables["o"][0],
            face_objects=tables["o"][1],
            materials=tables["usemtl"][0],
            face_materials=tables["usemtl"][1],
            face_smoothing=arr(self.face_smooth, (-1,), np.int64),
            mtllibs=self.mtllibs,
            ignored=self.ignored,
            path=self.path,
        )


def _parse_reference(data: bytes, path=None) -> ObjMesh:
    r = _Reference(path)
    for line, text in _logical_lines(data):
        tokens = text.split()
        for k, t in enumerate(tokens):
            if t.startswith(b"#"):
                tokens = tokens[:k]
                break
        if tokens:
            r.statement(line, tokens)
    return r.result()


# ---------------------------------------------------------------------------------------------
# Tier 2 (and helpers tier 1 shares). A fast tier raises _Fallback for anything it does not
# take; the next tier then decides (and the reference reader, for a broken file, names the line).


class _Fallback(Exception):
    pass


def _lut(chars: bytes) -> np.ndarray:
    t = np.zeros(256, dtype=bool)
    t[np.frombuffer(chars, dtype=np.uint8)] = True
    return t


_IS_WS = _lut(_WS)
_IS_DELIM = _lut(_WS + b"\n")
_NOT_FLOAT = ~_lut(b"0123456789.eE+-" + _WS + b"\n")
_NOT_INDEX = ~_lut(b"0123456789/-" + _WS + b"\n")
_IS_DIGIT = _lut(b"0123456789")
_MAX_RUNS = 1024  # more runs of same-kind lines than this: gather bytes by index instead of slices


def _join_continuations(buf: bytearray) -> None:
    """Blank each line-ending backslash and its newline, so the next line joins this one.
    A loop over the backslashes, which are rare (none in exporters' files)."""
    a = np.frombuffer(buf, dtype=np.uint8)
    for pos in np.flatnonzero(a == 92).tolist():
        end = buf.find(b"\n", pos + 1)
        end = len(buf) if end < 0 else end
        if not buf[pos + 1 : end].strip(_WS):
            buf[pos] = 32
            if end < len(buf):
                buf[end] = 32


def _blank_comments(a: np.ndarray, nl: np.ndarray, kpos: np.ndarray) -> None:
    """Overwrite each comment that follows a statement (a token-starting '#' after the
    first token) with spaces up to the end of its line. Whole-line comments are left
    alone: their lines are classified as comments and never read."""
    h = np.flatnonzero(a[:-2] == 35)
    if not h.size:
        return
    line = np.searchsorted(nl, h)
    keep = (h != kpos[line]) & _IS_DELIM[a[np.maximum(h - 1, 0)]]
    h, line = h[keep], line[keep]
    if not h.size:
        return
    ends = nl[line]
    if len(h) <= 64:
        for s, e in zip(h.tolist(), ends.tolist()):
            a[s:e] = 32
        return
    mark = np.zeros(len(a) + 1, dtype=np.int32)
    np.add.at(mark, h, 1)
    np.add.at(mark, ends, -1)
    a[np.cumsum(mark[:-1]) > 0] = 32


def _gather(a: np.ndarray, lines: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """The bytes of the given lines (each with its newline), concatenated."""
    if lines.size == 0:
        return np.zeros(0, dtype=np.uint8)
    cut = np.flatnonzero(np.diff(lines) != 1) + 1
    first = np.concatenate([[0], cut])
    last = np.concatenate([cut, [len(lines)]]) - 1
    s, e = starts[lines[first]], ends[lines[last]] + 1
    if len(s) == 1:
        return a[s[0] : e[0]]
    if len(s) <= _MAX_RUNS:
        return np.concatenate([a[i:j] for i, j in zip(s.tolist(), e.tolist())])
    ls, le = starts[lines], ends[lines] + 1
    n = le - ls
    shift = np.repeat(ls - (np.cumsum(n) - n), n)
    return a[shift + np.arange(int(n.sum()))]


def _tokens(ch: np.ndarray):
    """Non-delimiter mask, token-start mask, and each line's start offset within `ch`."""
    nd = ~_IS_DELIM[ch]
    ts = np.empty(len(ch), dtype=bool)
    ts[0] = nd[0]
    np.logical_and(nd[1:], ~nd[:-1], out=ts[1:])
    nl = np.flatnonzero(ch == 10)
    line_start = np.concatenate([[0], nl[:-1] + 1])
    return nd, ts, line_start


def _fromstring(ch: np.ndarray, dtype, expected: int) -> np.ndarray:
    if expected == 0:
        return np.zeros(0, dtype=dtype)  # fromstring reads blank text as one bogus number
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            out = np.fromstring(ch if isinstance(ch, bytes) else ch.tobytes(), dtype=dtype, sep=" ")
    except (ValueError, DeprecationWarning):
        raise _Fallback from None
    if out.size != expected:
        raise _Fallback
    return out


def _float_lines(a, lines, starts, ends, allowed_counts):
    """Parse the numbers of the given v/vt/vn lines: (values, per-line counts, per-line offsets)."""
    ch = _gather(a, lines, starts, ends)
    if ch.size == 0:
        return np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    if _NOT_FLOAT[ch].any():
        raise _Fallback
    nd, ts, line_start = _tokens(ch)
    counts = np.add.reduceat(ts, line_start, dtype=np.int64)
    if not np.isin(counts, allowed_counts).all():
        raise _Fallback
    # Signs only where a number or its exponent starts, and always before a digit or point,
    # so the C parser reads each token as exactly one number.
    sign = np.flatnonzero((ch == 43) | (ch == 45))
    if sign.size:
        before, after = ch[sign - 1], ch[np.minimum(sign + 1, len(ch) - 1)]
        ok = (_IS_DELIM[before] | (before == 101) | (before == 69)) & (_IS_DIGIT[after] | (after == 46))
        if not ok.all():
            raise _Fallback
    values = _fromstring(ch, np.float64, int(counts.sum()))
    if not np.isfinite(values).all():
        raise _Fallback
    return values, counts, np.cumsum(counts) - counts


def _index_lines(a, lines, starts, ends):
    """Parse f/l lines: per-corner v, vt, vn (1-based or negative, 0 = absent), corners per line,
    and slashes per corner."""
    ch = _gather(a, lines, starts, ends)
    empty = np.zeros(0, dtype=np.int64)
    if ch.size == 0:
        return empty, empty, empty, empty, empty
    if _NOT_INDEX[ch].any():
        raise _Fallback
    nd, ts, line_start = _tokens(ch)
    counts = np.add.reduceat(ts, line_start, dtype=np.int64)
    slash = ch == 47
    tok = np.flatnonzero(ts)
    if tok.size == 0:
        raise _Fallback
    n_slash = np.add.reduceat(slash, tok, dtype=np.int64)
    if n_slash.max(initial=0) > 2:
        raise _Fallback
    s = np.flatnonzero(slash)
    if s.size and (~nd[s - 1] | ~nd[s + 1]).any():
        raise _Fallback  # an empty first or last field: "/2", "1/"
    minus = np.flatnonzero(ch == 45)
    if minus.size:
        before, after = ch[minus - 1], ch[minus + 1]
        if not ((_IS_DELIM[before] | (before == 47)) & _IS_DIGIT[after]).all():
            raise _Fallback
    double = np.zeros(len(tok), dtype=np.int64)
    if s.size:
        pair = s[:-1][np.diff(s) == 1]  # "//": a v//vn corner
        if pair.size:
            at_pair = np.zeros(len(ch), dtype=bool)
            at_pair[pair] = True
            double = np.add.reduceat(at_pair, tok, dtype=np.int64)
    fields = n_slash + 1 - double
    spaced = ch.copy()
    spaced[slash] = 32
    values = _fromstring(spaced, np.int64, int(fields.sum()))
    off = np.cumsum(fields) - fields
    last = len(values) - 1
    v = values[off]
    vt = np.where((n_slash >= 1) & (double == 0), values[np.minimum(off + 1, last)], 0)
    vn = np.where(n_slash == 2, values[np.minimum(off + fields - 1, last)], 0)
    if (v == 0).any() or ((vt == 0) & (n_slash >= 1) & (double == 0)).any() or ((vn == 0) & (n_slash == 2)).any():
        raise _Fallback
    return v, vt, vn, counts, n_slash


def _resolve(idx, defined_before, total=None):
    """1-based / negative OBJ indices -> 0-based; 0 (absent) -> -1. Out of range -> _Fallback."""
    if idx.size == 0:
        return idx
    if np.isscalar(defined_before):
        lo, hi = idx.min(), idx.max()
        if hi > defined_before or lo < -defined_before:
            raise _Fallback
        if lo > 0:
            return idx - 1  # the usual case: all positive, nothing absent
        out = np.where(idx > 0, idx - 1, defined_before + idx)
    else:
        out = np.where(idx > 0, idx - 1, defined_before + idx)
        if ((idx > defined_before) | (out < 0)).any():
            raise _Fallback
    out[idx == 0] = -1
    return out


def _before(kind_mask_cum, lines, counts):
    """Per corner: how many elements of a kind are defined on lines before its own line."""
    per_line = kind_mask_cum[lines]
    if per_line.size and per_line[0] == per_line[-1]:
        return int(per_line[0])
    return np.repeat(per_line, counts)


def _per_face(evs, values, default, face_at: np.ndarray, side: str) -> np.ndarray:
    """For each face, the value of the last `g`/`o`/`usemtl`/`s` event before it (else `default`).
    `evs` are (position, ...) with positions on the same scale as `face_at`."""
    if not evs:
        return np.full(len(face_at), default, dtype=np.int64)
    at = np.array([e[0] for e in evs], dtype=np.int64)
    k = np.searchsorted(at, face_at, side=side) - 1
    return np.where(k >= 0, np.array(values, dtype=np.int64)[np.maximum(k, 0)], default)


def _named(evs, per_face):
    """Names in order of first appearance, and each face's index into them (-1 before any)."""
    ids: dict = {}
    seq = [ids.setdefault(name, len(ids)) for _, name in evs]
    return list(ids), per_face(evs, seq, -1)


def _parse_vectorized(data: bytes, path=None) -> ObjMesh:
    """Tier 2: per-byte array parsing of any line layout."""
    buf = bytearray(data)
    if b"\\" in buf:
        _join_continuations(buf)
    buf += b"\n\x00\x00"  # the final newline ends the last line; the two bytes pad look-ahead
    a = np.frombuffer(buf, dtype=np.uint8)
    nl = np.flatnonzero(a[:-2] == 10)
    starts = np.empty(len(nl), dtype=np.int64)
    starts[0] = 0
    starts[1:] = nl[:-1] + 1
    ends = nl
    kpos = starts.copy()
    lead = np.flatnonzero(_IS_WS[a[kpos]])
    for _ in range(16):  # skip leading blanks a few bytes at a time; long runs go the slow way
        if not lead.size:
            break
        kpos[lead] += 1
        lead = lead[_IS_WS[a[kpos[lead]]]]
    else:
        if lead.size:
            raise _Fallback
    _blank_comments(a, nl, kpos)
    k0, k1, k2 = a[kpos], a[kpos + 1], a[kpos + 2]
    d1, d2 = _IS_DELIM[k1], _IS_DELIM[k2]
    is_v0 = k0 == ord("v")
    kind_v = is_v0 & d1
    kind_vt = is_v0 & (k1 == ord("t")) & d2
    kind_vn = is_v0 & (k1 == ord("n")) & d2
    kind_f = (k0 == ord("f")) & d1
    kind_l = (k0 == ord("l")) & d1
    simple = kind_v | kind_vt | kind_vn | kind_f | kind_l | (k0 == 10) | (k0 == 35)

    other = np.flatnonzero(~simple)
    events = {b"g": [], b"o": [], b"usemtl": [], b"s": []}
    mtllibs, ignored = [], {}
    for i in other.tolist():
        tokens = bytes(buf[kpos[i] : ends[i]]).split()
        kw = tokens[0]
        if kw in events:
            if kw == b"s":
                if len(tokens) != 2:
                    raise _Fallback
                t = tokens[1].lower()
                if t in (b"off", b"on"):
                    val = int(t == b"on")
                elif _INDEX_RE.match(t) and abs(int(t)) < 2**62:
                    val = int(t)
                else:
                    raise _Fallback
            else:
                val = _name(tokens[1:]) or ("default" if kw == b"g" else "")
            events[kw].append((i, val))
        elif kw == b"mtllib":
            mtllibs.extend(t.decode("utf-8", "replace") for t in tokens[1:])
        elif kw in IGNORED_STATEMENTS:
            ignored[kw.decode()] = ignored.get(kw.decode(), 0) + 1
        else:
            raise _Fallback

    v_lines, vt_lines, vn_lines = (np.flatnonzero(k) for k in (kind_v, kind_vt, kind_vn))
    f_lines, l_lines = np.flatnonzero(kind_f), np.flatnonzero(kind_l)
    a[kpos[v_lines]] = 32
    a[kpos[f_lines]] = 32
    a[kpos[l_lines]] = 32
    for lines in (vt_lines, vn_lines):
        a[kpos[lines]] = 32
        a[kpos[lines] + 1] = 32

    vals, counts, off = _float_lines(a, v_lines, starts, ends, (3, 4, 6))
    nv = len(v_lines)
    if nv and (counts == 3).all():
        positions = vals.reshape(nv, 3)
    else:
        positions = vals[off[:, None] + np.arange(3)] if nv else np.zeros((0, 3))
    weights = colors = None
    if nv and (counts == 4).any():
        weights = np.ones(nv)
        w4 = counts == 4
        weights[w4] = vals[off[w4] + 3]
        if (weights == 1.0).all():
            weights = None
    if nv and (counts == 6).all():
        colors = vals[off[:, None] + np.arange(3, 6)]

    vals, counts, off = _float_lines(a, vt_lines, starts, ends, (1, 2, 3))
    texcoords = np.zeros((len(vt_lines), 3))
    for k in range(3):
        has = counts > k
        texcoords[has, k] = vals[off[has] + k]
    vals, _, _ = _float_lines(a, vn_lines, starts, ends, (3,))
    normals = vals.reshape(-1, 3)

    cum = {}
    for key, mask in (("v", kind_v), ("vt", kind_vt), ("vn", kind_vn)):
        c = np.zeros(len(mask) + 1, dtype=np.int64)
        np.cumsum(mask, out=c[1:])
        cum[key] = c
    v, vt, vn, sizes, _ = _index_lines(a, f_lines, starts, ends)
    if (sizes < 3).any():
        raise _Fallback
    face_vertices = _resolve(v, _before(cum["v"], f_lines, sizes), nv)
    face_tex = _resolve(vt, _before(cum["vt"], f_lines, sizes), len(texcoords))
    face_nrm = _resolve(vn, _before(cum["vn"], f_lines, sizes), len(normals))
    lv, lvt, _, lsizes, lslash = _index_lines(a, l_lines, starts, ends)
    if (lsizes < 2).any() or (lslash > 1).any():
        raise _Fallback
    line_vertices = _resolve(lv, _before(cum["v"], l_lines, lsizes), nv)
    _resolve(lvt, _before(cum["vt"], l_lines, lsizes), len(texcoords))  # checked like a face's

    def per_face(evs, values, default):
        return _per_face(evs, values, default, f_lines, "left")  # events at line numbers

    groups, face_groups = _named(events[b"g"], per_face)
    objects, face_objects = _named(events[b"o"], per_face)
    materials, face_materials = _named(events[b"usemtl"], per_face)
    smoothing = per_face(events[b"s"], [e[1] for e in events[b"s"]], 0)
    return ObjMesh(
        positions=positions,
        face_sizes=sizes,
        face_vertices=face_vertices,
        texcoords=texcoords,
        normals=normals,
        face_texcoords=face_tex,
        face_normals=face_nrm,
        vertex_weights=weights,
        vertex_colors=colors,
        line_sizes=lsizes,
        line_vertices=line_vertices,
        groups=groups,
        face_groups=face_groups,
        objects=objects,
        face_objects=face_objects,
        materials=materials,
        face_materials=face_materials,
        face_smoothing=smoothing,
        mtllibs=mtllibs,
        ignored=ignored,
        path=path,
    )


# ---------------------------------------------------------------------------------------------
# Tier 1: files laid out as most exporters write them, runs of `v x y z` lines, then `vt`,
# `vn`, then `f` lines, single spaces. Each run is parsed as one bytes block: a "skeleton"
# (the block with its digits deleted) proves the layout, e.g. "f // // //\n" for every line,
# and the number parser reads the rest. Anything else goes to tier 2.

_KW_TO_SPACE = bytes.maketrans(b"vtn", b"   ")
# 'f' -> '0': a zero marks where each face starts (0 is never a valid OBJ index)
_FACE_TO_INTS = bytes.maketrans(b"f/", b"0 ")


def _float_block(blk: bytes, kw: bytes, allowed) -> np.ndarray:
    """(lines, k) numbers of a run of `kw` lines that all hold k numbers, single-spaced."""
    sk = blk.translate(None, b"0123456789.eE+-")
    end = sk.find(b"\n") + 1
    k = end - len(kw) - 1
    if k not in allowed or sk[:end] != kw + b" " * k + b"\n" or len(sk) % end:
        raise _Fallback
    n = len(sk) // end
    if sk != sk[:end] * n:
        raise _Fallback
    values = _fromstring(blk.translate(_KW_TO_SPACE), np.float64, k * n)
    if not np.isfinite(values).all():
        raise _Fallback
    return values.reshape(n, k)


def _face_block(blk: bytes):
    """Corner fields (C, fields per corner), face sizes and the corner form of a run of `f`
    lines whose corners all have one form: v, v/vt, v//vn or v/vt/vn."""
    sk = blk.translate(None, b"0123456789-")
    if sk.translate(None, b"f /\n"):
        raise _Fallback
    n_lines = sk.count(b"\n")
    if sk.count(b"f") != n_lines:
        raise _Fallback
    slashes = sk.count(b"/")
    per_token = 0
    if slashes:
        if b"///" in sk or b"  " in sk or b" \n" in sk:
            raise _Fallback  # a corner with 3 slashes, or one without any among corners with
        per_token = 2 if b"//" in sk else 1
        if per_token == 2 and (b" / " in sk or b" /\n" in sk):
            raise _Fallback  # one slash among corners with two
    a = None
    if b"-" in blk:
        a = np.frombuffer(blk, dtype=np.uint8)
        m = a == 45
        before_ok = (a[:-1] <= 32) | (a[:-1] == 47)
        after_digit = (a[1:] >= 48) & (a[1:] <= 57)
        if (m[1:] & ~before_ok).any() or (m[:-1] & ~after_digit).any():
            raise _Fallback
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            values = np.fromstring(blk.translate(_FACE_TO_INTS), dtype=np.int64, sep=" ")
    except (ValueError, DeprecationWarning):
        raise _Fallback from None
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
            raise _Fallback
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
            raise _Fallback
        form = "v//vn"
    else:
        raise _Fallback
    fpc = {"v": 1, "v/vt": 2, "v//vn": 2, "v/vt/vn": 3}[form]
    if (fields % fpc).any():
        raise _Fallback
    sizes = fields // fpc
    if (sizes < 3).any():
        raise _Fallback
    return x.reshape(-1, fpc), sizes, form


_BLOCK_END = {kw: re.compile(rb"\n(?!" + kw + rb" )") for kw in (b"v", b"vt", b"vn", b"f")}


def _blocks(data: bytes):
    """(kind, bytes) for each run of `v `, `vt `, `vn `, `f ` lines, and ("", line) for other lines."""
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


def _parse_blocks(data: bytes, path=None) -> ObjMesh:
    """Tier 1 (see above); raises _Fallback for any other layout or for any error."""
    if b"\\" in data:
        raise _Fallback
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n")
    if not data.endswith(b"\n"):
        data += b"\n"
    if b"#" in data:
        data = _blank_trailing_comments(data)
    pos, tex, nrm, weights, colors = [], [], [], [], []
    counts = {"v": 0, "vt": 0, "vn": 0}
    fv, ft, fn, sizes = [], [], [], []
    n_faces = 0
    events = {b"g": [], b"o": [], b"usemtl": [], b"s": []}
    lsizes, lverts, mtllibs, ignored = [], [], [], {}
    for kind, blk in _blocks(data):
        if kind == b"v":
            x = _float_block(blk, b"v", (3, 4, 6))
            pos.append(x[:, :3])
            weights.append(x[:, 3] if x.shape[1] == 4 else np.ones(len(x)))
            colors.append(x[:, 3:6] if x.shape[1] == 6 else None)
            counts["v"] += len(x)
        elif kind == b"vt":
            x = _float_block(blk, b"vt", (1, 2, 3))
            tex.append(np.hstack([x, np.zeros((len(x), 3 - x.shape[1]))]))
            counts["vt"] += len(x)
        elif kind == b"vn":
            nrm.append(_float_block(blk, b"vn", (3,)))
            counts["vn"] += len(nrm[-1])
        elif kind == b"f":
            x, sz, form = _face_block(blk)
            fv.append(_resolve(x[:, 0], counts["v"], None))
            t = x[:, 1] if form in ("v/vt", "v/vt/vn") else np.zeros(len(x), dtype=np.int64)
            n = x[:, -1] if form in ("v//vn", "v/vt/vn") else np.zeros(len(x), dtype=np.int64)
            if form in ("v/vt", "v/vt/vn") and (t == 0).any():
                raise _Fallback
            ft.append(_resolve(t, counts["vt"], None))
            fn.append(_resolve(n, counts["vn"], None))
            sizes.append(sz)
            n_faces += len(sz)
        else:
            tokens = blk.split()
            if not tokens or tokens[0].startswith(b"#"):
                continue
            kw = tokens[0]
            if kw in events:
                events[kw].append((n_faces, _event_value(kw, tokens)))
            elif kw == b"mtllib":
                mtllibs.extend(t.decode("utf-8", "replace") for t in tokens[1:])
            elif kw == b"l":
                if len(tokens) < 3:
                    raise _Fallback
                for t in tokens[1:]:
                    parts = t.split(b"/")
                    if len(parts) > 2 or not all(_INDEX_RE.match(p) for p in parts):
                        raise _Fallback
                    i = _resolve(np.array([int(parts[0])]), counts["v"], None)[0]
                    if len(parts) == 2:
                        _resolve(np.array([int(parts[1])]), counts["vt"], None)
                    lverts.append(int(i))
                lsizes.append(len(tokens) - 1)
            elif kw in IGNORED_STATEMENTS:
                ignored[kw.decode()] = ignored.get(kw.decode(), 0) + 1
            else:
                raise _Fallback  # an error, or v/f lines laid out unusually: tier 2 decides

    def cat(parts, shape_tail, dtype=np.float64):
        return np.concatenate(parts) if parts else np.zeros((0,) + shape_tail, dtype=dtype)

    positions = cat(pos, (3,))
    w = cat(weights, ())
    vertex_weights = w if len(w) and (w != 1.0).any() else None
    vertex_colors = np.concatenate(colors) if colors and all(c is not None for c in colors) else None
    face_sizes = cat(sizes, (), np.int64)

    def per_face(evs, values, default):
        return _per_face(evs, values, default, np.arange(n_faces), "right")  # events at face counts

    groups, face_groups = _named(events[b"g"], per_face)
    objects, face_objects = _named(events[b"o"], per_face)
    materials, face_materials = _named(events[b"usemtl"], per_face)
    return ObjMesh(
        positions=positions,
        face_sizes=face_sizes,
        face_vertices=cat(fv, (), np.int64),
        texcoords=cat(tex, (3,)),
        normals=cat(nrm, (3,)),
        face_texcoords=cat(ft, (), np.int64),
        face_normals=cat(fn, (), np.int64),
        vertex_weights=vertex_weights,
        vertex_colors=vertex_colors,
        line_sizes=np.array(lsizes, dtype=np.int64),
        line_vertices=np.array(lverts, dtype=np.int64),
        groups=groups,
        face_groups=face_groups,
        objects=objects,
        face_objects=face_objects,
        materials=materials,
        face_materials=face_materials,
        face_smoothing=per_face(events[b"s"], [e[1] for e in events[b"s"]], 0),
        mtllibs=mtllibs,
        ignored=ignored,
        path=path,
    )


def _event_value(kw: bytes, tokens):
    """The value an o / g / usemtl / s line sets (raises _Fallback for a bad `s`)."""
    if kw != b"s":
        return _name(tokens[1:]) or ("default" if kw == b"g" else "")
    if len(tokens) != 2:
        raise _Fallback
    t = tokens[1].lower()
    if t in (b"off", b"on"):
        return int(t == b"on")
    if _INDEX_RE.match(t) and abs(int(t)) < 2**62:
        return int(t)
    raise _Fallback


def _blank_trailing_comments(data: bytes) -> bytes:
    """Blank comments that follow a statement on its line (whole-line comments stay as they are)."""
    buf = None
    at = data.find(b"#")
    while at >= 0:
        start = data.rfind(b"\n", 0, at) + 1
        end = data.find(b"\n", at)
        if not data[start:at].strip(_WS):
            at = data.find(b"#", end)  # a whole-line comment
            continue
        if data[at - 1] not in _WS:
            at = data.find(b"#", at + 1, end)  # inside a token: look further along the line
            if at < 0:
                at = data.find(b"#", end)
            continue
        if buf is None:
            buf = bytearray(data)
        buf[at:end] = b" " * (end - at)
        at = data.find(b"#", end)
    return data if buf is None else bytes(buf)


def parse_obj(data, path=None) -> ObjMesh:
    """Parse OBJ bytes (or str). Raises ObjError naming `path` and the line for any problem."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    data = bytes(data)
    path = None if path is None else str(path)
    for tier in (_parse_blocks, _parse_vectorized):
        try:
            return tier(data, path)
        except _Fallback:
            pass
        except (ValueError, IndexError, TypeError, OverflowError):
            pass  # input a fast tier did not expect: the next one decides
    return _parse_reference(data, path)


def read_obj(source) -> ObjMesh:
    """Read an OBJ file from a path, a binary file object, or bytes."""
    if isinstance(source, (bytes, bytearray, memoryview)):
        return parse_obj(source)
    if hasattr(source, "read"):
        data = source.read()
        return parse_obj(data, getattr(source, "name", None))
    try:
        with open(source, "rb") as fh:
            data = fh.read()
    except OSError as e:
        raise ObjError(f"cannot read the file: {e.strerror or e}", source) from None
    return parse_obj(data, os.fspath(source))


# ---------------------------------------------------------------------------------------------
# Writing


def _rows(prefix: str, values: np.ndarray, fmt) -> str:
    if len(values) == 0:
        return ""
    k = values.shape[1]
    line = prefix + " {}" * k + "\n"
    return (line * len(values)).format(*map(fmt, values.ravel().tolist()))


def _faces_text(prefix: str, sizes: np.ndarray, corners: list) -> str:
    if len(sizes) == 0:
        return ""
    sep = np.full(len(corners), " ", dtype=object)
    ends = np.cumsum(sizes) - 1
    sep[ends] = "\n" + prefix + " "
    sep[-1] = "\n"
    return prefix + " " + "".join([x for pair in zip(corners, sep.tolist()) for x in pair])


def format_obj(mesh, *, normals=None, precision: int | None = None) -> bytes:
    """OBJ text for a TriMesh, PolyMesh or ObjMesh.

    Numbers are written as Python's shortest round-trip repr, so reading the file back
    gives the same float64 values bit for bit; `precision` = k writes k significant
    digits instead. `normals` (V, 3) adds one `vn` per vertex and `v//vn` corners. An
    ObjMesh keeps its texture coordinates, normals, per-corner indices, polylines and its
    o / g / usemtl / s / mtllib statements (ignored free-form statements are not written).
    """
    fmt = repr if precision is None else (lambda x, p=int(precision): f"{x:.{p}g}")
    obj = mesh if isinstance(mesh, ObjMesh) else None
    poly = as_polymesh(mesh) if obj is None else None
    out = [f"# written by tessera: {mesh.n_vertices} vertices, {mesh.n_faces} faces\n"]
    if obj is not None and obj.mtllibs:
        out.append("mtllib " + " ".join(obj.mtllibs) + "\n")
    positions = obj.positions if obj is not None else poly.positions
    if obj is not None and obj.vertex_colors is not None:
        out.append(_rows("v", np.hstack([positions, obj.vertex_colors]), fmt))
    elif obj is not None and obj.vertex_weights is not None:
        out.append(_rows("v", np.hstack([positions, obj.vertex_weights[:, None]]), fmt))
    else:
        out.append(_rows("v", positions, fmt))
    if obj is not None:
        sizes, cv = obj.face_sizes, obj.face_vertices
        tex, ct, nrm, cn = obj.texcoords, obj.face_texcoords, obj.normals, obj.face_normals
        if len(tex):
            out.append(_rows("vt", tex if (tex[:, 2] != 0).any() else tex[:, :2], fmt))
    else:
        sizes, cv = poly.face_sizes, poly.face_indices
        tex, ct = np.zeros((0, 3)), np.full(len(cv), -1)
        nrm, cn = np.zeros((0, 3)), np.full(len(cv), -1)
        if normals is not None:
            nrm = as_positions(normals, "normals")
            if len(nrm) != len(positions):
                raise GeometryError(f"normals must have one row per vertex: got {len(nrm)}, expected {len(positions)}")
            cn = cv
    if len(nrm):
        out.append(_rows("vn", nrm, fmt))
    v1, t1, n1 = (cv + 1).tolist(), (ct + 1).tolist(), (cn + 1).tolist()
    has_t, has_n = ct >= 0, cn >= 0
    if not has_t.any() and not has_n.any():
        corners = list(map(str, v1))
    elif has_t.all() and has_n.all():
        corners = list(map("{}/{}/{}".format, v1, t1, n1))
    elif has_n.all() and not has_t.any():
        corners = list(map("{}//{}".format, v1, n1))
    elif has_t.all() and not has_n.any():
        corners = list(map("{}/{}".format, v1, t1))
    else:
        corners = [
            f"{v}/{t if ht else ''}/{n}" if hn else (f"{v}/{t}" if ht else f"{v}")
            for v, t, n, ht, hn in zip(v1, t1, n1, has_t.tolist(), has_n.tolist())
        ]
    if obj is not None and (obj.face_smoothing is not None and obj.face_smoothing.any()
                            or obj.groups or obj.objects or obj.materials):
        out.append(_grouped_faces(obj, corners))
    else:
        out.append(_faces_text("f", sizes, corners))
    if obj is not None and len(obj.line_sizes):
        out.append(_faces_text("l", obj.line_sizes, list(map(str, (obj.line_vertices + 1).tolist()))))
    return "".join(out).encode("utf-8")


def _grouped_faces(obj: ObjMesh, corners: list) -> str:
    """Faces with o / g / usemtl / s statements wherever the per-face value changes."""
    keys = []
    for name, table, per in (("o", obj.objects, obj.face_objects), ("g", obj.groups, obj.face_groups),
                             ("usemtl", obj.materials, obj.face_materials)):
        if table and per is not None:
            keys.append((name, table, per))
    smooth = obj.face_smoothing if obj.face_smoothing is not None else np.zeros(obj.n_faces, dtype=np.int64)
    change = np.zeros(obj.n_faces, dtype=bool)
    if obj.n_faces:
        change[0] = True
    for _, _, per in keys:
        change[1:] |= per[1:] != per[:-1]
    change[1:] |= smooth[1:] != smooth[:-1]
    cuts = np.append(np.flatnonzero(change), obj.n_faces)
    offsets = np.concatenate([[0], np.cumsum(obj.face_sizes)])
    parts = []
    for s, e in zip(cuts[:-1].tolist(), cuts[1:].tolist()):
        for name, table, per in keys:
            if per[s] >= 0 and (s == 0 or per[s] != per[s - 1]):
                parts.append(f"{name} {table[per[s]]}\n")
        if s == 0 or smooth[s] != smooth[s - 1]:
            parts.append(f"s {smooth[s] if smooth[s] else 'off'}\n")
        parts.append(_faces_text("f", obj.face_sizes[s:e], corners[offsets[s] : offsets[e]]))
    return "".join(parts)


def write_obj(target, mesh, *, normals=None, precision: int | None = None) -> None:
    """Write `format_obj(mesh, ...)` to a path or a binary file object."""
    data = format_obj(mesh, normals=normals, precision=precision)
    if hasattr(target, "write"):
        if isinstance(target, io.TextIOBase):
            target.write(data.decode("utf-8"))
        else:
            target.write(data)
        return
    with open(target, "wb") as fh:
        fh.write(data)
