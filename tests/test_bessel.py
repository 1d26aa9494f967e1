"""softridge._hankel.bessel against scipy.special and mpmath (references named in each test).

Stated tolerances: absolute 1e-15 for x < 20; beyond, 2e-15 of the envelope sqrt(2/(pi x)) against
mpmath, and against scipy 2e-15 + 2e-16 x of the envelope (scipy's own Cephes phase x - pi/4 is rounded,
an error that grows like 1e-16 x; mpmath shows softridge is the accurate one there).
"""

import math

import mpmath as mp
import numpy as np
import pytest
import scipy.special as sp

from softridge._hankel import bessel as b

XS = np.concatenate([[0.0, 1e-300, 1e-200, 1e-100, 1e-20, 1e-8], np.geomspace(1e-6, 3, 300),
                     np.linspace(2.9, 30.0, 6000), np.geomspace(30, 1e4, 3000)])


def _env(x):
    return np.minimum(1.0, np.sqrt(2.0 / (np.pi * np.maximum(x, 1e-300))))


@pytest.mark.parametrize("col,name,ref", [
    (0, "j0", sp.j0), (1, "j1", sp.j1), (2, "j2", lambda x: sp.jv(2, x))])
def test_real_vs_scipy(col, name, ref):
    """Reference: scipy.special.j0 / j1 / jv(2, .) over [0, 1e4] (Cephes)."""
    v = b.j012_array(XS)[:, col]
    r = ref(XS)
    err = np.abs(v - r)
    small = XS < 20.0
    assert err[small].max() <= 1e-15, (name, XS[small][np.argmax(err[small])])
    big = ~small
    tol = (2e-15 + 2e-16 * XS[big]) * _env(XS[big])
    assert np.all(err[big] <= tol), (name, XS[big][np.argmax(err[big] / tol)])


def test_large_arguments_vs_mpmath():
    """Reference: mpmath.besselj at 30 digits for 25 <= x <= 1e8 (beyond scipy's phase accuracy)."""
    mp.mp.dps = 30
    for x in [20.0, 20.000001, 25.0, 31.4, 99.5, 1234.5678, 1e5 + 0.3, 3.3e6, 94555460.1175939, 1e8]:
        env = math.sqrt(2 / (math.pi * x))
        for n, f in ((0, b.j0), (1, b.j1), (2, b.j2)):
            assert abs(f(x) - float(mp.besselj(n, x))) <= 2e-15 * env, (n, x)


def test_j0_taylor_pieces_vs_mpmath():
    """Reference: mpmath.besselj(0, x) at 30 digits on a dense grid of [0, 20) (the unit-width Taylor
    pieces of j0, including their ends)."""
    mp.mp.dps = 30
    xs = np.concatenate([np.linspace(0.0, 20.0, 801)[:-1], np.arange(1, 20) - 1e-12, [2.404825557695773]])
    err = max(abs(b.j0(x) - float(mp.besselj(0, x))) for x in xs)
    assert err <= 5e-16, err


def test_small_argument_relative_accuracy():
    """Reference: mpmath; J2 ~ x^2/8 must be RELATIVELY accurate (the profile divides by s^2)."""
    mp.mp.dps = 30
    for x in [1e-150, 1e-30, 1e-8, 1e-3, 0.1, 1.0, 2.999, 3.0, 3.001]:
        for n, f in ((0, b.j0), (1, b.j1), (2, b.j2)):
            ref = float(mp.besselj(n, x))
            assert abs(f(x) / ref - 1.0) <= 2e-15, (n, x)


def test_parity_and_j012():
    """Reference: J0, J2 even and J1 odd (DLMF 10.4.1); j012 agrees with j0/j1/j2."""
    for x in [0.3, 4.0, 17.0, 40.0, 1e3]:
        assert np.array_equal(b.j012_array(np.array([x]))[0], b.j012(x))
        a, c, d = b.j012(x)
        assert np.allclose((a, c, d), (b.j0(x), b.j1(x), b.j2(x)), rtol=0, atol=1e-16)
        assert b.j0(-x) == b.j0(x) and b.j1(-x) == -b.j1(x) and b.j2(-x) == b.j2(x)


@pytest.mark.parametrize("z", [0.0 + 0.0j, 1e-3 + 2j, 3 + 4j, 0.1 + 0.5j, 10 + 15j, 20 + 3j, 24 + 0.1j,
                               26 + 10j, 30 + 0j, 100 + 40j, 400 + 30j])
def test_complex_vs_mpmath(z):
    """Reference: mpmath.besselj / hankel1 / hankel2 at 30 digits (relative 1e-14)."""
    mp.mp.dps = 30
    for nu in (0, 1, 2):
        r = complex(mp.besselj(nu, z))
        v = b.jn_complex(nu, z)
        assert abs(v - r) <= (1e-14 + 1e-16 * abs(z)) * abs(r) + 1e-16, (nu, z)  # exp(i z) rounding
        if abs(z) >= b.X_ASYM:
            for ours, ref in ((b.hankel1_complex, mp.hankel1), (b.hankel2_complex, mp.hankel2)):
                r = complex(ref(nu, z))
                assert abs(ours(nu, z) - r) <= (1e-14 + 1e-16 * abs(z)) * abs(r), (ours, nu, z)
