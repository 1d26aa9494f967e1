"""Material constants of the prestretched neo-Hookean layer: the Biot point and the half-space kernel g_inf.

A leaf module (numpy only): :mod:`softridge.scene`, :mod:`softridge.kernels`,
:mod:`softridge.nonlinear_approx` and the incremental numerics take the Biot stretch and g_inf from here.
"""

from __future__ import annotations

import numpy as np

__all__ = ["g_inf", "biot_stretch", "BIOT_STRETCH", "BIOT_STRETCH_LO", "BIOT_CUBE_C1", "BIOT_CUBE_C0", "LAM_MAX",
           "real_array"]

# The Biot stretch lam_B, real root of lam^9 + lam^6 + 3 lam^3 - 1 (numerator of g_inf, paper below
# eq. (solution)), as a double-double BIOT_STRETCH + BIOT_STRETCH_LO, from
#   mpmath.mp.dps = 60; lb = mpmath.cbrt(mpmath.findroot(lambda k: k**3 + k**2 + 3*k - 1, 0.3))
#   hi = float(lb); lo = float(lb - hi)
# BIOT_STRETCH is the double nearest to lam_B and lies below it (lo > 0), so every double stretch
# > BIOT_STRETCH is above the true root and has g_inf > 0.
BIOT_STRETCH = 0.666142339064968
BIOT_STRETCH_LO = 5.0537541630705594e-17
_KB = BIOT_STRETCH**3
# k^3 + k^2 + 3k - 1 = (k - k_B) (k^2 + (k_B + 1) k + k_B^2 + k_B + 3), k = lam^3, k_B = lam_B^3
BIOT_CUBE_C1 = _KB + 1.0
BIOT_CUBE_C0 = _KB * _KB + _KB + 3.0
# Largest stretch served: the appendix kernel g(x, lam) is evaluated up to it (its polynomials in
# lam^3 stay finite; far beyond any physical stretch).
LAM_MAX = 1.0e6


def real_array(value, name: str) -> np.ndarray:
    """``value`` as a float array; ValueError naming ``name`` unless it is a real number or an array of
    them (bool, str and other non-numeric inputs are refused)."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be a real number or an array of them, got {value!r}")
    return arr.astype(float, copy=False)


def biot_stretch() -> float:
    """The Biot stretch 0.66614..., where g_inf vanishes.

    Root of lam^9 + lam^6 + 3 lam^3 - 1 (numerator of g_inf, paper below eq. (solution)): below it the
    equibiaxially compressed half-space has no stable flat state (Biot surface instability).  Returns
    the double nearest to the root (it lies 5e-17 below the root).
    """
    return BIOT_STRETCH


def g_inf(lam):
    """Half-space limit of the kernel, g_inf(lam) = lim_{x->inf} g(x, lam).

    Implements the paper's expression below eq. (solution):
    ``g_inf = (lam^9 + lam^6 + 3 lam^3 - 1) / (2 (lam^7 + lam^4))``.  Below lam = 0.9 the numerator is
    factored through the Biot root, (lam - lam_B)(lam^2 + lam lam_B + lam_B^2)(k^2 + (k_B + 1) k + k_B^2
    + k_B + 3) with lam - lam_B formed from the double-double lam_B, so the result keeps full relative
    accuracy up to the Biot point (the plain polynomial loses all digits within ~1e-16 of it).

    Parameters
    ----------
    lam : float or array_like
        Equibiaxial prestretch, BIOT_STRETCH < lam <= LAM_MAX (below the Biot stretch g_inf is negative:
        no stable flat state).

    Returns
    -------
    float or ndarray
        Dimensionless effective stiffness; 1 at lam = 1, -> 0 at the Biot point.

    Raises
    ------
    ValueError
        If lam is not a real number (bool and str are not) or not in (BIOT_STRETCH, LAM_MAX].
    """
    lam = real_array(lam, "lam")
    bad = ~((lam > BIOT_STRETCH) & (lam <= LAM_MAX))
    if bad.any():
        raise ValueError(f"lam must be > {BIOT_STRETCH!r} (the Biot stretch: surface instability) and "
                         f"<= {LAM_MAX:g}, got {float(lam[bad].flat[0])!r}")
    k = lam**3
    dl = (lam - BIOT_STRETCH) - BIOT_STRETCH_LO
    near = dl * (lam * lam + lam * BIOT_STRETCH + BIOT_STRETCH**2) * ((k + BIOT_CUBE_C1) * k + BIOT_CUBE_C0)
    num = np.where(lam > 0.9, ((k + 1.0) * k + 3.0) * k - 1.0, near)
    out = num / (2.0 * lam**4 * (k + 1.0))
    return float(out) if out.ndim == 0 else out
