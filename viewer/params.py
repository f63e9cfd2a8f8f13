"""Parameter declarations: one typed dataclass per scene (and for display, camera, render).

Each field is declared with `param(...)`: default, range, step, choices, one-line help. That one
declaration drives the panel widgets, `--set section.key=value`, JSON settings files, validation
and the golden-image test cases.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import re
import reprlib
import sys
import typing
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Callable

from viewer.errors import SettingsError

Color = tuple[float, float, float]
"""An RGB color with channels in [0, 1]; written as "#rrggbb" or "r,g,b" on the command line."""

Numbers = tuple[float, ...]
"""A list of numbers, each in [min, max]; "a,b,c" on the command line (e.g. per-point weights)."""

Points2D = tuple[tuple[float, float], ...]
"""A list of 2D points, coordinates in [min, max]; "x,y; x,y; ..." on the command line."""

_TRUE = {"true", "1", "yes", "on"}
_FALSE = {"false", "0", "no", "off"}
# Numbers as people type them: ASCII digits only, so no "1_0" (Python's 10) and no "٦٤" (its 64)
_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_HEX = re.compile(r"#[0-9a-fA-F]{6}")


@dataclass(frozen=True)
class Not:
    """In `visible_when`: the parameter applies while the key has none of these values (e.g. an
    up axis for OBJ files, not for the built-in meshes that know theirs)."""

    values: tuple

    def __init__(self, *values):
        object.__setattr__(self, "values", tuple(values))


def param(default, *, min=None, max=None, step=None, choices=None, length=None, path=False, names=None,
          help: str = "", label: str | None = None, visible_when: dict[str, Any] | None = None):
    """A dataclass field carrying the metadata the panel, CLI and validation need.

    `length` = (shortest, longest) for list types (Numbers, Points2D). `path=True`: a file path,
    which a settings file gives relative to its own folder; `names` are the plain names it takes
    besides paths (built-in meshes), never read as paths. `label`: the words the panel shows
    (default: the key with spaces for underscores). `visible_when` = {key: value or tuple of
    values, or Not(values)} over the same section: the parameter applies (and the panel shows it)
    only then."""
    meta = {"min": min, "max": max, "step": step, "choices": tuple(choices) if choices else None,
            "length": length, "path": path, "names": tuple(names) if names else None, "help": help,
            "label": label, "visible_when": dict(visible_when) if visible_when else None}
    if isinstance(default, (list, tuple)):
        default = tuple(tuple(v) if isinstance(v, (list, tuple)) else v for v in default)
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class ParamSpec:
    name: str
    type: type
    default: Any
    min: float | None
    max: float | None
    step: float | None
    choices: tuple | None
    help: str
    length: tuple[int, int] | None = None
    path: bool = False
    names: tuple[str, ...] | None = None
    label: str = ""
    visible_when: dict[str, Any] | None = field(default=None, hash=False, compare=False)

    @property
    def is_list(self) -> bool:
        return self.type == Numbers or self.type == Points2D

    def applies(self, obj: Any) -> bool:
        """Whether this parameter does anything given the other values of its section `obj`."""
        for key, wanted in (self.visible_when or {}).items():
            value = getattr(obj, key)
            if isinstance(wanted, Not):
                if value in wanted.values:
                    return False
            elif value not in (wanted if isinstance(wanted, tuple) else (wanted,)):
                return False
        return True

    def is_path(self, value: Any) -> bool:
        """Whether `value` of this parameter names a file (not a built-in name, not empty)."""
        return self.path and isinstance(value, str) and value != "" and value not in (self.names or ())

    def describe_valid(self) -> str:
        if self.is_list:
            lo, hi = self.length or (0, 10**6)
            what = "numbers" if self.type == Numbers else 'points "x,y; x,y; ..."'
            return f"{lo} to {hi} {what} with values in [{_fmt(self.min)}, {_fmt(self.max)}]"
        if self.choices:
            return "one of " + ", ".join(map(str, self.choices))
        if self.type is bool:
            return "true or false"
        if self.type == Color:
            return 'a color "#rrggbb" or "r,g,b" with channels in [0, 1]'
        if self.path:
            return (f"one of {', '.join(self.names)} or " if self.names else "") + "the path of a file"
        if self.type is str:
            return "text"
        kind = "an integer" if self.type is int else "a number"
        if self.min is not None and self.max is not None:
            return f"{kind} in [{_fmt(self.min)}, {_fmt(self.max)}]"
        return kind

    def parse(self, text: str, where: str) -> Any:
        """Convert command-line text to this parameter's type, then validate."""
        t = text.strip()
        if t in ('""', "''") and (self.type is str or self.is_list):
            t = ""  # empty, as `tessera scenes` shows it, typed with its quotes kept
        try:
            if self.type is bool:
                low = t.lower()
                if low not in _TRUE | _FALSE:
                    raise ValueError
                value: Any = low in _TRUE
            elif self.type is int:
                value = _integer(t)
            elif self.type is float:
                value = _number(t)
            elif self.type == Color:
                value = _parse_color(t)
            elif self.type == Numbers:
                value = tuple(_number(p) for p in self._items(t, ",")) if t else ()
            elif self.type == Points2D:
                value = tuple(tuple(_number(c) for c in p.split(",")) for p in self._items(t, ";") if p.strip())
            else:
                value = t
        except ValueError:  # also Python's refusal of integers over 4300 digits
            raise SettingsError(f"{where}: {shown(text)} is not valid; expected {self.describe_valid()}") from None
        try:
            return self.check(value, where)
        except SettingsError:
            if isinstance(value, str):  # the text itself (a path's own message stays)
                raise
            # the text as typed, not the Python value it was parsed into
            raise SettingsError(f"{where}: {shown(text)} is not valid; expected {self.describe_valid()}") from None

    def _items(self, text: str, sep: str) -> list[str]:
        """`text` split at `sep`, refused before splitting when it has more items than allowed."""
        if text.count(sep) > (self.length or (0, 10**6))[1]:
            raise ValueError(text)
        return text.split(sep)

    def check(self, value: Any, where: str) -> Any:
        """Validate an already-typed value (from JSON or the panel); returns it normalised."""
        given = value

        def bad() -> SettingsError:  # built only when raised: a huge value's repr is never made
            return SettingsError(f"{where}: {shown(given)} is not valid; expected {self.describe_valid()}")

        if self.type is bool:
            if not isinstance(value, bool):
                raise bad()
        elif self.type is int:
            if isinstance(value, bool) or not isinstance(value, int):
                if isinstance(value, float) and value.is_integer():
                    value = int(value)
                else:
                    raise bad()
        elif self.type is float:
            if not _finite(value):
                raise bad()
            value = float(value)
        elif self.type == Color:
            if not isinstance(value, (list, tuple)) or len(value) != 3:
                raise bad()
            if not all(isinstance(c, (int, float)) and not isinstance(c, bool) and 0 <= c <= 1 for c in value):
                raise bad()
            value = tuple(float(c) for c in value)
        elif self.is_list:
            return self._check_list(value, bad)
        elif not isinstance(value, str):
            raise bad()
        elif self.path and "\0" in value:
            raise SettingsError(f"{where}: {shown(value)} is not a valid path (it contains a NUL character)")
        if self.choices and value not in self.choices:
            raise bad()
        if self.min is not None and value < self.min or self.max is not None and value > self.max:
            raise bad()
        return value

    def _check_list(self, value: Any, bad: Callable[[], SettingsError]) -> tuple:
        if not isinstance(value, (list, tuple)):
            raise bad()
        lo, hi = self.length or (0, 10**6)
        if not lo <= len(value) <= hi:
            raise bad()
        width = 1 if self.type == Numbers else 2
        items = [v if width > 1 else (v,) for v in value]
        for item in items:
            if not isinstance(item, (list, tuple)) or len(item) != width:
                raise bad()
            for c in item:
                if not _finite(c):
                    raise bad()
                if self.min is not None and c < self.min or self.max is not None and c > self.max:
                    raise bad()
        if width == 1:
            return tuple(float(c) for c in value)
        return tuple((float(x), float(y)) for x, y in value)


