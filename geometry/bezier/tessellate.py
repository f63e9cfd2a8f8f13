"""Batched CPU tessellation of many Bézier patches of one degree into triangles: the GPU's alternative.

Each patch is sampled on the uniform (L + 1) x (L + 1) grid u, v = 0, 1/L, ..., 1
and every grid cell becomes two counter-clockwise triangles, 2 L^2 per patch,
as the GPU's quads-domain tessellator makes at equal outer and inner levels.
Vertices are not shared between patches (neither are they on the GPU).

The evaluation is separable: with the Bernstein matrices B_u ((L+1) x (n+1)) and
B_v ((L+1) x (m+1)), a patch's grid of points is B_v P B_u^T per coordinate,
two matrix products for all patches at once; ∂u and ∂v use the differentiated
basis in place of B_u or B_v. Conventions are those of `patches` (u along a
row, normal ∂u × ∂v, outward on the teapot).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import GeometryError
from ..grid import grid_triangles
from ..mesh import TriMesh
from ..validate import integer
from .curves import bernstein
from .patches import as_patch, degenerate_tolerance, limit_normals

MAX_TESS_LEVEL = 256


def stack_patches(patches) -> np.ndarray:
    """(P, m + 1, n + 1, d) float64 from a list of equal-shape grids or an array; GeometryError otherwise."""
    if isinstance(patches, np.ndarray) and patches.ndim == 4:
        grids = [patches[k] for k in range(len(patches))]
    else:
        grids = list(patches)
    if not grids:
        raise GeometryError("no patches to tessellate")
    first = as_patch(grids[0], "patches[0]")
    out = np.empty((len(grids),) + first.shape)
    for k, g in enumerate(grids):
        g = as_patch(g, f"patches[{k}]")
        if g.shape != first.shape:
            raise GeometryError(
                f"patches[{k}] has control grid {g.shape[:2]}, but patches[0] has {first.shape[:2]}: "
                "a batch needs one degree"
            )
        out[k] = g
    return out


@lru_cache(maxsize=32)
def grid_faces(level: int) -> np.ndarray:
    """(2 L^2, 3) int64 triangles of one (L + 1)^2 grid, vertex index iv * (L + 1) + iu; read-only.

    `geometry.grid`'s layout with u along a row: cell (iv, iu) gives (a, b, c) and (a, c, d),
    CCW about ∂u × ∂v.
    """
    n = integer(level, "level", 1, MAX_TESS_LEVEL)
    f = grid_triangles(n, n)
    f.setflags(write=False)
    return f


@lru_cache(maxsize=32)
def batch_faces(n_patches: int, level: int) -> np.ndarray:
    """(P * 2 L^2, 3) int64 triangles for P patch grids laid out one after another; read-only, cached."""
    per = (level + 1) ** 2
    f = (grid_faces(level)[None] + (per * np.arange(n_patches))[:, None, None]).reshape(-1, 3)
    f.setflags(write=False)
    return f


@dataclass(frozen=True, eq=False)
class PatchTessellation:
    """P patches at level L: (P (L+1)^2, 3) positions and unit normals, (P 2 L^2, 3) faces.

    Vertex p (L+1)^2 + iv (L+1) + iu is patch p at (u, v) = (iu / L, iv / L).
    """

    positions: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    level: int
    n_patches: int

    @property
    def uv(self) -> np.ndarray:
        """(P (L+1)^2, 2) parameters (u, v) of every vertex."""
        return np.tile(grid_uv(self.level), (self.n_patches, 1))

    @property
    def patch_index(self) -> np.ndarray:
        """(P (L+1)^2,) the patch each vertex belongs to."""
        return np.repeat(np.arange(self.n_patches), (self.level + 1) ** 2)

    def to_trimesh(self) -> TriMesh:
        return TriMesh(self.positions, self.faces)


@lru_cache(maxsize=32)
def grid_uv(level: int) -> np.ndarray:
    """((L + 1)^2, 2) parameters (u, v) of one patch grid, row iv * (L + 1) + iu; read-only."""
    t = np.linspace(0.0, 1.0, integer(level, "level", 1, MAX_TESS_LEVEL) + 1)
    uu, vv = np.meshgrid(t, t)  # [iv, iu]: u varies along a row
    uv = np.stack([uu.ravel(), vv.ravel()], 1)
    uv.setflags(write=False)
    return uv


def _grid_points(c: np.ndarray, bu: np.ndarray, bv: np.ndarray) -> np.ndarray:
    """(P, Y, X, d): sum_ij bv[y, i] bu[x, j] c[p, i, j], as two matrix products (j first, then i)."""
    p, i, _, d = c.shape
    a = np.matmul(bu, c).reshape(p, i, -1)  # (P, i, X d)
    return np.matmul(bv, a).reshape(p, len(bv), len(bu), d)


def _grid_planes(ct: np.ndarray, bu: np.ndarray, bv: np.ndarray) -> np.ndarray:
    """The same sum, coordinate-major (d, P, Y, X), from ct = c as (d, P, i, j)."""
    return np.matmul(bv, np.matmul(ct, bu.T))


def tessellate(patches, level: int) -> PatchTessellation:
    """Positions, robust unit normals and triangles of all patches (one degree, 3D) at level L."""
    c = stack_patches(patches)
    if c.shape[3] != 3:
        raise GeometryError(f"tessellation needs 3D control points, got dimension {c.shape[3]}")
    lv = integer(level, "level", 1, MAX_TESS_LEVEL)
    p, m, n = c.shape[0], c.shape[1] - 1, c.shape[2] - 1
    t = np.linspace(0.0, 1.0, lv + 1)
    bu, bu1, bv, bv1 = bernstein(n, t), bernstein(n, t, 1), bernstein(m, t), bernstein(m, t, 1)
    pos = _grid_points(c, bu, bv).reshape(-1, 3)
    # derivatives coordinate-major (3, P, Y, X): the cross product and its length are then
    # a few contiguous multiplies, much faster than np.cross on (N, 3) rows
    ct = np.ascontiguousarray(c.transpose(3, 0, 1, 2))
    su, sv = _grid_planes(ct, bu1, bv), _grid_planes(ct, bu, bv1)
    nrm = np.empty_like(su)
    for k, (a, b) in enumerate(((1, 2), (2, 0), (0, 1))):
        np.multiply(su[a], sv[b], out=nrm[k])
        nrm[k] -= su[b] * sv[a]
    length = np.sqrt(np.einsum("kpyx,kpyx->pyx", nrm, nrm))
    tol = degenerate_tolerance(c)[:, None, None]
    bad = ~(length > tol)
    length[bad] = 1.0
    normals = np.empty(length.shape + (3,))  # (P, Y, X, 3)
    for k in range(3):
        np.divide(nrm[k], length, out=normals[..., k])
    uv = grid_uv(lv)
    if bad.any():
        pi, yi, xi = np.nonzero(bad)
        k = yi * (lv + 1) + xi
        normals[pi, yi, xi] = limit_normals(
            c, pi, uv[k, 0], uv[k, 1], su[:, pi, yi, xi].T, sv[:, pi, yi, xi].T, tol[pi, 0, 0]
        )
    return PatchTessellation(pos, normals.reshape(-1, 3), batch_faces(p, lv), lv, p)
