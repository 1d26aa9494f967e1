"""Surface physics: a Shuttleworth surface law and distinct wet/dry surface energies with Young's law.

References (independent of the code under test):
- Young's law gamma_SV - gamma_SL = gamma_l cos(alpha) and Neumann's triangle as a vector balance of three
  tensions (solved here directly by root finding, not by the law of cosines of the code);
- the energy of a surface with a law gamma(J) per current area: Upsilon = d(J gamma)/dJ (Shuttleworth
  1950), the linear law gamma0 (1 + k1 (J - 1)) giving Upsilon = gamma0 (1 + k1 (2J - 1)) (issue text);
- central finite differences of the residual for the tangent;
- the constant-gamma FEM (today's forms) for k1 = 0 and gamma_SL = gamma_SV;
- the FEM at small load, extrapolated to zero load as in tests/test_fem_core.py, for the incremental theory
  with the surface law (softridge.surface_law derivation), and the FEM against the Upsilon0-only theory to
  show that the surface-elastic term is needed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from softridge import nonlinear_approx as na
from softridge.scene import PAPER_SCENE, Scene
from softridge.surface_law import (LinearShuttleworth, SurfaceLaw, base_surface_stress, incremental_scene,
                                   surface_modulus, young_gamma_sl)


# ---- scene ---------------------------------------------------------------------------------------------
def test_gamma_sl_defaults_to_young_and_follows_replace():
    assert PAPER_SCENE.gamma_sl == PAPER_SCENE.gamma_s  # alpha = pi/2 exactly
    a = math.radians(80)
    s = PAPER_SCENE.replace(contact_angle=a)
    assert s.gamma_sl == pytest.approx(s.gamma_s - s.gamma_l * math.cos(a), rel=1e-15)
    s2 = s.replace(gamma_s=0.035)  # Young's value is derived again
    assert s2.gamma_sl == pytest.approx(0.035 - s.gamma_l * math.cos(a), rel=1e-15)
    explicit = s.replace(gamma_sl=s.gamma_s - s.gamma_l * math.cos(a))
    assert explicit == s
    with pytest.raises(ValueError, match="inconsistent"):
        explicit.replace(gamma_s=0.035)  # an explicit gamma_sl stays and is checked again


def test_inconsistent_gamma_sl_names_the_three_values_and_young():
    with pytest.raises(ValueError) as exc:
        PAPER_SCENE.replace(gamma_sl=0.02)
    msg = str(exc.value)
    assert "\n" not in msg
    for text in ("gamma_sl = 20 mN/m", "gamma_sv = 30 mN/m", "gamma_l = 48 mN/m", "alpha = 90 deg",
                 "Young's gamma_sl = 30 mN/m"):
        assert text in msg
    # within the 1e-9 relative tolerance: accepted
    PAPER_SCENE.replace(gamma_sl=0.03 * (1 + 1e-10))


@pytest.mark.parametrize("changes, match", [
    (dict(shuttleworth=-0.1), "shuttleworth must be >= 0"),
    (dict(shuttleworth=math.nan), "shuttleworth must be finite"),
    (dict(shuttleworth="linear"), "shuttleworth must be a real number"),
])
def test_scene_surface_validation(changes, match):
    with pytest.raises(ValueError, match=match):
        PAPER_SCENE.replace(**changes)


def test_toml_keys(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('gamma_s = "30mN/m"\nshuttleworth = 0.5\ngamma_sl = "30mN/m"\ncontact_angle = "90deg"\n')
    s = Scene.from_toml(p, base=PAPER_SCENE)
    assert s.shuttleworth == 0.5 and s.gamma_sl == 0.03
    p.write_text('gamma_sl = "25mN/m"\n')
    with pytest.raises(ValueError, match="Young's gamma_sl = 30 mN/m"):
        Scene.from_toml(p, base=PAPER_SCENE)
    # a TOML that changes alpha re-derives the default gamma_sl of the base
    p.write_text('contact_angle = "80deg"\n')
    assert Scene.from_toml(p, base=PAPER_SCENE).gamma_sl == pytest.approx(young_gamma_sl(0.03, 0.048, math.radians(80)))


def test_linear_law_stress_is_the_derivative_of_the_energy_per_unstretched_area():
    law = LinearShuttleworth(0.7)
    J = np.linspace(0.5, 3.0, 11)
    h = 1e-6
    phi = lambda j: j * law.factors(j)[0]  # noqa: E731
    assert np.allclose(law.stress_factor(J), (phi(J + h) - phi(J - h)) / (2 * h), rtol=1e-9)
    assert np.allclose(law.stress_factor(J), 1 + 0.7 * (2 * J - 1), rtol=1e-15)
    s = PAPER_SCENE.replace(shuttleworth=0.5, stretch=1.5)
    assert base_surface_stress(s) == pytest.approx(0.03 * (1 + 0.5 * (2 * 2.25 - 1)), rel=1e-15)
    assert surface_modulus(s) == pytest.approx(2 * 0.5 * 0.03 * 2.25, rel=1e-15)


# ---- closed forms --------------------------------------------------------------------------------------
def _neumann_by_vector_balance(gl, alpha, ups_m, ups_p):
    """theta from gamma_l (-cos a, sin a) + Ups- (-cos t-, -sin t-) + Ups+ (cos t+, -sin t+) = 0."""
    def horizontal(tm):
        sp = (gl * math.sin(alpha) - ups_m * math.sin(tm)) / ups_p
        tp = math.asin(max(-1.0, min(1.0, sp)))
        return -gl * math.cos(alpha) - ups_m * math.cos(tm) + ups_p * math.cos(tp), tp

    tm = brentq(lambda t: horizontal(t)[0], 1e-9, math.asin(min(1.0, gl * math.sin(alpha) / ups_m)) - 1e-12)
    return math.pi - tm - horizontal(tm)[1]


@pytest.mark.parametrize("alpha_deg, k1, lam", [(90, 0.0, 1.0), (80, 0.0, 1.0), (85, 0.0, 1.0), (80, 0.5, 1.5),
                                                (90, 1.0, 1.2)])
def test_neumann_angle_three_tensions(alpha_deg, k1, lam):
    s = PAPER_SCENE.replace(contact_angle=math.radians(alpha_deg), shuttleworth=k1, stretch=lam)
    um = s.gamma_sl * (1 + k1 * (2 * lam**2 - 1))
    up = s.gamma_s * (1 + k1 * (2 * lam**2 - 1))
    assert na.neumann_angle(s) == pytest.approx(_neumann_by_vector_balance(s.gamma_l, s.contact_angle, um, up),
                                                abs=1e-9)


def test_defaults_reproduce_the_closed_forms_exactly():
    s = PAPER_SCENE
    assert na.neumann_angle(s) == math.pi - 2.0 * math.asin(s.gamma_l / (2.0 * s.gamma_s))
    assert na.linear_angle(s) == math.pi - s.gamma_l / s.gamma_s
    s80 = s.replace(contact_angle=math.radians(80))
    assert na.linear_angle(s80) == pytest.approx(
        math.pi - 2 * s.gamma_l * math.sin(s80.contact_angle) / (s80.gamma_sl + s80.gamma_s), rel=1e-15)
    s5 = s.replace(shuttleworth=0.5, stretch=1.5)
    assert na.linear_angle(s5) == pytest.approx(math.pi - s.gamma_l / base_surface_stress(s5), rel=1e-15)
    with pytest.raises(ValueError, match="no Neumann triangle"):
        na.neumann_angle(s.replace(gamma_l=0.07))
    with pytest.raises(ValueError, match="no Neumann triangle.*triangle inequality"):
        na.neumann_angle(s.replace(contact_angle=math.radians(70)))  # 48 > 13.6 + 30 mN/m
    wet = s.replace(contact_angle=math.radians(20))  # Young: 30 - 48 cos 20deg < 0
    for fn in (na.neumann_angle, na.linear_angle):
        with pytest.raises(ValueError, match="gamma_sl = .* is not positive"):
            fn(wet)


# ---- FEM -----------------------------------------------------------------------------------------------
def _small_mesh(lam, h_min_ratio=20):
    from softridge.fem.mesh import build_mesh

    h = PAPER_SCENE.thickness / lam**2
    return build_mesh(4 * h, h, 8 * h, refinement=1, h_min=h / h_min_ratio)


@pytest.mark.parametrize("geometry, tip", [("axi", "sliding"), ("axi", "material"), ("plane", "sliding")])
def test_surface_law_tangent_matches_central_differences(geometry, tip):
    """Two surfaces (gamma_SL != gamma_SV) with k1 = 0.5: K v against central differences of the residual,
    second order; and the surface energy's gradient against differences of the energy."""
    from softridge.fem.assembly import Assembler

    lam = 1.3
    m = _small_mesh(lam)
    h = m.thickness
    asm = Assembler(m, 1e3, lam, 0.03, 1.2, geometry=geometry, drop_radius=4 * h, tip=tip, gamma_sl=0.02,
                    surface_law=LinearShuttleworth(0.5))
    rng = np.random.default_rng(3)
    x = asm.base_state()
    x[: asm.n_u] += 1e-3 * h * rng.standard_normal(asm.n_u)
    x[asm.n_u:] *= 1 + 0.3 * rng.standard_normal(len(x) - asm.n_u)
    x[asm.fixed] = 0.0
    _, K, parts = asm.evaluate(x, 0.03)
    v = rng.standard_normal(asm.nfree) * np.where(asm.free < asm.n_u, h, 1e3)
    Kv = K @ v
    errs = []
    for eps in (1e-4, 1e-5):
        yp, ym = x.copy(), x.copy()
        yp[asm.free] += eps * v
        ym[asm.free] -= eps * v
        d = (asm.evaluate(yp, 0.03, tangent=False)[0][asm.free] - asm.evaluate(ym, 0.03, tangent=False)[0][asm.free])
        errs.append(np.max(np.abs(d / (2 * eps) - Kv)) / np.max(np.abs(Kv)))
    assert errs[1] < 1e-5 and errs[1] < 0.03 * errs[0]
    e = 1e-6
    yp, ym = x.copy(), x.copy()
    yp[asm.free] += e * v
    ym[asm.free] -= e * v
    fd = (asm.energy(yp, 0.03) - asm.energy(ym, 0.03)) / (2 * e)
    an = (parts["f_int"][asm.free] - 0.03 * asm.f_unit[asm.free]) @ v
    if tip == "material":
        assert fd == pytest.approx(an, rel=1e-6)


