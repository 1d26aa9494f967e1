"""Closed-form angle models (softridge.nonlinear_approx) against independent references.

References: the paper's formulas typed here literally and evaluated with mpmath at 50 digits (eqs.
eshelbyfinal, apparentsurfacetension, opening angle; g_inf below eq. solution), its small-strain form,
the cubic for Upsilon = 0 solved by numpy.roots, and elementary limits.
"""

import math

import mpmath as mp
import numpy as np
import pytest

from softridge import BIOT_STRETCH, PAPER_SCENE
from softridge import nonlinear_approx as na

DPS = 50  # each test sets it with mp.workdps: mpmath's precision is global and other modules change it


@pytest.fixture(autouse=True)
def _mpmath_precision():
    with mp.workdps(DPS):
        yield


def paper_upsilon(lam, gamma_s, gamma_l, alpha):
    """Eq. (apparentsurfacetension) typed literally from the paper, in mpmath."""
    lam = mp.mpf(lam)
    return gamma_s * (1 + gamma_l * mp.sin(alpha) / gamma_s
                      * (lam**9 + lam**6 - lam**3 - 1) / (lam**9 + lam**6 + 3 * lam**3 - 1))


def paper_g_inf(lam):
    lam = mp.mpf(lam)
    return (lam**9 + lam**6 + 3 * lam**3 - 1) / (2 * (lam**7 + lam**4))


def eshelbyfinal_upsilon(lam, gamma_s, gamma_l, alpha, mu, a=mp.mpf(1) / 4):
    """Upsilon built from eq. (eshelbyfinal) with zeta(R) = a gamma_l sin(alpha)/(mu g_inf): the force
    f = -2 mu (pi - theta)(lam^2 - lam^-4) zeta acts like an extra tension E = -f/(pi - theta)."""
    lam = mp.mpf(lam)
    zeta = a * gamma_l * mp.sin(alpha) / (mu * paper_g_inf(lam))
    theta = mp.mpf(1)  # any angle: it cancels
    f = -2 * mu * (mp.pi - theta) * (lam**2 - lam**-4) * zeta
    return gamma_s - f / (mp.pi - theta)


LAMS = [BIOT_STRETCH + 1e-6, 0.7, 0.8, 0.8593, 0.9, 0.99, 1 - 1e-9, 1.0, 1 + 1e-12, 1.0001, 1.1, 1.5, 2.0, 3.0, 10.0]


@pytest.mark.parametrize("lam", LAMS)
def test_upsilon_matches_paper_formula_and_eshelbyfinal_algebra(lam):
    """apparent_tension == eq. (apparentsurfacetension) (mpmath, literal) == gamma_s - f_z^E/(pi - theta) with
    eq. (eshelbyfinal) and a = 1/4: the paper's algebra between the two equations holds at every stretch."""
    scene = PAPER_SCENE.replace(stretch=lam, contact_angle=1.2)
    ref = paper_upsilon(lam, scene.gamma_s, scene.gamma_l, scene.contact_angle)
    via_force = eshelbyfinal_upsilon(lam, scene.gamma_s, scene.gamma_l, scene.contact_angle, scene.shear_modulus)
    assert abs(via_force - ref) <= mp.mpf(10) ** -40 * abs(ref)
    got = na.apparent_tension(scene)
    assert abs(got - float(ref)) <= 1e-14 * abs(float(ref)) + 1e-15 * scene.gamma_l


