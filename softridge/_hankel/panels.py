"""Real-axis part [0, U0] of eq. (solution)'s remainder integral (Numba): nodes, weights
F_j = w_j J2(u_j) Rh(u_j) and the Gauss-Legendre remainder bound (package docstring)."""

from __future__ import annotations

import math

import numpy as np
from .._jit import njit

from ..kernels import g_scalar
from .bessel import X_ASYM, j012, j2_phase

PANEL_PERIODS = (10.0, 8.0, 6.0, 4.0, 3.0)  # real-axis panel lengths tried (periods of the fastest beat)


@njit(cache=True)
def rhat(u, cc, gfac, eta, lam, half, full=False):
    """Rh(u) = k(u) - 1/u = -G/(u (u + G)), or (``full``) k(u) = 1/(u + G), u > 0 (G = C on the
    half-space)."""
    gg = cc if half else gfac * g_scalar(eta * u, lam)
    if full:
        return 1.0 / (u + gg)
    return -gg / (u * (u + gg))


@njit(cache=True)
def gl_exp_error(sigma, n):
    """Bound on |int_-1^1 exp(i sigma t) dt - GL_n|: 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^3) sigma^(2n)
    (the Gauss-Legendre remainder with |f^(2n)| <= sigma^(2n))."""
    if sigma == 0.0:
        return 0.0
    lg = ((2 * n + 1) * math.log(2.0) + 4.0 * math.lgamma(n + 1.0) - math.log(2.0 * n + 1.0)
          - 3.0 * math.lgamma(2.0 * n + 1.0) + 2.0 * n * math.log(sigma))
    return math.exp(min(lg, 700.0))


@njit(cache=True)
def _width(b, lmax, ell):
    """Next panel width from b: geometric (b, at least ell) up to exactly lmax, then lmax."""
    if b >= lmax:
        return lmax
    w = b if b > ell else ell
    if b + w > lmax:
        w = lmax - b
    return w


@njit(cache=True)
def real_nodes(u0, xmax, cc, gfac, eta, lam, half, gx, gw, periods, full=False, ell0=math.inf):
    """Nodes u_j, weights F_j = w_j J2(u_j) Rh(u_j) (or w_j J2(u_j) k(u_j), ``full``) on [0, u0]; also
    the GL error estimate and sums.

    Near u = 0 the panels are graded geometrically from the smallest of lmax, C/2, 1/(2 eta max(1, lam^3))
    and ell0
    (``problem.Problem``: half of |u| at the poles u_c exp(+-i pi/4) of k = 1/(u + G) with the thin-layer
    G ~ u^-3; for a strongly stretched layer u_c << 1/eta, and exp(2 |Im u|) of J0 J2 there amplifies
    the Gauss error of a long panel near the pole).

    Beyond X_ASYM, J2's phase is formed from cos/sin of the panel mid (an exact double) and of hw t_k,
    so the rounding of u_j = mid + hw t_k does not enter it (only the smooth amplitude and kernel).

    Returns (u, F, egl, sum |F|, (sum F^2 u)^(1/2), (sum F^2 e^2)^(1/2) with e = u below X_ASYM and
    1 + hw beyond, panel mids, panel
    half-widths) (they scale the rounding errors estimated in ``points._point``); the
    full-length
    panels all have the half-width lmax/2 exactly (``points.profile_z`` reuses cos/sin of hw t_k x for
    them).
    """
    lmax = periods * 2.0 * math.pi / (1.0 + xmax)
    # lmax with 24 significant bits and the full-length panels on multiples of it: their edges m lmax
    # and mids m lmax + lmax/2 are exact (contiguous panels: no gap or overlap of ~eps u between them)
    e = math.frexp(lmax)[1]
    lmax = math.ldexp(math.floor(math.ldexp(lmax, 24 - e)), e - 24)
    ell = lmax
    if 0.5 * cc < ell:
        ell = 0.5 * cc
    # poles of k near u = 0 at Im u ~ m pi / ((1 + lam^3) eta) (zeros of the numerator of g): 1/eta is the
    # scale for lam <= 1, 1/(lam^3 eta) for a stretched layer
    c3 = max(1.0, lam * lam * lam)
    if not half and 0.5 / (eta * c3) < ell:
        ell = 0.5 / (eta * c3)
    if ell0 < ell:
        ell = ell0
    # breakpoints
    nb = 1
    b = 0.0
    while b < u0:
        b = b + _width(b, lmax, ell)
        nb += 1
    bps = np.empty(nb)
    bps[0] = 0.0
    b = 0.0
    i = 1
    while b < u0:
        b = min(b + _width(b, lmax, ell), u0)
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
        if a >= lmax and bb < u0:  # a full-length panel: identical half-width, exact mid
            half_w = 0.5 * lmax
            mid = a + half_w
        mids[p] = mid
        hws[p] = half_w
        amp = 0.0
        split = mid - half_w >= X_ASYM  # J2's phase from cos/sin of mid and of half_w t_k: no rounding of u
        if split:
            cm = math.cos(mid)
            sm = math.sin(mid)
        for k in range(n):
            tk = half_w * gx[k]
            uk = mid + tk
            if split:
                ct = math.cos(tk)
                st = math.sin(tk)
                jj2 = j2_phase(uk, cm * ct - sm * st, sm * ct + cm * st)
                ek = 1.0 + half_w  # phase error ~eps (1 + |t|) instead of eps u
            else:
                _, _, jj2 = j012(uk)
                ek = uk
            rr = rhat(uk, cc, gfac, eta, lam, half, full)
            v = gw[k] * half_w * jj2 * rr
            u[p * n + k] = uk
            f[p * n + k] = v
            sabs += abs(v)
            sabs_u += v * v * uk
            sabs_uu += (v * ek) * (v * ek)
            env = abs(rr) * min(0.125 * uk * uk, math.sqrt(2.0 / (math.pi * uk)))  # |J2(u)| bound
            if env > amp:
                amp = env
        sigma = (1.0 + xmax) * half_w
        egl += half_w * amp * 2.0 * gl_exp_error(sigma, n)
    return u[: npan * n], f[: npan * n], egl, sabs, math.sqrt(sabs_u), math.sqrt(sabs_uu), mids, hws
