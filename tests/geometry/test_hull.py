import numpy as np
import pytest
from scipy.spatial import ConvexHull

from geometry.errors import GeometryError
from geometry.hull import convex_hull_2d


@pytest.mark.parametrize("seed", range(5))
def test_hull_matches_scipy(seed):
    p = np.random.default_rng(seed).normal(size=(40, 2))
    ours = convex_hull_2d(p)
    assert set(ours) == set(ConvexHull(p).vertices)
    q = p[ours]
    area2 = np.sum(q[:, 0] * np.roll(q[:, 1], -1) - np.roll(q[:, 0], -1) * q[:, 1])
    assert area2 > 0  # counter-clockwise


def test_collinear_and_duplicate_points():
    p = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2], [1, 1], [0, 0]], float)
    assert sorted(convex_hull_2d(p).tolist()) == [0, 2, 3, 4]
    assert len(convex_hull_2d([[1.0, 1.0], [1.0, 1.0]])) == 1
    with pytest.raises(GeometryError):
        convex_hull_2d([[0.0, np.nan]])
