"""Which physics a scene calls for: every effect's impact on theta or the ridge height, and the cheapest
model whose stated error fits a tolerance.

``assess(scene, quantity="theta" | "height", tolerance=None) -> Assessment``.  Each :class:`Effect` says
whether the chosen model includes it, why it matters or not, how large its impact is (in SI: m for the
height, rad for theta; ``None`` when unknown) and how that number was obtained (``basis``):

* ``"exact: ..."``          -- a theorem of the incremental theory (e.g. theta does not depend on H);
* ``"computed: ..."``       -- the difference of two calculations done here (the codes named);
* ``"bound: ..."``          -- an upper bound (e.g. a sum of |impacts|);
* ``"reported: ..."``       -- a number the paper reports, not verified here;
* ``"indicator: ..."``      -- a scale of the effect (e.g. the spread of the closed-form models), NOT a
  measured error;
* ``"not estimated: ..."``  -- nothing cheap is known; says what to run.

Effects (impacts on the ridge height zeta(rho) - zeta(inf); on theta at incremental order)
-----------------------------------------------------------------------------------------
``thickness``     finite H vs a half-space: incremental height(H) - height(inf) (``softridge.incremental``).
                  theta: exactly 0 at incremental order (theta = pi - gamma_l sin(alpha)/gamma_s for all H).
``curvature``     axisymmetric (finite rho) vs a straight contact line (plane strain): incremental
                  height(axisymmetric) - height(plane strain), see :func:`plane_strain_height`.  On a
                  half-space the plane-strain height is infinite (log far field), so the comparison is
                  not made.  theta: exactly 0 at incremental order (the slope jump is local).
``laplace_pressure``  2 gamma_l sin(alpha)/rho under the drop (always included, it is free): height with
                  minus height without it, :func:`tip_parts`.  theta: exactly 0 at incremental order (a
                  bounded load does not change the slope jump); its nonlinear trace is the kink force.
``tangential_force``  the ring's gamma_l cos(alpha) e_r part, neglected by eq. (solution) (and by the FEM's
                  default sliding tip, which withholds all horizontal contact-line forces): computed at
                  incremental order here (:func:`tangential_coupling`, :func:`tip_parts`).  Zero at
                  alpha = pi/2.  The classical claim "a tangential load does not move the surface of an
                  incompressible half-space vertically" (Cerruti, factor 1 - 2 nu) holds ONLY for the
                  unstretched half-space: with prestretch the half-space couples with
                  chi = (lam^3 - 1)/(lam^3 + 1), and a finite layer couples at every lam (thin film:
                  chi -> 3/(2 h k)).  For a straight contact line the response to a tangential line load,
                  zeta_t(x) = (tau/pi) Int_0^inf sin(kx) chi/(k (2 mu g + k gamma_s)) dk, is ODD in x: it
                  leaves the height zeta(0) - zeta(inf) unchanged and its slope is even, so there is no
                  slope jump (only a symmetric, log-singular tilt of the tip where chi_inf != 0).  Hence
                  theta: exactly 0 at incremental order; height: an O(1/rho) curvature effect on a finite
                  layer (checked: rho * impact -> const as rho -> inf).  On a half-space the odd response
                  keeps a step between the two far fields, +-chi_inf tau/(4 mu g_inf) (k -> 0 limit of the
                  integral), so there the impact tends to chi_inf gamma_l cos(alpha)/(4 mu g_inf) as
                  rho -> inf (checked).  The FEM applies it with tip="material" only.
``nonlinearity``  gamma_l/(2 gamma_s) not small, prestretch: theta: indicator = spread of the closed forms
                  (linear, approx, Neumann); height: not estimated (the paper reports < 5 % at lam = 1 up to
                  gamma_l/(2 gamma_s) ~ 0.9); computed against the FEM when ``fem=True``.
``shuttleworth``  never modelled (the paper's assumption: gamma_s per current area, constant).

Model ladder (by cost): closed forms linear/neumann/approx/estimate (us) < incremental, incremental on a
half-space, incremental plane strain (ms) < FEM plane strain (s, if available) < FEM axisymmetric (tens of
s).  A model's stated error is the sum of the |impacts| of the effects it neglects plus its own numerical
error (a bound); unknown if any of those is unknown.

The incremental tip integrals (why the quadrature is written here)
-----------------------------------------------------------------
``softridge.incremental.ridge_height`` gives the height for the full normal load only; the effects need
the ring-only, pressure-only and tangential parts.  With t = s rho and K = 1/(2 mu g(h s, lam) + s gamma_s):

    ring       = gamma_l sin(alpha) Int_0^inf J0(t)^2 K dt
    pressure   = -2 gamma_l sin(alpha) Int_0^inf J0(t) J1(t)/t K dt
    tangential = gamma_l cos(alpha) Int_0^inf J0(t) J1(t) chi(h t/rho, lam) K dt

(ring + pressure is eq. (solution) at r' = rho since rho J0 - 2 J1/s = -rho J2).  They are summed by
16-point Gauss-Legendre panels (graded geometrically toward 0 when rho g_inf/l_s or rho/h is below 1,
width 0.5 up to t = 40, width 2 up to t_h = 25 rho/(h min(1, lam^3)), beyond which g - g_inf < 1e-16 g);
for t > t_h the kernel is the half-space 1/(t + C) exactly and the Bessel products are replaced by their
Hankel expansions (12 terms, error < 1e-15 for t >= 40), split into a smooth part and cos 2t, sin 2t
the smooth part term by term in closed form, the oscillatory
parts on a ray rotated into the upper half plane (t = t_h + i y: exponentially decaying; 48-point
Gauss-Laguerre).
Accuracy measured by ``tests/test_effects.py``: 1e-13 relative against the Struve-function closed forms
(half-space ring, pressure and tangential parts), 1e-11 against ``softridge.incremental.ridge_height``
(ring + pressure, paper's scene at lam = 1 and 1.5).  Cost (warm): ~10-30 ms for the paper's scene; it
grows like rho/h (1.6 s at h/rho ~ 1e-3); 25 rho/(h min(1, lam^3)) > 1e6 is refused.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from . import nonlinear_approx as na
from .incremental import g_inf
from .scene import Scene

__all__ = [
    "Effect", "ModelEstimate", "Assessment", "assess", "EFFECT_NAMES", "MODEL_LADDER",
    "tangential_coupling", "tangential_coupling_half_space", "tip_parts", "plane_strain_height",
    "parse_tolerance",
]

EFFECT_NAMES = ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity", "shuttleworth")


# ---- result types ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Effect:
    """One piece of physics and what neglecting it would cost for this scene.

    Attributes
    ----------
    name : str
        One of ``EFFECT_NAMES``.
    included : bool
        Whether the assessment's model includes it.
    why : str
        One or two sentences: what the effect is and why it matters (or not) here.
    impact : float or None
        Signed change of the quantity caused by the effect (quantity with it minus without), SI (m for
        the height, rad for theta); None when not estimated.
    unit : str
        "m" or "rad".
    basis : str
        How ``impact`` was obtained: starts with "exact:", "computed:", "bound:", "reported:",
        "indicator:" or "not estimated:".
    """

    name: str
    included: bool
    why: str
    impact: float | None
    unit: str
    basis: str


@dataclass(frozen=True)
class ModelEstimate:
    """A model of the quantity with its stated error.

    ``value`` (SI, None if the model has no answer here or is too slow to run by default), ``error`` (SI, a
    bound; None when unknown), ``basis`` (how the error was obtained), ``cost`` (typical time), ``neglects``
    (effect names), ``available`` (False if the code is not there), ``fits`` (error <= tolerance; None if
    no tolerance or unknown error), ``seconds`` (measured warm wall time of one evaluation on this machine,
    best of a few repeats; None if not run).
    """

    name: str
    description: str
    cost: str
    value: float | None
    error: float | None
    basis: str
    neglects: tuple
    available: bool = True
    fits: bool | None = None
    seconds: float | None = None


@dataclass(frozen=True)
class Assessment:
    """What a scene needs for one quantity.

    Attributes
    ----------
    scene : Scene
    quantity : {"theta", "height"}
    unit : str
        "rad" or "m".
    tolerance : float or None
        Absolute tolerance (SI) the recommendation was made for.
    tolerance_text : str or None
        The tolerance as given ("0.5deg", "1%").
    effects : tuple of Effect
    models : tuple of ModelEstimate
        The ladder, cheapest first.
    model : str
        The recommended model (cheapest whose stated error fits the tolerance); without a tolerance the
        default model (``linear`` for theta, ``incremental`` for the height).
    model_error : float or None
        That model's stated error (SI).
    model_error_basis : str
    notes : tuple of str
    """

    scene: Scene
    quantity: str
    unit: str
    tolerance: float | None
    tolerance_text: str | None
    effects: tuple
    models: tuple
    model: str
    model_error: float | None
    model_error_basis: str
    notes: tuple = field(default=())

    def effect(self, name: str) -> Effect:
        """The effect called ``name``."""
        for e in self.effects:
            if e.name == name:
                return e
        raise ValueError(f"unknown effect {name!r} (known: {', '.join(EFFECT_NAMES)})")

    def model_estimate(self, name: str) -> ModelEstimate:
        """The ladder entry called ``name``."""
        for m in self.models:
            if m.name == name:
                return m
        raise ValueError(f"unknown model {name!r} (known: {', '.join(m.name for m in self.models)})")


# ---- the tangential coupling of the incremental problem ------------------------------------------------
def tangential_coupling_half_space(lam):
    """chi_inf(lam) = (lam^3 - 1)/(lam^3 + 1): vertical response of the prestretched half-space to a
    tangential surface load, relative to its response to a normal load (see :func:`tangential_coupling`).

    Derived here from the incremental equations (module docstring of :func:`tangential_coupling`): with
    k = lam^3 the two decaying modes e^{kz}, e^{lam^3 kz} give zeta = (q - i chi tau)/(2 mu g_inf k) for a
    plane-wave load (q normal, tau tangential along the wavevector).  Zero at lam = 1 only (Cerruti's
    incompressible result).
    """
    lam = np.asarray(lam, dtype=float)
    k = lam**3
    out = (lam - 1.0) * (lam * lam + lam + 1.0) / (k + 1.0)
    return float(out) if out.ndim == 0 else out


def _em(eps, y):
    """expm1(eps y)/eps, -> y as eps -> 0 (no cancellation)."""
    if eps == 0.0:
        return y
    return np.expm1(eps * y) / eps


def tangential_coupling(x, lam):
    """chi(x, lam): vertical surface response of the prestretched layer to a tangential load, relative to
    its response to a normal load, at dimensionless wavenumber x = h k.

    The incremental problem (prestretched incompressible neo-Hookean layer, base bonded) for a plane-wave
    surface load ``(tau, q) e^{i k x}`` (tangential along the wavevector, normal) gives

        zeta = (q - i chi(hk, lam) tau) / (k (2 mu g(hk, lam) + k gamma_s)),

    with the paper's g of eq. (solution) (reproduced by the same 4x4 system: a check made in
    tests/test_effects.py).  Equations used (Ogden's incremental form, B = diag(lam^2, lam^2, lam^-4),
    p* = mu/lam^4): ``mu (lam^2 d_xx + lam^-4 d_zz) u_i = d_i p``, ``div u = 0``; top tractions
    ``t_x = mu lam^-4 (u_x,z + u_z,x)``, ``t_z = 2 mu lam^-4 u_z,z - p``; stream function with modes
    e^{+-kz}, e^{+-lam^3 kz} (written as exponentials decaying from each face and divided differences in
    lam^3 - 1, so lam = 1 needs no special case).

    Limits: chi -> (lam^3 - 1)/(lam^3 + 1) for x -> inf (:func:`tangential_coupling_half_space`);
    chi -> 3/(2x) for x -> 0 (thin film: the surface shear drives a flux h^2 tau lam^4/(2 mu)).  Used with
    the leading term 3/(2x) below x = 1e-3 (relative error < 2e-5 for lam <= 3); elsewhere a 4x4 solve in
    double precision (relative error < 1e-6 against 60-digit mpmath, checked in the tests).

    Parameters
    ----------
    x : float or array_like
        h k > 0.
    lam : float
        Stretch (> Biot).
    """
    xa = np.atleast_1d(np.asarray(x, dtype=float)).reshape(-1)
    if not np.all(xa > 0.0):
        raise ValueError("x must be > 0")
    lam = float(lam)
    L = lam**3
    eps = (lam - 1.0) * (lam * lam + lam + 1.0)
    lam4 = lam**4
    out = np.empty_like(xa)
    smin = min(1.0, L)
    thin = xa < 1e-3
    far = smin * xa > 40.0
    mid = ~(thin | far)
    out[thin] = 1.5 / xa[thin]
    out[far] = tangential_coupling_half_space(lam)
    if mid.any():
        xm = xa[mid]

        def basis(z, d):
            w = z - xm
            s_d = sum(L**j for j in range(d))  # (L^d - 1)/(L - 1)
            sign = -1.0 if d % 2 else 1.0
            p1 = np.exp(w)
            p2 = sign * np.exp(-z)
            p3 = s_d * np.exp(L * w) + np.exp(w) * _em(eps, w)
            p4 = sign * (s_d * np.exp(-L * z) + np.exp(-z) * _em(eps, -z))
            return np.stack([p1, p2, p3, p4], axis=-1)

        z0 = np.zeros_like(xm)
        m = np.empty((xm.size, 4, 4))
        m[:, 0] = basis(z0, 0)                                  # psi(0) = 0
        m[:, 1] = basis(z0, 1)                                  # psi'(0) = 0
        m[:, 2] = basis(xm, 2) + basis(xm, 0)                     # lam^4 t_x / (i mu k^2)
        m[:, 3] = (2.0 + L * L) * basis(xm, 1) - basis(xm, 3)     # lam^4 t_z / (mu k^2)
        rhs = np.zeros((xm.size, 4, 2))
        rhs[:, 3, 0] = lam4
        rhs[:, 2, 1] = lam4
        c = np.linalg.solve(m, rhs)
        top = basis(xm, 0)
        phi_n = np.einsum("nj,nj->n", top, c[:, :, 0])  # = 1/(2 g)
        phi_t = np.einsum("nj,nj->n", top, c[:, :, 1])
        out[mid] = phi_t / phi_n
    return float(out[0]) if np.ndim(x) == 0 else out.reshape(np.shape(x))


# ---- incremental tip integrals --------------------------------------------------------------------------
_T0 = 40.0        # switch to the Bessel asymptotics
_NTERMS = 12      # terms of the Hankel expansions
_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)
_LAG_X, _LAG_W = np.polynomial.laguerre.laggauss(48)


def _hankel_coeffs(n, m=_NTERMS):
    """Coefficients c_k of A_n(t) = sum_k c_k t^-k with H_n^(1)(t) = sqrt(2/(pi t)) e^{i(t - n pi/2 - pi/4)} A_n(t)."""
    a = [1.0]
    for k in range(1, m):
        a.append(a[-1] * (4.0 * n * n - (2 * k - 1) ** 2) / (8.0 * k))
    return np.array([(1j) ** k * a[k] for k in range(m)])


def _product_series(a, b):
    """J_a(t) J_b(t) = (1/(pi t)) [N(t) + Pr(t) cos 2t - Pi(t) sin 2t], t large; returns coefficient arrays
    (in powers of 1/t) of N, Pr, Pi."""
    ca, cb = _hankel_coeffs(a), _hankel_coeffs(b)
    mixed = np.convolve(ca, np.conj(cb))[:_NTERMS] * np.exp(-1j * (a - b) * math.pi / 2)
    direct = np.convolve(ca, cb)[:_NTERMS] * np.exp(-1j * (a + b + 1) * math.pi / 2)
    return mixed.real, direct.real, direct.imag


def _inv_power_tail(m, a, c):
    """Int_a^inf t^-m / (t + c) dt for m >= 1, a > 0, c > 0, in closed form.

    c < a/2: the convergent series a^-m sum_j (-c/a)^j / (m + j); otherwise upward recursion from
    I_1 = log1p(c/a)/c with I_m = (a^(1-m)/(m-1) - I_(m-1))/c (error growth <= 2^m: < 1e-12 for m <= 14).
    """
    if c < 0.5 * a:
        q = -c / a
        total, term, j = 0.0, 1.0, 0
        while True:
            add = term / (m + j)
            total += add
            if abs(add) <= 1e-17 * abs(total):
                break
            term *= q
            j += 1
        return total * a**-m
    val = math.log1p(c / a) / c
    for n in range(2, m + 1):
        val = (a ** (1 - n) / (n - 1) - val) / c
    return val


def _poly_inv(coeffs, t):
    u = 1.0 / t
    out = 0.0
    for c in coeffs[::-1]:
        out = out * u + c
    return out


class _Tip:
    """The kernel K(t) = 1/(2 mu g(h t/rho, lam) + t gamma_s/rho) of eq. (solution) in t = s rho, times
    gamma_s/rho (so that K -> 1/(t + C) at large t, C = rho 2 mu g_inf/gamma_s)."""

    def __init__(self, scene: Scene, half_space: bool = False):
        self.scene = scene
        self.lam = scene.stretch
        self.rho = scene.drop_radius
        self.half = half_space or scene.half_space
        self.eta = 0.0 if self.half else scene.prestretched_thickness / self.rho  # h/rho
        self.ginf = float(g_inf(self.lam))
        self.cfac = 2.0 * scene.shear_modulus * self.rho / scene.gamma_s  # C = cfac * g
        self.C = self.cfac * self.ginf
        if not self.half:
            from .kernels import g as _g  # Numba, compiled and cached on first use

            self._g = _g

    def kernel(self, t):
        t = np.asarray(t, dtype=float)
        if self.half:
            return 1.0 / (t + self.C)
        return 1.0 / (t + self.cfac * self._g(self.eta * t, self.lam))

    def chi(self, t):
        t = np.asarray(t, dtype=float)
        if self.half:
            return np.full_like(t, tangential_coupling_half_space(self.lam))
        return tangential_coupling(self.eta * t, self.lam)

    def t_h(self) -> float:
        """Beyond t_h the finite-thickness part of the kernel has decayed (relative < 1e-16): g = g_inf."""
        return _T0 if self.half else max(_T0, 25.0 / (min(1.0, self.lam**3) * self.eta))

    def breakpoints(self):
        small = min(1.0, self.C, 1.0 / self.eta if self.eta > 0 else 1.0)
        pts = list(np.geomspace(1e-4 * small, 1.0, 25 + int(4 * max(0.0, -math.log10(small)))))
        pts += list(np.arange(1.5, _T0, 0.5)) + [_T0]
        t_h = self.t_h()
        if t_h > _T0:
            n = int(math.ceil((t_h - _T0) / 2.0))
            if n > 500_000:
                raise ValueError(f"thickness: h/rho = {self.eta:.3g} is too small for the effects quadrature "
                                 f"(needs 25 rho/(h min(1, lam^3)) <= 1e6)")
            pts += list(np.linspace(_T0, t_h, n + 1)[1:])
        return np.array([0.0] + sorted(set(pts)))

    def integral(self, part: str) -> float:
        """Int_0^inf B(t) K(t) dt (K in units of rho/gamma_s) for part "ring" (B = J0^2), "pressure"
        (J0 J1/t) or "tangential" (J0 J1 chi)."""
        from scipy import special

        if part == "ring":
            orders, power = (0, 0), 0
        elif part in ("pressure", "tangential"):
            orders, power = (0, 1), (1 if part == "pressure" else 0)
        else:
            raise ValueError(f"part must be ring, pressure or tangential, got {part!r}")
        bp = self.breakpoints()
        a, b = bp[:-1], bp[1:]
        mid, half = 0.5 * (a + b), 0.5 * (b - a)
        t = (mid[:, None] + half[:, None] * _GL_X[None, :]).reshape(-1)
        w = (half[:, None] * _GL_W[None, :]).reshape(-1)
        f = self.kernel(t) * special.j0(t) * (special.j0(t) if orders[1] == 0 else special.j1(t))
        if power:
            f = f / t
        if part == "tangential":
            f = f * self.chi(t)
        head = float(np.dot(w, f))
        # tail t > t_h: half-space kernel 1/(t + C) (times chi_inf) and the Hankel expansions of the products
        n_c, r_c, i_c = _product_series(*orders)
        lo = self.t_h()
        cc = self.C
        fac = tangential_coupling_half_space(self.lam) if part == "tangential" else 1.0

        def weight(x):
            return fac / (math.pi * x ** (1 + power) * (x + cc))

        # smooth part: term by term in closed form (_inv_power_tail).  Oscillatory part Pr cos 2t - Pi sin 2t = Re[D(1/t) e^{2it}] (D = Pr + i Pi has the
        # complex coefficients of the direct product): rotate the ray to t = lo + i y (w D is analytic for
        # Re t > 0, its poles t = 0, -C lie left of lo), which turns it into Re[i e^{2i lo} Int_0^inf
        # w(lo + iy) D(1/(lo + iy)) e^{-2y} dy], summed by 48-point Gauss-Laguerre (w D varies on the scale
        # lo >= 40 >> 1/2: converged to rounding).
        tail = fac / math.pi * sum(c * _inv_power_tail(k + 1 + power, lo, cc) for k, c in enumerate(n_c) if c)
        d_c = r_c + 1j * i_c
        z = lo + 1j * _LAG_X / 2.0
        wz = fac / (math.pi * z ** (1 + power) * (z + cc))
        osc = 1j * np.exp(2j * lo) * np.dot(_LAG_W / 2.0, wz * _poly_inv(d_c, z))
        tail += float(osc.real)
        return head + tail


def tip_parts(scene: Scene, half_space: bool = False) -> dict:
    """The incremental ridge height split by load: {"ring", "pressure", "tangential"} (m).

    ``ring`` + ``pressure`` is eq. (solution) at r' = rho (the height zeta(rho) - zeta(inf); zeta(inf) = 0);
    ``tangential`` is the part of the same order from the ring's tangential component
    -gamma_l cos(alpha) e_r that eq. (solution) leaves out (:func:`tangential_coupling`).  Quadrature
    described in the module docstring (relative accuracy ~1e-10).

    Parameters
    ----------
    scene : Scene
    half_space : bool
        Use the half-space kernel g_inf whatever the thickness.
    """
    tip = _Tip(scene, half_space)
    unit = scene.drop_radius / scene.gamma_s  # K = (rho/gamma_s) k(t)
    gl = scene.gamma_l
    sa, ca = math.sin(scene.contact_angle), math.cos(scene.contact_angle)
    parts = {
        "ring": gl * sa * unit * tip.integral("ring"),
        "pressure": -2.0 * gl * sa * unit * tip.integral("pressure"),
        "tangential": gl * ca * unit * tip.integral("tangential") if ca != 0.0 else 0.0,
    }
    # cos(pi/2) is 6e-17, not 0: keep the tangential part exactly 0 at alpha = pi/2 (no spurious 1e-22 m)
    if abs(ca) < 1e-15:
        parts["tangential"] = 0.0
    return parts


def plane_strain_height(scene: Scene) -> float:
    """Incremental ridge height of a straight contact line (plane strain) on the layer, zeta(0) - zeta(inf), m.

    The local model of the drop's edge: a line force gamma_l sin(alpha) per unit length at x = 0 and the
    Laplace pressure p = 2 gamma_l sin(alpha)/rho on x < 0, on the same prestretched layer (the in-plane
    response depends on |k| only, so the kernel of eq. (solution) applies with the 2D transform).  With
    zeta_hat(k) = q_hat(k) / (|k| (2 mu g(h|k|, lam) + |k| gamma_s)) -- note the 1/|k|: the axisymmetric
    eq. (solution) hides it in its Hankel measure s ds -- and q = F delta(x) - p H(-x) = F - p/2 + (p/2) sgn x:

        zeta(x) = (1/pi) Int_0^inf [F cos(kx) + (p/k) sin(kx)] / (k (2 mu g + k gamma_s)) dk

    (the uniform part -p/2 moves an incompressible layer on a rigid base not at all).  At the tip x = 0
    the pressure drops out and zeta(+-inf) = 0, so the height is

        zeta(0) = (F/pi) Int_0^inf dx / (x (2 mu g(x, lam) + x gamma_s/h)),   x = h k,

    summed by 16-point Gauss-Legendre on geometric panels of x in [1e-6, 25/min(1, lam^3)] plus the exact
    tail with g = g_inf (relative error ~1e-13; the integrand ~ lam^4 x^2/(3 mu) below 1e-6 is dropped).

    Raises
    ------
    ValueError
        For a half-space: a straight line load on a half-space has a log-divergent far field (Flamant),
        so the plane-strain height is infinite.
    """
    if scene.half_space:
        raise ValueError("thickness: the plane-strain height of a straight contact line on a half-space is "
                         "infinite (log-divergent far field); give a finite thickness")
    from .kernels import g as _g

    lam = scene.stretch
    h = scene.prestretched_thickness
    mu, gs = scene.shear_modulus, scene.gamma_s
    x_max = 25.0 / min(1.0, lam**3)
    edges = np.geomspace(1e-6, x_max, 161)
    a, b = edges[:-1], edges[1:]
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    x = (mid[:, None] + half[:, None] * _GL_X[None, :]).reshape(-1)
    w = (half[:, None] * _GL_W[None, :]).reshape(-1)
    f = 1.0 / (x * (2.0 * mu * _g(x, lam) + x * gs / h))
    a_inf = 2.0 * mu * float(g_inf(lam))
    tail = math.log1p(a_inf * h / (gs * x_max)) / a_inf  # Int_X^inf dx/(x (a + b x)), b = gs/h
    force = scene.gamma_l * math.sin(scene.contact_angle)
    return force / math.pi * (float(np.dot(w, f)) + tail)


# ---- tolerances -----------------------------------------------------------------------------------------
def parse_tolerance(text: str) -> tuple[str, float]:
    """'1%' -> ("relative", 0.01); '0.5deg' -> ("angle", rad); '0.1um' -> ("length", m).  ValueError otherwise."""
    from .units import parse_quantity

    s = str(text).strip()
    if s.endswith("%"):
        try:
            value = float(s[:-1]) / 100.0
        except ValueError:
            raise ValueError(f"--tolerance: cannot read {text!r} (examples: 1%, 0.5deg, 0.1um)") from None
        kind = "relative"
    else:
        value = None
        for kind in ("angle", "length"):
            try:
                value = parse_quantity(s, kind, "--tolerance")
                break
            except ValueError:
                continue
        if value is None or not any(c.isalpha() for c in s):
            raise ValueError(f"--tolerance: {text!r} needs a unit: % (relative), an angle (0.5deg) or a "
                             f"length (0.1um)")
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"--tolerance must be > 0, got {text!r}")
    return kind, value


# ---- the assessment -------------------------------------------------------------------------------------
MODEL_LADDER = {
    "theta": ("linear", "neumann", "approx", "fem-plane", "fem-axi"),
    "height": ("estimate", "incremental-half-space", "incremental-plane", "incremental", "fem-plane", "fem-axi"),
}

_DESCRIPTIONS = {
    "linear": ("pi - gamma_l sin(alpha)/gamma_s (= the incremental theta)", "~1 us"),
    "neumann": ("Neumann triangle pi - 2 arcsin(gamma_l/(2 gamma_s))", "~1 us"),
    "approx": ("Peach-Koehler estimate, eq. (opening angle)", "~1 us"),
    "estimate": ("closed form a gamma_l sin(alpha)/(mu g_inf), a = 0.25 (paper)", "~1 us"),
    "incremental-half-space": ("eq. (solution) with g_inf (H -> inf)", "~ms"),
    "incremental-plane": ("incremental, straight contact line (plane strain)", "~ms"),
    "incremental": ("eq. (solution), axisymmetric, finite H", "~ms"),
    "fem-plane": ("nonlinear FEM, plane strain", "~s"),
    "fem-axi": ("nonlinear FEM, axisymmetric (the reference)", "~10-60 s"),
}

# which effects each model neglects (shuttleworth: every model; not counted in errors, it is the
# assumption of the whole calculator)
_NEGLECTS = {
    "linear": ("tangential_force", "nonlinearity"),
    "neumann": ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity"),
    "approx": ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity"),
    "estimate": ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity"),
    "incremental-half-space": ("thickness", "tangential_force", "nonlinearity"),
    "incremental-plane": ("curvature", "tangential_force", "nonlinearity"),
    "incremental": ("tangential_force", "nonlinearity"),
    "fem-plane": ("curvature",),
    "fem-axi": (),
}
_DEFAULT_MODEL = {"theta": "linear", "height": "incremental"}

_FEM_TANGENTIAL = ("the FEM applies the ring's tangential part to the material only with tip='material'; its "
                   "default sliding tip withholds it with the other horizontal contact-line forces (eq. BCTL2)")


def _neglects(name, fem_options):
    """Effects the model neglects; the FEMs neglect the tangential ring force unless tip='material'."""
    neg = _NEGLECTS[name]
    if name.startswith("fem") and (fem_options or {}).get("tip", "sliding") != "material":
        neg = neg + ("tangential_force",)
    return neg


def _fem_available(geometry: str) -> bool:
    try:
        import inspect

        from . import fem
    except Exception:
        return False
    if geometry == "axi":
        return hasattr(fem, "solve")
    params = inspect.signature(fem.solve).parameters
    fields = getattr(fem, "FemOptions", None)
    names = set(params) | set(getattr(fields, "__dataclass_fields__", {}) or {})
    return "geometry" in names


def _timed(fn, *args, reps=3, **kw):
    """(fn(*args, **kw), best wall time of ``reps`` calls in s)."""
    import time

    best, value = math.inf, None
    for _ in range(reps):
        t0 = time.perf_counter()
        value = fn(*args, **kw)
        best = min(best, time.perf_counter() - t0)
    return value, best


def _closed_theta(scene):
    out = {}
    for name, fn in (("linear", na.linear_angle), ("neumann", na.neumann_angle), ("approx", na.opening_angle)):
        try:
            value, out[name + "_s"] = _timed(fn, scene, reps=50)
            out[name] = float(value)
        except ValueError as exc:
            out[name] = None
            out[name + "_why"] = " ".join(str(exc).split())
    return out


def _fmt_len(m):
    return f"{m * 1e6:.4g} um"


def _fmt_deg(rad):
    return f"{math.degrees(rad):.4g} deg"


def assess(scene: Scene, quantity: str = "theta", tolerance=None, *, fem: bool = False,
           fem_options: dict | None = None) -> Assessment:
    """Which effects matter for ``quantity`` in ``scene`` and the cheapest model that fits ``tolerance``.

    Parameters
    ----------
    scene : Scene
    quantity : {"theta", "height"}
        The opening angle (rad) or the ridge height zeta(rho) - zeta(inf) (m).
    tolerance : float, str or None
        Absolute (SI: rad or m) as a float, or text: "1%" (relative to the quantity), "0.5deg", "0.1um".
        None: no recommendation; the assessment describes the default model (linear for theta,
        incremental for the height).
    fem : bool or FemResult
        True: also run the axisymmetric FEM (tens of seconds): the nonlinearity's impact is then computed
        (FEM minus incremental) instead of indicated, and the closed forms' errors are measured against it.
        A ``softridge.fem.solve`` result of this scene is used as is (run it once for both quantities).
    fem_options : dict, optional
        Keyword options for ``softridge.fem.solve`` (e.g. ``refinement``).

    Returns
    -------
    Assessment

    Raises
    ------
    ValueError
        Unknown quantity, a tolerance with the wrong kind of unit (a length for theta...), or <= 0.
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a softridge.Scene, got {type(scene).__name__}")
    if quantity not in MODEL_LADDER:
        raise ValueError(f"quantity must be 'theta' or 'height', got {quantity!r}")
    unit = "rad" if quantity == "theta" else "m"
    tol_kind, tol_value, tol_text = None, None, None
    if tolerance is not None:
        if isinstance(tolerance, str):
            tol_text = tolerance
            tol_kind, tol_value = parse_tolerance(tolerance)
            wanted = "angle" if quantity == "theta" else "length"
            if tol_kind not in ("relative", wanted):
                raise ValueError(f"--tolerance: {tolerance!r} is {'an angle' if tol_kind == 'angle' else 'a length'}"
                                 f", but the quantity {quantity} needs {'an angle' if wanted == 'angle' else 'a length'}"
                                 f" or a percentage")
        else:
            tol_value = float(tolerance)
            tol_kind = "absolute"
            tol_text = repr(tol_value)
            if not (math.isfinite(tol_value) and tol_value > 0.0):
                raise ValueError(f"tolerance must be > 0, got {tolerance!r}")
    if quantity == "theta":
        return _assess_theta(scene, tol_kind, tol_value, tol_text, fem, fem_options or {})
    return _assess_height(scene, tol_kind, tol_value, tol_text, fem, fem_options or {})


