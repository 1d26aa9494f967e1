"""Bessel functions J0, J1, J2 (real argument) and J_n, H_n^(1,2) (complex argument) as Numba code.

Why not scipy.special
---------------------
Numba can call ``scipy.special.cython_special`` through ctypes addresses, but a function that embeds a
raw address cannot be cached (``cache=True``), so every process would recompile the quadrature.  These
functions are plain ``@njit(cache=True)`` code and are cached with it.

Methods (all from textbook formulas, no fitted coefficients)
-----------------------------------------------------------
* ``0 <= x <= 3``: the power series ``J_n(x) = (x/2)^n sum_k (-x^2/4)^k / (k! (k+n)!)`` (no cancellation
  worth a digit for x <= 3: the largest term is < 3 |J_n|); it gives J2 to full RELATIVE accuracy at
  small x, which matters because the profile kernel multiplies J2(s rho) by an integrand ~ 1/s^2.
* ``3 < x < X_ASYM = 20``: Miller's backward recurrence ``J_{n-1} = (2n/x) J_n - J_{n+1}`` from
  ``n = N ~ x + 30`` with the normalisation ``J_0 + 2 sum_k J_{2k} = 1`` (absolute error ~1e-16).
* ``x >= X_ASYM``: Hankel's asymptotic expansion ``J_nu = sqrt(2/(pi x)) (P cos chi - Q sin chi)``,
  ``chi = x - nu pi/2 - pi/4``, summed until the terms fall below 1e-17 (the smallest term of the
  series is ~exp(-2x) < 5e-18 here).  ``cos chi`` and ``sin chi`` are formed from ``cos x`` and
  ``sin x`` of the exact double x, so there is no extra phase error from subtracting pi/4 at 1e8.
  J2 = (2/x) J1 - J0 (no cancellation for large x).
* Complex z (used on the rotated contour of the profile tail, Re z > 0): for |z| >= X_ASYM the
  Hankel expansions of H^(1) and H^(2) (J = (H^(1) + H^(2))/2); for |z| < X_ASYM the periodic
  power series when |Re z| <= 3 and |z| < 60 (cancellation at most exp(|Re z|)), otherwise the
  trapezoidal rule on Bessel's integral ``J_n(z) = (1/2pi) int_0^2pi exp(i(z sin t - n t)) dt`` with
  64 nodes (aliasing error ~|J_{64-n}(z)|, below 1e-20 relative for |z| < 20 and n <= 2).

Accuracy (``tests/test_bessel.py`` against scipy.special, 1e-300 <= x <= 1e8): absolute error
<= 5e-16 for x < 20 (vs mpmath), and <= 2e-15 * sqrt(2/(pi x)) (relative to the envelope) beyond; complex forms
against mpmath to 1e-14 relative.
"""

from __future__ import annotations

import math

import numpy as np
from .._jit import njit

__all__ = ["j0", "j1", "j2", "j012", "j012_array", "jn_complex", "hankel1_complex", "hankel2_complex", "X_ASYM"]

X_ASYM = 20.0
_NA = 48  # number of Hankel-expansion coefficients kept


def _hankel_coeffs(nu: int, n: int) -> np.ndarray:
    """a_k(nu) = prod_{j=1..k} (4 nu^2 - (2j-1)^2) / (k! 8^k), k = 0..n-1 (exact rationals -> float)."""
    from fractions import Fraction

    out = np.empty(n)
    a = Fraction(1)
    for k in range(n):
        if k > 0:
            a = a * Fraction(4 * nu * nu - (2 * k - 1) ** 2, 8 * k)
        out[k] = float(a)
    return out


_A0 = _hankel_coeffs(0, _NA)
_A1 = _hankel_coeffs(1, _NA)
_A2 = _hankel_coeffs(2, _NA)
_SQRT_2_PI = math.sqrt(2.0 / math.pi)
_INV_SQRT2 = 1.0 / math.sqrt(2.0)


@njit(cache=True)
def _pq(a, x):
    """P, Q of Hankel's expansion for real x >= X_ASYM with coefficients a (a[k] ~ a_k(nu))."""
    return _pq_inv(a, 1.0 / x)


@njit(cache=True)
def _pq_inv(a, ix):
    """:func:`_pq` given ix = 1/x (callers that already hold 1/x save a division)."""
    p = 0.0
    q = 0.0
    t = 1.0  # ix^k
    sgn = 1.0
    for k in range(0, a.size - 1, 2):
        tp = sgn * a[k] * t
        t *= ix
        tq = sgn * a[k + 1] * t
        t *= ix
        p += tp
        q += tq
        if abs(tq) < 1e-17:
            break
        sgn = -sgn
    return p, q


