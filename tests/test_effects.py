"""Tests of softridge.effects and ``softridge explain``.

Every "computed" impact is checked against an independent computation or a limit:
* the tangential coupling chi against a 60-digit mpmath solve of the incremental equations written here
  with a different basis (cosh/sinh), whose normal response must reproduce the paper's appendix g;
* the half-space tip integrals against closed forms through Neumann's product integral and
  Int_0^inf J0(x)/(x + a) dx = (pi/2)(H0(a) - Y0(a)) (Struve functions, scipy.special);
* ring + pressure against the profile engine (softridge.incremental.ridge_height, another method);
* the plane-strain height against the thin-film closed form Int x^2/(a + b x^4) dx = pi a^(-1/4) b^(-3/4)/(2 sqrt 2);
* limits: thickness impact -> 0 as H -> inf, curvature impact -> 0 as rho -> inf; Cerruti (no vertical
  response of the unstretched half-space to a tangential load).
"""

from __future__ import annotations

import json
import math

import mpmath as mp
import numpy as np
import pytest
from scipy import integrate, special
from typer.testing import CliRunner

from softridge import nonlinear_approx as na
from softridge.cli import app
from softridge._hankel.tip import _Tip
from softridge.commands._support import parse_tolerance
from softridge.effects import EFFECT_NAMES, MODEL_LADDER, assess
from softridge.incremental import (plane_strain_height, tangential_coupling, tangential_coupling_half_space,
                                   tip_parts)
from softridge.incremental import ridge_height
from softridge.scene import PAPER_SCENE

S = PAPER_SCENE


def _inside_fast_domain(lam):
    """The paper's scene inside the fast nonlinear model's served domain (softridge.fast_nonlinear.DOMAIN):
    gamma_l/2gamma_s = 0.8 (or 0.02 below the domain's top), lam clamped to the domain's stretch range."""
    from softridge.fast_nonlinear import DOMAIN

    q = min(0.8, DOMAIN["gamma_l/2gamma_s"][1] - 0.02)
    lo, hi = DOMAIN["stretch"]
    return S.replace(gamma_l=2 * q * S.gamma_s, stretch=min(max(lam, lo), hi))


def _fast_covers(scene):
    from softridge.fast_nonlinear import OutOfDomain, check_domain

    try:
        check_domain(scene)
    except OutOfDomain:
        return False
    return True


# ---- independent reference: the incremental plane-wave problem in mpmath (cosh/sinh basis) -------------
def _mp_response(x, lam):
    """(zeta per normal load, zeta per tangential load) of the layer, k = mu = 1, at 60 digits.

    psi = sum c_j {cosh z, sinh z, cosh Lz, sinh Lz}, u_x = psi', u_z = -i psi; base psi = psi' = 0;
    t_x = lam^-4 (psi'' + psi), t_z = -i [2 lam^-4 psi' + lam^2 psi' - lam^-4 psi'''].
    """
    with mp.workdps(60 + int(float(lam) ** 3 * float(x) / 2.3)):  # cosh(L x) must not swamp the LU
        lam = mp.mpf(lam)
        L = lam**3
        h = mp.mpf(x)

        def f(j, z, d):
            a = 1 if j < 2 else L
            even = j % 2 == 0
            val = mp.cosh(a * z) if (d % 2 == 0) == even else mp.sinh(a * z)
            return a**d * val

        rows = [[f(j, 0, 0) for j in range(4)], [f(j, 0, 1) for j in range(4)],
                [lam**-4 * (f(j, h, 2) + f(j, h, 0)) for j in range(4)],
                [-1j * (2 * lam**-4 * f(j, h, 1) + lam**2 * f(j, h, 1) - lam**-4 * f(j, h, 3)) for j in range(4)]]
        m = mp.matrix(rows)
        out = []
        for rhs in ([0, 0, 0, 1], [0, 0, 1, 0]):
            c = mp.lu_solve(m, mp.matrix(rhs))
            out.append(-1j * sum(c[j] * f(j, h, 0) for j in range(4)))
        return [mp.mpc(v) for v in out]


def _mp_g(x, lam):
    """The paper's appendix formula for g(x, lam), evaluated at 60 digits."""
    with mp.workdps(60 + int(float(lam) ** 3 * float(x) / 2.3)):
        lam = mp.mpf(lam)
        k = lam**3
        x = mp.mpf(x)
        num = (-(k**4 + 6 * k**2 + 1) * mp.sinh(x) * mp.sinh(k * x)
               + k * (k**4 + 2 * k**2 + 5) * mp.cosh(x) * mp.cosh(k * x) - 4 * (k**3 + k))
        den = 2 * lam**4 * (k**2 - 1) * (k * mp.sinh(x) * mp.cosh(k * x) - mp.cosh(x) * mp.sinh(k * x))
        return num / den


