"""Subdivision schemes against closed forms and invariants (no peer library needed):
limit-point masks, polynomial precision, the cube after one Catmull-Clark step, Spot's
published level-2 mesh, χ / manifoldness / face counts, shrinking vs interpolating, errors."""

from pathlib import Path

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.connectivity.halfedge import HalfEdgeMesh
from geometry.meshcheck import mesh_stats
from geometry.obj import read_obj
from geometry.mesh import TriMesh
from geometry.polymesh import PolyMesh
from geometry.primitives import cube, grid, icosahedron, icosphere, octahedron, tetrahedron
from geometry.subdivision import (
    SCHEMES,
    butterfly_subdivide,
    catmull_clark_subdivide,
    loop_subdivide,
    max_level,
    midpoint_subdivide,
    predict_faces,
    scheme_name,
    sqrt3_subdivide,
    subdivide,
    subdivide_levels,
)
from geometry.subdivision.butterfly import ring_weights
from geometry.subdivision.loop import loop_beta
from geometry.subdivision.sqrt3 import sqrt3_alpha

ASSETS = Path(__file__).resolve().parents[2] / "assets"
CAGE = read_obj(ASSETS / "spot" / "spot_control_mesh.obj").to_polymesh()
SUZANNE = read_obj(ASSETS / "suzanne.obj").to_polymesh()
BUNNY = read_obj(ASSETS / "bunny.obj").to_trimesh()

