"""As-rigid-as-possible surface editing (Sorkine & Alexa 2007, "As-Rigid-As-Possible Surface
Modeling", SGP), and the naive Laplacian editing it improves on.

The energy of deformed positions p' against rest positions p (eq. 3, the "spokes" energy):

    E(p') = Σ_i min_{R_i ∈ SO(3)} Σ_{j ∈ N(i)} w_ij ‖(p'_i − p'_j) − R_i (p_i − p_j)‖²

with cotangent weights w_ij = (cot α_ij + cot β_ij) / 2, the off-diagonal of the cotangent
Laplacian (geometry/laplacian.py). Constrained vertices (fixed ones at rest, handles where the
user drags them) are eliminated. Each iteration alternates

- local step (local_step.py, compiled per one-ring; polar.py, the vectorized form): R_i from the
  SVD of S_i = Σ_j w_ij e_ij e'_ij^T = U Σ V^T, R_i = V U^T, the sign of U's last column flipped
  when det(V U^T) < 0 (eq. 6 and the reflection remark after it);
- global step: L p' = b, b_i = Σ_j (w_ij / 2)(R_i + R_j)(p_i − p_j) (eq. 8–9), L's free block
  factorized once per constraint set, so an iteration (and a drag) costs two triangular solves.

Neither step raises E, so the energies of successive iterations never increase.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ..connectivity import connected_components
from ..errors import GeometryError
from ..laplacian import cotangent_laplacian, topology
from ..mesh import TriMesh
from ..validate import all_finite, choice, float_array, integer
from .local_step import OneRings, rhs_and_energy, rotations_of
from .polar import rotations_soa, rotations_svd

WEIGHTS = ("cotangent", "uniform")


class ArapResult(NamedTuple):
    positions: np.ndarray  # (V, 3) deformed positions
    energies: np.ndarray  # (iterations + 1,) E of the initial guess, then after each iteration
    rotations: np.ndarray  # (V, 3, 3) the best rotations of the final positions


class _Operators(NamedTuple):
    """What depends on the rest mesh alone, shared by every constraint set of one mesh."""

    rest: np.ndarray  # (V, 3)
    a: np.ndarray  # (E,) edge ends, a < b
    b: np.ndarray
    w: np.ndarray  # (E,) edge weights
    e: np.ndarray  # (3, E) rest edge vectors p_a − p_b, one row per coordinate
    we: np.ndarray  # (3, E) w · e, the covariance's rest factor
    lap: sp.csr_matrix  # (V, V) Σ w on the diagonal, −w off it: positive semi-definite
    signed: sp.csr_matrix  # (V, E) +1 at a, −1 at b: scatters an edge vector to both ends
    unsigned: sp.csr_matrix  # (V, E) |signed|: the covariance outer product is the same from both ends
    unused: np.ndarray  # (V,) no face uses the vertex: it stays at rest, outside the system
    rings: OneRings  # the half-edges by vertex, for the compiled local step


def _operators(mesh: TriMesh, weights: str) -> _Operators:
    if not isinstance(mesh, TriMesh):
        raise GeometryError(f"mesh must be a TriMesh (triangles), got {type(mesh).__name__}")
    weights = choice(weights, "weights", WEIGHTS)
    topo = topology(mesh)  # mesh core's unique edges; raises on an edge of more than two faces
    a, b = topo.edges[:, 0], topo.edges[:, 1]
    if weights == "cotangent":
        w = np.asarray(cotangent_laplacian(mesh)[a, b]).ravel()
    else:
        w = np.ones(len(a))
    p = mesh.positions
    n, ne = mesh.n_vertices, len(a)
    e = np.ascontiguousarray((p[a] - p[b]).T)
    rows = np.concatenate([a, b])
    cols = np.concatenate([np.arange(ne)] * 2)
    signed = sp.csr_matrix((np.concatenate([np.ones(ne), -np.ones(ne)]), (rows, cols)), shape=(n, ne))
    unsigned = abs(signed).tocsr()
    # L = D^T diag(w) D with D the signed incidence: Σ w on the diagonal, −w_ij off it
    lap = (signed @ sp.diags(w) @ signed.T).tocsr()
    return _Operators(p, a, b, w, e, w * e, lap, signed, unsigned, topo.unused, OneRings(p, a, b, w))


def _indices(values, name: str, n: int) -> np.ndarray:
    a = np.asarray(values if values is not None else np.zeros(0, dtype=np.int64))
    if a.size == 0:
        return np.zeros(0, dtype=np.int64)
    if a.ndim != 1 or not (np.issubdtype(a.dtype, np.integer)):
        raise GeometryError(f"{name} must be a 1-D array of integer vertex indices, got shape {a.shape} "
                            f"dtype {a.dtype}")
    bad = (a < 0) | (a >= n)
    if bad.any():
        k = int(np.argmax(bad))
        raise GeometryError(f"{name}[{k}] = {int(a[k])} is out of range: valid vertex indices are 0..{n - 1}")
    u, counts = np.unique(a, return_counts=True)
    if np.any(counts > 1):
        raise GeometryError(f"{name} lists vertex {int(u[np.argmax(counts > 1)])} more than once")
    return a.astype(np.int64)


class ArapSolver:
    """ARAP editing of one mesh with one set of fixed and handle vertices (Sorkine & Alexa 2007).

    Building it computes the weights and factorizes the free block of L once; `solve` reuses
    the factorization for every iteration and every new handle position (a drag). A new set of
    handles is `with_constraints`, which keeps the mesh's operators and only re-factorizes."""

    def __init__(self, mesh: TriMesh, fixed, handles, weights: str = "cotangent", _ops: _Operators | None = None):
        self.ops = _ops if _ops is not None else _operators(mesh, weights)
        self.mesh = mesh
        self.weights = weights
        n = len(self.ops.rest)
        self.fixed = _indices(fixed, "fixed", n)
        self.handles = _indices(handles, "handles", n)
        both = np.intersect1d(self.fixed, self.handles)
        if len(both):
            raise GeometryError(f"vertex {int(both[0])} is both fixed and a handle: the two sets must not overlap")
        # vertices no face uses have no energy; they are held at rest, outside the user's sets
        extra = np.setdiff1d(np.flatnonzero(self.ops.unused), np.concatenate([self.fixed, self.handles]))
        self._extra = extra
        self.constrained = np.concatenate([self.fixed, self.handles, extra])
        mask = np.zeros(n, dtype=bool)
        mask[self.constrained] = True
        self._check_components(mask)
        self.free = np.flatnonzero(~mask)
        lap = self.ops.lap
        rows = lap[self.free]
        self._a_fc = rows[:, self.constrained].tocsr()
        a_ff = rows[:, self.free].tocsc()
        # symmetric pattern: minimum degree on A^T + A keeps the fill of the bar's long band low
        self._lu = splu(a_ff, permc_spec="MMD_AT_PLUS_A") if len(self.free) else None

    def _check_components(self, mask: np.ndarray) -> None:
        n = len(mask)
        count, label = connected_components(n, self.ops.a, self.ops.b)
        held = np.zeros(count, dtype=bool)
        held[label[mask]] = True
        if not held.all():
            v = int(np.flatnonzero(~held[label])[0])
            raise GeometryError(f"the part of the mesh containing vertex {v} has no fixed or handle vertex: "
                                "every connected part needs at least one, or its position is undetermined")

    def with_constraints(self, fixed, handles) -> "ArapSolver":
        """A solver for the same mesh and weights with another set of fixed and handle vertices:
        the operators are shared, only the free block is factorized again."""
        return ArapSolver(self.mesh, fixed, handles, self.weights, _ops=self.ops)

    def _targets(self, handle_positions, fixed_positions) -> np.ndarray:
        """(C, 3) positions of the constrained vertices in `constrained` order."""
        rest = self.ops.rest
        h = all_finite(float_array(handle_positions, "handle_positions"), "handle_positions")
        if h.shape != (len(self.handles), 3):
            raise GeometryError(f"handle_positions must have shape ({len(self.handles)}, 3), one row per handle, "
                                f"got {h.shape}")
        if fixed_positions is None:
            f = rest[self.fixed]
        else:
            f = all_finite(float_array(fixed_positions, "fixed_positions"), "fixed_positions")
            if f.shape != (len(self.fixed), 3):
                raise GeometryError(f"fixed_positions must have shape ({len(self.fixed)}, 3), one row per fixed "
                                    f"vertex, got {f.shape}")
        return np.concatenate([f, h.reshape(-1, 3), rest[self._extra]])

    def _solve_free(self, rhs: np.ndarray, targets: np.ndarray) -> np.ndarray:
        out = np.empty_like(self.ops.rest)
        out[self.constrained] = targets
        if self._lu is not None:
            out[self.free] = self._lu.solve(rhs[self.free] - self._a_fc @ targets)
        return out

    def local_step(self, positions: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
        """Best rotations (V, 3, 3) of `positions`, the energy with them, and the global step's
        right-hand side b (V, 3): local_step.py's compiled one-ring loops, equal to
        `local_step_numpy` up to rounding."""
        g = self.ops.rings
        p = np.ascontiguousarray(positions, dtype=np.float64)
        n = len(p)
        rot = np.empty((n, 3, 3))
        ok = np.empty(n, dtype=np.bool_)
        cov = rotations_of(g.ptr, g.nbr, g.we, p, rot, ok)
        if not ok.all():  # rank 0 or 1: the rotation is not unique; take the SVD's choice (polar.py)
            rot[~ok] = rotations_svd(cov[~ok])
        rhs = np.empty((n, 3))
        energy = rhs_and_energy(g.ptr, g.nbr, g.w, g.e, p, rot, rhs)
        return rot, float(energy), rhs

    def local_step_numpy(self, positions: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
        """`local_step` vectorized over edges with numpy: the reference it is tested against.

        Entry-major throughout: every array is one coordinate (or matrix entry) over all edges or
        vertices, gathered with 1-D takes; a (E, 3, 3) stack of gathered rotations would cost
        several times more (geometry/laplacian.py's edge_vectors says the same of positions)."""
        o = self.ops
        pt = np.ascontiguousarray(positions.T)
        ed = [x.take(o.a) - x.take(o.b) for x in pt]  # deformed edge vectors e', per coordinate
        # S_i = Σ_j w e e'^T: the same outer product from both ends of an edge (e_ji = −e_ij)
        cov = np.empty((3, 3, len(pt[0])))
        for i in range(3):
            for j in range(3):
                cov[i, j] = o.unsigned @ (o.we[i] * ed[j])
        rot = rotations_soa(cov)
        # R_a e and R_b e for every edge: the energy and b both need them
        ra = [sum(rot[i, j].take(o.a) * o.e[j] for j in range(3)) for i in range(3)]
        rb = [sum(rot[i, j].take(o.b) * o.e[j] for j in range(3)) for i in range(3)]
        # the spokes energy from both ends: ‖e' − R_a e‖² at a and ‖e' − R_b e‖² at b (signs cancel)
        res = np.zeros(len(o.w))
        for i in range(3):
            d = ed[i] - ra[i]
            res += d * d
            d = ed[i] - rb[i]
            res += d * d
        # a multiply and a sum, not a BLAS dot: OpenBLAS threads a dot this long, and on busy
        # cores its workers' wake-up costs more than the sum (benchmarks/deform.py)
        res *= o.w
        energy = float(res.sum())
        half = 0.5 * o.w
        rhs = np.stack([o.signed @ (half * (ra[i] + rb[i])) for i in range(3)], axis=1)
        return rot.transpose(2, 0, 1), energy, rhs

    def solve(self, handle_positions, iterations: int = 10, initial=None, fixed_positions=None) -> ArapResult:
        """Positions minimizing the ARAP energy with the handles at `handle_positions` (H, 3) and
        the fixed vertices at rest (or at `fixed_positions`), after `iterations` local/global
        steps from `initial` (V, 3; default the rest pose; while dragging, the last frame's result)."""
        iterations = integer(iterations, "iterations", 0, 10_000)
        targets = self._targets(handle_positions, fixed_positions)
        if initial is None:
            p = self.ops.rest.copy()
        else:
            p = all_finite(float_array(initial, "initial"), "initial")
            if p.shape != self.ops.rest.shape:
                raise GeometryError(f"initial must have shape {self.ops.rest.shape}, got {p.shape}")
            p = p.copy()
        p[self.constrained] = targets
        energies = np.empty(iterations + 1)
        rot, energies[0], rhs = self.local_step(p)
        for k in range(iterations):
            p = self._solve_free(rhs, targets)
            rot, energies[k + 1], rhs = self.local_step(p)
        return ArapResult(p, energies, rot)

    def iterate(self, positions, handle_positions, fixed_positions=None) -> tuple[np.ndarray, float]:
        """One local + global step from `positions` (V, 3): the new positions and the energy of
        the given ones (with their best rotations). What a frame of dragging costs; `solve` is
        this in a loop plus a last local step for the result's energy."""
        targets = self._targets(handle_positions, fixed_positions)
        _, energy, rhs = self.local_step(np.asarray(positions, dtype=float))
        return self._solve_free(rhs, targets), energy

    def laplacian_editing(self, handle_positions, fixed_positions=None) -> np.ndarray:
        """Naive Laplacian editing: keep the rest Laplacian coordinates δ = L p and solve L p' = δ
        with the constraints. Rotating handles then shears and shrinks the details, since δ keeps
        its rest direction; what ARAP's rotated right-hand side repairs."""
        targets = self._targets(handle_positions, fixed_positions)
        return self._solve_free(self.ops.lap @ self.ops.rest, targets)


def arap_energy(rest, deformed, rotations, weights) -> float:
    """E = Σ_i Σ_{j∈N(i)} w_ij ‖(p'_i − p'_j) − R_i (p_i − p_j)‖² (Sorkine & Alexa, eq. 3) for
    given rotations (V, 3, 3) and weights as a symmetric sparse (V, V) matrix whose off-diagonal
    holds w_ij (the cotangent Laplacian will do: its diagonal is ignored); each edge counts from
    both ends."""
    p = np.asarray(rest, dtype=float)
    q = np.asarray(deformed, dtype=float)
    r = np.asarray(rotations, dtype=float)
    upper = sp.triu(sp.coo_matrix(weights), k=1).tocoo()
    a, b, w = upper.row, upper.col, upper.data
    e, ed = p[a] - p[b], q[a] - q[b]
    da = ed - np.einsum("eij,ej->ei", r[a], e)
    db = ed - np.einsum("eij,ej->ei", r[b], e)
    return float(w @ (np.einsum("ij,ij->i", da, da) + np.einsum("ij,ij->i", db, db)))


def laplacian_editing(mesh: TriMesh, fixed, handles, handle_positions, weights: str = "cotangent") -> np.ndarray:
    """(V, 3) naive Laplacian editing of `mesh` (see `ArapSolver.laplacian_editing`)."""
    return ArapSolver(mesh, fixed, handles, weights).laplacian_editing(handle_positions)
