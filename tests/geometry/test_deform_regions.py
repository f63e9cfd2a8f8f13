"""ARAP handle regions (geometry/deformation/regions.py): the vertices within an edge-path radius of
picked seeds, against networkx's Dijkstra as the peer, and the invariants of a surface distance."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.deformation import bar
from geometry.deformation.regions import edge_graph, region
from geometry.errors import GeometryError
from geometry.obj import read_obj

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def spot():
    return read_obj(ASSETS / "spot/spot_triangulated.obj").to_trimesh()


@pytest.mark.parametrize("seed, radius", [(0, 0.3), (1453, 0.25), (577, 0.12)])
def test_region_is_the_vertices_within_the_radius_along_edges_as_networkx_finds_them(seed, radius):
    nx = pytest.importorskip("networkx")  # a dependency of scikit-image, a test peer
    m = spot()
    g = nx.Graph()
    e = m.edges()
    lengths = np.linalg.norm(m.positions[e[:, 0]] - m.positions[e[:, 1]], axis=1)
    g.add_weighted_edges_from((int(a), int(b), float(w)) for (a, b), w in zip(e, lengths))
    ref = sorted(nx.single_source_dijkstra_path_length(g, seed, cutoff=radius))
    got = region(m, [seed], [radius])
    assert got.tolist() == ref
    assert 10 < len(got) < m.n_vertices // 2  # a real region, neither the seed alone nor everything


def test_region_invariants_seed_alone_at_zero_straight_line_bound_and_union():
    m = spot()
    assert region(m, [7], [0.0]).tolist() == [7]
    got = region(m, [1453], [0.3])
    # an edge path is never shorter than the straight line
    assert np.linalg.norm(m.positions[got] - m.positions[1453], axis=1).max() <= 0.3 + 1e-12
    # several seeds: the union of their regions; the graph may be passed in, built once
    g = edge_graph(m)
    both = region(m, [577, 289], [0.1, 0.15], graph=g)
    assert both.tolist() == np.union1d(region(m, [577], [0.1]), region(m, [289], [0.15])).tolist()
    assert np.all(np.diff(both) > 0)


def test_a_region_follows_the_surface_not_the_straight_line():
    # a bar folded flat: its two halves lie close in space but far apart along the surface
    m = bar(40, 4, 4)
    p = m.positions.copy()
    x = p[:, 0]
    fold = x > 0
    p[fold, 0] = -x[fold]  # mirror the far half onto the near half ...
    p[fold, 1] += 0.02 * np.ptp(p[:, 1]) + np.ptp(p[:, 1])  # ... just above it
    from geometry.mesh import TriMesh
    folded = TriMesh(p, m.faces)
    seed = int(np.argmin(np.where(~fold, np.abs(x - x.min()), np.inf)))  # the near end
    r = 0.5 * np.ptp(x)  # half the bar's length: straight up reaches the folded half, the surface does not
    got = region(folded, [seed], [r])
    straight = np.flatnonzero(np.linalg.norm(p - p[seed], axis=1) <= r)
    assert np.isin(straight, np.flatnonzero(fold)).any()
    assert not fold[got].any()


def test_bad_seeds_and_radii_are_geometry_errors():
    m = bar(10, 2, 2)
    with pytest.raises(GeometryError, match=r"valid vertex indices are 0\.\."):
        region(m, [m.n_vertices], [0.1])
    with pytest.raises(GeometryError, match=">= 0"):
        region(m, [0], [-1.0])
    with pytest.raises(GeometryError, match="one radius per seed"):
        region(m, [0, 1], [0.1])
