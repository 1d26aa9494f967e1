"""softridge.fem core: mesh, exact base state, consistent tangent, force balance, small-load profile.

References (independent of the code under test):
- the prestretched base state u = 0, P = mu/lam^4 is an exact equilibrium of eq. (1) without the drop
  (PHYSICS.md; the residual is the integral of an exact derivative, so it vanishes to round-off);
- central finite differences of the residual for the tangent;
- translation invariance of the internal forces for the global vertical force balance;
- ``softridge.incremental.profile`` (eq. solution, a Hankel-transform quadrature written separately) for
  the small-load profile, the FEM zeta/gamma_l being extrapolated linearly to zero load from
  gamma_l/(2 gamma_s) = 0.001 and 0.002 (PHYSICS.md: the linear regime is narrow with prestretch).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from softridge.fem import FemConvergenceError, solve
from softridge.fem.assembly import Assembler
from softridge.fem.mesh import AXIS, BASE, FAR, TOP, build_mesh, triangle_angles
from softridge.scene import PAPER_SCENE

from small_load import zero_load_response


def _small_mesh(lam, refinement=1, h_min_ratio=200):
    h = PAPER_SCENE.thickness / lam**2
    return build_mesh(4 * h, h, 8 * h, refinement=refinement, h_min=h / h_min_ratio)


@pytest.mark.parametrize("refinement", [1, 2, 3])
def test_mesh_tags_quality_and_exact_boundaries(refinement):
    h = 80e-6
    rho = PAPER_SCENE.drop_radius
    m = build_mesh(rho, h, rho + 10 * h, refinement=refinement, h_min=1.5e-9)
    t, x = m.tags, m.nodes
    assert np.all(x[(t & BASE) != 0, 1] == 0.0)
    assert np.all(x[(t & AXIS) != 0, 0] == 0.0)
    assert np.all(x[(t & FAR) != 0, 0] == m.length)
    assert np.all(np.abs(x[(t & TOP) != 0, 1] - h) <= 1e-15 * h)
    # no untagged node on the boundary lines (tags are complete)
    assert not np.any((x[:, 1] == 0.0) & ((t & BASE) == 0))
    assert not np.any((x[:, 0] == 0.0) & ((t & AXIS) == 0))
    assert np.array_equal(x[m.tip], [rho, h])
    v = x[m.triangles[:, :3]]
    area = 0.5 * ((v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1])
                  - (v[:, 2, 0] - v[:, 0, 0]) * (v[:, 1, 1] - v[:, 0, 1]))
    assert np.all(area > 0)
    assert area.sum() == pytest.approx(m.length * h, rel=1e-12)
    assert math.isclose(m.h_min, 1.5e-9, rel_tol=1e-6)
    assert m.min_angle_deg > 20.0
    assert np.degrees(triangle_angles(v)).max() < 130.0
    # no triangle has edges on two constrained sides (all three mid-edge tags on the base/axis/far edge)
    mids = m.triangles[:, 3:]
    constrained = (t[mids] & (BASE | AXIS | FAR)) != 0
    assert constrained.sum(axis=1).max() <= 1


@pytest.mark.parametrize("lam", [0.8, 1.0, 1.5])
def test_base_state_is_exact_equilibrium(lam):
    """gamma_l = 0: residual at round-off, u = 0 and P = mu/lam^4 (PHYSICS.md): the assembled residual of the
    base state is at round-off, and solve returns it to round-off (with the default 5e-10 m tip elements the
    normalised round-off residual, 1.2e-11, takes one Newton step of 3e-19 m)."""
    scene = PAPER_SCENE.replace(stretch=lam, gamma_l=0.0)
    m = _small_mesh(lam)
    asm = Assembler(m, scene.shear_modulus, lam, scene.gamma_s, scene.contact_angle)
    R, _, _ = asm.evaluate(asm.base_state(), 0.0, tangent=False)
    f_ref = 2 * math.pi * m.drop_radius * scene.gamma_s
    assert np.max(np.abs(R[: asm.n_u][~asm.fixed[: asm.n_u]])) <= 1e-13 * f_ref
    assert np.max(np.abs(R[asm.n_u:] / asm.p_volume)) <= 1e-13
    res = solve(scene, refinement=1)
    assert np.max(np.abs(res.u)) <= 1e-9 * res.h_min
    assert np.allclose(res.p, scene.shear_modulus / lam**4, rtol=1e-10, atol=0.0)
    assert abs(res.height) <= 1e-9 * res.h_min and res.theta == pytest.approx(math.pi, abs=1e-12)


@pytest.mark.parametrize("tip, tie", [("sliding", False), ("sliding", True), ("material", False)])
def test_tangent_matches_central_differences(tip, tie):
    """K v against (R(x + e v) - R(x - e v)) / 2e at a random admissible state; the error must fall
    like e^2 (consistent tangent), both tip models and the tied sliding tip."""
    lam = 1.3
    m = _small_mesh(lam, h_min_ratio=20)
    h = m.thickness
    asm = Assembler(m, PAPER_SCENE.shear_modulus, lam, PAPER_SCENE.gamma_s, 1.2, tip=tip, tip_tie=tie)
    rng = np.random.default_rng(1)
    x = asm.base_state()
    x[: asm.n_u] += 1e-3 * h * rng.standard_normal(asm.n_u)
    x[asm.n_u:] *= 1 + 0.3 * rng.standard_normal(len(x) - asm.n_u)
    x[asm.fixed] = 0.0
    assert asm.admissible(x)
    load = 0.03
    _, K, _ = asm.evaluate(x, load)
    v = rng.standard_normal(asm.nfree) * np.where(asm.free < asm.n_u, h, PAPER_SCENE.shear_modulus)
    Kv = K @ v
    errs = []
    for eps in (1e-4, 1e-5):
        rp = asm.evaluate(_shift(x, asm, eps * v), load, tangent=False)[0][asm.free]
        rm = asm.evaluate(_shift(x, asm, -eps * v), load, tangent=False)[0][asm.free]
        errs.append(np.max(np.abs((rp - rm) / (2 * eps) - Kv)) / np.max(np.abs(Kv)))
    assert errs[1] < 1e-5
    assert errs[1] < 0.03 * errs[0]  # second order
    if tip == "material":
        assert abs(K - K.T).max() <= 1e-12 * abs(K).max()


def _shift(x, asm, dv):
    y = x.copy()
    y[asm.free] += dv
    return y


@pytest.mark.parametrize("laplace", [False, True])
def test_global_vertical_force_balance(laplace):
    """Base reaction + applied drop load = 0 at solver tolerance (without the Laplace pressure the applied
    load is the ring's 2 pi rho gamma_l sin(alpha); with it the total applied load is zero)."""
    scene = PAPER_SCENE.replace(gamma_l=2 * PAPER_SCENE.gamma_s * 0.3, contact_angle=1.3)
    res = solve(scene, refinement=1, laplace_pressure=laplace)
    fb = res.force_balance
    scale = 2 * math.pi * scene.drop_radius * scene.gamma_l * math.sin(scene.contact_angle)
    if not laplace:
        assert fb["applied_z"] == pytest.approx(scale, rel=1e-14)
        assert fb["reaction_z"] == pytest.approx(-scale, rel=1e-6)
    else:
        assert abs(fb["applied_z"]) <= 1e-12 * scale
    assert abs(fb["residual_z"]) <= 1e-8 * scale


@pytest.mark.parametrize("lam, refinement", [(0.8, 3), (1.0, 2), (1.5, 2)])
def test_small_load_profile_matches_incremental_solution(lam, refinement):
    """FEM zeta/gamma_l extrapolated to zero load agrees with eq. (solution) within 0.2 % of the peak.

    (At lam = 0.8 the compressed layer needs refinement 3: refinement 2 is off by 0.25 %, 1 by 33 %.)"""
    from softridge.incremental import profile

    base = PAPER_SCENE.replace(stretch=lam)
    z0, res = zero_load_response(base, refinement)
    ref = profile(base, res.r, rtol=1e-8).zeta / base.gamma_l
    peak = np.max(np.abs(ref))
    assert np.max(np.abs(z0 - ref)) <= 2e-3 * peak


def test_tied_tip_follows_its_neighbours_and_changes_only_the_tip_scale():
    """The tip tie (FemOptions.tip_tie) holds u_r(tip) at the distance-weighted mean of its two surface
    neighbours (penalty violation < 1e-6 h_min) and changes nothing else measurably.  Reference: the untied
    solve on the same mesh (lam = 1.5, gamma_l/2gamma_s = 0.3, refinement 1, where both converge; measured:
    violation 2e-8 h_min tied vs 5e-3 h_min untied, angles at h_min, 10 h_min, 1 um within 6e-7 deg, tip
    angle 8e-7 deg, height 1.4e-8 relative, kink force 3.4e-5 relative)."""
    scene = PAPER_SCENE.replace(stretch=1.5, gamma_l=2 * PAPER_SCENE.gamma_s * 0.3)
    free, tied = (solve(scene, refinement=1, tip_tie=t) for t in (False, True))
    assert (free.tip_tie, tied.tip_tie) == (False, True)
    m = tied.mesh
    a, b = m.top_edges[m.tip_edge - 1, 0], m.top_edges[m.tip_edge, 1]
    assert abs(tied.u[m.tip, 0] - 0.5 * (tied.u[a, 0] + tied.u[b, 0])) <= 1e-6 * m.h_min
    assert abs(free.u[m.tip, 0] - 0.5 * (free.u[a, 0] + free.u[b, 0])) > 1e-4 * m.h_min  # a real constraint
    d = 10 * m.h_min
    assert abs(math.degrees(tied.angle_at(d) - free.angle_at(d))) < 1e-4
    assert abs(math.degrees(tied.theta - free.theta)) < 1e-4
    assert tied.height == pytest.approx(free.height, rel=1e-6)
    assert tied.kink_force == pytest.approx(free.kink_force, rel=1e-3)


def test_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="refinement"):
        solve(PAPER_SCENE, refinement=0)
    with pytest.raises(ValueError, match="tip"):
        solve(PAPER_SCENE, tip="glued")
    with pytest.raises(ValueError, match="tip_tie"):
        solve(PAPER_SCENE, tip="material", tip_tie=True)
    with pytest.raises(ValueError, match="unknown FEM option"):
        solve(PAPER_SCENE, refinment=2)
    with pytest.raises(ValueError, match="thickness"):
        solve(PAPER_SCENE.replace(thickness=math.inf))


