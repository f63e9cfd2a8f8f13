"""geometry.grid, the one grid triangulation: orientation, exact tiling, topology, strips, its callers."""

import numpy as np
import pytest

from geometry import primitives
from geometry import terrain as T
from geometry.bezier import grid_faces as bezier_grid_faces
from geometry.errors import GeometryError
from geometry.grid import grid_strips, grid_triangles

SIZES = [(1, 1), (1, 4), (5, 1), (3, 2), (7, 11)]


def lattice(nx, ny):
    """Vertex (i, j) at (i, j): the layout the module docstring states, built independently."""
    j, i = np.mgrid[0 : ny + 1, 0 : nx + 1]
    return np.stack([i.ravel(), j.ravel()], axis=1).astype(np.float64)


def signed_areas(p, f):
    a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
    return 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])


def canonical(faces):
    """Triangles rotated to start at their smallest index (winding kept), as a set."""
    f = np.asarray(faces)
    k = np.argmin(f, axis=1)
    return {tuple(np.roll(row, -i).tolist()) for row, i in zip(f, k)}


def expand_strip(s):
    """OpenGL 4.6 section 10.1.5: triangle i is (i, i+1, i+2), its first two swapped for odd i."""
    t = np.stack([s[:-2], s[1:-1], s[2:]], axis=1)
    t[1::2, :2] = t[1::2, 1::-1]
    return t


@pytest.mark.parametrize("nx, ny", SIZES)
@pytest.mark.parametrize("paired", [True, False])
def test_triangles_are_ccw_and_tile_the_rectangle_exactly(nx, ny, paired):
    f = grid_triangles(nx, ny, paired=paired)
    p = lattice(nx, ny)
    assert f.shape == (2 * nx * ny, 3) and f.dtype == np.int64
    area = signed_areas(p, f)
    assert (area == 0.5).all()  # CCW seen from +z, each half a unit cell
    assert area.sum() == nx * ny
    # positive areas summing to the rectangle's still allow an overlap plus a hole: every
    # point must lie in exactly one triangle
    q = np.random.default_rng(nx * 31 + ny).uniform([0, 0], [nx, ny], size=(500, 2))
    a, b, c = (p[f[:, k]][None] for k in range(3))
    qq = q[:, None]

    def side(u, v):
        return (v - u)[..., 0] * (qq - u)[..., 1] - (v - u)[..., 1] * (qq - u)[..., 0]

    inside = (side(a, b) > 0) & (side(b, c) > 0) & (side(c, a) > 0)
    assert (inside.sum(axis=1) == 1).all()


@pytest.mark.parametrize("nx, ny", SIZES)
def test_topology_is_an_oriented_disc(nx, ny):
    f = grid_triangles(nx, ny)
    directed = f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    assert len(np.unique(directed, axis=0)) == len(directed)  # consistently oriented
    edges = np.unique(np.sort(directed, axis=1), axis=0)
    v = (nx + 1) * (ny + 1)
    assert np.array_equal(np.unique(f), np.arange(v))  # every vertex used
    assert v - len(edges) + len(f) == 1  # χ of a disc


def test_layout_and_the_two_orders():
    # nx = 2, ny = 1: vertices 0 1 2 on row 0, 3 4 5 on row 1
    assert grid_triangles(2, 1).tolist() == [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]]
    assert grid_triangles(2, 1, paired=False).tolist() == [[0, 1, 4], [1, 2, 5], [0, 4, 3], [1, 5, 4]]
    f = grid_triangles(6, 4)
    np.testing.assert_array_equal(f.reshape(-1, 2, 3).transpose(1, 0, 2).reshape(-1, 3), grid_triangles(6, 4, paired=False))


@pytest.mark.parametrize("nx, ny", SIZES)
def test_strips_expand_to_the_same_oriented_triangles(nx, ny):
    s = grid_strips(nx, ny)
    assert s.shape == (ny, 2 * (nx + 1)) and s.dtype == np.int64
    expanded = np.concatenate([expand_strip(row.copy()) for row in s])
    assert len(expanded) == 2 * nx * ny
    assert canonical(expanded) == canonical(grid_triangles(nx, ny))


@pytest.mark.parametrize("bad", [0, -1, 1.0, True, "3"])
def test_bad_sizes(bad):
    with pytest.raises(GeometryError, match="nx must be an integer >= 1"):
        grid_triangles(bad, 2)
    with pytest.raises(GeometryError, match="ny must be an integer >= 1"):
        grid_strips(2, bad)


def test_every_grid_in_geometry_is_this_one():
    """The flat grid, the patch tessellation and the heightfield share it (the order aside)."""
    np.testing.assert_array_equal(primitives.grid(5, 3).faces, grid_triangles(5, 3, paired=False))
    np.testing.assert_array_equal(bezier_grid_faces(7), grid_triangles(7, 7))
    np.testing.assert_array_equal(T.grid_faces(4, 9), grid_triangles(8, 3))
    for a, b in zip(T.grid_strips(4, 9), grid_strips(8, 3)):
        np.testing.assert_array_equal(a, b)