class _UnitLaw(SurfaceLaw):
    """f = 1 through the general surface-law forms (constant flag off)."""

    def factors(self, J):
        J = np.asarray(J, dtype=float)
        return np.ones_like(J), np.zeros_like(J), np.zeros_like(J)

    def __hash__(self):
        return 1

    def __eq__(self, other):
        return isinstance(other, _UnitLaw)


def test_constant_law_reproduces_the_constant_gamma_fem_to_round_off():
    """k1 = 0 and gamma_SL = gamma_SV: the default scene keeps today's constant-gamma forms (the same code,
    so the same numbers bit for bit); the general surface-law forms (per-edge gamma0 arrays) give those
    forms to round-off, and a full solve through them today's solution to the Newton tolerance (rtol 1e-9)."""
    from softridge.fem import solve
    from softridge.fem.geometry import AXISYMMETRIC, PLANE_STRAIN
    from softridge.fem.surface import surface_law_terms

    lam = 1.3
    m = _small_mesh(lam)
    te = m.top_edges
    U = 1e-2 * m.thickness * np.random.default_rng(0).standard_normal(m.nodes.shape)
    for kin in (AXISYMMETRIC, PLANE_STRAIN):
        ref = kin.surface_energy_terms(m.nodes[te], U[te], 0.03)
        new = surface_law_terms(m.nodes[te], U[te], np.full(len(te), 0.03), LinearShuttleworth(0.0), lam,
                                kin.axisymmetric)
        for a, b in zip(ref, new):
            assert np.max(np.abs(a - b)) <= 1e-14 * np.max(np.abs(a))
    scene = PAPER_SCENE.replace(gamma_l=2 * 0.03 * 0.4, stretch=1.2)
    a = solve(scene, refinement=1)
    b = solve(scene.replace(shuttleworth=_UnitLaw()), refinement=1)
    assert abs(a.theta - b.theta) < 1e-8 and abs(a.height - b.height) < 1e-8 * a.height
    assert np.max(np.abs(a.zeta - b.zeta)) < 1e-8 * a.height
    from softridge.fem.assembly import Assembler

    asm = Assembler(m, 1e3, lam, 0.03, math.pi / 2, gamma_sl=PAPER_SCENE.gamma_sl, surface_law=LinearShuttleworth(0))
    assert asm.surface_terms == AXISYMMETRIC.surface_energy_terms and asm._gamma_surf == 0.03
    assert a.tip_surface["stress_minus"] == a.tip_surface["stress_plus"] == 0.03


