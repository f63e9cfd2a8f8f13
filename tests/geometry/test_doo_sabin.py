"""Doo-Sabin (Doo & Sabin 1978) against closed forms and an independent implementation: face
counts F + E + V, V' = corners, χ, the biquadratic B-spline surface on a regular grid (exact at
face centres, converging at vertices), the cube's smooth limit, the boundary rule, and a
plain-Python per-face / per-edge / per-vertex reference written here."""

from math import cos, pi
from pathlib import Path

import numpy as np
import pytest

from geometry.connectivity import edge_table, face_adjacency
from geometry.errors import GeometryError
from geometry.meshcheck import mesh_stats
from geometry.mesh import TriMesh
from geometry.obj import read_obj
from geometry.polymesh import PolyMesh, as_polymesh
from geometry.primitives import cube, grid, icosahedron, tetrahedron
from geometry.subdivision import SCHEMES, predict_faces, scheme_name, subdivide, subdivide_levels
from geometry.subdivision.doo_sabin import doo_sabin_points, doo_sabin_subdivide, doo_sabin_weights

ASSETS = Path(__file__).resolve().parents[2] / "assets"
CAGE = read_obj(ASSETS / "spot" / "spot_control_mesh.obj").to_polymesh()
SUZANNE = read_obj(ASSETS / "suzanne.obj").to_polymesh()  # quads and triangles, 4 boundary loops
BUNNY = read_obj(ASSETS / "bunny.obj").to_trimesh()
SPOT_QUADS = read_obj(ASSETS / "spot" / "spot_quadrangulated.obj").to_polymesh()

from test_subdivision import QUAD_CUBE, quad_grid  # noqa: E402 (the same fixtures as the other schemes)


def house():
    """A closed cube with a pyramid roof: four quads, a square floor, four triangles."""
    p = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1), (0.5, 0.5, 1.6)]
    faces = [(0, 3, 2, 1), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7),
             (4, 5, 8), (5, 6, 8), (6, 7, 8), (7, 4, 8)]
    return PolyMesh.from_faces(np.array(p, float), faces)


def open_flower():
    """An open mesh with a pentagon in the middle, quads around it and triangles on the rim."""
    ang = 2 * np.pi * np.arange(5) / 5
    inner = np.stack([np.cos(ang), np.sin(ang), np.zeros(5)], 1)
    outer = np.stack([2 * np.cos(ang), 2 * np.sin(ang), 0.3 * np.ones(5)], 1)
    tips = np.stack([2.8 * np.cos(ang + np.pi / 5), 2.8 * np.sin(ang + np.pi / 5), 0.1 * np.ones(5)], 1)
    p = np.concatenate([inner, outer, tips])
    faces = [tuple(range(5))]
    faces += [(k, 5 + k, 5 + (k + 1) % 5, (k + 1) % 5) for k in range(5)]
    faces += [(5 + k, 10 + k, 5 + (k + 1) % 5) for k in range(5)]
    return PolyMesh.from_faces(p, faces)


# ---------------------------------------------------------------------------------------------
# an independent reference: plain Python, one face, edge and vertex at a time


