"""The hard scenes of the FEM: each converges or raises a diagnosed FemConvergenceError within its time budget.

Usage::

    python benchmarks/fem_hard_cases.py [--refinement 1] [--max-time 60]

Scenes (paper's scene unless stated): gamma_l/2gamma_s = 0.95 and 0.99; mu = 10 Pa (l_s = 1.5 mm >> H);
rho = 20 um on H = 5 um; rho = 20 um on H = 80 um (refused by the mesh: rho >= 2 h); lam = 2; the plane
model at lam = 1.2.  Prints one markdown row per scene: wall time and the outcome (theta, height, tip
treatment and notes, or the error's diagnosed reason).
"""

from __future__ import annotations

import argparse
import math
import time

from softridge import fem
from softridge.scene import PAPER_SCENE as P


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--refinement", type=int, default=1)
    ap.add_argument("--max-time", type=float, default=60.0)
    args = ap.parse_args(argv)
    fem.solve(P.replace(gamma_l=1e-3), refinement=1)  # compile / load the Numba cache
    cases = [("gamma_l/2gamma_s = 0.95", P.replace(gamma_l=2 * 0.95 * P.gamma_s), {}),
             ("gamma_l/2gamma_s = 0.99", P.replace(gamma_l=2 * 0.99 * P.gamma_s), {}),
             ("mu = 10 Pa", P.replace(shear_modulus=10.0), {}),
             ("rho = 20 um, H = 5 um", P.replace(drop_radius=20e-6, thickness=5e-6), {}),
             ("rho = 20 um, H = 80 um", P.replace(drop_radius=20e-6), {}),
             ("lam = 2", P.replace(stretch=2.0), {}),
             ("plane, lam = 1.2", P.replace(stretch=1.2), {"geometry": "plane"})]
    print(f"| scene (refinement {args.refinement}, max_time {args.max_time:g} s) | time [s] | outcome |")
    print("|---|---:|---|")
    for name, s, kw in cases:
        t = time.perf_counter()
        try:
            r = fem.solve(s, refinement=args.refinement, max_time=args.max_time, **kw)
            msg = (f"converged: theta {math.degrees(r.theta):.3f} deg, height {r.height * 1e6:.4f} um, "
                   f"tip tied {r.tip_tie}; {'; '.join(r.notes)}")
        except fem.FemConvergenceError as e:
            msg = f"FemConvergenceError, reason: {e.reason}"
        except ValueError as e:
            msg = f"ValueError: {e}"
        print(f"| {name} | {time.perf_counter() - t:.1f} | {msg} |", flush=True)


if __name__ == "__main__":
    main()