@pytest.mark.parametrize("lam, refinement", [(1.0, 1), (1.5, 2)])
def test_small_load_fem_matches_incremental_theory_with_shuttleworth(lam, refinement):
    """k1 = 0.5: FEM zeta/gamma_l extrapolated to zero load against the incremental theory with the surface
    law (Upsilon0 in the normal balance, E_s through the layer's coupling) within 0.2 % of the peak.
    Measured: 0.077 % (lam = 1, refinement 1), 0.055 % (lam = 1.5, refinement 2; 0.18 % at refinement 1).
    Without the surface-elastic term the theory is off by 1.2 % (lam = 1) and 9 % (lam = 1.5)."""
    from small_load import zero_load_response
    from softridge.incremental import profile

    base = PAPER_SCENE.replace(stretch=lam, shuttleworth=0.5)
    z0, res = zero_load_response(base, refinement)
    pts = slice(None, None, 3)
    ref = profile(base, res.r[pts], rtol=1e-8).zeta / base.gamma_l
    peak = np.max(np.abs(ref))
    assert np.max(np.abs(z0[pts] - ref)) <= 2e-3 * peak
    normal_only = profile(incremental_scene(base), res.r[pts], rtol=1e-8).zeta / base.gamma_l
    assert np.max(np.abs(z0[pts] - normal_only)) > 5e-3 * peak


