"""Where the FEM's discretisation error comes from: refine one zone of the mesh at a time.

Usage::

    python benchmarks/fem_mesh_zones.py [--lam 0.75 1 1.5 2] [--ratio 0.8]

For each lam on the paper's scene, the default solve's mesh family (``softridge.fem.mesh.build_mesh``) at
refinement 1 and 2 with one zone changed: the ring ratio q (radial resolution of the graded rings around
the contact line; default 1 + 4/n), the column cap of the structured blocks (``column_cap``, in row
heights), the far gap (``far_gap``, in prestretched thicknesses), and coarser inner rings up to a switch
radius (``inner_divisions``/``switch_radius``).  Prints theta at the tip, theta(1 um), the height, the
unknowns, the factorisations and the wall time of each (error estimate off).  Compare the values with the
converged ones (tests/data/fem_reference.json) to see which zone carries the error.
"""

from __future__ import annotations

import argparse
import functools
import math
import time

import softridge.fem.solution as sol
from softridge.fem.mesh import build_mesh
from softridge.scene import PAPER_SCENE as P

VARIANTS = [("ref 1", 1, {}), ("ref 1, q = 1.25", 1, {"ring_ratio": 1.25}), ("ref 1, q = 1.18", 1, {"ring_ratio": 1.18}),
            ("ref 1, q = 1.125", 1, {"ring_ratio": 1.125}), ("ref 1, cap 0.75", 1, {"column_cap": 0.75}),
            ("ref 1, cap 3", 1, {"column_cap": 3.0}), ("ref 1, far gap 80 h", 1, {"far_gap_h": 80.0}),
            ("ref 1, far gap 20 h", 1, {"far_gap_h": 20.0}),
            ("ref 2", 2, {}), ("ref 2, q = 1.5", 2, {"ring_ratio": 1.5}), ("ref 2, cap 3", 2, {"column_cap": 3.0}),
            ("ref 2, n = 8 up to 0.3 um", 2, {"inner_divisions": 8, "switch_radius": 3e-7}),
            ("ref 2, surface grading 1.5", 2, {"grading": 1.5}), ("ref 2, surface grading 2", 2, {"grading": 2.0}),
            ("ref 2, cap 3 + grading 1.5", 2, {"column_cap": 3.0, "grading": 1.5}), ("ref 3", 3, {})]


def run(scene, label, ref, kw):
    kw = dict(kw)
    far = kw.pop("far_gap_h", None)
    sol.build_mesh = functools.partial(build_mesh, **kw)
    opts = {"refinement": ref, "error_estimate": False}
    if far:
        opts["far_gap"] = far * scene.prestretched_thickness
    t = time.perf_counter()
    try:
        r = sol.solve(scene, **opts)
    except Exception as exc:  # a failed variant is a result too
        return f"| {label} | failed: {exc} |"
    finally:
        sol.build_mesh = build_mesh
    return (f"| {label} | {r.ndofs} | {r.timings['n_factor']} | {time.perf_counter() - t:.2f} | "
            f"{math.degrees(r.theta):.5f} | {math.degrees(r.angle_at(1e-6)):.5f} | {r.height * 1e6:.6f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lam", type=float, nargs="+", default=[0.75, 1.0, 1.5, 2.0])
    ap.add_argument("--ratio", type=float, default=0.8)
    args = ap.parse_args(argv)
    sol.solve(P.replace(gamma_l=1e-3), refinement=1)  # compile / load the Numba cache
    for lam in args.lam:
        s = P.replace(stretch=lam, gamma_l=2 * args.ratio * P.gamma_s)
        print(f"\n### lam = {lam:g}, gamma_l/2gamma_s = {args.ratio:g}\n")
        print("| mesh | dofs | factorisations | time [s] | theta tip [deg] | theta(1 um) [deg] | height [um] |")
        print("|---|---:|---:|---:|---:|---:|---:|", flush=True)
        for label, ref, kw in VARIANTS:
            print(run(s, label, ref, kw), flush=True)


if __name__ == "__main__":
    main()
