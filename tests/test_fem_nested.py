"""The nested continuation of ``softridge.fem.solve`` (FemOptions.nested): levels 0..r, each from the coarser one.

No reference values: the nested solve is checked against the plain continuation on the requested level of
the same scene (the same discrete problem, so the two must agree to the Newton tolerance), and its
bookkeeping (levels reported, the level below used as the error estimate's parent) is checked directly.
"""

from __future__ import annotations

import math

import pytest

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

SCENE = PAPER_SCENE.replace(stretch=1.2, gamma_l=2 * 0.5 * PAPER_SCENE.gamma_s)


@pytest.fixture(scope="module")
def pair():
    return solve(SCENE, refinement=1), solve(SCENE, refinement=1, nested=False)


def test_nested_solve_is_the_same_solution_as_the_plain_one(pair):
    nested, plain = pair
    assert nested.ndofs == plain.ndofs
    assert abs(nested.theta - plain.theta) < 1e-8
    assert abs(nested.angle_at(1e-6) - plain.angle_at(1e-6)) < 1e-8
    assert abs(nested.height / plain.height - 1.0) < 1e-8
    for q in ("theta", "height", "theta_1um"):  # same parent level, reached by other paths
        assert math.isclose(nested.error[q], plain.error[q], rel_tol=1e-3, abs_tol=1e-10), q


def test_levels_are_reported_and_the_finest_needs_few_factorisations(pair):
    nested, plain = pair
    levels = nested.timings["levels"]
    assert [lv["level"] for lv in levels] == [0, 1]
    assert levels[-1]["from"] == 1.0 and levels[-1]["to"] == 1.0  # Newton at the full load only
    assert levels[-1]["factorisations"] <= 6
    assert nested.timings["n_factor"] == sum(lv["factorisations"] for lv in levels)
    assert [lv["level"] for lv in plain.timings["levels"]] == [1]
    assert nested._parent[0].divisions == 4 and nested._parent[0].h_min > nested.h_min  # the level-0 solution of the chain
    assert {s["level"] for s in nested.steps} == {0, 1}


def test_a_coarse_level_that_stalls_hands_over():
    """lam = 2, gamma_l/2gamma_s = 0.8: the level-0 tip elements invert near the full load (measured at
    0.978); level 1 continues from there, its first load step level 0's last one (7 factorisations when
    measured, 15 with the default initial step), and the estimate's parent is solved separately.  Level 0
    starts tied with a short first step (solution.TIED_FIRST_STEP): 99 factorisations when measured, 166
    with the full initial step."""
    r = solve(PAPER_SCENE.replace(stretch=2.0, gamma_l=2 * 0.8 * PAPER_SCENE.gamma_s), refinement=1)
    levels = r.timings["levels"]
    assert levels[0]["level"] == 0 and 0.5 < levels[0]["to"] < 1.0 and levels[0]["factorisations"] <= 130
    assert levels[-1]["level"] == 1 and levels[-1]["from"] == levels[0]["to"]
    assert levels[-1]["factorisations"] <= 10
    assert any(n.startswith("level 0 stalled") for n in r.notes)
    assert all(math.isfinite(v) for v in r.error.values())


def test_a_coarse_level_switches_to_the_tied_tip_and_back(monkeypatch):
    """gamma_l/2gamma_s = 0.9 at lam = 1 with the untied tip's continuation WITHOUT its tangent predictor: on
    level 0 the untied tip stalls (near 0.45), the tied one continues to 1.25 times that load (solution.DETOUR;
    it would stall near 0.8), level 0 then continues untied from there to the full load, and level 1 needs only
    its Newton solve at the full load.  The same values as the default solve, which needs no switch there (next
    test)."""
    from softridge.fem import solver

    scene = PAPER_SCENE.replace(gamma_l=2 * 0.9 * PAPER_SCENE.gamma_s)
    default = solve(scene, refinement=1, error_estimate=False)
    monkeypatch.setitem(solver.CAUTIOUS, "tangent_predictor", False)
    r = solve(scene, refinement=1, error_estimate=False)
    assert [n.split(" at ")[0].split(" to ")[0] for n in r.notes] == ["untied tip stalled", "tied tip continued"]
    stall = float(r.notes[0].split("fraction ")[1].split()[0])
    assert float(r.notes[1].split("fraction ")[1].split(";")[0]) == pytest.approx(1.25 * stall, rel=1e-3)
    levels = r.timings["levels"]
    assert [(lv["level"], lv["to"]) for lv in levels] == [(0, 1.0), (1, 1.0)]
    assert levels[-1]["from"] == 1.0 and not r.tip_tie
    assert r.theta == pytest.approx(default.theta, rel=1e-8)
    assert r.height == pytest.approx(default.height, rel=1e-8)


def test_the_untied_continuation_with_the_tangent_predictor_needs_no_tip_switch():
    """gamma_l/2gamma_s = 0.9 and 0.95 at lam = 1: the untied tip's continuation with the tangent predictor
    (solver.CAUTIOUS) reaches the full load on level 0 without a stall or tip switch, in fewer than 150
    factorisations (92 and 131 when measured; 391 and more without the predictor, benchmarks/README.md,
    "Level-0 continuation (session 6)")."""
    for q in (0.9, 0.95):
        r = solve(PAPER_SCENE.replace(gamma_l=2 * q * PAPER_SCENE.gamma_s), refinement=1, error_estimate=False)
        level0 = r.timings["levels"][0]
        assert r.notes == [] and not r.tip_tie
        assert (level0["level"], level0["from"], level0["to"]) == (0, 0.0, 1.0)
        assert level0["factorisations"] < 150
