"""Closed-form estimates of the ridge's opening angle: linear theory, Neumann, and the paper's
Peach-Koehler ("apparent surface tension") approximation.

Plain functions of a :class:`softridge.Scene`; numpy only (no Numba, no scipy), so that the ``theta``
command stays light.  Angles in radians, tensions in N/m, stresses in Pa.

The approximation of the paper (eqs. eshelbyfinal, apparentsurfacetension, opening angle)
--------------------------------------------------------------------------------------------
The vertical Eshelby (Peach-Koehler) force on the ridge tip, eq. (eshelbyfinal), is
``f_z^E = -2 mu (pi - theta) (lam^2 - lam^-4) zeta(R)``, with the ridge height estimated as
``zeta(R) = a gamma_l sin(alpha) / (mu g_inf(lam))``, a ~ 0.25.  Since the two solid tensions pull the
tip of a (nearly symmetric) ridge downwards with ``2 gamma_s sin((pi - theta)/2) ~ gamma_s (pi - theta)``,
the Eshelby force acts as an extra surface tension ``E = 2 a gamma_l sin(alpha) (lam^2 - lam^-4)/g_inf``.
With ``k = lam^3``, ``lam^2 - lam^-4 = (k^2 - 1)/lam^4`` and ``g_inf = (k^3 + k^2 + 3k - 1)/(2 lam^4 (k + 1))``:

    E = 4 a gamma_l sin(alpha) (k - 1)(k + 1)^2 / (k^3 + k^2 + 3k - 1)
      = 4 a gamma_l sin(alpha) (lam^9 + lam^6 - lam^3 - 1) / (lam^9 + lam^6 + 3 lam^3 - 1),

because ``(k - 1)(k + 1)^2 = k^3 + k^2 - k - 1``.  With a = 1/4 this is exactly the paper's
eq. (apparentsurfacetension), ``Upsilon = gamma_s + E``: **the algebra of the paper holds** (by hand as above;
checked numerically at 50 digits with mpmath, from the literal formulas, in ``tests/test_nonlinear_approx.py``).  Near lam = 1, N(k)/D(k) ~ (k - 1)
~ 3 (lam - 1), which gives the paper's small-strain form ``gamma_s (1 + 3 (gamma_l sin(alpha)/gamma_s)(lam - 1))``
(the paper says "at small lambda"; it means lam - 1 small).

Where Upsilon vanishes (PHYSICS.md claim 4, the paper: "vanishes at lam ~ 0.82")
---------------------------------------------------------------------------------
``Upsilon -> -inf`` at the Biot point (the denominator vanishes, the numerator does not), so for any
gamma_l sin(alpha) > 0 Upsilon has exactly one zero between the Biot stretch and 1.  Its position depends on
``gamma_l sin(alpha)/gamma_s``: for the paper's Fig. 2 scene (gamma_l/(2 gamma_s) = 0.8) the full formula
gives lam0 = 0.8593, not 0.82; lam0 = 0.82 corresponds to gamma_l/(2 gamma_s) ~ 0.52 with the full
formula, or to gamma_l/(2 gamma_s) = 0.9 with the small-strain form (1 - 1/5.4 = 0.815).  See
:func:`zero_tension_stretch`.

The angle formulas and the contact angle alpha
----------------------------------------------
The paper writes ``theta = pi - gamma_l/gamma_s`` and ``theta = pi - gamma_l/Upsilon`` with alpha = pi/2
throughout.  Only the normal component ``gamma_l sin(alpha)`` of the line force enters eq. (solution), and
the slope jump at the tip is ``gamma_l sin(alpha)/gamma_s`` (PHYSICS.md, issue 3), so here the linear and
the approximate angles use ``gamma_l sin(alpha)``; they reduce to the paper's at alpha = pi/2.  The Neumann
triangle is a full vector balance of three tensions and does not depend on alpha (the ridge tilts).
"""

from __future__ import annotations

import math

import numpy as np

from .material import BIOT_STRETCH, g_inf
from .scene import Scene

__all__ = [
    "PAPER_A",
    "prestress",
    "peach_koehler_ratio",
    "ridge_height_estimate",
    "eshelby_force_z",
    "apparent_tension",
    "opening_angle",
    "linear_angle",
    "neumann_angle",
    "zero_tension_stretch",
]

