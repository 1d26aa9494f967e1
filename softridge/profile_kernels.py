"""Numba quadrature for the incremental ridge profile, eq. (solution) of the paper.

The integral and what is done with it
-------------------------------------
With u = s rho, x = r'/rho, C = 2 mu g_inf rho / gamma_s (= rho / l_s at lam = 1), eta = h / rho and
G(u) = (2 mu rho / gamma_s) g(eta u, lam), eq. (solution) reads (rho J0 - 2 J1/s = -rho J2)

    zeta(r') = -(gamma_l sin(alpha) rho / gamma_s) Z(x),     Z(x) = int_0^inf J0(u x) J2(u) k(u) du,
    k(u) = 1 / (u + G(u)) = 1/u + Rh(u),     Rh(u) = -G / (u (u + G))   (no cancellation),

and Z = w1 + int J0(ux) J2(u) Rh(u) du.  Only the 1/u part is subtracted in closed form.  The
earlier split k = 1/u - C/u^2 + Rh2, Rh2 = C^2/(u^2 (u + C)) + (C - G)/((u + G)(u + C)), with the
closed form w2 below for the C/u^2 part (``SUB2_MAX_C``: kept, off by default) made Z the difference
of C w2 ~ C and a remainder of the same size, while Z ~ log(C)/C for a stiff layer: ~2 log10(C)
digits were lost (mu = 1e4-1e5 Pa, C ~ 900-9000, failed rtol 1e-9; so did layers much thinner than
l_s).  Now the only closed-form part is w1 = O(1), and the log-singular curvature at the tip, which
w2 used to carry, comes from the rotated tail, where the leading beat term of J0 H2 (-C/u^2) is
removed from the integrand and added back in closed form (``_beat_lead``: int_U0^inf cos(eps u)/u^3
du with the cosine integral Ci), so that the remainder decays like t^-4 as before.  Losses are now
~log10(C / log C) digits (~1e-13 at C ~ 1e4).

The two Weber-Schafheitlin integrals in closed form (checked against mpmath in tests/test_profile.py):

    w1(x) = int J0(ux) J2(u) / u du   = (1 - x^2)/2 for x < 1, 0 for x >= 1          (the corner)
    w2(x) = int J0(ux) J2(u) / u^2 du = (1/3) 2F1(1/2, -3/2; 1; x^2)
                                      = (2 / 9pi) [2 (2 - m) E(m) - (1 - m) K(m)],  m = x^2   (x <= 1)
                                      = (1/8x) 2F1(1/2, 1/2; 3; 1/x^2)
                                      = (2 / (9 pi x m^2)) [(4m - 2) E(m) + (1 - m)(2 - 3m) K(m)],
                                        m = 1/x^2                                        (x > 1)

(both 4/(9 pi) at x = 1, log-singular curvature; K, E by the AGM with 1 - m formed as (1-x)(1+x), so
they stay accurate as m -> 1; the 2F1 series replaces the elliptic form for m < 1/2, where that form
cancels).  The remainder integral is split at U0:

* [0, U0] on the real axis: composite Gauss-Legendre (32 points), panels graded geometrically from
  min(C, 1/eta)/2 near u = 0, then of fixed length: the longest of PANEL_PERIODS periods of the
  fastest beat (frequency 1 + x_max per class of points) whose Gauss remainder bound meets the
  tolerance (10 periods, ~3.2 nodes per period, at rtol 1e-9).  The nodes do not depend on x, so
  w_j J2(u_j) Rh(u_j) is computed once per class and each point costs one J0(u_j x) per node
  (Neumaier-compensated sum: with ~1e3-1e6 nodes a plain sum loses 1e-12 relative).
* [U0, inf): U0 is where g(eta u) = g_inf to rounding (g - g_inf ~ (eta u)^2 exp(-2 eta u min(1,
  lam^3))), lowered for the bulk of the points while a bound on the neglected g - g_inf stays below
  the tolerance, and >= max(30, 2C).  There Rh = -C / (u (u + C)) is rational, and the integrand is
  Re[J0(ux) H2^(1)(u) Rh(u)] (x <= 1) or Re[H0^(1)(ux) J2(u) Rh(u)] (x > 1): both are analytic and
  decay in Im u > 0, so the ray is rotated to the vertical line u = U0 + i t.  With Hankel's
  expansions the product splits into a fast part ~exp(-(1 + x) t) and a slow (beat) part
  ~exp(-|1 - x| t); each is integrated with Gauss-Legendre after t = L v / (1 - v), L its own decay
  length (the slow part's L is capped at U0, so at the tip, x = 1, where only the algebraic t^-4
  decay is left, the map handles it; minus the leading beat term, see above).  Each part is refined
  on its own, both from 20/24-point rules (``TAIL_FAST_START``, ``TAIL_SLOW_START``).  No
  oscillation, no extrapolation; the exponentials are
  combined analytically, so exp(+t x) exp(-t) never overflows (and the phase exp(i k U0) is taken
  once per point: each node costs one real exp(-k t)).  Points with 3 < U0 x < 20 (near the
  axis) get U0 raised to 20/x so that J0(zx) is either Hankel's expansion or (U0 x <= 3) a short
  power series.

Why this and not the alternatives (measured on the paper's scene, rtol 1e-9)
--------------------------------------------------------------------------
* The finite-thickness part cannot be rotated: K(s) has poles in Re s > 0 near Re(h s) ~ log|h s|
  (zeros of the numerator of g), so only the half-space rational tail goes to the complex line.
* Naive real-axis quadrature to where the s^-3 tail of Rh is below 1e-9 needs u ~ 1e4 (thousands of
  oscillations per point); with the rotation the real axis stops at U0 ~ 15 rho/h (about 670 nodes
  for x <= 3 in the paper's scene) and the tail costs 2 x (24 + 20) smooth evaluations.
* Sidi's mW on Lucas's J J +- Y Y splitting needs Y0, Y1 and an extrapolation whose error is hard to
  bound, and the beat part at x -> 1 has intervals of length pi/|1-x| -> inf; the rotated contour
  has neither problem, and its error is estimated by comparing two Gauss rules.
* Cost (benchmarks/profile_speed.py --compare, 2 cores, quiet machine, interleaved in one run): 2000
  points at rtol 1e-9 in 15.8-16.0 ms (lam = 1) and 17.2-17.4 ms (lam = 1.5), 8-9 us per point
  (96e484f: 22.4-23.9 ms in the same run; 53beb28: 41.5 ms).  At lam = 1.5 (U0 = 441) the real axis
  takes ~8 ms and the tail ~7.7 ms; the rest is Python, node setup and the tip (~1.5 ms).  The 20 ms
  goal is met.
  A second process loads the Numba cache: first profile() 0.5 s (cold cache: 14 s).  Numba's
  cache does not notice edits to bessel.py or kernels.py (only this file's): after changing them,
  touch this file or delete its __pycache__/profile_kernels.*.nb[ic].  What made it
  faster: J0 below 20 by unit-width Taylor pieces (bessel.py, 9 ns instead of 50-200 ns), Hankel
  sums with one complex product per term (3x), one real exp per tail evaluation, the fast tail part
  started at the 20/24-point pair (from 8/12, ~90% of the points went through 8/12, 12/16 and 20/24
  at rtol 1e-9: -25% in total), plain 32-term panel sums compensated across panels (instead of
  Neumaier per node), 1/z and 1/(z + C) in the tail from one real division.  Stiff layers cost more: U0 >= 2C gives ~5e3 real-axis nodes at mu = 1e4
  (~150 ms for 2000 points) and ~4.5e4 at mu = 1e5 (~0.7 s).

Error estimate (per point, absolute, on Z): |I_n - I_{n-4}| for the mapped Gauss rules of the tail
(the n-point value is used, so this over-estimates 10-100 times); the Gauss-Legendre remainder bound
for exp(i sigma t) at the largest panel frequency times the panel envelope of J2 Rh on the real
axis; rounding (compensated sums; 2e-15 times the sum of |terms|); the Bessel-function accuracy
(1e-15 absolute); rounding of u x and of the node positions; 1e-15 times the size of the terms of
the beat closed form (they cancel for large |1 - x| U0); 4e-15 C w2 in the legacy mode; and a bound
on the neglected g - g_inf beyond U0.  Tested against the mpmath table (8 scenes, mu = 1e3-1e5):
deviations <= 7e-11 of max|zeta|, at most 0.3 times the estimate.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .bessel import _A0, _INV_SQRT2, _SQRT_2_PI, X_ASYM, _hankel_sums, _pq_inv, j0, j012, jn_complex
from .kernels import g_scalar

PANEL_PERIODS = (10.0, 8.0, 6.0, 4.0, 3.0)  # real-axis panel lengths tried (periods of the fastest beat)
U_MIN = 30.0  # smallest U0 (keeps |u| >= 30 on the rotated line: Hankel expansions exact to 1e-20)
TAIL_SLOW_START = 2  # index in profile._TAIL_PAIRS of the first pair tried for the slow part
TAIL_FAST_START = 2  # the same for the fast part (from pair 0, ~90% of the points needed 0, 1 and 2)
SUB2_MAX_C = 0.0  # the -C/u^2 closed form w2 is subtracted only for C <= this (legacy mode; see docstring)
_EULER_GAMMA = 0.5772156649015329
_TWO_9PI = 2.0 / (9.0 * math.pi)
_FOUR_9PI = 4.0 / (9.0 * math.pi)


# ---- closed forms ----------------------------------------------------------------------------------
@njit(cache=True)
def ellip_ke(m, m1):
    """Complete elliptic integrals (K(m), E(m)) by the AGM; m1 = 1 - m must be given accurately (> 0)."""
    a = 1.0
    b = math.sqrt(m1)
    pow2 = 0.5
    csum = 0.5 * m  # sum_n 2^(n-1) c_n^2, c_0^2 = m
    for _ in range(60):
        cn = 0.5 * (a - b)
        an = 0.5 * (a + b)
        b = math.sqrt(a * b)
        a = an
        pow2 *= 2.0
        csum += pow2 * cn * cn
        if abs(cn) <= 1e-17 * a:
            break
    k = 0.5 * math.pi / a
    return k, k * (1.0 - csum)


@njit(cache=True)
def w1(x):
    """int_0^inf J0(ux) J2(u) / u du = (1 - x^2)/2 (x < 1), 0 (x >= 1)."""
    if x < 1.0:
        return 0.5 * (1.0 - x) * (1.0 + x)
    return 0.0


@njit(cache=True)
def w2(x):
    """int_0^inf J0(ux) J2(u) / u^2 du (Weber-Schafheitlin, elliptic form; see module docstring)."""
    if x < 1.0:
        m = x * x
        m1 = (1.0 - x) * (1.0 + x)
        k, e = ellip_ke(m, m1)
        return _TWO_9PI * (2.0 * (1.0 + m1) * e - m1 * k)
    if x == 1.0:
        return _FOUR_9PI
    m = 1.0 / (x * x)
    if m < 0.5:  # 2F1(1/2, 1/2; 3; m) by its series
        term = 1.0
        acc = 1.0
        for n in range(200):
            term *= (n + 0.5) * (n + 0.5) / ((n + 3.0) * (n + 1.0)) * m
            acc += term
            if term < 1e-17 * acc:
                break
        return acc / (8.0 * x)
    m1 = (x - 1.0) * (x + 1.0) * m
    k, e = ellip_ke(m, m1)
    return _TWO_9PI / (x * m * m) * ((4.0 * m - 2.0) * e + m1 * (3.0 * m1 - 1.0) * k)


@njit(cache=True)
def w2_tip_slope():
    """d w2 / dx at x = 1 (same from both sides): -2 / (3 pi)."""
    return -2.0 / (3.0 * math.pi)


# ---- the remainder kernel on the real axis ---------------------------------------------------------
@njit(cache=True)
def rhat(u, cc, gfac, eta, lam, half, sub2):
    """Rh(u) = k(u) - 1/u + C/u^2 (sub2) or k(u) - 1/u = -G/(u (u + G)) (stiff mode), u > 0."""
    if not sub2:
        gg = cc if half else gfac * g_scalar(eta * u, lam)
        return -gg / (u * (u + gg))
    base = cc * cc / (u * u * (u + cc))
    if half:
        return base
    gg = gfac * g_scalar(eta * u, lam)
    return base + (cc - gg) / ((u + gg) * (u + cc))


@njit(cache=True)
def _gl_exp_error(sigma, n):
    """Bound on |int_-1^1 exp(i sigma t) dt - GL_n|: 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^3) sigma^(2n)
    (the Gauss-Legendre remainder with |f^(2n)| <= sigma^(2n))."""
    if sigma == 0.0:
        return 0.0
    lg = ((2 * n + 1) * math.log(2.0) + 4.0 * math.lgamma(n + 1.0) - math.log(2.0 * n + 1.0)
          - 3.0 * math.lgamma(2.0 * n + 1.0) + 2.0 * n * math.log(sigma))
    return math.exp(min(lg, 700.0))


@njit(cache=True)
def real_nodes(u0, xmax, cc, gfac, eta, lam, half, sub2, gx, gw, periods):
    """Nodes u_j, weights F_j = w_j J2(u_j) Rh(u_j) on [0, u0]; also the GL error estimate and sums.

    Returns (u, F, egl, sum|F|, sum|F| sqrt(u), sum|F| u, panel mids, panel half-widths); the full-length
    panels all have the half-width lmax/2 exactly (``profile_z`` reuses cos/sin of hw t_k x for them).
    """
    lmax = periods * 2.0 * math.pi / (1.0 + xmax)
    ell = lmax
    if 0.5 * cc < ell:
        ell = 0.5 * cc
    if not half and 0.5 / eta < ell:
        ell = 0.5 / eta
    # breakpoints
    nb = 1
    b = 0.0
    while b < u0:
        width = lmax if b > lmax else (b if b > ell else ell)
        b = b + width
        nb += 1
    bps = np.empty(nb)
    bps[0] = 0.0
    b = 0.0
    i = 1
    while b < u0:
        width = lmax if b > lmax else (b if b > ell else ell)
        b = min(b + width, u0)
        bps[i] = b
        i += 1
    npan = i - 1
    n = gx.size
    u = np.empty(npan * n)
    f = np.empty(npan * n)
    egl = 0.0
    sabs = 0.0
    sabs_u = 0.0
    sabs_uu = 0.0
    mids = np.empty(npan)
    hws = np.empty(npan)
    for p in range(npan):
        a = bps[p]
        bb = bps[p + 1]
        half_w = 0.5 * (bb - a)
        mid = 0.5 * (a + bb)
        if a > lmax and bb < u0:  # a full-length panel: identical half-width
            half_w = 0.5 * lmax
            mid = a + half_w
        mids[p] = mid
        hws[p] = half_w
        amp = 0.0
        for k in range(n):
            uk = mid + half_w * gx[k]
            _, _, jj2 = j012(uk)
            rr = rhat(uk, cc, gfac, eta, lam, half, sub2)
            v = gw[k] * half_w * jj2 * rr
            u[p * n + k] = uk
            f[p * n + k] = v
            sabs += abs(v)
            sabs_u += abs(v) * math.sqrt(uk)
            sabs_uu += abs(v) * uk
            env = abs(rr) * min(0.125 * uk * uk, math.sqrt(2.0 / (math.pi * uk)))  # |J2(u)| bound
            if env > amp:
                amp = env
        sigma = (1.0 + xmax) * half_w
        egl += half_w * amp * 2.0 * _gl_exp_error(sigma, n)
    return u[: npan * n], f[: npan * n], egl, sabs, sabs_u, sabs_uu, mids, hws


# ---- the rotated tail ------------------------------------------------------------------------------
@njit(cache=True)
def cos_integral(a):
    """Cosine integral Ci(a), a > 0: the power series for a <= 2, else -Re E1(i a) by its continued
    fraction (modified Lentz, as in Numerical Recipes' cisi); ~1e-16 absolute."""
    if a > 2.0:
        b = complex(1.0, a)
        c = 1e300 + 0j
        d = 1.0 / b
        h = d
        for i in range(2, 200):
            aa = -float((i - 1) * (i - 1))
            b += 2.0
            d = 1.0 / (aa * d + b)
            c = b + aa / c
            de = c * d
            h *= de
            if abs(de.real - 1.0) + abs(de.imag) < 1e-16:
                break
        h = complex(math.cos(a), -math.sin(a)) * h
        return -h.real
    term = 1.0
    acc = 0.0
    a2 = a * a
    for k in range(1, 60):
        term *= -a2 / ((2.0 * k - 1.0) * (2.0 * k))
        d = term / (2.0 * k)
        acc += d
        if abs(d) < 1e-18 * (1.0 + abs(acc)):
            break
    return _EULER_GAMMA + math.log(a) + acc


@njit(cache=True)
def _beat_lead(eps, u0, cc, x):
    """(C / (pi sqrt x)) int_U0^inf cos(eps u) / u^3 du, the leading beat term removed in ``_part``:
    cos(a) / (2 U0^2) - eps sin(a) / (2 U0) + eps^2 Ci(a) / 2, a = eps U0 (closed form).

    Returns (value, rounding bound): the three terms cancel for large a (the value is ~ 1/(eps U0^3)),
    so the bound is 1e-15 times the sum of their sizes (still ~1e-16 a / C of Z, negligible)."""
    s = 0.5 / (u0 * u0)
    size = s
    if eps > 0.0:
        a = eps * u0
        t1 = math.cos(a) * s
        t2 = 0.5 * eps * math.sin(a) / u0
        t3 = 0.5 * eps * eps * cos_integral(a)
        s = t1 - t2 + t3
        size = abs(t1) + abs(t2) + abs(t3)
    fac = cc / (math.pi * math.sqrt(x))
    return fac * s, 1e-15 * fac * size


@njit(cache=True)
def _part(t, x, u0, cc, form, which, deriv, sub2, ph0=1.0 + 0.0j, ipsx=-1.0):
    """One exponential part of the tail integrand at z = u0 + i t (real part of i P Rh_inf).

    which 0: the fast part ~exp(i (1 + x) z); 1: the slow (beat) part ~exp(i (1 - x) z) or
    exp(i (x - 1) z); 2: the whole product (form 0 with |z x| < X_ASYM, where J0(zx) is not split).
    ph0 (``_part_phase``): the t-independent factor of that exponential, so that each node costs one
    real exp instead of a complex one; ipsx = 1 / (pi sqrt(x)) (computed here if < 0).
    """
    na = 1 if deriv else 0
    z = u0 + 1j * t
    # 1/z and 1/(z + C) from one real division: w = z (z + C), 1/w = conj(w) / |w|^2 (|z| >= 30)
    zc = z + cc
    w = z * zc
    iw = w.conjugate() * (1.0 / (w.real * w.real + w.imag * w.imag))
    iz = zc * iw
    rinf = cc * cc * iz * iw if sub2 else -cc * iw
    zx = z * x
    if which == 2:
        s1b, _ = _hankel_sums(2, z)
        p = jn_complex(na, zx) * np.sqrt(2.0 / (math.pi * z)) * np.exp(1j * (z - 1.25 * math.pi)) * s1b
    else:
        s1a, s2a = _hankel_sums(na, zx)
        s1b, s2b = _hankel_sums(2, z)
        if ipsx < 0.0:
            ipsx = (1.0 / math.pi) / math.sqrt(x)
        pref = ipsx * iz
        if which == 0:  # exp(i (pa + pb)), pa = z x - (na/2 + 1/4) pi, pb = z - 5 pi / 4
            p = pref * s1b * s1a * (ph0 * math.exp(-(1.0 + x) * t))
        else:
            # exp(i (pb - pa)) (form 0) = exp(i (pa - pb)) (form 1) = -e (na = 0), -i e (form 0, na = 1),
            # i e (form 1, na = 1), with e = exp(i |1 - x| z)
            e = ph0 * math.exp(-abs(1.0 - x) * t)
            ph = -e if na == 0 else (-1j * e if form == 0 else 1j * e)
            p = pref * (s1b * s2a if form == 0 else s1a * s2b) * ph
            if not sub2 and not deriv:
                # minus the leading beat term i C e / (pi sqrt(x) z^3), added back by _beat_lead:
                # i (p rinf - C e / (pi sqrt(x) z^3))
                return (1j * (p * rinf - (cc * ipsx) * e * (iz * iz * iz))).real
    if deriv:
        p = -z * p
    return (1j * p * rinf).real


@njit(cache=True)
def _part_phase(x, u0, which, deriv):
    """exp(i (1 + x) u0 - i (na/2 + 3/2) pi) (which 0) or exp(i |1 - x| u0) (which 1): the phase of the
    part's exponential at t = 0 (times exp(-(1 + x) t) or exp(-|1 - x| t) at z = u0 + i t)."""
    na = 1 if deriv else 0
    if which == 0:
        a = (1.0 + x) * u0 - (0.5 * na + 1.5) * math.pi
    else:
        a = abs(1.0 - x) * u0
    return complex(math.cos(a), math.sin(a))


@njit(cache=True)
def _mapped(ell, x, u0, cc, form, which, deriv, sub2, gx, gw):
    """int_0^inf part(t) dt with t = ell v / (1 - v), Gauss-Legendre in v on [0, 1]."""
    acc = 0.0
    ph0 = _part_phase(x, u0, which, deriv)
    ipsx = (1.0 / math.pi) / math.sqrt(x) if x > 0.0 else 0.0
    for k in range(gx.size):
        v = 0.5 * (1.0 + gx[k])
        om = 1.0 - v
        acc += gw[k] * _part(ell * v / om, x, u0, cc, form, which, deriv, sub2, ph0, ipsx) * ell / (om * om)
    return 0.5 * acc


@njit(cache=True)
def _adaptive_part(ell, x, u0, cc, form, which, deriv, sub2, rx, rw, rn, k0, tol):
    """One part on pairs k = k0, k0 + 1, ... (rules 2k + 1, 2k: (n, n - 4) points) until
    |I_n - I_(n-4)| <= tol; (I_n, |I_n - I_(n-4)|) of the last pair tried."""
    val = 0.0
    err = 0.0
    for k in range(k0, rn.size // 2):
        im = 2 * k + 1
        ic = 2 * k
        v1 = _mapped(ell, x, u0, cc, form, which, deriv, sub2, rx[im, :rn[im]], rw[im, :rn[im]])
        v2 = _mapped(ell, x, u0, cc, form, which, deriv, sub2, rx[ic, :rn[ic]], rw[ic, :rn[ic]])
        val = v1
        err = abs(v1 - v2)
        if err <= tol:
            break
    return val, err


@njit(cache=True)
def tail_adaptive(x, u0, cc, deriv, form, rx, rw, rn, tol, sub2):
    """Tail on the rotated line, each exponential part on its own mapped Gauss rule; (value, error).

    Each part is refined on its own (``_adaptive_part``) to half of tol: the fast part from
    TAIL_FAST_START, the slow part and the unsplit product from TAIL_SLOW_START.  The n-point values
    are returned with the differences as their error (an
    over-estimate: measured errors are 10-100 times smaller).
    """
    if form == 0 and u0 * x < X_ASYM:
        return _adaptive_part(1.0 / (1.0 - x), x, u0, cc, form, 2, deriv, sub2, rx, rw, rn,
                              TAIL_SLOW_START, tol)
    rs = abs(1.0 - x)
    ell_s = u0 if rs * u0 < 1.0 else 1.0 / rs
    ell_f = 1.0 / (1.0 + x)
    fv, fe = _adaptive_part(ell_f, x, u0, cc, form, 0, deriv, sub2, rx, rw, rn, TAIL_FAST_START, 0.5 * tol)
    sv, se = _adaptive_part(ell_s, x, u0, cc, form, 1, deriv, sub2, rx, rw, rn, TAIL_SLOW_START, 0.5 * tol)
    val = fv + sv
    err = fe + se
    if not sub2 and not deriv:
        bl, be = _beat_lead(rs, u0, cc, x)
        val += bl
        err += be
    return val, err


# ---- the profile -----------------------------------------------------------------------------------
@njit(cache=True)
def _node_factors(u, f):
    """1/u_j and F_j sqrt(2/pi) / sqrt(2 u_j) (Hankel's form of F_j J0(u_j x) without the x parts)."""
    iu = np.empty(u.size)
    fs = np.empty(u.size)
    for j in range(u.size):
        iu[j] = 1.0 / u[j]
        fs[j] = f[j] * (_SQRT_2_PI * _INV_SQRT2) / math.sqrt(u[j])
    return iu, fs


@njit(cache=True)
def _point(xi, u, f, iu, fs, mids, hws, hw_u, gx, egl, fabs, fabs_u, fabs_uu, u0, cc, etrunc, rx, rw, rn,
           tol, sub2):
    """(Z(xi), error estimate) for one point; see ``profile_z``."""
    npan = mids.size
    ng = gx.size
    ck = np.empty(ng)
    sk = np.empty(ng)
    for k in range(ng):
        ck[k] = math.cos(hw_u * gx[k] * xi)
        sk[k] = math.sin(hw_u * gx[k] * xi)
    s = 0.0
    comp = 0.0  # Neumaier compensated sum of the panel sums: rounding independent of the panel count
    sa = 0.0
    ixi = 1.0 / xi if xi > 0.0 else 0.0
    sxi = math.sqrt(ixi)
    for p in range(npan):
        mid = mids[p]
        base = p * ng
        fast = hws[p] == hw_u and (mid - hw_u) * xi >= X_ASYM
        sp = 0.0  # plain sum over the panel's ng nodes (rounding <= (ng - 1) eps sum|terms|)
        if fast:
            cm = math.cos(mid * xi)
            sm = math.sin(mid * xi)
            for k in range(ng):
                j = base + k
                ca = cm * ck[k] - sm * sk[k]
                sn = sm * ck[k] + cm * sk[k]
                pp, qq = _pq_inv(_A0, iu[j] * ixi)
                v = (fs[j] * sxi) * (pp * (ca + sn) - qq * (sn - ca))
                sp += v
                sa += abs(v)
        else:
            for k in range(ng):
                j = base + k
                v = f[j] * j0(u[j] * xi)
                sp += v
                sa += abs(v)
        t = s + sp
        if abs(s) >= abs(sp):
            comp += (s - t) + sp
        else:
            comp += (sp - t) + s
        s = t
    s += comp
    form = 0 if xi <= 1.0 else 1
    tv, te = tail_adaptive(xi, u0, cc, False, form, rx, rw, rn, tol, sub2)
    a1 = w1(xi)
    a2 = cc * w2(xi) if sub2 else 0.0
    # rounding and function accuracy: plain panel sums ((ng - 1) eps sum|v|) compensated across
    # panels, J0 ~1e-15 absolute, w2 from the AGM ~3e-15
    # relative (times C: the cancellation between -C w2 and the remainder is where the digits go),
    # rounding of u x in J0 (~2e-16 sqrt(u x) |F|) and of the node positions (~2e-16 u |F|)
    rnd = ((2e-15 + (ng - 1) * 1.2e-16) * sa + 4e-16 * abs(tv) + 1e-16 * abs(a1) + 4e-15 * abs(a2) + 1e-15 * fabs
           + 2e-16 * (math.sqrt(xi) * fabs_u + fabs_uu))
    return a1 - a2 + s + tv, te + egl + rnd + etrunc


@njit(cache=True)
def _max_hw(hws):
    m = 0.0
    for p in range(hws.size):
        if hws[p] > m:
            m = hws[p]
    return m


@njit(cache=True, parallel=True)
def profile_z(x, u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, u0, cc, etrunc, rx, rw, rn, tol, sub2,
              out_z, out_err):
    """Z(x_i) and its absolute error estimate for every x_i (nodes u, f, panels from ``real_nodes``).

    On full-length panels with (mid - hw) x >= X_ASYM, J0(u x) is Hankel's expansion with
    cos(u x) = cos(mid x) cos(hw t_k x) - sin(mid x) sin(hw t_k x): the second factors are computed
    once per point, so each node costs no trigonometric call.  Parallel over the points.
    """
    hw_u = _max_hw(hws)
    iu, fs = _node_factors(u, f)
    for i in prange(x.size):
        out_z[i], out_err[i] = _point(x[i], u, f, iu, fs, mids, hws, hw_u, gx, egl, fabs, fabs_u, fabs_uu, u0, cc,
                                      etrunc, rx, rw, rn, tol, sub2)


@njit(cache=True)
def profile_z_serial(x, u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, u0, cc, etrunc, rx, rw, rn, tol,
                     sub2, out_z, out_err):
    """``profile_z`` in one thread (a handful of points: waking the thread pool costs more)."""
    hw_u = _max_hw(hws)
    iu, fs = _node_factors(u, f)
    for i in range(x.size):
        out_z[i], out_err[i] = _point(x[i], u, f, iu, fs, mids, hws, hw_u, gx, egl, fabs, fabs_u, fabs_uu, u0, cc,
                                      etrunc, rx, rw, rn, tol, sub2)


@njit(cache=True)
def tip_slopes_z(u, f, egl_d, u0, cc, rx, rw, rn, sub2):
    """dZ/dx at x = 1- and 1+ (w1' = -1 | 0, w2' = -2/(3 pi), remainder derivative from both tail forms).

    Returns (inner, outer, err_inner, err_outer).
    """
    s = 0.0
    sa = 0.0
    for j in range(u.size):
        _, jj1, _ = j012(u[j])
        v = -f[j] * u[j] * jj1
        s += v
        sa += abs(v)
    t_in, e_in = tail_adaptive(1.0, u0, cc, True, 0, rx, rw, rn, 0.0, sub2)
    t_out, e_out = tail_adaptive(1.0, u0, cc, True, 1, rx, rw, rn, 0.0, sub2)
    d2 = cc * w2_tip_slope() if sub2 else 0.0
    rnd = 4e-16 * (sa + abs(d2) + 1.0) + 1e-15 * sa
    return -1.0 - d2 + s + t_in, -d2 + s + t_out, e_in + egl_d + rnd, e_out + egl_d + rnd


