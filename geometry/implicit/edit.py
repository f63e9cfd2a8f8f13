"""Editing a CSG tree as data (the form of tree.to_dict): the panel's tree editor, without imgui.

A node is addressed by its path from the root, written as from_dict names places in its errors:
"root", "root.children[1]", "root.a.child". Every edit takes a tree dict and a path and returns a
new tree (the input is never changed) and the path to select afterwards; the result is checked
by from_dict, so an edit that would make an invalid tree raises GeometryError naming the path
and what is valid, and the tree given stays as it was.

    rows(tree)                    the nodes depth first: (depth, path, label)
    set_field(tree, path, k, v)   a parameter of one node (radius, half, offset, k, ...)
    wrap(tree, path, op)          the node becomes the first operand of a new operation/transform
    add_child(tree, path, prim)   a primitive appended to an n-ary operation's children
    remove(tree, path)            the node deleted; an operation left with one operand is that operand
    unwrap(tree, path)            a transform or operation replaced by its first operand
    move(tree, path, delta)       reorder among siblings (a difference's a and b swap)
    change_type(tree, path, t)    union <-> intersection <-> smooth ..., one primitive for another
"""

from __future__ import annotations

import copy
import re
from dataclasses import MISSING, fields

from ..errors import GeometryError
from .sdf import NODE_TYPES, PRIMITIVES
from .tree import from_dict

NARY = ("union", "intersection", "smooth_union", "smooth_intersection")
BINARY = ("difference", "smooth_difference")
TRANSFORMS = ("translate", "rotate", "scale")
OPERATIONS = NARY + BINARY + TRANSFORMS

# what a new primitive looks like: sized to sit beside the examples (which span about ±1)
NEW_PRIMITIVE = {
    "sphere": {"radius": 0.5},
    "box": {"half": [0.4, 0.4, 0.4]},
    "round_box": {"half": [0.4, 0.4, 0.4], "radius": 0.1},
    "torus": {"major": 0.5, "minor": 0.15},
    "cylinder": {"radius": 0.25, "half_height": 0.6},
    "capsule": {"a": [0.0, -0.4, 0.0], "b": [0.0, 0.4, 0.0], "radius": 0.2},
    "plane": {"normal": [0.0, 1.0, 0.0], "offset": 0.0},
    "tanglecube": {"scale": 0.5},
}
_STEP = re.compile(r"\.([a-z_]+)(?:\[(\d+)\])?")


def _steps(path: str) -> list[tuple[str, int | None]]:
    """'root.children[1].a' -> [('children', 1), ('a', None)], or GeometryError."""
    if not isinstance(path, str) or not path.startswith("root"):
        raise GeometryError(f"a node path starts with 'root' (e.g. root.children[0]), got {path!r}")
    rest, steps = path[4:], []
    while rest:
        m = _STEP.match(rest)
        if m is None:
            raise GeometryError(f"node path {path!r}: cannot read {rest!r} (steps are .a, .b, .child, .children[i])")
        steps.append((m.group(1), None if m.group(2) is None else int(m.group(2))))
        rest = rest[m.end():]
    return steps


def _join(steps) -> str:
    return "root" + "".join(f".{k}" + (f"[{i}]" if i is not None else "") for k, i in steps)


def node_at(tree: dict, path: str) -> dict:
    """The node dict at `path`, or GeometryError naming the first step that is not there."""
    node = tree
    for n, (key, index) in enumerate(_steps(path)):
        where = _join(_steps(path)[:n + 1])
        value = node.get(key) if isinstance(node, dict) else None
        if index is not None:
            value = value[index] if isinstance(value, list) and index < len(value) else None
        if not isinstance(value, dict):
            raise GeometryError(f"no node at {where} (in {path!r})")
        node = value
    return node


def _replace(tree: dict, path: str, new) -> dict:
    """A deep copy of `tree` with the node at `path` replaced by `new` (a dict or None: deleted
    from its list)."""
    out = copy.deepcopy(tree)
    steps = _steps(path)
    if not steps:
        return copy.deepcopy(new)
    parent = node_at(out, _join(steps[:-1]))
    key, index = steps[-1]
    if index is None:
        parent[key] = copy.deepcopy(new)
    elif new is None:
        del parent[key][index]
    else:
        parent[key][index] = copy.deepcopy(new)
    return out