@pytest.mark.parametrize("lam", [0.75, 1.0, 1.3, 2.5])
def test_eshelby_force_z_formula(lam):
    """eshelby_force_z == -2 mu (pi - theta)(lam^2 - lam^-4) zeta (eq. eshelbyfinal), default zeta = 0.25 gamma_l/(mu g_inf),
    which the paper rewrites as -(gamma_l sin(alpha)/(2 g_inf)) (lam^2 - lam^-4)(pi - theta)."""
    scene = PAPER_SCENE.replace(stretch=lam)
    theta = 1.9
    ref = -2 * scene.shear_modulus * (math.pi - theta) * (lam**2 - lam**-4) * 7e-6
    assert na.eshelby_force_z(scene, theta, 7e-6) == pytest.approx(ref, rel=1e-14, abs=1e-300)
    paper = -float(scene.gamma_l / (2 * paper_g_inf(lam))) * (lam**2 - lam**-4) * (math.pi - theta)
    assert na.eshelby_force_z(scene, theta) == pytest.approx(paper, rel=1e-13, abs=1e-18)
    assert na.prestress(scene) == pytest.approx(scene.shear_modulus * (lam**2 - lam**-4), rel=1e-15, abs=1e-12)


def test_upsilon_small_strain_form():
    """Upsilon - gamma_s(1 + 3 (gamma_l sin(alpha)/gamma_s)(lam - 1)) = O((lam - 1)^2), with the coefficient the
    second derivative of the paper's formula (mpmath.diff) / 2."""
    scene = PAPER_SCENE.replace(contact_angle=1.0)
    c = scene.gamma_l * math.sin(scene.contact_angle)
    second = float(mp.diff(lambda x: paper_upsilon(x, scene.gamma_s, scene.gamma_l, scene.contact_angle), 1, 2)) / 2
    for eps in (1e-2, -1e-2, 1e-3, -1e-3, 1e-4, 1e-5):
        s = scene.replace(stretch=1 + eps)
        diff = na.apparent_tension(s) - scene.gamma_s * (1 + 3 * c / scene.gamma_s * eps)
        assert abs(diff - second * eps**2) <= 10 * abs(second) * abs(eps) ** 3 + 1e-16
        assert abs(diff) <= 1.1 * abs(second) * eps**2 + 1e-16


def test_opening_angle_limits():
    """At lam = 1 the approximate angle is the linear one (Upsilon = gamma_s); continuous there; for lam -> inf
    Upsilon -> gamma_s + gamma_l sin(alpha) (ratio -> 1); theta increases with lam (paper, Fig. 2F)."""
    s1 = PAPER_SCENE
    assert na.opening_angle(s1) == na.linear_angle(s1) == pytest.approx(math.pi - 48 / 30, rel=1e-15)
    for eps in (1e-12, -1e-12):
        assert na.opening_angle(s1.replace(stretch=1 + eps)) == pytest.approx(na.linear_angle(s1), abs=1e-10)
    big = s1.replace(stretch=1e3)
    assert na.apparent_tension(big) == pytest.approx(s1.gamma_s + s1.gamma_l, rel=1e-8)
    lams = np.linspace(0.95, 3, 40)
    thetas = [na.opening_angle(s1.replace(stretch=x)) for x in lams]
    assert np.all(np.diff(thetas) > 0)


def test_zero_tension_stretch_against_cubic():
    """Upsilon = 0  <=>  (g_s + c) k^3 + (g_s + c) k^2 + (3 g_s - c) k - (g_s + c) = 0, k = lam^3, c = gamma_l sin(alpha)
    (multiply eq. apparentsurfacetension by its denominator); the real root in (k_Biot, 1), via numpy.roots.
    For the paper's Fig. 2 scene (gamma_l/(2 gamma_s) = 0.8) this is 0.8593, not the paper's ~0.82."""
    for scene in (PAPER_SCENE, PAPER_SCENE.replace(gamma_l=0.5 * 2 * 30e-3), PAPER_SCENE.replace(contact_angle=0.7)):
        gs, c = scene.gamma_s, scene.gamma_l * math.sin(scene.contact_angle)
        roots = np.roots([gs + c, gs + c, 3 * gs - c, -(gs + c)])
        k = [r.real for r in roots if abs(r.imag) < 1e-12 and BIOT_STRETCH**3 < r.real < 1]
        assert len(k) == 1
        lam0 = na.zero_tension_stretch(scene)
        assert lam0 == pytest.approx(k[0] ** (1 / 3), rel=1e-12)
        assert abs(na.apparent_tension(scene.replace(stretch=lam0))) < 1e-12 * gs
        assert na.apparent_tension(scene.replace(stretch=0.5 * (lam0 + BIOT_STRETCH))) < 0  # negative below
        assert na.apparent_tension(scene.replace(stretch=lam0 + 1e-6)) > 0
    assert na.zero_tension_stretch(PAPER_SCENE) == pytest.approx(0.8593449, abs=1e-6)
    assert na.zero_tension_stretch(PAPER_SCENE.replace(gamma_l=0.0)) is None


