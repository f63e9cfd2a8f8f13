"""Fractal terrain generators: consistency (bitwise), fractal spectra, ridges, ranges, errors.

Spectral slopes: fBm with Hurst exponent H has a radially averaged power spectrum
P(f) ~ f^-(2H+2) in 2-D and a profile P(f) ~ f^-(2H+1) (Voss 1985; Saupe in "The Science
of Fractal Images", 1988). Each recursion level / octave contributes one band, so the
slope is fitted over the bands the octaves cover, in log-spaced bins so that every band
weighs the same (a plain fit over FFT bins would be dominated by the many high bins).
"""

import itertools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from geometry import terrain as T
from geometry.errors import GeometryError
from geometry.terrain import params as P

REPO = Path(__file__).resolve().parents[2]
ALGOS = list(T.ALGORITHMS)


# ---------------------------------------------------------------- consistency


@pytest.mark.parametrize("name", ["fbm", "ridged", "fbm-value"])
def test_fbm_window_equals_grid_samples_bitwise(name):
    gen = {"fbm": T.fbm, "ridged": T.ridged, "fbm-value": lambda *a, **k: T.fbm(*a, basis="value", **k)}[name]
    full = gen(8, seed=4, octaves=7)  # 257 x 257
    assert np.array_equal(gen(8, seed=4, octaves=7, shape=(129, 129)), full[:129, :129])
    win = gen(8, seed=4, octaves=7, origin=(37, 100), shape=(50, 70))
    assert np.array_equal(win, full[100:150, 37:107])
    # another resolution of the same tile: every other sample, same bits
    assert np.array_equal(gen(7, seed=4, octaves=7), full[::2, ::2])


def test_diamond_square_levels_do_not_move_when_a_level_is_added():
    for n in range(4, 8):
        coarse = T.diamond_square(n, seed=9, H=0.6)
        fine = T.diamond_square(n + 1, seed=9, H=0.6)
        assert np.array_equal(fine[::2, ::2], coarse)


def test_profile_levels_do_not_move_when_a_level_is_added():
    for k in range(1, 12):
        assert np.array_equal(T.midpoint_profile(k + 1, seed=2)[::2], T.midpoint_profile(k, seed=2))


@pytest.mark.parametrize("name", ALGOS)
def test_adjacent_tiles_share_borders_bitwise(name):
    gen = T.GENERATORS[name]
    t = {(i, j): gen(6, seed=21, tile=(i, j)) for i in (-1, 0, 1) for j in (-1, 0)}
    for i, j in t:
        if (i + 1, j) in t:
            assert np.array_equal(t[i, j][:, -1], t[i + 1, j][:, 0])  # right | left
        if (i, j + 1) in t:
            assert np.array_equal(t[i, j][-1, :], t[i, j + 1][0, :])  # top | bottom
    # the apron is the neighbours' samples; the interior is unchanged
    a = gen(6, seed=21, tile=(0, 0), apron=2)
    assert np.array_equal(a[2:-2, 2:-2], t[0, 0])
    assert np.array_equal(a[2:-2, -1], t[1, 0][:, 2])
    assert np.array_equal(a[0, 2:-2], t[0, -1][-3, :])


def test_profile_segments_share_endpoints():
    for s in (-2, -1, 0, 1):
        assert T.midpoint_profile(8, seed=1, segment=s)[-1] == T.midpoint_profile(8, seed=1, segment=s + 1)[0]


@pytest.mark.parametrize("name", ALGOS)
def test_same_settings_same_bytes_different_seed_different_terrain(name):
    gen = T.GENERATORS[name]
    a, b, c = gen(7, seed=5), gen(7, seed=5), gen(7, seed=6)
    assert a.tobytes() == b.tobytes()
    assert np.mean(a != c) > 0.99
    assert abs(np.corrcoef(a.ravel(), c.ravel())[0, 1]) < 0.5