def _checked(tree: dict) -> dict:
    from_dict(tree)  # raises, naming the path of the first bad entry
    return tree


def _operands(node: dict) -> list[tuple[str, int | None]]:
    """The child slots of a node dict, in order."""
    t = node.get("type")
    if t in NARY:
        return [("children", i) for i in range(len(node.get("children", [])))]
    if t in BINARY:
        return [("a", None), ("b", None)]
    if t in TRANSFORMS:
        return [("child", None)]
    return []


def _label(node: dict) -> str:
    t = node["type"]
    shown = [f"{k}={_short(v)}" for k, v in node.items()
             if k not in ("type", "children", "a", "b", "child")]
    return t + (f"  {', '.join(shown)}" if shown else "")


def _short(v) -> str:
    if isinstance(v, list):
        return "(" + ", ".join(f"{c:g}" for c in v) + ")"
    return f"{v:g}" if isinstance(v, (int, float)) else str(v)


def rows(tree: dict) -> list[tuple[int, str, str, bool]]:
    """(depth, path, label, has_children) for every node, depth first (the panel's rows)."""
    out: list[tuple[int, str, str, bool]] = []

    def visit(node, steps, depth):
        slots = _operands(node)
        out.append((depth, _join(steps), _label(node), bool(slots)))
        for key, index in slots:
            child = node[key] if index is None else node[key][index]
            visit(child, steps + [(key, index)], depth + 1)

    visit(tree, [], 0)
    return out


def fields_of(node: dict) -> list[tuple[str, str, object]]:
    """(name, kind, value) of a node's parameters (its fields other than children), values
    defaulted where the dict leaves them out; kinds as in sdf.check_field."""
    cls = _type(node.get("type"), "node")
    out = []
    for f in fields(cls):
        kind = cls.kinds[f.name]
        if kind in ("node", "nodes"):
            continue
        value = node.get(f.name, f.default if f.default is not MISSING else None)
        out.append((f.name, kind, list(value) if isinstance(value, tuple) else value))
    return out


def _type(name, what: str):
    cls = NODE_TYPES.get(name) if isinstance(name, str) else None
    if cls is None:
        raise GeometryError(f"{what} type {name!r} is unknown: valid types are {', '.join(sorted(NODE_TYPES))}")
    return cls


def new_primitive(kind: str) -> dict:
    """A primitive of `kind` (one of PRIMITIVES) with the editor's starting parameters."""
    if kind not in PRIMITIVES:
        raise GeometryError(f"primitive {kind!r} is unknown: valid primitives are {', '.join(PRIMITIVES)}")
    return {"type": kind, **copy.deepcopy(NEW_PRIMITIVE[kind])}


def set_field(tree: dict, path: str, key: str, value) -> tuple[dict, str]:
    """The node at `path` with parameter `key` set to `value` (lists for vectors)."""
    node = dict(node_at(tree, path))
    names = [name for name, _, _ in fields_of(node)]
    if key not in names:
        raise GeometryError(f"{path} ({node['type']}) has no parameter {key!r}: valid are {', '.join(names) or 'none'}")
    node[key] = list(value) if isinstance(value, tuple) else value
    return _checked(_replace(tree, path, node)), path


def wrap(tree: dict, path: str, operation: str) -> tuple[dict, str]:
    """The node at `path` as the first operand of a new `operation` (one of OPERATIONS), with a
    new sphere as the second operand of a boolean; the new operation is selected."""
    if operation not in OPERATIONS:
        raise GeometryError(f"operation {operation!r} is unknown: valid operations are {', '.join(OPERATIONS)}")
    node = copy.deepcopy(node_at(tree, path))
    if operation in NARY:
        new = {"type": operation, "children": [node, new_primitive("sphere")]}
    elif operation in BINARY:
        new = {"type": operation, "a": node, "b": new_primitive("sphere")}
    else:
        new = {"type": operation, "child": node}
    return _checked(_replace(tree, path, new)), path


