"""The incremental (linearised about the prestretch) theory: kernel limits and the Biot point.

This module stays light (no Numba at import) so that quick predictions can use ``g_inf`` and
``biot_stretch``; the profile quadrature imports the compiled kernels only when called.
"""

from __future__ import annotations

import numpy as np

__all__ = ["g_inf", "biot_stretch", "BIOT_STRETCH", "profile", "ridge_height"]


def g_inf(lam):
    """Half-space limit of the kernel, g_inf(lam) = lim_{x->inf} g(x, lam).

    Implements the paper's expression below eq. (solution):
    ``g_inf = (lam^9 + lam^6 + 3 lam^3 - 1) / (2 (lam^7 + lam^4))``.

    Parameters
    ----------
    lam : float or array_like
        Equibiaxial prestretch (> 0).

    Returns
    -------
    float or ndarray
        Dimensionless effective stiffness; 1 at lam = 1, 0 at the Biot point.
    """
    lam = np.asarray(lam, dtype=float)
    k = lam**3
    # The numerator vanishes at the Biot point; factored through the root (kept as a double-double) it
    # keeps full relative accuracy up to it (the plain polynomial loses all digits within ~1e-16).
    dl = (lam - _BIOT_HI) - _BIOT_LO
    kb = _BIOT**3
    near = dl * (lam * lam + lam * _BIOT + _BIOT**2) * ((k + kb + 1.0) * k + (kb * kb + kb + 3.0))
    num = np.where(lam > 0.9, ((k + 1.0) * k + 3.0) * k - 1.0, near)
    out = num / (2.0 * lam**4 * (k + 1.0))
    return float(out) if out.ndim == 0 else out


# The Biot stretch as a double-double (root of lam^9 + lam^6 + 3 lam^3 - 1), from
#   mpmath.mp.dps = 60; lb = mpmath.cbrt(mpmath.findroot(lambda k: k**3 + k**2 + 3*k - 1, 0.3))
#   _BIOT_HI = float(lb); _BIOT_LO = float(lb - _BIOT_HI)
_BIOT_HI = 0.666142339064968
_BIOT_LO = 5.0537541630705594e-17
_BIOT = _BIOT_HI + _BIOT_LO


def _biot_cube() -> float:
    """Real root k of k^3 + k^2 + 3k - 1 = 0 (k = lam^3), by Newton from a bracketing start."""
    k = 0.3
    for _ in range(60):
        f = ((k + 1.0) * k + 3.0) * k - 1.0
        step = f / ((3.0 * k + 2.0) * k + 3.0)
        k -= step
        if abs(step) <= 1e-17:
            break
    return k


BIOT_STRETCH = _biot_cube() ** (1.0 / 3.0)


def biot_stretch() -> float:
    """The Biot stretch 0.66614..., where g_inf vanishes.

    Root of lam^9 + lam^6 + 3 lam^3 - 1 (numerator of g_inf, paper below eq. (solution)): below it the
    equibiaxially compressed half-space has no stable flat state (Biot surface instability).
    """
    return BIOT_STRETCH



def profile(scene, r, rtol=1e-9, half_space=False):
    """Incremental ridge profile zeta(r') of eq. (solution), with per-point error estimates.

    Thin wrapper (imports the Numba quadrature only when called); see ``softridge.profile.profile``
    for the parameters and the returned ``ProfileResult``.
    """
    from .profile import profile as _profile

    return _profile(scene, r, rtol=rtol, half_space=half_space)


def ridge_height(scene, rtol=1e-9, half_space=False):
    """Ridge height zeta(rho) of eq. (solution) (m); see ``softridge.profile.ridge_height``."""
    from .profile import ridge_height as _ridge_height

    return _ridge_height(scene, rtol=rtol, half_space=half_space)