def _run_fem(scene, fem_options, notes):
    """softridge.fem.solve, or None (with a note) if it does not converge: the effects then stay indicated."""
    from . import fem as _fem

    try:
        return _fem.solve(scene, **fem_options)
    except (RuntimeError, ArithmeticError) as exc:  # FemConvergenceError and kin: report, do not guess
        notes.append("the FEM did not converge (" + " ".join(str(exc).split())[:300] + "); its impacts are "
                     "not used")
        return None


def _fem_reference(scene, fem, fem_options, notes):
    """(FEM result or None, wall time or None): run it if ``fem is True``, reuse it if a result is given."""
    if fem is False or fem is None:
        return None, None
    if fem is True:
        result, seconds = _timed(_run_fem, scene, fem_options, notes, reps=1)
        return result, (seconds if result is not None else None)
    if not (hasattr(fem, "theta") and hasattr(fem, "height")):
        raise ValueError("fem must be True, False or a softridge.fem result (with .theta and .height)")
    if getattr(fem, "scene", scene) != scene:
        raise ValueError("fem: the given FEM result belongs to another scene")
    return fem, (getattr(fem, "timings", None) or {}).get("total")


def _shuttleworth(unit):
    return ("the paper's assumption: gamma_s is a constant energy per current area (liquid-like), so surface "
            "stress = surface energy; no model here has a strain-dependent gamma_s",
            None, "not estimated: outside every model of softridge (the paper argues there is no large "
            "Shuttleworth effect in elastomers)")