def test_same_bytes_across_processes():
    code = (
        "import sys, hashlib; sys.path.insert(0, %r); from geometry import terrain as T;"
        "print(*[hashlib.sha256(T.generate(a, 6, seed=3).tobytes()).hexdigest() for a in T.ALGORITHMS],"
        "hashlib.sha256(T.midpoint_profile(10, seed=3).tobytes()).hexdigest())" % str(REPO)
    )
    import hashlib

    here = [hashlib.sha256(T.generate(a, 6, seed=3).tobytes()).hexdigest() for a in T.ALGORITHMS]
    here.append(hashlib.sha256(T.midpoint_profile(10, seed=3).tobytes()).hexdigest())
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == here


def test_grid_evaluation_equals_pointwise_noise():
    for basis in ("gradient", "value"):
        kw = dict(octaves=5, H=0.6, frequency=3.0, seed=8, basis=basis, lacunarity=2.3)
        grid = T.fbm(6, origin=(-20, 7), **kw)
        x = (np.arange(65) - 20) * 2.0**-6
        y = (np.arange(65) + 7) * 2.0**-6
        np.testing.assert_allclose(grid, T.fbm_at(x[None, :], y[:, None], **kw), rtol=0, atol=1e-14)


def test_profile_segments_have_their_own_detail():
    a, b = T.midpoint_profile(8, seed=1, segment=0), T.midpoint_profile(8, seed=1, segment=1)
    t = np.linspace(0, 1, len(a))
    da, db = a - (a[0] + t * (a[-1] - a[0])), b - (b[0] + t * (b[-1] - b[0]))  # minus the chords
    # the same numbers reused per segment would give the same detail on every chord
    assert np.abs(da - db).max() > 0.2 * np.abs(da).max()


@pytest.mark.parametrize("name", ["diamond-square", "square-square", "profile"])
def test_subdivision_reproduces_linear_functions(monkeypatch, name):
    # With level-0 values a X + b Y and no displacement after, both subdivision schemes
    # reproduce the linear function at their sample positions (diamond-square: the
    # tile's i 2**-n; square-square, a B-spline scheme: (i - 1/2) 2**-n), which pins the
    # averaging weights and the documented sample positions.
    from geometry.terrain import midpoint

    a, b = 0.25, -0.375

    def linear_level0(seed, xs, ys, stream, level, amplitude):
        if level:
            return np.zeros((len(ys), len(xs)))
        return a * xs[None, :] + b * ys[:, None] + 0.0

    monkeypatch.setattr(midpoint, "_displacement", linear_level0)
    n, tx, ty = 6, 2, -3
    t = np.arange(2**n + 1) * 2.0**-n
    if name == "profile":
        got, want = T.midpoint_profile(n, segment=tx), a * (tx + t)
    else:
        got = T.generate(name, n, tile=(tx, ty))
        shift = 0.5 * 2.0**-n if name == "square-square" else 0.0
        want = a * (tx + t - shift)[None, :] + b * (ty + t - shift)[:, None]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-13)


def test_fbm_gain_is_lacunarity_to_minus_H():
    a = T.fbm(6, seed=2, lacunarity=2.5, H=0.6)
    b = T.fbm(6, seed=2, lacunarity=2.5, gain=2.5**-0.6)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-14)
    assert not np.allclose(a, T.fbm(6, seed=2, lacunarity=2.5, gain=0.9))


# ---------------------------------------------------------------- fractal spectra


def radial_power(z):
    """Radially averaged power spectrum of a Hann-windowed square heightfield; f in cycles per tile."""
    z = z[:-1, :-1] - z.mean()
    w = np.hanning(len(z))
    p = np.abs(np.fft.fft2(z * w[:, None] * w[None, :])) ** 2
    k = np.fft.fftfreq(len(z)) * len(z)
    r = np.rint(np.hypot(k[None, :], k[:, None])).astype(np.int64).ravel()
    return np.arange(r.max() + 1), np.bincount(r, p.ravel()) / np.maximum(np.bincount(r), 1)