def test_non_convergence_raises_with_history():
    """An impossible continuation (1 Newton iteration, no step cutting) raises, never returns."""
    with pytest.raises(FemConvergenceError) as info:
        solve(PAPER_SCENE, refinement=1, max_iter=1, initial_step=0.5, min_step=0.5)
    assert info.value.history and "residuals" in info.value.history[0]


def test_numba_and_numpy_backends_agree():
    """The compiled element loop reproduces the vectorised numpy reference (residual and tangent)."""
    lam = 1.2
    m = _small_mesh(lam, refinement=2, h_min_ratio=20)
    rng = np.random.default_rng(2)
    asm = {b: Assembler(m, 1e3, lam, 0.03, 1.3, backend=b) for b in ("numpy", "numba")}
    x = asm["numpy"].base_state()
    x[: asm["numpy"].n_u] += 1e-3 * m.thickness * rng.standard_normal(asm["numpy"].n_u)
    x[asm["numpy"].fixed] = 0.0
    (r1, k1, _), (r2, k2, _) = (asm[b].evaluate(x, 0.02) for b in ("numpy", "numba"))
    assert np.max(np.abs(r1 - r2)) <= 1e-13 * np.max(np.abs(r1))
    assert abs(k1 - k2).max() <= 1e-13 * abs(k1).max()