def _pick(models, tol_abs, default, neglect_costs=None):
    """The cheapest available model whose stated error fits; returns (name, notes, fitted models).

    ``neglect_costs``: {FEM model: bound of the impacts of what it neglects (None if unknown)}, used when no
    stated error fits (the FEMs' discretisation errors are not estimated here)."""
    fitted = []
    choice = None
    for m in models:
        fits = None
        if tol_abs is not None and m.error is not None:
            fits = m.error <= tol_abs
        fitted.append(ModelEstimate(**{**m.__dict__, "fits": fits}))
    notes = []
    if tol_abs is None:
        return default, notes, tuple(fitted)
    for m in fitted:
        if m.available and m.fits:
            choice = m.name
            if "indicator" in m.basis or "reported" in m.basis:
                notes.append(f"{m.name} is recommended on an indicator or a reported number (see its basis), not on a "
                             f"measured error: run with --fem to measure it")
            break
    if choice is None:
        # no stated error fits: the cheapest FEM whose neglected physics is known to fit (the plane-strain
        # FEM when the incremental curvature impact is below the tolerance), else the reference
        avail = [m for m in fitted if m.available]
        choice = avail[-1].name if avail else default
        why = "the most complete model"
        for m in avail:
            cost = (neglect_costs or {}).get(m.name)
            if m.name.startswith("fem") and cost is not None and cost <= tol_abs:
                choice, why = m.name, "the cheapest FEM whose neglected effects fit"
                break
        else:
            cost = (neglect_costs or {}).get(choice)
            if cost is not None and cost > tol_abs:
                why += f" (even it neglects effects worth {cost:.3g} in SI units, above the tolerance)"
        notes.append(f"no model's stated error is known to fit the tolerance; recommending {choice}, {why}; its "
                     f"discretisation error is not estimated here: check mesh convergence")
    return choice, notes, tuple(fitted)


