"""An SDF tree as plain data: JSON-able dicts for settings files and the panel's tree editor.

A node is {"type": <name>, <field>: <value>, ...}; children are nested dicts ("child", "a", "b")
or a list of them ("children"). Fields left out take the node's default. `from_dict` names the
place in the tree of anything wrong, as a path from the root, e.g. root.children[1].radius,
and says what would be valid there.
"""

from __future__ import annotations

from dataclasses import MISSING, fields

from ..errors import GeometryError
from .sdf import NODE_TYPES, Node, check_field


def to_dict(node: Node) -> dict:
    """The tree as nested dicts of JSON types (lists for vectors and children)."""
    if not isinstance(node, Node):
        raise GeometryError(f"to_dict needs an SDF node, got {type(node).__name__}")
    out = {"type": node.type_name}
    for f in fields(node):
        v = getattr(node, f.name)
        kind = node.kinds[f.name]
        if kind == "node":
            out[f.name] = to_dict(v)
        elif kind == "nodes":
            out[f.name] = [to_dict(c) for c in v]
        elif isinstance(v, tuple):
            out[f.name] = list(v)
        else:
            out[f.name] = v
    return out


def from_dict(d, path: str = "root") -> Node:
    """The node `d` describes, or GeometryError naming the path of the first bad entry."""
    if not isinstance(d, dict):
        raise GeometryError(f"{path} must be a dict with a 'type' key, got {type(d).__name__} {d!r}")
    kind = d.get("type")
    valid_types = ", ".join(sorted(NODE_TYPES))
    if kind is None:
        raise GeometryError(f"{path} has no 'type': valid types are {valid_types}")
    cls = NODE_TYPES.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise GeometryError(f"{path}.type = {kind!r} is unknown: valid types are {valid_types}")
    names = [f.name for f in fields(cls)]
    unknown = sorted(set(d) - set(names) - {"type"})
    if unknown:
        raise GeometryError(f"{path} ({kind}) has unknown key {unknown[0]!r}: valid keys are "
                            f"{', '.join(names)}")
    values = {}
    for f in fields(cls):
        where = f"{path}.{f.name}"
        field_kind = cls.kinds[f.name]
        if f.name not in d:
            if field_kind in ("node", "nodes") or f.default is MISSING:
                raise GeometryError(f"{path} ({kind}) needs {f.name!r}"
                                    + (" (a list of at least 2 nodes)" if field_kind == "nodes" else " (a node)"))
            continue
        raw = d[f.name]
        if field_kind == "node":
            values[f.name] = from_dict(raw, where)
        elif field_kind == "nodes":
            if not isinstance(raw, list) or len(raw) < 2:
                raise GeometryError(f"{where} must be a list of at least 2 nodes, got {raw!r}")
            values[f.name] = tuple(from_dict(c, f"{where}[{i}]") for i, c in enumerate(raw))
        else:
            values[f.name] = check_field(field_kind, raw, where)
    node = object.__new__(cls)  # construct without __post_init__'s class-named messages ...
    for f in fields(cls):
        object.__setattr__(node, f.name, values.get(f.name, f.default))
    node._check(path)  # ... so the constraints between fields name the path too
    return cls(**{f.name: getattr(node, f.name) for f in fields(cls)})
