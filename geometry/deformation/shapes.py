"""The bar of the deformation demos: a closed, triangulated box grid (the shape Sorkine & Alexa
2007 bend and twist), with its long axis along x and centred at the origin."""

from __future__ import annotations

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..validate import integer, positive


def bar(nx: int = 40, ny: int = 4, nz: int = 4, size=(4.0, 0.5, 0.5)) -> TriMesh:
    """Closed box surface with nx × ny × nz segments and side lengths `size`, faces outward (CCW).

    The surface vertices of the (nx+1)(ny+1)(nz+1) lattice are numbered through one index cube
    (interior points get none), so the six sides share their border vertices without a weld.
    40 × 4 × 4 gives 674 vertices; 160 × 16 × 16 about 10.7k."""
    n = [integer(nx, "nx", 1, 4096), integer(ny, "ny", 1, 4096), integer(nz, "nz", 1, 4096)]
    try:
        sx, sy, sz = size
    except (TypeError, ValueError):
        raise GeometryError(f"size must be three side lengths (x, y, z), got {size!r}") from None
    s = np.array([positive(sx, "size[0]"), positive(sy, "size[1]"), positive(sz, "size[2]")])
    on = np.zeros([k + 1 for k in n], dtype=bool)
    on[[0, -1]] = True
    on[:, [0, -1]] = True
    on[:, :, [0, -1]] = True
    index = np.full(on.shape, -1, dtype=np.int64)
    index[on] = np.arange(int(on.sum()))
    grid = np.stack(np.nonzero(on), axis=1).astype(float)  # C order, the order of the numbering
    positions = (grid / n - 0.5) * s
    faces = []
    for a in range(3):  # the two sides normal to each axis
        b, c = (a + 1) % 3, (a + 2) % 3
        for end in (0, -1):
            # the side's vertex grid with axes ordered (b, c): quads (j,k),(j+1,k),(j+1,k+1),(j,k+1)
            # have normal ê_b × ê_c = +ê_a; the low side is reversed to face −ê_a
            side = np.moveaxis(index, (a, b, c), (0, 1, 2))[end]
            q = np.stack([side[:-1, :-1], side[1:, :-1], side[1:, 1:], side[:-1, 1:]], axis=-1).reshape(-1, 4)
            if end == 0:
                q = q[:, ::-1]
            faces.append(q[:, [0, 1, 2]])
            faces.append(q[:, [0, 2, 3]])
    return TriMesh(positions, np.concatenate(faces))
