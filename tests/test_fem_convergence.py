"""softridge.fem under mesh refinement (coarse version of benchmarks/fem_convergence.py).

Reference: self-convergence.  The paper's scene at lam = 1 with gamma_l/(2 gamma_s) = 0.4 (half the paper's
load, to keep the suite fast) and L - rho = 20 h: theta at the tip, theta seen at 1 um and the ridge height
must change by < 0.05 deg, < 0.05 deg and < 0.1 % between the two finest of three refinements, and the
changes must shrink.  The full-load study at lam = 1 and 1.5 is the benchmark.
"""

from __future__ import annotations

import math

import pytest

from softridge.fem import solve
from softridge.scene import PAPER_SCENE


@pytest.fixture(scope="module")
def levels():
    scene = PAPER_SCENE.replace(gamma_l=2 * PAPER_SCENE.gamma_s * 0.4)
    out = []
    for k in (1, 2, 3):
        res = solve(scene, refinement=k, far_gap=20 * scene.prestretched_thickness)
        out.append((math.degrees(res.theta), math.degrees(res.angle_at(1e-6)), res.height, res))
    return out


def test_theta_and_height_converge_under_refinement(levels):
    (t1, a1, h1, _), (t2, a2, h2, _), (t3, a3, h3, _) = levels
    assert abs(t3 - t2) < 0.05 and abs(a3 - a2) < 0.05
    assert abs(h3 / h2 - 1) < 1e-3
    assert abs(a3 - a2) <= abs(a2 - a1) and abs(h3 - h2) <= abs(h2 - h1)


def test_kink_force_reported_and_converged(levels):
    """The kink force gamma_s (cos theta+ - cos theta-) is reported and changes little with refinement
    (relative to gamma_s)."""
    k2, k3 = levels[1][3].kink_force, levels[2][3].kink_force
    assert math.isfinite(k3)
    assert abs(k3 - k2) < 1e-3 * PAPER_SCENE.gamma_s


def test_default_smallest_element_holds_under_prestretch():
    """The default smallest element 1e-4 l_s reaches the paper's full load at lam = 1.5 without falling back
    to 3e-4 l_s (the untied tip stalls near gamma_l fraction 0.6, the tied one holds).  Reference for
    theta(1 um): the refinement-3 FEM of benchmarks/fem_convergence.py (82.743 deg); refinement 1 must be
    within 0.1 deg of it, and the ring force must be balanced by the base (global vertical balance)."""
    scene = PAPER_SCENE.replace(stretch=1.5)
    res = solve(scene, refinement=1)
    assert res.h_min <= 1e-4 * scene.elastocapillary_length * (1 + 1e-9)
    assert all("h_min = 3e-04" not in n for n in res.notes)
    assert abs(math.degrees(res.angle_at(1e-6)) - 82.743) < 0.1
    assert abs(res.force_balance["residual_z"]) <= 1e-8 * res.force_balance["scale"]
