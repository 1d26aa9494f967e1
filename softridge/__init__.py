"""softridge: the elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer.

Light at import: Numba kernels (``softridge.kernels``) and the FEM (``softridge.fem``) load only when used.
"""

from .incremental import BIOT_STRETCH, biot_stretch, g_inf
from .scene import PAPER_SCENE, Scene
from .units import parse_quantity

__all__ = ["Scene", "PAPER_SCENE", "parse_quantity", "g_inf", "biot_stretch", "BIOT_STRETCH"]
__version__ = "0.1.0"
