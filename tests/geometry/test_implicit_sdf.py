"""Signed distance functions (geometry/implicit/sdf.py): each primitive that claims to be a distance
is one (|∇f| = 1, and |f| equals the distance to a densely sampled surface, with the sign of an
independent inside test); operators and transforms do what their formulas say; the tree as data
round-trips and bad trees are named by their path."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial import cKDTree

from geometry.errors import GeometryError
from geometry.implicit import (EXAMPLES, NODE_TYPES, Box, Capsule, Cylinder, Difference, Intersection, Plane,
                               Rotate, RoundBox, Scale, SmoothDifference, SmoothIntersection, SmoothUnion, Sphere,
                               Tanglecube, Torus, Translate, Union, bounds, evaluate, example, from_dict, gradient,
                               lipschitz, to_dict)

RNG = np.random.default_rng(7)


def _unit(n):
    v = RNG.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


# independent surface samplers and inside tests, written from each shape's geometry (not its SDF)

def _box_surface(half, n):
    """Points on the box surface: random points pushed onto a random face."""
    half = np.asarray(half)
    p = RNG.uniform(-1, 1, size=(n, 3)) * half
    axis = RNG.integers(0, 3, n)
    p[np.arange(n), axis] = half[axis] * RNG.choice([-1.0, 1.0], n)
    return p


def _round_box_surface(half, r, n):
    """Closest-point projection of outside points onto the inner box, pushed out by r."""
    inner = np.asarray(half) - r
    x = RNG.uniform(-1.5, 1.5, size=(n, 3)) * np.asarray(half)
    c = np.clip(x, -inner, inner)
    d = x - c
    ok = np.linalg.norm(d, axis=1) > 1e-9
    return (c + r * d / np.linalg.norm(d, axis=1, keepdims=True).clip(1e-12))[ok]


def _torus_surface(R, r, n):
    u, v = RNG.uniform(0, 2 * np.pi, (2, n))
    return np.column_stack([(R + r * np.cos(v)) * np.cos(u), r * np.sin(v), (R + r * np.cos(v)) * np.sin(u)])


def _cylinder_surface(r, h, n):
    u = RNG.uniform(0, 2 * np.pi, n)
    side = np.column_stack([r * np.cos(u), RNG.uniform(-h, h, n), r * np.sin(u)])
    rad = r * np.sqrt(RNG.uniform(0, 1, n))
    cap = np.column_stack([rad * np.cos(u), RNG.choice([-h, h], n), rad * np.sin(u)])
    return np.vstack([side, cap])


def _segment_distance(p, a, b):
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
    return np.linalg.norm(p - a - t[:, None] * (b - a), axis=1)


def _capsule_surface(a, b, r, n):
    """Points at distance r from the segment: a ball of radius r around a point of the segment,
    kept where no other point of the segment is nearer."""
    a, b = np.asarray(a), np.asarray(b)
    p = a + RNG.uniform(0, 1, n)[:, None] * (b - a) + r * _unit(n)
    return p[_segment_distance(p, a, b) > r - 1e-12]


CASES = {
    # name: (node, surface samples, inside predicate)
    "sphere": (Sphere(0.8), lambda n: 0.8 * _unit(n), lambda p: np.linalg.norm(p, axis=1) < 0.8),
    "box": (Box((0.5, 0.8, 0.3)), lambda n: _box_surface((0.5, 0.8, 0.3), n),
            lambda p: (np.abs(p) < (0.5, 0.8, 0.3)).all(axis=1)),
    "round_box": (RoundBox((0.6, 0.5, 0.7), 0.25), lambda n: _round_box_surface((0.6, 0.5, 0.7), 0.25, n),
                  lambda p: np.linalg.norm(p - np.clip(p, -np.array((0.35, 0.25, 0.45)),
                                                       np.array((0.35, 0.25, 0.45))), axis=1) < 0.25),
    "torus": (Torus(0.8, 0.3), lambda n: _torus_surface(0.8, 0.3, n),
              lambda p: np.hypot(np.hypot(p[:, 0], p[:, 2]) - 0.8, p[:, 1]) < 0.3),
    "cylinder": (Cylinder(0.5, 0.7), lambda n: _cylinder_surface(0.5, 0.7, n),
                 lambda p: (np.hypot(p[:, 0], p[:, 2]) < 0.5) & (np.abs(p[:, 1]) < 0.7)),
}


_CA, _CB = np.array((-0.5, 0.1, 0.0)), np.array((0.4, -0.3, 0.2))
CASES["capsule"] = (Capsule(tuple(_CA), tuple(_CB), 0.3), lambda n: _capsule_surface(_CA, _CB, 0.3, 3 * n),
                    lambda p: _segment_distance(p, _CA, _CB) < 0.3)
CASES["plane"] = (Plane((1.0, 2.0, 2.0), 0.3),
                  lambda n: (lambda uv: np.array((1, 2, 2)) / 3 * 0.3 + uv[:, :1] * np.array((2, -1, 0)) / np.sqrt(5)
                             + uv[:, 1:] * np.array((2, 4, -5)) / np.sqrt(45))(RNG.uniform(-6, 6, (n, 2))),
                  lambda p: p @ np.array((1, 2, 2)) / 3 < 0.3)


@pytest.mark.parametrize("name", sorted(CASES))
def test_each_primitive_is_a_true_signed_distance(name):
    node, surface, inside = CASES[name]
    assert node.exact
    samples = surface(400_000)
    tree = cKDTree(samples)
    # queries near the shape, where the samples are dense enough to stand for the surface
    q = RNG.uniform(-1.3, 1.3, size=(3000, 3))
    f = evaluate(node, q)
    dist, _ = tree.query(q)
    spacing = np.sqrt(np.median(tree.query(samples[:2000], k=2)[0][:, 1]) ** 2 * 2)
    assert np.all(np.abs(np.abs(f) - dist) <= 2 * spacing + 1e-9), np.abs(np.abs(f) - dist).max()
    assert np.array_equal(f < 0, inside(q))
    # samples of the surface are zeros of f
    assert np.abs(evaluate(node, samples[:5000])).max() < 1e-9


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_gradient_of_each_distance_has_unit_length(name):
    node = CASES[name][0]
    q = RNG.uniform(-1.3, 1.3, size=(3000, 3))
    g = np.linalg.norm(gradient(node, q), axis=1)
    # off the medial axis (measure zero; a step of 1e-6 meets it with probability ~1e-5 per point)
    assert np.abs(g - 1.0).max() < 1e-4


def test_the_algebraic_surface_is_flagged_and_is_not_a_distance():
    t = Tanglecube()
    assert not t.exact and lipschitz(t) is None and lipschitz(Union((t, Sphere(1.0)))) is None
    q = RNG.uniform(-2, 2, size=(2000, 3))
    g = np.linalg.norm(gradient(t, q), axis=1)
    assert g.max() > 5  # |∇f| far above 1: a step of |f| can overshoot the surface
    # its zero set is where the formula says: on the diagonal x = y = z = s, 3 (s⁴ − 5s²) + 11.8 = 0
    s = np.sqrt((5 - np.sqrt(25 - 4 * 11.8 / 3)) / 2)
    assert abs(evaluate(t, [[s, s, s]])[0]) < 1e-9
    lo, hi = bounds(t)
    shell = RNG.uniform(-1, 1, size=(20000, 3)) * 4
    outside_box = (np.abs(shell) > hi).any(axis=1)
    assert (evaluate(t, shell[outside_box]) > 0).all()  # the bounds hold the whole inside


def test_operators_are_min_max_and_the_smooth_minimum():
    a, b = Sphere(0.7), Translate(Box((0.3, 0.6, 0.4)), (0.5, 0.0, 0.0))
    q = RNG.uniform(-1.5, 1.5, size=(5000, 3))
    fa, fb = evaluate(a, q), evaluate(b, q)
    assert np.array_equal(evaluate(Union((a, b)), q), np.minimum(fa, fb))
    assert np.array_equal(evaluate(Intersection((a, b)), q), np.maximum(fa, fb))
    assert np.array_equal(evaluate(Difference(a, b), q), np.maximum(fa, -fb))
    k = 0.3
    su = evaluate(SmoothUnion((a, b), k), q)
    far = np.abs(fa - fb) >= k
    assert np.array_equal(su[far], np.minimum(fa, fb)[far])  # exactly min away from the seam
    assert (su <= np.minimum(fa, fb) + 1e-15).all() and (su >= np.minimum(fa, fb) - k / 4 - 1e-15).all()
    seam = np.abs(fa - fb) < 1e-3
    assert np.allclose(su[seam], np.minimum(fa, fb)[seam] - k / 4, atol=1e-3)
    si = evaluate(SmoothIntersection((a, b), k), q)
    assert (si >= np.maximum(fa, fb) - 1e-15).all() and (si <= np.maximum(fa, fb) + k / 4 + 1e-15).all()
    sd = evaluate(SmoothDifference(a, b, k), q)
    assert (sd >= np.maximum(fa, -fb) - 1e-15).all() and np.allclose(
        sd[np.abs(fa + fb) >= k], np.maximum(fa, -fb)[np.abs(fa + fb) >= k])
    assert np.array_equal(evaluate(SmoothUnion((a, b), 0.0), q), np.minimum(fa, fb))  # k = 0 is min
    # a smooth blend of distances stays 1-Lipschitz: safe for sphere tracing
    g = np.linalg.norm(gradient(SmoothUnion((a, b), k), q), axis=1)
    assert g.max() < 1 + 1e-4 and lipschitz(SmoothUnion((a, b), k)) == 1.0


def test_transforms_move_the_shape_and_keep_distances():
    q = RNG.uniform(-2, 2, size=(5000, 3))
    off = np.array((0.3, -0.2, 0.5))
    assert np.allclose(evaluate(Translate(Sphere(0.5), off), q), np.linalg.norm(q - off, axis=1) - 0.5)
    # a quarter turn about z sends the box's x extent to y
    turned = evaluate(Rotate(Box((0.2, 0.6, 0.3)), (0, 0, 2), 90.0), q)
    assert np.allclose(turned, evaluate(Box((0.6, 0.2, 0.3)), q), atol=1e-12)
    assert np.allclose(evaluate(Rotate(Cylinder(0.3, 0.8), (1, 0, 0), 90.0), q),
                       evaluate(Cylinder(0.3, 0.8, "z"), q), atol=1e-12)
    assert np.allclose(evaluate(Scale(Sphere(0.5), 1.6), q), np.linalg.norm(q, axis=1) - 0.8)
    assert np.allclose(evaluate(Scale(Torus(0.5, 0.1), 2.0), q), evaluate(Torus(1.0, 0.2), q))
    node = Scale(Rotate(Translate(RoundBox((0.5, 0.4, 0.3), 0.1), off), (1, 2, 3), 37.0), 1.3)
    assert np.abs(np.linalg.norm(gradient(node, q), axis=1) - 1).max() < 1e-4
    lo, hi = bounds(node)
    assert (evaluate(node, q[((q < lo) | (q > hi)).any(axis=1)]) > 0).all()


def test_every_example_builds_and_csg_classic_has_its_holes():
    for name in EXAMPLES:
        f = evaluate(example(name), RNG.uniform(-1, 1, size=(100, 3)))
        assert f.shape == (100,) and np.isfinite(f).all()
    csg = example("csg-classic")
    # the centre and the axes are drilled out; a point between the drills is solid;
    # a box corner is cut away by the sphere
    f = evaluate(csg, [[0, 0, 0], [0.9, 0, 0], [0.7, 0.7, 0.0], [0.95, 0.95, 0.95], [0.6, 0.6, 0.6]])
    assert list(f < 0) == [False, False, True, False, True]
    with pytest.raises(GeometryError, match="implicit.example must be one of"):
        example("teapot")
    with pytest.raises(GeometryError, match="no parameter 'radius'"):
        example("blend", radius=2)


def test_the_tree_as_data_round_trips_through_json():
    nodes = [example(name) for name in EXAMPLES] + [
        Scale(Rotate(Translate(SmoothIntersection((Plane((0, 0, 1), 0.2), Capsule()), 0.1), (1, 2, 3)),
                     (0, 1, 0), 12.5), 0.5),
        SmoothDifference(RoundBox(), Torus(0.5, 0.1, "x"), 0.05)]
    for node in nodes:
        d = to_dict(node)
        back = from_dict(json.loads(json.dumps(d)))
        assert back == node and type(back) is type(node)
        q = RNG.uniform(-1, 1, size=(50, 3))
        assert np.array_equal(evaluate(back, q), evaluate(node, q))
    assert from_dict({"type": "sphere"}) == Sphere()  # left-out fields take the defaults
    assert set(NODE_TYPES) >= {"sphere", "union", "smooth_union", "translate", "rotate", "scale", "tanglecube"}


@pytest.mark.parametrize("bad, message", [
    ([1, 2], "root must be a dict"),
    ({"radius": 1}, "root has no 'type': valid types are box, capsule"),
    ({"type": "blob"}, r"root.type = 'blob' is unknown: valid types are .*sphere"),
    ({"type": "sphere", "radius": -1}, "root.radius must be a positive finite number, got -1"),
    ({"type": "sphere", "radius": "big"}, "root.radius must be a positive"),
    ({"type": "sphere", "raduis": 1}, "root \\(sphere\\) has unknown key 'raduis': valid keys are radius"),
    ({"type": "union", "children": [{"type": "sphere"}]}, "root.children must be a list of at least 2 nodes"),
    ({"type": "union"}, "root \\(union\\) needs 'children'"),
    ({"type": "difference", "a": {"type": "sphere"}}, "root \\(difference\\) needs 'b'"),
    ({"type": "union", "children": [{"type": "sphere"}, {"type": "box", "half": [1, 2]}]},
     r"root.children\[1\].half must be a list of 3 numbers"),
    ({"type": "translate", "child": {"type": "torus", "axis": "w"}, "offset": [0, 0, 0]},
     "root.child.axis must be one of 'x', 'y', 'z'"),
    ({"type": "round_box", "half": [0.1, 1, 1], "radius": 0.5}, "root.radius = 0.5 must be <= the smallest"),
    ({"type": "rotate", "child": {"type": "sphere"}, "axis": [0, 0, 0]}, "root.axis must be a nonzero"),
    ({"type": "smooth_union", "children": [{"type": "sphere"}, {"type": "sphere"}], "k": -0.1},
     "root.k must be a number >= 0"),
    ({"type": "capsule", "a": [0, 0, 0], "b": [0, 0, 0]}, "root: a and b must differ"),
    ({"type": "difference", "a": {"type": "sphere"}, "b": {"type": "plane", "normal": [0, float("nan"), 0]}},
     r"root.b.normal\[1\] must be a finite number"),
])
def test_bad_trees_name_the_path_and_what_is_valid(bad, message):
    with pytest.raises(GeometryError, match=message):
        from_dict(bad)


def test_constructors_check_their_fields_too():
    with pytest.raises(GeometryError, match="Sphere.radius must be a positive"):
        Sphere(0.0)
    with pytest.raises(GeometryError, match="Union.children must be a list of at least 2 SDF nodes"):
        Union((Sphere(),))
    with pytest.raises(GeometryError, match="Difference.b must be an SDF node"):
        Difference(Sphere(), None)
    with pytest.raises(GeometryError, match="points must have shape"):
        evaluate(Sphere(), np.zeros((3, 2)))
