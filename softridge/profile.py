"""The incremental ridge profile zeta(r') of eq. (solution): Python API (validation, result object).

``profile(scene, r)`` evaluates the paper's eq. (solution) for the normal part of the drop's load (ring
force gamma_l sin(alpha) at r' = rho and Laplace pressure 2 gamma_l sin(alpha)/rho under the drop) on a
prestretched layer of thickness h = H/lam^2 (or a half-space), in the prestretched coordinates r'.
The quadrature (Numba, cached) is in ``softridge.profile_kernels``; its module docstring explains the
method and the error estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .incremental import g_inf
from .scene import Scene

__all__ = ["profile", "ridge_height", "ProfileResult", "NEGLECTED"]

RTOL_MIN = 1e-14
RTOL_MAX = 1e-2

NEGLECTED = (
    "tangential ring force gamma_l cos(alpha) (eq. solution keeps only the normal load gamma_l sin(alpha); "
    "nonzero for alpha != pi/2)",
    "nonlinearity: eq. (solution) is linearised about the prestretched state, valid for small "
    "gamma_l/(2 gamma_s) (the paper's Fig. 2 shows departures already at 0.02 for lam = 1.5)",
)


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


def _validate_r(r):
    try:
        ra = np.array(r, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"r must be a real number or an array of them (m), got {r!r}") from None
    flat = ra.reshape(-1)
    bad = ~(np.isfinite(flat) & (flat >= 0.0))
    if bad.any():
        raise ValueError(f"r must be finite and >= 0 (m), got {float(flat[bad][0])!r}")
    return ra


def _gauss(n):
    """Gauss-Legendre nodes and weights on [-1, 1], correctly rounded to ~1 ulp.

    numpy's and scipy's weights are off by up to 1e-13 (n = 24) to 1e-12 (n = 48) relative; because
    -C w2 and the remainder cancel ~3 digits, that alone costs ~1e-9 of the profile.  So the nodes
    are polished by Newton's method on P_n in extended precision (np.longdouble; 80-bit on x86) and
    the weights 2 / ((1 - x)(1 + x) P_n'(x)^2) are formed there before rounding.
    """
    x = np.polynomial.legendre.leggauss(n)[0].astype(np.longdouble)
    for _ in range(4):
        p0 = np.ones_like(x)
        p1 = x.copy()
        for k in range(2, n + 1):
            p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
        dp = n * (x * p1 - p0) / (x * x - 1)
        x = x - p1 / dp
    w = 2 / ((1 - x) * (1 + x) * dp * dp)
    return np.ascontiguousarray(x.astype(float)), np.ascontiguousarray(w.astype(float))


_RULES = {}
# (check, main) Gauss-Legendre pairs for the rotated tail, tried in order until they agree
_TAIL_PAIRS = ((8, 12), (12, 16), (20, 24), (28, 32), (40, 48), (56, 64))  # profile_kernels.TAIL_SLOW_START


def _rules(level):
    """(real-axis rule, tail rules (x, w, n) padded arrays) at refinement level 0 or 1."""
    if level not in _RULES:
        n_real = (32, 40)[level]
        sizes = [n for pair in _TAIL_PAIRS for n in pair]
        rx = np.zeros((len(sizes), max(sizes)))
        rw = np.zeros_like(rx)
        for i, n in enumerate(sizes):
            rx[i, :n], rw[i, :n] = _gauss(n)
        _RULES[level] = (_gauss(n_real), (rx, rw, np.array(sizes, dtype=np.int64)))
    return _RULES[level]


class _Problem:
    """Dimensionless parameters of one scene (module docstring of profile_kernels)."""

    def __init__(self, scene: Scene, half_space: bool):
        from . import kernels

        self.scene = scene
        self.rho = scene.drop_radius
        lam = scene.stretch
        self.lam = lam
        self.half = bool(half_space or scene.half_space)
        ginf = kernels.g_inf_scalar(lam)
        self.gfac = 2.0 * scene.shear_modulus * self.rho / scene.gamma_s
        self.cc = self.gfac * ginf
        from .profile_kernels import SUB2_MAX_C

        self.sub2 = self.cc <= SUB2_MAX_C  # stiff mode (no -C/u^2 closed form) above: module docstring
        self.pref = scene.gamma_l * math.sin(scene.contact_angle) * self.rho / scene.gamma_s
        if self.half:
            self.eta = math.inf
            self.u0 = max(30.0, min(2.0 * self.cc, 1e5))
            self.etrunc = 0.0
            self.xh = math.inf
        else:
            self.eta = scene.prestretched_thickness / self.rho
            m = min(1.0, lam**3)
            # smallest x = h s beyond which g(x) = g_inf to rounding (g - g_inf ~ x^2 exp(-2 m x))
            x = 1.0
            while True:
                if abs(kernels.g_scalar(x, lam) - ginf) <= 2e-16 * ginf and \
                        abs(kernels.g_scalar(1.25 * x, lam) - ginf) <= 2e-16 * ginf:
                    break
                x *= 1.05
                if x > 1e4:  # pragma: no cover - g_scalar always converges far earlier
                    raise RuntimeError("g(x, lam) did not reach g_inf")
            self.xh = x
            self.u0 = max(30.0, min(2.0 * self.cc, 1e5), x / self.eta)
            gdiff = abs(self.gfac * kernels.g_scalar(self.eta * self.u0, lam) - self.cc)
            self.etrunc = math.sqrt(2.0 / math.pi) * gdiff * self.u0**-2.5 / (2.0 * m * self.eta) + 1e-300

    def nodes(self, xmax, level, tol=0.0):
        """Real-axis nodes for points x <= xmax: the longest panels whose GL bound is <= tol/4."""
        from . import profile_kernels as pk

        (gx, gw), _ = _rules(level)
        eta = self.eta if not self.half else 1.0
        # tol = 0 (the tip): no panel length meets a zero bound (egl > 0), the loop would end at the
        # shortest after building all the others
        for periods in (pk.PANEL_PERIODS if tol > 0.0 else pk.PANEL_PERIODS[-1:]):
            out = pk.real_nodes(self.u0, xmax, self.cc, self.gfac, eta, self.lam, self.half, self.sub2, gx, gw,
                                periods)
            if out[2] <= 0.25 * tol:
                break
        return out

    def relax_u0(self, tol):
        """Lower U0 as far as the neglected g - g_inf beyond it stays below tol/4 (bound below)."""
        if self.half:
            return
        from . import kernels

        m = min(1.0, self.lam**3)
        floor = max(30.0, min(2.0 * self.cc, 1e5))
        u = self.u0
        while u * 0.95 >= floor:
            v = 0.95 * u
            gdiff = abs(self.gfac * kernels.g_scalar(self.eta * v, self.lam) - self.cc)
            bound = math.sqrt(2.0 / math.pi) * gdiff * v**-2.5 / (2.0 * m * self.eta)
            if bound > 0.25 * tol:
                break
            u = v
        if u < self.u0:
            gdiff = abs(self.gfac * kernels.g_scalar(self.eta * u, self.lam) - self.cc)
            self.u0 = u
            self.etrunc = math.sqrt(2.0 / math.pi) * gdiff * u**-2.5 / (2.0 * m * self.eta) + 1e-300


def _run(prob, x, sel, xmax, level, tol, z, err, tol_tail=None):
    from . import profile_kernels as pk

    (gx, _), (rx, rw, rn) = _rules(level)
    u, f, egl, fabs, fabs_u, fabs_uu, mids, hws = prob.nodes(xmax, level, tol)
    zz = np.empty(sel.size)
    ee = np.empty(sel.size)
    kernel = pk.profile_z if sel.size >= 64 else pk.profile_z_serial
    kernel(np.ascontiguousarray(x[sel]), u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, prob.u0,
           prob.cc, prob.etrunc, rx, rw, rn, tol if tol_tail is None else tol_tail, prob.sub2, zz, ee)
    z[sel] = zz
    err[sel] = ee
    return u.size


def _compute(prob: _Problem, x: np.ndarray, level: int, tol: float, tol_tail: float | None = None):
    """Z and its error at all x: node sets per frequency class (x_max = 1, 2, 3, then x3 steps).

    Points with 3 < U0 x < 20 (near the axis) get U0 raised to 20 / x (in x1.5 classes), so that on the
    rotated line J0(z x) is either a short power series (U0 x <= 3) or Hankel's expansion.
    """
    import copy

    from .bessel import X_ASYM

    z = np.empty(x.size)
    err = np.empty(x.size)
    nnodes = 0
    done = np.zeros(x.size, dtype=bool)
    lo = 3.0 / prob.u0
    while lo < X_ASYM / prob.u0:
        hi = min(1.5 * lo, X_ASYM / prob.u0)
        sel = np.flatnonzero((x > lo) & (x <= hi) & ~done)
        if sel.size:
            raised = copy.copy(prob)
            raised.u0 = X_ASYM / lo
            nnodes = max(nnodes, _run(raised, x, sel, hi, level, tol, z, err, tol_tail))
            done[sel] = True
        lo = hi
    edges = [1.0, 2.0, 3.0]
    xm = float(x.max()) if x.size else 0.0
    while edges[-1] < xm:
        edges.append(edges[-1] * 3.0)
    lo = -1.0
    for hi in edges:
        sel = np.flatnonzero((x > lo) & (x <= hi) & ~done)
        lo = hi
        if sel.size:
            nnodes = max(nnodes, _run(prob, x, sel, hi, level, tol, z, err, tol_tail))
    return z, err, nnodes


def _tip(prob: _Problem, level: int, slopes: bool = True):
    from . import profile_kernels as pk

    (gx, _), (rx, rw, rn) = _rules(level)
    u, f, egl, fabs, fabs_u, fabs_uu, mids, hws = prob.nodes(1.0, level)
    zt = np.empty(1)
    et = np.empty(1)
    pk.profile_z_serial(np.array([1.0]), u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, prob.u0, prob.cc,
                        prob.etrunc, rx, rw, rn, 0.0, prob.sub2, zt, et)
    if not slopes:
        return zt[0], et[0], math.nan, math.nan, math.nan
    si, so, ei, eo = pk.tip_slopes_z(u, f, egl * prob.u0, prob.u0, prob.cc, rx, rw, rn, prob.sub2)
    return zt[0], et[0], si, so, max(ei, eo)


def profile(scene: Scene, r, rtol: float = 1e-9, half_space: bool = False) -> ProfileResult:
    """Incremental ridge profile zeta(r'), eq. (solution), with a per-point error estimate.

    Parameters
    ----------
    scene : Scene
        The drop and layer (SI).  ``scene.thickness = inf`` means a half-space.
    r : float or array_like
        Prestretched radii r' >= 0 (m), any shape.
    rtol : float
        Target accuracy relative to max |zeta| (over the points and the tip), in [1e-14, 1e-2].  If the
        error estimate exceeds the target the quadrature is refined once, and if it still does a
        RuntimeError is raised.  The floor of the estimate is set by rounding through the cancellation
        between the closed-form part w1 and the remainder, ~C/log(C) (C = rho g_inf / l_s): estimates
        ~1e-10 and actual errors <= 7e-11 against the mpmath references for the paper's scene and for
        stiff layers (mu = 1e4, 1e5 Pa); rtol 1e-9 also holds for H = 0.1 um << l_s.
    half_space : bool
        Use the half-space kernel g_inf(lam) whatever the thickness.

    Returns
    -------
    ProfileResult
        ``zeta`` (m) and ``error`` (m) at every r, the ridge height, tip slopes and linear opening angle.

    Raises
    ------
    ValueError
        Bad scene, r (must be finite and >= 0) or rtol.
    RuntimeError
        If the estimated error stays above rtol * max|zeta| (e.g. gamma_s so small that the ridge's
        logarithmic tip singularity is not resolved in double precision).
    """
    rtol = _validate(scene, rtol)
    ra = _validate_r(r)
    prob = _Problem(scene, half_space)
    x = ra.reshape(-1) / prob.rho
    for level in (0, 1):
        zt, et, si, so, es = _tip(prob, level)
        # the bulk: tolerance from the tip value (the maximum of |zeta| in practice)
        bulk = _Problem(scene, half_space)
        tol = (0.1 if level == 0 else 0.01) * rtol * abs(zt)  # real axis and U0
        bulk.relax_u0(tol)
        z, ez, nnodes = _compute(bulk, x, level, tol, 5.0 * tol)  # the rotated tail gets half of rtol
        scale = max(abs(zt), float(np.max(np.abs(z))) if z.size else 0.0)
        worst = max(et, float(np.max(ez)) if z.size else 0.0)
        if worst <= rtol * scale:
            break
    else:
        raise RuntimeError(
            f"profile: estimated error {worst * prob.pref:.3e} m exceeds rtol * max|zeta| = "
            f"{rtol * scale * prob.pref:.3e} m after refinement (C = rho g_inf / l_s = {prob.cc:.4g}, "
            f"U0 = {prob.u0:.4g}): the closed-form subtraction cancels ~log10(C / log C) digits, so very small "
            f"gamma_s (zeta(rho) grows like log(rho/l_s)) limits the accuracy; ask a larger rtol")
    pref = prob.pref
    zeta = (-pref * z).reshape(ra.shape)
    error = (pref * ez).reshape(ra.shape)
    zeta.flags.writeable = False
    error.flags.writeable = False
    rr = ra.copy()
    rr.flags.writeable = False
    slope_fac = -scene.gamma_l * math.sin(scene.contact_angle) / scene.gamma_s  # d zeta/dr' = fac * dZ/dx
    slope_in = slope_fac * si
    slope_out = slope_fac * so
    theta = math.pi - (slope_in - slope_out)
    neglected = NEGLECTED + (("finite thickness: the half-space kernel g_inf was used",) if prob.half
                             and not scene.half_space else ())
    meta = MappingProxyType({
        "equation": "eq. (solution), normal load only",
        "method": "Weber-Schafheitlin closed form for the 1/s part; Gauss-Legendre on the "
                  "real axis up to U0; half-space tail on the rotated line U0 + i t (softridge.profile_kernels)",
        "C": prob.cc, "U0": bulk.u0, "U0_tip": prob.u0, "eta": prob.eta, "x_h": prob.xh, "real_nodes": nnodes,
        "refinement_level": level, "g_inf": g_inf(scene.stretch), "angle_scale": "linear theory: at the tip",
        "w2_subtracted": prob.sub2,
        "tangential_load_neglected": scene.gamma_l * math.cos(scene.contact_angle),
    })
    return ProfileResult(
        r=rr, zeta=zeta, error=error, height=-pref * zt, height_error=pref * et,
        slope_inner=slope_in, slope_outer=slope_out, slope_error=abs(slope_fac) * es, theta=theta,
        theta_expected=math.pi - scene.gamma_l * math.sin(scene.contact_angle) / scene.gamma_s,
        scene=scene, rtol=rtol, half_space=prob.half, neglected=neglected, metadata=meta)


def ridge_height(scene: Scene, rtol: float = 1e-9, half_space: bool = False) -> float:
    """Ridge height zeta(rho) - zeta(inf) = zeta(rho) of eq. (solution) (m), one tip evaluation."""
    rtol = _validate(scene, rtol)
    prob = _Problem(scene, half_space)
    for level in (0, 1):
        zt, et, _, _, _ = _tip(prob, level, slopes=False)
        if et <= rtol * abs(zt):
            return -prob.pref * zt
    raise RuntimeError(f"ridge_height: estimated error {et * prob.pref:.3e} m exceeds rtol * height "
                       f"{rtol * abs(zt) * prob.pref:.3e} m")
