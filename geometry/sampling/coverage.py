"""How well samples cover a surface: the covering radius (the largest empty ball), the minimum
spacing, and the local density (k-th neighbour estimate)."""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..validate import integer


def _points(samples, name: str = "samples") -> np.ndarray:
    p = np.asarray(getattr(samples, "points", samples), dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise GeometryError(f"{name} must be points of shape (n, 3) with n >= 1, got {p.shape}")
    return p


def covering_radius(samples, surface_points) -> float:
    """The largest distance from a dense sample of the surface to its nearest sample: the radius
    of the largest empty ball centred on the surface (smaller is better coverage)."""
    from scipy.spatial import cKDTree

    d, _ = cKDTree(_points(samples)).query(_points(surface_points, "surface_points"), workers=-1)
    return float(d.max())


def min_spacing(samples) -> float:
    """The smallest distance between two samples (0 for a repeated point)."""
    from scipy.spatial import cKDTree

    p = _points(samples)
    if len(p) < 2:
        raise GeometryError("min_spacing needs at least 2 samples")
    d, _ = cKDTree(p).query(p, k=2, workers=-1)
    return float(d[:, 1].min())


def local_density(samples, k: int = 8) -> np.ndarray:
    """(n,) samples per unit area around each sample: k / (π r_k²), r_k the distance to its k-th
    nearest other sample (the surface taken as locally flat)."""
    from scipy.spatial import cKDTree

    p = _points(samples)
    k = integer(k, "k", lo=1, hi=len(p) - 1)
    d, _ = cKDTree(p).query(p, k=k + 1, workers=-1)
    return k / (np.pi * np.maximum(d[:, k], 1e-300) ** 2)
