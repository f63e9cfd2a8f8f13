"""Parameter ranges of the terrain generators, shared with the `terrain` scene.

Every public generator validates its arguments against these ranges and raises
GeometryError naming the parameter and the valid range, so the scene's sliders,
the CLI and the geometry agree on what is allowed.
"""

from __future__ import annotations

from ..validate import Range

SIZE_EXP = Range(4, 10, integer=True)  # grid (2**n + 1)**2
PROFILE_LEVELS = Range(1, 16, integer=True)  # 1-D profile of 2**levels + 1 points
H = Range(0.0, 2.0)  # Hurst exponent ("roughness"): amplitude * 2**-H per octave/level
OCTAVES = Range(1, 16, integer=True)
LACUNARITY = Range(1.5, 4.0)
GAIN = Range(0.0, 1.0)  # fBm amplitude ratio per octave, lacunarity**-H
FREQUENCY = Range(0.25, 64.0)  # lattice cells of the first octave per tile
RIDGE_OFFSET = Range(0.0, 2.0)
RIDGE_GAIN = Range(0.0, 4.0)
CALDERA = Range(0.0, 1.0)  # level above which ridged heights are reflected downwards
SEED = Range(0, 2**32 - 1, integer=True)
# tile and window coordinates: global lattice indices must stay within int32 so the GLSL
# port (int -> uint) and numpy agree; 2**20 tiles of 2**10 samples is the limit
TILE = Range(-(2**20), 2**20, integer=True)
ORIGIN = Range(-(2**30), 2**30, integer=True)
APRON = Range(0, 16, integer=True)  # extra samples around a grid, for seamless normals
WINDOW = Range(1, 4097, integer=True)  # rows or columns of an fBm window

BASES = ("gradient", "value")

# Heights of every generator lie in this range (a hard bound, see each generator); the
# scene multiplies them by its height scale.
HEIGHT_RANGE = (-1.0, 1.0)

PARAMETER_RANGES = {
    "size_exp": SIZE_EXP,
    "levels": PROFILE_LEVELS,
    "H": H,
    "octaves": OCTAVES,
    "lacunarity": LACUNARITY,
    "gain": GAIN,
    "frequency": FREQUENCY,
    "ridge_offset": RIDGE_OFFSET,
    "ridge_gain": RIDGE_GAIN,
    "caldera": CALDERA,
    "seed": SEED,
}