def test_k1_zero_limit_of_the_incremental_theory():
    """E_s -> 0 reduces g_eff to the paper's g (softridge.kernels.g, exact to 2e-16 against mpmath) and the
    profile to today's one.  g_eff's compliance 1/(2 g) is a sum of O(1) terms of the 4x4 layer solve (condition
    number ~4) that cancel to O(x^3) at small x = hk, so it is exact to ~eps 2 g relative (2e-10 at x = 0.01,
    numpy 2.4.6): the tolerance is 1e-10 or ten times that cancellation bound."""
    from softridge._hankel.surface import g_effective
    from softridge.incremental import profile
    from softridge.kernels import g

    x = np.array([0.01, 0.3, 1.0, 5.0])
    for lam in (1.0, 1.5):
        ge, g0 = g_effective(x, lam, 0.0)
        tol = np.maximum(1e-10, 10.0 * np.finfo(float).eps * 2.0 * g(x, lam))
        assert np.all(np.abs(ge / g(x, lam) - 1.0) <= tol) and np.all(np.abs(g0 / g(x, lam) - 1.0) <= tol)
        assert np.all(g_effective(x, lam, 0.5)[0] > g(x, lam))  # surface elasticity stiffens
    r = PAPER_SCENE.drop_radius * np.array([0.5, 1.0, 1.5])
    a = profile(PAPER_SCENE, r).zeta
    b = profile(PAPER_SCENE.replace(shuttleworth=1e-9), r).zeta
    assert np.max(np.abs(a - b)) < 1e-7 * np.max(np.abs(a))


def test_neumann_residual_with_shuttleworth_at_large_load():
    """k1 = 0.5, gamma_l/2gamma_s = 0.8 (the paper's scene): the vertical Neumann balance at the tip
    gamma_l sin(alpha) = Ups- sin(theta-) + Ups+ sin(theta+) holds within 0.5 % (measured 0.086 %)."""
    from softridge.fem import solve

    res = solve(PAPER_SCENE.replace(shuttleworth=0.5), refinement=1)
    ts = res.tip_surface
    assert abs(ts["neumann_residual_z_rel"]) < 5e-3
    lhs = ts["stress_minus"] * math.sin(res.theta_minus) + ts["stress_plus"] * math.sin(res.theta_plus)
    assert lhs == pytest.approx(PAPER_SCENE.gamma_l, rel=5e-3)
    # the stresses are those of the law at the reported stretches
    assert ts["stress_minus"] == pytest.approx(0.03 * (1 + 0.5 * (2 * ts["J_minus"] - 1)), rel=1e-14)