def _fmt(x: float) -> str:
    """A bound as people type it: integers whole (2147483647, not 2.14748e+09), floats short."""
    if isinstance(x, int) and not isinstance(x, bool):
        return str(x)
    return f"{x:g}"


def _finite(x: Any) -> bool:
    """A number that is a finite float, or an int a float can hold (math.isfinite overflows on more)."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return False
    return math.isfinite(x) if isinstance(x, float) else abs(x) <= sys.float_info.max


def _integer(text: str) -> int:
    text = text.strip()
    if not _INT.fullmatch(text):
        raise ValueError(text)
    return int(text)  # a ValueError over 4300 digits, as Python refuses them


def _number(text: str) -> float:
    text = text.strip()
    if not _FLOAT.fullmatch(text):
        raise ValueError(text)
    return float(text)


def _parse_color(text: str) -> Color:
    if _HEX.fullmatch(text):
        return tuple(int(text[i : i + 2], 16) / 255.0 for i in (1, 3, 5))  # type: ignore[return-value]
    parts = text.split(",")
    if len(parts) != 3:
        raise ValueError(text)
    return tuple(_number(p) for p in parts)  # type: ignore[return-value]


class _Short(reprlib.Repr):
    def __init__(self) -> None:
        super().__init__()
        self.maxlevel, self.maxstring, self.maxother, self.maxdict = 3, 24, 40, 4
        self.maxlist = self.maxtuple = self.maxset = self.maxfrozenset = 6

    def repr_int(self, x: int, level: int) -> str:
        if abs(x) < 10**40:
            return repr(x)
        return f"an integer of {_digits(x)} digits"  # repr() refuses over 4300 digits


_SHORT = _Short()
SHOWN_VALUE, SHOWN_PATH = 48, 80


def shown(value: Any) -> str:
    """A value (or a path) as an error message shows it: the start of its repr, with its length
    when that is cut, at most ~48 characters (80 for paths, which keep their end: the file name).
    Every SettingsError shows what the user gave through this, so no error line is long, and a
    huge value's whole repr is never built."""
    if isinstance(value, os.PathLike):
        text = os.fsdecode(os.fspath(value))
        if len(text) > SHOWN_PATH:
            text = text[:30] + "..." + text[-(SHOWN_PATH - 33):]
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)  # a NUL, a newline
        return text if len(text) <= 2 * SHOWN_PATH else text[:SHOWN_PATH] + "..."
    text = _SHORT.repr(value)
    count = ""
    if isinstance(value, str) and len(value) > _SHORT.maxstring:
        count = f" ({len(value)} characters)"
    elif isinstance(value, (list, tuple, dict)) and len(value) > _SHORT.maxlist:
        count = f" ({len(value)} items)"
    if len(text) + len(count) > SHOWN_VALUE:
        text = text[: SHOWN_VALUE - len(count) - 3] + "..."
    return text + count


