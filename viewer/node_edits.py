"""Edits of a scene graph's local transforms, as one text setting (`scenegraph.edits`), so that an
edited scene is a settings file like any other: `tessera render --settings` redraws it, and the
window's undo-free editing never loses an edit when another node is selected.

The text is entries separated by ";", each a node (path or unique name), a colon, and any of
t=x,y,z (translation), r=x,y,z (rotation, degrees about the parent's x, then y, then z axis) and
s=k or s=x,y,z (scale), e.g. "lampArm: r=0,0,30; WORLD/table1Trans: t=0.5,0,0". The values
are the node's local translation, rotation and scale themselves, not offsets: what the panel's
sliders show is what the text says.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geometry.scene_graph.transform import Transform, matrix_quaternion, quaternion_matrix
from viewer.errors import SettingsError

KEY = "scenegraph.edits"
_PARTS = {"t": 3, "r": 3, "s": 3}


@dataclass(frozen=True)
class NodeEdit:
    node: str  # as written: a path or a unique name
    translation: tuple[float, float, float] | None = None
    rotation: tuple[float, float, float] | None = None  # XYZ Euler angles, degrees
    scale: tuple[float, float, float] | None = None

    def text(self) -> str:
        parts = []
        for key, value in (("t", self.translation), ("r", self.rotation), ("s", self.scale)):
            if value is None:
                continue
            if key == "s" and value[0] == value[1] == value[2]:
                parts.append(f"s={_num(value[0])}")
            else:
                parts.append(f"{key}=" + ",".join(_num(v) for v in value))
        return f"{self.node}: " + " ".join(parts)


def _num(v: float) -> str:
    return "0" if abs(v) < 1e-9 else f"{v:.6g}"  # a gizmo's rounding noise (1e-8 degrees) is 0


def parse_edits(text: str) -> list[NodeEdit]:
    """The entries of `text`; SettingsError naming the entry and what is valid."""
    out: list[NodeEdit] = []
    for k, entry in enumerate(e.strip() for e in text.split(";")):
        if not entry:
            continue
        where = f"{KEY} entry {k + 1} ({entry!r})"
        node, colon, rest = entry.partition(":")
        if not colon or not node.strip():
            raise SettingsError(f"{where}: write 'node: t=x,y,z r=x,y,z s=k' (a node path or name, a colon, "
                                "then any of t=, r=, s=)")
        values: dict[str, tuple[float, float, float]] = {}
        for item in rest.split():
            key, eq, numbers = item.partition("=")
            if not eq or key not in _PARTS:
                raise SettingsError(f"{where}: {item!r} is not t=x,y,z, r=x,y,z (degrees) or s=k / s=x,y,z")
            try:
                nums = tuple(float(x) for x in numbers.split(","))
            except ValueError:
                raise SettingsError(f"{where}: {item!r}: the values must be numbers separated by commas") from None
            if key == "s" and len(nums) == 1:
                nums = nums * 3
            if len(nums) != 3 or not all(math.isfinite(x) for x in nums):
                raise SettingsError(f"{where}: {item!r} takes three finite numbers" +
                                    (" (or one, for a uniform scale)" if key == "s" else ""))
            if key == "s" and any(x == 0 for x in nums):
                raise SettingsError(f"{where}: {item!r}: a scale of 0 flattens the node; use a non-zero scale")
            if key in values:
                raise SettingsError(f"{where}: {key}= is given twice")
            values[key] = nums  # type: ignore[assignment]
        out.append(NodeEdit(node.strip(), values.get("t"), values.get("r"), values.get("s")))
    return out


def format_edits(edits: list[NodeEdit]) -> str:
    return "; ".join(e.text() for e in edits)


def set_edit(text: str, node: str, translation=None, rotation=None, scale=None) -> str:
    """`text` with the entry of `node` replaced by one with these values (the panel's sliders)."""
    edits = [e for e in parse_edits(text) if e.node != node]
    edits.append(NodeEdit(node, _tuple(translation), _tuple(rotation), _tuple(scale)))
    return format_edits(edits)


def _tuple(v):
    return None if v is None else tuple(float(x) for x in v)


def euler_quaternion(degrees) -> np.ndarray:
    """The unit quaternion (x, y, z, w) of a rotation about x, then y, then z (fixed axes):
    R = Rz Ry Rx, through the scene graph's own conversions (geometry/scene_graph/transform.py)."""
    rx, ry, rz = (Transform.from_axis_angle(axis, float(a)).to_matrix()[:3, :3] for axis, a in zip(np.eye(3), degrees))
    return np.array(matrix_quaternion(rz @ ry @ rx))


def quaternion_euler(q) -> tuple[float, float, float]:
    """XYZ fixed-axis Euler angles (degrees) of the unit quaternion q = (x, y, z, w): the inverse
    of euler_quaternion away from gimbal lock (y = ±90°). With R = Rz Ry Rx, R[2, 0] = −sin y,
    R[2, 1] / R[2, 2] = tan x and R[1, 0] / R[0, 0] = tan z."""
    r = quaternion_matrix(q)
    rx = math.atan2(r[2, 1], r[2, 2])
    ry = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    rz = math.atan2(r[1, 0], r[0, 0])
    return tuple(math.degrees(a) for a in (rx, ry, rz))  # type: ignore[return-value]