def reference_doo_sabin(mesh):
    """Doo-Sabin from the definition: new vertex k = the k-th face corner (faces in order),
    face faces, an edge quad per interior edge, a vertex face per interior vertex walked
    around the vertex with directed-edge lookups. Returns (positions, list of faces)."""
    poly = as_polymesh(mesh)
    p = poly.positions.tolist()
    faces = [poly.face(f).tolist() for f in range(poly.n_faces)]
    corner_id, points, directed = {}, [], {}
    for f, face in enumerate(faces):
        n = len(face)
        for i in range(n):
            corner_id[f, i] = len(points)
            directed[face[i], face[(i + 1) % n]] = (f, i)
            point = [0.0, 0.0, 0.0]
            for j in range(n):
                a = (n + 5) / (4 * n) if i == j else (3 + 2 * cos(2 * pi * (i - j) / n)) / (4 * n)
                for d in range(3):
                    point[d] += a * p[face[j]][d]
            points.append(point)
    out = [[corner_id[f, i] for i in range(len(face))] for f, face in enumerate(faces)]
    for (a, b), (f, i) in directed.items():
        if a < b and (b, a) in directed:
            g, j = directed[b, a]
            nf, ng = len(faces[f]), len(faces[g])
            # f runs a -> b, g runs b -> a; the quad runs against both sides
            out.append([corner_id[f, (i + 1) % nf], corner_id[f, i], corner_id[g, (j + 1) % ng], corner_id[g, j]])
    at_vertex = {}
    for f, face in enumerate(faces):
        for i, v in enumerate(face):
            at_vertex.setdefault(v, []).append((f, i))
    for v in sorted(at_vertex):
        corners = at_vertex[v]
        ring, (f, i) = [], corners[0]
        for _ in range(len(corners)):
            ring.append(corner_id[f, i])
            u = faces[f][i - 1]  # the previous vertex of face f
            if (v, u) not in directed:
                ring = None  # a boundary vertex: no vertex face
                break
            f, i = directed[v, u]
        if ring is not None and (f, i) == corners[0] and len(ring) >= 3:  # a 2-gon collapses
            out.append(ring)
    return np.array(points), out


def canonical(faces):
    """Faces as a sorted list of cycles, each rotated to start at its smallest index."""
    out = []
    for face in faces:
        face = list(face)
        k = face.index(min(face))
        out.append(tuple(face[k:] + face[:k]))
    return sorted(out)


def faces_of(poly: PolyMesh):
    return [poly.face(f).tolist() for f in range(poly.n_faces)]


@pytest.mark.parametrize(
    "mesh",
    [QUAD_CUBE, house(), open_flower(), quad_grid(3, np.arange(16.0).reshape(4, 4) % 3), tetrahedron(),
     grid(3, 2), CAGE, SUZANNE],
    ids=["cube", "house", "open-flower", "quad-grid", "tetrahedron", "tri-grid", "spot-cage", "suzanne"],
)
def test_same_mesh_as_the_reference(mesh):
    for level in range(2 if as_polymesh(mesh).n_faces < 200 else 1):
        points, faces = reference_doo_sabin(mesh)
        mesh = doo_sabin_subdivide(mesh, 1)
        assert np.abs(mesh.positions - points).max() <= 1e-12
        assert canonical(faces_of(mesh)) == canonical(faces)


def test_weights_are_the_published_masks():
    assert np.allclose(doo_sabin_weights(4) * 16, [[9, 3, 1, 3], [3, 9, 3, 1], [1, 3, 9, 3], [3, 1, 3, 9]])
    assert np.allclose(doo_sabin_weights(3) * 12, [[8, 2, 2], [2, 8, 2], [2, 2, 8]])
    for n in range(3, 12):
        w = doo_sabin_weights(n)
        assert np.allclose(w.sum(axis=1), 1) and np.allclose(w, w.T)
    # the per-face-sum evaluation equals the n x n mask, for mixed faces
    m = house()
    new = doo_sabin_points(m)
    for f in range(m.n_faces):
        o = m.face_offsets[f]
        assert np.allclose(new[o : o + m.face_sizes[f]], doo_sabin_weights(m.face_sizes[f]) @ m.positions[m.face(f)],
                           rtol=0, atol=1e-14)


# ---------------------------------------------------------------------------------------------
# counts and topology

CLOSED = {"cube": QUAD_CUBE, "tri-cube": cube(), "icosahedron": icosahedron(), "house": house(),
          "spot-cage": CAGE, "spot-quads": SPOT_QUADS, "bunny": BUNNY}


