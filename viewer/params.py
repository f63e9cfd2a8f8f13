"""Parameter declarations: one typed dataclass per scene (and for display, camera, render).

Each field is declared with `param(...)`: default, range, step, choices, one-line help. That one
declaration drives the panel widgets, `--set section.key=value`, JSON settings files, validation
and the golden-image test cases.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from viewer.errors import SettingsError

Color = tuple[float, float, float]
"""An RGB color with channels in [0, 1]; written as "#rrggbb" or "r,g,b" on the command line."""

Numbers = tuple[float, ...]
"""A list of numbers, each in [min, max]; "a,b,c" on the command line (e.g. per-point weights)."""

Points2D = tuple[tuple[float, float], ...]
"""A list of 2D points, coordinates in [min, max]; "x,y; x,y; ..." on the command line."""

_TRUE = {"true", "1", "yes", "on"}
_FALSE = {"false", "0", "no", "off"}


def param(default, *, min=None, max=None, step=None, choices=None, length=None, help: str = ""):
    """A dataclass field carrying the metadata the panel, CLI and validation need.

    `length` = (shortest, longest) for list types (Numbers, Points2D)."""
    meta = {"min": min, "max": max, "step": step, "choices": tuple(choices) if choices else None,
            "length": length, "help": help}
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

    @property
    def is_list(self) -> bool:
        return self.type == Numbers or self.type == Points2D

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
        kind = "an integer" if self.type is int else "a number"
        if self.min is not None and self.max is not None:
            return f"{kind} in [{_fmt(self.min)}, {_fmt(self.max)}]"
        return kind

    def parse(self, text: str, where: str) -> Any:
        """Convert command-line text to this parameter's type, then validate."""
        t = text.strip()
        try:
            if self.type is bool:
                low = t.lower()
                if low not in _TRUE | _FALSE:
                    raise ValueError
                value: Any = low in _TRUE
            elif self.type is int:
                value = int(t)
            elif self.type is float:
                value = float(t)
            elif self.type == Color:
                value = _parse_color(t)
            elif self.type == Numbers:
                value = tuple(float(p) for p in t.split(",")) if t else ()
            elif self.type == Points2D:
                value = tuple(tuple(float(c) for c in p.split(",")) for p in t.split(";") if p.strip())
            else:
                value = t
        except ValueError:
            raise SettingsError(f"{where}: {text!r} is not valid; expected {self.describe_valid()}") from None
        return self.check(value, where)

    def check(self, value: Any, where: str) -> Any:
        """Validate an already-typed value (from JSON or the panel); returns it normalised."""
        bad = SettingsError(f"{where}: {value!r} is not valid; expected {self.describe_valid()}")
        if self.type is bool:
            if not isinstance(value, bool):
                raise bad
        elif self.type is int:
            if isinstance(value, bool) or not isinstance(value, int):
                if isinstance(value, float) and value.is_integer():
                    value = int(value)
                else:
                    raise bad
        elif self.type is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise bad
            value = float(value)
        elif self.type == Color:
            if not isinstance(value, (list, tuple)) or len(value) != 3:
                raise bad
            if not all(isinstance(c, (int, float)) and not isinstance(c, bool) and 0 <= c <= 1 for c in value):
                raise bad
            value = tuple(float(c) for c in value)
        elif self.is_list:
            return self._check_list(value, bad)
        elif not isinstance(value, str):
            raise bad
        if self.choices and value not in self.choices:
            raise bad
        if self.min is not None and value < self.min or self.max is not None and value > self.max:
            raise bad
        return value

    def _check_list(self, value: Any, bad: SettingsError) -> tuple:
        if not isinstance(value, (list, tuple)):
            raise bad
        lo, hi = self.length or (0, 10**6)
        if not lo <= len(value) <= hi:
            raise bad
        width = 1 if self.type == Numbers else 2
        items = [v if width > 1 else (v,) for v in value]
        for item in items:
            if not isinstance(item, (list, tuple)) or len(item) != width:
                raise bad
            for c in item:
                if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
                    raise bad
                if self.min is not None and c < self.min or self.max is not None and c > self.max:
                    raise bad
        if width == 1:
            return tuple(float(c) for c in value)
        return tuple((float(x), float(y)) for x, y in value)


def _fmt(x: float) -> str:
    return f"{x:g}"


def _parse_color(text: str) -> Color:
    if text.startswith("#") and len(text) == 7:
        return tuple(int(text[i : i + 2], 16) / 255.0 for i in (1, 3, 5))  # type: ignore[return-value]
    parts = text.split(",")
    if len(parts) != 3:
        raise ValueError(text)
    return tuple(float(p) for p in parts)  # type: ignore[return-value]


@lru_cache(maxsize=None)
def specs(cls: type) -> tuple[ParamSpec, ...]:
    """The parameter specs of a parameter dataclass, in declaration order."""
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
        m = f.metadata
        out.append(ParamSpec(f.name, hints[f.name], default, m.get("min"), m.get("max"), m.get("step"),
                             m.get("choices"), m.get("help", ""), m.get("length")))
    return tuple(out)


def spec_of(cls: type, key: str, section: str) -> ParamSpec:
    for s in specs(cls):
        if s.name == key:
            return s
    valid = ", ".join(s.name for s in specs(cls))
    raise SettingsError(f"unknown key {section}.{key!r}; valid keys of {section!r}: {valid}")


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
