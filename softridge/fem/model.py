"""The FEM as an angle model of :mod:`softridge.inverse`: the tip opening angle of a scene, cached.

``softridge.inverse`` registers ``"fem" -> "softridge.fem:opening_angle"``; a failed solve surfaces as a
ValueError with a one-line summary (:func:`convergence_summary`), which the inverse root search treats as
"no answer here" and the CLI prints as one line.
"""

from __future__ import annotations

import functools

from .solution import solve
from .solver import FemConvergenceError

__all__ = ["opening_angle", "convergence_summary"]


def convergence_summary(exc) -> str:
    """One line from a :class:`FemConvergenceError`: message, number of Newton attempts, last converged load
    fraction and the last attempt's final residuals."""
    hist = getattr(exc, "history", []) or []
    conv = [h["load_fraction"] for h in hist if h.get("reason") == "converged"]
    last = hist[-1] if hist else {}
    res = last.get("residuals", [])
    tail = ", ".join(f"{v:.2e}" for v in res[-4:])
    return (f"FEM did not converge: {' '.join(str(exc).split())}; {len(hist)} Newton attempts, last converged "
            f"load fraction {max(conv) if conv else 0.0:.4g}; last attempt (load {last.get('load_fraction', 0.0):.4g}) "
            f"residuals [{tail}]")


@functools.lru_cache(maxsize=256)
def _cached_theta(scene, refinement):
    opts = {} if refinement is None else {"refinement": refinement}
    try:
        return solve(scene, **opts).theta
    except FemConvergenceError as exc:
        raise ValueError(convergence_summary(exc)) from None


def opening_angle(scene, *, refinement=None) -> float:
    """FEM opening angle at the tip (rad), pi - theta_minus - theta_plus of :func:`softridge.fem.solve`.

    Parameters
    ----------
    scene : softridge.Scene
        Finite thickness required.
    refinement : int, optional
        Mesh level (default :data:`softridge.fem.DEFAULT_REFINEMENT`).

    Solves are cached per (scene, refinement) within the process.

    Raises
    ------
    ValueError
        Infinite thickness, bad options, or a FEM that does not converge (one-line summary).
    """
    if scene.half_space:
        raise ValueError("fem: thickness must be finite, got inf")
    return _cached_theta(scene, refinement)
