"""Polygons become triangles that cover them exactly: area kept, no triangle turned over."""

from __future__ import annotations

import numpy as np
import pytest

from geometry.polymesh import PolyMesh
from geometry.triangulate import fan_corners

# A 10 × 10 square with a 2 × 5 notch cut into its top (area 90), with three extra points on
# its bottom side: 11 corners. Its fan from the first corner folds over the notch.
NOTCHED = [(0, 0), (2.5, 0), (5, 0), (7.5, 0), (10, 0), (10, 10), (6, 10), (6, 5), (4, 5), (4, 10), (0, 10)]


def _shoelace(xy):
    x, y = np.asarray(xy, dtype=float).T
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _place(xy, rng=None):
    """2D points into 3D: in the z = 0 plane, or in a random plane far from the origin."""
    p = np.column_stack([np.asarray(xy, dtype=float), np.zeros(len(xy))])
    if rng is None:
        return p
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))  # a rotation, so the winding is kept
    return p @ q.T + rng.normal(size=3) * 100


def _check(poly: PolyMesh, areas):
    """Every face's triangles add up to its area and none turns against its normal."""
    tris = poly.triangulate_corners()
    assert len(tris) == int((poly.face_sizes - 2).sum())
    p = poly.positions[poly.face_indices[tris]]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n = poly.area_vectors()
    face_of = poly.corner_face[tris[:, 0]]
    unit = n / np.linalg.norm(n, axis=1, keepdims=True)
    signed = 0.5 * np.einsum("ij,ij->i", cross, unit[face_of])
    scale = np.asarray(areas)[face_of]
    assert (signed >= -1e-9 * scale).all(), "a triangle is turned over"
    assert np.allclose(np.bincount(face_of, weights=np.abs(signed)), areas, rtol=1e-9)
    # the triangles use the face's own corners only
    assert (poly.corner_face[tris] == face_of[:, None]).all()


def test_the_notched_11_gon_keeps_its_area_where_the_fan_does_not():
    assert _shoelace(NOTCHED) == 90
    poly = PolyMesh(_place(NOTCHED), np.arange(11), np.array([11]))
    fan = poly.face_indices[fan_corners(poly.face_sizes, poly.face_offsets)]
    p = poly.positions[fan]
    fan_area = 0.5 * np.abs(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]).sum()
    assert fan_area > 90.5  # the fan counts part of the notch twice: what the test guards against
    _check(poly, [90.0])
    # the same in a tilted plane far from the origin (the best-fit plane is found)
    _check(PolyMesh(_place(NOTCHED, np.random.default_rng(1)), np.arange(11), np.array([11])), [90.0])


def test_convex_polygons_keep_the_fan():
    t = np.linspace(0, 2 * np.pi, 9, endpoint=False)
    octagon = np.column_stack([np.cos(t), np.sin(t)])
    poly = PolyMesh(_place(octagon), np.arange(9), np.array([9]))
    assert np.array_equal(poly.triangulate_corners(), fan_corners(poly.face_sizes, poly.face_offsets))
    _check(poly, [_shoelace(octagon)])


def test_a_non_convex_quad_uses_its_other_diagonal():
    dart = [(0, 0), (2, 1), (4, 0), (2, 3)]  # corner 1 is reflex, fan from 0 would cut outside
    poly = PolyMesh(_place(dart), np.arange(4), np.array([4]))
    assert poly.triangulate().tolist() == [[1, 2, 3], [1, 3, 0]]
    _check(poly, [_shoelace(dart)])


@pytest.mark.parametrize("seed", range(6))
def test_random_star_polygons_in_random_planes(seed):
    # star-shaped around their centre, not around their first corner: many fans fold
    rng = np.random.default_rng(seed)
    faces, areas, pts = [], [], []
    for _ in range(40):
        n = int(rng.integers(4, 30))
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        while np.diff(np.r_[t, t[0] + 2 * np.pi]).max() >= 0.9 * np.pi:  # else it may cross itself
            t = np.sort(rng.uniform(0, 2 * np.pi, n))
        r = rng.uniform(0.2, 1.0, n)
        xy = np.column_stack([r * np.cos(t), r * np.sin(t)])
        faces.append(np.arange(n) + sum(len(q) for q in pts))
        areas.append(_shoelace(xy))
        pts.append(_place(xy, rng))
    poly = PolyMesh.from_faces(np.concatenate(pts), faces)
    _check(poly, areas)


def test_nearly_degenerate_polygons():
    sliver = [(0, 0), (1, 0), (2, 1e-9), (3, 0), (3, 1e-6), (0, 1e-6)]  # a dent of 1e-9
    collinear = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (2, 1), (1, 1), (0, 1)]
    spike = [(0, 0), (4, 0), (4, 1), (2.0, 1.0), (2.0 + 1e-12, 5.0), (2.0, 1.0 + 1e-12), (0, 1)]
    polys = [sliver, collinear, spike]
    offsets = np.cumsum([0] + [len(q) for q in polys])
    poly = PolyMesh.from_faces(np.concatenate([_place(q) for q in polys]),
                               [np.arange(a, b) for a, b in zip(offsets[:-1], offsets[1:])])
    _check(poly, [abs(_shoelace(q)) for q in polys])


def test_obj_polygons_carry_their_corner_data_onto_the_ear_clipped_triangles():
    from geometry.obj import parse_obj

    text = "".join(f"v {x} {y} 0\n" for x, y in NOTCHED)
    text += "".join(f"vt {x / 10} {y / 10}\n" for x, y in NOTCHED)
    text += "f " + " ".join(f"{i}/{i}" for i in range(1, 12)) + "\n"
    mesh = parse_obj(text.encode(), "notched.obj")
    tri = mesh.to_trimesh()
    p = tri.positions[tri.faces]
    area = 0.5 * np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]
    assert (area >= 0).all() and area.sum() == pytest.approx(90.0)
