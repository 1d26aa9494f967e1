"""The FEM error estimate (FemResult.error) against refinement-4 reference values, on six scenes.

Reference: tests/data/fem_reference.json, made by tests/data/make_fem_reference.py --level 4 (the
refinement-4 FEM of the paper's scene at gamma_l/2gamma_s and lam as named, solved by this tree's nested
continuation; its own error bound |level 4 - level 3| is stored as ``ref_error``).  The actual error is known
only within the reference's own error, so the bound is tested as estimate >= actual - ref_error and the
over-estimate as estimate <= K (actual + ref_error).

Refinement 2 (narrow mesh, two levels below the reference) is tested on all six scenes with K = 20 for every
quantity (measured effectivities, benchmarks/fem_estimate_effectivity.py: tip angle 2.6-4.7, theta(1 um)
0.9-19, height 2.1-10.5; the 0.9 is at lam = 1, inside the reference's own error).  Refinement 1 is tested on
the four scenes where its parent (level 0) reaches the full load with the fine mesh's smallest edge, with
K = 40 for theta(1 um) (measured 32.5 at lam = 1, ratio 0.8, on an error of 7.7e-4 deg); at lam = 2 the
refinement-1 estimate of theta(1 um) under-reads (0.8: its parent, solved at 3x the smallest edge, is not in
the asymptotic range), which is why that pair is not in the refinement-1 list.

The default solve (refinement 3, wide mesh, parent: the narrow refinement 2) is tested on all six scenes too,
but its actual error is of the size of the reference's own (|level 4 - level 3| of the narrow family, within
1e-4 deg and 2e-3 % of the wide level 3), so there the test says only that the estimate is not below the
error and not above K (actual + ref_error): K = 20, except the height at lam = 0.75 with K = 40 (measured
34: the estimate reads the narrow refinement 2's own height error, 0.1 %, a far-end undulation whose phase
follows the narrow columns, benchmarks/README.md "lam = 0.75: mesh-dependent").
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

DATA = json.loads((Path(__file__).parent / "data" / "fem_reference.json").read_text())
ALL = ("lam0.75_r0.8", "lam1_r0.8", "lam1.5_r0.8", "lam2_r0.8", "lam1.2_r0.5", "lam1_r0.9")
DEFAULT = None  # the default solve: FemOptions' refinement and mesh
CASES = [(name, DEFAULT) for name in ALL] + [(name, 2) for name in ALL] + [
    (name, 1) for name in ("lam1_r0.8", "lam1.5_r0.8", "lam1.2_r0.5", "lam1_r0.9")]
K = {DEFAULT: {"theta": 20.0, "height": 20.0, "theta_1um": 20.0},
     2: {"theta": 20.0, "height": 20.0, "theta_1um": 20.0},
     1: {"theta": 20.0, "height": 20.0, "theta_1um": 40.0}}
K_EXCEPTION = {("lam0.75_r0.8", DEFAULT, "height"): 40.0}


@pytest.fixture(scope="module", params=CASES, ids=[f"{n}-{'default' if r is None else f'ref{r}'}" for n, r in CASES])
def case(request):
    name, level = request.param
    entry = DATA["scenes"][name]
    scene = PAPER_SCENE.replace(**entry["scene"])
    r = solve(scene) if level is DEFAULT else solve(scene, refinement=level, mesh="narrow")
    return name, level, entry, r


def test_estimate_bounds_the_error_without_exceeding_it_much(case):
    name, level, entry, r = case
    value = {"theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height}
    for q, v in value.items():
        est, act, ref_err = r.error[q], abs(v - entry["reference"][q]), entry["ref_error"][q]
        print(f"{name} ref {level} {q}: estimate {est:.3e}, actual {act:.3e} (+- {ref_err:.1e}), "
              f"effectivity {est / act:.1f}")
        assert math.isfinite(est)
        assert est >= act - ref_err, q
        assert est <= K_EXCEPTION.get((name, level, q), K[level][q]) * (act + ref_err), q


def test_the_reference_is_refinement_4_and_finer_than_the_tested_error():
    """Every reference is a refinement-4 solve whose own error bound is below the tested errors of the height
    and theta(1 um)."""
    for name in ALL:
        entry = DATA["scenes"][name]
        assert entry["level"] == 4
        e = entry["ref_error"]
        assert e["height"] < 0.3 * 1.4e-3 * entry["reference"]["height"]
        assert e["theta_1um"] < math.radians(4e-3)
