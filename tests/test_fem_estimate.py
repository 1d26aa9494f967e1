"""The FEM's own discretisation-error estimate (softridge.fem.estimate: the parent-mesh difference).

Reference: a finer solution of the same scene (refinement 2) on coarse test scenes (half the paper's load,
far gap 20 h); the estimate of the level-1 error must bound the level-1 value's distance from it and not
exceed that by more than 20x.
"""

from __future__ import annotations

import math

import pytest

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

SCENES = {"lam1": PAPER_SCENE.replace(gamma_l=2 * 0.4 * PAPER_SCENE.gamma_s),
          "lam1.5": PAPER_SCENE.replace(stretch=1.5, gamma_l=2 * 0.4 * PAPER_SCENE.gamma_s)}
FAR = 20.0  # far gap in prestretched thicknesses (smaller domain: faster; the same for both levels)


@pytest.fixture(scope="module", params=sorted(SCENES))
def pair(request):
    s = SCENES[request.param]
    fg = FAR * s.prestretched_thickness
    coarse = solve(s, refinement=1, far_gap=fg)
    fine = solve(s, refinement=2, far_gap=fg, error_estimate=False)
    return request.param, coarse, fine


def test_estimate_bounds_the_error_of_height_and_angle_at_1um(pair):
    name, c, f = pair
    actual = {"height": abs(c.height - f.height), "theta_1um": abs(c.angle_at(1e-6) - f.angle_at(1e-6))}
    for q, a in actual.items():
        est = c.error[q]
        print(f"{name} {q}: estimate {est:.3e}, actual {a:.3e}, effectivity {est / a:.2f}")
        assert est >= a
        assert est <= 20 * a
    assert c.angle_error(1e-6) == c.error["theta_1um"]


def test_estimate_of_the_tip_angle_and_the_cost_fields(pair):
    name, c, f = pair
    a = abs(c.theta - f.theta)
    print(f"{name} theta_tip: estimate {c.error['theta']:.3e}, actual {a:.3e}")
    assert c.error["theta"] >= a
    cost = c.cost
    assert cost["ndofs"] == c.ndofs and cost["factorisations"] >= 1 and cost["newton_iterations"] >= 1
    assert 0 < cost["estimate_time"] < cost["wall_time"]
    assert all(math.isnan(v) for v in f.error.values())


def test_estimate_is_a_number_where_the_level0_tip_elements_invert():
    """lam = 2, refinement 1: level 0 stalls near the full load (its tip elements invert) and level 1 continues
    from there.  With h_min / 3 (FemOptions.h_min) the level-1 tip elements cannot follow that continuation (a
    tip mode): level 1 goes on with the coarser levels' h_min, and says so, and the estimate's parent is solved
    separately with 3x that.  The estimate is a number, never a silent NaN."""
    s = PAPER_SCENE.replace(stretch=2.0, gamma_l=2 * 0.8 * PAPER_SCENE.gamma_s)
    r = solve(s, refinement=1)
    assert all(math.isfinite(v) and v > 0 for v in r.error.values())
    assert any("with the coarser levels' h_min" in n for n in r.notes)
    assert math.isclose(r.h_min, 1e-4 * s.elastocapillary_length, rel_tol=1e-6)
    assert r._parent[0].h_min > 2.0 * r.h_min


def test_tip_balance_gap_is_the_neumann_angle_change():
    """Symmetric faces steeper than Neumann's by eps (gamma_s sin(theta) = gamma_l / 2 at Neumann, the closed
    form): the gap theta_N - theta is 2 eps to O(eps^2); at Neumann it is 0 to round-off; vertical faces (the
    linearisation fails): pi, never more."""
    from softridge.fem.estimate import tip_balance_gap

    gs, gl = 0.03, 0.048
    tn = math.asin(gl / (2.0 * gs))
    assert abs(tip_balance_gap(tn, tn, gs, gs, gl)) < 1e-15
    for eps in (1e-3, 1e-4):
        gap = tip_balance_gap(tn + eps, tn + eps, gs, gs, gl)
        assert abs(gap - 2.0 * eps) <= 2.0 * math.tan(tn) * eps**2
    assert abs(tip_balance_gap(math.pi / 2, math.pi / 2, gs, gs, gl)) == math.pi
    assert tip_balance_gap(2.0, 2.0, gs, gs, gl) == math.pi
