"""The finite-thickness kernel g(x, lam) of eq. (solution) (softridge.kernels) and its half-space limit.

References, all independent of the code under test:
- the paper's appendix formula for g(hs, lam), evaluated here with mpmath at 200 significant digits on the
  exactly converted float inputs (at lam = 1 exactly, where the formula is 0/0, its limit
  (cosh 2x + 2x^2 + 1)/(sinh 2x - 2x), the classical incompressible layer on a rigid base; that this is the
  limit is itself checked against the appendix formula at lam = 1 +- 1e-40);
- g_inf(lam) = (lam^9 + lam^6 + 3 lam^3 - 1)/(2 (lam^7 + lam^4)) (paper, below eq. (solution)) and its root,
  the Biot stretch, by mpmath (findroot at 60 digits);
- the small-x limit g ~ 3/(2 lam^4 x^3) (thin-layer expansion of the appendix formula).
"""

from __future__ import annotations

import math
import re
import warnings

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mp_appendix import g_appendix

from softridge.incremental import BIOT_STRETCH, biot_stretch, g_inf
from softridge.kernels import g, g_inf_scalar, g_scalar

DPS = 200
BIOT_UP = float(np.nextafter(BIOT_STRETCH, 2.0))  # smallest accepted stretch


def g_inf_poly(lam):
    with mp.workdps(60):
        L = mp.mpf(lam)
        return (L**9 + L**6 + 3 * L**3 - 1) / (2 * (L**7 + L**4))


def rel_err(value, ref):
    with mp.workdps(DPS):
        return float(abs(mp.mpf(float(value)) - ref) / abs(ref))


LAMS = [BIOT_UP, BIOT_STRETCH + 1e-12, 0.6662, 0.67, 0.8,
        1 - 1e-3, 1 - 1e-6, 1 - 1e-9, 1 - 1e-12, 1.0, 1 + 1e-12, 1 + 1e-9, 1 + 1e-6, 1 + 1e-3,
        1.5, 2.0, 3.0]
XS = np.logspace(-8, 8, 17)


def test_appendix_limit_at_lam_1_is_the_classical_layer_kernel():
    """The lam = 1 reference: (cosh 2x + 2x^2 + 1)/(sinh 2x - 2x) is the limit of the appendix formula."""
    for x in (1e-3, 0.5, 3.0, 40.0):
        with mp.workdps(DPS):
            lim = g_appendix(x, 1.0)
            for d in ("1e-40", "-1e-40"):
                near = g_appendix(x, 1 + mp.mpf(d))
                assert abs(near / lim - 1) < mp.mpf("1e-35")


def test_g_against_200_digit_appendix_formula():
    """>= 200 points: log-spaced x over 1e-8..1e8 times lam at the Biot edge, around 1, up to 3."""
    worst = (0.0, None, None)
    for lam in LAMS:
        values = g(XS, lam)
        for x, v in zip(XS, values):
            e = rel_err(v, g_appendix(float(x), lam))
            if e > worst[0]:
                worst = (e, float(x), lam)
    assert len(LAMS) * len(XS) >= 200
    assert worst[0] <= 1e-14, f"worst relative error {worst[0]:.3e} at x={worst[1]}, lam={worst[2]}"


@settings(max_examples=60, deadline=None)
@given(logx=st.floats(-8.0, 8.0), lam=st.floats(0.67, 3.0))
def test_g_random_points_against_appendix(logx, lam):
    x = 10.0**logx
    assert rel_err(g(x, lam), g_appendix(x, lam)) <= 1e-14


@pytest.mark.parametrize("x", [1e-6, 0.1, 1.0, 2.0, 10.0, 1e3])
def test_g_continuous_across_lam_1(x):
    """|d ln g / d lam| <= 4.5 near lam = 1 (from the 200-digit reference), so steps of d move g by <~ 5 d."""
    g1 = g(x, 1.0)
    for d in (1e-15, 1e-12, 1e-9):
        for lam in (1 - d, 1 + d):
            assert abs(g(x, lam) - g1) <= (5 * d + 4e-16) * g1
    # the slope seen by g matches the reference's
    d = 1e-6
    slope = (g(x, 1 + d) - g(x, 1 - d)) / (2 * d)
    ref = (g_appendix(x, 1 + d) - g_appendix(x, 1 - d)) / (2 * d)
    assert abs(slope - float(ref)) <= 1e-8 * abs(g1)


