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
over to it. Hostile input stays cheap and its message short: a statement's field count is
checked before any of its numbers is parsed, an integer is never given to int() whole (which
refuses more than 4,300 digits), and a token is quoted by its first 40 characters at most.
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
_MAX_DIGITS = 19  # an integer with more significant digits is past int64, so past any index
_SHOWN = 40  # characters of a token an error message quotes


class BadValue(Exception):
    """A statement value that breaks a rule; `.reason` says what would be valid."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


def clip(token: bytes, limit: int = _SHOWN) -> str:
    """The start of a token as a message shows it: at most `limit` characters, control bytes
    escaped as repr() writes them, "..." where it was cut."""
    out, cut = [], len(token) > limit
    for ch in token[:limit].decode("utf-8", "replace"):
        piece = repr(ch)[1:-1]
        if limit < len(piece):
            cut = True
            break
        out.append(piece)
        limit -= len(piece)
    return "".join(out) + ("..." if cut else "")


def show(token: bytes) -> str:
    """A token as an error message quotes it (see `clip`)."""
    return f"'{clip(token)}'"


def name(tokens) -> str:
    """The name an `o` / `g` / `usemtl` line gives: its arguments, space-joined."""
    return b" ".join(tokens).decode("utf-8", "replace")


def coordinates(kw: bytes, tokens) -> list:
    """The numbers of a v / vt / vn line: finite decimals, as many as ARITY allows."""
    k = kw.decode()
    if len(tokens) not in ARITY[kw]:  # before any number is parsed: a line may hold millions
        raise BadValue(f"{_ARITY_RULE[kw]}; got {len(tokens)} numbers")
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
    return out


def corner_count(kw: bytes, n: int) -> None:
    """An `f` needs 3 corners, an `l` 2."""
    if n < MIN_CORNERS[kw]:
        raise BadValue(f"face has {n} vertices; a face needs at least 3" if kw == b"f" else
                       f"line has {n} vertices; an 'l' needs at least 2")


def integer(token: bytes) -> int | None:
    """The value of an INDEX_RE token, or None when it has more than _MAX_DIGITS significant
    digits. Leading zeros do not count, as in numpy's parser in the fast tiers."""
    digits = token.lstrip(b"-").lstrip(b"0")
    if len(digits) > _MAX_DIGITS:
        return None
    return -int(digits) if token.startswith(b"-") and digits else int(digits or b"0")


def _shown_index(token: bytes, value: int | None) -> str:
    """An index as a message shows it: its value, or for one too long its first 20 digits."""
    if value is not None:
        return str(value)
    sign, digits = "-" * token.startswith(b"-"), token.lstrip(b"-").lstrip(b"0")
    cut = f"... ({len(digits)} digits)" if len(digits) > 20 else ""
    return f"{sign}{digits[:20].decode()}{cut}"


def index(token: bytes, what: str, kw: str, count: int) -> int:
    """The 0-based index of a corner field, given `count` elements defined before its line."""
    if not INDEX_RE.match(token):
        raise BadValue(f"bad {what} index {show(token)} in '{kw}': expected a non-zero integer")
    i = integer(token)
    if i == 0:
        raise BadValue(f"{what} index 0 in '{kw}': OBJ indices start at 1 (or -1 for the last one)")
    j = -1 if i is None else i - 1 if i > 0 else count + i  # None: past int64, out of range
    if not 0 <= j < count:
        shown = _shown_index(token, i)
        plural = "vertices" if what == "vertex" else what + "s"
        raise BadValue(
            f"{what} index {shown} in '{kw}' is out of range: {count} {plural} are defined before "
            f"this line (valid: 1..{count} or -1..-{count})" if count else
            f"{what} index {shown} in '{kw}' refers to a {what}, but none is defined before this line"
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
    group = integer(a) if INDEX_RE.match(a) else None
    if group is not None and abs(group) < _MAX_SMOOTHING:
        return group
    raise BadValue(f"bad smoothing group {show(args[0])}: expected an integer, 'on' or 'off'")


def attribute(kw: bytes, args):
    """The value a `g`, `o`, `usemtl` (a name) or `s` line (a smoothing group) sets."""
    if kw == b"s":
        return smoothing(args)
    return name(args) or ("default" if kw == b"g" else "")
