"""Recursive subdivision terrain: midpoint displacement, diamond-square, square-square.

Fournier, Fussell & Carpenter 1982 ("Computer Rendering of Stochastic Models", CACM
25(6)) displace the midpoint of every segment by a random amount whose range shrinks
by 2**-H per level; in 2-D the same on a square grid is diamond-square: a square step
(cell centres from 4 corners) then a diamond step (edge midpoints from 2 corners and
2 centres). Miller 1986 ("The Definition and Rendering of Terrain Maps", SIGGRAPH)
replaces it by square-square subdivision: each cell spawns 4 children at its quarter
points, weighted 9/16, 3/16, 3/16, 1/16 from the nearest corner (biquadratic B-spline
refinement), which removes diamond-square's creases along the coarse grid lines.

Displacement at level k of lattice point (X, Y), in level-k indices of the whole
plane, is signed_unit(lattice_hash(seed, X, Y, level)) * h_k, uniform in
(-h_k/2, h_k/2), with h_k = h_0 2**(-k H). The terrain is defined on the infinite
plane: a tile is computed from the finite set of coarser points it depends on (the
recursion below carries a margin of 1 point per level), so adjacent tiles share their
border samples exactly, and diamond-square's level-k points keep their values when
level k+1 is added. h_0 is chosen so that the sum of all displacement bounds down to
level 10 (SIZE_EXP.hi) is 1: every height lies in (-1, 1) whatever the size.
"""

from __future__ import annotations

import math

import numpy as np

from . import params as P
from .hash import STREAM_DIAMOND, STREAM_PROFILE, STREAM_SQUARE, lattice_hash, signed_unit, stream_key


def _displacement(seed, xs, ys, stream, level, amplitude):
    """amplitude * (uniform in (-1/2, 1/2)) on the lattice xs (columns) x ys (rows)."""
    d = signed_unit(lattice_hash(seed, xs[None, :], ys[:, None], stream_key(stream, level)))
    d *= amplitude
    return d


def _range(lo: int, hi: int) -> np.ndarray:
    return np.arange(lo, hi + 1, dtype=np.int64)


def _level_zero(size_exp, H, seed, tile, apron, h0_of, needs_of, stream):
    """A 2-D scheme's checked (n, H, seed), its h_0, each axis' index ranges per level (x, y),
    and the level-0 lattice they start from."""
    n = P.SIZE_EXP.check("size_exp", size_exp)
    H = P.H.check("H", H)
    seed = P.SEED.check("seed", seed)
    tx, ty = P.TILE.check_pair("tile", tile)
    apron = P.APRON.check("apron", apron)
    h0 = h0_of(H)
    nx, ny = needs_of(n, tx, apron), needs_of(n, ty, apron)
    g = _displacement(seed, _range(*nx[0]), _range(*ny[0]), stream, 0, h0)
    return n, H, seed, h0, nx, ny, g


# ---------------------------------------------------------------- 1-D profile


def _profile_h0(H: float) -> float:
    # endpoints at level 0, one midpoint range per level after: bound sum h_k / 2 = 1
    return 2.0 / math.fsum(2.0 ** (-k * H) for k in range(P.PROFILE_LEVELS.hi + 1))


def midpoint_profile(levels: int = 9, *, H: float = 0.7, seed: int = 0, segment: int = 0) -> np.ndarray:
    """1-D midpoint displacement (Fournier, Fussell & Carpenter 1982): 2**levels + 1 heights.

    Endpoints of segment [segment, segment + 1] are random (level 0); at level k each new
    midpoint is the mean of its neighbours plus d in (-h_k/2, h_k/2), h_k = h_0 2**(-k H)
    (the course's h *= 2**-r, r = H: r = 1 self-similar, r > 1 smooth, r < 1 rough).
    Heights in (-1, 1); consecutive segments share their endpoint.
    """
    levels = P.PROFILE_LEVELS.check("levels", levels)
    H = P.H.check("H", H)
    seed = P.SEED.check("seed", seed)
    segment = P.TILE.check("segment", segment)
    h0 = _profile_h0(H)
    zero = np.zeros(1, dtype=np.int64)
    p = _displacement(seed, np.array([segment, segment + 1]), zero, STREAM_PROFILE, 0, h0)[0]
    for k in range(1, levels + 1):
        q = np.empty(2 * len(p) - 1)
        q[::2] = p
        mid = p[:-1] + p[1:]
        mid *= 0.5
        odd = segment * 2**k + np.arange(1, 2**k, 2, dtype=np.int64)
        mid += _displacement(seed, odd, zero, STREAM_PROFILE, k, h0 * 2.0 ** (-k * H))[0]
        q[1::2] = mid
        p = q
    return p


# ---------------------------------------------------------------- diamond-square


def _diamond_h0(H: float) -> float:
    # level 0 corners, then per level a square step and a diamond step
    steps = [1.0] + [2.0 ** (-(k - 0.5) * H) + 2.0 ** (-k * H) for k in range(1, P.SIZE_EXP.hi + 1)]
    return 2.0 / math.fsum(steps)


def _diamond_needs(n, tile, apron):
    """Index range [lo, hi] per level 0..n (one axis) that level n's window depends on."""
    lo, hi = tile * 2**n - apron, (tile + 1) * 2**n + apron
    needs = [(lo, hi)]
    for _ in range(n):
        # refining [A, B] yields valid points [2A + 1, 2B - 1]: the outermost diamonds lack
        # the square centre beyond the range
        lo, hi = (lo - 1) // 2, -((-(hi + 1)) // 2)
        needs.append((lo, hi))
    return needs[::-1]