def test_opening_angle_errors_below_zero_tension():
    """Between the Biot point and lam0 the formula predicts no ridge: ValueError saying so, with lam0."""
    lam0 = na.zero_tension_stretch(PAPER_SCENE)
    with pytest.raises(ValueError, match=r"predicts no ridge.*0\.859"):
        na.opening_angle(PAPER_SCENE.replace(stretch=0.8))
    with pytest.raises(ValueError, match="no ridge"):  # Upsilon > 0 but tiny: theta would be < 0
        na.opening_angle(PAPER_SCENE.replace(stretch=lam0 + 1e-9))


def test_linear_and_neumann():
    """Linear: pi - gamma_l sin(alpha)/gamma_s (alpha = pi/2; else with the mean of gamma_SL and gamma_SV),
    independent of mu, H, rho, lam.  Neumann: pi - 2 arcsin(gamma_l/2gamma_s),
    0 at gamma_l = 2 gamma_s, error above; differs from the linear angle by x^3/24 + O(x^5), x = gamma_l/gamma_s (Taylor series of arcsin)."""
    s = PAPER_SCENE
    ref = math.pi - s.gamma_l / s.gamma_s
    for other in (s.replace(stretch=2.0), s.replace(thickness=math.inf), s.replace(shear_modulus=7.0, drop_radius=1e-6)):
        assert na.linear_angle(other) == pytest.approx(ref, rel=1e-15)
    # alpha != pi/2: Young's gamma_SL = gamma_s - gamma_l cos(alpha) under the drop (tests/test_surface_law.py)
    assert na.linear_angle(s.replace(contact_angle=1.2)) == pytest.approx(
        math.pi - 2 * s.gamma_l * math.sin(1.2) / (2 * s.gamma_s - s.gamma_l * math.cos(1.2)), rel=1e-15)
    assert na.neumann_angle(s) == pytest.approx(math.pi - 2 * math.asin(0.8), rel=1e-15)
    assert na.neumann_angle(s.replace(gamma_l=2 * s.gamma_s)) == pytest.approx(0.0, abs=1e-15)
    with pytest.raises(ValueError, match="gamma_sl"):  # Young's gamma_SL < 0: no partial wetting
        na.neumann_angle(s.replace(contact_angle=0.3))
    with pytest.raises(ValueError, match="no Neumann triangle"):
        na.neumann_angle(s.replace(gamma_l=2.01 * s.gamma_s))
    for x in (1e-2, 1e-3):
        t = s.replace(gamma_l=x * s.gamma_s)
        assert abs(na.neumann_angle(t) - na.linear_angle(t)) == pytest.approx(x**3 / 24, rel=1e-3)
    with pytest.raises(ValueError, match="linear theory"):
        na.linear_angle(s.replace(gamma_l=3.2 * s.gamma_s))


def test_ridge_height_estimate():
    """zeta(R) = 0.25 gamma_l sin(alpha)/(mu g_inf) (paper, after eq. eshelbyfinal); at lam = 1, g_inf = 1."""
    assert na.ridge_height_estimate(PAPER_SCENE) == pytest.approx(0.25 * 48e-3 / 1e3, rel=1e-15)
    s = PAPER_SCENE.replace(stretch=1.5, contact_angle=1.0)
    assert na.ridge_height_estimate(s) == pytest.approx(
        float(0.25 * s.gamma_l * mp.sin(1.0) / (s.shear_modulus * paper_g_inf(1.5))), rel=1e-14)
