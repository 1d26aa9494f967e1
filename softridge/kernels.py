"""Numba kernels of the incremental theory: the finite-thickness kernel g(x, lam) of eq. (solution).

What g is
---------
The incremental ridge profile, eq. (solution), has the elastic stiffness ``2 mu g(h s, lam)`` in its
denominator, with ``x = h s`` (prestretched thickness times wavenumber) and ``lam`` the equibiaxial
prestretch.  The paper's appendix gives, with ``k = lam^3``,

    g = [-(k^4 + 6k^2 + 1) sinh x sinh kx + k (k^4 + 2k^2 + 5) cosh x cosh kx - 4 (k^3 + k)]
        / [2 lam^4 (k^2 - 1) (k sinh x cosh kx - cosh x sinh kx)].

Evaluated as written in double precision it is useless in three corners: it is 0/0 at lam = 1 (both
sides vanish like (k - 1)^2), it cancels catastrophically for small x (g ~ 3 / (2 lam^4 x^3)), and
sinh/cosh overflow past x ~ 710 (g -> g_inf(lam)).

How it is evaluated
-------------------
With ``eps = k - 1``, ``a = k + 1`` and product-to-sum identities, numerator and denominator share the
exact factor eps^2, which cancels analytically:

    g = [P1 cosh(a x) + P2 + (Q/2) x^2 shc(eps x / 2)^2] / [2 lam^4 a D(x)],
    D(x) = sinh(a x) - a x shc(eps x),        shc(z) = sinh(z) / z,
    P1 = k^3 + k^2 + 3k - 1,  P2 = k^3 + 3k^2 - k + 1,  Q = k^5 + k^4 + 2k^3 + 6k^2 + 5k + 1.

(Checked against the appendix formula with 200-digit mpmath in ``tests/test_kernel_g.py``.)  All
numerator terms are positive for lam above the Biot point, so the numerator never cancels.  With
``s = min(1, k)``, ``c = max(1, k)``, ``b = |eps| = c - s`` the denominator is rewritten as

    D = 2 cosh(c x) sinh(s x) - 2 s x shc(b x),

whose two terms only cancel when ``c x`` is small; there (``c x < SERIES_CX``) the all-positive series
``D = a x^3 sum_{n>=1} d_n x^(2n-2) / (2n+1)!`` with ``d_n = a^(2n) - b^(2n)`` (recurrence
``d_1 = 4k``, ``d_{n+1} = a^2 d_n + 4k b^(2n)``, no subtraction) is summed instead.  Numerator and
denominator are multiplied by exp(-a x) and every exponential is formed from the two factors
``exp(-b x)`` and ``exp(-s x)`` (through ``expm1`` when the argument is small), so nothing overflows
and ``shc`` costs no cancellation at small ``b x``.  ``P1`` vanishes at the Biot point; it is computed as
``(lam - lam_B)(lam^2 + lam lam_B + lam_B^2)(k^2 + (k_B + 1) k + k_B^2 + k_B + 3)`` with ``lam_B`` as
a double-double, so g_inf keeps full relative accuracy arbitrarily close to the Biot point.

Accuracy
--------
Measured by ``benchmarks/kernel_g.py`` against the appendix formula at 200 digits (mpmath, inputs
converted exactly) on 5426 points: 201 log-spaced x in [1e-8, 1e8] times 26 stretches (lam = 1 exactly,
|lam - 1| from 1e-12 to 1e-3, 0.67 ... 3, and lam down to one ulp above the Biot point) plus 200 random
points.  Worst relative error 3.4e-15, at x = 39.8, lam = Biot + 1e-12 (there g is dominated by
x^2 exp(-2 lam^3 x), which amplifies the rounding of lam^3); for lam in [0.67, 3] it is below 1e-15.
The tests assert <= 1e-14.  Cost: ~40 ns per element (about 2.4x faster than the naive formula in
numpy, which is non-finite on 38% of the benchmark's points and off by up to 300% on others).
"""

from __future__ import annotations

import math

import numpy as np
from ._jit import njit

from .material import BIOT_CUBE_C0, BIOT_CUBE_C1, BIOT_STRETCH, BIOT_STRETCH_LO, LAM_MAX, real_array

# Below c x = SERIES_CX (c = max(1, lam^3)) the denominator is summed as a positive series (<= 17 terms;
# thresholds 0.5, 1, 1.5, 2, 3 measured: worst error near the switch 3.9e-15, 1.8e-15, 1.3e-15, 1.3e-15, 1.3e-15
# at equal cost).
SERIES_CX = 2.0

# 1 / (2n+1)! for n = 0..40 (the series stops long before)
_INV_ODD_FACT = np.array([1.0 / math.factorial(2 * n + 1) for n in range(41)])


