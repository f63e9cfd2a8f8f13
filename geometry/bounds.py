"""Bounding volumes of point sets: a near-smallest enclosing sphere, for framing the camera.

The box's centre is a poor sphere centre (a tetrahedron's is far off its middle). The sphere here
follows Larsson's EPOS idea (Larsson 2008, "Fast and tight fitting bounding spheres"): the points
extreme along 13 fixed directions stand in for the set; Bădoiu & Clarkson's iteration (2003)
moves the centre towards the farthest of them, which converges to their smallest enclosing
sphere; Ritter's growth step (Ritter 1990) then takes in any point still outside. Every step
is a vectorized pass over the points, a few passes in all.
"""

from __future__ import annotations

import numpy as np

# the axes, the face diagonals and the body diagonals of a cube
_DIRECTIONS = np.array(
    [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1),
     (1, 1, 1), (1, 1, -1), (1, -1, 1), (1, -1, -1)], dtype=np.float64)


def enclosing_sphere(points, iterations: int = 300) -> tuple[np.ndarray, float]:
    """(centre, radius) of a sphere holding every point, within a few per cent of the smallest."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(p) == 0:
        return np.zeros(3), 0.0
    box = (p.min(axis=0) + p.max(axis=0)) / 2
    box_r = float(np.sqrt(((p - box) ** 2).sum(axis=1).max()))
    c, r = _epos(p, iterations)
    # the box's sphere is exact for centrally symmetric sets, where the iteration only gets close
    return (box, box_r) if box_r <= r else (c, r)


def _epos(p: np.ndarray, iterations: int) -> tuple[np.ndarray, float]:
    proj = p @ _DIRECTIONS.T
    extreme = p[np.unique(np.concatenate([proj.argmin(axis=0), proj.argmax(axis=0)]))]
    c = extreme.mean(axis=0)
    for i in range(1, iterations):
        far = extreme[np.argmax(((extreme - c) ** 2).sum(axis=1))]
        c = c + (far - c) / (i + 1)
    r = float(np.sqrt(((extreme - c) ** 2).sum(axis=1).max()))
    for _ in range(64):  # grow to take in what the extreme points missed
        d = np.sqrt(((p - c) ** 2).sum(axis=1))
        i = int(np.argmax(d))
        if d[i] <= r * (1 + 1e-12):
            return c, r
        grown = (r + d[i]) / 2
        c = c + (d[i] - grown) / d[i] * (p[i] - c)
        r = grown
    return c, float(np.sqrt(((p - c) ** 2).sum(axis=1).max()))
