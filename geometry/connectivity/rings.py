"""Vertex neighbourhoods as CSR arrays: one-rings (neighbouring vertices) and incident faces.

CSR (compressed sparse row): the entries of vertex v are indices[offsets[v]:offsets[v+1]], so
a whole mesh's neighbourhoods are two flat arrays, the layout smoothing operators, curvature
and simplification read, and the one scipy.sparse.csr_matrix takes as it is.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class CSR(NamedTuple):
    """Rows of variable length: row v is indices[offsets[v]:offsets[v+1]]; unpacks as a pair."""

    offsets: np.ndarray  # (V + 1,)
    indices: np.ndarray  # (offsets[-1],)

    @property
    def n_rows(self) -> int:
        return len(self.offsets) - 1

    def row(self, v: int) -> np.ndarray:
        return self.indices[self.offsets[v] : self.offsets[v + 1]]

    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)

    def rows(self) -> np.ndarray:
        """(nnz,) the row of each entry (the CSR expanded to COO)."""
        return np.repeat(np.arange(self.n_rows, dtype=np.int64), self.counts())


def group_by(rows: np.ndarray, values: np.ndarray, n_rows: int) -> CSR:
    """The CSR of `values` grouped by `rows` (each row's values ascending)."""
    order = np.lexsort((values, rows))
    offsets = np.zeros(n_rows + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=n_rows), out=offsets[1:])
    return CSR(offsets, np.asarray(values, dtype=np.int64)[order])


def one_rings(edges: np.ndarray, n_vertices: int) -> CSR:
    """The neighbours of every vertex (ascending) from unique (E, 2) edges."""
    src = np.concatenate([edges[:, 0], edges[:, 1]])
    dst = np.concatenate([edges[:, 1], edges[:, 0]])
    return group_by(src, dst, n_vertices)


def vertex_faces(face_indices: np.ndarray, face_of_corner: np.ndarray, n_vertices: int) -> CSR:
    """The faces around every vertex (ascending; a face listed once per corner it has there)."""
    return group_by(np.asarray(face_indices, dtype=np.int64), face_of_corner, n_vertices)


def valence(ea: np.ndarray, eb: np.ndarray, n_vertices: int) -> np.ndarray:
    """(V,) how many of the edges (ea[i], eb[i]) meet at each vertex."""
    return np.bincount(ea, minlength=n_vertices) + np.bincount(eb, minlength=n_vertices)


def neighbour_sum(ea: np.ndarray, eb: np.ndarray, xa: np.ndarray, xb: np.ndarray, n_vertices: int) -> np.ndarray:
    """(V,) Σ over the edges at each vertex of the value at the edge's other end (xa = x[ea],
    xb = x[eb], one coordinate): the one-ring sum every averaging mask starts from."""
    return np.bincount(ea, weights=xb, minlength=n_vertices) + np.bincount(eb, weights=xa, minlength=n_vertices)


def closed_rings(edges: np.ndarray, n_vertices: int) -> CSR:
    """Each vertex's one-ring and the vertex itself, ascending: the sparsity pattern of every
    one-ring operator (Laplacians, averaging masks) with its diagonal, ready for a CSR matrix.

    From unique (E, 2) edges with the smaller index first: one value sort of the keys row·V + col
    of both directions and the diagonal (no lexsort or argsort, which cost several times more)."""
    n = int(n_vertices)
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    key = np.empty(2 * len(e) + n, dtype=np.int64)
    np.multiply(e[:, 0], n, out=key[: len(e)])
    key[: len(e)] += e[:, 1]
    np.multiply(e[:, 1], n, out=key[len(e) : 2 * len(e)])
    key[len(e) : 2 * len(e)] += e[:, 0]
    key[2 * len(e) :] = np.arange(n, dtype=np.int64) * (n + 1)
    key.sort()
    counts = valence(e[:, 0], e[:, 1], n) + 1
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    # the columns: each key less its row's row·V (a repeat is cheaper than an int64 division)
    key -= np.repeat(np.arange(0, n * n, max(n, 1), dtype=np.int64)[:n], counts)
    return CSR(offsets, key)