def test_biot_stretch_is_the_root_of_the_g_inf_numerator():
    """One positive root (Descartes: one sign change in +1, +1, +3, -1), found at 60 digits by mpmath."""
    with mp.workdps(60):
        root = mp.findroot(lambda L: L**9 + L**6 + 3 * L**3 - 1, (mp.mpf("0.6"), mp.mpf("0.7")),
                           solver="anderson")
        assert abs(root**9 + root**6 + 3 * root**3 - 1) < mp.mpf("1e-55")
        ulp = math.ulp(BIOT_STRETCH)
        assert abs(mp.mpf(biot_stretch()) - root) <= ulp
        # every accepted stretch (> BIOT_STRETCH) is above the true root: g_inf > 0 there
        assert mp.mpf(BIOT_UP) > root


@pytest.mark.parametrize("lam", [BIOT_UP, BIOT_STRETCH + 1e-14, BIOT_STRETCH + 1e-9, 0.6662, 0.67, 0.8,
                                 0.9, 1 - 1e-9, 1.0, 1 + 1e-9, 1.3, 2.0, 3.0, 10.0])
def test_g_inf_against_polynomial(lam):
    ref = g_inf_poly(lam)
    assert rel_err(g_inf(lam), ref) <= 1e-14
    assert rel_err(g_inf_scalar(lam), ref) <= 1e-14
    assert rel_err(g(math.inf, lam), ref) <= 1e-14
    assert rel_err(g(1e300, lam), ref) <= 1e-14
    assert rel_err(g(1e3, lam), ref) <= 1e-14  # exponentially small corrections ~ x^2 exp(-2 x min(1, lam^3))


def test_g_inf_values_and_vectorised():
    assert g_inf(1.0) == 1.0
    lam = np.array([0.8, 1.0, 2.0])
    np.testing.assert_allclose(g_inf(lam), [float(g_inf_poly(v)) for v in lam], rtol=1e-15)


@pytest.mark.parametrize("lam", [BIOT_UP, 0.67, 1.0, 1 + 1e-10, 2.0, 3.0])
def test_small_x_limit(lam):
    """g(x, lam) 2 lam^4 x^3 / 3 -> 1 as x -> 0 (relative correction O(x^2))."""
    for x in (1e-8, 1e-30, 1e-100):
        assert abs(g(x, lam) * (2 * lam**4 * x**3 / 3) - 1) <= 1e-13
    # the correction is there and is O(x^2)
    c3, c4 = (g(x, lam) * (2 * lam**4 * x**3 / 3) - 1 for x in (1e-3, 1e-4))
    assert c3 != 0.0 and 95 < c3 / c4 < 105


def test_large_x_approaches_g_inf_exponentially():
    for lam in (0.7, 1.0, 2.0):
        gi = float(g_inf_poly(lam))
        gaps = [abs(g(x, lam) / gi - 1) for x in (5.0, 10.0, 20.0)]
        assert gaps[0] > gaps[1] > gaps[2] > 0


@settings(max_examples=300, deadline=None)
@given(x=st.floats(min_value=1e-100, max_value=1.7e308), lam=st.floats(min_value=BIOT_UP, max_value=3.0))
def test_g_finite_positive_without_warnings(x, lam):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = g(x, lam)
    assert isinstance(v, float)
    assert math.isfinite(v) and v > 0.0
    assert v == g_scalar(x, lam)


@settings(max_examples=50, deadline=None)
@given(x=st.lists(st.floats(1e-8, 1e8), min_size=1, max_size=6), lam=st.floats(BIOT_UP, 1e6))
def test_g_large_stretches_and_lists(x, lam):
    v = g(x, lam)
    assert v.shape == (len(x),) and np.all(np.isfinite(v)) and np.all(v > 0)


