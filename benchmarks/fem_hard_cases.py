"""The hard scenes of the FEM: each converges or raises a diagnosed FemConvergenceError within its time budget.

Usage::

    python benchmarks/fem_hard_cases.py [--refinement default|N] [--max-time S] [--only NAME ...]

Scenes (the paper's scene, softridge.scene.PAPER_SCENE, unless stated): gamma_l/2gamma_s = 0.95 and 0.99;
mu = 10 Pa (l_s = 1.5 mm >> H) and 1 MPa (l_s = 15 nm); rho = l_s/10 = 1.5 um (on H = 80 um); rho = 20 um on
H = 5 um and on H = 80 um; lam = Biot + 0.05, 2 and 3; alpha = 30 deg (at gamma_l/2gamma_s = 0.3: at the
paper's 0.8, gamma_sl = gamma_s - gamma_l cos(alpha) < 0 is refused up front) and 150 deg; the plane-strain
model at lam = 1.2.  ``--refinement default`` (the default) runs ``fem.solve(scene)`` with its default mesh;
``--max-time`` omitted uses the default budget (``FemOptions.max_time``).  Prints one markdown row per scene:
wall time (and the process's CPU time, less sensitive to the load of a shared machine), unknowns,
factorisations, the outcome (theta, height, tip treatment, or the diagnosed reason) and
the notes (which attempts stalled where, and how long each h_min attempt took).
"""

from __future__ import annotations

import argparse
import math
import re
import time

from softridge import fem
from softridge.incremental import BIOT_STRETCH
from softridge.scene import PAPER_SCENE as P

CASES = {
    "q 0.95": (P.replace(gamma_l=2 * 0.95 * P.gamma_s), {}),
    "q 0.99": (P.replace(gamma_l=2 * 0.99 * P.gamma_s), {}),
    "mu 10 Pa": (P.replace(shear_modulus=10.0), {}),
    "mu 1 MPa": (P.replace(shear_modulus=1e6), {}),
    "rho = l_s/10 = 1.5 um": (P.replace(drop_radius=P.elastocapillary_length / 10), {}),
    "rho 20 um, H 5 um": (P.replace(drop_radius=20e-6, thickness=5e-6), {}),
    "rho 20 um, H 80 um": (P.replace(drop_radius=20e-6), {}),
    "lam = Biot + 0.05": (P.replace(stretch=BIOT_STRETCH + 0.05), {}),
    "lam 2": (P.replace(stretch=2.0), {}),
    "lam 3": (P.replace(stretch=3.0), {}),
    "alpha 30 deg, q 0.3": (P.replace(contact_angle=math.radians(30), gamma_l=2 * 0.3 * P.gamma_s), {}),
    "alpha 150 deg": (P.replace(contact_angle=math.radians(150)), {}),
    "plane, lam 1.2": (P.replace(stretch=1.2), {"geometry": "plane"}),
}


def digest(text):
    """The h_min attempts of a notes text ('h_min: stall fraction (reason) after t s' each) and how often the
    finest level restarted from zero."""
    hm = re.findall(r"h_min = (\S+) l_s: continuation stalled at gamma_l fraction (\S+) \((\w[\w ]*?)[:)].*?after "
                    r"(\S+) s", text)
    out = [f"h_min {h} l_s: stall at {f} ({why}) after {t} s" for h, f, why, t in hm]
    out += [f"level {lv} continued from zero {text.count(f'continued from zero on level {lv}')}x"
            for lv in sorted(set(re.findall(r"continued from zero on level (\d+)", text)))]
    return "; ".join(out)


def run(name, refinement, max_time, verbose=False):
    """One markdown row: scene, time, unknowns, factorisations, outcome, digest of the notes (all notes with
    ``verbose``)."""
    s, kw = CASES[name]
    if refinement != "default":
        kw = {**kw, "refinement": int(refinement)}
    if max_time is not None:
        kw = {**kw, "max_time": max_time}
    t, c = time.perf_counter(), time.process_time()

    def elapsed():
        return f"{time.perf_counter() - t:.1f} ({time.process_time() - c:.1f})"

    try:
        r = fem.solve(s, **kw)
        wall = elapsed()
        out = (f"converged: theta {math.degrees(r.theta):.3f} deg (est. {math.degrees(r.error['theta']):.2g}), "
               f"height {r.height * 1e6:.4f} um, tip tied {r.tip_tie}")
        notes = "; ".join(r.notes)
        return (f"| {name} | {wall} | {r.ndofs} | {r.timings['n_factor']} | {out} | "
                f"{notes if verbose else digest(notes)} |")
    except fem.FemConvergenceError as e:
        wall = elapsed()
        head = str(e).split(" [")[0]
        return (f"| {name} | {wall} | | | FemConvergenceError ({e.reason}): {head} | "
                f"{e if verbose else digest(str(e))} |")
    except ValueError as e:
        return f"| {name} | {elapsed()} | | | ValueError | {e} |"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--refinement", default="default")
    ap.add_argument("--max-time", type=float, default=None)
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--verbose", action="store_true", help="every note, not the digest")
    args = ap.parse_args(argv)
    fem.solve(P.replace(gamma_l=1e-3), refinement=1)  # compile / load the Numba cache
    budget = "default" if args.max_time is None else f"{args.max_time:g} s"
    print(f"| scene (refinement {args.refinement}, max_time {budget}) | time [s] (CPU [s]) | unknowns | factorisations "
          f"| outcome | notes |")
    print("|---|---:|---:|---:|---|---|")
    for name in CASES:
        if not args.only or name in args.only:
            print(run(name, args.refinement, args.max_time, args.verbose), flush=True)


if __name__ == "__main__":
    main()
