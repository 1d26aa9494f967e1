"""Two hand-overs between the levels of the nested solve (``solution.EARLIER_STATE``, ``OTHER_TIE_FIRST``).

No reference values: each default solve is checked against the solve with the rule switched off (the same
discrete problem on the finest level, so the two must agree to the Newton tolerance), and its bookkeeping
(where each level started and ended, its factorisations) directly.  The rules were measured on levels of one
smallest edge (main before session 8): the ``uniform_levels`` fixture restores those (COARSE_H_MIN = LEVEL0_H_MIN
= 1, no COARSE_RESTART), on which the paths below are known; the default levels' own hand-overs are in
tests/test_fem_levels.py.
"""

from __future__ import annotations

import pytest

from softridge.fem import solution, solve
from softridge.scene import PAPER_SCENE


def _scene(lam):
    return PAPER_SCENE.replace(stretch=lam, gamma_l=2 * 0.9 * PAPER_SCENE.gamma_s)


@pytest.fixture
def uniform_levels(monkeypatch):
    for name in ("COARSE_H_MIN", "LEVEL0_H_MIN"):
        monkeypatch.setattr(solution, name, 1.0)
    monkeypatch.setattr(solution, "COARSE_RESTART", False)


def _same_values(a, b):
    assert a.theta == pytest.approx(b.theta, rel=1e-8)
    assert a.angle_at(1e-6) == pytest.approx(b.angle_at(1e-6), rel=1e-8)
    assert a.height == pytest.approx(b.height, rel=1e-8)


def test_a_level_whose_start_inverts_starts_from_the_state_before(monkeypatch, uniform_levels):
    """lam = 1.625, gamma_l/2gamma_s = 0.9, refinement 2: level 0 (tied) stalls near 0.953 (measured); its last
    state inverts elements of level 1, which then starts from level 0's state before it and reaches the full
    load, instead of handing the continuation to level 2."""
    r = solve(_scene(1.625), refinement=2, error_estimate=False)
    lv = r.timings["levels"]
    assert [x["level"] for x in lv] == [0, 1, 1, 2]
    assert lv[1]["factorisations"] == 0 and lv[1]["to"] == lv[1]["from"] == lv[0]["to"]  # no admissible start
    assert lv[2]["from"] < lv[0]["to"] and lv[2]["to"] == 1.0 and lv[3]["from"] == 1.0
    assert any("inverts its elements" in n for n in r.notes)
    monkeypatch.setattr(solution, "EARLIER_STATE", False)
    off = solve(_scene(1.625), refinement=2, error_estimate=False)
    assert off.timings["levels"][-1]["from"] < 1.0  # level 2 continued from level 0's stall
    _same_values(r, off)


def test_a_tied_level_without_a_step_retries_untied_first(monkeypatch, uniform_levels):
    """lam = 1.125, gamma_l/2gamma_s = 0.9, refinement 2: level 0 (tied) stalls near 0.890 (measured), level 1's
    tied tip makes no step from there; its retry starts untied instead of repeating the tied attempt."""
    r = solve(_scene(1.125), refinement=2, error_estimate=False)
    monkeypatch.setattr(solution, "OTHER_TIE_FIRST", False)
    off = solve(_scene(1.125), refinement=2, error_estimate=False)
    lv, lv_off = r.timings["levels"], off.timings["levels"]
    assert [x["level"] for x in lv] == [x["level"] for x in lv_off] == [0, 1, 1, 2]
    assert lv[2]["factorisations"] < lv_off[2]["factorisations"]
    assert not r.tip_tie and not off.tip_tie
    _same_values(r, off)
