"""Discrete curvatures of triangle meshes (Meyer, Desbrun, Schröder & Barr 2003).

- Mean curvature normal Hn_i = −(1/2) (M⁻¹ L p)_i with L the cotangent Laplacian and M the mixed
  Voronoi areas (laplacian.py): L p points into a convex surface, so −Lp/2 points outward, of
  length 1/R on a sphere of radius R. The signed mean curvature H takes the sign of Hn · n (n the
  area-weighted vertex normal): positive where the surface bends away from n.
- Gaussian curvature as the angle defect over the mixed area, K_i = (2π − Σ_f θ_f,i) / A_i.
- Principal curvatures κ1,2 = H ± √max(H² − K, 0) (Meyer et al. 2003, §5).
- Principal directions (`principal_directions`): the curvature tensor per face fitted to the
  change of the vertex normals along its edges, averaged to the vertices in their tangent planes
  (Rusinkiewicz 2004, "Estimating curvatures and their derivatives on triangle meshes"); its
  eigenvalues are a second estimate of κ1,2 and its eigenvectors the directions.

Boundary vertices: their angle sum measures the boundary's turning, not the surface's bending,
so they are *excluded* from the pointwise curvatures (NaN there) and `angle_defect` gives them
the integrated geodesic curvature π − Σθ instead. Gauss–Bonnet then holds exactly for the
discrete quantities: Σ_interior (2π − Σθ) + Σ_boundary (π − Σθ) = 2πχ (`total_curvature`).
Vertices no face uses are NaN as well.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .laplacian import (Topology, VertexFlags, as_trimesh, corner_angle_sums, corner_cotangents, cotangent_operators,
                        edge_vectors, mixed_areas, vertex_flags)
from .mesh import TriMesh
from .normals import vertex_normals


def angle_sums(mesh: TriMesh) -> np.ndarray:
    """(V,) the sum of the interior angles of the faces at each vertex."""
    mesh = as_trimesh(mesh)
    return corner_angle_sums(mesh.positions, mesh.faces, mesh.n_vertices)


def _angle_sums(mesh: TriMesh, cot: np.ndarray, dbl: np.ndarray) -> np.ndarray:
    # θ = atan2(1, cot θ) is atan2(sin, cos) scaled by 1/sin > 0: accurate near 0 and π, where
    # acos of a dot product is not; a zero-area face has no angles (0, as in normals.py)
    angles = np.arctan2(1.0, cot)
    angles[dbl == 0] = 0.0
    return np.bincount(mesh.faces.ravel(), weights=angles.ravel(), minlength=mesh.n_vertices)


def _flags(mesh: TriMesh, topo) -> Topology | VertexFlags:
    # the boundary test alone is a value sort of the edge keys; the full topology is not needed
    return topo if topo is not None else vertex_flags(mesh)


def _defect(t, sums: np.ndarray) -> np.ndarray:
    full = np.where(t.boundary, np.pi, 2 * np.pi)
    full[t.unused] = 0.0
    return full - sums


def angle_defect(mesh: TriMesh, topo: Topology | None = None) -> np.ndarray:
    """(V,) integrated curvature: 2π − Σθ at interior vertices (Gaussian curvature, integrated),
    π − Σθ at boundary vertices (geodesic curvature of the boundary, integrated); 0 where unused."""
    mesh = as_trimesh(mesh)
    return _defect(_flags(mesh, topo), angle_sums(mesh))


class TotalCurvature(NamedTuple):
    interior: float  # Σ over interior vertices of 2π − Σθ
    boundary: float  # Σ over boundary vertices of π − Σθ (geodesic curvature)

    @property
    def total(self) -> float:
        """Equals 2πχ (discrete Gauss–Bonnet)."""
        return self.interior + self.boundary


def total_curvature(mesh: TriMesh) -> TotalCurvature:
    """The two terms of the discrete Gauss–Bonnet theorem (their sum is 2πχ)."""
    mesh = as_trimesh(mesh)
    t = vertex_flags(mesh)
    d = angle_defect(mesh, t)
    return TotalCurvature(float(d[~t.boundary].sum()), float(d[t.boundary].sum()))


def gaussian_curvature(mesh: TriMesh, topo: Topology | None = None) -> np.ndarray:
    """(V,) Gaussian curvature, angle defect / mixed Voronoi area (Meyer et al. 2003); NaN at
    boundary and unused vertices (excluded, see the module docstring). `topo`: the connectivity
    facts if already known (SmoothingOperators.topo; a smoothed mesh shares its input's).
    The angles and the areas come from one pass of corner cotangents."""
    mesh = as_trimesh(mesh)
    t = _flags(mesh, topo)
    cot, dbl, l2 = corner_cotangents(mesh.positions, mesh.faces)
    areas = np.bincount(mesh.faces.ravel(), weights=mixed_areas(cot, dbl, l2).ravel(), minlength=mesh.n_vertices)
    return _excluded(_defect(t, _angle_sums(mesh, cot, dbl)) / np.where(areas > 0, areas, 1.0), t)


def mean_curvature_normal(mesh: TriMesh, topo: Topology | None = None) -> np.ndarray:
    """(V, 3) mean curvature normal −(1/2) M⁻¹ L p (outward, length H, on a convex surface);
    NaN rows at boundary and unused vertices."""
    mesh = as_trimesh(mesh)
    t = _flags(mesh, topo)
    lap, areas = cotangent_operators(mesh)
    hn = (lap @ mesh.positions) / (-2.0 * np.where(areas > 0, areas, 1.0))[:, None]
    hn[t.boundary | t.unused] = np.nan
    return hn


def mean_curvature(mesh: TriMesh, topo: Topology | None = None) -> np.ndarray:
    """(V,) signed mean curvature |Hn| · sign(Hn · n), n the area-weighted vertex normal; 1/R on
    a sphere of radius R with outward faces. NaN at boundary and unused vertices."""
    hn = mean_curvature_normal(mesh, topo)
    n = vertex_normals(mesh.positions, mesh.faces, "area")
    return np.linalg.norm(hn, axis=1) * np.where(np.einsum("ij,ij->i", hn, n) < 0, -1.0, 1.0)


class PrincipalCurvatures(NamedTuple):
    k1: np.ndarray  # (V,) the larger
    k2: np.ndarray  # (V,) the smaller


def principal_curvatures(mesh: TriMesh, topo: Topology | None = None) -> PrincipalCurvatures:
    """κ1,2 = H ± √max(H² − K, 0) from the discrete H and K (Meyer et al. 2003, §5: where the
    discrete H² < K the two are taken equal). NaN at boundary and unused vertices."""
    mesh = as_trimesh(mesh)
    t = _flags(mesh, topo)
    h = mean_curvature(mesh, t)
    k = gaussian_curvature(mesh, t)
    root = np.sqrt(np.maximum(h * h - k, 0.0))
    return PrincipalCurvatures(h + root, h - root)


def _excluded(values: np.ndarray, t: Topology) -> np.ndarray:
    values[t.boundary | t.unused] = np.nan
    return values


class PrincipalFrame(NamedTuple):
    k1: np.ndarray  # (V,) the larger principal curvature (the tensor's eigenvalue)
    k2: np.ndarray  # (V,) the smaller
    d1: np.ndarray  # (V, 3) unit direction of k1, tangent (⟂ the vertex normal)
    d2: np.ndarray  # (V, 3) unit direction of k2: normal × d1, so (d1, d2, n) is right-handed


def principal_directions(mesh: TriMesh, topo: Topology | None = None) -> PrincipalFrame:
    """Principal curvatures and directions from the per-face curvature tensor (Rusinkiewicz 2004).

    Per face, in a basis (u, w) of its plane, the second fundamental form II = [[e, f], [f, g]]
    is the least-squares fit of II·(edge) = (change of the unit vertex normal along the edge) over
    its three edges (6 equations, 3 unknowns; the 3x3 normal equations solved in closed form).
    Each vertex then sums its faces' tensors, weighted by the corner's mixed Voronoi area, after
    rotating each face's basis into the vertex's tangent plane (the paper's rotate_coord_sys), and
    takes the eigenpairs of the 2x2 sum. The normals are Max's (exact on a sphere, as the paper
    uses). The sign follows the normals: a sphere with outward faces has κ = +1/R. NaN at
    boundary and unused vertices (as the other curvatures here).

    Every vector is held as three coordinate arrays (F,) or (V,): the per-face work is then
    whole-array products, several times faster than einsum over a trailing axis of 3."""
    mesh = as_trimesh(mesh)
    t = _flags(mesh, topo)
    p, f, n = mesh.positions, mesh.faces, mesh.n_vertices
    e = edge_vectors(p, f)  # (3 xyz, 3 edges, F): edge k runs corner k+1 -> k+2
    normals = np.ascontiguousarray(vertex_normals(p, f, "max").T)  # (3, V): Max 1999, exact on a sphere
    fc = [np.ascontiguousarray(f[:, k]) for k in range(3)]
    nc = [[normals[d].take(fc[k]) for d in range(3)] for k in range(3)]  # corner k's normal, by coordinate
    # the face's orthonormal basis: u along edge 0, nf = e0 × e1 normalized, w = nf × u
    e0, e1 = e[:, 0], e[:, 1]
    nf = _cross(e0, e1)
    area2 = _len(nf)
    ok = area2 > 0  # a zero-area face has no plane and adds nothing
    nf /= np.where(ok, area2, 1.0)
    u = e0 / np.where(ok, _len(e0), 1.0)
    w = _cross(nf, u)
    eu, ew, du, dw = (np.empty((3, len(f))) for _ in range(4))
    for k in range(3):
        dn = nc[(k + 2) % 3][0] - nc[(k + 1) % 3][0], nc[(k + 2) % 3][1] - nc[(k + 1) % 3][1], \
            nc[(k + 2) % 3][2] - nc[(k + 1) % 3][2]  # the normal's change along edge k
        eu[k], ew[k], du[k], dw[k] = _dot(e[:, k], u), _dot(e[:, k], w), _dot(dn, u), _dot(dn, w)
    # normal equations of [eu ew 0; 0 eu ew] (e f g)ᵀ = (du; dw) over the 3 edges:
    # [[a, b, 0], [b, a+c, b], [0, b, c]], determinant (a + c)(ac − b²), solved by its adjugate
    a, b, c = (eu * eu).sum(0), (eu * ew).sum(0), (ew * ew).sum(0)
    r1, r2, r3 = (eu * du).sum(0), (ew * du).sum(0) + (eu * dw).sum(0), (ew * dw).sum(0)
    det = (a + c) * (a * c - b * b)
    ok &= det > 0
    inv = np.where(ok, 1.0, 0.0) / np.where(ok, det, 1.0)
    c11, c12, c13, c22, c23, c33 = (a + c) * c - b * b, -b * c, b * b, a * c, -a * b, a * (a + c) - b * b
    ee = (c11 * r1 + c12 * r2 + c13 * r3) * inv
    ff = (c12 * r1 + c22 * r2 + c23 * r3) * inv
    gg = (c13 * r1 + c23 * r2 + c33 * r3) * inv
    # each vertex's tangent basis (up, vp) ⟂ its normal
    up = _cross(normals, _least_axis(normals))
    up /= np.where(_len(up) > 0, _len(up), 1.0)
    vp = _cross(normals, up)
    cot, dbl, l2 = corner_cotangents(p, f)
    weight = mixed_areas(cot, dbl, l2) * ok[:, None]  # (F, 3)
    acc = np.zeros((3, n))
    for k in range(3):  # the three corners of every face at once
        nv = nc[k]
        b1, b2 = [up[d].take(fc[k]) for d in range(3)], [vp[d].take(fc[k]) for d in range(3)]
        # (b · ru, b · rw) for u, w rotated about nf × nv onto nv's tangent plane (rotate_coord_sys):
        # b · ru = b · u − (b · nf)(nv · u) / (1 + nf · nv), as b ⟂ nv; a face turned fully over
        # (nf · nv = −1) takes −u, −w as the paper does
        ndot = _dot(nf, nv)
        flip = ndot <= -1.0
        s = 1.0 / np.where(flip, 1.0, 1.0 + ndot)
        nu_, nw_ = _dot(nv, u) * s, _dot(nv, w) * s
        coords = []
        for bb in (b1, b2):
            bu, bw, bn = _dot(bb, u), _dot(bb, w), _dot(bb, nf)
            x, y = bu - bn * nu_, bw - bn * nw_
            if flip.any():
                x[flip], y[flip] = -bu[flip], -bw[flip]
            coords.append((x, y))
        (x1, y1), (x2, y2) = coords
        wk = weight[:, k]
        # the face tensor in the vertex basis: [x y] II [x' y']ᵀ for the three entries
        for row, (xa, ya, xb, yb) in enumerate(((x1, y1, x1, y1), (x1, y1, x2, y2), (x2, y2, x2, y2))):
            val = xa * (ee * xb + ff * yb) + ya * (ff * xb + gg * yb)
            acc[row] += np.bincount(fc[k], weights=wk * val, minlength=n)
    total = np.bincount(f.ravel(), weights=weight.ravel(), minlength=n)
    ta, tb, tc = acc / np.where(total > 0, total, 1.0)
    # eigenpairs of [[ta, tb], [tb, tc]] in closed form
    mean, half = (ta + tc) / 2, np.hypot((ta - tc) / 2, tb)
    theta = 0.5 * np.arctan2(2 * tb, ta - tc)  # the angle of the larger eigenvalue's eigenvector
    d1 = np.cos(theta) * up + np.sin(theta) * vp
    d2 = _cross(normals, d1)
    k1, k2, d1, d2 = mean + half, mean - half, d1.T.copy(), d2.T.copy()
    bad = t.boundary | t.unused
    for arr in (k1, k2, d1, d2):
        arr[bad] = np.nan
    return PrincipalFrame(k1, k2, d1, d2)


def _dot(a, b) -> np.ndarray:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b) -> np.ndarray:
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _len(a) -> np.ndarray:
    return np.sqrt(_dot(a, a))


def _least_axis(v: np.ndarray) -> np.ndarray:
    """(3, V) the coordinate axis least aligned with each column of v: crossing with it is
    never degenerate."""
    out = np.zeros_like(v)
    out[np.argmin(np.abs(v), axis=0), np.arange(v.shape[1])] = 1.0
    return out
