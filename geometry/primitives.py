"""Closed, outward-oriented (CCW seen from outside) primitive meshes, plus an open grid.

The octahedron and icosahedron are built from their vertex sets: the faces of a
convex regular deltahedron are exactly the vertex triples that are pairwise at
the edge length, so no face table has to be typed in. The icosphere repeats the
1->4 midpoint split (the topological step of Loop 1987 subdivision) and pushes
each new vertex out to the sphere; the UV sphere is the course's
latitude/longitude sphere drawn with triangle strips and fans.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

from .grid import grid_triangles
from .mesh import StripFanMesh, TriMesh
from .validate import integer, positive

MAX_ICOSPHERE_LEVEL = 8
MAX_GRID_CELLS = 4096
MAX_UV_LATITUDES = 4096
MAX_UV_LONGITUDES = 4096

_TETRAHEDRON = np.array(
    [
        (-0.363322, -0.387725, 0.859330),
        (-0.550290, -0.387725, -0.682297),
        (-0.038214, 0.990508, -0.126177),
        (0.951827, -0.215059, -0.050857),
    ]
)


def _outward(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Flip faces whose normal points towards the vertex centroid (valid for convex solids)."""
    p0, p1, p2 = (positions[faces[:, k]] for k in range(3))
    centre = positions.mean(axis=0)
    inward = np.einsum("ij,ij->i", np.cross(p1 - p0, p2 - p0), p0 + p1 + p2 - 3.0 * centre) < 0
    faces = faces.copy()
    faces[inward] = faces[inward][:, [0, 2, 1]]
    return faces


def _deltahedron(positions: np.ndarray) -> TriMesh:
    """Faces of a convex regular deltahedron: vertex triples pairwise at the edge length."""
    d = np.linalg.norm(positions[:, None] - positions[None], axis=-1)
    edge_len = d[d > 0].min()
    adjacent = np.abs(d - edge_len) <= 1e-9 * edge_len
    tri = np.array(list(combinations(range(len(positions)), 3)), dtype=np.int64)
    a, b, c = tri.T
    faces = tri[adjacent[a, b] & adjacent[b, c] & adjacent[a, c]]
    return TriMesh(positions, _outward(positions, faces))


def tetrahedron() -> TriMesh:
    """The course's tetrahedron, with its fixed vertex table (roughly unit size, not regular).

    Every vertex triple of a tetrahedron is a face; only the winding has to be chosen.
    """
    faces = np.array(list(combinations(range(4), 3)), dtype=np.int64)
    return TriMesh(_TETRAHEDRON.copy(), _outward(_TETRAHEDRON, faces))


def cube(size=1.0) -> TriMesh:
    """Axis-aligned cube of edge length `size` centred at the origin: 8 vertices, 12 triangles."""
    h = positive(size, "size") / 2.0
    bits = np.arange(8)
    # vertex k has x, y, z = bits 0, 1, 2 of k (0 -> -h, 1 -> +h)
    positions = h * (2.0 * np.stack([bits & 1, (bits >> 1) & 1, (bits >> 2) & 1], axis=1) - 1.0)
    # each square face as a CCW quad seen from outside, split along its (q0, q2) diagonal
    quads = np.array(
        [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)],
        dtype=np.int64,
    )
    faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    return TriMesh(positions, faces)


def octahedron(radius=1.0) -> TriMesh:
    """Regular octahedron with its 6 vertices on the axes at distance `radius`."""
    r = positive(radius, "radius")
    return _deltahedron(r * np.concatenate([np.eye(3), -np.eye(3)]))


def icosahedron(radius=1.0) -> TriMesh:
    """Regular icosahedron: vertices (0, ±1, ±φ) and cyclic permutations, scaled to `radius`."""
    r = positive(radius, "radius")
    phi = (1.0 + np.sqrt(5.0)) / 2.0
    s = np.array([(a, b) for a in (-1.0, 1.0) for b in (-phi, phi)])  # (±1, ±φ)
    zero = np.zeros((4, 1))
    # the three golden rectangles, in the yz, zx and xy planes
    p = np.concatenate(
        [np.hstack([zero, s]), np.hstack([s[:, 1:], zero, s[:, :1]]), np.hstack([s, zero])]
    )
    p *= r / np.linalg.norm(p[0])
    return _deltahedron(p)


