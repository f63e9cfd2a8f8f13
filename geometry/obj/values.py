"""The values of OBJ statements and the rules they follow: one parser for every reader tier.

Wavefront OBJ, Appendix B1 of the Advanced Visualizer manual ("Object Files (.obj)"):
vertex data `v x y z [w]`, `vt u [v [w]]`, `vn i j k`; elements `f` and `l`, whose corners
are `v`, `v/vt`, `v//vn` or `v/vt/vn` (`l`: `v` or `v/vt`) with 1-based indices, or negative
ones counting back from the last element defined so far; grouping `g name...` (no name:
the group "default"), `s group_number` (0 or `off`: no smoothing), `o name`; display
attributes `usemtl name` and `mtllib file...`. `v x y z r g b` (per-vertex colours) is a
common extension that is not in the manual.

A rule that fails raises `BadValue` with the reason a user reads. The reference reader adds
the file and line (`ObjError`); the fast tiers, which do not count lines, hand such input
over to it.
"""

from __future__ import annotations

import math
import re

_FLOAT_RE = re.compile(rb"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
INDEX_RE = re.compile(rb"-?[0-9]+\Z")
_NOT_FINITE_RE = re.compile(rb"[+-]?(?:nan|inf|infinity)\Z", re.IGNORECASE)

IGNORED_STATEMENTS = frozenset(
    b"vp p cstype deg bmat step curv curv2 surf parm trim hole scrv sp end con mg lod "
    b"usemap maplib shadow_obj trace_obj ctech stech bevel c_interp d_interp call csh".split()
)
STATEMENTS = "v, vt, vn, f, l, o, g, s, usemtl, mtllib (free-form statements such as vp, curv, surf are ignored)"

# How many numbers each vertex statement takes, and how many corners an element needs.
ARITY = {b"v": (3, 4, 6), b"vt": (1, 2, 3), b"vn": (3,)}
_ARITY_RULE = {b"v": "'v' needs x y z, x y z w or x y z r g b", b"vt": "'vt' needs u, u v or u v w",
               b"vn": "'vn' needs x y z"}
MIN_CORNERS = {b"f": 3, b"l": 2}
_MAX_SMOOTHING = 2**62  # keeps every smoothing group an int64


class BadValue(Exception):
    """A statement value that breaks a rule; `.reason` says what would be valid."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


def show(token: bytes) -> str:
    """A token as an error message quotes it (at most 40 bytes)."""
    text = token[:40].decode("utf-8", "replace")
    return repr(text + ("..." if len(token) > 40 else ""))


def name(tokens) -> str:
    """The name an `o` / `g` / `usemtl` line gives: its arguments, space-joined."""
    return b" ".join(tokens).decode("utf-8", "replace")


def coordinates(kw: bytes, tokens) -> list:
    """The numbers of a v / vt / vn line: finite decimals, as many as ARITY allows."""
    k = kw.decode()
    out = []
    for t in tokens:
        if not _FLOAT_RE.match(t):
            if _NOT_FINITE_RE.match(t):
                raise BadValue(f"'{k}' coordinate {show(t)} is not finite; coordinates must be finite numbers")
            raise BadValue(f"unparsable number {show(t)} in '{k}' (expected a decimal like 1.5, -2e-3)")
        x = float(t)  # correctly rounded, like numpy's parser in the fast tiers
        if not math.isfinite(x):
            raise BadValue(f"'{k}' coordinate {show(t)} overflows to infinity; coordinates must be finite")
        out.append(x)
    if len(out) not in ARITY[kw]:
        raise BadValue(f"{_ARITY_RULE[kw]}; got {len(out)} numbers")
    return out


def corner_count(kw: bytes, n: int) -> None:
    """An `f` needs 3 corners, an `l` 2."""
    if n < MIN_CORNERS[kw]:
        raise BadValue(f"face has {n} vertices; a face needs at least 3" if kw == b"f" else
                       f"line has {n} vertices; an 'l' needs at least 2")


def index(token: bytes, what: str, kw: str, count: int) -> int:
    """The 0-based index of a corner field, given `count` elements defined before its line."""
    if not INDEX_RE.match(token):
        raise BadValue(f"bad {what} index {show(token)} in '{kw}': expected a non-zero integer")
    i = int(token)
    if i == 0:
        raise BadValue(f"{what} index 0 in '{kw}': OBJ indices start at 1 (or -1 for the last one)")
    j = i - 1 if i > 0 else count + i
    if not 0 <= j < count:
        plural = "vertices" if what == "vertex" else what + "s"
        raise BadValue(
            f"{what} index {i} in '{kw}' is out of range: {count} {plural} are defined before this "
            f"line (valid: 1..{count} or -1..-{count})" if count else
            f"{what} index {i} in '{kw}' refers to a {what}, but none is defined before this line"
        )
    return j


def corner(kw: bytes, token: bytes, nv: int, nt: int, nn: int) -> tuple:
    """(v, vt, vn) 0-based of an `f` or `l` corner, -1 where a field is absent."""
    k = kw.decode()
    parts = token.split(b"/")
    if kw == b"l" and len(parts) > 2:
        raise BadValue(f"bad corner {show(token)} in 'l': expected v or v/vt")
    if len(parts) > 3 or parts[0] == b"" or (len(parts) >= 2 and parts[-1] == b""):
        raise BadValue(f"bad corner {show(token)} in '{k}': expected v, v/vt, v//vn or v/vt/vn")
    v = index(parts[0], "vertex", k, nv)
    t = index(parts[1], "texture coordinate", k, nt) if len(parts) >= 2 and parts[1] else -1
    n = index(parts[2], "normal", k, nn) if len(parts) == 3 else -1
    return v, t, n


def smoothing(args) -> int:
    """The group an `s` line sets: an integer, `on` (1) or `off` (0)."""
    if len(args) != 1:
        raise BadValue("'s' needs one smoothing group: an integer, 'on' or 'off'")
    a = args[0].lower()
    if a in (b"off", b"on"):
        return int(a == b"on")
    if INDEX_RE.match(a) and abs(int(a)) < _MAX_SMOOTHING:
        return int(a)
    raise BadValue(f"bad smoothing group {show(args[0])}: expected an integer, 'on' or 'off'")


def attribute(kw: bytes, args):
    """The value a `g`, `o`, `usemtl` (a name) or `s` line (a smoothing group) sets."""
    if kw == b"s":
        return smoothing(args)
    return name(args) or ("default" if kw == b"g" else "")