PAPER_A = 0.25
"""The geometric factor a(R, H) ~ 0.25 of the paper's height estimate zeta(R) = a gamma_l sin(alpha)/(mu g_inf)."""


def _normal_load(scene: Scene) -> float:
    """gamma_l sin(alpha), N/m: the vertical line force of the drop on the solid."""
    return scene.gamma_l * math.sin(scene.contact_angle)


def prestress(scene: Scene) -> float:
    """In-plane Cauchy stress of the equibiaxially prestretched base state, T_rr^(0) = mu (lam^2 - lam^-4), Pa.

    Exact for the incompressible neo-Hookean layer with a traction-free top (pressure P* = mu/lam^4); it is
    the T_rr^(0) of eq. (eshelbyfinal).  Positive in tension (lam > 1), negative in compression.
    """
    lam = scene.stretch
    return scene.shear_modulus * (lam**2 - lam**-4)


def peach_koehler_ratio(lam):
    """(lam^9 + lam^6 - lam^3 - 1)/(lam^9 + lam^6 + 3 lam^3 - 1), the lam-dependence of eq. (apparentsurfacetension).

    Evaluated as (lam^2 - lam^-4)/(2 g_inf(lam)) = (k - 1)(k + 1) / (lam^4 2 g_inf), k = lam^3, with k - 1
    computed as (lam - 1)(lam^2 + lam + 1) (accurate near lam = 1, where it is ~ 3 (lam - 1)) and
    ``softridge.incremental.g_inf``, which is factored through the Biot root (accurate up to it).  Vectorised.
    Zero at lam = 1, -> -inf at the Biot point, -> 1 as lam -> inf.

    Parameters
    ----------
    lam : float or array_like
        Stretch, > the Biot stretch.
    """
    lam = np.asarray(lam, dtype=float)
    k = lam**3
    km1 = (lam - 1.0) * (lam * lam + lam + 1.0)
    out = km1 * (k + 1.0) / (2.0 * lam**4 * g_inf(lam))
    return float(out) if out.ndim == 0 else out


def ridge_height_estimate(scene: Scene, a: float = PAPER_A) -> float:
    """The paper's estimate of the ridge height, zeta(R) = a gamma_l sin(alpha) / (mu g_inf(lam)), m.

    Model error: a ~ 0.25 is a rough geometric factor (weakly dependent on H and rho when both exceed
    l_s = gamma_s/2mu); the half-space stiffness g_inf is used whatever the thickness.  For the real
    incremental height use ``softridge.incremental.profile`` (issue 3).
    """
    return a * _normal_load(scene) / (scene.shear_modulus * g_inf(scene.stretch))


def eshelby_force_z(scene: Scene, theta: float, height: float | None = None) -> float:
    """Vertical Eshelby (Peach-Koehler) force per unit length of contact line, eq. (eshelbyfinal), N/m.

    ``f_z^E = -2 mu (pi - theta) (lam^2 - lam^-4) zeta(R)``.

    Parameters
    ----------
    scene : Scene
    theta : float
        Opening angle of the ridge, rad.
    height : float, optional
        Ridge height zeta(R), m.  Default: :func:`ridge_height_estimate` (a = 0.25), with which
        f_z^E = -(gamma_l sin(alpha)/(2 g_inf)) (lam^2 - lam^-4) (pi - theta), as in the paper.

    Notes
    -----
    Model error: leading order of a linear-elastic disclination analogy; neglects the self-force of the
    disclination and the force of the Laplace pressure on the defect (the paper says these matter when
    gamma_l/(2 gamma_s) is of order one).  Zero at lam = 1 (no prestress).
    """
    if height is None:
        height = ridge_height_estimate(scene)
    return -2.0 * (math.pi - theta) * prestress(scene) * height


