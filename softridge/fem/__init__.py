"""softridge.fem: nonlinear FEM of the prestretched incompressible neo-Hookean layer under a drop (eq. 1).

Modules: ``element`` (P2/P1 shapes, quadrature, affine map), ``forms`` (bulk energy density),
``geometry`` (axisymmetric and plane-strain kinematics: measure, hoop strain, surface form, drop loads),
``surface`` (surface energy with a surface law and per-surface gamma0), ``mesh`` (graded mesh), ``assembly`` (the one assembler, the tip model), ``solver`` (Newton,
continuation), ``solution`` (:func:`solve`, :class:`FemOptions`, :class:`FemResult`), ``post`` (surface,
angles, height, forces), ``eshelby`` (Eshelby force by the domain integral), ``balance`` (tip balances),
``model`` (the tip angle as a model of ``softridge.inverse``).

Not imported by ``import softridge``.
"""

from .assembly import TIP_MODELS
from .model import convergence_summary, opening_angle
from .solution import DEFAULT_REFINEMENT, FemOptions, FemResult, solve
from .solver import FemConvergenceError

__all__ = ["solve", "FemResult", "FemConvergenceError", "FemOptions", "DEFAULT_REFINEMENT", "TIP_MODELS",
           "opening_angle", "convergence_summary"]
