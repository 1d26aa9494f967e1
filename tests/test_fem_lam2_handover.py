"""A coarse level with the tied tip hands over at its first element inversion past solution.HAND_OVER_NEAR.

No reference values: the default solve is checked against the solve with the hand-over switched off (the same
discrete problem on the finest level, so the two must agree to the Newton tolerance), and its bookkeeping
(where level 1 handed over, how many factorisations it took) directly.
"""

from __future__ import annotations

import pytest

from softridge.fem import solution, solve
from softridge.scene import PAPER_SCENE

SCENE = PAPER_SCENE.replace(stretch=2.0, gamma_l=2 * 0.9 * PAPER_SCENE.gamma_s)


def test_a_coarse_inversion_near_the_full_load_hands_over_at_once(monkeypatch):
    """lam = 2, gamma_l/2gamma_s = 0.9, refinement 2: level 1 (tied, from level 0's stall near 0.868) first
    inverts an element trying the full load from 0.985 (measured) and hands over there; without the hand-over
    it cuts the step on to 0.993 (16 more factorisations when measured) and level 2 goes on from there to
    the same solution."""
    default = solve(SCENE, refinement=2, error_estimate=False)
    monkeypatch.setattr(solution, "HAND_OVER_NEAR", 1.1)
    late = solve(SCENE, refinement=2, error_estimate=False)
    lv_d, lv_l = default.timings["levels"], late.timings["levels"]
    # level 2 continues from level 1's stall (first with h_min / 3, whose tip elements invert there, then with
    # the coarser levels' h_min: solution._nested)
    assert [lv["level"] for lv in lv_d][:3] == [0, 1, 2] and all(lv["from"] == lv_d[1]["to"] for lv in lv_d[2:])
    assert 0.98 <= lv_d[1]["to"] < lv_l[1]["to"] < 1.0
    assert lv_d[1]["factorisations"] < lv_l[1]["factorisations"]
    assert default.theta == pytest.approx(late.theta, rel=1e-8)
    assert default.angle_at(1e-6) == pytest.approx(late.angle_at(1e-6), rel=1e-8)
    assert default.height == pytest.approx(late.height, rel=1e-8)
