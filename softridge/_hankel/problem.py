"""Set-up and driver of eq. (solution)'s quadrature: the dimensionless problem of one scene (C, U0, the
truncation bound), the Gauss rules, the node classes per point range and the refinement loop (package
docstring).  Returns dimensionless Z and its error; :mod:`softridge.incremental` builds the result."""

from __future__ import annotations

import copy
import math

import numpy as np

from ..kernels import g_inf_scalar, g_scalar
from . import panels, points
from .bessel import X_ASYM
from .tail import TAIL_PAIRS, U_MIN
from .thin import T_MIN, TZ_MIN, beta_min, pole_free_height, slow_nodes

U_C_MAX = 1e5  # U0 >= min(2C, U_C_MAX): the rotated tail starts beyond the pole u = -C's scale
C_FULL = 1.0  # C >= C_FULL: the real axis carries the whole kernel k (no closed-form subtraction of 1/u)
U_FULL_MAX = 2e3  # with the whole kernel: U0 >= min(2C, U_FULL_MAX) (beyond, the slow tail goes to log(1 + t/U0))
U0_MAX = 1e6  # largest real-axis length U0 = x_h rho / h of the real-axis mode (~3e6 nodes up to 3 rho)
U_THIN = 2e4  # U0 = x_h rho / h beyond this: the contour mode of ``thin`` (real axis only up to U_MIN)
_NO_SLOW = (np.empty(0), np.empty(0), np.empty(0, dtype=np.complex128), np.empty(0), np.empty(0),
            np.empty(0, dtype=np.complex128))
N_REAL = (32, 40)  # Gauss-Legendre points per real-axis panel at refinement level 0, 1