def apparent_tension(scene: Scene, a: float = PAPER_A) -> float:
    """Apparent surface tension Upsilon of the ridge tip, eq. (apparentsurfacetension), N/m.

    ``Upsilon = gamma_s + 4 a gamma_l sin(alpha) (lam^9 + lam^6 - lam^3 - 1)/(lam^9 + lam^6 + 3 lam^3 - 1)``;
    a = 1/4 gives the paper's formula exactly (see the module docstring for the algebra from
    eq. (eshelbyfinal)).  Small strain: ``gamma_s (1 + 12 a (gamma_l sin(alpha)/gamma_s)(lam - 1))``.

    Notes
    -----
    Model error: inherits eq. (eshelbyfinal)'s (no self-force, no Laplace pressure on the defect) plus
    the crude height estimate (a ~ 0.25, half-space g_inf); a symmetric ridge is assumed when the Eshelby
    force is turned into a tension.  Only meaningful at the tip, not as a surface stress elsewhere.  Can be
    <= 0 under compression (between the Biot stretch and :func:`zero_tension_stretch`).
    """
    return scene.gamma_s + 4.0 * a * _normal_load(scene) * peach_koehler_ratio(scene.stretch)


def opening_angle(scene: Scene, a: float = PAPER_A) -> float:
    """Opening angle by the Peach-Koehler approximation, eq. (opening angle): theta ~ pi - gamma_l sin(alpha)/Upsilon, rad.

    Raises
    ------
    ValueError
        If Upsilon <= 0 (the formula predicts no ridge: the stretch is at or below the zero-tension
        stretch), or if the formula gives theta <= 0.

    Notes
    -----
    Model error: that of :func:`apparent_tension`, plus the linearised tip balance
    Upsilon (pi - theta) = gamma_l sin(alpha) (so at lam = 1 it is the linear angle, off the nonlinear
    theta by a few % up to gamma_l/(2 gamma_s) ~ 0.9 according to the paper).
    """
    ups = apparent_tension(scene, a)
    if not ups > 0.0:
        lam0 = zero_tension_stretch(scene, a)
        raise ValueError(f"stretch {scene.stretch:g}: the apparent surface tension Upsilon = {ups:.4g} N/m <= 0, "
                         f"so the approximate formula predicts no ridge (Upsilon vanishes at stretch "
                         f"{lam0:.6g}; it needs a stretch above that)")
    theta = math.pi - _normal_load(scene) / ups
    if not theta > 0.0:
        raise ValueError(f"stretch {scene.stretch:g}: the approximate formula gives theta = {theta:.4g} rad <= 0 "
                         f"(gamma_l sin(alpha)/Upsilon = {_normal_load(scene) / ups:.4g} > pi): no ridge")
    return theta


def _base_stresses(scene: Scene):
    """(Upsilon_SL, Upsilon_SV): the surface stresses of the wet and dry solid surfaces in the flat
    prestretched state, J = lam^2 (``softridge.surface_law``; gamma_sl, gamma_s when k1 = 0)."""
    from .surface_law import base_surface_stress

    ups = base_surface_stress(scene, scene.gamma_sl), base_surface_stress(scene, scene.gamma_s)
    if not ups[0] > 0.0:
        raise ValueError(f"gamma_sl = {1e3 * scene.gamma_sl:.4g} mN/m (Young's gamma_sv - gamma_l cos(alpha)) is not "
                         f"positive: no partial wetting with a stable wet surface")
    return ups


def linear_angle(scene: Scene) -> float:
    """Opening angle of the linear (incremental) theory, theta = pi - gamma_l sin(alpha)/gamma_s, rad.

    Independent of H, rho and lam (paper, below eq. (solution)); the paper writes pi - gamma_l/gamma_s
    (alpha = pi/2).  With two solid surfaces (gamma_SL under the drop, gamma_SV = gamma_s outside) and a
    surface law, theta = pi - 2 gamma_l sin(alpha) / (Upsilon_SL + Upsilon_SV), the surface stresses of the
    flat prestretched state (J = lam^2): the vertical balance Upsilon_SL s- + Upsilon_SV s+ =
    gamma_l sin(alpha) fixes the sum of the two tip slopes to first order in gamma_l (their split changes it
    only at second order, since Upsilon_SV - Upsilon_SL = O(gamma_l) by Young's law).  It reduces to
    pi - gamma_l sin(alpha)/gamma_s for k1 = 0 and gamma_SL = gamma_SV.

    Raises
    ------
    ValueError
        If gamma_l sin(alpha)/gamma_s >= pi (theta <= 0: the linear theory has no ridge to offer).

    Notes
    -----
    Model error: first order in gamma_l/gamma_s; the paper finds it within ~5 % of the nonlinear theta
    at lam = 1 up to gamma_l/(2 gamma_s) ~ 0.9, but it misses the opening of the ridge with prestretch.
    """
    ups_sl, ups_sv = _base_stresses(scene)
    if ups_sl == scene.gamma_s and ups_sv == scene.gamma_s:
        slope_jump = _normal_load(scene) / scene.gamma_s
    else:
        slope_jump = 2.0 * _normal_load(scene) / (ups_sl + ups_sv)
    theta = math.pi - slope_jump
    if not theta > 0.0:
        raise ValueError(f"linear theory: gamma_l sin(alpha)/gamma_s = {slope_jump:.4g} "
                         f">= pi gives no ridge (theta <= 0)")
    return theta


