"""The FEM error estimate (FemResult.error) against refinement-4 and refinement-5 reference values and the
converged tip angle, on six scenes.

References for the height and theta(1 um): tests/data/fem_reference.json, made by
tests/data/make_fem_reference.py --level 4 (the refinement-4 FEM of the paper's scene at gamma_l/2gamma_s and
lam as named, solved by this tree's nested continuation; its own error bound |level 4 - level 3| is stored as
``ref_error``), and for the default solve (refinement 3, wide mesh) tests/data/fem_reference_wide5.json, made
by ``tests/data/make_fem_reference.py --level 5 --mesh wide --out fem_reference_wide5.json`` (refinement 5,
295-350k unknowns; own error bound |level 5 - level 4|).  The refinement-4 values do not resolve the default's
errors.  Reference for the tip angle, at every level: the converged tip angle, the h_min -> 0 limit of
``tip_limit`` in fem_reference_wide5.json (``make_fem_reference.py --tip-limit``: the default solve at h_min =
1e-4, 1e-4/3, 1e-4/9 l_s, Richardson with the observed order 0.96-1.06; its own error bound is the
extrapolation step, 0.0004-0.008 deg).  The tip angle converges in h_min, not in the level (at a fixed h_min
its error grows with the level: refinement 5 is further from the limit than the default,
softridge.fem.estimate), so a finer level is no reference for it.

The actual error is known only within the reference's own error, so the bound is tested as estimate >= actual
- ref_error and the over-estimate as estimate <= K (actual + ref_error), K = 20 (40 for theta(1 um) at
refinement 1), except two measured pairs (K_EXCEPTION):
- the default's height at lam = 0.75 (effectivity 98 against actual, 83 against actual + ref_error): the
  estimate |level 3 - level 2| is the refinement-2 parent's own height error (0.1 %, a far-end undulation whose
  phase follows the columns, benchmarks/README.md "lam = 0.75: mesh-dependent"), which falls 100x to the wide
  level 3 instead of the usual 8-20x: an over-estimate, on the safe side;
- theta(1 um) at refinement 1, lam = 1, gamma_l/2gamma_s = 0.9 (71.8; 43 against actual + ref_error): the
  level-1 error, 2.3e-6 rad, is 3x smaller than the level-2 one there (7.2e-6 rad), an accidental
  cancellation near a sign change, not a resolved value.
Measured effectivities (this file's print-out, session 8): tip angle 2.1-2.3 (default), 1.9-3.0 (refinement 2;
13.6 at lam = 2 where the actual error is below the reference's own), 4.4-4.7 (refinement 1); theta(1 um)
6.4-32.3 (default; 32.3 and 26.1 at lam 1.2 and 1 where the actual errors 1.8e-7 and 2.8e-7 rad are at the
references' own 2.5e-7 and 1.5e-7), 1.0-18.7 (refinement 2), 2.9-5.2 (refinement 1, and the 71.8); height
7.3-11.9 (default, and the 98), 2.1-10.4 (refinement 2), 5.3-6.7 (refinement 1).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

DATA = json.loads((Path(__file__).parent / "data" / "fem_reference.json").read_text())
DATA5 = json.loads((Path(__file__).parent / "data" / "fem_reference_wide5.json").read_text())
ALL = ("lam0.75_r0.8", "lam1_r0.8", "lam1.5_r0.8", "lam2_r0.8", "lam1.2_r0.5", "lam1_r0.9")
DEFAULT = None  # the default solve: FemOptions' refinement and mesh
CASES = [(name, DEFAULT) for name in ALL] + [(name, 2) for name in ALL] + [
    (name, 1) for name in ("lam1_r0.8", "lam1.5_r0.8", "lam1.2_r0.5", "lam1_r0.9")]
K = {DEFAULT: {"theta": 20.0, "height": 20.0, "theta_1um": 20.0},
     2: {"theta": 20.0, "height": 20.0, "theta_1um": 20.0},
     1: {"theta": 20.0, "height": 20.0, "theta_1um": 40.0}}
K_EXCEPTION = {("lam0.75_r0.8", DEFAULT, "height"): 120.0, ("lam1_r0.9", 1, "theta_1um"): 80.0}


@pytest.fixture(scope="module", params=CASES, ids=[f"{n}-{'default' if r is None else f'ref{r}'}" for n, r in CASES])
def case(request):
    name, level = request.param
    entry = (DATA5 if level is DEFAULT else DATA)["scenes"][name]
    scene = PAPER_SCENE.replace(**entry["scene"])
    r = solve(scene) if level is DEFAULT else solve(scene, refinement=level, mesh="narrow")
    return name, level, entry, r


def test_estimate_bounds_the_error_without_exceeding_it_much(case):
    name, level, entry, r = case
    value = {"theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height}
    tip = DATA5["scenes"][name]["tip_limit"]  # the converged tip angle: h_min -> 0 (module docstring)
    reference = {**entry["reference"], "theta": tip["theta"]}
    ref_error = {**entry["ref_error"], "theta": tip["ref_error"]}
    for q, v in value.items():
        est, act, ref_err = r.error[q], abs(v - reference[q]), ref_error[q]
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


def test_the_default_references_are_refinement_5_and_far_finer_than_the_target():
    """The default solve's references are refinement-5 wide-mesh solves whose own error bounds are below 5 % of
    the accuracy target in height (0.05 %) and theta(1 um) (0.05 deg)."""
    for name in ALL:
        entry = DATA5["scenes"][name]
        assert (entry["level"], entry["mesh"]) == (5, "wide")
        assert entry["ref_error"]["height"] < 0.05 * 5e-4 * entry["reference"]["height"]
        assert entry["ref_error"]["theta_1um"] < math.radians(0.05 * 0.05)