def _gauss(n):
    """Gauss-Legendre nodes and weights on [-1, 1], correctly rounded to ~1 ulp.

    numpy's and scipy's weights are off by up to 1e-13 (n = 24) to 1e-12 (n = 48) relative, which
    alone costs ~1e-9 of the profile; so the nodes are polished by Newton's method on P_n in extended
    precision (np.longdouble; 80-bit on x86) and the weights 2 / ((1 - x)(1 + x) P_n'(x)^2) are formed
    there before rounding.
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


def _rules(level):
    """(real-axis rule, tail rules (x, w, n) padded arrays) at refinement level 0 or 1."""
    if level not in _RULES:
        sizes = [n for pair in TAIL_PAIRS for n in pair]
        rx = np.zeros((len(sizes), max(sizes)))
        rw = np.zeros_like(rx)
        for i, n in enumerate(sizes):
            rx[i, :n], rw[i, :n] = _gauss(n)
        _RULES[level] = (_gauss(N_REAL[level]), (rx, rw, np.array(sizes, dtype=np.int64)))
    return _RULES[level]


class Problem:
    """Dimensionless parameters of one scene: C = 2 mu g_inf rho / gamma_s, eta = h / rho, U0 and the
    bound on the neglected g - g_inf beyond U0 (package docstring)."""

    def __init__(self, scene, half_space: bool, rtol: float = 1e-12):
        self.scene = scene
        self.rho = scene.drop_radius
        lam = scene.stretch
        self.lam = lam
        self.half = bool(half_space or scene.half_space)
        ginf = g_inf_scalar(lam)
        self.gfac = 2.0 * scene.shear_modulus * self.rho / scene.gamma_s
        self.cc = self.gfac * ginf
        self.pref = scene.gamma_l * math.sin(scene.contact_angle) * self.rho / scene.gamma_s
        self.full = bool(self.cc >= C_FULL)
        self.thin = False
        self.u_floor = max(U_MIN, min(2.0 * self.cc, U_FULL_MAX if self.full else U_C_MAX))
        if self.half:
            self.eta = math.inf
            self.u0 = self.u_floor
            self.etrunc = 0.0
            self.xh = math.inf
            self.u_cross = self.cc
        else:
            self.eta = scene.prestretched_thickness / self.rho
            # smallest x = h s beyond which g(x) = g_inf to rounding (g - g_inf ~ x^2 exp(-2 m x))
            x = 1.0
            while True:
                if abs(g_scalar(x, lam) - ginf) <= 2e-16 * ginf and \
                        abs(g_scalar(1.25 * x, lam) - ginf) <= 2e-16 * ginf:
                    break
                x *= 1.05
                if x > 1e4:  # pragma: no cover - g_scalar always converges far earlier
                    raise RuntimeError("g(x, lam) did not reach g_inf")
            self.xh = x
            # g - g_inf is a sum of terms ~x^p exp(-2 m x), p <= 2 (m = min(1, lam^3)): measured at x1, where it
            # is ~1e-12 g_inf (well above rounding), and bounded beyond by twice its extrapolation (``_gdiff``);
            # the tip's real axis runs to x_tip, where that bound is 2e-7 rtol g_inf / max(1, C) (Z(1) >~ 1/C)
            m = min(1.0, lam**3)
            x1 = x
            while x1 > 1.0 and abs(g_scalar(x1, lam) - ginf) < 1e-12 * ginf:
                x1 *= 0.95
            self._x1, self._d1, self._m, self._ginf = x1, abs(g_scalar(x1, lam) - ginf), m, ginf
            x_tip = x1
            while self._gdiff(x_tip) > 2e-7 * rtol * ginf / max(1.0, self.cc):  # Z(1) ~ log(C)/C: relative to it
                x_tip += 0.25 / m
            beta = self.eta * self.gfac  # h / l_s
            tz = pole_free_height(beta, lam)
            self.tcut = tz / self.eta
            self.thin = x / self.eta > U_THIN and self.tcut >= T_MIN
            if (self.thin and tz < TZ_MIN) or (not self.thin and x / self.eta > U0_MAX):
                raise ValueError(
                    f"thickness: the prestretched thickness H/stretch^2 = {scene.prestretched_thickness:.3g} m is "
                    f"{beta:.3g} l_s, below {beta_min(max(TZ_MIN, T_MIN * self.eta), lam):.3g} l_s, the thinnest the incremental "
                    f"quadrature serves at stretch {lam:.4g} (its contours stay below the layer's thin-film "
                    f"poles, Im(h s) = 0.7 (1.5 h/l_s)^(1/4)/stretch)")
            self.u0 = max(self.u_floor, x_tip / self.eta)
            # |u| where u + G(u) = 0 with the thin-layer limit G ~ gfac 3 / (2 lam^4 (eta u)^3): poles of k at
            # u_cross exp(i pi/4), where exp(2 |Im u|) amplifies the Gauss error of J0 J2 (strong stretch:
            # g dips far below g_inf, and u_cross << 1/eta)
            self.u_cross = (1.5 * self.gfac / (lam**4 * self.eta**3)) ** 0.25
            self.etrunc = self.trunc_bound(self.u0) + 1e-300
            if self.thin:  # real axis to U_MIN, contours beyond; u_far: the end of the near-tip slow part
                self.u_far = self.u0
                self.u0 = U_MIN
                # the whole kernel: G >> u up to u ~ u_cross, where w1 + the integral of Rh would cancel
                self.full = True
                self.u_floor = max(U_MIN, min(2.0 * self.cc, U_FULL_MAX))
        self._slow = None

    @property
    def tail_params(self):
        """(tp, sn) for ``points``: tp = (U0, gfac, eta, lam, T) and the slow nodes (thin layers), else zeros."""
        if not self.thin:
            return np.zeros(5), _NO_SLOW
        if self._slow is None:
            (g32, w32), (g16, w16) = _gauss(32), _gauss(16)
            self._slow = slow_nodes(self.u0, self.u_far, self.tcut, self.cc, self.gfac, self.eta, self.lam,
                                    self.full, g32, w32, g16, w16)
        return np.array([self.u_far, self.gfac, self.eta, self.lam, self.tcut]), self._slow

    def trunc_bound(self, u):
        """Estimated part of Z lost by taking g = g_inf beyond u: |Rh - Rh_inf| ~ |G - C| / u^2 with
        |G - C| decaying like exp(-2 m eta u), m = min(1, lam^3), |J0| <= 1 and |J2(u)| <= sqrt(2/(pi u)):
        sqrt(2/pi) |G(u) - C| u^-2.5 / (2 m eta), |G - C| from ``_gdiff``."""
        gdiff = self.gfac * self._gdiff(self.eta * u)
        return math.sqrt(2.0 / math.pi) * gdiff * u**-2.5 / (2.0 * self._m * self.eta)

    def _gdiff(self, x):
        """|g(x) - g_inf|: computed below x1, beyond it 2 d1 (x/x1)^2 exp(-2 m (x - x1)) (a bound that the
        rounding of g does not blur)."""
        if x <= self._x1:
            return abs(g_scalar(x, self.lam) - self._ginf)
        return 2.0 * self._d1 * (x / self._x1) ** 2 * math.exp(-2.0 * self._m * (x - self._x1))

    def nodes(self, xmax, level, tol=0.0):
        """Real-axis nodes for points x <= xmax: the longest panels whose GL bound is <= tol/4."""
        (gx, gw), _ = _rules(level)
        eta = self.eta if not self.half else 1.0
        # tol = 0 (the tip): no panel length meets a zero bound (egl > 0), so take the shortest at once
        for periods in (panels.PANEL_PERIODS if tol > 0.0 else panels.PANEL_PERIODS[-1:]):
            out = panels.real_nodes(self.u0, xmax, self.cc, self.gfac, eta, self.lam, self.half, gx, gw, periods,
                                    self.full, 0.5 * self.u_cross)
            if out[2] <= 0.25 * tol:
                break
        return out

    def relax_u0(self, tol):
        """Lower U0 (the real axis, or for a thin layer the end of the near-tip slow part) in steps of 5 %,
        not below ``u_floor``, while the truncation bound stays <= tol/4."""
        if self.half:
            return
        u = self.u_far if self.thin else self.u0
        u_end = u
        while u * 0.95 >= self.u_floor:
            v = 0.95 * u
            if self.trunc_bound(v) > 0.25 * tol:
                break
            u = v
        if u < u_end:
            if self.thin:
                self.u_far = u
                self._slow = None
            else:
                self.u0 = u
            self.etrunc = self.trunc_bound(u) + 1e-300


def _run(prob, x, sel, xmax, level, tol, z, err, tol_tail=None):
    (gx, _), (rx, rw, rn) = _rules(level)
    u, f, egl, fabs, fabs_u, fabs_uu, mids, hws = prob.nodes(xmax, level, tol)
    zz = np.empty(sel.size)
    ee = np.empty(sel.size)
    kernel = points.profile_z if sel.size >= 64 else points.profile_z_serial
    tp, sn = prob.tail_params
    kernel(np.ascontiguousarray(x[sel]), u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, prob.u0,
           prob.cc, prob.etrunc, rx, rw, rn, tol if tol_tail is None else tol_tail, prob.full, tp, sn, zz, ee)
    z[sel] = zz
    err[sel] = ee
    return u.size


def _compute(prob: Problem, x: np.ndarray, level: int, tol: float, tol_tail: float | None = None):
    """Z and its error at all x: node sets per frequency class (x_max = 1, 2, 3, then x3 steps).

    Points with 3 < U0 x < X_ASYM (near the axis) get U0 raised to X_ASYM / x (in x1.5 classes), so that
    on the rotated line J0(z x) is either a short power series (U0 x <= 3) or Hankel's expansion.
    """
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


def _tip(prob: Problem, level: int, slopes: bool = True):
    """(Z(1), error, dZ/dx at 1-, at 1+, slope error) at full accuracy (tol = 0: the finest rules)."""
    (gx, _), (rx, rw, rn) = _rules(level)
    u, f, egl, fabs, fabs_u, fabs_uu, mids, hws = prob.nodes(1.0, level)
    zt = np.empty(1)
    et = np.empty(1)
    tp, sn = prob.tail_params
    points.profile_z_serial(np.array([1.0]), u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, prob.u0, prob.cc,
                            prob.etrunc, rx, rw, rn, 0.0, prob.full, tp, sn, zt, et)
    if not slopes:
        return zt[0], et[0], math.nan, math.nan, math.nan
    si, so, ei, eo = points.tip_slopes_z(u, f, mids, hws, gx, egl * prob.u0, prob.u0, prob.cc, rx, rw, rn, prob.full, tp, sn)
    return zt[0], et[0], si, so, max(ei, eo)


# the small-u expansion J2(u) = sum_m B_m u^m (m = 2, 4, 6, 8) and the Hankel-transform factors
# c_n = 2^n Gamma((1 + n)/2) / Gamma((1 - n)/2) = (-1)^(n/2) ((n - 1)!!)^2 of u^n (n even; 0 for n odd)
_J2_SERIES = {2: 1.0 / 8.0, 4: -1.0 / 96.0, 6: 1.0 / 3072.0, 8: -1.0 / 184320.0}
_HANKEL_POWER = {2: -1.0, 4: 9.0, 6: -225.0, 8: 11025.0}
FAR_MIN = 3.0  # far-field forms only for x = r'/rho beyond this
FAR_SAMPLES = (1.0, 1.1, 1.25)  # finite layer: Z sampled at 1 + d times these before it is taken as 0


def half_space_far(cc: float, x: np.ndarray):
    """Z(x) of the half-space for large x and its error: with k = 1/(u + C) the integrand J2(u)/(u + C)
    = sum_n a_n u^n, a_n = sum_m B_m / C^(n - m + 1), and int_0^inf J0(ux) u^n du = c_n x^-(n+1) in the
    sense of the asymptotic expansion of Hankel transforms (odd n give c_n = 0), so
    Z ~ -a_2/x^3 + 9 a_4/x^5 - 225 a_6/x^7; the error is taken as twice the next term 11025 a_8/x^9
    (the expansion is used only where that term is below the tolerance, C x >= 30: the terms then fall
    by a factor >= ~10 each)."""
    a = {n: sum(b / cc ** (n - m + 1) for m, b in _J2_SERIES.items() if m <= n) for n in (2, 4, 6, 8)}
    z = sum(_HANKEL_POWER[n] * a[n] * x ** -(n + 1.0) for n in (2, 4, 6))
    return z, 2.0 * abs(_HANKEL_POWER[8] * a[8]) * x**-9.0


def _far_start(prob: Problem, x: np.ndarray, level: int, tol: float, tol_tail: float):
    """(x_far, kind, error) beyond which Z comes from a far-field form instead of the quadrature.

    Half-space: the asymptotic series (``half_space_far``) from the x where its error is <= tol/4.
    Finite layer: k(u) = 1/(u + G(u)) is odd in u and analytic near the real axis (G(u) ~ u^-3 at
    u -> 0), so Z decays exponentially beyond the layer's decay length; Z is sampled at
    1 + d FAR_SAMPLES (d = max(2, 20 eta), doubled until all samples are <= tol with their errors,
    which are themselves ~tol) and taken as 0 beyond, with that sample bound as its error."""
    xmax = float(x.max()) if x.size else 0.0
    if xmax <= FAR_MIN:
        return math.inf, None, 0.0
    if prob.half:
        a8 = sum(b / prob.cc ** (8 - m + 1) for m, b in _J2_SERIES.items())
        xf = max(FAR_MIN, 30.0 / prob.cc, (8.0 * abs(_HANKEL_POWER[8] * a8) / tol) ** (1.0 / 9.0))
        return xf, "asymptotic", 0.0
    d = max(FAR_MIN - 1.0, 20.0 * prob.eta)
    while 1.0 + d < xmax and d < 1e6:
        xs = 1.0 + d * np.array(FAR_SAMPLES)
        zs, es, _ = _compute(prob, xs, level, tol, tol_tail)
        bound = float(np.max(np.abs(zs) + es))
        if bound <= tol:
            return float(xs[-1]), "zero", bound
        d *= 2.0
    return math.inf, None, 0.0


def _compute_all(prob: Problem, x: np.ndarray, level: int, tol: float, tol_tail: float):
    """``_compute`` for the points up to the far-field start, the far-field form beyond it."""
    xf, kind, bound = _far_start(prob, x, level, tol, tol_tail)
    far = x > xf
    if not far.any():
        return _compute(prob, x, level, tol, tol_tail)
    z = np.empty(x.size)
    err = np.empty(x.size)
    near = ~far
    z[near], err[near], nnodes = _compute(prob, x[near], level, tol, tol_tail)
    if kind == "asymptotic":
        z[far], err[far] = half_space_far(prob.cc, x[far])
        err[far] += 4e-16 * np.abs(z[far])
    else:
        z[far] = 0.0
        err[far] = bound
    return z, err, nnodes


def solve_profile(scene, x: np.ndarray, rtol: float, half_space: bool) -> dict:
    """Z(x), its error and the tip values for flat x = r'/rho (validated), refined once if the estimate
    exceeds rtol * max|Z|; RuntimeError if it still does."""
    prob = Problem(scene, half_space, rtol)
    for level in (0, 1):
        zt, et, si, so, es = _tip(prob, level)
        # the bulk: tolerance from the tip value (the maximum of |zeta| in practice)
        bulk = Problem(scene, half_space, rtol)
        tol = (0.1 if level == 0 else 0.01) * rtol * abs(zt)  # real axis and U0
        bulk.relax_u0(tol)
        z, ez, nnodes = _compute_all(bulk, x, level, tol, 5.0 * tol)  # the rotated tail gets half of rtol
        scale = max(abs(zt), float(np.max(np.abs(z))) if z.size else 0.0)
        worst = max(et, float(np.max(ez)) if z.size else 0.0)
        if worst <= rtol * scale:
            break
    else:
        raise RuntimeError(
            f"profile: estimated error {worst * prob.pref:.3e} m exceeds rtol * max|zeta| = "
            f"{rtol * scale * prob.pref:.3e} m after refinement (C = rho g_inf / l_s = {prob.cc:.4g}, "
            f"U0 = {prob.u0:.4g}); ask rtol >= {2.0 * worst / scale:.1e}")
    return {"z": z, "err": ez, "z_tip": zt, "err_tip": et, "slope_in": si, "slope_out": so, "slope_err": es,
            "pref": prob.pref, "half": prob.half, "full": prob.full, "C": prob.cc, "U0": bulk.u0, "U0_tip": prob.u0,
            "eta": prob.eta, "x_h": prob.xh, "real_nodes": nnodes, "refinement_level": level, "thin": prob.thin}


def solve_height(scene, rtol: float, half_space: bool) -> float:
    """Ridge height zeta(rho) (m) from the tip evaluation alone, refined once; RuntimeError if the
    estimate stays above rtol * height."""
    prob = Problem(scene, half_space, rtol)
    for level in (0, 1):
        zt, et, _, _, _ = _tip(prob, level, slopes=False)
        if et <= rtol * abs(zt):
            return -prob.pref * zt
    raise RuntimeError(f"ridge_height: estimated error {et * prob.pref:.3e} m exceeds rtol * height "
                       f"{rtol * abs(zt) * prob.pref:.3e} m")