def profile_power(h):
    h = h[:-1] - h.mean()
    p = np.abs(np.fft.rfft(h * np.hanning(len(h)))) ** 2
    return np.arange(len(p)), p


def spectral_slope(f, p, lo, hi, bins=12):
    """beta of p ~ f^-beta: least squares in log-log over [lo, hi], on log-spaced bin means."""
    m = (f >= lo) & (f <= hi)
    lf, pf = np.log(f[m]), p[m]
    edges = np.linspace(lf.min(), lf.max() + 1e-9, bins + 1)
    idx = np.digitize(lf, edges) - 1
    bx = [lf[idx == i].mean() for i in range(bins) if np.any(idx == i)]
    by = [np.log(pf[idx == i].mean()) for i in range(bins) if np.any(idx == i)]
    return -np.polyfit(bx, by, 1)[0]


SURFACES = {
    # 8 octaves from 1 cycle per tile reach 128 cycles: fit the bands 2..64 below Nyquist's octave
    "fbm": lambda H, s: T.fbm(9, H=H, octaves=8, frequency=1.0, seed=s),
    "fbm-value": lambda H, s: T.fbm(9, H=H, octaves=8, frequency=1.0, seed=s, basis="value"),
    "diamond-square": lambda H, s: T.diamond_square(9, H=H, seed=s),
    "square-square": lambda H, s: T.square_square(9, H=H, seed=s),
}


@pytest.mark.parametrize("H", [0.3, 0.5, 0.8])
@pytest.mark.parametrize("name", list(SURFACES))
def test_surface_spectrum_falls_as_f_to_minus_2H_plus_2(name, H):
    # 3 seeds: one 512^2 field leaves about +-0.1 of sampling scatter in the fit
    f, p = radial_power(SURFACES[name](H, 0))
    for s in (1, 2):
        p = p + radial_power(SURFACES[name](H, s))[1]
    beta = spectral_slope(f, p, 2, 64)
    assert abs(beta - (2 * H + 2)) <= 0.3, f"{name} H={H}: beta={beta:.2f}, expected {2 * H + 2}"


@pytest.mark.parametrize("H", [0.3, 0.5, 0.8])
def test_profile_spectrum_falls_as_f_to_minus_2H_plus_1(H):
    f, p = profile_power(T.midpoint_profile(14, H=H, seed=0))
    for s in range(1, 6):
        p = p + profile_power(T.midpoint_profile(14, H=H, seed=s))[1]
    beta = spectral_slope(f, p, 4, 2048)  # levels 2..11 of 14
    assert abs(beta - (2 * H + 1)) <= 0.3, f"H={H}: beta={beta:.2f}, expected {2 * H + 1}"


def high_frequency_fraction(z, cutoff=32):
    f, p = radial_power(z)
    return p[f >= cutoff].sum() / p[f >= 1].sum()


@pytest.mark.parametrize("name", ALGOS)
def test_rougher_means_more_high_frequency_energy(name):
    rough = high_frequency_fraction(T.generate(name, 8, H=0.3, seed=1))
    smooth = high_frequency_fraction(T.generate(name, 8, H=0.8, seed=1))
    assert rough > 3 * smooth


def test_profile_rougher_means_more_high_frequency_energy():
    def frac(h):
        f, p = profile_power(h)
        return p[f >= 64].sum() / p[f >= 1].sum()

    assert frac(T.midpoint_profile(12, H=0.3, seed=1)) > 3 * frac(T.midpoint_profile(12, H=1.0, seed=1))


# ---------------------------------------------------------------- ridges