def test_alpha_80_with_young_gamma_sl_satisfies_the_three_tension_balance():
    """alpha = 80 deg, gamma_SL from Young's law: the FEM converges, its tip satisfies the vertical balance
    within 0.5 % and the horizontal one (what the sliding tip withholds, the kink left after Young) within
    3 % of gamma_l (measured 0.06 % and 1.6 %), and its tip angle is Neumann's three-tension angle within 1 deg
    (measured 43.35 vs 44.03 deg).  h_min = 1e-3 l_s: the default fallback chain ends there too."""
    from softridge.fem import solve

    s = PAPER_SCENE.replace(contact_angle=math.radians(80))
    res = solve(s, refinement=1, h_min=1e-3 * s.elastocapillary_length, tip_tie=False)
    ts = res.tip_surface
    assert ts["gamma0_minus"] == s.gamma_sl and ts["gamma0_plus"] == s.gamma_s
    assert abs(ts["neumann_residual_z_rel"]) < 5e-3
    assert abs(ts["neumann_residual_r"]) < 3e-2 * s.gamma_l
    assert abs(res.theta - na.neumann_angle(s)) < math.radians(1.0)
    # the constant one-gamma answer would be far off: pi - 2 asin(gamma_l sin(alpha) / 2 gamma_s)
    assert abs(res.theta - (math.pi - 2 * math.asin(s.gamma_l * math.sin(s.contact_angle) / (2 * s.gamma_s)))) \
        > math.radians(20)


# ---- planner ------------------------------------------------------------------------------------------
def test_explain_computes_the_shuttleworth_and_wet_dry_impacts():
    from softridge.effects import assess
    from softridge.incremental import ridge_height

    s = PAPER_SCENE.replace(shuttleworth=0.5, stretch=1.5)
    a = assess(s, "theta")
    e = a.effect("shuttleworth")
    assert e.basis.startswith("computed") and e.included
    assert e.impact == pytest.approx(na.linear_angle(s) - (math.pi - s.gamma_l / s.gamma_s), rel=1e-12)
    h = assess(s, "height").effect("shuttleworth")
    assert h.impact == pytest.approx(ridge_height(s) - ridge_height(PAPER_SCENE.replace(stretch=1.5)), rel=1e-9)
    s80 = PAPER_SCENE.replace(contact_angle=math.radians(80))
    w = assess(s80, "theta").effect("wet_dry")
    assert w.basis.startswith("computed") and w.impact == pytest.approx(
        na.linear_angle(s80) - (math.pi - s80.gamma_l * math.sin(s80.contact_angle) / s80.gamma_s), rel=1e-12)
    wh = assess(s80, "height").effect("wet_dry")
    assert wh.basis.startswith("indicator") and wh.impact > 0  # a lower mean tension: a higher ridge
    assert "k1 = 0.5" in assess(PAPER_SCENE, "theta").effect("shuttleworth").why


# ---- CLI ----------------------------------------------------------------------------------------------
def test_cli_flags_gamma_sl_and_shuttleworth():
    from cli_helpers import ok, run

    out = ok("theta", "--stretch", "1.5", "--shuttleworth", "0.5", "--model", "neumann", "--csv")
    s = PAPER_SCENE.replace(stretch=1.5, shuttleworth=0.5)
    assert f"{math.degrees(na.neumann_angle(s)):.4f}" in out
    res = run("theta", "--stretch", "1", "--gamma-sl", "20mN/m")
    assert res.exit_code == 2 and "--gamma-sl: gamma_sl = 20 mN/m is inconsistent" in res.output
    res = run("theta", "--stretch", "1", "--shuttleworth", "-1")
    assert res.exit_code == 2 and "--shuttleworth" in res.output


def test_tip_balances_use_the_tip_surface_stresses():
    """softridge.fem.balance with a surface law: the BCTL1 surface term is Ups- sin(theta-) + Ups+ sin(theta+)."""
    from softridge.fem import solve

    res = solve(PAPER_SCENE.replace(shuttleworth=0.5, gamma_l=2 * 0.03 * 0.3), refinement=1)
    b = res.tip_balances()
    ts = res.tip_surface
    assert b["bctl1"]["surface"] == pytest.approx(
        ts["stress_minus"] * math.sin(res.theta_minus) + ts["stress_plus"] * math.sin(res.theta_plus), rel=1e-14)
