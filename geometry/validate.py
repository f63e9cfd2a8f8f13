"""Checks of the arguments a user gives to geometry/: each raises GeometryError naming the argument
and what would be valid (DESIGN, Conventions), so one kind of mistake reads alike everywhere.

Scalars: `integer`, `number`, `positive`, `choice`, and `Range` for the parameters a scene exposes
as sliders. Arrays: `float_array` (conversion) and `all_finite` (the first bad item, by index).
Shape checks stay with each array's owner: what a valid shape is differs per concept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Integral, Real

import numpy as np

from .errors import GeometryError


def _is_int(value) -> bool:
    # bool is an Integral, but True as a level or a count is a mistake, not a 1
    return isinstance(value, Integral) and not isinstance(value, bool)


def _real(value) -> float | None:
    """float(value) for a real number other than a bool (inf past float range), else None."""
    if isinstance(value, bool) or not isinstance(value, Real):
        return None
    try:
        return float(value)
    except OverflowError:  # an int too large for a float
        return math.inf


def integer(value, name: str, lo: int = 0, hi: int | None = None) -> int:
    """`value` as an int if it is an integer in lo..hi (hi None: no upper bound), else GeometryError."""
    if not _is_int(value) or value < lo or (hi is not None and value > hi):
        valid = f"in {lo}..{hi}" if hi is not None else f">= {lo}"
        raise GeometryError(f"{name} must be an integer {valid}, got {value!r}")
    return int(value)


def number(value, name: str) -> float:
    """`value` as a float if it is a finite real number, else GeometryError."""
    v = _real(value)
    if v is None or not math.isfinite(v):
        raise GeometryError(f"{name} must be a finite number, got {value!r}")
    return v


def positive(value, name: str) -> float:
    """`value` as a float if it is a finite real number > 0, else GeometryError."""
    v = _real(value)
    if v is None or not 0.0 < v < math.inf:
        raise GeometryError(f"{name} must be a positive finite number, got {value!r}")
    return v


def choice(value, name: str, choices) -> str:
    """`value` if it is one of the strings `choices`, else GeometryError listing them."""
    if not isinstance(value, str) or value not in choices:
        valid = ", ".join(repr(c) for c in choices)
        raise GeometryError(f"{name} must be one of {valid}, got {value!r}")
    return value


@dataclass(frozen=True)
class Range:
    """Closed interval [lo, hi] of an int or float parameter (the terrain generators' ranges).

    Unlike `integer`, a value of the right type outside the interval gets a message of its
    own, "name = v is out of range: valid is lo..hi".
    """

    lo: float
    hi: float
    integer: bool = False

    def check(self, name: str, value):
        """`value` (as int or float) if it lies in the range, else GeometryError."""
        v = (int(value) if _is_int(value) else None) if self.integer else _real(value)
        if v is None:
            kind = "an integer" if self.integer else "a number"
            raise GeometryError(f"{name} must be {kind} in {self}, got {value!r}")
        if not ((self.integer or math.isfinite(v)) and self.lo <= v <= self.hi):
            raise GeometryError(f"{name} = {value!r} is out of range: valid is {self}")
        return v

    def check_pair(self, name: str, value) -> tuple:
        """Two values in the range, checked as name[0] and name[1]."""
        try:
            a, b = value
        except (TypeError, ValueError):
            raise GeometryError(f"{name} must be a pair of integers in {self}, got {value!r}") from None
        return self.check(f"{name}[0]", a), self.check(f"{name}[1]", b)

    def __str__(self) -> str:
        if self.integer:
            return f"{int(self.lo)}..{int(self.hi)}"
        return f"[{self.lo:g}, {self.hi:g}]"


def float_array(values, name: str, what: str = "an array") -> np.ndarray:
    """`values` as a float64 array, or GeometryError: "`name` must be `what` of numbers"."""
    try:
        return np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"{name} must be {what} of numbers: {exc}") from None


def all_finite(a: np.ndarray, name: str, item_ndim: int = 1) -> np.ndarray:
    """`a` if every value is finite, else GeometryError naming the first item that is not.

    An item is `a`'s last `item_ndim` axes (a point of a (V, 3) array with 1; one value with 0),
    shown as "name[i, j] = item is not finite".
    """
    ok = np.isfinite(a)
    if ok.all():
        return a
    if item_ndim:
        ok = ok.all(axis=tuple(range(-item_ndim, 0)))
    index = tuple(int(k) for k in np.argwhere(~ok)[0])
    item = a[index]
    shown = tuple(item.tolist()) if item_ndim else item
    raise GeometryError(f"{name}[{', '.join(map(str, index))}] = {shown} is not finite")