def _assess_theta(scene, tol_kind, tol_value, tol_text, run_fem, fem_options):
    cf = _closed_theta(scene)
    theta_lin = cf["linear"]
    notes = []
    fem_result, fem_seconds = _fem_reference(scene, run_fem, fem_options, notes)
    # tolerance in rad
    scale = fem_result.theta if fem_result is not None else theta_lin
    tol_abs = None
    if tol_kind is not None:
        if tol_kind == "relative" and scale is None:
            raise ValueError("--tolerance: a relative tolerance needs a theta value and the linear theory has none "
                             "here (gamma_l sin(alpha)/gamma_s >= pi); give an angle, e.g. 0.5deg")
        tol_abs = tol_value * abs(scale) if tol_kind == "relative" else tol_value

    # nonlinearity: spread of the closed forms (indicator) or FEM - linear (computed)
    # the spread means something only with the Neumann triangle (at lam = 1 approx == linear)
    vals = [v for k, v in cf.items() if k in ("linear", "neumann", "approx") and v is not None]
    spread = max(vals) - min(vals) if cf["neumann"] is not None and len(vals) >= 2 else None
    ratio = scene.gamma_l / (2 * scene.gamma_s)
    if fem_result is not None:
        nl_impact = fem_result.theta - theta_lin if theta_lin is not None else None
        nl_basis = (f"computed: FEM theta (tip, softridge.fem.solve {fem_options or 'defaults'}) minus the linear "
                    f"theta; the FEM's discretisation error is not included")
    else:
        nl_impact = spread
        if spread is None:
            nl_basis = ("not estimated: no Neumann triangle (gamma_l > 2 gamma_s) or no linear angle, so the "
                        "closed forms give no spread; far from the linear regime: run with --fem")
        else:
            nl_basis = ("indicator: spread max - min of the closed forms (linear, approx, Neumann) = "
                        + _fmt_deg(spread) + "; not a measured error, the FEM is the reference (run with --fem)")
    z = "exact: 0 at incremental order"
    effects_raw = {
        "thickness": ("theta = pi - gamma_l sin(alpha)/gamma_s for every H at incremental order; H enters only "
                      "through the nonlinear terms (part of 'nonlinearity')", 0.0,
                      z + " (eq. solution: the slope jump at the tip is gamma_l sin(alpha)/gamma_s whatever g)"),
        "curvature": ("the slope jump is local, so rho does not change theta at incremental order", 0.0,
                      z + " (plane strain and axisymmetry have the same slope jump)"),
        "laplace_pressure": ("a bounded distributed load does not change the slope jump; nonlinearly it makes "
                             "the ridge slightly asymmetric (the kink force, reported by the FEM)", 0.0,
                             z + " (only the line force makes the corner)"),
        "tangential_force": ("alpha = pi/2: the ring force is vertical" if abs(math.cos(scene.contact_angle)) < 1e-15
                             else f"gamma_l cos(alpha) = {scene.gamma_l * math.cos(scene.contact_angle) * 1e3:.4g} mN/m "
                             f"radially; at incremental order it tilts the tip (a symmetric log-singular slope when "
                             f"the half-space coupling (lam^3-1)/(lam^3+1) = "
                             f"{tangential_coupling_half_space(scene.stretch):.3g} is nonzero) but adds no slope jump; "
                             f"{_FEM_TANGENTIAL}", 0.0,
                             "exact: 0 at alpha = pi/2" if abs(math.cos(scene.contact_angle)) < 1e-15 else
                             z + " (its vertical response has no delta part at the tip: no slope jump); the "
                             "nonlinear effect is not estimated (run the FEM)"),
        "nonlinearity": (f"gamma_l/(2 gamma_s) = {ratio:.3g} and lam = {scene.stretch:.4g}: the linear theta is first "
                         f"order in gamma_l/gamma_s and blind to lam; the paper reports the linear theta within ~5 % "
                         f"of the nonlinear one at lam = 1 up to gamma_l/(2 gamma_s) ~ 0.9, and theta growing with lam",
                         nl_impact, nl_basis),
        "shuttleworth": _shuttleworth("rad"),
    }
    for name in ("linear", "neumann", "approx"):
        if cf[name] is None:
            notes.append(f"{name}: {cf[name + '_why']}")

    models = []
    for name in MODEL_LADDER["theta"]:
        desc, cost = _DESCRIPTIONS[name]
        neg = _neglects(name, fem_options)
        if name in ("linear", "neumann", "approx"):
            value = cf[name]
            if value is None:
                err, basis = None, "no value"
            elif fem_result is not None:
                err = abs(fem_result.theta - value)
                basis = "computed: |theta_FEM - theta| (FEM at the tip; its own discretisation error not included)"
            else:
                others = [v for k, v in cf.items() if k in ("linear", "neumann", "approx") and v is not None]
                err = max(abs(value - v) for v in others) if spread is not None else None
                basis = ("indicator: largest distance to the other closed forms (linear, approx, Neumann); the "
                         "nonlinear theta is not computed (use --fem)") if err is not None else \
                    "not estimated: no Neumann triangle to compare with (gamma_l > 2 gamma_s); use --fem"
            models.append(ModelEstimate(name, desc, cost, value, err, basis, neg, seconds=cf.get(name + "_s")))
        elif name == "fem-plane":
            avail = _fem_available("plane")
            models.append(ModelEstimate(name, desc, cost, None, None,
                                        "not estimated: neglects the drop curvature beyond incremental order (0 at "
                                        "incremental order); discretisation error from a refinement study", neg,
                                        available=avail))
        else:
            value = fem_result.theta if fem_result is not None else None
            models.append(ModelEstimate(name, desc, cost, value, None,
                                        "not estimated: discretisation error; check convergence under refinement "
                                        "(benchmarks/fem_accuracy_vs_time.py)", neg,
                                        available=_fem_available("axi"), seconds=fem_seconds))
    choice, pick_notes, models = _pick(models, tol_abs, _DEFAULT_MODEL["theta"],
                                       {"fem-axi": 0.0, "fem-plane": None})  # theta: nonlinear curvature unknown
    notes += pick_notes
    notes.append("the incremental profile gives the same theta as 'linear' (pi - gamma_l sin(alpha)/gamma_s); it is "
                 "not listed separately")
    notes.append("angles: linear/approx/Neumann are tip angles of their theories; the FEM's is the tip angle "
                 "(its angle_at(delta) gives the angle seen at an observation scale delta)")
    chosen = next(m for m in models if m.name == choice)
    neglected = set(_neglects(choice, fem_options))
    effects = tuple(Effect(n, n not in neglected and n != "shuttleworth", *effects_raw[n][:1],
                           effects_raw[n][1], "rad", effects_raw[n][2]) for n in EFFECT_NAMES)
    return Assessment(scene, "theta", "rad", tol_abs, tol_text, effects, models, choice, chosen.error,
                      chosen.basis, tuple(notes))


