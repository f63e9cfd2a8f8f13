"""Fast tier 2: any line layout, parsed with per-byte array operations over the whole file.

It takes what tier 1 declines (blanks and tabs anywhere, leading blanks, continued lines,
v / f lines interleaved, corner forms mixed within a face) with no Python code per v / vt /
vn / f / l line: lines are classified by their first bytes, the lines of each kind gathered
into one buffer, checked byte by byte and parsed by numpy's number parser. The few other
lines (o, g, usemtl, s, mtllib) are read one by one. Any error raises NotHandled (see `fast`).
"""

from __future__ import annotations

import numpy as np

from .assemble import Attributes, assemble
from .fast import IS_DIGIT, NotHandled, parse_numbers, resolve
from .mesh import ObjMesh
from .text import IS_DELIM, IS_WS, WS, blank_comments, byte_class, join_continuations, strip_bom
from .values import ARITY, MIN_CORNERS, BadValue

_NOT_FLOAT = ~byte_class(b"0123456789.eE+-" + WS + b"\n")
_NOT_INDEX = ~byte_class(b"0123456789/-" + WS + b"\n")
_MAX_RUNS = 1024  # more runs of same-kind lines than this: gather bytes by index instead of slices
_MAX_LEAD = 16  # leading blanks skipped per line; longer runs go to the reference reader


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
    nd = ~IS_DELIM[ch]
    ts = np.empty(len(ch), dtype=bool)
    ts[0] = nd[0]
    np.logical_and(nd[1:], ~nd[:-1], out=ts[1:])
    nl = np.flatnonzero(ch == 10)
    line_start = np.concatenate([[0], nl[:-1] + 1])
    return nd, ts, line_start


def _float_lines(a, lines, starts, ends, kw: bytes):
    """The numbers of the given `kw` (v / vt / vn) lines, and how many each line holds."""
    ch = _gather(a, lines, starts, ends)
    if ch.size == 0:
        return np.zeros(0), np.zeros(0, dtype=np.int64)
    if _NOT_FLOAT[ch].any():
        raise NotHandled
    nd, ts, line_start = _tokens(ch)
    counts = np.add.reduceat(ts, line_start, dtype=np.int64)
    if not np.isin(counts, ARITY[kw]).all():
        raise NotHandled
    # Signs only where a number or its exponent starts, and always before a digit or point,
    # so the C parser reads each token as exactly one number.
    sign = np.flatnonzero((ch == 43) | (ch == 45))
    if sign.size:
        before, after = ch[sign - 1], ch[np.minimum(sign + 1, len(ch) - 1)]
        ok = (IS_DELIM[before] | (before == 101) | (before == 69)) & (IS_DIGIT[after] | (after == 46))
        if not ok.all():
            raise NotHandled
    values = parse_numbers(ch, np.float64, int(counts.sum()))
    if not np.isfinite(values).all():
        raise NotHandled
    return values, counts


def _index_lines(a, lines, starts, ends):
    """Parse f / l lines: per-corner v, vt, vn (1-based or negative, 0 = absent), corners per
    line, and slashes per corner."""
    ch = _gather(a, lines, starts, ends)
    empty = np.zeros(0, dtype=np.int64)
    if ch.size == 0:
        return empty, empty, empty, empty, empty
    if _NOT_INDEX[ch].any():
        raise NotHandled
    nd, ts, line_start = _tokens(ch)
    counts = np.add.reduceat(ts, line_start, dtype=np.int64)
    slash = ch == 47
    tok = np.flatnonzero(ts)
    if tok.size == 0:
        raise NotHandled
    n_slash = np.add.reduceat(slash, tok, dtype=np.int64)
    if n_slash.max(initial=0) > 2:
        raise NotHandled
    s = np.flatnonzero(slash)
    if s.size and (~nd[s - 1] | ~nd[s + 1]).any():
        raise NotHandled  # an empty first or last field: "/2", "1/"
    minus = np.flatnonzero(ch == 45)
    if minus.size:
        before, after = ch[minus - 1], ch[minus + 1]
        if not ((IS_DELIM[before] | (before == 47)) & IS_DIGIT[after]).all():
            raise NotHandled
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
    values = parse_numbers(spaced, np.int64, int(fields.sum()))
    off = np.cumsum(fields) - fields
    last = len(values) - 1
    v = values[off]
    vt = np.where((n_slash >= 1) & (double == 0), values[np.minimum(off + 1, last)], 0)
    vn = np.where(n_slash == 2, values[np.minimum(off + fields - 1, last)], 0)
    if (v == 0).any() or ((vt == 0) & (n_slash >= 1) & (double == 0)).any() or ((vn == 0) & (n_slash == 2)).any():
        raise NotHandled
    return v, vt, vn, counts, n_slash


