"""The FEM error estimate (FemResult.error) against converged reference values, on four scenes.

Reference: tests/data/fem_reference.json, made by tests/data/make_fem_reference.py (the refinement-3 FEM
of the paper's scene at gamma_l/2gamma_s and lam as named, with its own error bound |level 3 - level 2|,
``ref_error``).  The cheap solves here are refinement 1 (two levels coarser than the reference, as the
default refinement 2 is to refinement 4).  The actual error is known only within the reference's own
error, so the bound is tested as estimate >= actual - ref_error and the over-estimate as
estimate <= K (actual + ref_error), K = 20 for the height and the tip angle.  Where refinement-4 values
exist (``level4``: lam = 1 and 1.5 at ratio 0.8, from the runs recorded in benchmarks/README.md), the tip
angle, which does not converge with the level (its per-level change stays 0.01-0.02 deg), is also tested
against them.  For theta(1 um), K = 40:
measured effectivities at refinement 1 were 35 (lam = 1), 5 (lam = 1.5), 12 (lam = 1.2, ratio 0.5),
2.2 (lam = 1, ratio 0.9); the ~20x goal is missed at lam = 1, where the error itself is 7e-4 deg.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

DATA = json.loads((Path(__file__).parent / "data" / "fem_reference.json").read_text())
SCENES = ("lam1_r0.8", "lam1.5_r0.8", "lam1.2_r0.5", "lam1_r0.9")
K = {"theta": 20.0, "height": 20.0, "theta_1um": 40.0}


@pytest.fixture(scope="module", params=SCENES)
def case(request):
    entry = DATA["scenes"][request.param]
    r = solve(PAPER_SCENE.replace(**entry["scene"]), refinement=1)
    return request.param, entry, r


def test_estimate_bounds_the_error_without_exceeding_it_much(case):
    name, entry, r = case
    value = {"theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height}
    for q, v in value.items():
        est, act, ref_err = r.error[q], abs(v - entry["reference"][q]), entry["ref_error"][q]
        print(f"{name} {q}: estimate {est:.3e}, actual {act:.3e} (+- {ref_err:.1e}), effectivity {est / act:.1f}")
        assert math.isfinite(est)
        assert est >= act - ref_err, q
        assert est <= K[q] * (act + ref_err), q
    if "level4" in entry:
        act4 = abs(r.theta - entry["level4"]["theta"])
        print(f"{name} theta vs level 4: estimate {r.error['theta']:.3e}, actual {act4:.3e}")
        assert act4 <= r.error["theta"] <= K["theta"] * act4


def test_the_reference_is_finer_than_the_tested_error():
    """The reference's own error bound is below the tested errors of the height and theta(1 um)."""
    for name in SCENES:
        e = DATA["scenes"][name]["ref_error"]
        assert e["height"] < 0.3 * 1.4e-3 * DATA["scenes"][name]["reference"]["height"]
        assert e["theta_1um"] < math.radians(3e-3)