@pytest.mark.parametrize("lam", [0.8, 1.5, 3.0])
def test_incremental_system_reproduces_paper_g(lam):
    """The mpmath system's normal response is 1/(2 k g): the equations used for chi are the paper's."""
    for x in (0.05, 0.7, 3.0, 12.0):
        znn, _ = _mp_response(x, lam)
        assert abs(float(mp.re(1 / (2 * _mp_g(x, lam) * znn))) - 1.0) < 1e-12


@pytest.mark.parametrize("lam", [0.7, 0.8, 1.0, 1.5, 3.0])
def test_tangential_coupling_against_mpmath(lam):
    """chi = i Z_nt / Z_nn against the 60-digit cosh/sinh solve (lam = 1 referenced at 1 + 1e-15)."""
    lam_ref = lam if lam != 1.0 else 1.0 + 1e-15
    xs = np.array([2e-3, 1e-2, 0.1, 0.5, 1.0, 2.0, 5.0, 15.0])
    chi = tangential_coupling(xs, lam)
    for x, c in zip(xs, chi):
        znn, znt = _mp_response(x, lam_ref)
        ref = float(mp.re(1j * znt / znn))
        assert abs(c - ref) <= 1e-6 * abs(ref) + 1e-13, (x, c, ref)


def test_tangential_coupling_limits_and_cerruti():
    """Large x: (lam^3 - 1)/(lam^3 + 1) (half-space, derived by hand); small x: 3/(2x) (thin film,
    lubrication flux h^2 tau lam^4/(2 mu)); lam = 1 half-space: 0 (Cerruti, 1 - 2 nu = 0)."""
    for lam in (0.7, 1.2, 1.5, 3.0):
        L = lam**3
        assert tangential_coupling(60.0, lam) == pytest.approx((L - 1) / (L + 1), rel=1e-12)
        assert tangential_coupling(1e-2, lam) == pytest.approx(150.0, rel=2e-3)
    assert abs(tangential_coupling(30.0, 1.0)) < 1e-20
    assert tangential_coupling_half_space(1.0) == 0.0
    # the claim "no vertical response to a tangential load" is false for the prestretched half-space
    assert tangential_coupling_half_space(1.5) == pytest.approx(2.375 / 4.375, rel=1e-14)


def test_tangential_height_zero_for_unstretched_half_space_only():
    """Tangential ring on a half-space: 0 at lam = 1 (Cerruti), nonzero at lam = 1.5; 0 at alpha = pi/2."""
    s = S.replace(thickness=math.inf, contact_angle=1.0)
    assert tip_parts(s)["tangential"] == 0.0
    assert abs(tip_parts(s.replace(stretch=1.5))["tangential"]) > 1e-3 * tip_parts(s.replace(stretch=1.5))["ring"]
    assert tip_parts(S)["tangential"] == 0.0
    assert assess(S, "height").effect("tangential_force").impact == 0.0


def _I0(a):
    """Int_0^inf J0(x)/(x + a) dx = (pi/2)(H0(a) - Y0(a))."""
    return 0.5 * math.pi * (special.struve(0, a) - special.y0(a))


def _I1(a):
    """Int_0^inf J1(x)/(x + a) dx = 1/a + 1 - (pi/2)(H1(a) - Y1(a)) (by parts from _I0)."""
    return 1.0 / a + 1.0 - 0.5 * math.pi * (special.struve(1, a) - special.y1(a))


@pytest.mark.parametrize("lam", [1.0, 1.5])
def test_half_space_tip_integrals_against_struve_closed_forms(lam):
    """Neumann: J0^2 = (2/pi) Int_0^{pi/2} J0(2t cos th) dth, J0 J1 = (2/pi) Int J1(2t cos th) cos th dth."""
    tip = _Tip(S.replace(stretch=lam), half_space=True)
    c = tip.C
    opts = dict(limit=400, epsabs=0.0, epsrel=1e-13, points=[0.5 * math.pi * (1 - 1e-3)])  # log end at pi/2
    ring = integrate.quad(lambda th: _I0(2 * c * math.cos(th)) * 2 / math.pi, 0, math.pi / 2, **opts)[0]
    pres = integrate.quad(lambda th: math.cos(th) * (1 - _I1(2 * c * math.cos(th))) / c * 2 / math.pi,
                          0, math.pi / 2, **opts)[0]
    tang = integrate.quad(lambda th: math.cos(th) * _I1(2 * c * math.cos(th)) * 2 / math.pi, 0, math.pi / 2,
                          **opts)[0] * tangential_coupling_half_space(lam)
    assert tip.integral("ring") == pytest.approx(ring, rel=1e-10)
    assert tip.integral("pressure") == pytest.approx(pres, rel=1e-10)
    if lam != 1.0:
        assert tip.integral("tangential") == pytest.approx(tang, rel=1e-9)


