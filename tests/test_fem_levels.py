"""The smallest edges of the levels of the nested solve (``solution._level_h_min``) and the hand-over they need.

No reference values: the rule is checked directly, and a solve that needs ``COARSE_RESTART`` against the same
solve without it, which falls back to a 3x larger smallest edge (another mesh): theta(1 um) and the height agree
within the two solves' error estimates, and the tip angles differ by less than the coarser solve's tip estimate
(its first-order h_min error, ``softridge.fem.estimate``).
"""

from __future__ import annotations

import math

from softridge.fem import solution, solve
from softridge.scene import PAPER_SCENE


def test_each_coarser_level_has_three_times_the_smallest_edge():
    """Levels 0-3 of the default solve: 81, 9, 3, 1 times the finest smallest edge (level 0 a further 3x where it
    is not the estimate's parent); refinement 1: 3, 1; the finest without its small tip: the next coarser one's."""
    assert [solution._level_h_min(1.0, k, 3) for k in range(4)] == [81.0, 9.0, 3.0, 1.0]
    assert [solution._level_h_min(1.0, k, 1) for k in range(2)] == [3.0, 1.0]
    assert solution._level_h_min(1.0, 3, 3, small_tip=False) == 3.0


def test_a_level_without_a_step_past_the_stall_below_continues_from_an_earlier_state(monkeypatch):
    """lam = 1.875, gamma_l/2gamma_s = 0.9, default solve: level 0 stalls near 0.963 (measured) and level 1 makes
    no step past that stall in either tip treatment; it continues from level 0's converged state at or below 0.8
    times the stall, and the solve keeps its smallest edge.  Without the rule the stalled state meets the same
    tip mode on every finer level and the solve falls back to 3x the smallest edge."""
    scene = PAPER_SCENE.replace(stretch=1.875, gamma_l=2 * 0.9 * PAPER_SCENE.gamma_s)
    ls = scene.elastocapillary_length
    r = solve(scene)
    assert any("no step past" in n for n in r.notes)
    assert math.isclose(r.h_min, 1e-4 / 3 * ls, rel_tol=1e-6)
    monkeypatch.setattr(solution, "COARSE_RESTART", False)
    off = solve(scene)
    assert math.isclose(off.h_min, 1e-4 * ls, rel_tol=1e-6)
    assert abs(r.angle_at(1e-6) - off.angle_at(1e-6)) <= r.error["theta_1um"] + off.error["theta_1um"]
    assert abs(r.height - off.height) <= r.error["height"] + off.error["height"]
    assert 0.0 < off.theta - r.theta <= off.error["theta"]