@pytest.mark.parametrize("name", CLOSED)
def test_closed_meshes_make_a_face_per_face_edge_and_vertex(name):
    mesh = CLOSED[name]
    levels = 1 if name in ("bunny", "spot-quads") else 3
    poly = as_polymesh(mesh)
    chi = mesh_stats(poly).euler_characteristic
    for level, out in enumerate(subdivide_levels(mesh, "doo-sabin", levels), start=1):
        e = len(poly.edges())
        assert out.n_faces == poly.n_faces + e + poly.n_vertices == predict_faces("doo-sabin", mesh, level)
        assert out.n_vertices == poly.n_corners
        # the face faces first, with the old sizes; then E quads; then vertex faces of the valences
        f = poly.n_faces
        assert np.array_equal(out.face_sizes[:f], poly.face_sizes)
        assert (out.face_sizes[f : f + e] == 4).all()
        assert np.array_equal(np.sort(out.face_sizes[f + e :]), np.sort(np.bincount(poly.face_indices)))
        s = mesh_stats(out)
        assert s.euler_characteristic == chi and s.is_manifold and s.is_consistently_oriented
        assert s.n_boundary_edges == 0 and len(s.degenerate_faces) == 0
        # from level 1 on every vertex has four faces
        assert (np.bincount(out.face_indices) == 4).all()
        poly = out


def test_open_meshes_keep_chi_and_their_boundary_loops():
    for mesh in (open_flower(), SUZANNE, grid(4, 3), quad_grid(4, np.zeros((5, 5)))):
        s0 = mesh_stats(mesh)
        for level, out in enumerate(subdivide_levels(mesh, "doo-sabin", 2), start=1):
            s = mesh_stats(out)
            assert out.n_faces == predict_faces("doo-sabin", mesh, level)
            assert s.euler_characteristic == s0.euler_characteristic
            assert s.n_boundary_loops == s0.n_boundary_loops and s.n_components == s0.n_components
            assert s.is_manifold and s.is_consistently_oriented


def test_boundary_edges_and_vertices_make_no_faces():
    """The documented rule: F' = F + interior edges + interior vertices, and the new boundary
    vertices are exactly the new points of the corners at old boundary vertices."""
    for mesh in (open_flower(), quad_grid(3, np.zeros((4, 4))), SUZANNE):
        poly = as_polymesh(mesh)
        et = edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices)
        on_boundary = np.zeros(poly.n_vertices, dtype=bool)
        on_boundary[et.edges[et.face_count == 1].reshape(-1)] = True
        interior_edges = int(np.count_nonzero(et.face_count == 2))
        out = doo_sabin_subdivide(mesh, 1)
        faces_at = np.bincount(poly.face_indices, minlength=poly.n_vertices)
        # (an interior vertex of two faces, as Suzanne has, would make a 2-gon: none)
        assert out.n_faces == poly.n_faces + interior_edges + int(np.count_nonzero(~on_boundary & (faces_at > 2)))
        et2 = edge_table(out.face_indices, out.face_sizes, out.n_vertices)
        new_boundary = np.zeros(out.n_vertices, dtype=bool)
        new_boundary[et2.edges[et2.face_count == 1].reshape(-1)] = True
        assert np.array_equal(new_boundary, on_boundary[poly.face_indices])
    # a single quad stays one (smaller) quad: 9/16, 3/16, 1/16 of its corners
    one = PolyMesh.from_faces(np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], float), [(0, 1, 2, 3)])
    out = doo_sabin_subdivide(one, 1)
    assert out.n_faces == 1 and np.allclose(out.positions, [(0.25, 0.25, 0), (0.75, 0.25, 0), (0.75, 0.75, 0),
                                                            (0.25, 0.75, 0)])


