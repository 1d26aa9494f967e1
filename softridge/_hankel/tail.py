"""The rotated tail [U0, inf) of eq. (solution)'s remainder integral (Numba): on u = U0 + i t the
half-space integrand splits into a fast and a slow (beat) exponential part, each on a mapped
Gauss-Legendre rule refined on its own (package docstring)."""

from __future__ import annotations

import math

import numpy as np
from .._jit import njit

from .bessel import X_ASYM, _hankel_sums, jn_complex
from .closed_form import beat_beta, beat_lead, beat_lead_full

U_MIN = 30.0  # smallest U0 (keeps |u| >= 30 on the rotated line: Hankel expansions exact to 1e-20)
# (check, main) Gauss-Legendre sizes of the mapped tail rules, tried in order until they agree; the
# check rule has half the points of the main one, so that its error dominates their difference
TAIL_PAIRS = ((12, 24), (16, 32), (24, 48), (32, 64), (48, 96))
# decay lengths of the map t = L v / (1 - v): L = FAST_SCALE / (1 + x) for the fast part and
# min(U0, SLOW_SCALE / |1 - x|) for the slow part (several decay lengths per unit of v keep the
# essential singularity of exp(-t / L) at v = 1 weak and the poles of Rh_inf far from [0, 1])
FAST_SCALE = 3.0
SLOW_SCALE = 8.0


@njit(cache=True)
def hankel_product(z, x, t, form, which, na, ph0, pref):
    """(p, e): one part of J_na(z x) H2^(1)(z) (form 0) or H_na^(1)(z x) J2(z) (form 1) at z = u0 + i t, without
    the kernel.  which 0: the fast part ~exp(i (1 + x) z); 1, 3: the slow (beat) part, e = ph0 exp(-|1 - x| t)
    its exponential; 2: the whole product J_na(zx) H2^(1)(z) (form 0 with |z x| < X_ASYM; 0 where it
    underflows).  pref = 1 / (pi sqrt(x) z); ph0 as in :func:`_part`."""
    e = 0j
    if which == 2:
        if (1.0 - x) * t > 700.0:  # |integrand| ~ exp(-(1 - x) t) underflows (and J0(zx) would overflow)
            return 0j, e
        s1b, _ = _hankel_sums(2, z)
        return jn_complex(na, z * x) * np.sqrt(2.0 / (math.pi * z)) * np.exp(1j * (z - 1.25 * math.pi)) * s1b, e
    s1a, s2a = _hankel_sums(na, z * x)
    s1b, s2b = _hankel_sums(2, z)
    if which == 0:  # exp(i (pa + pb)), pa = z x - (na/2 + 1/4) pi, pb = z - 5 pi / 4
        return pref * s1b * s1a * (ph0 * math.exp(-(1.0 + x) * t)), e
    # exp(i (pb - pa)) (form 0) = exp(i (pa - pb)) (form 1) = -e (na = 0), -i e (form 0, na = 1),
    # i e (form 1, na = 1), with e = exp(i |1 - x| z)
    e = ph0 * math.exp(-abs(1.0 - x) * t)
    ph = -e if na == 0 else (-1j * e if form == 0 else 1j * e)
    return pref * (s1b * s2a if form == 0 else s1a * s2b) * ph, e


