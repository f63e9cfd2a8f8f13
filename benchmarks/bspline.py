"""de Boor for 10,000 samples of a B-spline curve against scipy's BSpline, measured in the same run.

For degree 3 and 7 and curves of 20, 60 and 200 control points (random knots with repeated
values, 3D points), 10,000 parameters spread evenly over the domain as the curve scene samples
it, and for 60 points also 10,000 random (unsorted) ones:

ours          geometry.bezier.de_boor as a scene calls it: argument checks, the span search, the
              triangle run once per span on polynomials, Horner per sample (method "auto")
ours triangle the same call forced to de Boor's triangle per sample (p rounds over (T, p + 1, d)),
              for 60 points only, timed on its own (median of 11)
scipy         scipy.interpolate.BSpline(knots, control, p)(t), the object built outside the timing
              (in its favour: our times include checking the arguments)

Every round runs ours, scipy, ours, scipy, ... in turn, so the load other users put on a shared
machine falls on both sides of a ratio alike; the median of --repeat rounds is printed with the
largest difference from scipy on [u_p, u_N) (which must be below 1e-12). Issue 16's target: degree 7 ours < scipy.

    .venv/bin/python benchmarks/bspline.py [--repeat 31]
Ratios are the point, not the absolute numbers: the CPU is printed with them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.interpolate import BSpline

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from connectivity import cpu_name  # noqa: E402
from timing import interleaved_ms, median_ms  # noqa: E402

from geometry.bezier import de_boor  # noqa: E402

SAMPLES = 10_000


def curve(p: int, n: int, seed: int = 0, order: str = "even"):
    """n random 3D points, knots with multiplicities 1..p (a C0..C(p-1) curve) over [0, ~n], and
    SAMPLES parameters over the domain, evenly spaced or ("random") uniformly random."""
    rng = np.random.default_rng(seed)
    mults, total = [], n + p + 1
    while sum(mults) < total:
        mults.append(int(rng.integers(1, p + 1)))
    mults[-1] -= sum(mults) - total
    knots = np.repeat(np.cumsum(rng.uniform(0.5, 1.5, len(mults))), [m for m in mults])
    c = rng.uniform(-1, 1, (n, 3))
    if order == "random":
        t = rng.uniform(knots[p], knots[n], SAMPLES)
    else:
        t = np.linspace(knots[p], knots[n], SAMPLES)
    return c, knots, t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=31)
    args = ap.parse_args()
    print(f"CPU: {cpu_name()}; {SAMPLES:,} samples, median of {args.repeat} interleaved rounds")
    print("| degree | control points | samples | ours ms | ours triangle ms | scipy ms | ours / scipy | max diff |")
    print("|---|---|---|---|---|---|---|---|")
    for p in (3, 7):
        for n, order in ((20, "even"), (60, "even"), (200, "even"), (60, "random")):
            c, knots, t = curve(p, n, seed=p * 1000 + n, order=order)
            ref = BSpline(knots, c, p)
            # scipy takes the span right of u_N at t = u_N when the knot vector goes on past it
            # (0 where a knot of multiplicity < p + 1 ends the domain); we take the left limit
            inside = t < knots[n]
            diff = np.abs(de_boor(c, knots, p, t)[inside] - ref(t[inside])).max()
            ms = interleaved_ms({"ours": lambda: de_boor(c, knots, p, t), "scipy": lambda: ref(t)}, args.repeat)
            tri = ""
            if n == 60:  # on its own: its 10-40 ms calls between ours and scipy's would disturb both
                tri = f"{median_ms(lambda: de_boor(c, knots, p, t, method='triangle'), 11):.2f}"
            print(f"| {p} | {n} | {order} | {ms['ours']:.2f} | {tri} | {ms['scipy']:.2f} | "
                  f"{ms['ours'] / ms['scipy']:.2f} | {diff:.1e} |")

if __name__ == "__main__":
    main()