@pytest.mark.parametrize("scene", [S, S.replace(stretch=1.5), S.replace(stretch=0.8, thickness=20e-6),
                                   S.replace(thickness=math.inf, stretch=1.2)])
def test_ring_plus_pressure_is_the_profile_engine_height(scene):
    """ring + pressure = eq. (solution) at r' = rho (the engine: corner closed forms + contour tail)."""
    p = tip_parts(scene)
    assert p["ring"] + p["pressure"] == pytest.approx(ridge_height(scene, rtol=1e-9), rel=1e-8)


def test_pressure_impact_is_the_pressure_only_part():
    """The Laplace-pressure impact (engine full height - ring only) equals the pressure-only integral."""
    for lam in (1.0, 1.5):
        s = S.replace(stretch=lam)
        e = assess(s, "height").effect("laplace_pressure")
        assert e.basis.startswith("computed")
        assert e.impact == pytest.approx(tip_parts(s)["pressure"], rel=1e-5)
        assert e.impact < 0  # the pressure pushes the ridge down


def test_thickness_impact_vanishes_for_thick_layers():
    """height(H) - height(inf) -> 0 as H -> inf (and equals minus the half-space height for a thin layer)."""
    h_inf = ridge_height(S.replace(thickness=math.inf))
    impacts = [abs(assess(S.replace(thickness=H), "height").effect("thickness").impact) for H in (80e-6, 1e-2, 1.0)]
    assert impacts[0] > impacts[1] > impacts[2]
    assert impacts[2] < 1e-2 * h_inf
    assert assess(S.replace(thickness=math.inf), "height").effect("thickness").impact == 0.0


def test_curvature_impact_vanishes_for_large_drops():
    """axisymmetric - plane-strain height -> 0 as rho -> inf (straight contact line)."""
    vals = [abs(assess(S.replace(drop_radius=r), "height").effect("curvature").impact) for r in (1.3e-3, 4e-3, 1.6e-2)]
    assert vals[0] > vals[1] > vals[2]
    assert vals[2] < 1e-4 * ridge_height(S)
    e = assess(S.replace(thickness=math.inf), "height").effect("curvature")
    assert e.impact is None and e.basis.startswith("not estimated")


def test_plane_strain_height_thin_film_closed_form():
    """h << gamma_s/mu: g ~ 3/(2 lam^4 x^3), so zeta(0) = (F/pi) Int x^2/(a + b x^4) dx, a = 3 mu/lam^4,
    b = gamma_s/h; = (F/pi) pi/(2 sqrt 2) a^(-1/4) b^(-3/4)."""
    for lam in (1.0, 1.3):
        s = S.replace(thickness=1e-12 * lam**2, stretch=lam)
        a = 3 * s.shear_modulus / lam**4
        b = s.gamma_s / s.prestretched_thickness
        ref = s.gamma_l / math.pi * math.pi / (2 * math.sqrt(2)) * a**-0.25 * b**-0.75
        assert plane_strain_height(s) == pytest.approx(ref, rel=2e-3)
    with pytest.raises(ValueError, match="half-space"):
        plane_strain_height(S.replace(thickness=math.inf))


@pytest.fixture
def no_fast(monkeypatch):
    """The fast nonlinear model refuses every scene (as outside its domain): the assessment's fallbacks."""
    import softridge.fast_nonlinear as fn

    def refuse(scene):
        raise fn.OutOfDomain("stub: every scene is outside the fast model's domain")

    monkeypatch.setattr(fn, "predict", refuse)


