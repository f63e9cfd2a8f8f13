"""The one timing helper every benchmark here uses: the median of repeated runs after a warm-up."""

from __future__ import annotations

import time

import numpy as np


def median_ms(fn, repeat: int, warmup: int = 1) -> float:
    """Median wall time of fn() in milliseconds over `repeat` runs, after `warmup` untimed runs."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times) * 1e3)


def interleaved_ms(fns: dict, repeat: int, warmup: int = 1) -> dict[str, float]:
    """Median ms of each callable over `repeat` rounds, each round running every callable once in
    turn: ours and a peer's alternate, so a noisy machine slows both alike."""
    return interleaved_median_best_ms(fns, repeat, warmup)[0]


def interleaved_median_best_ms(fns: dict, repeat: int, warmup: int = 1) -> tuple[dict[str, float], dict[str, float]]:
    """interleaved_ms's median, and the best round of each callable (on a shared machine the
    best is the run the others' load touched least)."""
    for _ in range(warmup):
        for fn in fns.values():
            fn()
    times = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    median = {name: float(np.median(t) * 1e3) for name, t in times.items()}
    return median, {name: float(min(t) * 1e3) for name, t in times.items()}
