"""Fractal sums of lattice noise: fBm and the ridged multifractal.

fBm and the ridged multifractal follow Musgrave's procedures in Ebert et al.,
"Texturing & Modeling: A Procedural Approach" (3rd ed. 2003, ch. 16): octave k has
frequency f * lacunarity**k and amplitude lacunarity**(-k H) (or gain**k).

Coordinates: grid sample (i, j) of a grid of size exponent n lies at
p = (I * 2**-n, J * 2**-n) tile units, I = tile_x * 2**n + origin_x + i (J alike).
Octave k reads noise at p * f_k + octave_shift(k). Because 2**-n scales exactly, p and
so every height is bitwise the same float whatever the resolution, window or tile that
contains it.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import GeometryError
from ..validate import choice
from . import params as P
from .noise import _Octave, gradient_noise, octave_shift, value_noise

# row blocks of about this many samples keep the temporaries in L2 cache: numpy's
# elementwise passes then run about 3x faster than over a whole 513**2 array (a loop over
# blocks of rows, not over samples)
_BLOCK_SAMPLES = 32768


def _octave(xs, ys, f, seed, k, basis, amplitude):
    dx, dy = octave_shift(k)
    return _Octave(xs * f + dx, ys * f + dy, seed, k, basis, amplitude)


def _sample_coords(size_exp, tile, origin, shape, apron):
    n = P.SIZE_EXP.check("size_exp", size_exp)
    tx, ty = P.TILE.check_pair("tile", tile)
    ox, oy = P.ORIGIN.check_pair("origin", origin)
    a = P.APRON.check("apron", apron)
    if shape is None:
        rows = cols = 2**n + 1
    else:
        rows, cols = P.WINDOW.check_pair("shape", shape)
    xs = (tx * 2**n + ox - a + np.arange(cols + 2 * a, dtype=np.int64)) * 2.0**-n
    ys = (ty * 2**n + oy - a + np.arange(rows + 2 * a, dtype=np.int64)) * 2.0**-n
    return xs, ys


FBM_DEFAULT_H = 0.7


def _amplitudes(octaves, lacunarity, H, gain):
    if gain is None:
        H = P.H.check("H", FBM_DEFAULT_H if H is None else H)
        return [lacunarity ** (-k * H) for k in range(octaves)]
    if H is not None:
        raise GeometryError(f"give either H or gain (gain = lacunarity**-H), not both: got H={H!r}, gain={gain!r}")
    gain = P.GAIN.check("gain", gain)
    return [gain**k for k in range(octaves)]


def _blocks(rows, cols):
    step = max(1, _BLOCK_SAMPLES // max(cols, 1))
    return [(r, min(r + step, rows)) for r in range(0, rows, step)]


def _common(octaves, lacunarity, frequency, seed, basis):
    return (
        P.OCTAVES.check("octaves", octaves),
        P.LACUNARITY.check("lacunarity", lacunarity),
        P.FREQUENCY.check("frequency", frequency),
        P.SEED.check("seed", seed),
        choice(basis, "basis", P.BASES),
    )


def fbm(
    size_exp: int = 8,
    *,
    octaves: int = 6,
    lacunarity: float = 2.0,
    H: float | None = None,
    gain: float | None = None,
    frequency: float = 2.0,
    seed: int = 0,
    basis: str = "gradient",
    tile=(0, 0),
    origin=(0, 0),
    shape=None,
    apron: int = 0,
) -> np.ndarray:
    """Fractional Brownian motion: sum_k a_k noise(p f lacunarity**k) / sum_k a_k (Musgrave).

    a_k = lacunarity**(-k H) (H = 0.7 unless given), or gain**k when gain is given. Returns
    float64 heights of shape (rows + 2 apron, cols + 2 apron), rows = cols = 2**size_exp + 1
    unless `shape` says otherwise, in [-1, 1] (|noise| <= 1, weights normalised).
    `tile`, `origin` and `apron` place the window (see the module docstring).
    """
    octaves, lacunarity, frequency, seed, basis = _common(octaves, lacunarity, frequency, seed, basis)
    amps = _amplitudes(octaves, lacunarity, H, gain)
    xs, ys = _sample_coords(size_exp, tile, origin, shape, apron)
    total = math.fsum(amps)
    octs = [_octave(xs, ys, frequency * lacunarity**k, seed, k, basis, amps[k] / total) for k in range(octaves)]
    out = np.empty((len(ys), len(xs)))
    for r0, r1 in _blocks(len(ys), len(xs)):
        acc = out[r0:r1]
        tmp, tmp2, noise = (np.empty_like(acc) for _ in range(3))
        octs[0].evaluate(r0, r1, acc, tmp, tmp2)
        for o in octs[1:]:
            o.evaluate(r0, r1, noise, tmp, tmp2)
            acc += noise
    return out


def ridged(
    size_exp: int = 8,
    *,
    octaves: int = 6,
    lacunarity: float = 2.0,
    H: float = 1.0,
    frequency: float = 1.0,
    offset: float = 1.0,
    gain: float = 2.0,
    caldera: float | None = None,
    seed: int = 0,
    basis: str = "gradient",
    tile=(0, 0),
    origin=(0, 0),
    shape=None,
    apron: int = 0,
) -> np.ndarray:
    """Ridged multifractal (Musgrave, "Texturing & Modeling" ch. 16), heights in [-1, 1].

    signal_0 = (offset - |n_0|)^2; octave k >= 1: weight = clamp(gain * signal_{k-1}, 0, 1),
    signal_k = weight (offset - |n_k|)^2; sum a_k signal_k with a_k = lacunarity**(-k H).
    Folding |n| makes ridges along the zero set of the noise; the weight keeps detail on the
    ridges and smooths the valleys. The sum lies in [0, S sum a_k], S = max(offset, |offset-1|)^2,
    and is mapped affinely to [-1, 1]. `caldera` = m in [0, 1] reflects heights above m about m
    (h -> 2m - h), the course's volcano variant; see `fbm` for the window arguments.
    """
    octaves, lacunarity, frequency, seed, basis = _common(octaves, lacunarity, frequency, seed, basis)
    H = P.H.check("H", H)
    offset = P.RIDGE_OFFSET.check("offset", offset)
    gain = P.RIDGE_GAIN.check("gain", gain)
    if caldera is not None:
        caldera = P.CALDERA.check("caldera", caldera)
    xs, ys = _sample_coords(size_exp, tile, origin, shape, apron)
    amps = [lacunarity ** (-k * H) for k in range(octaves)]
    scale = 2.0 / (max(offset, abs(offset - 1.0)) ** 2 * math.fsum(amps))
    octs = [_octave(xs, ys, frequency * lacunarity**k, seed, k, basis, 1.0) for k in range(octaves)]
    out = np.empty((len(ys), len(xs)))
    for r0, r1 in _blocks(len(ys), len(xs)):
        acc = out[r0:r1]
        sig, tmp, tmp2, weight = (np.empty_like(acc) for _ in range(4))
        for k, o in enumerate(octs):
            o.evaluate(r0, r1, sig, tmp, tmp2)
            np.abs(sig, out=sig)
            np.subtract(offset, sig, out=sig)
            sig *= sig
            if k > 0:
                sig *= weight
                acc += np.multiply(sig, amps[k] * scale, out=tmp)
            else:
                np.multiply(sig, amps[0] * scale, out=acc)
            if k + 1 < len(octs):
                np.multiply(sig, gain, out=weight)
                np.clip(weight, 0.0, 1.0, out=weight)
        acc -= 1.0
    if caldera is not None:
        out = reflect_above(out, caldera)
    return out


def reflect_above(heights, level: float) -> np.ndarray:
    """Reflect heights above `level` downwards, h -> min(h, 2 level - h): a crater on every peak.

    With level in [0, 1] and heights in [-1, 1] the result stays in [-1, 1].
    """
    level = P.CALDERA.check("caldera", level)
    h = np.asarray(heights, dtype=np.float64)
    return np.minimum(h, 2.0 * level - h)


def fbm_at(px, py, *, octaves=6, lacunarity=2.0, H=None, gain=None, frequency=2.0, seed=0, basis="gradient"):
    """fBm at arbitrary points (px, py) in tile units, by the direct per-point noise.

    The reference the grid path is tested against, and the form a shader evaluates.
    """
    octaves, lacunarity, frequency, seed, basis = _common(octaves, lacunarity, frequency, seed, basis)
    amps = _amplitudes(octaves, lacunarity, H, gain)
    total = math.fsum(amps)
    noise = gradient_noise if basis == "gradient" else value_noise
    px = np.asarray(px, dtype=np.float64)
    py = np.asarray(py, dtype=np.float64)
    acc = np.zeros(np.broadcast(px, py).shape)
    for k in range(octaves):
        f = frequency * lacunarity**k
        dx, dy = octave_shift(k)
        acc += (amps[k] / total) * noise(px * f + dx, py * f + dy, seed, k)
    return acc
