"""softridge: the elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer.

The public surface: the :class:`Scene`, the closed-form models and the inverse problems, the incremental
profile, and :func:`sweep` (registered models over a grid of scenes, on a process pool or dask).  Light at
import: the Numba kernels (``softridge.kernels``, used by ``profile``), the FEM (``softridge.fem.solve``) and
the executors of ``sweep`` load only when used.
"""

from .incremental import BIOT_STRETCH, biot_stretch, g_inf, profile, ridge_height
from .inverse import surface_energy_from_angle, surface_energy_from_height
from .nonlinear_approx import (apparent_tension, eshelby_force_z, linear_angle, neumann_angle, opening_angle,
                               prestress, zero_tension_stretch)
from .scene import PAPER_SCENE, Scene
from ._sweep import sweep
from .units import parse_quantity

__all__ = [
    "Scene", "PAPER_SCENE", "parse_quantity",
    "g_inf", "biot_stretch", "BIOT_STRETCH", "profile", "ridge_height",
    "prestress", "eshelby_force_z", "apparent_tension", "opening_angle", "linear_angle", "neumann_angle",
    "zero_tension_stretch",
    "surface_energy_from_angle", "surface_energy_from_height", "sweep",
]
__version__ = "0.1.0"