def test_registered_as_the_sixth_scheme():
    assert SCHEMES[-1] == "doo-sabin" and len(SCHEMES) == 6
    assert scheme_name("Doo Sabin") == scheme_name("doo_sabin") == scheme_name("ds") == "doo-sabin"
    one = subdivide(QUAD_CUBE, "doo-sabin", 2)
    levels = list(subdivide_levels(QUAD_CUBE, "doo-sabin", 2))
    assert np.array_equal(one.positions, levels[-1].positions)
    assert np.array_equal(one.face_indices, levels[-1].face_indices)
    assert subdivide(QUAD_CUBE, "doo-sabin", 0) is QUAD_CUBE
    assert predict_faces("doo-sabin", 6, 2) == 96  # a plain count: closed quads with V = F
    with pytest.raises(GeometryError, match="doo-sabin level 4 would make 1,538 faces, over the budget of 1,000; "
                                            "the highest level within it is 3"):
        subdivide(QUAD_CUBE, "doo-sabin", 4, max_faces=1000)


def test_refuses_what_it_cannot_walk():
    c = cube()
    faces = c.faces.copy()
    faces[0] = faces[0, ::-1]
    with pytest.raises(GeometryError, match="Doo-Sabin subdivision needs consistently oriented faces"):
        subdivide(TriMesh(c.positions, faces), "doo-sabin")
    # two tetrahedra sharing vertex 0: closed, but two fans there
    t = tetrahedron()
    p = np.concatenate([t.positions, t.positions[1:] * -1.0])
    second = np.where(t.faces == 0, 0, t.faces + 3)[:, ::-1]
    with pytest.raises(GeometryError, match="vertex 0 form 2 separate fans"):
        subdivide(TriMesh(p, np.concatenate([t.faces, second])), "doo-sabin")
    book = TriMesh(np.array([(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1)], float),
                   [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    with pytest.raises(GeometryError, match=r"edge \(0, 1\) is shared by 3 faces"):
        subdivide(book, "doo-sabin")


# ---------------------------------------------------------------------------------------------
# the limit surface


def quadratic_bspline(t):
    """The uniform quadratic B-spline centred at 0 (support [-3/2, 3/2])."""
    t = np.abs(t)
    return np.where(t <= 0.5, 0.75 - t * t, np.where(t <= 1.5, 0.5 * (t - 1.5) ** 2, 0.0))


def biquadratic_height(h, x, y):
    """z of the tensor-product quadratic B-spline surface of the net (i, j, h[i, j]) over (x, y):
    the basis reproduces x and y, so the surface is the graph of Σ h_ij B(x - i) B(y - j)."""
    i = np.arange(h.shape[0])
    bx = quadratic_bspline(x[:, None] - i[None, :])
    by = quadratic_bspline(y[:, None] - i[None, :])
    return np.einsum("ki,ij,kj->k", bx, h, by)


def test_a_regular_grid_converges_to_the_biquadratic_bspline_surface():
    n = 8
    rng = np.random.default_rng(7)
    h = rng.uniform(-1, 1, (n + 1, n + 1))
    mesh = quad_grid(n, h)
    errors = []
    for level, out in enumerate(subdivide_levels(mesh, "doo-sabin", 5), start=1):
        assert out.is_quads
        # each quad's centre is a knot point of the refined spline: exactly on the surface
        q = out.positions[out.face_indices].reshape(-1, 4, 3).mean(axis=1)
        inside = (q[:, :2] >= 0.5).all(axis=1) & (q[:, :2] <= n - 0.5).all(axis=1)
        assert inside.sum() > 10
        assert np.abs(q[inside, 2] - biquadratic_height(h, q[inside, 0], q[inside, 1])).max() <= 1e-12
        # x, y stay affine in the parameters: the vertices converge onto the graph as O(4^-level)
        p = out.positions
        inside = (p[:, :2] >= 1).all(axis=1) & (p[:, :2] <= n - 1).all(axis=1)
        errors.append(np.abs(p[inside, 2] - biquadratic_height(h, p[inside, 0], p[inside, 1])).max())
    assert errors[-1] < 5e-3
    assert all(b < a / 3 for a, b in zip(errors, errors[1:])), errors


def normal_angles(poly: PolyMesh) -> np.ndarray:
    """Angles (degrees) between the normals of every two faces sharing an edge."""
    n = poly.area_vectors()
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    et = edge_table(poly.face_indices, poly.face_sizes, poly.n_vertices)
    pairs = face_adjacency(et, poly.face_sizes)
    return np.degrees(np.arccos(np.clip((n[pairs[:, 0]] * n[pairs[:, 1]]).sum(1), -1, 1)))


def test_the_cube_limit_is_smooth():
    levels = list(subdivide_levels(QUAD_CUBE, "doo-sabin", 5))
    worst = [normal_angles(m).max() for m in levels]
    assert worst[0] > 20  # level 1: the corner triangles still meet their neighbours at a crease
    # a crease would keep its angle; here it falls towards half per level (a tangent-continuous limit)
    assert worst[4] < 8 and worst[4] < worst[0] / 6, worst
    assert all(b < 0.7 * a for a, b in zip(worst, worst[1:])), worst
    # the limit stays inside the cube (touching it at the face centres) and symmetric
    p = levels[-1].positions
    assert np.abs(p).max() <= 1 and np.allclose(np.sort(p[:, 0]), np.sort(-p[:, 0]))
    assert levels[-1].signed_volume() > 0


def test_twins_by_construction_equal_the_sorted_edge_table():
    """Levels after the first skip the edge sort: the half-edge twins the step writes down are
    the ones an edge table of its output finds (after a 2-face vertex the next step sorts)."""
    from geometry.subdivision.doo_sabin import _step, _twins

    for mesh in (QUAD_CUBE, house(), open_flower(), SUZANNE, CAGE, grid(4, 3)):
        poly = as_polymesh(mesh)
        twin = _twins(poly, True)
        for _ in range(3):
            poly, built = _step(poly, twin)
            twin = _twins(poly, False)
            assert built is None or np.array_equal(built(), twin)


# ---------------------------------------------------------------------------------------------
# a peer: COMPAS's mesh_subdivide_doosabin (pure Python; the same weights and the same boundary
# rule: no face for boundary edges and vertices). Optional, skipped where compas is missing.


@pytest.mark.parametrize("name", ["cube", "house", "open-flower", "quad-grid", "spot-cage"])
def test_same_mesh_as_compas(name):
    compas_mesh = pytest.importorskip("compas.datastructures").Mesh
    from compas.datastructures.mesh.subdivision import mesh_subdivide_doosabin

    mesh = {"cube": QUAD_CUBE, "house": house(), "open-flower": open_flower(),
            "quad-grid": quad_grid(3, np.arange(16.0).reshape(4, 4) % 3), "spot-cage": CAGE}[name]
    levels = 1 if name == "spot-cage" else 2
    ours = doo_sabin_subdivide(mesh, levels)
    theirs = mesh_subdivide_doosabin(compas_mesh.from_vertices_and_faces(mesh.positions.tolist(), faces_of(mesh)),
                                     k=levels)
    keys = list(theirs.vertices())
    p = np.array([theirs.vertex_coordinates(k) for k in keys])
    index = {k: i for i, k in enumerate(keys)}
    faces = [[index[k] for k in theirs.face_vertices(f)] for f in theirs.faces()]
    assert len(p) == ours.n_vertices and len(faces) == ours.n_faces
    # COMPAS lists vertex faces before edge faces, so from level 2 on its points are numbered
    # otherwise: match them by position (a bijection within 1e-12), then compare the faces
    from scipy.spatial import cKDTree

    dist, ours_of = cKDTree(ours.positions).query(p)
    assert dist.max() <= 1e-12 and len(set(ours_of.tolist())) == len(p)
    assert canonical([[int(ours_of[k]) for k in f] for f in faces]) == canonical(faces_of(ours))