def _before(kind_mask_cum, lines, counts):
    """Per corner: how many elements of a kind are defined on lines before its own line."""
    per_line = kind_mask_cum[lines]
    if per_line.size and per_line[0] == per_line[-1]:
        return int(per_line[0])
    return np.repeat(per_line, counts)


def _first_token(a: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Each line's first non-blank byte (its newline if it is blank)."""
    kpos = starts.copy()
    lead = np.flatnonzero(IS_WS[a[kpos]])
    for _ in range(_MAX_LEAD):  # a few bytes at a time, for the lines that have blanks
        if not lead.size:
            return kpos
        kpos[lead] += 1
        lead = lead[IS_WS[a[kpos[lead]]]]
    if lead.size:
        raise NotHandled
    return kpos


def parse_vectorized(data: bytes, path=None) -> ObjMesh:
    """Tier 2 (see above); raises NotHandled for any error."""
    # The final newline ends the last line; the two bytes pad look-ahead past it.
    joined = join_continuations(strip_bom(data)) + b"\n\x00\x00"
    nl = np.flatnonzero(np.frombuffer(joined, dtype=np.uint8)[:-2] == 10)
    starts = np.empty(len(nl), dtype=np.int64)
    starts[0] = 0
    starts[1:] = nl[:-1] + 1
    ends = nl
    # Find first tokens before comments are blanked: a line whose first token was a comment
    # then starts with a blank, and is read as empty.
    kpos = _first_token(np.frombuffer(joined, dtype=np.uint8), starts)
    buf = bytearray(blank_comments(joined))
    a = np.frombuffer(buf, dtype=np.uint8)
    k0, k1, k2 = a[kpos], a[kpos + 1], a[kpos + 2]
    d1, d2 = IS_DELIM[k1], IS_DELIM[k2]
    is_v0 = k0 == ord("v")
    kind = {
        b"v": is_v0 & d1,
        b"vt": is_v0 & (k1 == ord("t")) & d2,
        b"vn": is_v0 & (k1 == ord("n")) & d2,
        b"f": (k0 == ord("f")) & d1,
        b"l": (k0 == ord("l")) & d1,
    }
    simple = kind[b"v"] | kind[b"vt"] | kind[b"vn"] | kind[b"f"] | kind[b"l"] | (k0 == 10) | (k0 == 32)
    lines = {kw: np.flatnonzero(mask) for kw, mask in kind.items()}

    attributes = Attributes()
    other = np.flatnonzero(~simple)
    faces_before = np.searchsorted(lines[b"f"], other)
    for i, n_faces in zip(other.tolist(), faces_before.tolist()):
        tokens = bytes(buf[kpos[i] : ends[i]]).split()
        try:
            known = attributes.read(tokens[0], tokens[1:], n_faces)
        except BadValue:
            raise NotHandled from None  # the reference reader reports it at its line
        if not known:
            raise NotHandled

    for kw, at in lines.items():  # blank the keywords: only numbers and slashes stay
        a[kpos[at]] = 32
        if len(kw) == 2:
            a[kpos[at] + 1] = 32
    numbers = {kw: _float_lines(a, lines[kw], starts, ends, kw) for kw in ARITY}

    cum = {}
    for kw in ARITY:
        c = np.zeros(len(starts) + 1, dtype=np.int64)
        np.cumsum(kind[kw], out=c[1:])
        cum[kw] = c
    f_lines, l_lines = lines[b"f"], lines[b"l"]
    v, vt, vn, sizes, _ = _index_lines(a, f_lines, starts, ends)
    lv, lvt, _, lsizes, lslash = _index_lines(a, l_lines, starts, ends)
    if (sizes < MIN_CORNERS[b"f"]).any() or (lsizes < MIN_CORNERS[b"l"]).any() or (lslash > 1).any():
        raise NotHandled
    resolve(lvt, _before(cum[b"vt"], l_lines, lsizes))  # checked like a face's, then dropped
    return assemble(
        path, attributes,
        **{kw.decode(): x for kw, x in numbers.items()},
        face_sizes=sizes,
        face_vertices=resolve(v, _before(cum[b"v"], f_lines, sizes)),
        face_texcoords=resolve(vt, _before(cum[b"vt"], f_lines, sizes)),
        face_normals=resolve(vn, _before(cum[b"vn"], f_lines, sizes)),
        line_sizes=lsizes,
        line_vertices=resolve(lv, _before(cum[b"v"], l_lines, lsizes)),
    )