def diamond_square(size_exp: int = 8, *, H: float = 0.7, seed: int = 0, tile=(0, 0), apron: int = 0) -> np.ndarray:
    """Diamond-square (Fournier, Fussell & Carpenter 1982) on a (2**n + 1)**2 tile, heights in (-1, 1).

    Square step at level k: centre = mean of 4 corners + d, range h_0 2**(-(k - 1/2) H);
    diamond step: edge point = mean of its 2 corners and 2 centres + d, range h_0 2**(-k H).
    The half step 2**(-H/2) reflects that centres lie sqrt(2) farther from their parents
    than edge points do, so the range still shrinks by 2**-H per level. Tile (tx, ty) covers
    the plane's [tx, tx + 1] x [ty, ty + 1]; `apron` extra samples on every side.
    """
    n, H, seed, h0, nx, ny, g = _level_zero(
        size_exp, H, seed, tile, apron, _diamond_h0, _diamond_needs, STREAM_DIAMOND
    )
    for k in range(1, n + 1):
        (ax, bx), (ay, by) = nx[k - 1], ny[k - 1]
        d = _displacement(seed, _range(2 * ax, 2 * bx), _range(2 * ay, 2 * by), STREAM_DIAMOND, k, 1.0)
        f = np.empty_like(d)
        f[::2, ::2] = g
        # square step: cell centres
        c = g[:-1, :-1] + g[:-1, 1:]
        c += g[1:, :-1] + g[1:, 1:]
        c *= 0.25
        c += d[1::2, 1::2] * (h0 * 2.0 ** (-(k - 0.5) * H))
        f[1::2, 1::2] = c
        hd = h0 * 2.0 ** (-k * H)
        # diamond step, interior only: rows of horizontal edge midpoints (even row, odd column) ...
        e = g[1:-1, :-1] + g[1:-1, 1:]
        e += c[:-1] + c[1:]
        e *= 0.25
        e += d[2:-2:2, 1::2] * hd
        f[2:-2:2, 1::2] = e
        # ... and columns of vertical edge midpoints (odd row, even column)
        e = g[:-1, 1:-1] + g[1:, 1:-1]
        e += c[:, :-1] + c[:, 1:]
        e *= 0.25
        e += d[1::2, 2:-2:2] * hd
        f[1::2, 2:-2:2] = e
        (lx, hx), (ly, hy) = nx[k], ny[k]
        g = f[ly - 2 * ay : hy - 2 * ay + 1, lx - 2 * ax : hx - 2 * ax + 1]
    return np.ascontiguousarray(g)


# ---------------------------------------------------------------- square-square


def _square_h0(H: float) -> float:
    return 2.0 / math.fsum(2.0 ** (-k * H) for k in range(P.SIZE_EXP.hi + 1))


def _square_needs(n, tile, apron):
    # level-n points j sit at j 2**-n + 1/2 - 2**-(n+1) (each level shifts by a quarter of
    # its parent spacing), so the tile's window starts 2**(n-1) points early to cover
    # [tile, tile + 1]: sample i lies at tile + (i - 1/2) 2**-n
    lo = tile * 2**n - (2 ** (n - 1)) - apron
    hi = lo + 2**n + 2 * apron
    needs = [(lo, hi)]
    for _ in range(n):
        lo, hi = lo // 2, hi // 2 + 1  # child j blends parents j // 2 and j // 2 + 1
        needs.append((lo, hi))
    return needs[::-1]


def _refine_quarter(p: np.ndarray, axis: int, lo: int, need: tuple[int, int]) -> np.ndarray:
    """Children at the quarter points of every parent interval along `axis`, cropped to `need`.

    Parents cover indices lo..; child 2c = 3/4 p_c + 1/4 p_(c+1), child 2c+1 = 1/4 p_c + 3/4 p_(c+1).
    """
    p = np.moveaxis(p, axis, 0)
    a, b = p[:-1], p[1:]
    out = np.empty((2 * len(a),) + a.shape[1:])
    out[0::2] = 0.75 * a + 0.25 * b
    out[1::2] = 0.25 * a + 0.75 * b
    out = out[need[0] - 2 * lo : need[1] - 2 * lo + 1]
    return np.moveaxis(out, 0, axis)


def square_square(size_exp: int = 8, *, H: float = 0.7, seed: int = 0, tile=(0, 0), apron: int = 0) -> np.ndarray:
    """Square-square subdivision (Miller 1986) of a (2**n + 1)**2 tile, heights in (-1, 1).

    Each level replaces the grid by the points at the quarters of every cell, blended
    9/16, 3/16, 3/16, 1/16 (applied as 3/4, 1/4 along x then along y), plus d in
    (-h_k/2, h_k/2), h_k = h_0 2**(-k H). The blend is a convex combination, so the bound
    only grows by h_k/2 per level. The scheme does not interpolate: a level's points are
    not kept by the next one, and sample i of the tile sits at tile + (i - 1/2) 2**-n.
    """
    n, H, seed, h0, nx, ny, g = _level_zero(
        size_exp, H, seed, tile, apron, _square_h0, _square_needs, STREAM_SQUARE
    )
    for k in range(1, n + 1):
        g = _refine_quarter(g, 1, nx[k - 1][0], nx[k])
        g = _refine_quarter(g, 0, ny[k - 1][0], ny[k])
        g += _displacement(seed, _range(*nx[k]), _range(*ny[k]), STREAM_SQUARE, k, h0 * 2.0 ** (-k * H))
    return g
