"""The lattice hash: bit-exact 32-bit arithmetic (a shader must reproduce it), and its statistics."""

import numpy as np
import pytest

from geometry.terrain.hash import lattice_hash, pcg, signed_unit

M32 = 0xFFFFFFFF


def pcg_ref(v: int) -> int:
    """Jarzynski & Olano 2020's pcg_hash in Python integers, masked to 32 bits as GLSL uint is."""
    s = (v * 747796405 + 2891336453) & M32
    w = (((s >> ((s >> 28) + 4)) ^ s) * 277803737) & M32
    return (w >> 22) ^ w


def lattice_ref(seed, x, y, level) -> int:
    h = pcg_ref((level + pcg_ref(seed & M32)) & M32)
    h = pcg_ref((y + h) & M32)  # y & M32: int -> uint reinterprets two's complement
    return pcg_ref((x + h) & M32)


def test_pinned_values():
    # a change of constants or of the nesting order changes every terrain: make it loud
    assert [int(pcg(v)) for v in (0, 1, 2, M32)] == [129708002, 2831084092, 2055130248, 3861530882]
    assert int(lattice_hash(0, 0, 0, 0)) == 2368882721
    assert int(lattice_hash(7, -3, 12, 5)) == 1479898779
    assert int(lattice_hash(2**32 - 1, 2**20, -(2**20), (4 << 16) | 10)) == 1890970622


def test_matches_integer_reference_including_negative_and_large_keys():
    rng = np.random.default_rng(5)
    seeds = rng.integers(0, 2**32, 200)
    xs = rng.integers(-(2**31), 2**31, 200)
    ys = rng.integers(-(2**31), 2**31, 200)
    levels = rng.integers(0, 2**20, 200)
    got = lattice_hash(seeds, xs, ys, levels)
    assert got.dtype == np.uint32
    want = [lattice_ref(int(s), int(x), int(y), int(l)) for s, x, y, l in zip(seeds, xs, ys, levels)]
    assert got.tolist() == want


def test_broadcast_lattice_equals_pointwise():
    x = np.arange(-5, 40)[None, :]
    y = np.arange(-3, 20)[:, None]
    grid = lattice_hash(11, x, y, 3)
    X, Y = np.broadcast_arrays(x, y)
    assert np.array_equal(grid, lattice_hash(11, X.ravel(), Y.ravel(), 3).reshape(grid.shape))


def test_uniform_bytes_and_balanced_bits():
    x = np.arange(512)[None, :]
    y = np.arange(128)[:, None]
    h = lattice_hash(1, x, y, 0).ravel()  # 65536 consecutive keys: the hard case for a hash
    counts = np.bincount((h >> np.uint32(24)).astype(np.int64), minlength=256)
    chi2 = ((counts - len(h) / 256) ** 2 / (len(h) / 256)).sum()
    assert chi2 < 340  # 255 degrees of freedom: p ~ 0.0003 above this
    bits = (h[:, None] >> np.arange(32, dtype=np.uint32)) & np.uint32(1)
    assert np.all(np.abs(bits.mean(axis=0) - 0.5) < 0.01)


def test_neighbouring_keys_are_uncorrelated():
    x = np.arange(100_000)
    for a, b in [
        (lattice_hash(0, x, 0, 0), lattice_hash(0, x + 1, 0, 0)),
        (lattice_hash(0, x, 0, 0), lattice_hash(0, x, 1, 0)),
        (lattice_hash(0, x, 0, 0), lattice_hash(1, x, 0, 0)),
        (lattice_hash(0, x, 0, 0), lattice_hash(0, x, 0, 1)),
    ]:
        r = np.corrcoef(signed_unit(a), signed_unit(b))[0, 1]
        assert abs(r) < 0.02


def test_signed_unit_is_symmetric_open_interval_exact_in_float32():
    h = np.array([0, 511, 512, 2**31, M32], dtype=np.uint32)
    u = signed_unit(h)
    assert u[0] == u[1] == 2.0**-24 - 0.5 and u[-1] == 0.5 - 2.0**-24
    assert u[2] - u[0] == 2.0**-23
    assert np.all(np.abs(u) < 0.5)
    many = signed_unit(pcg(np.arange(1 << 16)))
    assert np.array_equal(many.astype(np.float32).astype(np.float64), many)  # GLSL float gets the same
    k = np.arange(2**23, dtype=np.uint32) << np.uint32(9)
    assert signed_unit(k).sum() == 0.0  # mean exactly 0 over all values


@pytest.mark.parametrize("key", [0, 1, 12345, M32])
def test_scalar_and_array_agree(key):
    assert int(pcg(key)) == int(pcg(np.array([key]))[0]) == pcg_ref(key)


def test_shader_float32_expression_gives_the_same_displacements():
    # the GLSL form in hash.py's docstring, evaluated in float32 arithmetic as a shader would
    h = pcg(np.arange(1 << 18))
    k = (h >> np.uint32(9)).astype(np.float32)
    glsl = k * np.float32(1.0 / 8388608.0) + (np.float32(1.0 / 16777216.0) - np.float32(0.5))
    assert glsl.dtype == np.float32
    assert np.array_equal(glsl.astype(np.float64), signed_unit(h))
