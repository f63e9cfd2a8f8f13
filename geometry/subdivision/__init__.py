"""Subdivision surfaces, one scheme per module, all vectorized numpy:

    midpoint        linear 1 -> 4 triangles, or bilinear quads for other polygons
    loop            Loop 1987, approximating, triangles
    butterfly       modified Butterfly (Dyn, Levin & Gregory 1990; Zorin et al. 1996), interpolating
    sqrt3           Kobbelt 2000, approximating, triangles × 3 per step
    catmull-clark   Catmull & Clark 1978, approximating, any polygons -> quads
    doo-sabin       Doo & Sabin 1978, approximating, dual: any polygons -> polygons (a face per
                    old face, interior edge and interior vertex)

Triangle schemes do not triangulate polygons silently: a face that is not a triangle is
a GeometryError that names it (triangulate with PolyMesh.to_trimesh(), or use
Catmull-Clark). A non-manifold edge is a GeometryError for every scheme.
"""

from __future__ import annotations

from ..errors import GeometryError
from ._topology import MAX_LEVEL, check_level
from .butterfly import butterfly_levels, butterfly_subdivide
from .catmull_clark import catmull_clark_levels, catmull_clark_subdivide
from .doo_sabin import doo_sabin_levels, doo_sabin_subdivide
from .loop import loop_levels, loop_subdivide
from .midpoint import midpoint_levels, midpoint_subdivide
from .predict import SCHEMES, max_level, predict_faces, scheme_name
from .sqrt3 import sqrt3_levels, sqrt3_subdivide

_LEVELS = {
    "midpoint": midpoint_levels,
    "loop": loop_levels,
    "butterfly": butterfly_levels,
    "sqrt3": sqrt3_levels,
    "catmull-clark": catmull_clark_levels,
    "doo-sabin": doo_sabin_levels,
}
_ONE_SHOT = {
    "midpoint": midpoint_subdivide,
    "loop": loop_subdivide,
    "butterfly": butterfly_subdivide,
    "sqrt3": sqrt3_subdivide,
    "catmull-clark": catmull_clark_subdivide,
    "doo-sabin": doo_sabin_subdivide,
}


def _budget(scheme, mesh, levels, max_faces):
    if max_faces is not None:
        n = predict_faces(scheme, mesh, levels)
        if n > max_faces:
            raise GeometryError(
                f"{scheme} level {levels} would make {n:,} faces, over the budget of {max_faces:,}; "
                f"the highest level within it is {max_level(scheme, mesh, max_faces)}"
            )


def subdivide(mesh, scheme: str, levels: int = 1, *, max_faces: int | None = None, **options):
    """`levels` steps of `scheme` on a TriMesh / PolyMesh / ObjMesh.

    Options: `creases` ((k, 2) vertex pairs) for loop and catmull-clark, `tension` for
    butterfly. Returns a TriMesh (triangle schemes), an all-quad PolyMesh
    (catmull-clark; midpoint on non-triangles) or a PolyMesh (doo-sabin). `max_faces`
    refuses, before any work, a level whose predicted face count is larger.
    """
    scheme = scheme_name(scheme)
    levels = check_level(levels)
    _budget(scheme, mesh, levels, max_faces)
    return _ONE_SHOT[scheme](mesh, levels, **options)


def subdivide_levels(mesh, scheme: str, levels: int, *, max_faces: int | None = None, **options):
    """Yield levels 1 .. `levels` of `scheme` one at a time (each built from the previous one,
    reusing its refined connectivity), so a caller can cache them or report progress."""
    scheme = scheme_name(scheme)
    levels = check_level(levels)
    _budget(scheme, mesh, levels, max_faces)
    if levels == 0:
        return
    for level, out in enumerate(_LEVELS[scheme](mesh, **options), start=1):
        yield out
        if level == levels:
            return


__all__ = [
    "MAX_LEVEL",
    "SCHEMES",
    "butterfly_subdivide",
    "catmull_clark_subdivide",
    "doo_sabin_subdivide",
    "loop_subdivide",
    "max_level",
    "midpoint_subdivide",
    "predict_faces",
    "scheme_name",
    "sqrt3_subdivide",
    "subdivide",
    "subdivide_levels",
]
