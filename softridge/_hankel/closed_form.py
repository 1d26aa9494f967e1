"""Closed-form pieces of eq. (solution)'s quadrature (Numba): the Weber-Schafheitlin integral w1 and the
leading beat terms of the rotated tail with the cosine and sine integrals."""

from __future__ import annotations

import math

from .._jit import njit

_EULER_GAMMA = 0.5772156649015329


@njit(cache=True)
def w1(x):
    """int_0^inf J0(ux) J2(u) / u du = (1 - x^2)/2 (x < 1), 0 (x >= 1) (Weber-Schafheitlin)."""
    if x < 1.0:
        return 0.5 * (1.0 - x) * (1.0 + x)
    return 0.0


@njit(cache=True)
def cos_integral(a):
    """Cosine integral Ci(a), a > 0 (``sin_cos_integral``)."""
    return sin_cos_integral(a)[0]


@njit(cache=True)
def sin_cos_integral(a):
    """(Ci(a), Si(a)), a > 0: the power series for a <= 2, else E1(i a) = -Ci(a) + i (Si(a) - pi/2) by
    its continued fraction (modified Lentz, as in Numerical Recipes' cisi); ~1e-16 absolute."""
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
        return -h.real, 0.5 * math.pi + h.imag
    term = 1.0  # (-1)^k a^(2k) / (2k)!
    acc = 0.0
    tsi = a  # (-1)^k a^(2k+1) / (2k+1)!
    si = a
    a2 = a * a
    for k in range(1, 60):
        term *= -a2 / ((2.0 * k - 1.0) * (2.0 * k))
        d = term / (2.0 * k)
        acc += d
        tsi *= -a2 / ((2.0 * k) * (2.0 * k + 1.0))
        ds = tsi / (2.0 * k + 1.0)
        si += ds
        if abs(d) < 1e-18 * (1.0 + abs(acc)) and abs(ds) < 1e-18 * abs(si):
            break
    return _EULER_GAMMA + math.log(a) + acc, si


@njit(cache=True)
def beat_lead(eps, u0, cc, x):
    """(C / (pi sqrt x)) int_U0^inf cos(eps u) / u^3 du, the leading beat term removed in ``tail._part``:
    cos(a) / (2 U0^2) - eps sin(a) / (2 U0) + eps^2 Ci(a) / 2, a = eps U0 (closed form).

    Returns (value, rounding bound): the three terms cancel for large a (the value is ~ 1/(eps U0^3)),
    so the bound is 1e-15 times the sum of their sizes."""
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
def beat_beta(x, form):
    """beta of the slow part's Hankel-sum product 1 + i beta / z + O(z^-2): a_1(2) - a_1(0)/x =
    15/8 + 1/(8x) with a_1(nu) = (4 nu^2 - 1)/8 (form 0: H0^(2)(zx) H2^(1)(z)), its negative (form 1:
    H0^(1)(zx) H2^(2)(z))."""
    b = 1.875 + 0.125 / x
    return b if form == 0 else -b


@njit(cache=True)
def beat_lead_full(eps, u0, cc, x, beta):
    """-(1 / (pi sqrt x)) Re int_U0^inf exp(i eps u) (1/u^2 + (i beta - C)/u^3) du, the leading beat
    terms of the full kernel 1/(u + C) removed in ``tail._part``, in closed form with a = eps U0:

        int cos(eps u)/u^2 = cos(a)/U0 - eps (pi/2 - Si(a)),
        int sin(eps u)/u^3 = sin(a)/(2 U0^2) + (eps/2) int cos(eps u)/u^2,
        int cos(eps u)/u^3 = cos(a)/(2 U0^2) - eps sin(a)/(2 U0) + eps^2 Ci(a)/2.

    Returns (value, rounding bound): 1e-15 times the sum of the sizes of the terms (they cancel for
    large a; used for a < 8)."""
    if eps > 0.0:
        a = eps * u0
        ci, si = sin_cos_integral(a)
        ca = math.cos(a)
        sa = math.sin(a)
        r2a = ca / u0
        r2b = eps * (0.5 * math.pi - si)
        i2 = r2a - r2b
        size2 = abs(r2a) + abs(r2b)
        s3a = 0.5 * sa / (u0 * u0)
        i3s = s3a + 0.5 * eps * i2
        size3s = abs(s3a) + 0.5 * eps * size2
        t1 = 0.5 * ca / (u0 * u0)
        t2 = 0.5 * eps * sa / u0
        t3 = 0.5 * eps * eps * ci
        i3c = t1 - t2 + t3
        size3c = abs(t1) + abs(t2) + abs(t3)
    else:
        i2 = 1.0 / u0
        size2 = i2
        i3s = 0.0
        size3s = 0.0
        i3c = 0.5 / (u0 * u0)
        size3c = i3c
    fac = 1.0 / (math.pi * math.sqrt(x))
    val = -fac * (i2 - beta * i3s - cc * i3c)
    size = fac * (size2 + abs(beta) * size3s + cc * size3c)
    return val, 1e-15 * size + 4e-16 * abs(val)
