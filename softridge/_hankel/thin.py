"""Thin layers: the part [A, inf) of eq. (solution)'s integral on contours in the upper half plane, with
the true kernel k(u) = 1/(u + G(u)) at complex u (Numba; method in the package docstring).

With J = Re H^(1) on the real axis, J0(ux) J2(u) K(u) is the real part of an analytic function made of a
fast part ~exp(i (1 + x) u) and a slow (beat) part ~exp(i |1 - x| u) (Hankel's expansions; for
x < 1 with A x < X_ASYM the product J0(zx) H2^(1)(z) as it is).  K is analytic in the strip
0 <= Im u < 2 T (T = ``pole_free_height`` / eta, half the lowest zero of u + G), so each part is integrated
on the vertical leg u = A + i t, 0 <= t <= T, where it decays like exp(-w t) (w = 1 + x or |1 - x|): the
real stretch [A, inf) (U0 ~ 20 rho/h oscillations on the real axis) becomes one short leg.  Where
w T < CUT_DECAY (x within CUT_DECAY eta / T_z of the tip) the slow part stays on the real axis up to U0
(``slow_nodes``: 32-point Gauss-Legendre panels of length <= min(u/2, T/6), with the 16-point rule on the
same panels as check) and continues on U0 + i t with the half-space kernel (``tail.slow_tail``).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..kernels import g_complex, g_scalar
from .bessel import X_ASYM, _hankel_sums
from .tail import FAST_SCALE, SLOW_SCALE, _part_phase, hankel_product, slow_tail

CUT_DECAY = 45.0  # a contour part is integrated up to t = T where w T >= CUT_DECAY (exp(-45) = 2.9e-20)
POLE_FLOOR = 0.15  # lowest zero of z + beta g(z, lam) (z = eta u): >= min(0.2, 0.7 (1.5 beta)^(1/4) / lam)
POLE_FRACTION = 0.5  # the contours stay below POLE_FRACTION times that bound
T_MIN = 150.0  # the contour mode needs T >= T_MIN (the fast part and x < X_ASYM / A decay within T)
TZ_MIN = 2e-3  # smallest pole-free height T_z served: the near-tip slow part has ~6 x_h / T_z <= ~7e4 panels
N_SLOW = 32  # Gauss-Legendre points per real-axis slow panel (the 16-point rule is the check)


def pole_free_height(beta: float, lam: float) -> float:
    """T_z: below Im z = 2 T_z the function z + beta g(z, lam) (beta = eta gfac = h / l_s) has no zero in
    Re z >= 0, i.e. k(u) = 1/(u + G(u)) has no pole in Re u >= 0, 0 <= Im u < 2 T_z / eta.

    Three families of zeros: the thin-layer root z^4 = -1.5 beta / lam^4 (Im z = 0.7 (1.5 beta)^(1/4) / lam,
    a lower bound of the measured one, for small beta); zeros on the imaginary axis (k is odd: y + beta
    Im g(iy) = 0, the lowest near pi / (2 (1 + lam^3)) for lam >= 1.5, >= 0.7 below); the others >= 0.2
    for every lam in (Biot, 5] and beta (argument principle on a grid, tests/test_profile_thin.py).  The
    bound takes 0.15, 0.9 pi / (2 (1 + lam^3)) and the thin-layer value, and half of the smallest."""
    return POLE_FRACTION * min(POLE_FLOOR, 0.7 * (1.5 * beta) ** 0.25 / lam,
                               0.9 * math.pi / (2.0 * (1.0 + lam**3)))


def beta_min(tz: float, lam: float) -> float:
    """The h / l_s whose pole-free height ``pole_free_height`` is tz (tz < POLE_FRACTION POLE_FLOOR)."""
    return (tz / POLE_FRACTION * lam / 0.7) ** 4 / 1.5


@njit(cache=True)
def kernel_c(z, gfac, eta, lam, full):
    """k(z) = 1/(z + G(z)) (``full``) or Rh(z) = -G / (z (z + G)), G = gfac g(eta z, lam), complex z."""
    gg = gfac * g_complex(eta * z, lam)
    if full:
        return 1.0 / (z + gg)
    return -gg / (z * (z + gg))


@njit(cache=True)
def _part_c(t, x, a0, form, which, deriv, full, gfac, eta, lam, tcut, ph0, ipsx):
    """One part of the integrand on u = a0 + i t (times du/dt = i; real part), K the true kernel;
    0 beyond tcut.  which 0: fast part, 3: slow part, 2: the whole product J0(zx) H2^(1)(z) (form 0,
    a0 x < X_ASYM).  Conventions as ``tail._part``."""
    if t > tcut:
        return 0.0
    na = 1 if deriv else 0
    z = a0 + 1j * t
    kk = kernel_c(z, gfac, eta, lam, full)
    p, _ = hankel_product(z, x, t, form, which, na, ph0, ipsx / z)
    if deriv:
        p = -z * p
    return (1j * p * kk).real


@njit(cache=True)
def _mapped_c(ell, x, a0, form, which, deriv, full, gfac, eta, lam, tcut, gx, gw):
    """(int_0^tcut part dt with t = ell v / (1 - v), Gauss-Legendre in v; the sum of |terms|)."""
    acc = 0.0
    aab = 0.0
    ph0 = _part_phase(x, a0, 0 if which == 0 else 1, deriv)
    ipsx = (1.0 / math.pi) / math.sqrt(x) if x > 0.0 else 0.0
    for k in range(gx.size):
        v = 0.5 * (1.0 + gx[k])
        om = 1.0 - v
        term = gw[k] * _part_c(ell * v / om, x, a0, form, which, deriv, full, gfac, eta, lam, tcut, ph0,
                               ipsx) * ell / (om * om)
        acc += term
        aab += abs(term)
    return 0.5 * acc, 0.5 * aab


@njit(cache=True)
def _adaptive_c(ell, x, a0, form, which, deriv, full, gfac, eta, lam, tcut, rx, rw, rn, tol):
    """One contour part on the rule pairs (n/2, n) until |I_n - I_(n/2)| <= tol (``tail._adaptive_part``);
    returns (I_n, error): the difference, the cut at tcut (ten times the integrand there over its decay
    rate) and 2e-14 of the sum of |terms| (the accuracy of g at complex arguments, tests)."""
    val = 0.0
    err = 0.0
    aab = 0.0
    v_prev = 0.0
    n_prev = 0
    for k in range(rn.size // 2):
        im = 2 * k + 1
        ic = 2 * k
        v1, aab = _mapped_c(ell, x, a0, form, which, deriv, full, gfac, eta, lam, tcut, rx[im, :rn[im]],
                            rw[im, :rn[im]])
        if rn[ic] == n_prev:
            v2 = v_prev
        else:
            v2, _ = _mapped_c(ell, x, a0, form, which, deriv, full, gfac, eta, lam, tcut, rx[ic, :rn[ic]],
                              rw[ic, :rn[ic]])
        n_prev = rn[im]
        v_prev = v1
        val = v1
        err = abs(v1 - v2)
        if err <= tol:
            break
    if which == 0:
        rate = 1.0 + x
    else:
        rate = abs(1.0 - x)
    ph0 = _part_phase(x, a0, 0 if which == 0 else 1, deriv)
    ipsx = (1.0 / math.pi) / math.sqrt(x) if x > 0.0 else 0.0
    # the integrand just below the cut (|part| decays at least like exp(-rate t) beyond: no pole below 2 T)
    edge = abs(_part_c(tcut * (1.0 - 1e-12), x, a0, form, which, deriv, full, gfac, eta, lam, tcut, ph0, ipsx))
    return val, err + 10.0 * edge / rate + 2e-14 * aab


@njit(cache=True)
def slow_nodes(a0, u1, tcut, cc, gfac, eta, lam, full, gx32, gw32, gx16, gw16):
    """Real-axis nodes of the near-tip slow part on [a0, u1]: panels of length min(u/2, tcut/6) (the beat
    exp(i |1 - x| u) with |1 - x| tcut < CUT_DECAY turns by <= 7.5 rad over a panel; k's poles are >= 2 tcut
    from the axis).  Returns (u, F = w K(u) / (pi u), S1_2(u)) for the 32- and the 16-point rules."""
    npan = 0
    b = a0
    while b < u1:
        b = b + min(0.5 * b, tcut / 6.0)
        npan += 1
    u32 = np.empty(npan * 32)
    f32 = np.empty(npan * 32)
    s32 = np.empty(npan * 32, dtype=np.complex128)
    u16 = np.empty(npan * 16)
    f16 = np.empty(npan * 16)
    s16 = np.empty(npan * 16, dtype=np.complex128)
    a = a0
    for p in range(npan):
        bb = min(a + min(0.5 * a, tcut / 6.0), u1)
        mid = 0.5 * (a + bb)
        hw = 0.5 * (bb - a)
        for rule in range(2):
            gx = gx32 if rule == 0 else gx16
            gw = gw32 if rule == 0 else gw16
            n = gx.size
            for k in range(n):
                u = mid + hw * gx[k]
                gg = gfac * g_scalar(eta * u, lam)
                kk = 1.0 / (u + gg) if full else -gg / (u * (u + gg))
                s1, _ = _hankel_sums(2, u + 0.0j)
                if rule == 0:
                    u32[p * n + k] = u
                    f32[p * n + k] = gw[k] * hw * kk / (math.pi * u)
                    s32[p * n + k] = s1
                else:
                    u16[p * n + k] = u
                    f16[p * n + k] = gw[k] * hw * kk / (math.pi * u)
                    s16[p * n + k] = s1
        a = bb
    return u32, f32, s32, u16, f16, s16


@njit(cache=True)
def _slow_sum(x, deriv, u, f, s, n, p):
    """Panel p of the real-axis slow part: sum over its n nodes; (value, sum of |terms|)."""
    na = 1 if deriv else 0
    w = 1.0 - x
    acc = 0.0
    aab = 0.0
    for k in range(n):
        j = p * n + k
        uj = u[j]
        _, s2a = _hankel_sums(na, uj * x + 0.0j)
        ph = w * uj
        c = complex(math.cos(ph), math.sin(ph)) * s2a * s[j]
        # slow part of J0(ux) J2(u): -Re[e^{i(1-x)u} S2_0(ux) S1_2(u)] / (pi u sqrt x);
        # of -u J1(ux) J2(u): -u Im[e^{i(1-x)u} S2_1(ux) S1_2(u)] / (pi u sqrt x)
        term = f[j] * (-c.real if na == 0 else -uj * c.imag)
        acc += term
        aab += abs(term)
    return acc, aab


@njit(cache=True)
def real_slow(x, deriv, u32, f32, s32, u16, f16, s16):
    """The near-tip slow part on the real axis [a0, U0]: (value, error), the error being the sum over the
    panels of |I_32 - I_16| plus 1e-15 of the sum of |terms| (rounding; the phase (1 - x) u is exact to
    ~eps |1 - x| u <= eps CUT_DECAY U0 / T)."""
    npan = u32.size // 32
    val = 0.0
    err = 0.0
    aab = 0.0
    for p in range(npan):
        v32, a32 = _slow_sum(x, deriv, u32, f32, s32, 32, p)
        v16, _ = _slow_sum(x, deriv, u16, f16, s16, 16, p)
        val += v32
        err += abs(v32 - v16)
        aab += a32
    isx = 1.0 / math.sqrt(x)
    return val * isx, (err + 1e-15 * aab) * isx + 4e-16 * abs(val * isx)


@njit(cache=True)
def thin_tail(x, a0, u1, cc, gfac, eta, lam, tcut, deriv, form, rx, rw, rn, tol, full, u32, f32, s32, u16,
              f16, s16):
    """int_a0^inf J0(ux) J2(u) K(u) du (or its x-derivative) by the contours of the module docstring:
    (value, error)."""
    if form == 0 and a0 * x < X_ASYM:
        return _adaptive_c(SLOW_SCALE / (1.0 - x), x, a0, form, 2, deriv, full, gfac, eta, lam, tcut, rx, rw, rn,
                           tol)
    fv, fe = _adaptive_c(FAST_SCALE / (1.0 + x), x, a0, form, 0, deriv, full, gfac, eta, lam, tcut, rx, rw, rn,
                         0.5 * tol)
    rs = abs(1.0 - x)
    if rs * tcut >= CUT_DECAY:
        sv, se = _adaptive_c(SLOW_SCALE / rs, x, a0, form, 3, deriv, full, gfac, eta, lam, tcut, rx, rw, rn,
                             0.5 * tol)
        return fv + sv, fe + se
    rv, re = real_slow(x, deriv, u32, f32, s32, u16, f16, s16)
    tv, te = slow_tail(x, u1, cc, deriv, form, rx, rw, rn, 0.25 * tol, full)
    return fv + rv + tv, fe + re + te
