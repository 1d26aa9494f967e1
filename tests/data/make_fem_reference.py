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


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--level", type=int, default=4)
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--mesh", default="narrow", choices=("narrow", "wide"))
    ap.add_argument("--out", default=OUT.name, help="file name in tests/data")
    args = ap.parse_args(argv)
    out = OUT.with_name(args.out)
    doc = json.loads(out.read_text()) if out.exists() else {"scenes": {}}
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
        pm, pu = r._parent[:2]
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