def test_theta_effects_exact_zeros_and_spread_indicator(no_fast):
    """theta at incremental order depends on none of H, rho, pressure, tangential load; outside the fast
    model's domain the nonlinearity is the spread of the closed forms (computed here from nonlinear_approx),
    labelled an indicator, with a note pointing to the FEM."""
    for lam in (1.0, 1.5):
        s = S.replace(stretch=lam)
        a = assess(s, "theta")
        for name in ("thickness", "curvature", "laplace_pressure", "tangential_force"):
            assert a.effect(name).impact == 0.0 and a.effect(name).basis.startswith("exact")
        vals = [na.linear_angle(s), na.neumann_angle(s), na.opening_angle(s)]
        e = a.effect("nonlinearity")
        assert e.impact == pytest.approx(max(vals) - min(vals), rel=1e-14)
        assert e.basis.startswith("indicator") and "not a measured error" in e.basis
        assert a.model == "linear" and not a.model_estimate("nonlinear").available
        assert any("fast nonlinear model does not cover" in n and "--fem" in n for n in a.notes)
        for name in ("shuttleworth", "wet_dry"):  # k1 = 0, alpha = pi/2 (tests/test_surface_law.py otherwise)
            assert a.effect(name).impact == 0.0 and a.effect(name).basis.startswith("exact")
        assert [e.name for e in a.effects] == list(EFFECT_NAMES)


def test_every_basis_is_labelled():
    prefixes = ("exact:", "computed:", "bound:", "reported:", "indicator:", "not estimated:")
    for s in (S, S.replace(stretch=1.5, contact_angle=1.2), S.replace(thickness=math.inf)):
        for q in ("theta", "height"):
            a = assess(s, q)
            for e in a.effects:
                assert e.basis.startswith(prefixes), e
                assert (e.impact is None) == e.basis.startswith("not estimated"), e
            for m in a.models:
                assert m.error is None or m.error >= 0


def _check_cheapest(a, q):
    order = [m.name for m in a.models]
    assert order == list(MODEL_LADDER[q])
    fitting = [m.name for m in a.models if m.fits and m.available]
    plane_ok = (q == "height" and a.model_estimate("fem-plane").available
                and abs(a.effect("curvature").impact) <= a.tolerance)
    assert a.model == (fitting[0] if fitting else "fem-plane" if plane_ok else "fem-axi")


def test_recommendation_is_the_cheapest_fitting_model():
    """With the fast nonlinear model (the paper's scene is inside its domain): every closed form's error is
    |fast - model| + the fast model's stated error; the recommendation is the cheapest model whose stated error
    fits; a tolerance below the fast model's own error falls back to the FEM reference, above it the FEM is
    never recommended.  Reference: softridge.fast_nonlinear.predict itself."""
    from softridge.fast_nonlinear import predict

    for lam in sorted({_inside_fast_domain(1.0).stretch, _inside_fast_domain(1.5).stretch}):
        s = _inside_fast_domain(lam)
        p = predict(s)
        for q, tols in (("theta", ("1%", "0.5deg", "5deg")), ("height", ("10%", "0.5%", "0.1um"))):
            for tol in tols:
                a = assess(s, q, tol)
                _check_cheapest(a, q)
                fast = a.model_estimate("nonlinear")
                own = p.error["theta" if q == "theta" else "height"]
                assert fast.available and fast.error == pytest.approx(own, rel=1e-12)
                if fast.fits:
                    assert not a.model.startswith("fem")
            a = assess(s, q, 0.5 * (p.error["theta"] if q == "theta" else p.error["height"]))
            assert a.model.startswith("fem") or a.model_estimate(a.model).fits, a.model
            assert a.model_estimate("nonlinear").fits is False
        a = assess(s, "theta", "1deg")
        for name in ("linear", "neumann", "approx"):
            m = a.model_estimate(name)
            assert m.error == pytest.approx(abs(p.theta - m.value) + p.error["theta"], rel=1e-12)
            assert m.basis.startswith("bound") and "fast" in m.basis
        nl = a.effect("nonlinearity")
        assert nl.impact == pytest.approx(p.theta - na.linear_angle(s), rel=1e-12) and nl.basis.startswith("computed")
        h = assess(s, "height").effect("nonlinearity")
        assert h.impact == pytest.approx(p.height - ridge_height(s), rel=1e-9) and h.basis.startswith("computed")


