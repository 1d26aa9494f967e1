"""The incremental profile, eq. (solution): softridge.incremental.profile against independent references.

References (each test names its own):
* tests/data/profile_reference.json, written by tests/data/make_profile_reference.py (mpmath, paper's
  appendix g at 50 digits, original integrand, no closed-form subtraction; see its docstring);
* Weber-Schafheitlin closed forms checked against mpmath (hyp2f1 and quadosc);
* the half-space without surface tension (gamma_s -> 0), a 2F1 closed form (Weber-Schafheitlin);
* exact symmetries/limits: sin(alpha) scaling, lam = 1 continuity, thick layer -> half-space.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest

from softridge import PAPER_SCENE, Scene
from softridge.incremental import g_inf, profile, ridge_height

REF = json.loads((Path(__file__).parent / "data" / "profile_reference.json").read_text())
RHO = PAPER_SCENE.drop_radius


# ---- closed forms ----------------------------------------------------------------------------------
def test_weber_schafheitlin_form_vs_mpmath():
    """Reference: mpmath.quadosc of int J0(ux) J2(u) / u du (the closed form w1 the quadrature subtracts)."""
    from softridge._hankel import closed_form as cf

    mp.mp.dps = 15
    ref = mp.quadosc(lambda u: mp.besselj(0, u * 0.5) * mp.besselj(2, u) / u, [0, mp.inf], period=4 * mp.pi)
    assert abs(cf.w1(0.5) - float(ref)) <= 1e-13
    for x in (0.0, 0.1, 0.7, 0.999, 1 - 1e-12, 1.0, 1 + 1e-12, 1.5, 50.0):
        assert cf.w1(x) == (0.5 * (1 - x) * (1 + x) if x < 1 else 0.0)


def test_cosine_integral_and_beat_closed_form_vs_mpmath():
    """Reference: mpmath.ci, and mpmath.quadosc of C/(pi sqrt x) int_U^inf cos(eps u) / u^3 du (the
    leading beat term the rotated tail subtracts and adds back in closed form)."""
    from softridge._hankel import closed_form as pk

    mp.mp.dps = 30
    for a in (1e-9, 0.1, 1.0, 1.999, 2.0, 2.001, 3.7, 10.0, 47.0, 1e3, 1e5):
        assert abs(pk.cos_integral(a) - float(mp.ci(a))) <= 1e-15 * max(1.0, abs(math.log(a))), a
    for eps, u0, cc, x in ((0.0, 30.0, 1.0, 1.0), (1e-6, 178.2, 89.1, 1.0 - 1e-6), (0.1, 1782.0, 891.0, 1.1),
                           (0.7, 60.0, 30.0, 0.3)):
        if eps >= 0.1:
            ref = mp.quadosc(lambda u: mp.cos(eps * u) / u**3, [u0, mp.inf], omega=eps)
        else:  # slow: dominated by u ~ u0; panels doubling in u
            ref = mp.quad(lambda u: mp.cos(eps * u) / u**3, [u0 * 2**k for k in range(40)] + [mp.inf])
        ref = cc / (mp.pi * mp.sqrt(x)) * ref
        val, bound = pk.beat_lead(eps, u0, cc, x)
        assert abs(val - float(ref)) <= max(1e-14 * abs(float(ref)), bound), (eps, u0)
        assert bound <= 1e-12 * cc / u0**2  # the rounding bound stays small on the scale of Z
    mp.mp.dps = 15


def test_sine_integral_and_full_kernel_beat_closed_form_vs_mpmath():
    """Reference: mpmath.si, and mpmath quadrature of -(1/(pi sqrt x)) Re int_U^inf exp(i eps u)
    (1/u^2 + (i beta - C)/u^3) du (the leading beat terms of the whole kernel 1/(u + C) that the rotated
    tail removes and adds back in closed form)."""
    from softridge._hankel import closed_form as pk

    mp.mp.dps = 20
    for a in (1e-9, 0.1, 1.0, 1.999, 2.0, 2.001, 3.7, 10.0, 47.0, 1e3):
        ci, si = pk.sin_cos_integral(a)
        assert abs(si - float(mp.si(a))) <= 1e-15 * max(1.0, abs(float(mp.si(a)))), a
        assert abs(ci - float(mp.ci(a))) <= 1e-15 * max(1.0, abs(math.log(a))), a
    for eps, u0, cc, x, form in ((0.0, 30.0, 1.0, 1.0, 0), (1e-6, 178.2, 89.1, 1.0 - 1e-6, 0),
                                 (0.004, 2000.0, 900.0, 1.004, 1), (0.1, 60.0, 30.0, 0.9, 0)):
        beta = pk.beat_beta(x, form)

        def f(u):
            return mp.re(mp.exp(1j * eps * u) * (1 / u**2 + (1j * beta - cc) / u**3))

        if eps > 0:  # doubling panels up to ~20 periods, then quadosc
            top = u0 * 2 ** math.ceil(math.log2(max(2.0, 40 * math.pi / (eps * u0))))
            edges = [u0 * 2**k for k in range(int(round(math.log2(top / u0))) + 1)]
            ref = mp.quad(f, edges) + mp.quadosc(f, [top, mp.inf], omega=eps)
        else:
            ref = mp.quad(f, [u0, mp.inf])
        ref = -ref / (mp.pi * mp.sqrt(x))
        val, bound = pk.beat_lead_full(eps, u0, cc, x, beta)
        assert abs(val - float(ref)) <= max(1e-14 * abs(float(ref)), bound), (eps, u0, val, float(ref))
        assert bound <= 1e-13 / u0
    mp.mp.dps = 15


# ---- the mpmath reference table ---------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(REF["cases"]))
def test_profile_vs_mpmath_reference(name):
    """Reference: tests/data/profile_reference.json (mpmath, independent method; see the generator)."""
    case = REF["cases"][name]
    scene = Scene(**case["scene"])
    x = np.array([float(p["x"]) for p in case["points"]])
    zref = np.array([p["zeta"] for p in case["points"]])
    eref = np.array([p["ref_error"] for p in case["points"]])
    res = profile(scene, x * scene.drop_radius, rtol=1e-9)
    scale = np.abs(zref).max()
    assert np.all(eref <= 1e-11 * scale), "reference not accurate enough"
    dev = np.abs(res.zeta - zref)
    assert dev.max() <= 1e-9 * scale, (name, x[np.argmax(dev)], dev.max() / scale)
    # the error estimate is honest (covers the deviation) and meets the requested rtol
    assert np.all(dev <= res.error + eref + 1e-15 * scale), (name, dev / np.maximum(res.error, 1e-300))
    assert res.error.max() <= 1e-9 * max(scale, abs(res.height))
    tip = [i for i, p in enumerate(case["points"]) if p["x"] == "1"]
    if tip:
        assert abs(res.height - zref[tip[0]]) <= 1e-9 * scale


# ---- tip slopes and the opening angle ---------------------------------------------------------------
def test_tip_slopes_vs_finite_differences_and_theta():
    """Reference: one-sided difference quotients q(d) = (zeta(rho) - zeta(rho -+ d)) / (-+d) of the
    profile itself, extrapolated to d -> 0 with the model q = s + a d ln d + b d (the curvature is
    log-singular at the tip); the linear opening angle pi - gamma_l sin(alpha)/gamma_s (paper, below
    eq. (solution))."""
    for scene in (PAPER_SCENE, PAPER_SCENE.replace(stretch=1.5, contact_angle=1.0)):
        res = profile(scene, [RHO], rtol=1e-10)
        ds = 1e-6 * RHO * np.array([1.0, 2.0, 4.0])
        z0 = res.zeta[0]
        zin = profile(scene, RHO - ds, rtol=1e-10).zeta
        zout = profile(scene, RHO + ds, rtol=1e-10).zeta
        basis = np.column_stack([np.ones(3), ds * np.log(ds / RHO), ds / RHO])
        s_in = np.linalg.solve(basis, (z0 - zin) / ds)[0]
        s_out = np.linalg.solve(basis, (zout - z0) / ds)[0]
        assert abs(s_in - res.slope_inner) <= 1e-5 * abs(res.slope_inner), (s_in, res.slope_inner)
        assert abs(s_out - res.slope_outer) <= 1e-5 * abs(res.slope_outer), (s_out, res.slope_outer)
        expected = math.pi - scene.gamma_l * math.sin(scene.contact_angle) / scene.gamma_s
        assert abs(res.theta - expected) <= 1e-9 and res.theta_expected == expected
        assert res.slope_error <= 1e-9


# ---- limits -----------------------------------------------------------------------------------------
def _zeta_no_surface_tension(scene, x):
    """Half-space, gamma_s = 0: zeta = -gamma_l sin(a) / (2 mu g_inf) * I(x), I = int J0(ux) J2(u) du
    = 2F1(3/2, -1/2; 1; x^2) (x < 1), -2F1(3/2, 3/2; 3; 1/x^2) / (8 x^3) (x > 1) (Weber-Schafheitlin)."""
    mp.mp.dps = 30
    x = mp.mpf(x)
    if x < 1:
        i = mp.hyp2f1(1.5, -0.5, 1, x**2)
    else:
        i = -mp.hyp2f1(1.5, 1.5, 3, 1 / x**2) / (8 * x**3)
    return -scene.gamma_l * math.sin(scene.contact_angle) / (2 * scene.shear_modulus * g_inf(scene.stretch)) * float(i)


def test_no_surface_tension_closed_form_vs_mpmath():
    """Reference: mpmath.quadosc of int J0(ux) J2(u) du, to check the 2F1 form used below."""
    mp.mp.dps = 15
    for x, period in ((0.5, 4 * mp.pi), (2.0, 2 * mp.pi)):
        ref = mp.quadosc(lambda u: mp.besselj(0, u * x) * mp.besselj(2, u), [0, mp.inf], period=period)
        sc = PAPER_SCENE
        closed = _zeta_no_surface_tension(sc, x) * (-2 * sc.shear_modulus / sc.gamma_l)
        assert abs(closed - float(ref)) <= 1e-11


def test_small_gamma_s_tends_to_the_no_tension_half_space():
    """Reference: the gamma_s = 0 closed form above (away from the tip, error O(l_s/rho)) and the
    logarithmic growth of the tip height, d zeta(rho) / d ln C = gamma_l / (2 pi mu g_inf)."""
    base = PAPER_SCENE.replace(thickness=math.inf, stretch=1.2)
    cc0 = 2 * base.shear_modulus * g_inf(1.2) * RHO
    xs = np.array([0.5, 2.0])
    ref = np.array([_zeta_no_surface_tension(base, x) for x in xs])
    devs, heights = [], []
    for cc in (1e3, 1e4):
        sc = base.replace(gamma_s=cc0 / cc)
        res = profile(sc, np.append(xs * RHO, RHO), rtol=1e-6)
        devs.append(np.abs(res.zeta[:2] - ref).max() / np.abs(ref).max())
        heights.append(res.height)
        assert np.all(np.isfinite(res.zeta)) and res.max_error <= 1e-6 * res.height
    assert devs[1] <= 1e-3 and devs[1] <= devs[0] / 5  # converges like 1/C
    slope = (heights[1] - heights[0]) / math.log(10)
    expected = base.gamma_l / (2 * math.pi * base.shear_modulus * g_inf(1.2))
    assert abs(slope / expected - 1) <= 0.005  # measured 1.2e-3


def test_thick_layer_and_half_space_flag():
    """Reference: the same code's half-space (thickness = inf) result; a 1 m thick layer differs by
    O((rho/H)^2) (the drop's net normal load is zero; measured 1e-9); half_space=True equals
    thickness=inf exactly."""
    r = np.array([0.0, 0.5, 1.0, 1.5]) * RHO
    half = profile(PAPER_SCENE.replace(thickness=math.inf), r)
    flag = profile(PAPER_SCENE, r, half_space=True)
    assert np.array_equal(half.zeta, flag.zeta) and flag.half_space
    assert any("half-space" in s for s in flag.neglected)
    thick = profile(PAPER_SCENE.replace(thickness=1.0), r)
    assert np.abs(thick.zeta - half.zeta).max() <= (RHO / 1.0) ** 2 * half.height


def test_lam_one_continuity():
    """Reference: continuity of eq. (solution) in lam (lam = 1 is a removable 0/0 of the appendix g)."""
    r = np.array([0.0, 0.7, 1.0, 1.0 + 1e-6, 2.0]) * RHO
    z = [profile(PAPER_SCENE.replace(stretch=lam), r).zeta for lam in (1 - 1e-10, 1.0, 1 + 1e-10)]
    scale = np.abs(z[1]).max()
    assert np.abs(z[0] - z[1]).max() <= 2e-10 * scale  # measured 2.8e-11 (|d ln zeta / d lam| ~ 0.3)
    assert np.abs(z[2] - z[1]).max() <= 2e-10 * scale


def test_contact_angle_scales_normal_load_and_metadata():
    """Reference: eq. (solution) is linear in gamma_l sin(alpha); the tangential part is neglected."""
    r = np.array([0.2, 1.0, 1.7]) * RHO
    a = profile(PAPER_SCENE, r)
    alpha = 2.0
    b = profile(PAPER_SCENE.replace(contact_angle=alpha), r)
    assert np.allclose(b.zeta, math.sin(alpha) * a.zeta, rtol=1e-13, atol=0)
    assert any("tangential" in s for s in b.neglected)
    assert b.metadata["tangential_load_neglected"] == pytest.approx(PAPER_SCENE.gamma_l * math.cos(alpha))


@pytest.mark.parametrize("changes", [dict(stretch=0.67), dict(stretch=3.0), dict(thickness=0.1e-6),
                                     dict(thickness=10.0)])
def test_hard_scenes_are_stable(changes):
    """Reference: the linear opening angle and finiteness/smallness of the error estimate; zeta -> 0
    far away (r = 30 rho), zeta(rho) is the maximum."""
    sc = PAPER_SCENE.replace(**changes)
    r = np.array([0.0, 0.5, 1.0 - 1e-6, 1.0, 1.0 + 1e-6, 3.0, 30.0]) * RHO
    # H = 0.1 um << l_s: asked at 1e-8
    rtol = 1e-8 if changes.get("thickness", 1.0) < 1e-6 else 1e-9
    res = profile(sc, r, rtol=rtol)
    assert np.all(np.isfinite(res.zeta)) and np.all(res.error <= rtol * res.height)
    assert res.zeta[3] == pytest.approx(res.height, rel=1e-12)
    assert np.argmax(res.zeta) == 3
    assert abs(res.zeta[-1]) <= 1e-3 * res.height
    assert abs(res.theta - (math.pi - sc.gamma_l / sc.gamma_s)) <= 1e-9


def test_ridge_height_matches_profile():
    """Reference: profile(...).height (same quantity, independent call path)."""
    sc = PAPER_SCENE.replace(stretch=1.5)
    assert ridge_height(sc) == pytest.approx(profile(sc, RHO).height, rel=1e-12)


def test_result_shape_scalar_and_frozen():
    """Reference: the API contract (shape kept, read-only arrays, frozen result)."""
    res = profile(PAPER_SCENE, RHO)
    assert res.zeta.shape == () and res.r.shape == ()
    res2 = profile(PAPER_SCENE, np.full((2, 3), RHO))
    assert res2.zeta.shape == (2, 3)
    with pytest.raises(ValueError):
        res2.zeta[0, 0] = 1.0
    with pytest.raises(Exception):
        res2.height = 1.0


@pytest.mark.parametrize("r,rtol,msg", [(-1e-3, 1e-9, "r must be"), (math.nan, 1e-9, "r must be"),
                                        (math.inf, 1e-9, "r must be"), ("abc", 1e-9, "r must be"),
                                        (1e-3, 1e-15, "rtol"), (1e-3, 0.1, "rtol"), (1e-3, "x", "rtol")])
def test_validation(r, rtol, msg):
    """Reference: the API contract (ValueError naming the parameter and bound)."""
    with pytest.raises(ValueError, match=msg):
        profile(PAPER_SCENE, r, rtol=rtol)


def test_light_import():
    """Reference: the project rule that softridge.incremental does not import numba."""
    code = "import sys, softridge.incremental as s; s.profile; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_vanishing_gamma_s_tends_to_the_no_tension_half_space():
    """Reference: the gamma_s = 0 closed form (Weber-Schafheitlin 2F1, ``_zeta_no_surface_tension``) away
    from the tip, whose deviation falls like 1/C (measured 2.51/C), and the tip height's logarithmic
    growth d zeta(rho) / d ln C = gamma_l / (2 pi mu g_inf), up to C = rho g_inf / l_s = 1e10 (gamma_s
    ~ 3e-12 N/m): the whole kernel on the real axis has no cancellation to lose digits to."""
    base = PAPER_SCENE.replace(thickness=math.inf, stretch=1.2)
    cc0 = 2 * base.shear_modulus * g_inf(1.2) * RHO
    xs = np.array([0.5, 2.0])
    ref = np.array([_zeta_no_surface_tension(base, x) for x in xs])
    heights = []
    for cc in (1e8, 1e10):
        res = profile(base.replace(gamma_s=cc0 / cc), np.append(xs * RHO, RHO))
        assert np.abs(res.zeta[:2] - ref).max() <= 3.0 / cc * np.abs(ref).max()
        assert res.max_error <= 1e-9 * res.height
        heights.append(res.height)
    slope = (heights[1] - heights[0]) / math.log(100.0)
    expected = base.gamma_l / (2 * math.pi * base.shear_modulus * g_inf(1.2))
    assert abs(slope / expected - 1) <= 1e-7  # measured 7e-9