def add_child(tree: dict, path: str, primitive: str = "sphere") -> tuple[dict, str]:
    """A new `primitive` appended to the children of the n-ary operation at `path`; selected."""
    node = node_at(tree, path)
    if node.get("type") not in NARY:
        raise GeometryError(f"{path} ({node.get('type')}) takes no more operands: add children to a "
                            f"{', '.join(NARY)}, or wrap the node in one")
    new = copy.deepcopy(node)
    new["children"].append(new_primitive(primitive))
    return _checked(_replace(tree, path, new)), f"{path}.children[{len(new['children']) - 1}]"


def remove(tree: dict, path: str) -> tuple[dict, str]:
    """The tree without the node at `path`. An operation left with one operand becomes that
    operand; a transform whose child goes goes with it. The parent (or what took its place) is
    selected. The root cannot be removed."""
    steps = _steps(path)
    node_at(tree, path)
    if not steps:
        raise GeometryError("the root cannot be removed: a tree needs a node (change its type instead)")
    parent_path = _join(steps[:-1])
    parent = node_at(tree, parent_path)
    key, index = steps[-1]
    if parent["type"] in TRANSFORMS:
        return remove(tree, parent_path)
    if parent["type"] in NARY and len(parent["children"]) > 2:
        return _checked(_replace(tree, path, None)), parent_path
    # a binary operation, or an n-ary one left with one operand: that operand replaces it
    if parent["type"] in BINARY:
        rest = parent["b" if key == "a" else "a"]
    else:
        rest = parent["children"][1 - index]
    return _checked(_replace(tree, parent_path, rest)), parent_path


def unwrap(tree: dict, path: str) -> tuple[dict, str]:
    """The operation or transform at `path` replaced by its first operand (the others dropped)."""
    node = node_at(tree, path)
    slots = _operands(node)
    if not slots:
        raise GeometryError(f"{path} ({node['type']}) is a primitive: only operations and transforms unwrap")
    key, index = slots[0]
    first = node[key] if index is None else node[key][index]
    return _checked(_replace(tree, path, first)), path


def move(tree: dict, path: str, delta: int) -> tuple[dict, str]:
    """The node at `path` moved `delta` places among its siblings (-1 up, +1 down); in a
    difference, a and b swap (the order matters there). The moved node stays selected."""
    steps = _steps(path)
    node_at(tree, path)
    if not steps:
        raise GeometryError("the root has no siblings to move among")
    parent_path = _join(steps[:-1])
    parent = copy.deepcopy(node_at(tree, parent_path))
    key, index = steps[-1]
    if parent["type"] in BINARY:
        parent["a"], parent["b"] = parent["b"], parent["a"]
        return _checked(_replace(tree, parent_path, parent)), f"{parent_path}.{'b' if key == 'a' else 'a'}"
    if parent["type"] not in NARY:
        raise GeometryError(f"{path} is the only child of {parent_path} ({parent['type']}): nothing to move among")
    target = index + delta
    n = len(parent["children"])
    if not 0 <= target < n:
        raise GeometryError(f"{path} cannot move by {delta}: it is child {index} of {n}")
    children = parent["children"]
    children.insert(target, children.pop(index))
    return _checked(_replace(tree, parent_path, parent)), f"{parent_path}.children[{target}]"


def change_type(tree: dict, path: str, new_type: str) -> tuple[dict, str]:
    """The node at `path` as another type of the same shape: an n-ary operation as another
    (union, intersection, smooth_union, smooth_intersection), a difference smooth or not, a
    transform as another transform, a primitive as another primitive (its starting
    parameters). Operands are kept; parameters the new type also has are kept."""
    node = node_at(tree, path)
    old = node["type"]
    for group in (NARY, BINARY, TRANSFORMS, PRIMITIVES):
        if old in group:
            break
    if new_type not in group:
        raise GeometryError(f"{path} ({old}) can change to {', '.join(t for t in group if t != old)}, not {new_type!r}")
    if old in PRIMITIVES:
        new = new_primitive(new_type)
    else:
        names = {f.name for f in fields(NODE_TYPES[new_type])}
        new = {"type": new_type, **{k: copy.deepcopy(v) for k, v in node.items() if k in names}}
    return _checked(_replace(tree, path, new)), path