def test_recommendation_without_the_fast_model(no_fast):
    """Outside the fast model's domain (stub refusal): small load at lam = 1: the closed forms agree to < 1e-3
    deg, so 'linear' fits 0.01 deg; a model is never picked over a cheaper one that fits; an impossible
    tolerance falls back to the FEM reference."""
    s = S.replace(gamma_l=0.6e-3)  # gamma_l/(2 gamma_s) = 0.01
    a = assess(s, "theta", "0.01deg")
    assert a.model == "linear" and a.model_error < math.radians(0.01)
    for q, tol in (("height", "10%"), ("height", "0.5%"), ("theta", "1%"), ("height", "0.1um")):
        _check_cheapest(assess(S, q, tol), q)
    assert assess(S, "height", "10%").model == "estimate"       # 2.5 % off the incremental + the paper's 5 %
    assert assess(S, "height", "0.5%").model in ("fem-plane", "fem-axi")
    assert assess(S.replace(stretch=1.5), "height", "50%").model.startswith("fem")  # nonlinearity unknown


def test_tolerance_parsing_and_errors():
    assert parse_tolerance("1%") == ("relative", 0.01)
    kind, v = parse_tolerance("0.5deg")
    assert kind == "angle" and v == pytest.approx(math.radians(0.5))
    kind, v = parse_tolerance("0.1um")
    assert kind == "length" and v == pytest.approx(1e-7)
    for bad in ("5kg", "0.5", "-1%", "abc%", "0deg"):
        with pytest.raises(ValueError, match="--tolerance"):
            parse_tolerance(bad)
        with pytest.raises(ValueError, match="tolerance"):  # the library reads the same strings
            assess(S, "theta", bad)
    assert assess(S, "theta", "0.5deg").tolerance == pytest.approx(math.radians(0.5))
    assert assess(S, "theta", "1%").tolerance_text == "1%"
    with pytest.raises(ValueError, match="angle"):
        assess(S, "height", "0.5deg")
    with pytest.raises(ValueError, match="quantity"):
        assess(S, "volume")


runner = CliRunner()