def listed(names: list[str], given: Any = "", width: int = 100) -> str:
    """Valid names for an error message: all of them, or where that is long the ones closest to
    `given` first, cut, with the count (an error line stays short; `tessera scenes` has them all)."""
    if len(", ".join(names)) <= width:
        return ", ".join(names)
    close = difflib.get_close_matches(str(given)[:64], names, n=3, cutoff=0.5) if isinstance(given, str) else []
    out: list[str] = []
    for name in [*close, *(n for n in names if n not in close)]:
        if len(", ".join([*out, name])) > width - 40:
            break
        out.append(name)
    return f"{', '.join(out)}, ... ({len(names)} in all; `tessera scenes` lists them)"


def _digits(x: int) -> int:
    x, k = abs(x), max(1, int(abs(x).bit_length() * math.log10(2)))
    while 10**k <= x:
        k += 1
    while k > 1 and 10 ** (k - 1) > x:
        k -= 1
    return k


@lru_cache(maxsize=None)
def specs(cls: type) -> tuple[ParamSpec, ...]:
    """The parameter specs of a parameter dataclass, in declaration order."""
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
        m = f.metadata
        out.append(ParamSpec(f.name, hints[f.name], default, m.get("min"), m.get("max"), m.get("step"),
                             m.get("choices"), m.get("help", ""), m.get("length"), m.get("path", False),
                             m.get("names"), m.get("label") or f.name.replace("_", " "),
                             m.get("visible_when")))
    return tuple(out)


def spec_of(cls: type, key: str, section: str) -> ParamSpec:
    for s in specs(cls):
        if s.name == key:
            return s
    names = [s.name for s in specs(cls)]
    raise SettingsError(f"unknown key {section}.{shown(key)}; {did_you_mean(key, names, section + '.')}"
                        f"valid keys: {listed(names, key)}")


def did_you_mean(given: Any, names: list[str], prefix: str = "") -> str:
    """"did you mean X? " for the name closest to a mistyped one, or "" when none is close."""
    if not isinstance(given, str):
        return ""
    close = difflib.get_close_matches(given[:64], names, n=1, cutoff=0.6)
    return f"did you mean {prefix}{close[0]}? " if close else ""


def _jsonable(v):
    return [_jsonable(x) for x in v] if isinstance(v, tuple) else v


def to_dict(obj) -> dict[str, Any]:
    return {s.name: _jsonable(getattr(obj, s.name)) for s in specs(type(obj))}


def from_dict(cls: type, data: dict[str, Any], section: str, source: str = ""):
    """Build a parameter object from a (partial) dict, validating every key; missing keys keep defaults."""
    prefix = f"{source}: " if source else ""
    if not isinstance(data, dict):
        raise SettingsError(f"{prefix}section {section!r} must be an object of key: value pairs")
    values = {}
    for key, value in data.items():
        try:
            s = spec_of(cls, key, section)
            values[key] = s.check(value, f"{section}.{key}")
        except SettingsError as exc:
            raise SettingsError(prefix + str(exc)) from None
    return cls(**values)