@njit(cache=True, error_model="numpy")
def _p1(lam, lam2, k):
    """P1 = k^3 + k^2 + 3k - 1 (k = lam^3), factored through the Biot root: no cancellation near it."""
    if lam > 0.9:  # far from the root: plain Horner (exact at lam = 1)
        return ((k + 1.0) * k + 3.0) * k - 1.0
    dl = (lam - BIOT_STRETCH) - BIOT_STRETCH_LO
    return dl * (lam2 + lam * BIOT_STRETCH + BIOT_STRETCH * BIOT_STRETCH) * ((k + BIOT_CUBE_C1) * k + BIOT_CUBE_C0)


@njit(cache=True, error_model="numpy")
def g_inf_scalar(lam):
    """g_inf(lam) = (lam^9 + lam^6 + 3 lam^3 - 1) / (2 (lam^7 + lam^4)), accurate up to the Biot point.

    The half-space limit of the appendix kernel (paper, below eq. (solution)); ``lam`` > Biot stretch.
    """
    lam2 = lam * lam
    k = lam2 * lam
    return _p1(lam, lam2, k) / (2.0 * lam2 * lam2 * (k + 1.0))


@njit(cache=True, error_model="numpy")
def _exp_neg(z):
    """(e^{-z}, e^{-z} - 1) for z >= 0, each to full relative accuracy."""
    if z < 0.5:
        t = math.expm1(-z)
        return 1.0 + t, t
    e = math.exp(-z)
    return e, e - 1.0


@njit(cache=True, error_model="numpy")
def _coefficients(lam):
    """The lam-only coefficients of g (module docstring): lam^4, k = lam^3, a = k + 1, the smaller and
    larger decay rates s, c, b = c - s (k - 1 without cancellation), the polynomials p1, p2, q."""
    lam2 = lam * lam
    k = lam2 * lam
    eps = (lam - 1.0) * (lam2 + lam + 1.0)  # k - 1 without cancellation
    if k < 1.0:
        s, c, b = k, 1.0, -eps
    else:
        s, c, b = 1.0, k, eps
    p2 = ((k + 3.0) * k - 1.0) * k + 1.0
    q = ((((k + 1.0) * k + 2.0) * k + 6.0) * k + 5.0) * k + 1.0
    return lam2 * lam2, k, k + 1.0, s, c, b, _p1(lam, lam2, k), p2, q


@njit(cache=True, error_model="numpy")
def g_scalar(x, lam):
    """The appendix kernel g(x, lam) of eq. (solution) for one x > 0 (or +inf) and lam > Biot stretch.

    No input validation (callers validate once): for x in (0, inf], Biot < lam <= LAM_MAX the result is
    finite and positive, except that it overflows to +inf below x ~ 1e-103 (g ~ 3/(2 lam^4 x^3)).
    Relative error ~1e-15 (see the module docstring).
    """
    if x == math.inf:
        return g_inf_scalar(lam)
    lam4, k, a, s, c, b, p1, p2, q = _coefficients(lam)

    # t = e^{-z} - 1 and e = e^{-z} for z = b x and z = s x, each to full relative accuracy
    bx = b * x
    eb, t1 = _exp_neg(bx)
    sx = s * x
    es, t2 = _exp_neg(sx)
    ec = eb * es  # e^{-c x}
    ea = ec * es  # e^{-a x}
    if bx > 0.0:
        shc_b = -t1 / bx  # shc(b x / 2) e^{-b x / 2}
    else:
        shc_b = 1.0
    xs = x * es * shc_b
    # numerator times e^{-a x}
    num = 0.5 * p1 * (1.0 + ea * ea) + p2 * ea + 0.5 * q * (xs * xs)

    if c * x < SERIES_CX:
        # D = a x^3 T,  T = sum_{n>=1} d_n x^(2n-2) / (2n+1)!
        x2 = x * x
        a2 = a * a
        b2 = b * b
        k4 = 4.0 * k
        d = k4
        b2n = b2
        x2n = 1.0
        tsum = d * _INV_ODD_FACT[1]
        for n in range(2, 40):
            d = a2 * d + k4 * b2n
            b2n *= b2
            x2n *= x2
            term = d * x2n * _INV_ODD_FACT[n]
            tsum += term
            if term < 1e-17 * tsum:
                break
        ix = 1.0 / x
        return ((num / (2.0 * lam4 * a * a * tsum * ea)) * ix) * ix * ix
    # D e^{-a x} = (1 + e^{-2cx}) (1 - e^{-2sx}) / 2 - 2 s x shc(b x) e^{-b x} e^{-2 s x}
    shc2 = shc_b * (2.0 + t1) * 0.5  # shc(b x) e^{-b x}
    den = 0.5 * (1.0 + ec * ec) * (-t2 * (2.0 + t2)) - 2.0 * s * (x * es) * es * shc2
    return num / (2.0 * lam4 * a * den)