QUAD_CUBE = PolyMesh.from_faces(
    np.array([(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float),
    [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)],
)


def quad_grid(n, heights):
    """(n+1) x (n+1) vertices (i, j, heights[i, j]), quads CCW seen from +z."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    p = np.stack([i, j, heights], -1).reshape(-1, 3).astype(float)
    a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    at = lambda u, v: u * (n + 1) + v  # noqa: E731
    return PolyMesh.from_faces(p, np.stack([at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)], -1).reshape(-1, 4))


def quad_torus(nu=8, nv=6, R=1.0, r=0.4):
    u, v = np.meshgrid(np.arange(nu) * 2 * np.pi / nu, np.arange(nv) * 2 * np.pi / nv, indexing="ij")
    p = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    q = np.stack([i * nv + j, (i + 1) % nu * nv + j, (i + 1) % nu * nv + (j + 1) % nv, i * nv + (j + 1) % nv], -1)
    return PolyMesh.from_faces(p.reshape(-1, 3), q.reshape(-1, 4))


# ---------------------------------------------------------------------------------------------
# properties every scheme must keep

TRI_MESHES = {
    "tetrahedron": tetrahedron(),
    "cube": cube(),
    "icosahedron": icosahedron(),
    "grid": grid(4, 3),
    "suzanne": SUZANNE.to_trimesh(),
    "bunny": BUNNY,
}
POLY_MESHES = {"spot-cage": CAGE, "suzanne-quads": SUZANNE, "torus": quad_torus(), "quad-cube": QUAD_CUBE}


def cases():
    for scheme in SCHEMES:
        for name, mesh in TRI_MESHES.items():
            yield pytest.param(scheme, mesh, id=f"{scheme}-{name}")
        if scheme in ("catmull-clark", "midpoint"):
            for name, mesh in POLY_MESHES.items():
                yield pytest.param(scheme, mesh, id=f"{scheme}-{name}")


@pytest.mark.parametrize("scheme, mesh", list(cases()))
def test_schemes_keep_topology_and_predict_their_face_count(scheme, mesh):
    before = mesh_stats(mesh)
    levels = 2 if mesh is not BUNNY else 1
    for level, out in enumerate(subdivide_levels(mesh, scheme, levels), start=1):
        s = mesh_stats(out)
        assert out.n_faces == predict_faces(scheme, mesh, level)
        assert s.euler_characteristic == before.euler_characteristic
        assert s.is_manifold and s.is_consistently_oriented
        assert s.n_components == before.n_components and s.n_boundary_loops == before.n_boundary_loops
        assert len(s.degenerate_faces) == 0 and len(s.unreferenced_vertices) == 0
        assert np.isfinite(out.positions).all()
        if scheme == "catmull-clark":
            assert isinstance(out, PolyMesh) and out.is_quads
    # the generator and the one-shot call agree
    one = subdivide(mesh, scheme, levels)
    assert np.array_equal(one.positions, out.positions)


CONVEX = {"tetrahedron": tetrahedron(), "cube": cube(), "octahedron": octahedron(), "icosahedron": icosahedron()}


@pytest.mark.parametrize("name", CONVEX)
@pytest.mark.parametrize("scheme", ["loop", "sqrt3", "catmull-clark"])
def test_approximating_schemes_shrink_convex_meshes(scheme, name):
    mesh = CONVEX[name]
    volumes = [mesh.signed_volume()] + [m.signed_volume() for m in subdivide_levels(mesh, scheme, 3)]
    assert all(b < a for a, b in zip(volumes, volumes[1:])), volumes  # the course's "shrinking" remark
    assert volumes[-1] > 0


@pytest.mark.parametrize("scheme", ["butterfly", "midpoint"])
@pytest.mark.parametrize(
    "mesh", [icosahedron(), BUNNY, grid(4, 3), SUZANNE.to_trimesh()], ids=["ico", "bunny", "grid", "suzanne"]
)
def test_interpolating_schemes_keep_the_original_vertices(scheme, mesh):
    out = subdivide(mesh, scheme, 2)
    assert np.array_equal(out.positions[: mesh.n_vertices], mesh.positions)


def test_midpoint_does_not_move_the_surface():
    out = midpoint_subdivide(cube(), 2)
    assert out.signed_volume() == pytest.approx(1.0)
    assert np.abs(out.positions).max() == 0.5
    quads = midpoint_subdivide(CAGE, 1)
    assert isinstance(quads, PolyMesh) and quads.n_faces == CAGE.n_corners
    # bilinear: every new vertex is an edge midpoint or a face centroid of the input
    v, f = CAGE.n_vertices, CAGE.n_faces
    centroid = np.stack([np.bincount(CAGE.corner_face, CAGE.positions[CAGE.face_indices, d]) for d in range(3)], 1)
    assert np.allclose(quads.positions[v : v + f], centroid / CAGE.face_sizes[:, None], rtol=0, atol=1e-15)


# ---------------------------------------------------------------------------------------------
# Loop


def test_loop_beta_values():
    assert loop_beta(3) == pytest.approx(3 / 16) and loop_beta(6) == pytest.approx(1 / 16)
    k = np.arange(3, 30)
    assert np.allclose(loop_beta(k), (5 / 8 - (3 / 8 + np.cos(2 * np.pi / k) / 4) ** 2) / k)


def loop_limit(mesh):
    """Limit positions of a closed Loop mesh: (1 - kχ) v + χ Σ p_i, χ = 1 / (3 / (8β) + k)."""
    he = HalfEdgeMesh(mesh)
    offsets, nbrs = he.vertex_neighbors()
    k = np.diff(offsets)
    chi = 1.0 / (3.0 / (8.0 * loop_beta(k)) + k)
    ring = np.add.reduceat(mesh.positions[nbrs], offsets[:-1], axis=0)
    return (1 - k * chi)[:, None] * mesh.positions + chi[:, None] * ring


@pytest.mark.parametrize("mesh", [tetrahedron(), icosphere(1), BUNNY], ids=["tet", "ico", "bunny"])
def test_loop_limit_points_are_invariant(mesh):
    # the limit mask is a left eigenvector of the subdivision matrix at every valence,
    # so a vertex's limit position cannot change from one level to the next
    before = loop_limit(mesh)
    after = loop_limit(loop_subdivide(mesh, 1))[: mesh.n_vertices]
    assert np.abs(after - before).max() < 1e-12 * np.abs(mesh.positions).max()


def test_loop_one_step_on_the_regular_icosahedron_is_symmetric():
    out = loop_subdivide(icosahedron(), 1)
    r = np.linalg.norm(out.positions, axis=1)
    # old vertices: (1 - 5β) v + β Σ p_i, all at one radius; new ones at another
    assert np.ptp(r[:12]) < 1e-12 and np.ptp(r[12:]) < 1e-12
    ico = icosahedron()
    b = loop_beta(5)
    ring_sum = ico.positions[HalfEdgeMesh(ico).vertex_neighbors()[1].reshape(12, 5)].sum(axis=1)
    assert np.allclose(out.positions[:12], (1 - 5 * b) * ico.positions + b * ring_sum, atol=1e-15)


def test_loop_boundary_rules_on_an_open_grid():
    g = grid(4, 4)
    z = np.random.default_rng(2).normal(size=g.n_vertices)
    m = TriMesh(np.column_stack([g.positions[:, :2], z]), g.faces)
    out = loop_subdivide(m, 1)
    he = HalfEdgeMesh(m)
    bnd = he.edge_face_count == 1
    e = he.edges
    odd = out.positions[m.n_vertices :]
    # boundary odd: the midpoint; boundary even: 3/4 v + 1/8 of its two boundary neighbours
    assert np.allclose(odd[bnd], 0.5 * (m.positions[e[bnd, 0]] + m.positions[e[bnd, 1]]), atol=1e-15)
    corner = 0  # grid vertex (0, 0): boundary neighbours 1 and 5 (nx + 1)
    assert np.allclose(out.positions[corner], 0.75 * m.positions[0] + 0.125 * (m.positions[1] + m.positions[5]))


def test_loop_creases_stay_sharp():
    c = cube()
    # the cube's 12 edges (not the face diagonals) as creases
    e = c.edges()
    d = np.abs(c.positions[e[:, 0]] - c.positions[e[:, 1]])
    creases = e[(d > 0).sum(axis=1) == 1]
    out = loop_subdivide(c, 2, creases=creases)
    # corners sit on three creases: they stay; crease edges stay straight
    assert np.array_equal(out.positions[:8], c.positions)
    on_edges = (np.abs(np.abs(out.positions) - 0.5) < 1e-12).sum(axis=1) >= 2
    assert on_edges.sum() == 8 + 12 * 3  # two levels put 3 new points on every cube edge
    smooth = loop_subdivide(c, 2)
    assert out.signed_volume() > smooth.signed_volume()
    with pytest.raises(GeometryError, match=r"crease \(0, 7\) is not an edge"):
        loop_subdivide(c, 1, creases=[(0, 7)])


# ---------------------------------------------------------------------------------------------
# Catmull-Clark


def test_catmull_clark_cube_after_one_step():
    out = catmull_clark_subdivide(QUAD_CUBE, 1)
    p = out.positions
    assert (out.n_vertices, out.n_faces) == (26, 24)
    # vertex points (F + 2R + (n-3)P)/n with n = 3: 5/9 of the corner; face points: face centres;
    # edge points (v1 + v2 + f1 + f2)/4: 3/4 along both axes of the edge's midpoint
    assert np.allclose(p[:8], QUAD_CUBE.positions * 5 / 9, atol=1e-15)
    assert sorted(map(tuple, p[8:14].round(12).tolist())) == sorted(
        map(tuple, np.concatenate([np.eye(3), -np.eye(3)]).tolist())
    )
    edge_pts = np.sort(np.abs(p[14:]), axis=1)
    assert np.allclose(edge_pts, [0, 0.75, 0.75], atol=1e-15)


def test_catmull_clark_face_counts_for_ngons():
    assert predict_faces("catmull-clark", CAGE, 1) == 160 * 4 + 16 * 5 + 4 * 3 == 732
    assert predict_faces("catmull-clark", CAGE, 2) == 2928
    out = catmull_clark_subdivide(CAGE, 2)
    assert out.n_faces == 2928 and out.is_quads


def test_catmull_clark_level_two_of_spot_is_the_published_quad_mesh():
    # Keenan Crane's spot_quadrangulated.obj is two Catmull-Clark steps of the cage,
    # written with 6 significant digits; same vertex count and the same faces
    ref = read_obj(ASSETS / "spot" / "spot_quadrangulated.obj").to_polymesh()
    out = catmull_clark_subdivide(CAGE, 2)
    assert out.n_vertices == ref.n_vertices == 2930
    scale = np.abs(ref.positions).max()
    match = _match(out.positions, ref.positions)
    assert np.abs(out.positions - ref.positions[match]).max() < 1e-5 * scale
    ours = {_canonical(q) for q in match[out.face_indices.reshape(-1, 4)].tolist()}
    theirs = {_canonical(q) for q in ref.face_indices.reshape(-1, 4).tolist()}
    assert ours == theirs


def _canonical(quad):
    k = quad.index(min(quad))
    return tuple(quad[k:] + quad[:k])


def _match(a, b):
    """For each row of a, the index of the nearest row of b; asserts the matching is one to one."""
    out = np.concatenate(
        [np.argmin(((a[i : i + 256, None, :] - b[None]) ** 2).sum(-1), axis=1) for i in range(0, len(a), 256)]
    )
    assert len(np.unique(out)) == len(out)
    return out


def cc_limit(poly):
    """Limit positions at the vertices of a closed all-quad mesh (Halstead, Kass & DeRose 1993):
    (n² P + 4 Σ edge neighbours + Σ diagonal neighbours) / (n (n + 5))."""
    q = poly.face_indices.reshape(-1, 4)
    p, v = poly.positions, poly.n_vertices
    n = np.bincount(q.ravel(), minlength=v)
    e, f = np.zeros((v, 3)), np.zeros((v, 3))
    for k in range(4):
        np.add.at(e, q[:, k], p[q[:, (k + 1) % 4]])
        np.add.at(f, q[:, k], p[q[:, (k + 2) % 4]])
    return (n[:, None] ** 2 * p + 4 * e + f) / (n * (n + 5))[:, None]


@pytest.mark.parametrize("mesh", [CAGE, quad_torus()], ids=["spot", "torus"])
def test_catmull_clark_limit_points_are_invariant(mesh):
    one = catmull_clark_subdivide(mesh, 1)  # all quads from here on
    two = catmull_clark_subdivide(mesh, 2)
    assert np.abs(cc_limit(two)[: one.n_vertices] - cc_limit(one)).max() < 1e-12


def test_catmull_clark_on_a_regular_grid_is_bicubic_bspline_refinement():
    n = 6
    z = np.random.default_rng(0).normal(size=(n + 1, n + 1))
    out = catmull_clark_subdivide(quad_grid(n, z), 1)
    vertex, edge = np.array([1, 6, 1]) / 8, np.array([1, 1]) / 2
    v, f = (n + 1) ** 2, n * n
    for i in range(1, n):
        for j in range(1, n):
            expect = vertex @ z[i - 1 : i + 2, j - 1 : j + 2] @ vertex
            assert out.positions[i * (n + 1) + j, 2] == pytest.approx(expect, abs=1e-14)
    # face points: the bilinear centre
    windows = np.lib.stride_tricks.sliding_window_view(z, (2, 2))
    assert np.allclose(out.positions[v : v + f, 2], (edge @ windows @ edge).ravel())
    # the limit at a regular vertex is the uniform bicubic B-spline surface S(i, j) at that knot,
    # (1, 4, 1)/6 in each direction, and stays so at every level (the mask only needs the vertex's
    # own faces, so it applies to interior vertices of an open grid)
    lim = np.array([1, 4, 1]) / 6
    inner = [(i, j) for i in range(1, n) for j in range(1, n)]
    exact = np.array([lim @ z[i - 1 : i + 2, j - 1 : j + 2] @ lim for i, j in inner])
    ids = [i * (n + 1) + j for i, j in inner]
    for level in (1, 2):
        limit = cc_limit(catmull_clark_subdivide(quad_grid(n, z), level))[ids, 2]
        assert np.abs(limit - exact).max() < 1e-13


def test_catmull_clark_boundary_is_the_cubic_bspline_curve_rule():
    out = catmull_clark_subdivide(quad_grid(3, np.zeros((4, 4))), 1)
    # the corner (0, 0) has boundary neighbours (1, 0) and (0, 1); a boundary edge point is its midpoint
    assert np.allclose(out.positions[0], [0.125, 0.125, 0])
    assert np.allclose(out.positions[4], [1, 0, 0])  # vertex (1, 0): 1/8 (0,0) + 3/4 (1,0) + 1/8 (2,0)


def test_catmull_clark_creases_keep_the_cube():
    e = QUAD_CUBE.edges()
    out = catmull_clark_subdivide(QUAD_CUBE, 3, creases=e)
    assert np.array_equal(out.positions[:8], QUAD_CUBE.positions)  # corners on three creases
    assert out.signed_volume() == pytest.approx(8.0)  # every edge sharp: nothing is rounded off


# ---------------------------------------------------------------------------------------------
# Butterfly


def test_butterfly_ring_weights():
    for k in range(3, 20):
        w = ring_weights(k)
        assert len(w) == k and w.sum() == pytest.approx(0.25)  # with the centre's 3/4: affine
        assert np.allclose(w[1:], w[1:][::-1])  # symmetric about the edge
    assert np.allclose(ring_weights(3), [5 / 12, -1 / 12, -1 / 12])
    assert np.allclose(ring_weights(4), [3 / 8, 0, -1 / 8, 0])


def test_butterfly_reproduces_cubics_on_a_regular_lattice():
    g = grid(8, 8)
    x, y = g.positions[:, 0], g.positions[:, 1]
    f = lambda x, y: 0.3 * x**3 - 0.2 * x * x * y + 0.5 * y**3 + x * y - 0.7 * x + 0.1  # noqa: E731
    m = TriMesh(np.stack([x, y, f(x, y)], 1), g.faces)
    out = butterfly_subdivide(m, 1)
    he = HalfEdgeMesh(m)
    val, bnd, e = he.valence(), he.boundary_vertex_mask(), he.edges
    regular = ~bnd[e[:, 0]] & ~bnd[e[:, 1]] & (val[e[:, 0]] == 6) & (val[e[:, 1]] == 6)
    new = out.positions[m.n_vertices :][regular]
    mid = 0.5 * (m.positions[e[regular, 0]] + m.positions[e[regular, 1]])
    assert regular.sum() > 50
    assert np.abs(new[:, 2] - f(mid[:, 0], mid[:, 1])).max() < 1e-13
    # the boundary four-point rule is exact for cubics along a straight boundary too
    straight = (he.edge_face_count == 1) & (np.abs(np.abs(m.positions[e[:, 0], 1]) - 1) < 1e-12) & (
        np.abs(m.positions[e[:, 0], 1] - m.positions[e[:, 1], 1]) < 1e-12
    )
    inner_x = np.abs(0.5 * (m.positions[e[:, 0], 0] + m.positions[e[:, 1], 0])) < 0.7
    sel = straight & inner_x
    mid = 0.5 * (m.positions[e[sel, 0]] + m.positions[e[sel, 1]])
    assert sel.sum() > 0 and np.abs(out.positions[m.n_vertices :][sel, 2] - f(mid[:, 0], mid[:, 1])).max() < 1e-13


def test_butterfly_extraordinary_rules_closed_forms():
    # octahedron, valence 4 at both ends of edge (x, y): the ring of x from y is y, ±z, -y, ∓z, so
    # 3/4 x + 3/8 y - 1/8 (-y) = 3/4 x + 1/2 y; averaged with the same from y: 5/8 (x + y)
    octa = octahedron()
    out = butterfly_subdivide(octa, 1)
    e = HalfEdgeMesh(octa).edges
    mid = 0.5 * (octa.positions[e[:, 0]] + octa.positions[e[:, 1]])
    assert np.allclose(out.positions[6:], 1.25 * mid, atol=1e-15)
    # regular tetrahedron, valence 3: 3/4 a + 5/12 b - 1/12 (c + d) with c + d = -(a + b),
    # i.e. 5/6 a + 1/2 b; averaged over both ends: 2/3 (a + b)
    p = np.array([(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)], dtype=float)
    tet = TriMesh(p, [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)])
    assert tet.signed_volume() > 0
    out = butterfly_subdivide(tet, 1)
    e = HalfEdgeMesh(tet).edges
    assert np.allclose(out.positions[4:], 2 / 3 * (p[e[:, 0]] + p[e[:, 1]]), atol=1e-15)


def test_butterfly_on_the_icosahedron_is_symmetric():
    out = butterfly_subdivide(icosahedron(), 1)
    r = np.linalg.norm(out.positions, axis=1)
    assert np.ptp(r[:12]) == 0 and np.ptp(r[12:]) < 1e-12 and r[12] != pytest.approx(r[0])


# ---------------------------------------------------------------------------------------------
# √3


def test_sqrt3_alpha_and_one_step():
    assert sqrt3_alpha(6) == pytest.approx(1 / 3)
    n = np.arange(3, 20)
    assert np.allclose(sqrt3_alpha(n) / n, (4 - 2 * np.cos(2 * np.pi / n)) / (9 * n))  # the β(n)
    ico = icosahedron()
    out = sqrt3_subdivide(ico, 1)
    assert (out.n_vertices, out.n_faces) == (12 + 20, 60)
    a = sqrt3_alpha(5)
    ring = ico.positions[HalfEdgeMesh(ico).vertex_neighbors()[1].reshape(12, 5)].sum(axis=1)
    assert np.allclose(out.positions[:12], (1 - a) * ico.positions + a / 5 * ring, atol=1e-15)
    assert np.allclose(out.positions[12:], ico.positions[ico.faces].mean(axis=1), atol=1e-15)
    # every old edge was flipped: no old edge survives, each new edge joins old-new or new-new
    e = mesh_stats(out)
    old_edges = {tuple(x) for x in ico.edges().tolist()}
    assert not old_edges & {tuple(x) for x in out.edges().tolist()} and e.n_edges == 90


def test_sqrt3_two_steps_trisect_the_boundary():
    g = grid(3, 3)
    s0 = mesh_stats(g)
    one, two = list(subdivide_levels(g, "sqrt3", 2))
    assert mesh_stats(one).n_boundary_edges == s0.n_boundary_edges  # odd step: boundary kept
    assert np.array_equal(one.positions[: g.n_vertices][HalfEdgeMesh(g).boundary_vertex_mask()],
                          g.positions[HalfEdgeMesh(g).boundary_vertex_mask()])
    assert mesh_stats(two).n_boundary_edges == 3 * s0.n_boundary_edges  # even step: trisected
    assert np.abs(two.positions[:, 2]).max() == 0  # a plane stays a plane
    assert two.n_faces == predict_faces("sqrt3", g, 2) == 9 * g.n_faces + 2 * s0.n_boundary_edges


# ---------------------------------------------------------------------------------------------
# errors and the face-count predictor


def test_triangle_schemes_refuse_polygons_with_a_hint():
    for scheme in ("loop", "butterfly", "sqrt3"):
        with pytest.raises(GeometryError, match=r"face 0 has 4.*Triangulate.*Catmull-Clark"):
            subdivide(QUAD_CUBE, scheme)
    assert subdivide(QUAD_CUBE.to_trimesh(), "loop").n_faces == 48  # after triangulating: fine


def test_non_manifold_edge_is_refused_by_every_scheme():
    p = np.array([(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1)], dtype=float)
    book = TriMesh(p, [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    for scheme in SCHEMES:
        with pytest.raises(GeometryError, match=r"edge \(0, 1\) is shared by 3 faces \[0, 1, 2\]"):
            subdivide(book, scheme)


def test_walking_schemes_refuse_bad_orientation_and_bowties():
    c = cube()
    faces = c.faces.copy()
    faces[0] = faces[0, ::-1]
    for scheme in ("butterfly", "sqrt3"):
        with pytest.raises(GeometryError, match="consistently oriented"):
            subdivide(TriMesh(c.positions, faces), scheme)
        points = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (-1, 0, 0), (-1, -1, 0)], float)
        bowtie = TriMesh(points, [(0, 1, 2), (0, 3, 4)])
        pattern = "vertex 0 form 2 separate fans" if scheme == "butterfly" else "vertex 0 is on 4 boundary edges"
        with pytest.raises(GeometryError, match=pattern):
            subdivide(bowtie, scheme)


def test_bad_arguments():
    with pytest.raises(GeometryError, match="unknown subdivision scheme 'kobbelt-4-8'; valid: midpoint"):
        subdivide(cube(), "kobbelt-4-8")
    with pytest.raises(GeometryError, match="levels must be an integer in 0..12"):
        subdivide(cube(), "loop", -1)
    with pytest.raises(GeometryError, match="levels"):
        subdivide(cube(), "loop", 1.5)
    assert scheme_name("Catmull_Clark") == scheme_name("cc") == "catmull-clark" and scheme_name("√3") == "sqrt3"
    assert subdivide(cube(), "loop", 0).n_faces == 12


def test_predictor_and_budget():
    assert predict_faces("loop", 20, 3) == 20 * 64
    assert predict_faces("catmull-clark", 6, 2) == 96
    assert predict_faces("sqrt3", 20, 2) == 180
    assert predict_faces("midpoint", CAGE, 1) == CAGE.n_corners and predict_faces("midpoint", cube(), 1) == 48
    assert predict_faces("butterfly", BUNNY, 0) == BUNNY.n_faces
    assert max_level("loop", icosahedron(), 100_000) == 6  # 20 * 4^6 = 81,920
    with pytest.raises(GeometryError, match=r"loop level 7 would make 327,680 faces, over the budget of 100,000; "
                                            r"the highest level within it is 6"):
        subdivide(icosahedron(), "loop", 7, max_faces=100_000)
    with pytest.raises(GeometryError):
        predict_faces("loop", cube(), -1)
