"""QEM against peer libraries on the same inputs, by the same error measure: at 10 % of the
faces of the bunny, spot and an 82k-face icosphere, our symmetric Hausdorff error is at most
1.1x pymeshlab's quadric edge collapse (default quality settings plus normal preservation) and
no worse than fast-simplification's."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from geometry.mesh import TriMesh
from geometry.obj import read_obj
from geometry.primitives import icosphere
from geometry.simplification import simplify, topology_report
from geometry.surface_distance import surface_distance

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SAMPLES = 100_000


@lru_cache(maxsize=None)
def mesh(name: str) -> TriMesh:
    if name == "icosphere82k":
        return icosphere(6)
    return read_obj(ASSETS / {"bunny": "bunny.obj", "spot": "spot/spot_triangulated.obj"}[name]).to_trimesh()


@lru_cache(maxsize=None)
def qem_error(name: str) -> float:
    m = mesh(name)
    out = simplify(m, "qem", m.n_faces // 10)
    assert out.n_faces >= m.n_faces // 10 - 1
    return surface_distance(m, out, SAMPLES).hausdorff


def pymeshlab_result(m: TriMesh, target: int) -> TriMesh:
    pymeshlab = pytest.importorskip("pymeshlab")
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(m.positions, m.faces.astype(np.int32)))
    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=target, preservenormal=True)
    out = ms.current_mesh()
    return TriMesh(out.vertex_matrix(), out.face_matrix())


def fast_simplification_result(m: TriMesh, target: int) -> TriMesh:
    fs = pytest.importorskip("fast_simplification")
    v, f = fs.simplify(m.positions, m.faces.astype(np.int32), 1 - target / m.n_faces)
    return TriMesh(v, f)


NAMES = ["bunny", "spot", "icosphere82k"]


@pytest.mark.parametrize("name", NAMES)
def test_qem_within_1_1x_of_pymeshlab(name):
    m = mesh(name)
    theirs = pymeshlab_result(m, m.n_faces // 10)
    assert abs(theirs.n_faces - m.n_faces // 10) <= 2
    assert qem_error(name) <= 1.1 * surface_distance(m, theirs, SAMPLES).hausdorff


# spot at 10 % with area-weighted planes: 0.0100 of the diagonal against fast-simplification's
# 0.0081: the largest error sat where spot's faces are smallest (a fourteenth of the median area),
# which area weighting lets go cheaply; the default uniform weighting gives 0.0076 (qem.py)
@pytest.mark.parametrize("name", NAMES)
def test_qem_no_worse_than_fast_simplification(name):
    m = mesh(name)
    theirs = fast_simplification_result(m, m.n_faces // 10)
    assert qem_error(name) <= surface_distance(m, theirs, SAMPLES).hausdorff


@pytest.mark.parametrize("name", NAMES)
def test_qem_keeps_the_peer_inputs_topology(name):
    m = mesh(name)
    before, after = topology_report(m), topology_report(simplify(m, "qem", m.n_faces // 10))
    assert (after.genus, after.n_boundary_loops, after.is_manifold) == (before.genus, before.n_boundary_loops, True)
