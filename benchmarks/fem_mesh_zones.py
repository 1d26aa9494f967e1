"""Where the FEM's discretisation error comes from: refine one zone of the mesh at a time.

Usage::

    python benchmarks/fem_mesh_zones.py [--lam 0.75 1 1.5 2] [--ratio 0.8] [--variants LABEL ...]
    python benchmarks/fem_mesh_zones.py --target [--rounds 3] [--scenes lam0.75_r0.8 ...] [--extra 1:0.5]

For each lam on the paper's scene, the default solve's mesh family (``softridge.fem.mesh.build_mesh``) at
refinement 1 and 2 with one zone changed: the ring ratio q (radial resolution of the graded rings around
the contact line; default 1 + 4/n), the column cap of the structured blocks (``column_cap``, in row
heights), the far gap (``far_gap``, in prestretched thicknesses), and coarser inner rings up to a switch
radius (``inner_divisions``/``switch_radius``).  Prints theta at the tip, theta(1 um), the height, the
unknowns, the factorisations and the wall time of each (error estimate off).  Compare the values with the
converged ones (tests/data/fem_reference.json) to see which zone carries the error.  Variants whose
label starts with "W" apply their column cap in prestretched thicknesses (``cap_h``: the cap in row
heights is max(1.5, cap_h n/4), so level 0 is the default mesh) from level ``from_level`` on (default 0;
the coarser levels are the default meshes); the others apply their options at every level.

``--target``: the mesh sized for the accuracy target (``FemOptions.mesh = "wide"`` at refinement 3) side
by side with the default refinements 2 and 3, interleaved, best of ``--rounds`` wall times, on the scenes
of tests/data/fem_reference.json (refinement-4 references): unknowns, factorisations, errors of theta tip,
theta(1 um) and the height, and the error estimate (``FemResult.error``) with its effectivity
(estimate / actual).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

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
            ("ref 2, cap 3 + grading 1.5", 2, {"column_cap": 3.0, "grading": 1.5}), ("ref 3", 3, {}),
            ("ref 2, far-end columns 0.75 within 5 h", 2, {"end_cap": 0.75, "end_zone": 5.0}),
            ("ref 3, cap 3", 3, {"column_cap": 3.0}), ("ref 3, cap 6", 3, {"column_cap": 6.0}),
            ("ref 3, cap 12", 3, {"column_cap": 12.0}), ("ref 3, q = 1.25", 3, {"ring_ratio": 1.25}), ("ref 3, cap 6, q = 1.25", 3, {"column_cap": 6.0, "ring_ratio": 1.25}),
            ("ref 3, cap 12, q = 1.25", 3, {"column_cap": 12.0, "ring_ratio": 1.25}),
            ("ref 3, n = 16 inside 0.01 h", 3, {"inner_divisions": 16, "switch_radius_h": 0.01}),
            ("W ref 3, columns <= 0.75 h", 3, {"cap_h": 0.75}), ("W ref 3, columns <= 1.5 h", 3, {"cap_h": 1.5}),
            ("W ref 3, columns <= 3 h", 3, {"cap_h": 3.0}),
            ("W3 ref 3, columns <= 1.5 h at level 3 only (mesh='wide')", 3, {"cap_h": 1.5, "from_level": 3}),
            ("W3 ref 3, columns <= 3 h at level 3 only", 3, {"cap_h": 3.0, "from_level": 3}),
            ("W3 ref 3, columns <= 1.5 h, q = 1 + 6/n at level 3 only", 3, {"cap_h": 1.5, "from_level": 3, "ring_a": 6.0})]
DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "fem_reference.json"


def _mesh_options(scene, kw):
    """build_mesh keywords per level of a variant (``cap_h``, ``switch_radius_h`` in units of h)."""
    kw = dict(kw)
    h = scene.prestretched_thickness
    if "switch_radius_h" in kw:
        kw["switch_radius"] = kw.pop("switch_radius_h") * h
    cap_h = kw.pop("cap_h", None)
    from_level = kw.pop("from_level", 0)
    ring_a = kw.pop("ring_a", None)

    def options(level):
        if cap_h is None:
            return kw
        if level < from_level:
            return {}
        ring = {} if ring_a is None else {"ring_ratio": 1.0 + ring_a / (4 * 2 ** level)}
        return {**kw, **ring, "column_cap": max(1.5, cap_h * 2 ** level)}
    return options


def run(scene, label, ref, kw):
    kw = dict(kw)
    far = kw.pop("far_gap_h", None)
    options = _mesh_options(scene, kw)
    sol.build_mesh = lambda *a, refinement, **k: build_mesh(*a, refinement=refinement, **k, **options(refinement))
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


TARGET = {"theta": 0.1, "theta_1um": 0.05, "height": 0.05}  # deg, deg, %
CODES = [("ref 2", {"refinement": 2}), ("ref 3", {"refinement": 3}), ("wide ref 3", {"refinement": 3, "mesh": "wide"})]


def target(scenes, rounds, extra=()):
    """The mesh sized for the target beside refinements 2 and 3 (module docstring); ``extra``: "lam:ratio"
    scenes of the paper's, their refinement-4 reference solved in this run."""
    from softridge.scene import Scene

    data = json.loads(DATA.read_text())["scenes"]
    for spec in extra:
        lam, ratio = map(float, spec.split(":"))
        scene = P.replace(stretch=lam, gamma_l=2 * ratio * P.gamma_s)
        r4 = sol.solve(scene, refinement=4, error_estimate=False)
        name = f"lam{lam:g}_r{ratio:g} (ref 4 solved here)"
        data[name] = {"scene": {k: getattr(scene, k) for k in data[scenes[0]]["scene"]},
                      "reference": {"theta": r4.theta, "theta_1um": r4.angle_at(1e-6), "height": r4.height}}
        scenes = [*scenes, name]
    print("| scene | mesh | dofs | time [s] (best of %d) | factorisations | theta tip err [deg] | est. (eff.) | "
          "theta(1um) err [deg] | est. (eff.) | height err [%%] | est. (eff.) | target |" % rounds)
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|", flush=True)
    for name in scenes:
        entry = data[name]
        scene = Scene(**entry["scene"])
        ref = entry["reference"]
        best, res = {}, {}
        for _ in range(rounds):
            for label, opts in CODES:  # interleaved
                t = time.perf_counter()
                res[label] = sol.solve(scene, **opts)
                best[label] = min(best.get(label, math.inf), time.perf_counter() - t)
        for label, _ in CODES:
            r = res[label]
            val = {"theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height}
            err = {"theta": math.degrees(val["theta"] - ref["theta"]),
                   "theta_1um": math.degrees(val["theta_1um"] - ref["theta_1um"]),
                   "height": 100 * (val["height"] / ref["height"] - 1)}
            est = {"theta": math.degrees(r.error["theta"]), "theta_1um": math.degrees(r.error["theta_1um"]),
                   "height": 100 * r.error["height"] / ref["height"]}
            ok = all(abs(err[q]) <= TARGET[q] for q in TARGET)
            cells = " | ".join(f"{err[q]:+.4f} | {est[q]:.2e} ({est[q] / abs(err[q]):.1f}x)" for q in TARGET)
            print(f"| {name} | {label} | {r.ndofs} | {best[label]:.2f} | {r.timings['n_factor']} | {cells} | "
                  f"{'met' if ok else 'missed'} |", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lam", type=float, nargs="+", default=[0.75, 1.0, 1.5, 2.0])
    ap.add_argument("--ratio", type=float, default=0.8)
    ap.add_argument("--variants", nargs="+", help="labels (prefixes) of the variants to run (default all)")
    ap.add_argument("--target", action="store_true", help="the target mesh beside refinements 2 and 3")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--extra", nargs="*", default=[], metavar="LAM:RATIO",
                    help="--target: more scenes, their refinement-4 reference solved in the run (e.g. 1:0.5)")
    ap.add_argument("--scenes", nargs="+", default=["lam0.75_r0.8", "lam1_r0.8", "lam1.5_r0.8", "lam2_r0.8",
                                                     "lam1_r0.9", "lam1.2_r0.5"])
    args = ap.parse_args(argv)
    sol.solve(P.replace(gamma_l=1e-3), refinement=1)  # compile / load the Numba cache
    if args.target:
        return target(args.scenes, args.rounds, args.extra)
    variants = [v for v in VARIANTS if not args.variants or any(v[0].startswith(p) for p in args.variants)]
    for lam in args.lam:
        s = P.replace(stretch=lam, gamma_l=2 * args.ratio * P.gamma_s)
        print(f"\n### lam = {lam:g}, gamma_l/2gamma_s = {args.ratio:g}\n")
        print("| mesh | dofs | factorisations | time [s] | theta tip [deg] | theta(1 um) [deg] | height [um] |")
        print("|---|---:|---:|---:|---:|---:|---:|", flush=True)
        for label, ref, kw in variants:
            print(run(s, label, ref, kw), flush=True)


if __name__ == "__main__":
    main()