def _subdivide_to_sphere(positions: np.ndarray, faces: np.ndarray, radius: float):
    """One 1->4 split (the subdivision core's, Loop 1987 topology): a vertex per unique edge,
    shared by its two faces, at the edge's midpoint pushed out to the sphere."""
    from .subdivision._topology import TriTopology

    t = TriTopology.build(faces, len(positions), "icosphere")
    mid = positions[t.edges[:, 0]] + positions[t.edges[:, 1]]
    mid *= radius / np.linalg.norm(mid, axis=1, keepdims=True)
    return np.concatenate([positions, mid]), t.split_faces()


def icosphere(level: int, radius=1.0) -> TriMesh:
    """Icosahedron refined `level` times by 1->4 midpoint splits projected to the sphere.

    20·4^level triangles, 10·4^level + 2 vertices; level 6 gives 81920 triangles.
    """
    level = integer(level, "level", 0, MAX_ICOSPHERE_LEVEL)
    r = positive(radius, "radius")
    base = icosahedron(r)
    positions, faces = base.positions, base.faces
    for _ in range(level):
        positions, faces = _subdivide_to_sphere(positions, faces, r)
    return TriMesh(positions, faces)


def grid(nx=10, ny=10, size=2.0) -> TriMesh:
    """Open flat square grid of side `size` in the z=0 plane, centred at the origin, facing +z.

    (nx+1)(ny+1) vertices, row-major (vertex (i, j) at index j*(nx+1) + i); 2·nx·ny triangles.
    """
    nx = integer(nx, "nx", 1, MAX_GRID_CELLS)
    ny = integer(ny, "ny", 1, MAX_GRID_CELLS)
    s = positive(size, "size")
    x, y = np.meshgrid(np.linspace(-s / 2, s / 2, nx + 1), np.linspace(-s / 2, s / 2, ny + 1))
    positions = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    return TriMesh(positions, grid_triangles(nx, ny, paired=False))


def uv_sphere(latitudes: int, longitudes: int, radius=1.0) -> StripFanMesh:
    """The course's UV sphere as strips and fans, with exact normals.

    M = `latitudes` circles of N = `longitudes` points, r_i = R sin(iπ/(M+1)),
    z_i = -R cos(iπ/(M+1)), i = 1..M, P_ij = (r_i cos 2πj/N, r_i sin 2πj/N, z_i) at
    index (i-1)·N + j, then the poles (0,0,-R) at M·N and (0,0,+R) at M·N+1. One strip
    per band between circles i and i+1, one fan per pole; the seam is closed by
    wrapping j = N to j = 0 in the index buffers, so no vertex is duplicated.
    """
    m = integer(latitudes, "latitudes", 1, MAX_UV_LATITUDES)
    n = integer(longitudes, "longitudes", 3, MAX_UV_LONGITUDES)
    r = positive(radius, "radius")

    theta = np.arange(1, m + 1) * np.pi / (m + 1)
    phi = np.arange(n) * 2.0 * np.pi / n
    ring_r = r * np.sin(theta)[:, None]
    rings = np.stack(
        [
            ring_r * np.cos(phi),
            ring_r * np.sin(phi),
            np.broadcast_to(-r * np.cos(theta)[:, None], (m, n)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    positions = np.concatenate([rings, [(0.0, 0.0, -r), (0.0, 0.0, r)]])
    south, north = m * n, m * n + 1

    # ring[i, j] for j = 0..N, wrapping the last column back to j = 0
    ring = np.arange(m * n, dtype=np.int64).reshape(m, n)
    ring = np.concatenate([ring, ring[:, :1]], axis=1)
    # Strip for the band above circle i: upper, lower, upper, lower, ... with j increasing.
    # Seen from outside, j grows to the right and z upwards, so (U_j, L_j, U_{j+1}) is CCW,
    # and the strip's alternating rule keeps the rest CCW.
    strips = np.stack([ring[1:], ring[:-1]], axis=2).reshape(m - 1, 2 * (n + 1))
    # Fans: the north fan runs with j (CCW seen from above), the south one against it.
    fans = [
        np.concatenate([[south], ring[0, ::-1]]),
        np.concatenate([[north], ring[-1]]),
    ]
    normals = positions / r
    return StripFanMesh(positions, list(strips), fans, normals)
