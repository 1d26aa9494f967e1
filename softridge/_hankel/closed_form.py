"""Closed-form pieces of eq. (solution)'s quadrature (Numba): the Weber-Schafheitlin integral w1 and the
leading beat term of the rotated tail with the cosine integral."""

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
