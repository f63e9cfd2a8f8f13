"""The lattice hash: the only source of randomness in terrain generation.

Every random number is a function of integer lattice coordinates (seed, x, y, level),
never of evaluation order, so any window, tile or resolution of a terrain sees the same
numbers at the same lattice points.

The mixing function is the PCG hash of Jarzynski & Olano 2020 ("Hash Functions for GPU
Rendering", JCGT 9(3)): one step of O'Neill's PCG generator (2014) applied to the input
as state, followed by PCG's output permutation. That paper recommends it as a good
speed/quality trade-off on GPUs and combines several inputs by nesting,
pcg(x + pcg(y)), which we follow for four. It uses only 32-bit unsigned multiply, add,
xor and shifts (all modulo 2**32), so a shader reproduces it bit for bit in `uint`:

    uint pcg(uint v) {
        uint s = v * 747796405u + 2891336453u;
        uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
        return (w >> 22u) ^ w;
    }
    uint lattice_hash(uint seed, int x, int y, uint level) {
        return pcg(uint(x) + pcg(uint(y) + pcg(level + pcg(seed))));
    }
    // signed_unit(h) is exact in float32 too: 23 bits, one exact product and sum
    float signed_unit(uint h) { return float(h >> 9u) * (1.0 / 8388608.0) + (1.0 / 16777216.0 - 0.5); }
"""

from __future__ import annotations

import numpy as np

_MUL = np.uint32(747796405)
_INC = np.uint32(2891336453)
_OUT = np.uint32(277803737)

# streams keep the generators' numbers independent: level key = level | stream << 16
STREAM_GRADIENT = 1
STREAM_VALUE = 2
STREAM_PROFILE = 3
STREAM_DIAMOND = 4
STREAM_SQUARE = 5


def stream_key(stream: int, level: int) -> int:
    """The `level` key lattice_hash takes for a generator's stream at a level (or octave)."""
    return (stream << 16) | level


def _u32(a) -> np.ndarray:
    # int64 -> uint32 keeps the low 32 bits (two's complement), as GLSL's uint(int) does
    a = np.asarray(a)
    if a.dtype == np.uint32:
        return a
    return np.asarray(a, dtype=np.int64).astype(np.uint32)


def pcg(v) -> np.ndarray:
    """PCG hash of uint32 values (Jarzynski & Olano 2020), elementwise; returns uint32."""
    s = _u32(v)
    with np.errstate(over="ignore"):
        s = s * _MUL + _INC
        w = ((s >> ((s >> np.uint32(28)) + np.uint32(4))) ^ s) * _OUT
    return (w >> np.uint32(22)) ^ w


def lattice_hash(seed, x, y, level) -> np.ndarray:
    """uint32 hash of integer keys, pcg(x + pcg(y + pcg(level + pcg(seed)))).

    Arguments broadcast; pass x as a row and y as a column to hash a whole lattice with
    one pcg per point (the inner calls then run once per row).
    """
    with np.errstate(over="ignore"):
        h = pcg(_u32(level) + pcg(seed))
        h = pcg(_u32(y) + h)
        return pcg(_u32(x) + h)


def signed_unit(h) -> np.ndarray:
    """Map uint32 hashes to float64 in (-1/2, 1/2): (k + 1/2) / 2**23 - 1/2 for k = h >> 9.

    Symmetric about 0 with mean exactly 0; every value is exact in float32 as well.
    """
    k = (np.asarray(h, dtype=np.uint32) >> np.uint32(9)).astype(np.float64)
    k *= 2.0**-23
    k += 2.0**-24 - 0.5
    return k
