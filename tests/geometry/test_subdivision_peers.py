"""Subdivision against peer libraries, each optional (skipped when not installed):
Loop and midpoint against trimesh, Catmull-Clark against OpenSubdiv's CATMARK via pyOpenSubdiv.
test_subdivision.py holds the closed-form checks that run without them."""

from pathlib import Path

import numpy as np
import pytest

from geometry.obj import read_obj
from geometry.mesh import TriMesh
from geometry.primitives import grid, icosphere
from geometry.subdivision import catmull_clark_subdivide, loop_subdivide, midpoint_subdivide

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def nearest(a, b):
    """Index of the nearest row of b for each row of a, and the distances."""
    try:
        from scipy.spatial import cKDTree
    except ImportError:
        cKDTree = None
    if cKDTree is not None:
        dist, idx = cKDTree(b).query(a)
        return idx, dist
    idx, dist = [], []  # chunked brute force
    for i in range(0, len(a), 512):
        d = ((a[i : i + 512, None, :] - b[None]) ** 2).sum(-1)
        k = np.argmin(d, axis=1)
        idx.append(k), dist.append(np.sqrt(d[np.arange(len(k)), k]))
    return np.concatenate(idx), np.concatenate(dist)


def same_faces(ours, theirs, mapping):
    """Faces equal as sets of oriented cycles once our vertex ids are mapped to theirs."""
    def canon(rows):
        out = set()
        for r in rows.tolist():
            k = r.index(min(r))
            out.add(tuple(r[k:] + r[:k]))
        return out
    return canon(mapping[ours]) == canon(theirs)


@pytest.fixture(scope="module")
def trimesh_remesh():
    return pytest.importorskip("trimesh.remesh")


CLOSED = {"icosphere": icosphere(2), "bunny": read_obj(ASSETS / "bunny.obj").to_trimesh()}


@pytest.mark.parametrize("name, levels", [("icosphere", 1), ("icosphere", 2), ("bunny", 1)])
def test_loop_equals_trimesh(trimesh_remesh, name, levels):
    mesh = CLOSED[name]
    v, f = trimesh_remesh.subdivide_loop(mesh.positions, mesh.faces, iterations=levels)
    ours = loop_subdivide(mesh, levels)
    assert (ours.n_vertices, ours.n_faces) == (len(v), len(f))
    mapping, dist = nearest(ours.positions, v)
    assert len(np.unique(mapping)) == len(mapping)
    assert dist.max() < 1e-10 * np.abs(v).max()
    assert same_faces(ours.faces, f, mapping)


def test_loop_equals_trimesh_on_an_open_mesh_except_where_trimesh_is_wrong(trimesh_remesh):
    g = grid(5, 4)
    z = np.random.default_rng(4).normal(size=g.n_vertices) * 0.1
    mesh = TriMesh(np.column_stack([g.positions[:, :2], z]), g.faces)
    v, f = trimesh_remesh.subdivide_loop(mesh.positions, mesh.faces)
    ours = loop_subdivide(mesh, 1)
    n = mesh.n_vertices
    odd, dist = nearest(ours.positions[n:], v[n:])  # new vertices: same points, another order
    assert dist.max() < 1e-12
    assert same_faces(ours.faces, f, np.concatenate([np.arange(n), n + odd]))
    # trimesh 5.2 averages a boundary vertex with all its neighbours that lie on the boundary, not
    # with its two neighbours along boundary edges: next to the grid's two valence-2 corners, an
    # interior diagonal reaches a third boundary vertex and its weights add up to 9/8
    differ = np.flatnonzero(np.abs(ours.positions[:n] - v[:n]).max(axis=1) > 1e-12)
    assert differ.tolist() == [4, 11, 18, 25]
    # ours keeps those boundary vertices on the straight boundary lines (|x| = 1 or |y| = 1)
    on_line = (np.abs(np.abs(ours.positions[differ, :2]) - 1) < 1e-12).any(axis=1)
    theirs = (np.abs(np.abs(v[differ, :2]) - 1) < 1e-12).any(axis=1)
    assert on_line.all() and not theirs.any()


@pytest.mark.parametrize("name", ["icosphere", "bunny"])
def test_midpoint_equals_trimesh_subdivide(trimesh_remesh, name):
    mesh = CLOSED[name]
    v, f = trimesh_remesh.subdivide(mesh.positions, mesh.faces)
    ours = midpoint_subdivide(mesh, 1)
    # both keep the old vertices first, in order, and write the four children per face alike
    assert np.array_equal(ours.positions[: mesh.n_vertices], v[: mesh.n_vertices])
    mapping, dist = nearest(ours.positions, v)
    assert dist.max() == 0 and np.array_equal(mapping[: mesh.n_vertices], np.arange(mesh.n_vertices))
    assert np.array_equal(mapping[ours.faces], f)


def opensubdiv(poly, level):
    mod = pytest.importorskip("pyOpenSubdiv.pysubdivision")
    faces = [poly.face(i).tolist() for i in range(poly.n_faces)]
    r = mod.pysubdivide(level, poly.positions.tolist(), faces, poly.face_indices.tolist(), poly.face_sizes.tolist())
    return np.array(r["vertices"], dtype=np.float64), np.array(r["faces"], dtype=np.int64)


@pytest.mark.parametrize(
    "name, level",
    [("spot/spot_control_mesh.obj", 1), ("spot/spot_control_mesh.obj", 2), ("suzanne.obj", 1),
     ("suzanne.obj", 2), ("spot/spot_quadrangulated.obj", 1)],
)
def test_catmull_clark_equals_opensubdiv(name, level):
    poly = read_obj(ASSETS / name).to_polymesh()
    v, f = opensubdiv(poly, level)
    ours = catmull_clark_subdivide(poly, level)
    assert (ours.n_vertices, ours.n_faces) == (len(v), len(f))
    mapping, dist = nearest(ours.positions, v)
    assert len(np.unique(mapping)) == len(mapping)
    # pyOpenSubdiv computes in float32
    assert dist.max() < 1e-6 * np.abs(v).max()
    assert same_faces(ours.face_indices.reshape(-1, 4), f, mapping)


def test_spot_cage_two_levels_gives_2928_quads_in_opensubdiv_too():
    v, f = opensubdiv(read_obj(ASSETS / "spot" / "spot_control_mesh.obj").to_polymesh(), 2)
    assert len(f) == 2928
