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


@pytest.mark.parametrize("lam, ratio", [(1.0, 0.8), (0.75, 0.9)])
def test_tip_angle_converges_in_h_min_to_the_neumann_angle_of_the_tip_balance(lam, ratio):
    """The tip angle converges to first order in the smallest edge h_min (refinement 2 at h_min = 1e-4, 1e-4/3,
    1e-4/9 l_s), and its limit h_min -> 0 (Richardson with the observed order) is the Neumann angle at which the
    surface tensions alone balance the applied ring force.  Reference: that closed form, pi - theta- - theta+
    with gamma_s (sin theta- + sin theta+) = gamma_l rho'/r_c (``FemResult.tip_balance_gap``; r_c the FEM's
    current contact-line radius), within 0.003 deg (measured: 2e-3 deg at 1e-4 l_s, 4e-4 deg at 1e-4/9 l_s, over
    27 scene and level pairs of benchmarks/fem_tip_limit.py).
    The tip estimate bounds the error against the limit at every h_min, and by at most 5x."""
    scene = PAPER_SCENE.replace(stretch=lam, gamma_l=2 * ratio * PAPER_SCENE.gamma_s)
    ls = scene.elastocapillary_length
    res = [solve(scene, refinement=2, h_min=f * ls) for f in (1e-4, 1e-4 / 3, 1e-4 / 9)]
    theta = [r.theta for r in res]
    d1, d2 = theta[0] - theta[1], theta[1] - theta[2]
    order = math.log(d1 / d2) / math.log(3.0)
    limit = theta[2] - d2 / (3.0 ** order - 1.0)
    assert 0.8 < order < 1.3
    for r in res:
        neumann = r.theta + r.tip_balance_gap()
        assert abs(neumann - limit) < math.radians(3e-3)
        assert abs(r.theta - limit) <= r.error["theta"] <= 5.0 * abs(r.theta - limit)