def peak_sharpness(z):
    """90th percentile of the curvature -Laplacian over the highest 2 % of points, in std units.

    Peaks are where the two differ: a smooth fBm summit is a rounded cap (small negative
    Laplacian), while a ridged multifractal's peaks sit on creases where the folded noise
    1 - |n| has a derivative jump, which the discrete Laplacian sees as large curvature.
    Normalising by the height std makes the number independent of amplitude.
    """
    z = (z - z.mean()) / z.std()
    lap = z[1:-1, 2:] + z[1:-1, :-2] + z[2:, 1:-1] + z[:-2, 1:-1] - 4 * z[1:-1, 1:-1]
    zi = z[1:-1, 1:-1]
    top = zi >= np.quantile(zi, 0.98)
    return np.quantile(-lap[top], 0.9)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("H", [0.5, 1.0])
def test_ridged_has_sharper_peaks_than_fbm(seed, H):
    kw = dict(octaves=6, H=H, frequency=2.0, seed=seed)
    assert peak_sharpness(T.ridged(8, **kw)) > 1.5 * peak_sharpness(T.fbm(8, **kw))


def test_caldera_reflects_peaks_about_the_level():
    plain = T.ridged(6, seed=3)
    crater = T.ridged(6, seed=3, caldera=0.3)
    assert crater.max() <= 0.3
    low = plain <= 0.3
    assert np.array_equal(crater[low], plain[low])
    np.testing.assert_array_equal(crater[~low], 0.6 - plain[~low])
    assert (~low).any()


# ---------------------------------------------------------------- ranges and errors


def _grid(**axes):
    keys = list(axes)
    for values in itertools.product(*axes.values()):
        yield dict(zip(keys, values))


def _cases():
    for kw in _grid(H=[0.0, 0.3, 1.0, 2.0], seed=[0, 2**32 - 1]):
        yield "diamond-square", 5, kw
        yield "square-square", 5, kw
    for kw in _grid(
        octaves=[1, 6, 16], lacunarity=[1.5, 2.0, 4.0], H=[0.0, 1.0, 2.0], frequency=[0.25, 64.0], basis=list(P.BASES)
    ):
        yield "fbm", 4, kw
    for kw in _grid(gain=[0.0, 0.5, 1.0], octaves=[1, 8]):
        yield "fbm", 4, kw
    for kw in _grid(
        octaves=[1, 8],
        H=[0.0, 1.0],
        offset=[0.0, 0.5, 1.0, 2.0],
        gain=[0.0, 2.0, 4.0],
        caldera=[None, 0.0, 1.0],
        basis=list(P.BASES),
    ):
        yield "ridged", 4, kw


def test_heights_finite_and_within_declared_range():
    lo, hi = T.HEIGHT_RANGE
    n = 0
    for name, size, kw in _cases():
        z = T.generate(name, size, tile=(3, -2), **kw)
        assert z.shape == (2**size + 1,) * 2
        assert np.isfinite(z).all(), (name, kw)
        assert lo <= z.min() and z.max() <= hi, (name, kw, z.min(), z.max())
        n += 1
    assert n > 150
    for H in (0.0, 0.5, 2.0):
        p = T.midpoint_profile(12, H=H, seed=1)
        assert np.isfinite(p).all() and lo <= p.min() and p.max() <= hi


@pytest.mark.parametrize("sign", [1, -1])
@pytest.mark.parametrize("name", ["diamond-square", "square-square", "profile"])
def test_height_bound_holds_for_extreme_displacements(monkeypatch, name, sign):
    # A height is a positive combination of displacements, so all of them at their maximum
    # is the worst case for every point at once: it must stay inside [-1, 1], and the
    # bound (the sum of the displacement ranges) should not be absurdly loose.
    from geometry.terrain import midpoint

    monkeypatch.setattr(midpoint, "signed_unit", lambda h: np.full(np.shape(h), sign * (0.5 - 2.0**-24)))
    for H in (0.0, 0.5, 2.0):
        z = sign * (T.midpoint_profile(16, H=H) if name == "profile" else T.generate(name, 10, H=H))
        assert 0.5 < z.max() <= 1.0, (H, z.max())


