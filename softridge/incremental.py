"""The incremental theory (linearised about the prestretch): the public API.

* :func:`profile`, :func:`ridge_height`: the ridge profile zeta(r') of the paper's eq. (solution) for the
  normal part of the drop's load (ring force gamma_l sin(alpha) at r' = rho and Laplace pressure
  2 gamma_l sin(alpha)/rho under the drop) on a prestretched layer of thickness h = H/lam^2 (or a
  half-space), in the prestretched coordinates r', with a per-point error estimate;
* :func:`tip_parts`, :func:`plane_strain_height`, :func:`tangential_coupling`,
  :func:`tangential_coupling_half_space`: the tip height split by load, the straight-contact-line height
  and the tangential coupling of the layer;
* :func:`g_inf`, :func:`biot_stretch`, ``BIOT_STRETCH`` (from :mod:`softridge.material`).

Light at import (numpy only): the Numba quadrature (:mod:`softridge._hankel`, method and error estimate
in its docstring) is imported when a function that needs it is first called.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .material import BIOT_STRETCH, biot_stretch, g_inf, real_array
from .scene import Scene
from .surface_law import NEGLECTED_INCREMENTAL, incremental_scene

__all__ = ["profile", "ridge_height", "ProfileResult", "NEGLECTED", "tip_parts", "plane_strain_height",
           "tangential_coupling", "tangential_coupling_half_space", "g_inf", "biot_stretch", "BIOT_STRETCH",
           "RTOL_MIN", "RTOL_MAX"]

RTOL_MIN = 1e-12
RTOL_MAX = 1e-2

NEGLECTED = (
    "tangential ring force gamma_l cos(alpha) (eq. solution keeps only the normal load gamma_l sin(alpha); "
    "nonzero for alpha != pi/2)",
    "nonlinearity: eq. (solution) is linearised about the prestretched state, valid for small "
    "gamma_l/(2 gamma_s) (the paper's Fig. 2 shows departures already at 0.02 for lam = 1.5)",
)

# public names implemented in the private numerics, imported on first access (PEP 562)
_LAZY = {
    "tip_parts": "softridge._hankel.tip",
    "plane_strain_height": "softridge._hankel.tip",
    "tangential_coupling": "softridge._hankel.coupling",
    "tangential_coupling_half_space": "softridge._hankel.coupling",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


@dataclass(frozen=True)
class ProfileResult:
    """The incremental profile, eq. (solution), at prestretched radii ``r`` (all SI).

    Attributes
    ----------
    r : ndarray
        Prestretched radii r' (m), as given (shape kept; read-only).
    zeta : ndarray
        Vertical surface displacement zeta(r') (m); zeta -> 0 as r' -> inf.
    error : ndarray
        Estimated absolute error of ``zeta`` at each point (m), an upper estimate.
    height, height_error : float
        Ridge height zeta(rho) - zeta(inf) = zeta(rho) (m) and its error.
    slope_inner, slope_outer : float
        d zeta / dr' at r' = rho- and rho+ (dimensionless); ``slope_error`` bounds both.
    theta : float
        Linear opening angle pi - (slope_inner - slope_outer) (rad), computed from the slopes; the
        theory says pi - gamma_l sin(alpha)/gamma_s (``theta_expected``).
    scene : Scene
    rtol : float
    half_space : bool
        True if g_inf (half-space) was used.
    neglected : tuple of str
        What eq. (solution) leaves out for this scene.
    metadata : mapping
        Method, internal parameters (C = rho/l_s*g_inf, U0, node count), equation label.
    """

    r: np.ndarray
    zeta: np.ndarray
    error: np.ndarray
    height: float
    height_error: float
    slope_inner: float
    slope_outer: float
    slope_error: float
    theta: float
    theta_expected: float
    scene: Scene
    rtol: float
    half_space: bool
    neglected: tuple
    metadata: MappingProxyType = field(repr=False)

    @property
    def max_error(self) -> float:
        """Largest estimated absolute error over the points (m)."""
        return float(np.max(self.error)) if self.error.size else 0.0


def _validate(scene, rtol):
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a softridge.Scene, got {type(scene).__name__}")
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float, np.floating)):
        raise ValueError(f"rtol must be a real number in [{RTOL_MIN:g}, {RTOL_MAX:g}], got {rtol!r}")
    rtol = float(rtol)
    if not (RTOL_MIN <= rtol <= RTOL_MAX):
        raise ValueError(f"rtol must be in [{RTOL_MIN:g}, {RTOL_MAX:g}], got {rtol!r}")
    return rtol


def _validate_flag(half_space):
    if not isinstance(half_space, (bool, np.bool_)):
        raise ValueError(f"half_space must be True or False, got {half_space!r}")
    return bool(half_space)


def _validate_r(r):
    ra = np.array(real_array(r, "r"), dtype=float)
    flat = ra.reshape(-1)
    bad = ~(np.isfinite(flat) & (flat >= 0.0))
    if bad.any():
        raise ValueError(f"r must be finite and >= 0 (m), got {float(flat[bad][0])!r}")
    return ra


def _readonly(a):
    a.flags.writeable = False
    return a


def profile(scene: Scene, r, rtol: float = 1e-9, half_space: bool = False) -> ProfileResult:
    """Incremental ridge profile zeta(r'), eq. (solution), with a per-point error estimate.

    Parameters
    ----------
    scene : Scene
        The drop and layer (SI).  ``scene.thickness = inf`` means a half-space.
    r : float or array_like
        Prestretched radii r' >= 0 (m), any shape.
    rtol : float
        Target accuracy relative to max |zeta| (over the points and the tip), in [1e-12, 1e-2].  If the
        error estimate exceeds the target the quadrature is refined once, and if it still does a
        RuntimeError is raised.  Every rtol in [1e-12, 1e-2] (default 1e-9) is reached on the scenes of
        the physical domain (mu <= 1 MPa, H >= 0.1 l_s, rho >= l_s, any lam above the Biot point, any
        alpha) that were tried: the paper's scene, thin layers down to h/rho = 1e-7, and 300 random
        physical scenes (benchmarks/profile_error_bound.py, seed 0; 20 more in tests/test_hard_cases.py).
        For C = rho g_inf / l_s >= 1 (and on thin layers) the whole kernel is integrated (no cancellation;
        checked up to C = 1e10, i.e. gamma_s -> 0), below it the closed-form part w1 is subtracted.  The
        real-axis panels are contiguous to the bit (full-length panels on multiples of a 24-bit length)
        and the phases of J2 and J1 there come from the exact split u = mid + hw t, so the rounding of
        up to 1e6 node positions sets no floor above 1e-12.
    half_space : bool
        Use the half-space kernel g_inf(lam) whatever the thickness.

    The error estimate (``error``) bounds |zeta - zeta_exact| at each point.  Its terms: the Gauss-
    Legendre remainder bound on the real axis (rigorous for the oscillation of the integrand); the
    rotated tail's |I_n - I_(n/2)| of two Gauss rules (n and n/2 points: the n-point error is far
    below the n/2-point one; on a thin layer's contour legs also ten times the integrand at the cut over
    its decay rate and 2e-14 of the sum of |terms|, and |I_32 - I_16| per real-axis slow panel), per panel in log(1 + t/U0) for a stiff scene's slow part near the tip,
    plus a bound on the rest beyond the last panel; the truncation of g - g_inf beyond U0 (a bound on its
    exponential tail, 2 d1 (x/x1)^2 exp(-2 m (x - x1)) from its value d1 at x1 ~ 1e-12 g_inf, checked
    against 80-digit mpmath);
    rounding bounded linearly (sums, products, Bessel and kernel accuracy), except the rounding of the
    node positions and of u x, estimated as 10 times its root-sum-square (random signs, with
    |J0(y)| <= min(1, sqrt(2/(pi y))) and |J1(y)| <= 0.9/sqrt(y); ~eps (1 + hw) per node where the
    phase comes from the exact panel split); points beyond
    the layer's decay length: zero with the bound of three sampled points (finite layer) or the
    half-space asymptotic series with twice its next term.  Checked against the mpmath table and tighter
    runs on random scenes (tests/test_hard_cases.py).  A scene with a surface law (``shuttleworth``) adds
    the surface-elastic correction of :mod:`softridge._hankel.surface` and its error, 1e-5 of the height
    (``CORRECTION_RTOL``, ten times the largest change measured in that correction).

    Thin layers (U0 = x_h rho / h > 2e4, x_h(lam) ~ 19-73 being where g(x, lam) = g_inf to rounding) are
    integrated on contours in the upper half plane below the poles of the kernel (softridge._hankel.thin):
    the cost does not grow with rho / h (H = 10 nm under a 1 mm drop with l_s = 10 nm, h/rho = 1e-5:
    2000 points in ~70 ms; h/rho = 1e-7 served alike), checked against the real-axis mode where both work,
    the separate tip quadrature of ``tip_parts`` and the thin-film limit (tests/test_profile_thin.py).

    Limits (refused at once with ValueError): the prestretched thickness h = H/lam^2 must be
    >= 7.1e-10 lam^4 l_s (l_s = gamma_s / (2 mu)): the contours stay below the thin-film poles at
    Im(h s) = 0.7 (1.5 h/l_s)^(1/4)/lam, and below that the near-tip part would need > ~7e4 panels.  The
    physical domain (H >= 0.1 l_s) is far inside.  stretch <= 1e6 (:class:`Scene`).

    Returns
    -------
    ProfileResult
        ``zeta`` (m) and ``error`` (m) at every r, the ridge height, tip slopes and linear opening angle.

    Raises
    ------
    ValueError
        Bad scene, r (real, finite and >= 0; bool and str refused), rtol or half_space (a bool), or a layer
        thinner than the limit above (h < 7.1e-10 lam^4 l_s).
    RuntimeError
        If the estimated error stays above rtol * max|zeta| (on none of the physical scenes tried above);
        the message names the rtol reached.
    """
    rtol = _validate(scene, rtol)
    half_space = _validate_flag(half_space)
    ra = _validate_r(r)
    from ._hankel.problem import solve_profile

    kscene = incremental_scene(scene)  # a surface law: the base-state surface stress Upsilon0 for gamma_s
    sol = solve_profile(kscene, ra.reshape(-1) / scene.drop_radius, rtol, half_space)
    pref = sol["pref"]
    slope_fac = -scene.gamma_l * math.sin(scene.contact_angle) / kscene.gamma_s  # d zeta/dr' = fac * dZ/dx
    slope_in = slope_fac * sol["slope_in"]
    slope_out = slope_fac * sol["slope_out"]
    neglected = NEGLECTED + (NEGLECTED_INCREMENTAL if kscene is not scene else ())
    if scene.gamma_sl != scene.gamma_s:
        neglected = neglected + (f"gamma_SL = {1e3 * scene.gamma_sl:.4g} mN/m under the drop: the profile keeps "
                                 f"gamma_SV on both sides (not diagonal in Hankel space; the FEM resolves it)",)
    neglected = neglected + (("finite thickness: the half-space kernel g_inf was used",) if sol["half"]
                             and not scene.half_space else ())
    meta = MappingProxyType({
        "equation": "eq. (solution), normal load only",
        "method": ("whole kernel" if sol["full"] else "Weber-Schafheitlin closed form for the 1/s part; remainder")
                  + (" by Gauss-Legendre on the real axis up to 30, then contours u = 30 + i t below the kernel's "
                     "poles, the near-tip slow part on the real axis to U0 (thin layer; softridge._hankel.thin)"
                     if sol["thin"] else " by Gauss-Legendre on the real axis up to U0; half-space tail on the "
                     "rotated line U0 + i t (softridge._hankel)"),
        **{k: sol[k] for k in ("C", "U0", "U0_tip", "eta", "x_h", "real_nodes", "refinement_level")},
        "g_inf": g_inf(scene.stretch), "angle_scale": "linear theory: at the tip",
        "tangential_load_neglected": scene.gamma_l * math.cos(scene.contact_angle),
    })
    zeta = (-pref * sol["z"] + 0.0).reshape(ra.shape)
    height = -pref * sol["z_tip"]
    error, height_error = (pref * sol["err"]).reshape(ra.shape), pref * sol["err_tip"]
    if kscene is not scene:  # the surface elasticity of the law (softridge._hankel.surface)
        from ._hankel.surface import CORRECTION_RTOL, surface_elastic_correction

        zeta = zeta + surface_elastic_correction(scene, ra.reshape(-1), half_space).reshape(ra.shape)
        height = height + float(surface_elastic_correction(scene, [scene.drop_radius], half_space)[0])
        error = error + CORRECTION_RTOL * abs(height)
        height_error += CORRECTION_RTOL * abs(height)
    return ProfileResult(
        r=_readonly(ra.copy()), zeta=_readonly(zeta),
        error=_readonly(error),
        height=height, height_error=height_error,
        slope_inner=slope_in, slope_outer=slope_out, slope_error=abs(slope_fac) * sol["slope_err"],
        theta=math.pi - (slope_in - slope_out),
        theta_expected=math.pi - scene.gamma_l * math.sin(scene.contact_angle) / kscene.gamma_s,
        scene=scene, rtol=rtol, half_space=sol["half"], neglected=neglected, metadata=meta)


def ridge_height(scene: Scene, rtol: float = 1e-9, half_space: bool = False) -> float:
    """Ridge height zeta(rho) - zeta(inf) = zeta(rho) of eq. (solution) (m), one tip evaluation.

    Same quadrature, parameters and errors as :func:`profile` at the single point r' = rho.
    """
    rtol = _validate(scene, rtol)
    half_space = _validate_flag(half_space)
    from ._hankel.problem import solve_height

    kscene = incremental_scene(scene)
    height = solve_height(kscene, rtol, half_space)
    if kscene is not scene:
        from ._hankel.surface import surface_elastic_correction

        height += float(surface_elastic_correction(scene, [scene.drop_radius], half_space)[0])
    return height
