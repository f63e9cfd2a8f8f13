"""Edge-collapse simplification (QEM, Melax) against closed forms and invariants: a plane
collapses to two triangles at zero error, a cube cannot lose a face for free, topology and
boundaries survive, faces never flip, the per-step counts match the meshes, Melax's cost is the
course's formula, bad input is refused with a clear error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.meshcheck import mesh_stats
from geometry.normals import face_normals
from geometry.obj import read_obj
from geometry.primitives import cube, grid, icosphere
from geometry.simplification import decimate, simplify, topology_report
from geometry.surface_distance import surface_distance

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def bob():
    return read_obj(ASSETS / "bob" / "bob_tri.obj").to_trimesh()


def bunny():
    return read_obj(ASSETS / "bunny.obj").to_trimesh()


def spot():
    return read_obj(ASSETS / "spot" / "spot_triangulated.obj").to_trimesh()


def bumpy_sphere(level=3, seed=0):
    """An icosphere with radial noise: no two edges cost the same."""
    m = icosphere(level)
    r = 1 + 0.05 * np.random.default_rng(seed).standard_normal(m.n_vertices)
    return TriMesh(m.positions * r[:, None], m.faces)


def test_qem_planar_grid_collapses_to_two_triangles_with_zero_error():
    g = grid(8, 6, size=2.0)
    out = simplify(g, "qem", 2)
    assert out.n_faces == 2
    corners = {(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)}
    assert {tuple(p[:2]) for p in out.positions.round(12).tolist()} == corners
    assert np.all(out.positions[:, 2] == 0)
    assert np.all(face_normals(out.positions, out.faces)[:, 2] > 0.999)  # still facing +z
    d = surface_distance(g, out, 2000)
    assert d.hausdorff < 1e-12


def test_melax_on_a_plane_costs_nothing_anywhere_so_the_boundary_moves_in():
    # the course's cost has no boundary term: every collapse in a plane is free (Melax 1998
    # knew; the paper's code special-cases nothing), so the outline is not kept
    g = grid(8, 6, size=2.0)
    d = decimate(g, "melax", 2)
    assert np.all(d.record.cost == 0)
    assert d.mesh.n_faces == 2 and topology_report(d.mesh).n_boundary_loops == 1


def test_qem_cube_loses_nothing_for_free():
    c = cube()
    assert simplify(c, "qem", 2, max_error=1e-12).n_faces == 12
    assert simplify(c, "qem", 12).n_faces == 12


def _collapse_error(c: TriMesh, a: int, b: int, p) -> float:
    # collapse b into a at p by hand; the error of the result (inf when the cube's topology breaks)
    pos = c.positions.copy()
    pos[a] = p
    f = np.where(c.faces == b, a, c.faces)
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    m = TriMesh(pos, f)
    st = mesh_stats(m)
    if not (st.is_manifold and st.is_closed and st.genus == 0):
        return np.inf
    return surface_distance(c, m, 3000).hausdorff


def test_qem_cube_below_twelve_takes_the_smallest_error():
    c = cube()
    out = simplify(c, "qem", 10)
    assert out.n_faces == 10
    ours = surface_distance(c, out, 3000).hausdorff
    assert ours > 0  # nothing on a cube is free
    # every single collapse, at either end, the midpoint and the corners' centroid: none is better
    edges = c.edges()
    alternatives = []
    for a, b in edges.tolist():
        for p in (c.positions[a], c.positions[b], (c.positions[a] + c.positions[b]) / 2):
            alternatives.append(_collapse_error(c, a, b, p))
    assert ours <= min(alternatives) * 1.02
    for k in (8, 6, 4):
        assert simplify(c, "qem", k).n_faces == k


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_closed_genus_one_stays_closed_manifold_genus_one(method):
    m = bob()
    before = topology_report(m)
    assert before.genus == 1 and before.is_closed
    for target in (m.n_faces // 10, 200):
        out = simplify(m, method, target)
        assert out.n_faces == target
        r = topology_report(out)
        assert (r.is_manifold, r.is_closed, r.genus, r.n_components) == (True, True, 1, 1)
        assert r.euler_characteristic == 0


def _faces_away(original: TriMesh, out: TriMesh, slack: float = 0.1) -> np.ndarray:
    """Faces of `out` whose normal is more than 90° from the original surface's near its centroid:
    from the original normal at every dense sample no farther from the centroid than the
    nearest sample plus `slack` times the face's size (centroid to farthest corner).

    The slack is why the thin sheets pass (the bunny's ears, bob's handle): a coarse face lies
    anywhere within its own size of the surface it replaces, so "the original normal at the
    centroid" is one of the sheet's two sides, and the far side can be nearer by a few
    thousandths of the face's size (the largest seen: 0.07, Melax on bob at 10 %). Elsewhere
    the surface within that shell faces one way, so a flipped face is still caught (the test
    below flips all of them)."""
    from scipy.spatial import cKDTree

    from geometry.sampling import sample_surface

    s, f = sample_surface(original, 200_000, seed=3)
    n0 = face_normals(original.positions, original.faces)[f]
    c = out.positions[out.faces].mean(axis=1)
    size = np.linalg.norm(out.positions[out.faces] - c[:, None], axis=2).max(axis=1)
    dist, idx = cKDTree(s).query(c, k=64)
    within = dist <= dist[:, :1] + slack * size[:, None]
    agree = np.einsum("ij,ikj->ik", face_normals(out.positions, out.faces), n0[idx]) > 0
    return np.flatnonzero(~(agree & within).any(axis=1))


@pytest.mark.parametrize("method, name, fraction", [
    ("qem", "spot", 0.1), ("qem", "spot", 0.02), ("qem", "bob", 0.1), ("qem", "bob", 0.02),
    ("qem", "bunny", 0.02), ("qem", "bunny", 0.1),
    ("melax", "spot", 0.1), ("melax", "bob", 0.02), ("melax", "bunny", 0.02),
    ("melax", "bob", 0.1), ("melax", "bunny", 0.1),
])
def test_no_face_turns_more_than_90_degrees_from_the_original(method, name, fraction):
    m = {"spot": spot, "bob": bob, "bunny": bunny}[name]()
    out = simplify(m, method, int(m.n_faces * fraction))
    away = _faces_away(m, out)
    assert len(away) == 0, f"{len(away)} faces face away from the original"
    # the oracle sees flips: with every face turned over, all but the thin sheets' few are caught
    flipped = _faces_away(m, TriMesh(out.positions, out.faces[:, ::-1]))
    assert len(flipped) >= 0.95 * out.n_faces


def holed_spot() -> TriMesh:
    """spot with three round holes cut out: a manifold with three boundary loops."""
    from geometry.simplification._prepare import compact

    m = spot()
    c = m.positions[m.faces].mean(axis=1)
    lo, hi = m.bounds()
    keep = np.ones(m.n_faces, dtype=bool)
    for v in (0, 1000, 2000):
        keep &= np.linalg.norm(c - m.positions[v], axis=1) > 0.04 * np.linalg.norm(hi - lo)
    return compact(m.positions, m.faces[keep])[0]


def _boundary_edges(x: TriMesh) -> np.ndarray:
    from geometry.connectivity import edge_table, tri_next

    t = edge_table(x.faces.reshape(-1), np.full(x.n_faces, 3), x.n_vertices, tri_next(x.n_faces))
    return t.edges[t.face_count == 1]


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_boundary_loops_keep_their_count(method):
    m = holed_spot()
    assert topology_report(m).n_boundary_loops == 3
    for target in (m.n_faces // 10, 100):
        r = topology_report(simplify(m, method, target))
        assert (r.n_boundary_loops, r.is_manifold, r.genus, r.is_closed) == (3, True, 0, False)


def test_qem_boundary_stays_within_the_error_bound():
    # every boundary vertex of the result lies nearer the original boundary polyline than the
    # surface's own Hausdorff error, thanks to the penalty planes (Melax's cost has no boundary
    # term: its holes open up, by a quarter of the diagonal here, so it is not held to this)
    m = holed_spot()
    out = simplify(m, "qem", m.n_faces // 10)
    bound = surface_distance(m, out, 50_000).hausdorff
    eb = _boundary_edges(m)
    a, b = m.positions[eb[:, 0]], m.positions[eb[:, 1]]
    lo, hi = m.bounds()
    diag = np.linalg.norm(hi - lo)
    for v in np.unique(_boundary_edges(out)):
        p = out.positions[v]
        t = np.clip(np.einsum("ij,ij->i", p - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
        assert np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1).min() < 0.5 * bound * diag
    # and without the penalty planes it would not hold
    loose = simplify(m, "qem", m.n_faces // 10, boundary_weight=0.0)
    far = []
    for v in np.unique(_boundary_edges(loose)):
        p = loose.positions[v]
        t = np.clip(np.einsum("ij,ij->i", p - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
        far.append(np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1).min())
    assert max(far) > 0.5 * bound * diag


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_each_interior_collapse_removes_one_vertex_three_edges_two_faces(method):
    m = holed_spot()  # boundary collapses remove 1 vertex, 2 edges, 1 face
    d = decimate(m, method, 600)
    c = d.record.counts()
    assert np.all(np.diff(c["V"]) == -1)
    inside = d.record.faces_removed == 2
    assert inside.any() and (~inside).any()
    assert np.all(np.diff(c["E"])[inside] == -3) and np.all(np.diff(c["F"])[inside] == -2)
    assert np.all(np.diff(c["E"])[~inside] == -2) and np.all(np.diff(c["F"])[~inside] == -1)
    assert np.all(c["chi"] == m.euler_characteristic())
    # the counts are the final mesh's, as the mesh core counts them
    out = d.mesh
    assert (c["V"][-1], c["E"][-1], c["F"][-1]) == (out.n_vertices, len(out.edges()), out.n_faces)


def test_qem_carries_attributes_by_interpolation_along_the_edge():
    m = bumpy_sphere(3)
    # a linear function of position is carried exactly where the kept point stays on the edge
    f = m.positions @ np.array([1.0, 2.0, -0.5]) + 3
    d = decimate(m, "qem", 200, attributes={"f": f, "uv": m.positions[:, :2]})
    assert d.attributes["f"].shape == (d.mesh.n_vertices, 1)
    assert d.attributes["uv"].shape == (d.mesh.n_vertices, 2)
    # no vertex moved: the attribute of an untouched vertex is its own
    moved = np.zeros(m.n_vertices, dtype=bool)
    moved[d.record.kept] = True
    still = ~moved[d.vertex_ids]
    assert still.any()
    np.testing.assert_allclose(d.attributes["f"][still, 0], f[d.vertex_ids[still]])
    # and a carried value is a convex combination of the values it came from
    assert d.attributes["f"].min() >= f.min() - 1e-12 and d.attributes["f"].max() <= f.max() + 1e-12


def _melax_cost(p, faces, u, v):
    """The course's formula, written out over the whole face list."""
    n = face_normals(p, faces)
    at_u = [i for i, f in enumerate(faces) if u in f]
    both = [i for i in at_u if v in faces[i]]
    curvature = max(min(1 - n[f] @ n[s] for s in both) for f in at_u)
    return np.linalg.norm(p[u] - p[v]) * curvature


