"""Mesh simplification, one method per module, behind one entry point:

    simplify(mesh, method, target_faces, **options) -> TriMesh

- "clustering": vertex clustering on a grid (Rossignac & Borrel 1993; quadric-optimal cell
  points of Lindstrom 2000 as an option), clustering.py; topology may change.
- "melax": Melax 1998's edge cost, greedy edge collapse of u onto v, melax.py.
- "qem": quadric error metrics (Garland & Heckbert 1997), qem.py.

The collapse methods keep a manifold mesh manifold with its genus and boundary loops (the link
condition) and reject collapses that flip faces; they raise GeometryError for non-manifold or
inconsistently oriented input. `decimate` returns the collapse record and carried attributes
too (per vertex, or per corner with seams kept: corner_attributes, wedges.py);
`ProgressiveMesh` (Hoppe 1996) stores the whole sequence once and extracts any level;
`topology_report` gives χ, genus and non-manifold elements of any result.
"""

from __future__ import annotations

from ..errors import GeometryError
from ..mesh import TriMesh
from ._prepare import check_target, prepare
from ._result import CollapseRecord, Decimation, check_attributes, finish
from .wedges import charts, check_corner_attributes, seam_edges
from .report import TopologyReport, topology_report

METHODS = ("clustering", "melax", "qem")


def _run(mesh, method, target, options):
    prep = prepare(mesh, method)
    attrs = check_attributes(options.pop("attributes", None), mesh.n_vertices)
    corners = charts(mesh.faces, check_corner_attributes(options.pop("corner_attributes", None), mesh.faces))
    if method == "qem":
        from .qem import run_qem

        if corners:  # seams kept as boundaries are (wedges.seam_edges)
            options["seams"] = seam_edges(prep.faces, corners)
        out = run_qem(prep, target, **options)
    else:
        from .melax import run_melax

        out = run_melax(prep, target, **options)
    P, T, t_alive, kept, removed, cost, pos, t, nfaces, death = out
    rec = CollapseRecord(mesh.n_vertices, prep.n_edges, mesh.n_faces, kept, removed, cost, pos, t, nfaces, death)
    return finish(P, T, t_alive, rec, attrs, mesh, corners)


def decimate(mesh: TriMesh, method: str, target_faces: int, **options) -> Decimation:
    """Edge-collapse simplification ("melax" or "qem") with its record; see simplify."""
    if method not in ("melax", "qem"):
        raise GeometryError(f"decimate: method must be 'melax' or 'qem', got {method!r}")
    target = check_target(target_faces, getattr(mesh, "n_faces", 0))
    return _run(mesh, method, target, dict(options))


def simplify(mesh: TriMesh, method: str, target_faces: int, **options) -> TriMesh:
    """Simplify `mesh` towards `target_faces` faces with `method` in METHODS.

    Edge collapse stops at target_faces or earlier when no legal collapse is left (or, for qem,
    when the cheapest costs more than max_error). Clustering's face count follows from its
    grid, so target_faces is only used to choose the grid when `grid` is not given.

    Options: qem: boundary_weight=100.0, min_cos=0.0, max_error=inf, weighting="uniform" | "area",
    seam_weight=100.0 (decimate with corner_attributes); melax: min_cos=0.0;
    clustering: grid, offset=0.0, representative="barycenter" | "quadric"."""
    if method not in METHODS:
        raise GeometryError(f"simplify: method must be one of {', '.join(METHODS)}, got {method!r}")
    for key in ("attributes", "corner_attributes"):
        if key in options:
            raise GeometryError(f"simplify returns the mesh only: decimate(mesh, method, target_faces, "
                                f"{key}=...) carries attributes through the collapses")
    if method == "clustering":
        from .clustering import cluster

        return cluster(mesh, target_faces=target_faces, **options)
    return decimate(mesh, method, target_faces, **options).mesh


def __getattr__(name):
    # the progressive mesh pulls in its own compiled kernels; import it only when asked for
    if name == "ProgressiveMesh":
        from .progressive import ProgressiveMesh

        return ProgressiveMesh
    raise AttributeError(name)


__all__ = ["METHODS", "CollapseRecord", "Decimation", "ProgressiveMesh", "TopologyReport", "decimate",
           "simplify", "topology_report"]