@njit(cache=True, error_model="numpy")
def _cexp_neg(z):
    """(e^{-z}, e^{-z} - 1) for complex z with Re z >= 0, each to full relative accuracy:
    e^{-z} - 1 = expm1(-x) cos y - 2 sin^2(y/2) - i e^{-x} sin y (z = x + i y; the two real terms have the
    same sign wherever the result is small)."""
    x = z.real
    y = z.imag
    em = math.expm1(-x)
    sh = math.sin(0.5 * y)
    t = complex(em * math.cos(y) - 2.0 * sh * sh, -math.exp(-x) * math.sin(y))
    return 1.0 + t, t


@njit(cache=True, error_model="numpy")
def g_complex(z, lam):
    """g(z, lam) of the appendix for complex z with Re z >= 0, z != 0 (analytic continuation of
    :func:`g_scalar`, same formulas: the exact eps^2 cancelled, everything times e^{-a z}, the series of D for
    c |z| < SERIES_CX).  Used on the contours of the profile quadrature (``softridge._hankel.thin``), where
    |Im z| is below the first zero of z + beta g(z); tested against the appendix formula with mpmath at
    complex points (tests/test_kernel_g.py).  No validation."""
    lam4, k, a, s, c, b, p1, p2, q = _coefficients(lam)
    bx = b * z
    eb, t1 = _cexp_neg(bx)
    sx = s * z
    es, t2 = _cexp_neg(sx)
    ec = eb * es
    ea = ec * es
    if b > 0.0:
        shc_b = -t1 / bx
    else:
        shc_b = 1.0 + 0.0j
    xs = z * es * shc_b
    num = 0.5 * p1 * (1.0 + ea * ea) + p2 * ea + 0.5 * q * (xs * xs)
    if c * abs(z) < SERIES_CX:
        z2 = z * z
        a2 = a * a
        b2 = b * b
        k4 = 4.0 * k
        d = k4
        b2n = b2
        z2n = 1.0 + 0.0j
        tsum = d * _INV_ODD_FACT[1] + 0.0j
        for n in range(2, 40):
            d = a2 * d + k4 * b2n
            b2n *= b2
            z2n *= z2
            term = d * z2n * _INV_ODD_FACT[n]
            tsum += term
            if abs(term) < 1e-17 * abs(tsum):
                break
        iz = 1.0 / z
        return ((num / (2.0 * lam4 * a * a * tsum * ea)) * iz) * iz * iz
    shc2 = shc_b * (2.0 + t1) * 0.5
    den = 0.5 * (1.0 + ec * ec) * (-t2 * (2.0 + t2)) - 2.0 * s * (z * es) * es * shc2
    return num / (2.0 * lam4 * a * den)


@njit(cache=True, error_model="numpy")
def g_array(x, lam, out):
    """out[i] = g_scalar(x[i], lam[i]) over flat, validated float64 arrays of equal length."""
    for i in range(x.size):
        out[i] = g_scalar(x[i], lam[i])
    return out


def _first_bad(values, bad):
    return float(values[bad].flat[0])


def g(x, lam):
    """The finite-thickness kernel g(x, lam) of the paper's appendix (eq. (solution): g(h s, lam)).

    Vectorised with numpy broadcasting; evaluated without cancellation or overflow (see module docs).

    Parameters
    ----------
    x : float or array_like
        Dimensionless wavenumber x = h s > 0 (``inf`` gives g_inf(lam)).
    lam : float or array_like
        Equibiaxial prestretch, Biot stretch (0.66614...) < lam <= LAM_MAX.

    Returns
    -------
    float or ndarray
        g(x, lam) > 0; a Python float when both inputs are scalars, else an array of the broadcast shape.

    Raises
    ------
    ValueError
        If x is NaN, <= 0 or -inf, if lam is not a finite number in (Biot stretch, LAM_MAX], or if
        x is so small (below ~1e-103) that g ~ 3 / (2 lam^4 x^3) overflows float64.
    """
    xa = real_array(x, "x")
    la = real_array(lam, "lam")
    bad = ~(xa > 0.0)  # catches NaN too
    if bad.any():
        raise ValueError(f"x must be > 0 (or +inf), got {_first_bad(xa, bad)!r}")
    bad = ~((la > BIOT_STRETCH) & (la <= LAM_MAX))
    if bad.any():
        raise ValueError(f"lam must be > {BIOT_STRETCH!r} (the Biot stretch: surface instability) and "
                         f"<= {LAM_MAX:g}, got {_first_bad(la, bad)!r}")
    xb, lb = np.broadcast_arrays(xa, la)
    shape = xb.shape
    xf = np.ascontiguousarray(xb).reshape(-1)
    lf = np.ascontiguousarray(lb).reshape(-1)
    out = g_array(xf, lf, np.empty(xf.size))
    if not np.isfinite(out).all():
        i = int(np.flatnonzero(~np.isfinite(out))[0])
        raise ValueError(f"x = {float(xf[i])!r} is too small: g(x, lam={float(lf[i])!r}) ~ 3/(2 lam^4 x^3) overflows float64")
    if len(shape) == 0:
        return float(out[0])
    return out.reshape(shape)
