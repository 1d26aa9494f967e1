"""Effectivity of the FEM's error estimate (FemResult.error, softridge.fem.estimate) against finer solutions.

Usage::

    python benchmarks/fem_estimate_effectivity.py [--refinement 1 2]
    python benchmarks/fem_estimate_effectivity.py --reference-refinement 5 [--refinement default]

Without ``--reference-refinement``: for each scene of tests/data/fem_reference.json (made by
tests/data/make_fem_reference.py: the narrow refinement-4 solution of the paper's scene varied in lam and
gamma_l/2gamma_s) solves at each ``--refinement`` (narrow mesh; ``default``: the default solve) and prints,
per quantity (theta tip, theta(1 um), height), the estimate, the actual error |value - reference|, the
reference's own error bound (|level 4 - level 3|) and the effectivity estimate / actual.

``--reference-refinement 5`` uses tests/data/fem_reference_wide5.json instead (made by
``tests/data/make_fem_reference.py --level 5 --mesh wide --out fem_reference_wide5.json``: the same scenes at
refinement 5 on the default mesh family, their own error bound |level 5 - level 4|).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from softridge.fem import solve
from softridge.scene import PAPER_SCENE

DATA = Path(__file__).resolve().parents[1] / "tests" / "data"
REF4 = DATA / "fem_reference.json"
REF_WIDE = DATA / "fem_reference_wide5.json"
QUANTITIES = ("theta", "theta_1um", "height")


def scene_of(entry):
    return PAPER_SCENE.replace(**entry["scene"])


def effectivities(result, entry):
    """{quantity: (estimate, actual, reference error)} of one solve against its reference entry."""
    value = {"theta": result.theta, "theta_1um": result.angle_at(1e-6), "height": result.height}
    return {q: (result.error[q], abs(value[q] - entry["reference"][q]), entry["ref_error"][q]) for q in QUANTITIES}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--refinement", nargs="+", default=["1", "2"], help="levels (narrow mesh) or 'default'")
    ap.add_argument("--reference-refinement", type=int, default=4, choices=(4, 5))
    ap.add_argument("--only", nargs="*")
    args = ap.parse_args(argv)
    doc = json.loads((REF4 if args.reference_refinement == 4 else REF_WIDE).read_text())
    print(f"# estimate vs {doc['provenance']}")
    print("| scene | refinement | time [s] | quantity | estimate | actual | reference error | effectivity |")
    print("|---|---:|---:|---|---:|---:|---:|---:|")
    for name, entry in doc["scenes"].items():
        if args.only and name not in args.only:
            continue
        for level in args.refinement:
            t = time.perf_counter()
            r = solve(scene_of(entry)) if level == "default" else solve(scene_of(entry), refinement=int(level),
                                                                        mesh="narrow")
            wall = time.perf_counter() - t
            for q, (est, act, ref) in effectivities(r, entry).items():
                unit, f = ("um", 1e6) if q == "height" else ("deg", math.degrees(1.0))
                print(f"| {name} | {level} | {wall:.1f} | {q} [{unit}] | {est * f:.3e} | {act * f:.3e} | "
                      f"{ref * f:.1e} | {est / act if act else math.inf:.1f} |", flush=True)
            if r.notes:
                print(f"| {name} | {level} | | notes | {'; '.join(r.notes)} | | | |")


if __name__ == "__main__":
    main()
