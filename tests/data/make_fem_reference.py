"""Generate tests/data/fem_reference.json: converged FEM values for the error-estimate tests.

For each scene (the paper's scene, softridge.scene.PAPER_SCENE, varied as in SCENES) the FEM of this
tree (``softridge.fem.solve``, default h_min and far gap) at refinement 4 (n = 64 divisions per
half-ring) and, from the same run, its parent mesh (refinement 3, the level below in the nested
continuation, ``softridge.fem.estimate``).  Stored per scene and level: theta (tip, rad),
theta_1um (angle_at(1 um), rad), height (m), ndofs, wall time.  The reference value is the refinement-4
one; its own error is bounded by |level 4 - level 3| (stored as ``ref_error``; the per-level error ratio
of the height and theta(1 um) is ~8-20, so the level-4 error is a fraction of it).

Run:  PYTHONPATH=. .venv/bin/python tests/data/make_fem_reference.py [--level 4]   (~3-4 min with the nested continuation, resumable)

``--level 5 --mesh wide --out fem_reference_wide5.json`` makes the references of the default solve's error
estimate (the default mesh family; 295-350k unknowns, 1-1.5 min and ~4 GB each; the per-level cost is stored
too).

``--tip-limit --out fem_reference_wide5.json`` adds to each scene ``tip_limit``: the converged tip angle, the limit
h_min -> 0 of the tip angle (it converges to first order in h_min, not in the level; softridge.fem.estimate,
"The tip angle").  The default level and mesh at h_min = 1e-4, 1e-4/3 and 1e-4/9 l_s, extrapolated with the
observed order p (Richardson: theta_3 - (theta_2 - theta_3) / (3^p - 1)); its own error bound is the size of
that extrapolation step (~15 s for the six scenes).  The three solves must end with the same tip treatment
(``FemResult.tip_tie``) and their requested h_min, else they are different discrete problems and the script stops.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from softridge.fem import solve
from softridge.fem.post import angle_at, height, tip_face_angles
from softridge.scene import PAPER_SCENE as P

OUT = Path(__file__).with_name("fem_reference.json")


def _scene(lam, ratio):
    return P.replace(stretch=lam, gamma_l=2 * ratio * P.gamma_s)


SCENES = {"lam0.75_r0.8": _scene(0.75, 0.8), "lam1_r0.8": _scene(1.0, 0.8), "lam1.5_r0.8": _scene(1.5, 0.8),
          "lam2_r0.8": _scene(2.0, 0.8), "lam1.2_r0.5": _scene(1.2, 0.5), "lam1_r0.9": _scene(1.0, 0.9)}


TIP_H_MIN = (1e-4, 1e-4 / 3, 1e-4 / 9)
"""Smallest edges of the tip-limit solves, in l_s."""


def richardson(values):
    """(limit, observed order) from three values at h, h/3, h/9 (first-order-like convergence)."""
    d1, d2 = values[0] - values[1], values[1] - values[2]
    order = math.log(abs(d1 / d2)) / math.log(3.0)
    return values[2] - d2 / (3.0 ** order - 1.0), order


def tip_limit(scene, **options):
    """The h_min -> 0 limit of the tip angle (rad) by Richardson extrapolation from TIP_H_MIN: a dict with
    ``theta``, ``ref_error`` (the extrapolation step), ``order`` and the three ``values``."""
    ls = scene.elastocapillary_length
    runs = [solve(scene, h_min=f * ls, max_time=600.0, **options) for f in TIP_H_MIN]
    same = all(math.isclose(r.h_min, f * ls, rel_tol=1e-6) for r, f in zip(runs, TIP_H_MIN))
    if not same or len({r.tip_tie for r in runs}) > 1:  # another discrete problem: no Richardson across them
        raise RuntimeError(f"tip limit: the solves' h_min / l_s {[r.h_min / ls for r in runs]} or tip ties "
                           f"{[r.tip_tie for r in runs]} differ from one another")
    v = [r.theta for r in runs]
    limit, order = richardson(v)
    return {"theta": limit, "ref_error": abs(v[2] - limit), "order": order, "values": v,
            "h_min_over_ls": list(TIP_H_MIN), "tip_tie": runs[0].tip_tie}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--tip-limit", action="store_true", help="add the tip angle's h_min -> 0 limit to --out")
    ap.add_argument("--level", type=int, default=4)
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--mesh", default="narrow", choices=("narrow", "wide"))
    ap.add_argument("--out", default=OUT.name, help="file name in tests/data")
    args = ap.parse_args(argv)
    out = OUT.with_name(args.out)
    doc = json.loads(out.read_text()) if out.exists() else {"scenes": {}}
    if args.tip_limit:
        for name, s in SCENES.items():
            if not args.only or name in args.only:
                doc["scenes"][name]["tip_limit"] = tip_limit(s)
                print(name, doc["scenes"][name]["tip_limit"], flush=True)
        doc["tip_limit_provenance"] = ("tests/data/make_fem_reference.py --tip-limit: softridge.fem.solve(scene, "
                                       "h_min=f l_s) for f in TIP_H_MIN, Richardson with the observed order")
        out.write_text(json.dumps(doc, indent=1))
        return
    doc["provenance"] = (f"tests/data/make_fem_reference.py --level {args.level}"
                         + (f" --mesh {args.mesh} --out {args.out}" if out != OUT else "")
                         + f": softridge.fem.solve(scene, refinement={args.level}, mesh=\"{args.mesh}\") "
                         f"(parent level {args.level - 1} from the same run)")
    for name, s in SCENES.items():
        if args.only and name not in args.only:
            continue
        if name in doc["scenes"] and doc["scenes"][name].get("level") == args.level:
            continue
        t0 = time.perf_counter()
        r = solve(s, refinement=args.level, mesh=args.mesh, max_time=7200.0)
        wall = time.perf_counter() - t0
        pm, pu = r._parent
        tm, tp = tip_face_angles(pm, pu)
        coarse = {"theta": math.pi - tm - tp, "theta_1um": angle_at(pm, pu, 1e-6), "height": height(pm, pu)}
        fine = {"theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height}
        doc["scenes"][name] = {
            "level": args.level,
            "scene": {"stretch": s.stretch, "gamma_l": s.gamma_l, "gamma_s": s.gamma_s,
                      "shear_modulus": s.shear_modulus, "thickness": s.thickness, "drop_radius": s.drop_radius,
                      "contact_angle": s.contact_angle},
            "reference": fine, "parent": coarse,
            "ref_error": {k: abs(fine[k] - coarse[k]) for k in fine},
            "ndofs": r.ndofs, "wall_time": wall, "notes": r.notes}
        if out != OUT:
            doc["scenes"][name].update(mesh=args.mesh, levels=r.timings["levels"])
        out.write_text(json.dumps(doc, indent=1))
        print(name, f"{wall:.1f} s", fine, flush=True)


if __name__ == "__main__":
    sys.exit(main())
