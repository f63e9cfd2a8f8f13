"""Mesh smoothing filters, all with boundary vertices fixed (as the course says).

- Explicit Laplacian smoothing p ← p + λ L p, 0 < λ < 1, m iterations (Taubin 1995, §3), with
  uniform (umbrella) weights or cotangent weights normalized per row (Desbrun et al. 1999, §5.5).
- Taubin λ|μ (Taubin 1995, "A signal processing approach to fair surface design"): each
  iteration a shrinking step λ > 0 then an inflating step μ < 0, |μ| > λ; frequencies below the
  pass-band k_PB = 1/λ + 1/μ pass unchanged (`pass_band`).
- Implicit fairing (Desbrun, Meyer, Schröder & Barr 1999): (M − t L) p' = M p per step with the
  cotangent L and mixed area M (or (I − t L) p' = p with the umbrella L), unconditionally stable;
  the sparse LU factorization is cached per t.
- `explicit_flow`: the same flow's forward Euler step p ← p + t M⁻¹ L p (Desbrun et al. 1999, §4:
  stable only for t below about 2/λ_max), the counterpart that shows why the implicit one is used;
  it stops at the first iterate that leaves a bound and says so (`Smoothed.diverged_at`).
- Spectral low-pass (Taubin 1995 §6; Vallet & Lévy 2008, "Spectral geometry processing with
  manifold harmonics"): the first k eigenvectors of −L φ = λ M φ (shift-invert eigsh), p' = Φ Φᵀ M p;
  eigenpairs are cached per mesh, so moving k after the first solve is a matrix product.
- `add_noise`: seeded displacement along the vertex normals, scaled by the mean edge length.

Every filter returns a `Smoothed` (the new mesh, and the signed volume after every iteration for
closed meshes, so shrinkage is measurable). `SmoothingOperators(mesh)` caches the operators of
one mesh; the filters take it as `ops=` so a slider move costs only the iterations.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from .errors import GeometryError
from .laplacian import (CotangentPattern, Topology, areas_from_corners, as_trimesh, corner_cotangents,
                        cotangent_from_corners, normalized, topology, uniform_laplacian)
from .mesh import TriMesh
from .normals import vertex_normals
from .validate import choice, integer, number, positive

WEIGHTS = ("uniform", "cotangent")
MAX_ITERATIONS = 10_000
DIVERGENCE = 10.0  # explicit_flow has diverged once a vertex is this many bounding-box diagonals out


@dataclass(eq=False)
class Smoothed:
    """A filter's result: the new mesh and, for a closed mesh, its signed volume after each
    iteration (volumes[0] is the input's); None for a mesh with boundary."""

    mesh: TriMesh
    volumes: np.ndarray | None
    diverged_at: int | None = None  # explicit_flow: the iteration that left the bound (mesh: the one before)

    @property
    def volume_change(self) -> np.ndarray | None:
        """(iterations + 1,) relative volume change vs the input: V_i / V_0 − 1."""
        return None if self.volumes is None else self.volumes / self.volumes[0] - 1.0


class SmoothingOperators:
    """The operators of one mesh, each built on first use and kept: the uniform and normalized
    cotangent step matrices (boundary rows zero), the cotangent Laplacian and mixed areas, the
    sparse LU of the implicit system per (t, weights), and the Laplacian eigenpairs.

    `with_positions(p)` gives the operators of the same connectivity at new positions, keeping
    what depends only on connectivity (edges, boundary, the uniform Laplacian, the cotangent
    Laplacian's CSR pattern): all the operators derived from one mesh share those caches."""

    def __init__(self, mesh: TriMesh, topo: Topology | None = None, uniform=None, *, eigen_block: int = 100,
                 _shared: dict | None = None):
        self.mesh = as_trimesh(mesh)
        self.eigen_block = integer(eigen_block, "eigen_block", 1)
        self.topo = topo or topology(self.mesh)
        # connectivity-only caches, one dict for a mesh and every with_positions of it
        self._shared = {} if _shared is None else _shared
        self._reused = _shared is not None
        if uniform is not None:
            self._shared["uniform"] = uniform
        self._factors: dict[tuple, object] = {}
        self._eigen: tuple[np.ndarray, np.ndarray] | None = None
        f = self.mesh.faces
        self._f = (f[:, 0].copy(), f[:, 1].copy(), f[:, 2].copy())  # 1-D takes: the volume's gathers

    def with_positions(self, mesh_or_positions) -> SmoothingOperators:
        """Operators of a mesh with these faces at new positions (a TriMesh of the same faces, e.g.
        `add_noise`'s result, or a (V, 3) array), sharing the connectivity-only caches."""
        m = mesh_or_positions
        if not isinstance(m, TriMesh):
            m = TriMesh(m, self.mesh.faces)
        elif m.faces is not self.mesh.faces and not np.array_equal(m.faces, self.mesh.faces):
            raise GeometryError("with_positions needs a mesh with the same faces as the operators' mesh")
        if m.n_vertices != self.mesh.n_vertices:
            raise GeometryError(f"new positions have {m.n_vertices} rows, the mesh has {self.mesh.n_vertices}")
        return SmoothingOperators(m, self.topo, eigen_block=self.eigen_block, _shared=self._shared)

    @property
    def fixed(self) -> np.ndarray:
        """(V,) bool: vertices the filters keep still (the boundary, and vertices no face uses)."""
        return self.topo.boundary | self.topo.unused

    @property
    def is_closed(self) -> bool:
        return not self.topo.boundary.any()

    @property
    def uniform(self) -> sp.csr_matrix:
        """The umbrella Laplacian, fixed rows zero (connectivity only: shared by with_positions)."""
        if "uniform" not in self._shared:
            self._shared["uniform"] = uniform_laplacian(self.mesh, self.fixed, self.topo)
        return self._shared["uniform"]

    @property
    def pattern(self) -> CotangentPattern:
        """Where the cotangent Laplacian stores each corner's weight (connectivity only: shared)."""
        if "pattern" not in self._shared:
            self._shared["pattern"] = CotangentPattern(self.mesh.faces, self.topo.edges, self.mesh.n_vertices)
        return self._shared["pattern"]

    @cached_property
    def _corners(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # one pass of corner cotangents serves the Laplacian and the areas, each built when first
        # asked for: a cotangent Taubin after a noise move needs no areas
        return corner_cotangents(self.mesh.positions, self.mesh.faces)

    @cached_property
    def cotangent(self) -> sp.csr_matrix:
        """The cotangent Laplacian (libigl's cotmatrix convention, boundary rows included); the
        same matrix as `cotangent_operators`."""
        # the pattern costs about one COO build and saves most of each later one: worth it once the
        # connectivity is reused at new positions (with_positions), not for a one-off mesh
        reuse = self._reused or "pattern" in self._shared
        return cotangent_from_corners(self.mesh.faces, self._corners[0], self.mesh.n_vertices,
                                      self.pattern if reuse else None)

    @cached_property
    def areas(self) -> np.ndarray:
        """(V,) the mixed Voronoi mass matrix's diagonal."""
        return areas_from_corners(self.mesh.faces, *self._corners, self.mesh.n_vertices)

    @cached_property
    def cotangent_step(self) -> sp.csr_matrix:
        return normalized(self.cotangent, self.fixed)

    @cached_property
    def cotangent_flow(self) -> sp.csr_matrix:
        """M⁻¹ L (the Laplace–Beltrami operator), fixed and zero-area rows zero: the explicit flow's."""
        live = ~self.fixed & (self.areas > 0)
        inv = np.zeros(len(live))
        inv[live] = 1.0 / self.areas[live]
        out = self.cotangent.tocsr(copy=True)
        out.data *= np.repeat(inv, np.diff(out.indptr))  # row scaling in place, as in `normalized`
        out.eliminate_zeros()
        return out

    def step_matrix(self, weights: str) -> sp.csr_matrix:
        weights = choice(weights, "weights", WEIGHTS)
        return self.uniform if weights == "uniform" else self.cotangent_step

    def volume(self, pt: np.ndarray) -> float:
        """Signed volume Σ p0 · (p1 × p2) / 6 of positions given as (3, V) rows (divergence
        theorem; > 0 for outward faces).

        One coordinate at a time: a 1-D take is several times faster than p[f] on (V, 3) rows, and
        this runs once per iteration of every filter. The dot products are einsum's, not BLAS's: a
        BLAS dot of this size wakes its worker threads, and on a loaded 2-core machine a call then
        waits for one to be scheduled (up to 20 ms, measured), which a slider cannot afford."""
        (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = ([pt[d].take(i) for d in range(3)] for i in self._f)
        dot = lambda a, b: np.einsum("i,i->", a, b)  # noqa: E731
        return float((dot(x0, y1 * z2 - z1 * y2) + dot(y0, z1 * x2 - x1 * z2) + dot(z0, x1 * y2 - y1 * x2)) / 6.0)

    @cached_property
    def input_volume(self) -> float:
        """The signed volume of the operators' mesh (every filter's volumes[0]), computed once."""
        return self.volume(np.ascontiguousarray(self.mesh.positions.T))

    @cached_property
    def vertex_normals(self) -> np.ndarray:
        """(V, 3) area-weighted unit vertex normals of the mesh (the noise's directions)."""
        return vertex_normals(self.mesh.positions, self.mesh.faces, "area")

    @cached_property
    def mean_edge_length(self) -> float:
        e, p = self.topo.edges, self.mesh.positions
        return float(np.sqrt(sum((p[:, d].take(e[:, 0]) - p[:, d].take(e[:, 1])) ** 2 for d in range(3))).mean())

    def implicit_solver(self, t: float, weights: str):
        """The LU of (M − t L) (cotangent) or (I − t L) (uniform), fixed rows replaced by identity
        rows so those vertices solve to their own positions; cached per (t, weights)."""
        key = (float(t), weights)
        if key not in self._factors:
            if len(self._factors) >= 8:  # a slider over t must not keep every factorization
                self._factors.pop(next(iter(self._factors)))
            fixed = self.fixed
            if weights == "uniform":
                mass, lap = np.ones(len(fixed)), self.uniform
            else:
                mass = np.where(fixed, 1.0, self.areas)
                lap = sp.diags(np.where(fixed, 0.0, 1.0)) @ self.cotangent
            a = (sp.diags(mass) - t * lap).tocsc()
            self._factors[key] = (sla.splu(a), mass)
        return self._factors[key]

    def eigenpairs(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """The k smallest eigenpairs of −L φ = λ M φ (cotangent L, mixed-area M), ascending, with
        M-orthonormal eigenvectors (V, k). The first call solves for max(k, eigen_block) at once
        (shift-invert eigsh near 0); later calls with k no larger only slice."""
        n = self.mesh.n_vertices
        k = integer(k, "k", 1, n - 1)
        if self._eigen is None or self._eigen[0].size < k:
            want = min(max(k, self.eigen_block), n - 1)
            # With M diagonal, −Lφ = λMφ is the standard symmetric problem S ψ = λ ψ for
            # S = M^-1/2 (−L) M^-1/2 and φ = M^-1/2 ψ: Lanczos then needs no M-inner products.
            d = 1.0 / np.sqrt(np.where(self.areas > 0, self.areas, 1.0))
            s = (sp.diags(d) @ (-self.cotangent) @ sp.diags(d)).tocsc()
            # S is singular (constants): shift-invert about a small negative σ keeps S − σI
            # invertible while still finding the eigenvalues nearest 0 first. A seeded random
            # start vector: the same mesh gives the same basis (ARPACK's default is unseeded), and
            # unlike a constant start it is not orthogonal to the odd harmonics of a symmetric mesh.
            sigma = -1e-8 * float(s.diagonal().mean())
            v0 = np.random.default_rng(0).uniform(-1.0, 1.0, n)
            vals, psi = sla.eigsh(s, k=want, sigma=sigma, which="LM", v0=v0, tol=1e-12)
            order = np.argsort(vals)
            self._eigen = (vals[order], d[:, None] * psi[:, order])
        return self._eigen[0][:k], self._eigen[1][:, :k]


def _operators(mesh, ops: SmoothingOperators | None) -> SmoothingOperators:
    if ops is None:
        return SmoothingOperators(mesh)
    if ops.mesh is not mesh:
        raise GeometryError("ops were built for another mesh: pass SmoothingOperators(mesh) of this mesh")
    return ops


def _run(ops: SmoothingOperators, steps, iterations: int, track: bool, guard: bool = False) -> Smoothed:
    # coordinates as rows of a (3, V) array: three 1-D sparse products are faster than one on
    # (V, 3), and the volume reads contiguous coordinates
    pt = np.ascontiguousarray(ops.mesh.positions.T)
    vols = [ops.input_volume] if track else None
    diverged = None
    if guard:  # a conditionally stable filter: stop before the coordinates overflow to inf/NaN
        lo, hi = pt.min(axis=1), pt.max(axis=1)
        centre, bound = (lo + hi)[:, None] / 2, DIVERGENCE * max(float(np.linalg.norm(hi - lo)), 1e-300)
    for i in range(iterations):  # the filter's iterations: each is whole-mesh sparse products
        last = pt.copy() if guard else None
        for step in steps:
            pt = step(pt)  # may update pt in place: it is this function's own copy
        # written as "not <=" so that NaN counts as out of bounds
        if guard and not np.abs(pt - centre).max() <= bound:
            pt, diverged = last, i + 1
            break
        if track:
            vols.append(ops.volume(pt))
    return Smoothed(TriMesh(pt.T.copy(), ops.mesh.faces), np.array(vols) if track else None, diverged)


def _check_iterations(iterations) -> int:
    return integer(iterations, "iterations", 0, MAX_ITERATIONS)


def laplacian_smooth(mesh: TriMesh, lam: float = 0.5, iterations: int = 10, weights: str = "uniform",
                     *, ops: SmoothingOperators | None = None, volumes: bool = True) -> Smoothed:
    """Explicit Laplacian smoothing p ← p + λ L p, `iterations` times (Taubin 1995, §3); shrinks."""
    lam = number(lam, "lam")
    if not 0.0 < lam < 1.0:
        raise GeometryError(f"lam must be in (0, 1) for a stable explicit step, got {lam}")
    ops = _operators(mesh, ops)
    lap = ops.step_matrix(weights)
    return _run(ops, [_explicit(lap, lam)], _check_iterations(iterations), volumes and ops.is_closed)


def _explicit(lap: sp.csr_matrix, lam: float):
    def step(pt):
        for row in pt:  # x, y, z
            d = lap @ row
            d *= lam
            row += d
        return pt

    return step


def pass_band(lam: float, mu: float) -> float:
    """Taubin's pass-band frequency k_PB = 1/λ + 1/μ (0.113 for the defaults 0.5, −0.53)."""
    return 1.0 / lam + 1.0 / mu


def taubin_smooth(mesh: TriMesh, lam: float = 0.5, mu: float = -0.53, iterations: int = 10,
                  weights: str = "uniform", *, ops: SmoothingOperators | None = None,
                  volumes: bool = True) -> Smoothed:
    """Taubin λ|μ smoothing (Taubin 1995): per iteration p ← p + λ L p, then p ← p + μ L p, with
    λ > 0, μ < 0 and |μ| > λ, so the pass-band k_PB = 1/λ + 1/μ is positive; little shrinkage."""
    lam, mu = number(lam, "lam"), number(mu, "mu")
    if not 0.0 < lam < 1.0:
        raise GeometryError(f"lam must be in (0, 1), got {lam}")
    if not (mu < 0.0 and -mu > lam and -mu < 1.0):
        raise GeometryError(f"mu must be negative with lam < |mu| < 1 (lam = {lam}), got {mu}")
    ops = _operators(mesh, ops)
    lap = ops.step_matrix(weights)
    steps = [_explicit(lap, lam), _explicit(lap, mu)]
    return _run(ops, steps, _check_iterations(iterations), volumes and ops.is_closed)


def implicit_fairing(mesh: TriMesh, t: float = 1e-3, iterations: int = 1, weights: str = "cotangent",
                     *, ops: SmoothingOperators | None = None, volumes: bool = True) -> Smoothed:
    """Implicit fairing (Desbrun et al. 1999): per step solve (M − t L) p' = M p (cotangent L,
    mixed-area M; t is an area, as in mean curvature flow) or (I − t L) p' = p (umbrella L, t
    dimensionless). Backward Euler: stable for any t > 0; the factorization is reused."""
    t = positive(t, "t")
    weights = choice(weights, "weights", WEIGHTS)
    ops = _operators(mesh, ops)
    lu, mass = ops.implicit_solver(t, weights)
    step = lambda pt: np.ascontiguousarray(lu.solve((mass * pt).T).T)  # noqa: E731
    return _run(ops, [step], _check_iterations(iterations), volumes and ops.is_closed)


def explicit_flow(mesh: TriMesh, t: float = 1e-3, iterations: int = 1, weights: str = "cotangent",
                  *, ops: SmoothingOperators | None = None, volumes: bool = True) -> Smoothed:
    """The forward Euler step of implicit fairing's flow with the same t: p ← p + t M⁻¹ L p
    (cotangent; t an area) or p ← p + t L p (umbrella). Desbrun et al. 1999, §4: stable only while
    t·λ_max < 2, so a step implicit fairing takes in one go makes this one explode. It stops at the
    first iterate with a coordinate non-finite or more than DIVERGENCE bounding-box diagonals from
    the input's centre and returns the one before, with `diverged_at` that iteration's number."""
    t = positive(t, "t")
    weights = choice(weights, "weights", WEIGHTS)
    ops = _operators(mesh, ops)
    lap = ops.uniform if weights == "uniform" else ops.cotangent_flow
    return _run(ops, [_explicit(lap, t)], _check_iterations(iterations), volumes and ops.is_closed, guard=True)


def spectral_smooth(mesh: TriMesh, k: int = 20, *, ops: SmoothingOperators | None = None,
                    volumes: bool = True) -> Smoothed:
    """Spectral low-pass (Vallet & Lévy 2008): p' = Φ_k Φ_kᵀ M p with the first k manifold
    harmonics (M-orthonormal), then boundary vertices reset to their positions (the basis is
    the free-boundary one; the reset keeps the filters' fixed-boundary rule)."""
    ops = _operators(mesh, ops)
    _, phi = ops.eigenpairs(k)
    p0 = ops.mesh.positions
    p = phi @ (phi.T @ (ops.areas[:, None] * p0))
    p[ops.fixed] = p0[ops.fixed]
    vols = np.array([ops.input_volume, ops.volume(p.T.copy())]) if volumes and ops.is_closed else None
    return Smoothed(TriMesh(p, ops.mesh.faces), vols)


def eigenvector(mesh: TriMesh, index: int, *, ops: SmoothingOperators | None = None) -> np.ndarray:
    """(V,) the index-th manifold harmonic (0 is the constant one), for display through a colormap."""
    ops = _operators(mesh, ops)
    index = integer(index, "index", 0, ops.mesh.n_vertices - 2)
    return ops.eigenpairs(index + 1)[1][:, index].copy()


def mean_edge_length(mesh: TriMesh, *, ops: SmoothingOperators | None = None) -> float:
    """The mean length of the mesh's unique edges (the noise's unit); kept on `ops` when given."""
    return _operators(mesh, ops).mean_edge_length


def add_noise(mesh: TriMesh, amount: float = 0.2, seed: int = 0, *, ops: SmoothingOperators | None = None) -> TriMesh:
    """Each free vertex moved along its area-weighted normal by a uniform random amount in
    [−a, a]·h, h the mean edge length (seeded: same inputs, same bytes). Boundary vertices stay,
    so the fixed-boundary filters can remove all of the noise."""
    amount = number(amount, "amount")
    if amount < 0:
        raise GeometryError(f"amount must be >= 0 (a fraction of the mean edge length), got {amount}")
    seed = integer(seed, "seed", 0)
    ops = _operators(mesh, ops)
    m = ops.mesh
    d = np.random.default_rng(seed).uniform(-1.0, 1.0, m.n_vertices) * (amount * ops.mean_edge_length)
    d[ops.fixed] = 0.0
    return TriMesh(m.positions + d[:, None] * ops.vertex_normals, m.faces)
