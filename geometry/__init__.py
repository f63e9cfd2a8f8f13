"""Pure-numpy geometry for tessera: triangle meshes, strips and fans, primitives, normals.

Nothing in this package imports OpenGL; arrays are float64 positions and int64
(F, 3) faces, counter-clockwise seen from outside.
"""

from .errors import GeometryError

__all__ = ["GeometryError"]