def neumann_angle(scene: Scene) -> float:
    """Opening angle by Neumann's triangle, theta = pi - 2 arcsin(gamma_l / (2 gamma_s)), rad.

    With two solid surfaces and a surface law the triangle has three sides: the liquid's gamma_l and the
    surface stresses Upsilon_SL (wet side), Upsilon_SV (dry side) of the flat prestretched state (J = lam^2;
    the stretch at the tip differs, the FEM reports it), and the angle between the two solid faces is

        cos theta = (gamma_l^2 - Upsilon_SL^2 - Upsilon_SV^2) / (2 Upsilon_SL Upsilon_SV),

    which is pi - 2 arcsin(gamma_l / (2 gamma_s)) for Upsilon_SL = Upsilon_SV = gamma_s.

    Raises
    ------
    ValueError
        "no Neumann triangle" when gamma_l > 2 gamma_s (three sides: when they violate the triangle
        inequality).

    Notes
    -----
    Model error: treats the solid as a liquid (force balance of three tensions at the tip, no
    elasticity); independent of alpha, H, rho, mu, lam for k1 = 0.  The paper finds it ~30 deg off the
    nonlinear theta at gamma_l/(2 gamma_s) ~ 0.9 (a tip-scale study, Pandey et al. 2020, finds it holds
    right at the tip).
    """
    ups_sl, ups_sv = _base_stresses(scene)
    if ups_sl == scene.gamma_s and ups_sv == scene.gamma_s:
        ratio = scene.gamma_l / (2.0 * scene.gamma_s)
        if ratio > 1.0:
            raise ValueError(f"no Neumann triangle: gamma_l/(2 gamma_s) = {ratio:.4g} > 1 "
                             f"(needs gamma_l <= 2 gamma_s = {2e3 * scene.gamma_s:.4g} mN/m)")
        return math.pi - 2.0 * math.asin(ratio)
    gl = scene.gamma_l
    if not (abs(ups_sv - ups_sl) <= gl <= ups_sl + ups_sv):
        raise ValueError(f"no Neumann triangle: gamma_l = {1e3 * gl:.4g} mN/m, Upsilon_SL = {1e3 * ups_sl:.4g} mN/m "
                         f"and Upsilon_SV = {1e3 * ups_sv:.4g} mN/m (at stretch {scene.stretch:g}) violate the "
                         f"triangle inequality")
    c = (gl * gl - ups_sl * ups_sl - ups_sv * ups_sv) / (2.0 * ups_sl * ups_sv)
    return math.acos(max(-1.0, min(1.0, c)))


def zero_tension_stretch(scene: Scene, a: float = PAPER_A) -> float | None:
    """The stretch lam0 > Biot at which the apparent tension Upsilon (eq. apparentsurfacetension) vanishes.

    Upsilon increases with lam (for gamma_l sin(alpha) > 0), tends to -inf at the Biot stretch and equals
    gamma_s at lam = 1, so lam0 is unique and lies in (Biot, 1); found by bisection to machine precision.
    Only gamma_s, gamma_l and alpha matter.  For the paper's Fig. 2 scene (gamma_l/(2 gamma_s) = 0.8) it is
    0.8593 (the paper quotes 0.82).

    Returns
    -------
    float or None
        None when gamma_l sin(alpha) = 0 (Upsilon = gamma_s > 0 everywhere).
    """
    c = 4.0 * a * _normal_load(scene)
    if not c > 0.0:
        return None

    def ups(lam):
        return scene.gamma_s + c * peach_koehler_ratio(lam)

    lo, hi = BIOT_STRETCH, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if mid == BIOT_STRETCH or ups(mid) <= 0.0:
            lo = mid
        else:
            hi = mid
    return hi