def test_cli_explain_text_and_json():
    r = runner.invoke(app, ["explain", "--tolerance", "1%", "--stretch", "1.5", "--contact-angle", "60deg"])
    assert r.exit_code == 0, r.output
    for name in EFFECT_NAMES:
        assert name in r.output
    assert "recommended model:" in r.output and " um" in r.output and " deg" in r.output
    r = runner.invoke(app, ["explain", "--json", "--quantity", "height"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.output)
    (a,) = doc["results"]
    assert a["quantity"] == "height"
    assert a["recommended_model"] == ("nonlinear" if _fast_covers(S) else "incremental")  # the default inside its domain
    th = {e["name"]: e for e in a["effects"]}["thickness"]
    assert a["unit"] == doc["units"]["height"] == "um"  # display units: the impact is in um
    assert th["impact"] == pytest.approx((ridge_height(S) - ridge_height(S, half_space=True)) * 1e6, rel=1e-12)


@pytest.mark.parametrize("args, word", [
    (["--tolerance", "5kg"], "--tolerance"),
    (["--quantity", "volume"], "--quantity"),
    (["--quantity", "height", "--tolerance", "0.5deg"], "angle"),
    (["--stretch", "0.5"], "stretch"),
    (["--thickness", "-1um"], "--thickness"),
    (["--refinement", "2"], "--fem"),
])
def test_cli_explain_bad_input(args, word):
    r = runner.invoke(app, ["explain", *args])
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and word in lines[0], r.output


def test_fem_path_uses_the_fem_as_reference(monkeypatch):
    """With fem=True the nonlinearity becomes 'computed' (FEM - incremental) and the closed forms' errors
    are |theta_FEM - theta|; a FEM that does not converge leaves a note and the indicator (stub FEM)."""
    import types

    import softridge.fem as fem

    fake = types.SimpleNamespace(theta=math.radians(90.0), height=11e-6)
    monkeypatch.setattr(fem, "solve", lambda scene, **kw: fake)
    s = _inside_fast_domain(1.0)
    a = assess(s, "theta", "0.5deg", fem=True)
    assert a.effect("nonlinearity").basis.startswith("computed")
    assert a.effect("nonlinearity").impact == pytest.approx(fake.theta - na.linear_angle(s))
    assert a.model_estimate("neumann").error == pytest.approx(abs(fake.theta - na.neumann_angle(s)))
    b = assess(s, "height", "20%", fem=True)
    assert b.effect("nonlinearity").impact == pytest.approx(fake.height - ridge_height(s))
    assert b.model_estimate("fem-axi").value == fake.height

    def fail(scene, **kw):
        raise fem.FemConvergenceError("load continuation failed at 0.6", [])

    monkeypatch.setattr(fem, "solve", fail)
    a = assess(s, "theta", "0.5deg", fem=True)
    assert a.effect("nonlinearity").basis.startswith("computed: fast nonlinear")  # the fast model instead
    assert any("did not converge" in n for n in a.notes)


def test_no_neumann_triangle_means_no_indicator():
    """gamma_l > 2 gamma_s: Neumann has no answer and approx == linear at lam = 1, so the 'spread' would be 0:
    the nonlinearity must then be 'not estimated', never a zero error that makes 'linear' fit."""
    s = S.replace(gamma_l=70e-3)
    a = assess(s, "theta", "0.5deg")
    e = a.effect("nonlinearity")
    assert e.impact is None and e.basis.startswith("not estimated")
    assert a.model_estimate("linear").error is None and a.model != "linear"


@pytest.mark.parametrize("scene", [
    S.replace(gamma_s=1e-4),                                  # gamma_l/gamma_s = 480: no linear angle
    S.replace(stretch=0.67),                                  # just above the Biot point
    S.replace(stretch=3.0, contact_angle=0.3),
    S.replace(thickness=2e-6, contact_angle=2.8),             # thin layer, tangential load
    S.replace(thickness=math.inf, stretch=1 + 1e-10, contact_angle=1.0),
])
def test_hard_scenes_give_labelled_finite_answers(scene):
    """Stability: every impact is finite or None (with a 'not estimated' basis), never NaN."""
    for q in ("theta", "height"):
        a = assess(scene, q)
        for e in a.effects:
            assert e.impact is None or math.isfinite(e.impact), e
        for m in a.models:
            assert m.value is None or math.isfinite(m.value), m
            assert m.error is None or math.isfinite(m.error), m
    p = tip_parts(scene)
    assert all(math.isfinite(v) for v in p.values())


def test_tangential_height_is_a_curvature_effect():
    """Plane strain: the tangential response is odd about the tip, so it cannot change the height; hence on a
    layer the axisymmetric tangential impact must vanish like 1/rho (rho * impact -> const)."""
    for lam in (1.0, 1.5):
        vals = [r * tip_parts(S.replace(drop_radius=r, stretch=lam, contact_angle=1.0))["tangential"]
                for r in (2e-3, 8e-3, 3.2e-2)]
        assert vals[0] != 0.0
        d1, d2 = abs(vals[1] / vals[0] - 1), abs(vals[2] / vals[1] - 1)
        assert d1 < 1e-2 and d2 < 2e-3 and d2 < 0.5 * d1


def test_plane_fem_recommended_only_when_curvature_fits(monkeypatch, no_fast):
    """If a plane-strain FEM exists, a height tolerance above the incremental curvature impact (0.02 um on the
    paper's scene) picks it over the axisymmetric FEM once no cheaper model fits (here the fast model refuses
    the scene); theta always needs fem-axi."""
    import softridge.effects as eff

    monkeypatch.setattr(eff, "_fem_available", lambda geometry: True)
    curv = abs(assess(S, "height").effect("curvature").impact)
    assert assess(S, "height", 2 * curv).model == "fem-plane"
    assert assess(S, "height", 0.5 * curv).model == "fem-axi"
    assert assess(S, "theta", "0.5deg").model == "fem-axi"


def test_given_fem_result_is_reused_and_checked():
    import types

    fake = types.SimpleNamespace(theta=math.radians(80.0), height=12e-6, scene=S, timings={"total": 12.0})
    a = assess(S, "height", fem=fake)
    assert a.effect("nonlinearity").impact == pytest.approx(12e-6 - ridge_height(S))
    assert a.model_estimate("fem-axi").seconds == 12.0
    with pytest.raises(ValueError, match="another scene"):
        assess(S.replace(stretch=1.5), "theta", fem=fake)


@pytest.mark.parametrize("lam", [0.8, 1.5, 3.0])
def test_tangential_height_on_half_space_tends_to_plane_strain_step(lam):
    """Plane strain on a half-space: zeta_t(x) = (tau/pi) Int sin(kx) chi_inf/(k(2 mu g_inf + k gamma_s)) dk is
    odd with far-field values +-chi_inf tau/(4 mu g_inf) (k -> 0); the axisymmetric tangential height must
    tend to that step as rho/l_s -> inf (here rho = 10 cm, l_s ~ 15 um)."""
    from softridge.incremental import g_inf

    s = S.replace(thickness=math.inf, stretch=lam, contact_angle=1.0, drop_radius=0.1)
    step = tangential_coupling_half_space(lam) * s.gamma_l * math.cos(1.0) / (4 * s.shear_modulus * g_inf(lam))
    assert tip_parts(s)["tangential"] == pytest.approx(step, rel=2e-3)
