"""Lattice noise: gradient noise (Perlin 1985, 2002) and value noise, keyed by the lattice hash.

Gradient noise (Perlin 1985, "An Image Synthesizer", SIGGRAPH) puts pseudo-random
gradients at the integer lattice; following Perlin 2002 ("Improving Noise", SIGGRAPH)
they come from a small fixed set and are blended with the quintic fade
6t^5 - 15t^4 + 10t^3 (continuous second derivative, so shading shows no lattice
creases). Value noise (lattice value noise, compared with gradient noise in Ebert et
al., "Texturing & Modeling", ch. 2) blends random values instead: cheaper, blobbier.
Both read their randomness from `lattice_hash(seed, ix, iy, octave)`, so a point's
noise does not depend on which grid, window or tile it is evaluated in.
"""

from __future__ import annotations

import math

import numpy as np

from .hash import STREAM_GRADIENT, STREAM_VALUE, lattice_hash, signed_unit, stream_key

# 256 gradient directions at angles 2 pi (k + 1/2) / 256, k = the hash's top 8 bits: a
# fixed set as in Perlin 2002, but dense enough to look isotropic. A coarse set (8
# directions at multiples of 45 degrees) shows in ridged terrain, which draws the noise's
# zero set: two axis-parallel gradients at the ends of a lattice edge make the noise vanish
# along the whole edge, a straight ridge along the grid; the half-step offset keeps every
# direction off the axes. Length sqrt(2), not 1: with unit gradients |noise| <= sqrt(2)/2
# (at a cell centre, whatever the directions), so this normalises to [-1, 1]. A shader
# evaluates the same angles with its own cos/sin (equal within float tolerance).
_ANGLES = 2.0 * np.pi * (np.arange(256) + 0.5) / 256
GRADIENTS_X = math.sqrt(2.0) * np.cos(_ANGLES)
GRADIENTS_Y = math.sqrt(2.0) * np.sin(_ANGLES)
_GRADIENT_SHIFT = np.uint32(24)


# Octave k >= 1 is shifted by a fixed fraction of its own lattice cell (the R2 quasirandom
# sequence of Roberts 2018: multiples of 1/g and 1/g^2, g the plastic number). With
# lacunarity 2 the lattices would otherwise nest: gradient noise is 0 at its lattice
# points, so every octave would vanish on the first octave's lattice and fBm and ridged
# terrain would show a regular grid of flat points or peaks.
_SHIFT_X = 0.7548776662466927
_SHIFT_Y = 0.5698402909980532


def octave_shift(octave: int) -> tuple[float, float]:
    """Offset (lattice units) added to octave `octave`'s noise coordinates."""
    return (octave * _SHIFT_X) % 1.0, (octave * _SHIFT_Y) % 1.0


def fade(t):
    """Perlin's 2002 quintic 6t^5 - 15t^4 + 10t^3 (zero 1st and 2nd derivative at 0 and 1)."""
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def _split(x):
    x = np.asarray(x, dtype=np.float64)
    x0 = np.floor(x)
    return x0.astype(np.int64), x - x0


def gradient_noise(x, y, seed: int = 0, octave: int = 0) -> np.ndarray:
    """2-D gradient noise (Perlin 2002) at lattice coordinates (x, y), in [-1, 1].

    The direct per-point form, for arbitrary points; grids use a separable evaluation
    of the same function (equal to about 1e-15).
    """
    ix, u = _split(x)
    iy, v = _split(y)
    key = stream_key(STREAM_GRADIENT, octave)

    def corner(dx, dy):
        g = lattice_hash(seed, ix + dx, iy + dy, key) >> _GRADIENT_SHIFT
        return GRADIENTS_X[g] * (u - dx) + GRADIENTS_Y[g] * (v - dy)

    su, sv = fade(u), fade(v)
    c00, c10, c01, c11 = corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1)
    n0 = c00 + su * (c10 - c00)
    n1 = c01 + su * (c11 - c01)
    return n0 + sv * (n1 - n0)