@njit(cache=True)
def _series(x):
    """J0, J1, J2 by their power series (0 <= x <= 3)."""
    y = -0.25 * x * x
    t0 = 1.0  # y^k / (k! k!)
    t1 = 0.5 * x  # (x/2) y^k / (k! (k+1)!)
    t2 = 0.125 * x * x  # (x/2)^2 y^k / (k! (k+2)!)
    s0 = t0
    s1 = t1
    s2 = t2
    for k in range(1, 40):
        t0 *= y / (k * k)
        t1 *= y / (k * (k + 1))
        t2 *= y / (k * (k + 2))
        s0 += t0
        s1 += t1
        s2 += t2
        if abs(t0) < 1e-18 and abs(t1) < 1e-18 * abs(s1) + 1e-300 and abs(t2) < 1e-18 * abs(s2) + 1e-300:
            break
    return s0, s1, s2


@njit(cache=True)
def _miller(x):
    """J0, J1, J2 by Miller's backward recurrence with the sum normalisation (3 < x < ~30)."""
    n_start = 2 * ((int(x) + 32) // 2)
    jp1 = 0.0  # J_{n+1}
    jn = 1e-30  # J_n (unnormalised)
    norm = 0.0
    j0 = j1 = j2 = 0.0
    inv_x2 = 2.0 / x
    for n in range(n_start, 0, -1):
        jm1 = n * inv_x2 * jn - jp1  # J_{n-1}
        jp1 = jn
        jn = jm1
        m = n - 1
        if m % 2 == 0 and m > 0:
            norm += 2.0 * jn
        if m == 2:
            j2 = jn
        elif m == 1:
            j1 = jn
        if abs(jn) > 1e250:  # rescale (never reached for x > 3, kept for safety)
            jp1 *= 1e-250
            jn *= 1e-250
            norm *= 1e-250
            j1 *= 1e-250
            j2 *= 1e-250
    j0 = jn
    norm += j0
    return j0 / norm, j1 / norm, j2 / norm


@njit(cache=True)
def _asym01(x):
    """J0, J1 by Hankel's expansion (x >= X_ASYM)."""
    return j01_phase(x, math.cos(x), math.sin(x))


@njit(cache=True)
def j2_phase(x, c, s):
    """J2(x) by Hankel's expansion (x >= X_ASYM) from given c = cos x, s = sin x (formed by the caller
    from an exact split x = m + t, so that the phase carries no rounding of x itself)."""
    a, b = j01_phase(x, c, s)
    return 2.0 * b / x - a


@njit(cache=True)
def j01_phase(x, c, s):
    """(J0(x), J1(x)) by Hankel's expansion (x >= X_ASYM) from given c = cos x, s = sin x (``j2_phase``)."""
    amp = _SQRT_2_PI / math.sqrt(x)
    p0, q0 = _pq(_A0, x)
    p1, q1 = _pq(_A1, x)
    c0 = (c + s) * _INV_SQRT2
    s0 = (s - c) * _INV_SQRT2
    c1 = (s - c) * _INV_SQRT2
    s1 = -(s + c) * _INV_SQRT2
    return amp * (p0 * c0 - q0 * s0), amp * (p1 * c1 - q1 * s1)


@njit(cache=True)
def j012(x):
    """(J0(x), J1(x), J2(x)) for real x (even/odd/even continuation for x < 0)."""
    ax = abs(x)
    if ax <= 3.0:
        a, b, c = _series(ax)
    elif ax < X_ASYM:
        a, b, c = _miller(ax)
    else:
        a, b = _asym01(ax)
        c = 2.0 * b / ax - a
    if x < 0.0:
        b = -b
    return a, b, c


_MID_DEG = 16  # J0 on [0, X_ASYM): Taylor pieces of unit width, |a_n| 0.5^n <= 0.5^n / n! -> 1e-18


@njit(cache=True)
def _j0_mid_table():
    """Taylor coefficients a_n of J0(c + h) at the centres c = k + 1/2 of [k, k + 1], k = 0 .. X_ASYM - 1:
    a_0 = J0(c), a_1 = -J1(c) (power series for c < 3, else Miller's recurrence), then Bessel's equation (c + h) f'' + f' + (c + h) f
    = 0 gives a_(n+2) = -((n + 1)^2 a_(n+1) + c a_n + a_(n-1)) / (c (n + 1)(n + 2)).  Built once at import."""
    npc = int(X_ASYM)
    tab = np.zeros((npc, _MID_DEG + 1))
    for p in range(npc):
        c = p + 0.5
        if c < 3.0:
            a0, a1, _ = _series(c)
        else:
            a0, a1, _ = _miller(c)
        tab[p, 0] = a0
        tab[p, 1] = -a1
        for n in range(0, _MID_DEG - 1):
            prev = tab[p, n - 1] if n >= 1 else 0.0
            tab[p, n + 2] = -((n + 1.0) ** 2 * tab[p, n + 1] + c * tab[p, n] + prev) / (c * (n + 1.0) * (n + 2.0))
    return tab


_J0_MID = _j0_mid_table()


@njit(cache=True)
def _j0_mid(ax):
    """J0 for 0 <= ax < X_ASYM: Horner sum of the unit-width Taylor piece (~10 ns, vs ~50 ns for the
    power series and ~200 ns for Miller's recurrence, which it reproduces to ~3e-16)."""
    p = int(ax)
    h = ax - (p + 0.5)  # in [-1/2, 1/2]
    acc = _J0_MID[p, _MID_DEG]
    for n in range(_MID_DEG - 1, -1, -1):
        acc = acc * h + _J0_MID[p, n]
    return acc


@njit(cache=True)
def j0(x):
    """Bessel function J0(x) of real x."""
    ax = abs(x)
    if ax < X_ASYM:
        return _j0_mid(ax)
    c = math.cos(ax)
    s = math.sin(ax)
    p0, q0 = _pq(_A0, ax)
    return _SQRT_2_PI / math.sqrt(ax) * (p0 * (c + s) - q0 * (s - c)) * _INV_SQRT2


@njit(cache=True)
def j1(x):
    """Bessel function J1(x) of real x."""
    ax = abs(x)
    if ax <= 3.0:
        v = _series(ax)[1]
    elif ax < X_ASYM:
        v = _miller(ax)[1]
    else:
        v = _asym01(ax)[1]
    return -v if x < 0.0 else v


@njit(cache=True)
def j2(x):
    """Bessel function J2(x) of real x (series near 0: full relative accuracy there)."""
    return j012(x)[2]


# ---- complex argument ------------------------------------------------------------------------------
@njit(cache=True)
def _coeffs(nu):
    if nu == 0:
        return _A0
    if nu == 1:
        return _A1
    return _A2


@njit(cache=True)
def _hankel_sums(nu, z):
    """(sum_k i^k a_k / z^k, sum_k (-i)^k a_k / z^k) for |z| >= X_ASYM."""
    a = _coeffs(nu)
    w = 1j / z
    s1 = 0.0 + 0.0j
    s2 = 0.0 + 0.0j
    t = 1.0 + 0.0j  # (i/z)^k; (-i/z)^k = (-1)^k (i/z)^k
    for k in range(0, a.size - 1, 2):
        te = a[k] * t
        t *= w
        to = a[k + 1] * t
        t *= w
        s1 += te + to
        s2 += te - to
        if to.real * to.real + to.imag * to.imag < 1e-34:
            break
    return s1, s2


@njit(cache=True)
def hankel1_complex(nu, z):
    """H_nu^(1)(z), nu in {0, 1, 2}, Re z > 0, |z| >= X_ASYM (Hankel's expansion)."""
    s1, _ = _hankel_sums(nu, z)
    phase = z - (0.5 * nu + 0.25) * math.pi
    return np.sqrt(2.0 / (math.pi * z)) * np.exp(1j * phase) * s1


@njit(cache=True)
def hankel2_complex(nu, z):
    """H_nu^(2)(z), nu in {0, 1, 2}, Re z > 0, |z| >= X_ASYM (Hankel's expansion)."""
    _, s2 = _hankel_sums(nu, z)
    phase = z - (0.5 * nu + 0.25) * math.pi
    return np.sqrt(2.0 / (math.pi * z)) * np.exp(-1j * phase) * s2


@njit(cache=True)
def jn_series_complex(nu, z):
    """J_nu(z) by the power series (nu in {0, 1, 2}); accurate when |Re z| <= ~3 (cancellation is
    bounded by exp(|Re z|) relative to |J_nu(z)|), any Im z."""
    y = -0.25 * z * z
    t = (0.5 * z) ** nu
    for k in range(2, nu + 1):
        t /= k
    acc = t
    for k in range(1, 400):
        t = t * y / (k * (k + nu))
        acc += t
        if abs(t) < 1e-17 * abs(acc):
            break
    return acc


@njit(cache=True)
def jn_complex(nu, z):
    """J_nu(z) for complex z with Re z >= 0, nu in {0, 1, 2}."""
    if abs(z.real) <= 3.0 and abs(z) < 60.0:
        return jn_series_complex(nu, z)
    if abs(z) >= X_ASYM:
        s1, s2 = _hankel_sums(nu, z)
        phase = z - (0.5 * nu + 0.25) * math.pi
        e = np.exp(1j * phase)
        return 0.5 * np.sqrt(2.0 / (math.pi * z)) * (e * s1 + s2 / e)
    n = 64
    acc = 0.0 + 0.0j
    for k in range(n):
        t = 2.0 * math.pi * k / n
        acc += np.exp(1j * (z * math.sin(t) - nu * t))
    return acc / n


@njit(cache=True)
def j012_array(x):
    """(n, 3) array of (J0, J1, J2) at the real points x (for tests and vectorised use)."""
    out = np.empty((x.size, 3))
    for i in range(x.size):
        a, b, c = j012(x[i])
        out[i, 0] = a
        out[i, 1] = b
        out[i, 2] = c
    return out
