"""Mesh deformation: free-form deformation lattices (Sederberg & Parry 1986, ffd.py) and
as-rigid-as-possible editing with handles (Sorkine & Alexa 2007, arap.py), with naive Laplacian
editing beside it for comparison; the local step's rotations (polar.py vectorized, local_step.py
compiled) and the FFD sum compiled (ffd_kernel.py); handle regions grown along the surface from
picked vertices (regions.py); presets as data (presets.py) and the demo bar (shapes.py)."""

from .arap import ArapResult, ArapSolver, arap_energy, laplacian_editing
from .ffd import Lattice, control_points, ffd, ffd_jacobian, ffd_normals, local_coordinates
from .polar import rotations, rotations_svd
from .presets import ARAP_PRESETS, FFD_PRESETS, arap_preset, ffd_preset
from .regions import region
from .shapes import bar

__all__ = ["ARAP_PRESETS", "ArapResult", "ArapSolver", "FFD_PRESETS", "Lattice", "arap_energy", "arap_preset", "bar",
           "control_points", "ffd", "ffd_jacobian", "ffd_normals", "ffd_preset", "laplacian_editing",
           "local_coordinates", "region", "rotations", "rotations_svd"]
