"""Fractal terrain: midpoint displacement, diamond-square, square-square, fBm, ridged multifractal.

Pure numpy. Randomness comes only from `hash.lattice_hash(seed, x, y, level)`, a 32-bit
integer hash of lattice coordinates, so heights do not depend on evaluation order: a
window, a tile or another resolution of the same terrain agrees bitwise where it overlaps,
and a shader can reproduce the hash exactly. Every generator returns float64 heights in
[-1, 1] (params.HEIGHT_RANGE), as a (2**n + 1)**2 grid over one tile; `heightfield`
turns heights (times a height scale) into meshes, normals and vertex buffers.

    from geometry import terrain
    z = 0.4 * terrain.generate("ridged", 9, octaves=8, seed=3)
    vbo = terrain.vertex_buffer(z, spacing=2 / 512, origin=(-1, -1))
    ibo = terrain.grid_faces(*z.shape)
"""

from __future__ import annotations

from ..validate import choice
from . import params
from .hash import lattice_hash, pcg, signed_unit
from .heightfield import (
    central_difference_normals,
    extrude_profile,
    facet_normals,
    facet_vertex_buffer,
    grid_faces,
    grid_positions,
    grid_strips,
    heightfield_mesh,
    heightfield_strips,
    revolve_profile,
    vertex_buffer,
    vertex_normals_every,
)
from .midpoint import diamond_square, midpoint_profile, square_square
from .fractal import fbm, fbm_at, reflect_above, ridged
from .noise import gradient_noise, octave_shift, value_noise
from .params import HEIGHT_RANGE, PARAMETER_RANGES, Range

GENERATORS = {
    "diamond-square": diamond_square,
    "square-square": square_square,
    "fbm": fbm,
    "ridged": ridged,
}
ALGORITHMS = tuple(GENERATORS)


def generate(algorithm: str, size_exp: int = 8, **kwargs):
    """Heights in [-1, 1] of `algorithm` (one of ALGORITHMS) on a (2**size_exp + 1)**2 tile."""
    choice(algorithm, "algorithm", ALGORITHMS)
    return GENERATORS[algorithm](size_exp, **kwargs)


__all__ = [
    "ALGORITHMS",
    "GENERATORS",
    "HEIGHT_RANGE",
    "PARAMETER_RANGES",
    "Range",
    "central_difference_normals",
    "diamond_square",
    "extrude_profile",
    "facet_normals",
    "facet_vertex_buffer",
    "fbm",
    "fbm_at",
    "generate",
    "gradient_noise",
    "grid_faces",
    "grid_positions",
    "grid_strips",
    "heightfield_mesh",
    "heightfield_strips",
    "lattice_hash",
    "midpoint_profile",
    "octave_shift",
    "params",
    "pcg",
    "reflect_above",
    "revolve_profile",
    "ridged",
    "signed_unit",
    "square_square",
    "value_noise",
    "vertex_buffer",
    "vertex_normals_every",
]
