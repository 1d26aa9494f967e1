"""Incremental integrals at the tip: the ring, Laplace-pressure and tangential parts of the ridge height
(eq. (solution) split by load) and the plane-strain (straight contact line) height.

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
Hankel expansions (12 terms, error < 1e-15 for t >= 40), split into a smooth part, integrated term by
term in closed form, and cos 2t, sin 2t parts, integrated on a ray rotated into the upper half plane
(t = t_h + i y: exponentially decaying; 48-point Gauss-Laguerre).
Accuracy measured by ``tests/test_effects.py``: 1e-13 relative against the Struve-function closed forms
(half-space ring, pressure and tangential parts), 1e-11 against ``softridge.incremental.ridge_height``
(ring + pressure, paper's scene at lam = 1 and 1.5; another method).  Cost (warm): ~10-30 ms for the
paper's scene; it grows like rho/h (1.6 s at h/rho ~ 1e-3); 25 rho/(h min(1, lam^3)) > 1e6 is refused.
"""

from __future__ import annotations

import math

import numpy as np

from ..material import g_inf
from .coupling import tangential_coupling, tangential_coupling_half_space

__all__ = ["tip_parts", "plane_strain_height"]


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

    def __init__(self, scene, half_space: bool = False):
        self.scene = scene
        self.lam = scene.stretch
        self.rho = scene.drop_radius
        self.half = half_space or scene.half_space
        self.eta = 0.0 if self.half else scene.prestretched_thickness / self.rho  # h/rho
        self.ginf = float(g_inf(self.lam))
        self.cfac = 2.0 * scene.shear_modulus * self.rho / scene.gamma_s  # C = cfac * g
        self.C = self.cfac * self.ginf
        if not self.half:
            from ..kernels import g as _g  # Numba, compiled and cached on first use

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


def tip_parts(scene, half_space: bool = False) -> dict:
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


def plane_strain_height(scene) -> float:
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
    from ..kernels import g as _g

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