def test_melax_first_collapse_is_the_cheapest_by_the_course_formula():
    m = bumpy_sphere(2, seed=1)
    d = decimate(m, "melax", m.n_faces - 2)
    costs = {}
    for a, b in m.edges().tolist():
        costs[(a, b)] = _melax_cost(m.positions, m.faces.tolist(), a, b)
        costs[(b, a)] = _melax_cost(m.positions, m.faces.tolist(), b, a)
    u, v = min(costs, key=costs.get)
    assert (d.record.removed[0], d.record.kept[0]) == (u, v)
    assert d.record.cost[0] == pytest.approx(costs[(u, v)], rel=1e-12)
    # u went onto v: v did not move
    np.testing.assert_array_equal(d.record.position[0], m.positions[v])


def test_melax_edge_cost_heatmap_matches_the_formula():
    from geometry.simplification.melax import melax_edge_costs

    m = bumpy_sphere(1, seed=2)
    edges, cost = melax_edge_costs(m)
    faces = m.faces.tolist()
    want = [min(_melax_cost(m.positions, faces, a, b), _melax_cost(m.positions, faces, b, a)) for a, b in edges]
    np.testing.assert_allclose(cost, want, rtol=1e-12)


def _bow_tie():
    p = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]]
    return TriMesh(p, [[0, 1, 2], [0, 3, 4]])