def value_noise(x, y, seed: int = 0, octave: int = 0) -> np.ndarray:
    """2-D value noise at lattice coordinates (x, y): hashed values in (-1, 1), quintic blend."""
    ix, u = _split(x)
    iy, v = _split(y)
    key = stream_key(STREAM_VALUE, octave)

    def corner(dx, dy):
        return 2.0 * signed_unit(lattice_hash(seed, ix + dx, iy + dy, key))

    su, sv = fade(u), fade(v)
    c00, c10, c01, c11 = corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1)
    n0 = c00 + su * (c10 - c00)
    n1 = c01 + su * (c11 - c01)
    return n0 + sv * (n1 - n0)


def _lattice_lines(i):
    lo, hi = int(i.min()), int(i.max()) + 1
    if hi - lo < 2 * len(i):
        return np.arange(lo, hi + 1, dtype=np.int64)
    return np.union1d(i, i + 1)


class _Octave:
    """One octave's lattice over a grid, prepared for the separable evaluation.

    Noise is a tensor-product sum over lattice points, so it is evaluated in two 1-D
    passes: first along y for every (row, lattice column), then along x per sample.
    Everything that depends on one axis only (cell index, fraction, fade) is computed
    once per row or column; per sample remain 4 gathers and 7 arithmetic passes.
    """

    def __init__(self, xs, ys, seed, octave, basis, amplitude):
        ix, u = _split(xs)
        iy, v = _split(ys)
        # only the lattice lines next to some sample: a contiguous range for coarse octaves,
        # at most 2 per sample for octaves finer than the grid
        lat_x, lat_y = _lattice_lines(ix), _lattice_lines(iy)
        gx, gy = lat_x[None, :], lat_y[:, None]
        self.i0 = np.searchsorted(lat_x, ix)
        self.i1 = np.searchsorted(lat_x, ix + 1)
        self.iy = np.searchsorted(lat_y, iy)  # iy + 1 is the next entry by construction
        self.u, self.s = u, fade(u)
        sv = fade(v)
        self.sv = sv[:, None]
        self.gradient = basis == "gradient"
        if self.gradient:
            g = lattice_hash(seed, gx, gy, stream_key(STREAM_GRADIENT, octave)) >> _GRADIENT_SHIFT
            self.gx = GRADIENTS_X[g] * amplitude
            self.gy = GRADIENTS_Y[g] * amplitude
            self.cv0 = ((1.0 - sv) * v)[:, None]
            self.cv1 = (sv * (v - 1.0))[:, None]
        else:
            self.val = (2.0 * amplitude) * signed_unit(lattice_hash(seed, gx, gy, stream_key(STREAM_VALUE, octave)))

    def evaluate(self, r0, r1, out, tmp, tmp2):
        """Write this octave's noise for grid rows r0:r1 into `out` (tmp, tmp2: scratch)."""
        j = self.iy[r0:r1]
        sv = self.sv[r0:r1]
        if self.gradient:
            g0, g1 = self.gx[j], self.gx[j + 1]
            m = g1 - g0
            m *= sv
            m += g0  # gx interpolated along y
            n = self.cv0[r0:r1] * self.gy[j]
            n += self.cv1[r0:r1] * self.gy[j + 1]  # the y-part of the dot products
            q = n - m
            # per cell: n = A0 + s (A1 - A0), A0 = u m0 + n0, A1 = (u - 1) m1 + n1 = u m1 + q1
            np.take(m, self.i0, axis=1, out=out, mode="clip")
            out *= self.u
            out += np.take(n, self.i0, axis=1, out=tmp, mode="clip")
            np.take(m, self.i1, axis=1, out=tmp, mode="clip")
            tmp *= self.u
            tmp += np.take(q, self.i1, axis=1, out=tmp2, mode="clip")
        else:
            v0, v1 = self.val[j], self.val[j + 1]
            m = v1 - v0
            m *= sv
            m += v0
            np.take(m, self.i0, axis=1, out=out, mode="clip")
            np.take(m, self.i1, axis=1, out=tmp, mode="clip")
        tmp -= out
        tmp *= self.s
        out += tmp
