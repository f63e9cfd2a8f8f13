"""Heightfield -> indexed grid mesh, triangle strips, normals and the GPU vertex buffer.

A heightfield z[j, i] (rows j along +y, columns i along +x) becomes vertices
(x0 + i s, y0 + j s, z[j, i]), vertex index j * cols + i, connected as `geometry.grid` says:
each cell (a, b, c, d) = ((i, j), (i+1, j), (i+1, j+1), (i, j+1)) is split along the a-c
diagonal into the CCW triangles (a, b, c), (a, c, d), so normals point up (+z). The strip
form has one GL_TRIANGLE_STRIP per row of cells, (i, j+1), (i, j), (i+1, j+1), (i+1, j), ...,
which expands (OpenGL 4.6 section 10.1.5) to the same triangles with the same winding.

Vertex normals come from central differences of the height, n ~ (-dz/dx, -dz/dy, 1)
(second order in the spacing; one-sided first order on a border without apron); facet
normals from the two triangles' cross products.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import grid
from ..errors import GeometryError
from ..mesh import StripFanMesh, TriMesh
from ..validate import all_finite, float_array, integer, positive
from . import params as P


def _as_heights(z, apron=0) -> tuple[np.ndarray, int]:
    z = float_array(z, "heights", "a 2-D array")
    a = P.APRON.check("apron", apron)
    if z.ndim != 2 or min(z.shape) < 2 + 2 * a:
        raise GeometryError(f"heights must be a 2-D array with at least {2 + 2 * a} rows and columns, got shape {z.shape}")
    return all_finite(z, "heights", item_ndim=0), a


def _interior(z, a):
    return z[a : z.shape[0] - a, a : z.shape[1] - a] if a else z


def _fill_xy(v: np.ndarray, origin, s: float) -> None:
    """Write x0 + i s, y0 + j s into v[j, i, 0] and v[j, i, 1] (v of any float dtype)."""
    rows, cols = v.shape[:2]
    v[..., 0] = origin[0] + s * np.arange(cols)
    v[..., 1] = (origin[1] + s * np.arange(rows))[:, None]


def _positions(zi: np.ndarray, s: float, origin) -> np.ndarray:
    p = np.empty(zi.shape + (3,))
    _fill_xy(p, origin, s)
    p[..., 2] = zi
    return p.reshape(-1, 3)


def _vertex_grid(rows, cols) -> tuple[int, int]:
    if rows < 2 or cols < 2:
        raise GeometryError(f"a grid mesh needs at least 2 x 2 vertices, got {rows} x {cols}")
    return int(rows), int(cols)


@lru_cache(maxsize=8)
def _grid_faces(rows: int, cols: int) -> np.ndarray:
    f = grid.grid_triangles(cols - 1, rows - 1)
    f.setflags(write=False)
    return f


def grid_faces(rows: int, cols: int) -> np.ndarray:
    """(2 (rows-1)(cols-1), 3) int64 CCW triangles of a rows x cols vertex grid (cached, read-only).

    Cell (i, j) gives triangles 2 (j (cols-1) + i) and that + 1: (a, b, c), (a, c, d).
    """
    return _grid_faces(*_vertex_grid(rows, cols))


@lru_cache(maxsize=8)
def _grid_strips(rows: int, cols: int) -> tuple:
    s = grid.grid_strips(cols - 1, rows - 1)
    s.setflags(write=False)
    return tuple(s)


def grid_strips(rows: int, cols: int) -> list[np.ndarray]:
    """One triangle strip (2 cols indices) per row of cells, same triangles as grid_faces."""
    return list(_grid_strips(*_vertex_grid(rows, cols)))


def grid_positions(z, spacing=1.0, origin=(0.0, 0.0), *, apron: int = 0) -> np.ndarray:
    """(rows * cols, 3) float64 vertices (x0 + i s, y0 + j s, z[j, i]) of the interior of z."""
    z, a = _as_heights(z, apron)
    return _positions(_interior(z, a), positive(spacing, "spacing"), origin)


def _gradient(z, a, s, dtype=np.float64):
    """dz/dx, dz/dy on the interior: central differences, one-sided where no neighbour."""
    rows, cols = z.shape[0] - 2 * a, z.shape[1] - 2 * a
    gx = np.empty((rows, cols), dtype=dtype)
    gy = np.empty((rows, cols), dtype=dtype)
    zr = z[a : a + rows]  # interior rows, all columns
    zc = z[:, a : a + cols]
    inv2 = 0.5 / s
    if a:
        np.subtract(zr[:, a + 1 : a + cols + 1], zr[:, a - 1 : a + cols - 1], out=gx)
        np.subtract(zc[a + 1 : a + rows + 1], zc[a - 1 : a + rows - 1], out=gy)
        gx *= inv2
        gy *= inv2
        return gx, gy
    np.subtract(z[:, 2:], z[:, :-2], out=gx[:, 1:-1])
    gx[:, 1:-1] *= inv2
    gx[:, 0] = (z[:, 1] - z[:, 0]) / s
    gx[:, -1] = (z[:, -1] - z[:, -2]) / s
    np.subtract(z[2:], z[:-2], out=gy[1:-1])
    gy[1:-1] *= inv2
    gy[0] = (z[1] - z[0]) / s
    gy[-1] = (z[-1] - z[-2]) / s
    return gx, gy


def _normals_into(gx, gy, nx, ny, nz):
    """Unit (-gx, -gy, 1) / |.|, written into nx, ny, nz (any float dtype)."""
    np.multiply(gx, gx, out=nz)
    nz += gy * gy
    nz += 1.0
    np.sqrt(nz, out=nz)
    np.divide(1.0, nz, out=nz)
    np.multiply(gx, nz, out=nx)
    np.negative(nx, out=nx)
    np.multiply(gy, nz, out=ny)
    np.negative(ny, out=ny)


def central_difference_normals(z, spacing=1.0, *, apron: int = 0) -> np.ndarray:
    """(rows * cols, 3) float64 unit vertex normals of the interior of z from central differences.

    With apron >= 1 the border vertices use the apron's neighbours, so tiles generated with
    an apron get identical normals along shared borders.
    """
    z, a = _as_heights(z, apron)
    s = positive(spacing, "spacing")
    gx, gy = _gradient(z, a, s)
    n = np.empty(gx.shape + (3,))
    nx, ny, nz = (np.empty_like(gx) for _ in range(3))
    _normals_into(gx, gy, nx, ny, nz)
    n[..., 0], n[..., 1], n[..., 2] = nx, ny, nz
    return n.reshape(-1, 3)


def _facet_components(z, s, dtype=np.float64):
    """Per triangle t of each cell, unit normal components (nx, ny, nz), each (rows-1, cols-1)."""
    z = z.astype(dtype, copy=False)
    s = dtype(s)
    za, zb, zc, zd = z[:-1, :-1], z[:-1, 1:], z[1:, 1:], z[1:, :-1]
    out = []
    for nx, ny in ((za - zb, zb - zc), (zd - zc, za - zd)):
        inv = nx * nx
        inv += ny * ny
        inv += s * s
        np.sqrt(inv, out=inv)
        np.divide(1.0, inv, out=inv)
        nx *= inv
        ny *= inv
        inv *= s
        out.append((nx, ny, inv))
    return out


def facet_normals(z, spacing=1.0, *, apron: int = 0) -> np.ndarray:
    """(F, 3) float64 unit normals of grid_faces' triangles, from the height differences.

    (a, b, c): (b - a) x (c - a) = s (z_a - z_b, z_b - z_c, s); (a, c, d): s (z_d - z_c, z_a - z_d, s).
    """
    z, a = _as_heights(z, apron)
    s = positive(spacing, "spacing")
    z = _interior(z, a)
    n = np.empty((z.shape[0] - 1, z.shape[1] - 1, 2, 3))
    for t, comps in enumerate(_facet_components(z, s)):
        for k in range(3):
            n[:, :, t, k] = comps[k]
    return n.reshape(-1, 3)


def heightfield_mesh(z, spacing=1.0, origin=(0.0, 0.0), *, apron: int = 0) -> TriMesh:
    """Indexed triangle mesh of the interior of heightfield z (see the module docstring)."""
    zi = _interior(*_as_heights(z, apron))
    return TriMesh(_positions(zi, positive(spacing, "spacing"), origin), grid_faces(*zi.shape))


def heightfield_strips(z, spacing=1.0, origin=(0.0, 0.0), *, apron: int = 0) -> StripFanMesh:
    """One triangle strip per row of cells, with central-difference vertex normals."""
    z, a = _as_heights(z, apron)
    s = positive(spacing, "spacing")
    zi = _interior(z, a)
    n = central_difference_normals(z, s, apron=a)
    return StripFanMesh(_positions(zi, s, origin), strips=grid_strips(*zi.shape), normals=n)


def vertex_buffer(z, spacing=1.0, origin=(0.0, 0.0), *, apron: int = 0, out=None) -> np.ndarray:
    """Interleaved float32 (V, 6) x y z nx ny nz for glBufferData, vertex order of grid_faces.

    Normals from central differences (computed in float32: the buffer's precision). Pass
    the previous result as `out` to refill it in place.
    """
    z, a = _as_heights(z, apron)
    s = positive(spacing, "spacing")
    rows, cols = z.shape[0] - 2 * a, z.shape[1] - 2 * a
    if out is None:
        out = np.empty((rows * cols, 6), dtype=np.float32)
    elif out.shape != (rows * cols, 6) or out.dtype != np.float32:
        raise GeometryError(f"out must be float32 of shape {(rows * cols, 6)}, got {out.dtype} {out.shape}")
    v = out.reshape(rows, cols, 6)
    _fill_xy(v, origin, s)
    v[..., 2] = _interior(z, a)
    gx, gy = _gradient(z.astype(np.float32), a, np.float32(s), np.float32)
    nx, ny, nz = (np.empty_like(gx) for _ in range(3))
    _normals_into(gx, gy, nx, ny, nz)
    v[..., 3], v[..., 4], v[..., 5] = nx, ny, nz
    return out


def vertex_normals_every(z, spacing, step: int) -> np.ndarray:
    """(ceil(rows/step), ceil(cols/step), 3) float32: vertex_buffer's normals of z at every
    `step`-th vertex, bitwise, without computing them at the others (a coarse preview shaded or
    coloured by the slopes of the full grid)."""
    z, _ = _as_heights(z)
    s = np.float32(positive(spacing, "spacing"))
    step = integer(step, "step", 1)
    z = z.astype(np.float32)
    gx = _gradient(z[::step], 0, s, np.float32)[0][:, ::step]  # rows it keeps, every column
    gy = _gradient(z[:, ::step], 0, s, np.float32)[1][::step]  # columns it keeps, every row
    n = np.empty(gx.shape + (3,), dtype=np.float32)
    nx, ny, nz = (np.empty_like(gx) for _ in range(3))
    _normals_into(gx, gy, nx, ny, nz)
    n[..., 0], n[..., 1], n[..., 2] = nx, ny, nz
    return n


def facet_vertex_buffer(z, spacing=1.0, origin=(0.0, 0.0), *, apron: int = 0) -> np.ndarray:
    """Interleaved float32 (3 F, 6) for flat shading: each triangle's corners carry its facet normal.

    Drawn with glDrawArrays; vertex 3 t + k is corner k of grid_faces' triangle t. Six times
    the vertices of the indexed form: a renderer can instead shade flat from the indexed
    buffer with a per-fragment normal cross(dFdx(p), dFdy(p)), which is the facet normal.
    """
    zi = _interior(*_as_heights(z, apron))
    s = positive(spacing, "spacing")
    rows, cols = zi.shape
    p = _positions(zi, s, origin).astype(np.float32).reshape(rows, cols, 3)
    out = np.empty((rows - 1, cols - 1, 2, 3, 6), dtype=np.float32)
    # the one cell's triangles over its 2 x 2 corners: corner index 2 dj + di is at offset
    # (dj, di), so each corner is one shifted slice of p (a gather of all F x 3 would be 1.5x slower)
    cell = grid.grid_triangles(1, 1)
    normals = _facet_components(zi, s, np.float32)
    for t in range(2):
        for k in range(3):
            dj, di = divmod(int(cell[t, k]), 2)
            out[:, :, t, k, :3] = p[dj : dj + rows - 1, di : di + cols - 1]
            out[:, :, t, :, 3 + k] = normals[t][k][:, :, None]
    return out.reshape(-1, 6)


def _as_profile(profile) -> np.ndarray:
    p = float_array(profile, "profile", "a 1-D array")
    if p.ndim != 1 or len(p) < 2:
        raise GeometryError(f"profile must be a 1-D array of at least 2 heights, got shape {p.shape}")
    return all_finite(p, "profile", item_ndim=0)


def extrude_profile(profile, rows: int) -> np.ndarray:
    """Heightfield (rows, len(profile)) repeating a 1-D profile along y: a ridge of that section."""
    return np.repeat(_as_profile(profile)[None, :], integer(rows, "rows", 2), axis=0)


def revolve_profile(profile, samples: int) -> np.ndarray:
    """Heightfield (samples, samples) over [-1, 1]^2 with z(x, y) = profile(r), r = |(x, y)|.

    The profile runs from the axis (r = 0) to r = 1, linearly interpolated; beyond r = 1
    the last height continues. A surface of revolution seen as a heightfield: a fractal
    mountain (or, after reflect_above, a volcano).
    """
    p = _as_profile(profile)
    t = np.linspace(-1.0, 1.0, integer(samples, "samples", 2))
    r = np.hypot(t[None, :], t[:, None])
    return np.interp(r, np.linspace(0.0, 1.0, len(p)), p)
