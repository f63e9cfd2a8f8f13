"""The tree editor's edits (geometry/implicit/edit.py): each edit does to f what its operation
says (checked by evaluating the edited tree against the formula on the old tree's values), never
changes its input, and refuses what would make a bad tree with the path and the valid values."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.implicit import EXAMPLES, evaluate, example, from_dict, to_dict
from geometry.implicit.edit import (BINARY, NARY, OPERATIONS, TRANSFORMS, add_child, change_type, fields_of, move,
                                    new_primitive, node_at, remove, rows, set_field, unwrap, wrap)
from geometry.implicit.sdf import PRIMITIVES

RNG = np.random.default_rng(3)
P = RNG.uniform(-1.6, 1.6, size=(4000, 3))


def f(tree) -> np.ndarray:
    return evaluate(from_dict(tree), P)


def csg() -> dict:
    return to_dict(example("csg-classic"))


def sphere_f(r=0.5) -> np.ndarray:
    return np.linalg.norm(P, axis=1) - r


def test_rows_list_every_node_depth_first_with_paths_that_resolve():
    tree = csg()
    got = rows(tree)
    assert [(d, p) for d, p, _, _ in got] == [
        (0, "root"), (1, "root.a"), (2, "root.a.children[0]"), (2, "root.a.children[1]"), (1, "root.b"),
        (2, "root.b.children[0]"), (2, "root.b.children[1]"), (2, "root.b.children[2]")]
    for _, path, label, has_children in got:
        node = node_at(tree, path)
        assert label.split()[0] == node["type"]
        assert has_children == (node["type"] in OPERATIONS)
    assert "radius=1.3" in got[3][2] and "axis=x" in got[5][2]


@pytest.mark.parametrize("path, words", [("root.c", "no node at root.c"), ("root.a.children[5]", "children\\[5\\]"),
                                         ("a.b", "starts with 'root'"), ("root..a", "cannot read")])
def test_bad_paths_are_named(path, words):
    with pytest.raises(GeometryError, match=words):
        node_at(csg(), path)


def test_set_field_changes_that_parameter_only():
    tree = csg()
    before = copy.deepcopy(tree)
    new, sel = set_field(tree, "root.a.children[1]", "radius", 1.1)
    assert tree == before  # the input is not changed
    assert sel == "root.a.children[1]"
    expect = to_dict(example("csg-classic", sphere=1.1))
    assert np.array_equal(f(new), f(expect))
    vec, _ = set_field(tree, "root.a.children[0]", "half", (0.8, 1.0, 1.0))
    assert node_at(vec, "root.a.children[0]")["half"] == [0.8, 1.0, 1.0]


@pytest.mark.parametrize("path, key, value, words", [
    ("root.a.children[1]", "radius", -1.0, r"root\.a\.children\[1\]\.radius must be"),
    ("root.a.children[1]", "size", 1.0, "has no parameter 'size': valid are radius"),
    ("root.b.children[0]", "axis", "w", r"root\.b\.children\[0\]\.axis must be one of 'x', 'y', 'z'"),
    ("root.a.children[0]", "half", [1.0, 2.0], r"half must be a list of 3 numbers"),
])
def test_set_field_refuses_bad_values_naming_the_path(path, key, value, words):
    tree = csg()
    with pytest.raises(GeometryError, match=words):
        set_field(tree, path, key, value)
    assert tree == csg()


def test_constraints_between_fields_name_the_path():
    tree = {"type": "union", "children": [{"type": "round_box", "half": [0.4, 0.4, 0.4], "radius": 0.1},
                                          new_primitive("sphere")]}
    with pytest.raises(GeometryError, match=r"root\.children\[0\]\.radius = 0.5 must be <= the smallest"):
        set_field(tree, "root.children[0]", "radius", 0.5)


def test_fields_of_lists_parameters_with_defaults_and_no_children():
    assert fields_of({"type": "torus"}) == [("major", "positive", 1.0), ("minor", "positive", 0.25),
                                            ("axis", "axis", "y")]
    assert fields_of({"type": "smooth_union", "children": []}) == [("k", "nonnegative", 0.25)]
    assert fields_of({"type": "translate", "child": {}}) == [("offset", "vec3", [0.0, 0.0, 0.0])]


@pytest.mark.parametrize("operation", OPERATIONS)
def test_wrap_puts_the_node_under_the_operation(operation):
    tree = csg()
    old = f(tree)
    new, sel = wrap(tree, "root", operation)
    assert sel == "root" and node_at(new, "root")["type"] == operation
    s = sphere_f()
    expect = {"union": np.minimum(old, s), "intersection": np.maximum(old, s), "difference": np.maximum(old, -s),
              "translate": old, "rotate": old, "scale": old}.get(operation)
    if expect is None:  # the smooth ones: within k/4 of the sharp result, and different from it
        sharp = {"smooth_union": np.minimum(old, s), "smooth_intersection": np.maximum(old, s),
                 "smooth_difference": np.maximum(old, -s)}[operation]
        assert np.abs(f(new) - sharp).max() <= 0.25 / 4 + 1e-12 and not np.allclose(f(new), sharp)
    else:
        assert np.allclose(f(new), expect, atol=1e-12)


def test_wrap_an_inner_node_keeps_the_rest():
    tree = csg()
    new, sel = wrap(tree, "root.b.children[1]", "translate")
    assert node_at(new, "root.b.children[1].child") == node_at(tree, "root.b.children[1]")
    assert node_at(new, "root.a") == node_at(tree, "root.a")
    moved, _ = set_field(new, sel, "offset", [5.0, 0.0, 0.0])  # the y drill moved away: f changes
    assert not np.allclose(f(moved), f(tree))
    with pytest.raises(GeometryError, match="valid operations are union"):
        wrap(tree, "root", "xor")


def test_add_child_appends_to_n_ary_operations_only():
    tree = csg()
    new, sel = add_child(tree, "root.b", "sphere")
    assert sel == "root.b.children[3]"
    drills = f({"type": "union", "children": node_at(tree, "root.b")["children"]})
    solid = f(node_at(tree, "root.a"))
    assert np.allclose(f(new), np.maximum(solid, -np.minimum(drills, sphere_f())))
    with pytest.raises(GeometryError, match=r"root \(difference\) takes no more operands"):
        add_child(tree, "root", "sphere")
    with pytest.raises(GeometryError, match="valid primitives are sphere, box"):
        add_child(tree, "root.b", "teapot")


def test_remove_from_a_union_of_three_leaves_two():
    tree = csg()
    new, sel = remove(tree, "root.b.children[0]")
    assert sel == "root.b"
    assert [c["axis"] for c in node_at(new, "root.b")["children"]] == ["y", "z"]


def test_remove_leaving_one_operand_collapses_the_operation():
    tree = csg()
    new, sel = remove(tree, "root.a.children[1]")  # box ∩ sphere without the sphere: the box
    assert sel == "root.a" and node_at(new, "root.a")["type"] == "box"
    new, sel = remove(tree, "root.b")  # the difference without its drills: the solid
    assert sel == "root" and new == node_at(tree, "root.a")
    new, _ = remove(tree, "root.a")
    assert new == node_at(tree, "root.b")


def test_removing_a_transform_s_child_removes_the_transform():
    tree = {"type": "union", "children": [{"type": "translate", "child": {"type": "sphere"}, "offset": [1, 0, 0]},
                                          {"type": "box"}, {"type": "torus"}]}
    new, sel = remove(tree, "root.children[0].child")
    assert sel == "root" and [c["type"] for c in new["children"]] == ["box", "torus"]
    with pytest.raises(GeometryError, match="the root cannot be removed"):
        remove(tree, "root")


def test_unwrap_keeps_the_first_operand():
    tree = {"type": "translate", "child": {"type": "sphere", "radius": 0.5}, "offset": [1, 0, 0]}
    new, sel = unwrap(tree, "root")
    assert new == {"type": "sphere", "radius": 0.5} and sel == "root"
    new, _ = unwrap(csg(), "root.b")
    assert node_at(new, "root.b")["axis"] == "x"
    with pytest.raises(GeometryError, match="is a primitive"):
        unwrap(tree, "root.child")


def test_move_reorders_siblings_and_follows_the_node():
    tree = csg()
    new, sel = move(tree, "root.b.children[0]", +1)
    assert sel == "root.b.children[1]"
    assert [c["axis"] for c in node_at(new, "root.b")["children"]] == ["y", "x", "z"]
    assert np.array_equal(f(new), f(tree))  # a union does not care
    back, sel2 = move(new, sel, -1)
    assert back == tree and sel2 == "root.b.children[0]"
    with pytest.raises(GeometryError, match="cannot move by -1: it is child 0 of 3"):
        move(tree, "root.b.children[0]", -1)


def test_moving_in_a_difference_swaps_its_operands():
    tree = csg()
    new, sel = move(tree, "root.b", -1)
    assert sel == "root.a"
    assert np.allclose(f(new), np.maximum(f(node_at(tree, "root.b")), -f(node_at(tree, "root.a"))))


def test_moving_among_smooth_children_changes_a_blend_of_three():
    """Ordered fold: a smooth union is not associative, so the order is an edit that shows."""
    tree = to_dict(example("blend", blend=0.6))
    new, _ = move(tree, "root.children[2]", -2)
    assert not np.allclose(f(new), f(tree))


def test_change_type_keeps_operands_and_shared_parameters():
    tree = csg()
    new, _ = change_type(tree, "root.a", "union")
    a = node_at(tree, "root.a")["children"]
    assert np.allclose(f(node_at(new, "root.a")), np.minimum(f(a[0]), f(a[1])))
    smooth, _ = change_type(tree, "root", "smooth_difference")
    assert node_at(smooth, "root")["a"] == node_at(tree, "root.a")
    back, _ = change_type(smooth, "root", "difference")
    assert back == tree
    prim, _ = change_type(tree, "root.a.children[1]", "torus")
    assert node_at(prim, "root.a.children[1]") == new_primitive("torus")
    with pytest.raises(GeometryError, match=r"root \(difference\) can change to smooth_difference, not 'union'"):
        change_type(tree, "root", "union")


@pytest.mark.parametrize("name", EXAMPLES)
def test_random_edit_sequences_give_valid_trees_or_clear_errors(name):
    """Fuzz: 60 random edits of each example; each either raises GeometryError (leaving the
    tree as it was) or gives a tree from_dict accepts, whose JSON round-trips, and whose
    selection resolves."""
    rng = np.random.default_rng(len(name))
    tree = to_dict(example(name))
    done = 0
    for _ in range(60):
        paths = [p for _, p, _, _ in rows(tree)]
        path = paths[rng.integers(len(paths))]
        before = copy.deepcopy(tree)
        op = rng.integers(7)
        try:
            if op == 0:
                new, sel = wrap(tree, path, OPERATIONS[rng.integers(len(OPERATIONS))])
            elif op == 1:
                new, sel = add_child(tree, path, PRIMITIVES[rng.integers(len(PRIMITIVES))])
            elif op == 2:
                new, sel = remove(tree, path)
            elif op == 3:
                new, sel = move(tree, path, int(rng.choice([-1, 1])))
            elif op == 4:
                node = node_at(tree, path)
                group = next(g for g in (NARY, BINARY, TRANSFORMS, PRIMITIVES) if node["type"] in g)
                new, sel = change_type(tree, path, group[rng.integers(len(group))])
            elif op == 5:
                new, sel = unwrap(tree, path)
            else:
                params = [(k, kind) for k, kind, _ in fields_of(node_at(tree, path)) if kind != "axis"]
                if not params:
                    continue
                k, kind = params[rng.integers(len(params))]
                value = rng.uniform(-0.5, 1.5, 3).tolist() if "3" in kind else float(rng.uniform(-0.5, 1.5))
                new, sel = set_field(tree, path, k, value)
        except GeometryError:
            assert tree == before
            continue
        assert tree == before
        from_dict(json.loads(json.dumps(new)))
        node_at(new, sel)
        tree = new
        done += 1
    assert done > 20
