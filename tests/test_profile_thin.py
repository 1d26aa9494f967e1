"""Thin layers (h/rho down to 1e-7 and below): the contour mode of the incremental profile
(softridge._hankel.thin).

References, each independent of the contours:
- the pole-free height: the argument principle on the appendix formula for g (numpy transcription here,
  scaled by exp(-(1 + lam^3) z); the lam = 1 limit (cosh 2z + 2z^2 + 1)/(sinh 2z - 2z));
- the real-axis mode of the same package (Gauss-Legendre on [0, U0], no contour) where it still works;
- the tip quadrature of softridge._hankel.tip (tip_parts: ring + pressure, 16-point panels to
  25 rho/(h min(1, lam^3)) and Hankel expansions beyond; another code);
- the thin-film limit, derived here: with g = 3/(2 x^3) (1 + 1.8 x^2 + O(x^4)) (small-x expansion of the
  lam = 1 kernel) and the beat part -1/(pi u) of J0(u) J2(u) at x = 1 (Hankel's expansions), Z(1) =
  -(1/pi) int_0^inf u^2 du / (u^4 + 1.8 B eta^2 u^2 + B), B = 1.5 rho/(l_s eta^3), i.e.
  zeta(rho) = gamma_l sin(alpha) rho / (2 sqrt(2) gamma_s u_c) (1 - 0.45 (eta u_c)^2), u_c = B^(1/4)
  (int s^4/(s^4 + 1)^2 ds / int s^2/(s^4 + 1) ds = 1/4), up to O((eta u_c)^4, 1/u_c^2).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import softridge._hankel.problem as P
from softridge import Scene
from softridge._hankel.thin import pole_free_height
from softridge.incremental import profile, ridge_height, tip_parts
from softridge.material import BIOT_STRETCH

X = np.concatenate([np.linspace(0.0, 3.0, 31), [1 - 1e-6, 1 + 1e-6, 1 - 1e-3, 1 + 1e-3, 0.9999, 1.0001, 5.0]])


def _h_entire(z, beta, lam):
    """z den + beta num of g = num / den (appendix formula), both times exp(-(1 + k) z): zeros = poles of k."""
    if lam == 1.0:
        e = np.exp(-2 * z)
        num = (1 + e * e) / 2 + 2 * z * z * e + e
        den = (1 - e * e) / 2 - 2 * z * e
    else:
        k = lam**3
        e1, ek = np.exp(-2 * z), np.exp(-2 * k * z)
        ss, cc = (1 - e1) * (1 - ek) / 4, (1 + e1) * (1 + ek) / 4
        num = -(k**4 + 6 * k**2 + 1) * ss + (k**4 + 2 * k**2 + 5) * k * cc - 4 * (k**3 + k) * np.exp(-(1 + k) * z)
        den = 2 * lam**4 * (k**2 - 1) * (k * (1 - e1) * (1 + ek) - (1 + e1) * (1 - ek)) / 4
    return z * den + beta * num


def _zeros_in(beta, lam, x1, y, n=40000):
    """Number of zeros of _h_entire in [-1e-4, x1] x [0, y] (argument principle; None if a step is too big):
    the box straddles the imaginary axis, where k (odd in u) has zeros too."""
    xs = np.concatenate([np.linspace(-1e-4, 1e-6, 2000), np.geomspace(1e-6, 1.0, n // 2)[1:],
                         np.linspace(1.0, x1, n // 2)[1:]])
    ys = np.linspace(0.0, y, n)
    path = np.concatenate([xs + 0j, x1 + 1j * ys, xs[::-1] + 1j * y, -1e-4 + 1j * ys[::-1]])
    h = _h_entire(path, beta, lam)
    d = np.angle(h[1:] / h[:-1])
    if np.abs(d).max() > 1.0:
        return None
    return round(d.sum() / (2 * np.pi))


@pytest.mark.parametrize("lam", [BIOT_STRETCH + 1e-3, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0])
def test_k_has_no_pole_below_twice_the_contour_height(lam):
    """Reference: the argument principle (module docstring) on [-1e-4, 60] x [0, 2 T_z] (60 > x_h)."""
    for beta in (1e-9, 1e-6, 1e-3, 0.1 / lam**2, 1.0, 100.0, 1e4):
        tz = pole_free_height(beta, lam)
        assert _zeros_in(beta, lam, 60.0, 2.0 * tz) == 0, (lam, beta, tz)
    # and the test sees a pole: the thin-film one at Im z ~ 0.7 (1.5 beta)^(1/4) / lam is inside a taller box
    assert _zeros_in(1e-6, lam, 60.0, 3.0 * 0.7 * (1.5e-6) ** 0.25 / lam) >= 1


def _scene(mu, gs, H, rho, lam, alpha=math.pi / 2):
    return Scene(shear_modulus=mu, thickness=H, gamma_s=gs, gamma_l=48e-3, drop_radius=rho, stretch=lam,
                 contact_angle=alpha)


@pytest.mark.parametrize("lam", [0.7, 1.0, 1.5, 3.0])
def test_contours_match_the_real_axis_mode(lam, monkeypatch):
    """Reference: the real-axis mode (U_THIN raised so the same scene takes it), h/rho = 1e-4."""
    scene = _scene(1e6, 20e-3, 1e-7 * lam**2, 1e-3, lam)  # l_s = 10 nm, h = 100 nm, rho = 1 mm
    assert P.Problem(scene, False).thin
    thin = profile(scene, X * 1e-3, rtol=1e-12)
    monkeypatch.setattr(P, "U_THIN", math.inf)
    real = profile(scene, X * 1e-3, rtol=1e-9)
    assert np.all(np.abs(thin.zeta - real.zeta) <= thin.error + real.error)
    assert thin.max_error <= 1e-12 * abs(thin.height)
    assert abs(thin.height - real.height) <= thin.height_error + real.height_error
    assert abs(thin.slope_inner - real.slope_inner) <= thin.slope_error + real.slope_error
    assert abs(thin.slope_outer - real.slope_outer) <= thin.slope_error + real.slope_error


def test_thin_height_matches_the_tip_quadrature():
    """Reference: tip_parts (ring + pressure), an independent quadrature, ~1e-10 relative."""
    for lam in (1.0, 2.0):
        scene = _scene(1e6, 20e-3, 1e-6 * lam**2, 2e-3, lam)  # h/rho = 5e-4, l_s = 10 nm
        assert P.Problem(scene, False).thin
        parts = tip_parts(scene)
        h = ridge_height(scene, rtol=1e-12)
        assert h == pytest.approx(parts["ring"] + parts["pressure"], rel=1e-10)


@pytest.mark.parametrize("H, rho", [(5e-11, 5e-5), (5e-11, 5e-4), (5e-12, 5e-5)])
def test_thin_film_limit(H, rho):
    """Reference: the thin-film limit with its first correction (module docstring); h/rho = 1e-6, 1e-7,
    h/l_s = 1e-8, 1e-9 (eta u_c ~ 0.01)."""
    mu, gs = 10.0, 0.1
    scene = _scene(mu, gs, H, rho, 1.0)
    ls = gs / (2 * mu)
    eta = H / rho
    uc = (1.5 * (rho / ls) / eta**3) ** 0.25
    lead = 48e-3 * rho / (2 * math.sqrt(2) * gs * uc) * (1 - 0.45 * (eta * uc) ** 2)
    res = profile(scene, [rho], rtol=1e-12)
    assert res.height == pytest.approx(lead, rel=2e-6)
    assert res.height_error <= 1e-12 * res.height


def test_issue_thin_scene_is_served_and_matches_the_real_axis(monkeypatch):
    """l_s = 10 nm, H = 10 nm, rho = 1 mm (h/rho = 1e-5, refused by the real-axis mode, U0 = 2.3e6):
    served at the default rtol and at 1e-12, within both estimates of the real-axis mode's tip run (its
    U0 limit lifted for this test)."""
    scene = _scene(1e6, 20e-3, 1e-8, 1e-3, 1.0)
    res = profile(scene, X * 1e-3)
    tight = profile(scene, X * 1e-3, rtol=1e-12)
    assert np.all(np.isfinite(res.zeta)) and res.max_error <= 1e-9 * abs(res.height)
    assert np.all(np.abs(res.zeta - tight.zeta) <= res.error + tight.error)
    monkeypatch.setattr(P, "U_THIN", math.inf)
    monkeypatch.setattr(P, "U0_MAX", 1e7)
    h_real = ridge_height(scene, rtol=1e-9)
    assert abs(h_real - tight.height) <= tight.height_error + 1e-9 * abs(h_real)


@pytest.mark.parametrize("h_over_rho", [1e-6, 1e-7])
def test_very_thin_physical_layers_are_served(h_over_rho):
    """H = 0.1 l_s (the bottom of the physical domain) under drops with h/rho = 1e-6, 1e-7: served at rtol
    1e-12, the estimate of the default run covering its difference to it."""
    ls = 1e-8
    scene = _scene(1e6, 2 * 1e6 * ls, 0.1 * ls, 0.1 * ls / h_over_rho, 1.0)
    rho = scene.drop_radius
    tight = profile(scene, X * rho, rtol=1e-12)
    res = profile(scene, X * rho)
    assert np.all(np.abs(res.zeta - tight.zeta) <= res.error + tight.error)
    assert tight.max_error <= 1e-12 * abs(tight.height)


@pytest.mark.parametrize("lam", [BIOT_STRETCH + 1e-3, 0.8, 1.0, 1.05, 1.5, 3.0, 5.0])
def test_truncation_model_bounds_g_minus_g_inf(lam):
    """Reference: the appendix formula at 80 digits (tests/mp_appendix.py): beyond x1 the truncation
    model 2 d1 (x/x1)^2 exp(-2 m (x - x1)) of problem.Problem._gdiff is >= |g - g_inf| (up to x1 + 2.4 x1)."""
    import mpmath as mp
    from mp_appendix import g_appendix

    from softridge import PAPER_SCENE

    prob = P.Problem(PAPER_SCENE.replace(stretch=lam, thickness=1e-5), False)
    with mp.workdps(60):
        L = mp.mpf(lam)
        ginf = (L**9 + L**6 + 3 * L**3 - 1) / (2 * (L**7 + L**4))
        for i in range(1, 60):
            x = prob._x1 * (1 + 0.04 * i)
            assert float(abs(g_appendix(x, lam, 80) - ginf)) <= prob._gdiff(x), (lam, x)
