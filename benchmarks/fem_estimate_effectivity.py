"""Effectivity of the FEM's error estimate (FemResult.error, softridge.fem.estimate) against finer solutions.

Usage::

    python benchmarks/fem_estimate_effectivity.py [--refinement 1]

For each scene of tests/data/fem_reference.json (made by tests/data/make_fem_reference.py: the refinement-4
solution of the paper's scene varied in lam and gamma_l/2gamma_s), solves at each ``--refinement`` and
prints, per quantity (theta tip, theta(1 um), height), the estimate, the actual error |value - reference|,
the reference's own error bound (|level 4 - level 3|) and the effectivity estimate / actual.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "fem_reference.json"
QUANTITIES = ("theta", "theta_1um", "height")


def scene_of(entry):
    return PAPER_SCENE.replace(**entry["scene"])


def effectivities(result, entry):
    """{quantity: (estimate, actual, reference error)} of one solve against its reference entry."""
    value = {"theta": result.theta, "theta_1um": result.angle_at(1e-6), "height": result.height}
    return {q: (result.error[q], abs(value[q] - entry["reference"][q]), entry["ref_error"][q]) for q in QUANTITIES}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--refinement", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args(argv)
    doc = json.loads(DATA.read_text())
    print(f"# estimate vs {doc['provenance']}")
    print("| scene | refinement | time [s] | quantity | estimate | actual | reference error | effectivity |")
    print("|---|---:|---:|---|---:|---:|---:|---:|")
    for name, entry in doc["scenes"].items():
        for level in args.refinement:
            t = time.perf_counter()
            r = solve(scene_of(entry), refinement=level)
            wall = time.perf_counter() - t
            for q, (est, act, ref) in effectivities(r, entry).items():
                unit, f = ("um", 1e6) if q == "height" else ("deg", math.degrees(1.0))
                print(f"| {name} | {level} | {wall:.1f} | {q} [{unit}] | {est * f:.3e} | {act * f:.3e} | "
                      f"{ref * f:.1e} | {est / act if act else math.inf:.1f} |", flush=True)
            if r.notes:
                print(f"| {name} | {level} | | notes | {'; '.join(r.notes)} | | | |")

if __name__ == "__main__":
    main()
