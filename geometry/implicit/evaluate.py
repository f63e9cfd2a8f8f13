"""Evaluating a tree of geometry/implicit/sdf.py: f and its gradient at many points, and whether f
is a distance (whether sphere tracing may step by |f|)."""

from __future__ import annotations

from dataclasses import fields

import numpy as np

from ..errors import GeometryError
from .sdf import Node, Tanglecube


def _points(points) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise GeometryError(f"points must have shape (N, 3), got {p.shape}")
    return p


CHUNK = 1 << 15  # points per pass: the temporaries of a tree then stay in the CPU's cache


def evaluate(node: Node, points) -> np.ndarray:
    """f at (N, 3) points as (N,) float64 (negative inside).

    Large inputs go through in chunks of CHUNK points: every kernel allocates whole-array
    temporaries, and at 2M points those are 16 MB each, out of cache and freshly paged; chunked,
    the same work runs several times faster."""
    if not isinstance(node, Node):
        raise GeometryError(f"evaluate needs an SDF node, got {type(node).__name__}")
    p = _points(points)
    if len(p) <= CHUNK:
        return node.eval(p)
    out = np.empty(len(p))
    for start in range(0, len(p), CHUNK):
        out[start:start + CHUNK] = node.eval(p[start:start + CHUNK])
    return out


def gradient(node: Node, points, h: float = 1e-6) -> np.ndarray:
    """∇f at (N, 3) points by central differences of step h (error O(h²) where f is smooth)."""
    p = _points(points)
    g = np.empty_like(p)
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        g[:, i] = (evaluate(node, p + e) - evaluate(node, p - e)) / (2.0 * h)
    return g


def lipschitz(node: Node) -> float | None:
    """1.0 where |f| never overestimates the distance (safe sphere-tracing steps), None otherwise."""
    if isinstance(node, Tanglecube):
        return None
    kids = [getattr(node, f.name) for f in fields(node) if node.kinds[f.name] in ("node", "nodes")]
    flat = [c for k in kids for c in (k if isinstance(k, tuple) else (k,))]
    return None if any(lipschitz(c) is None for c in flat) else 1.0