def test_quadrature_fields_base_state_stress():
    """Base state: Cauchy T_rr = T_tt = mu (lam^2 - lam^-4), T_zz = 0, det F = 1 (PHYSICS.md), and the
    quadrature measure integrates the cylinder volume pi L^2 h."""
    from softridge.fem.post import quadrature_fields

    lam = 1.5
    res = solve(PAPER_SCENE.replace(gamma_l=0.0, stretch=lam), refinement=1)
    q = quadrature_fields(res.mesh, res.u, res.p, PAPER_SCENE.shear_modulus, lam)
    t0 = PAPER_SCENE.shear_modulus * (lam**2 - lam**-4)
    assert np.allclose(q["cauchy"][..., 0, 0], t0, rtol=1e-13)
    assert np.allclose(q["cauchy"][..., 2, 2], t0, rtol=1e-13)
    assert np.max(np.abs(q["cauchy"][..., 1, 1])) <= 1e-12 * t0
    assert np.allclose(q["J"], 1.0, rtol=1e-14)
    m = res.mesh
    assert q["dV"].sum() == pytest.approx(math.pi * m.length**2 * m.thickness, rel=1e-12)


def test_time_budget_and_diagnosed_failures():
    """max_time stops a solve with reason "time" (never a hang), and every history entry carries a diagnosed
    kind (softridge.fem.solver.REASONS, or "converged")."""
    from softridge.fem.solver import REASONS

    with pytest.raises(FemConvergenceError) as info:
        solve(PAPER_SCENE.replace(stretch=1.5), refinement=1, max_time=0.05)
    assert info.value.reason == "time"
    assert "max_time 0.05 s" in str(info.value)
    res = solve(PAPER_SCENE, refinement=1)  # the default budget: 120 s + 1 ms per unknown of the finest mesh
    assert res.timings["max_time"] == pytest.approx(120.0 + 1e-3 * res.ndofs, rel=1e-12)
    with pytest.raises(FemConvergenceError) as info:
        solve(PAPER_SCENE, refinement=1, max_iter=1, initial_step=0.5, min_step=0.5, h_min=1e-9)
    kinds = {h["kind"] for h in info.value.history}
    assert kinds and kinds <= set(REASONS) | {"converged"}


def test_progress_callback_and_cost():
    """progress(step, n_steps, load_fraction) after every converged step, ending at the full load; the
    result reports its cost."""
    calls = []
    res = solve(PAPER_SCENE.replace(gamma_l=2 * PAPER_SCENE.gamma_s * 0.2), refinement=1,
                progress=lambda *a: calls.append(a), error_estimate=False)
    assert calls and calls[-1][2] == 1.0 and calls[-1][0] == calls[-1][1]
    assert [c[0] for c in calls] == list(range(1, len(calls) + 1))
    cost = res.cost
    assert cost["load_steps"] == len(res.steps) and cost["factorisations"] == res.timings["n_factor"] >= 1
    assert cost["wall_time"] > 0 and cost["ndofs"] == res.ndofs