def _fin():
    p = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]]
    return TriMesh(p, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_bad_input_is_refused_with_a_clear_error(method):
    with pytest.raises(GeometryError, match="edge \\(0, 1\\) has 3 faces"):
        simplify(_fin(), method, 1)
    with pytest.raises(GeometryError, match="vertex 0 joins 2 separate fans"):
        simplify(_bow_tie(), method, 1)
    flipped = icosphere(1)
    f = flipped.faces.copy()
    f[0] = f[0, ::-1]
    with pytest.raises(GeometryError, match="orient_consistently"):
        simplify(TriMesh(flipped.positions, f), method, 10)
    with pytest.raises(GeometryError, match="target_faces must be >= 0"):
        simplify(icosphere(1), method, -1)
    with pytest.raises(GeometryError, match="method must be one of"):
        simplify(icosphere(1), "qme", 10)


def test_clustering_accepts_the_non_manifold_input_the_collapses_refuse():
    r = topology_report(simplify(_fin(), "clustering", 0, grid=10))
    assert r.non_manifold_edges == 1


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_simplification_is_deterministic_and_reaches_the_target(method):
    m = bumpy_sphere(3)
    a, b = simplify(m, method, 301), simplify(m, method, 301)
    assert a.n_faces == 300  # closed: faces go two at a time
    np.testing.assert_array_equal(a.faces, b.faces)
    np.testing.assert_array_equal(a.positions, b.positions)


def test_qem_error_grows_as_faces_go():
    m = bumpy_sphere(3)
    errs = [surface_distance(m, simplify(m, "qem", k), 20000).rms for k in (1000, 300, 60)]
    assert errs[0] < errs[1] < errs[2]



@pytest.mark.parametrize("method", ["qem", "melax"])
def test_an_open_surface_ends_as_one_triangle_never_none(method):
    for m in (grid(4, 3), TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])):
        out = simplify(m, method, 0)
        assert out.n_faces == 1 and topology_report(out).n_boundary_loops == 1


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_a_target_at_or_above_the_face_count_returns_the_input(method):
    m = bumpy_sphere(1)
    for target in (m.n_faces, m.n_faces + 5):
        out = simplify(m, method, target)
        np.testing.assert_array_equal(out.positions, m.positions)
        np.testing.assert_array_equal(out.faces, m.faces)


def test_qem_weighting_area_is_an_option_and_a_bad_one_is_named():
    # area weighting trades Hausdorff error for RMS error (qem.py): on the bunny at 10 % its RMS
    # error is the smaller, the uniform default's Hausdorff error the smaller
    m = bunny()
    t = m.n_faces // 10
    uniform, area = simplify(m, "qem", t), simplify(m, "qem", t, weighting="area")
    du, da = surface_distance(m, uniform, 50_000), surface_distance(m, area, 50_000)
    assert da.rms < du.rms and du.hausdorff < da.hausdorff
    with pytest.raises(GeometryError, match="weighting must be one of uniform, area, got 'volume'"):
        simplify(m, "qem", t, weighting="volume")