def test_gradient_noise_bound():
    # |n| <= sum_c w_c(u, v) |p - c| for any unit gradients, maximal (sqrt(2)/2) at the cell
    # centre; gradients of length sqrt(2) make the bound 1
    from geometry.terrain.noise import fade

    t = np.linspace(0, 1, 401)
    s = fade(t)
    u, v = t[None, :], t[:, None]
    su, sv = s[None, :], s[:, None]
    bound = (
        (1 - su) * (1 - sv) * np.hypot(u, v)
        + su * (1 - sv) * np.hypot(1 - u, v)
        + (1 - su) * sv * np.hypot(u, 1 - v)
        + su * sv * np.hypot(1 - u, 1 - v)
    )
    assert bound.max() == pytest.approx(math.sqrt(0.5), abs=1e-12)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-50, 50, (2, 200_000))
    for noise in (T.gradient_noise, T.value_noise):
        n = noise(x, y, seed=4)
        assert np.abs(n).max() <= 1.0
        assert np.abs(n).max() > 0.5  # and the range is used


BAD = [
    ("fbm", dict(size_exp=3), "size_exp = 3 is out of range: valid is 4..10"),
    ("fbm", dict(size_exp=11), "size_exp"),
    ("diamond-square", dict(size_exp=8.0), "size_exp must be an integer in 4..10"),
    ("square-square", dict(size_exp=True), "size_exp must be an integer"),
    ("fbm", dict(octaves=-1), "octaves = -1 is out of range: valid is 1..16"),
    ("ridged", dict(octaves=0), "octaves"),
    ("fbm", dict(H=-0.1), "H = -0.1 is out of range: valid is [0, 2]"),
    ("diamond-square", dict(H=float("nan")), "H = nan"),
    ("fbm", dict(lacunarity=1.0), "lacunarity = 1.0 is out of range: valid is [1.5, 4]"),
    ("fbm", dict(frequency=0), "frequency"),
    ("fbm", dict(H=0.5, gain=0.5), "either H or gain"),
    ("fbm", dict(gain=1.5), "gain = 1.5 is out of range: valid is [0, 1]"),
    ("fbm", dict(basis="simplex"), "basis must be one of 'gradient', 'value'"),
    ("ridged", dict(offset=3.0), "offset = 3.0 is out of range: valid is [0, 2]"),
    ("ridged", dict(gain=-1.0), "gain = -1.0 is out of range: valid is [0, 4]"),
    ("ridged", dict(caldera=1.5), "caldera"),
    ("square-square", dict(seed=-1), "seed = -1 is out of range: valid is 0..4294967295"),
    ("fbm", dict(seed=2**32), "seed"),
    ("diamond-square", dict(tile=(0, 2**21)), "tile[1]"),
    ("diamond-square", dict(tile=5), "tile must be a pair"),
    ("fbm", dict(apron=-1), "apron"),
    ("fbm", dict(shape=(0, 5)), "shape[0]"),
]


@pytest.mark.parametrize("name,kw,message", BAD)
def test_invalid_parameters_name_the_parameter_and_range(name, kw, message):
    size = kw.pop("size_exp", 5)
    with pytest.raises(GeometryError, match=message.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.")):
        T.generate(name, size, **kw)


def test_invalid_profile_and_algorithm():
    with pytest.raises(GeometryError, match=r"levels = 17 is out of range: valid is 1\.\.16"):
        T.midpoint_profile(17)
    with pytest.raises(GeometryError, match="algorithm must be one of"):
        T.generate("perlin", 5)


def test_parameter_ranges_are_exported_for_the_scene():
    r = T.PARAMETER_RANGES
    assert (r["size_exp"].lo, r["size_exp"].hi, r["size_exp"].integer) == (4, 10, True)
    assert r["octaves"].lo == 1 and r["H"].lo == 0.0
    assert str(r["lacunarity"]) == "[1.5, 4]"