def _incremental_height(scene, half_space, parts=None):
    """(height, source): softridge.incremental.ridge_height, or this module's quadrature if it refuses."""
    from .incremental import ridge_height

    try:
        return ridge_height(scene, rtol=1e-9, half_space=half_space), "softridge.incremental.ridge_height"
    except RuntimeError:
        if parts is None:
            parts = tip_parts(scene, half_space=half_space)
        return parts["ring"] + parts["pressure"], "softridge.effects.tip_parts (ridge_height refused the scene)"


def _assess_height(scene, tol_kind, tol_value, tol_text, run_fem, fem_options):
    notes = []
    parts = tip_parts(scene)
    h_full, src_full = _incremental_height(scene, False, parts)
    h_half, src_half = _incremental_height(scene, True)
    if src_full != src_half or "refused" in src_full:
        notes.append(f"incremental heights from {src_full} (finite H) and {src_half} (half-space)")
    fem_result, fem_seconds = _fem_reference(scene, run_fem, fem_options, notes)
    scale = fem_result.height if fem_result is not None else h_full
    tol_abs = None
    if tol_kind is not None:
        tol_abs = tol_value * abs(scale) if tol_kind == "relative" else tol_value

    half = scene.half_space
    try:
        h_plane = None if half else plane_strain_height(scene)
    except ValueError:
        h_plane = None
    ratio = scene.gamma_l / (2 * scene.gamma_s)
    # warm wall times of the cheap models (the heights above also loaded the Numba caches)
    times = {"estimate": _timed(na.ridge_height_estimate, scene, reps=50)[1],
             "incremental": _timed(_incremental_height, scene, False, reps=1)[1],
             "incremental-half-space": _timed(_incremental_height, scene, True, reps=1)[1],
             "fem-axi": fem_seconds}
    if not half:
        times["incremental-plane"] = _timed(plane_strain_height, scene, reps=3)[1]

    eff = {}
    if half:
        eff["thickness"] = ("the scene is a half-space (H = inf)", 0.0, "exact: no finite thickness to neglect")
    else:
        eff["thickness"] = (f"h = H/lam^2 = {_fmt_len(scene.prestretched_thickness)} against l_s = "
                            f"{_fmt_len(scene.elastocapillary_length)} and rho = {_fmt_len(scene.drop_radius)}: "
                            f"the rigid base stiffens the long waves", h_full - h_half,
                            f"computed: incremental height(H) - height(inf) = {_fmt_len(h_full)} - {_fmt_len(h_half)} "
                            f"({src_full}, error ~1e-9 relative)")
    if h_plane is not None:
        eff["curvature"] = ("a contact line of radius rho against a straight one (plane strain, same layer and "
                            "loads)", h_full - h_plane,
                            f"computed: incremental height(axisymmetric) - height(plane strain) = {_fmt_len(h_full)} - "
                            f"{_fmt_len(h_plane)} (softridge.effects.plane_strain_height)")
    else:
        eff["curvature"] = ("on a half-space the drop radius is the outer scale of the ridge (height ~ ln(rho/l_s)): "
                            "a straight contact line has no finite height", None,
                            "not estimated: the plane-strain height diverges on a half-space; the axisymmetric "
                            "incremental model includes the curvature")
    eff["laplace_pressure"] = (f"2 gamma_l sin(alpha)/rho = {2 * scene.gamma_l * math.sin(scene.contact_angle) / scene.drop_radius:.4g} Pa "
                               f"under the drop (always included: free); its nonlinear trace is the kink force",
                               h_full - parts["ring"],
                               f"computed: incremental height with minus without the pressure = {_fmt_len(h_full)} - "
                               f"{_fmt_len(parts['ring'])} (ring only, softridge.effects.tip_parts)")
    cos_a = math.cos(scene.contact_angle)
    chi_inf = tangential_coupling_half_space(scene.stretch)
    if abs(cos_a) < 1e-15:
        eff["tangential_force"] = ("alpha = pi/2: the ring force is vertical", 0.0, "exact: gamma_l cos(alpha) = 0")
    else:
        eff["tangential_force"] = (f"gamma_l cos(alpha) = {scene.gamma_l * cos_a * 1e3:.4g} mN/m radially, left out by "
                                   f"eq. (solution); it moves the surface vertically through the layer's coupling "
                                   f"(half-space: (lam^3-1)/(lam^3+1) = {chi_inf:.3g}, zero only at lam = 1; a finite "
                                   f"layer couples at every lam); for a straight contact line its response is odd "
                                   f"about the tip, so on a layer it changes the height only at O(1/rho); "
                                   f"{_FEM_TANGENTIAL}", parts["tangential"],
                                   "computed: incremental height of the tangential ring load alone "
                                   "(softridge.effects.tip_parts, coupling chi derived from the incremental equations)")
    if fem_result is not None:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g}, lam = {scene.stretch:.4g}",
                               fem_result.height - h_full,
                               f"computed: FEM height minus the incremental height (softridge.fem.solve "
                               f"{fem_options or 'defaults'}; its discretisation error not included)")
    elif scene.stretch == 1.0 and ratio <= 0.9:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g} at lam = 1",
                               0.05 * h_full,
                               "reported: the paper finds the incremental height within ~5 % of the nonlinear one at "
                               "lam = 1 up to gamma_l/(2 gamma_s) ~ 0.9 (a bound taken from the paper, not verified "
                               "here; run with --fem to compute it)")
    else:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g}, lam = {scene.stretch:.4g}: the incremental height "
                               f"is first order in the load; with prestretch the paper finds the nonlinear ridge "
                               f"markedly lower (Fig. 2C-D)", None,
                               "not estimated: run with --fem (softridge.fem.solve) to compute FEM - incremental")
    eff["shuttleworth"] = _shuttleworth("m")

    def impact(name):
        return eff[name][1]

    models = []
    for name in MODEL_LADDER["height"]:
        desc, cost = _DESCRIPTIONS[name]
        neg = _neglects(name, fem_options)
        available = True
        if name == "estimate":
            value = na.ridge_height_estimate(scene)
            own = abs(value - h_full)
            terms = [own] + [impact(n) for n in ("tangential_force", "nonlinearity")]
            basis0 = f"computed: |estimate - incremental| = {_fmt_len(own)}"
        elif name == "incremental-half-space":
            value = h_half
            terms = [impact(n) for n in neg]
            basis0 = "bound: sum of |impacts| of " + ", ".join(neg)
        elif name == "incremental-plane":
            value = h_plane
            terms = [impact(n) for n in neg] if h_plane is not None else [None]
            basis0 = "bound: sum of |impacts| of " + ", ".join(neg)
        elif name == "incremental":
            value = h_full
            terms = [impact(n) for n in neg] + [1e-9 * abs(h_full)]
            basis0 = "bound: quadrature (1e-9) + sum of |impacts| of " + ", ".join(neg)
        elif name == "fem-plane":
            value, terms = None, [None]
            available = _fem_available("plane")
            basis0 = "not estimated: discretisation error; the curvature impact at incremental order is " + \
                     (_fmt_len(impact("curvature")) if impact("curvature") is not None else "not known")
        else:
            value, terms = (fem_result.height if fem_result is not None else None), [None]
            available = _fem_available("axi") and not half
            basis0 = "not estimated: discretisation error; check convergence (benchmarks/fem_accuracy_vs_time.py)"
        if value is None and name not in ("fem-plane", "fem-axi"):
            err, basis = None, "no value for this scene"
        elif any(t is None for t in terms):
            unknown = [n for n in neg if impact(n) is None]
            err = None
            basis = basis0 if name.startswith("fem") else \
                f"not estimated: the impact of {', '.join(unknown) or 'the model'} is unknown (run with --fem)"
        else:
            err = float(sum(abs(t) for t in terms))
            basis = basis0
            if eff["nonlinearity"][2].startswith("reported") and "nonlinearity" in neg:
                basis += " (the nonlinearity term is the paper's reported 5 %)"
        models.append(ModelEstimate(name, desc, cost, value, err, basis, neg, available=available,
                                    seconds=times.get(name)))
    def neglect_cost(name):
        terms = [impact(n) for n in _neglects(name, fem_options) if n != "nonlinearity"]
        return None if any(t is None for t in terms) else float(sum(abs(t) for t in terms))

    choice, pick_notes, models = _pick(models, tol_abs, _DEFAULT_MODEL["height"],
                                       {n: neglect_cost(n) for n in ("fem-plane", "fem-axi")})
    notes += pick_notes
    notes.append("height = zeta(rho) - zeta(inf) in the prestretched coordinates (zeta(inf) = 0 for these loads)")
    chosen = next(m for m in models if m.name == choice)
    neglected = set(_neglects(choice, fem_options))
    effects = tuple(Effect(n, n not in neglected and n != "shuttleworth", eff[n][0], eff[n][1], "m", eff[n][2])
                    for n in EFFECT_NAMES)
    return Assessment(scene, "height", "m", tol_abs, tol_text, effects, models, choice, chosen.error, chosen.basis,
                      tuple(notes))