@njit(cache=True)
def _part(t, x, u0, cc, form, which, deriv, full, ph0=1.0 + 0.0j, ipsx=-1.0):
    """One exponential part of the tail integrand at z = u0 + i t (real part of i P K), K the half-space
    remainder Rh_inf = -C/(z (z + C)) or (``full``) the whole half-space kernel 1/(z + C).

    which 0: the fast part ~exp(i (1 + x) z); 1: the slow (beat) part ~exp(i (1 - x) z) or
    exp(i (x - 1) z) minus its leading term (added back by ``beat_lead``); 3: the slow part as it is
    (when it decays within U0); 2: the whole product (form 0 with |z x| < X_ASYM, where J0(zx) is not split).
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
    rinf = z * iw if full else -cc * iw
    if which != 2 and ipsx < 0.0:
        ipsx = (1.0 / math.pi) / math.sqrt(x)
    p, e = hankel_product(z, x, t, form, which, na, ph0, ipsx * iz)
    if which == 1 and not deriv:
        if full:
            # minus the leading beat terms -e (1/z^2 + (i beta - C)/z^3) / (pi sqrt x) of
            # p / (z + C), added back by beat_lead_full
            beta = beat_beta(x, form)
            return (1j * (p * rinf + ipsx * e * (iz * iz) * (1.0 + (1j * beta - cc) * iz))).real
        # minus the leading beat term i C e / (pi sqrt(x) z^3), added back by beat_lead:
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
def _mapped(ell, x, u0, cc, form, which, deriv, full, gx, gw):
    """int_0^inf part(t) dt with t = ell v / (1 - v), Gauss-Legendre in v on [0, 1]."""
    acc = 0.0
    ph0 = _part_phase(x, u0, which, deriv)
    ipsx = (1.0 / math.pi) / math.sqrt(x) if x > 0.0 else 0.0
    for k in range(gx.size):
        v = 0.5 * (1.0 + gx[k])
        om = 1.0 - v
        acc += gw[k] * _part(ell * v / om, x, u0, cc, form, which, deriv, full, ph0, ipsx) * ell / (om * om)
    return 0.5 * acc


@njit(cache=True)
def _adaptive_part(ell, x, u0, cc, form, which, deriv, full, rx, rw, rn, tol):
    """One part on the pairs k = 0, 1, ... (rules 2k + 1, 2k: n and n/2 points) until
    |I_n - I_(n/2)| <= tol; (I_n, |I_n - I_(n/2)|) of the last pair tried (a check rule that was the
    main rule of an earlier pair is not evaluated again)."""
    val = 0.0
    err = 0.0
    n_prev = np.zeros(2, dtype=np.int64)  # sizes and values of the last two main rules
    v_prev = np.zeros(2)
    for k in range(rn.size // 2):
        im = 2 * k + 1
        ic = 2 * k
        v1 = _mapped(ell, x, u0, cc, form, which, deriv, full, rx[im, :rn[im]], rw[im, :rn[im]])
        if rn[ic] == n_prev[0]:
            v2 = v_prev[0]
        elif rn[ic] == n_prev[1]:
            v2 = v_prev[1]
        else:
            v2 = _mapped(ell, x, u0, cc, form, which, deriv, full, rx[ic, :rn[ic]], rw[ic, :rn[ic]])
        n_prev[0] = n_prev[1]
        v_prev[0] = v_prev[1]
        n_prev[1] = rn[im]
        v_prev[1] = v1
        val = v1
        err = abs(v1 - v2)
        if err <= tol:
            break
    return val, err


LOG_PANELS_MAX = 160  # panels of unit length in s = log(1 + t/U0) at most (t up to U0 e^160)


@njit(cache=True)
def _log_slow(x, u0, cc, form, deriv, rx, rw, rn, tol):
    """The slow part (as it is) of the full kernel's tail in s = log(1 + t / U0): (value, error).

    For C > U0/2 the slow integrand p / (z + C) has two scales, |z| ~ U0 and |z| ~ C, which no single
    map t = L v/(1 - v) resolves; in s both poles (z = 0: s = log(1 + i) and z = -C: Im s -> pi/2) lie
    at distance >= pi/4 from the real axis, and the integrand, ~ exp(-|1 - x| t) / (t (t + C)) times
    dt/ds = t + U0, is flat up to t ~ C and then decays like exp(-s).  Unit panels in s, Gauss-Legendre
    with 32 points and the 16-point check rule (|I_32 - I_16| per panel is the error); the panels stop
    where a bound on the rest, 1.2 (1 / (pi sqrt x)) B exp(-|1-x| t_S) / t_S with B = 1 (value) or
    2 U0 + C + 4 (derivative: the real part of p / (z + C) times z), is below tol/4, or 1e-17 of the
    value at tol = 0; that bound is added to the error (|Hankel sums| <= 1.2 for |z| >= U_MIN)."""
    i16 = 0
    i32 = 0
    for k in range(rn.size):
        if rn[k] == 16:
            i16 = k
        elif rn[k] == 32:
            i32 = k
    ph0 = _part_phase(x, u0, 1, deriv)
    ipsx = (1.0 / math.pi) / math.sqrt(x)
    eps = abs(1.0 - x)
    big = (2.0 * u0 + cc + 4.0) if deriv else 1.0
    s_min = math.log1p(cc / u0) + 1.0
    acc = 0.0
    err = 0.0
    rest = 0.0
    for p in range(LOG_PANELS_MAX):
        a = float(p)
        v1 = 0.0
        v2 = 0.0
        for which_rule in range(2):
            ir = i32 if which_rule == 0 else i16
            n = rn[ir]
            sub = 0.0
            for k in range(n):
                sk = a + 0.5 * (1.0 + rx[ir, k])
                es = math.exp(sk)
                t = u0 * (es - 1.0)
                sub += rw[ir, k] * _part(t, x, u0, cc, form, 3, deriv, True, ph0, ipsx) * (u0 * es)
            if which_rule == 0:
                v1 = 0.5 * sub
            else:
                v2 = 0.5 * sub
        acc += v1
        err += abs(v1 - v2)
        t_end = u0 * math.expm1(a + 1.0)
        rest = 1.2 * ipsx * big * math.exp(-min(eps * t_end, 700.0)) / t_end
        target = 0.25 * tol if tol > 0.0 else 1e-17 * abs(acc)
        if a + 1.0 >= s_min and rest <= target:
            break
    return acc, err + rest


@njit(cache=True)
def tail_adaptive(x, u0, cc, deriv, form, rx, rw, rn, tol, full=False):
    """Tail on the rotated line, each exponential part on its own mapped Gauss rule; (value, error).

    ``full``: the integrand has the whole half-space kernel 1/(z + C) (the real axis carries k, not
    its remainder Rh); then a slow part that decays within U0 with C > U0/2 is integrated in
    s = log(1 + t/U0) (``_log_slow``), and otherwise its leading terms are removed and added back by
    ``closed_form.beat_lead_full``.

    Each part is refined on its own (``_adaptive_part``) to half of tol.  The n-point values are
    returned with the differences |I_n - I_(n/2)| as their error: for the analytic integrands here the
    n-point error is far below the n/2-point one (squared in relative terms when converging
    geometrically), so the difference bounds the n-point error.
    """
    if form == 0 and u0 * x < X_ASYM:
        return _adaptive_part(SLOW_SCALE / (1.0 - x), x, u0, cc, form, 2, deriv, full, rx, rw, rn, tol)
    fv, fe = _adaptive_part(FAST_SCALE / (1.0 + x), x, u0, cc, form, 0, deriv, full, rx, rw, rn, 0.5 * tol)
    sv, se = slow_tail(x, u0, cc, deriv, form, rx, rw, rn, 0.5 * tol, full)
    return fv + sv, fe + se


@njit(cache=True)
def slow_tail(x, u0, cc, deriv, form, rx, rw, rn, tol, full=False):
    """The slow (beat) part of the tail on u0 + i t alone, to tol: (value, error) (``tail_adaptive``; also
    the end of the near-tip slow part of a thin layer, ``softridge._hankel.thin``)."""
    rs = abs(1.0 - x)
    # the slow part decays like exp(-rs t) within U0 (no subtraction: the closed form of the leading
    # term cancels for large rs U0), or algebraically (minus the leading term, added back in closed form)
    near = rs * u0 < SLOW_SCALE
    ell_s = u0 if near else SLOW_SCALE / rs
    if full and near and cc > 0.5 * u0:
        return _log_slow(x, u0, cc, form, deriv, rx, rw, rn, tol)
    sv, se = _adaptive_part(ell_s, x, u0, cc, form, 1 if near else 3, deriv, full, rx, rw, rn, tol)
    if near and not deriv:
        if full:
            bl, be = beat_lead_full(rs, u0, cc, x, beat_beta(x, form))
        else:
            bl, be = beat_lead(rs, u0, cc, x)
        sv += bl
        se += be
    return sv, se