def test_vectorisation_and_broadcasting():
    x = np.logspace(-3, 3, 4)[:, None]
    lam = np.array([0.7, 1.0, 1.5])
    out = g(x, lam)
    assert out.shape == (4, 3) and out.dtype == np.float64
    for i in range(4):
        for j in range(3):
            assert out[i, j] == g_scalar(x[i, 0], lam[j])
    # non-contiguous and 0-d inputs, ints, lists
    xs = np.logspace(-2, 2, 10)[::3]
    np.testing.assert_array_equal(g(xs, 1.2), [g(float(v), 1.2) for v in xs])
    assert isinstance(g(np.float64(1.0), np.array(1.0)), float)
    assert isinstance(g(1, 1), float)
    assert g([1.0, 2.0], [[1.0], [2.0]]).shape == (2, 2)
    assert g(np.empty((0, 3)), 1.0).shape == (0, 3)


def test_g_scalar_is_callable_from_njit_code():
    from numba import njit

    @njit
    def integrand_sum(xs, lam):
        total = 0.0
        for x in xs:
            total += 1.0 / g_scalar(x, lam)
        return total

    xs = np.array([0.1, 1.0, 10.0])
    assert integrand_sum(xs, 1.1) == pytest.approx(sum(1.0 / g(v, 1.1) for v in xs), rel=1e-15)


@pytest.mark.parametrize("lam", [BIOT_STRETCH, 0.5, 0.0, -1.0, math.nan, math.inf, -math.inf, 1e7])
def test_bad_lam_raises(lam):
    with pytest.raises(ValueError, match=r"^lam must be > 0\.666142339064968\d* \(the Biot"):
        g(1.0, lam)
    with pytest.raises(ValueError, match="lam"):
        g(np.ones(3), np.array([1.0, lam, 1.0]))


@settings(max_examples=50, deadline=None)
@given(lam=st.floats(max_value=BIOT_STRETCH) | st.just(math.nan))
def test_any_lam_at_or_below_biot_raises(lam):
    with pytest.raises(ValueError, match="lam"):
        g(1.0, lam)


@pytest.mark.parametrize("x", [0.0, -0.0, -1.0, -math.inf, math.nan])
def test_bad_x_raises(x):
    with pytest.raises(ValueError, match=r"^x must be > 0"):
        g(x, 1.0)
    with pytest.raises(ValueError, match=r"^x must be > 0"):
        g(np.array([1.0, x]), 1.0)


def test_non_numbers_raise():
    with pytest.raises(ValueError, match=r"^x must be a real"):
        g("abc", 1.0)
    with pytest.raises(ValueError, match=r"^lam must be"):  # numpy reads None as NaN
        g(1.0, None)
    with pytest.raises(ValueError, match=r"^lam must be a real"):
        g(1.0, [1.0, "x"])


def test_x_so_small_that_g_overflows_raises():
    with pytest.raises(ValueError, match=re.escape("overflows float64")):
        g(1e-110, 1.0)
    with pytest.raises(ValueError, match="too small"):
        g(5e-324, 2.0)


@pytest.mark.parametrize("lam", [BIOT_STRETCH + 1e-4, 0.8, 1 - 1e-9, 1.0, 1.3, 2.0, 3.0, 5.0])
def test_complex_g_against_the_appendix_formula(lam):
    """Reference: the appendix formula in mpmath (80 digits; 200 for |z| < 1e-3) at complex z in the strip
    the profile's contours use (Re z in [1e-8, 50], Im z in [1e-8, 0.5]); measured worst 1.2e-14 (lam = 5,
    near the imaginary axis), asserted <= 3e-14 (the contour error adds 2e-14 of the sum of |terms|)."""
    from softridge.kernels import g_complex

    rng = np.random.default_rng(7)
    for _ in range(60):
        z = complex(10 ** rng.uniform(-8, 1.7), 10 ** rng.uniform(-8, math.log10(0.5)))
        ref = g_appendix(z, lam, 80 if abs(z) > 1e-3 else 200)
        with mp.workdps(30):
            err = float(abs(mp.mpc(g_complex(z, lam)) - ref) / abs(ref))
        assert err <= 3e-14, (lam, z, err)
    assert g_complex(complex(2.0, 0.0), lam).real == pytest.approx(g_scalar(2.0, lam), rel=1e-15)
