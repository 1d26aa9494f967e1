"""Is the fast table's held-out error the FEM's or the interpolation's?  Two stage-1 builds compared.

Assemble each build first (``softridge tables build --out DIR --assemble-only``); then

    .venv/bin/python benchmarks/fast_nonlinear_refinement3_check.py DIR_REFINEMENT2 DIR_REFINEMENT3

prints each table's worst held-out error (against its own level's held-out FEM solves) and how much the
held-out FEM values themselves change between the two levels (the refinement-2 FEM error, to that of
refinement 3).  The refinement-3 solves of stage 1 are in benchmarks/fast_nonlinear_build_r3/solves.csv.
"""

from __future__ import annotations

import json
import sys

import numpy as np

from softridge._fast_nonlinear import coords as C


def load(build_dir):
    z = np.load(f"{build_dir}/fast_nonlinear.npz", allow_pickle=True)
    return z, json.loads(str(z["provenance"]))


def main(argv=None):
    d2, d3 = (argv or sys.argv[1:])[:2]
    (z2, p2), (z3, p3) = load(d2), load(d3)
    for name, prov in ((d2, p2), (d3, p3)):
        print(f"{name}: worst held-out {json.dumps(prov['heldout_worst'])}")
    index2 = {tuple(np.round(p, 9)): i for i, p in enumerate(z2["ho_points"])}
    dang, dh = [], []
    for j, p in enumerate(z3["ho_points"]):
        i = index2.get(tuple(np.round(p, 9)))
        if i is None or not (np.isfinite(z2["ho_phi"][i]).all() and np.isfinite(z3["ho_phi"][j]).all()):
            continue
        dang.append(np.max(np.abs(C.neumann_deflection(p[0]) * (z3["ho_phi"][j] - z2["ho_phi"][i]))))
        dh.append(abs(z3["ho_hn"][j] - z2["ho_hn"][i]) / abs(z3["ho_hn"][j]))
    dang, dh = np.degrees(dang), 100.0 * np.array(dh)
    print(f"held-out FEM, refinement 3 - 2, at {len(dang)} scenes: angles (tip and every delta) max "
          f"{dang.max():.3f} deg, median {np.median(dang):.3f} deg; height max {dh.max():.3f} %, median "
          f"{np.median(dh):.3f} %")


if __name__ == "__main__":
    main()
