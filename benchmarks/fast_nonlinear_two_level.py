"""The two-level FEM error of the fast table's held-out term, checked on the six paper scenes.

    OMP_NUM_THREADS=1 PYTHONPATH=$PWD nice -n 19 .venv/bin/python benchmarks/fast_nonlinear_two_level.py

solves each scene of tests/data/fem_reference.json (refinement-4 references, their parent level 3 from
the same run) at refinement 2 and 3, mesh "narrow" (the table's meshes), writes
benchmarks/fast_nonlinear_build_r3/two_level.json and prints, per quantity (tip, theta(1 um), height),
|r3 - r2|, |r2 - r4|, their ratio (the K that |r2 - r4| needs) and the convergence ratio
rho = |r3 - r4| / |r2 - r3| with 1 / (1 - rho), the factor from |r3 - r2| to |r2 - converged| if the error
falls geometrically by rho per level.
"""

from __future__ import annotations

import json
from pathlib import Path

from softridge import Scene, fem

HERE = Path(__file__).resolve().parent
REF = HERE.parent / "tests" / "data" / "fem_reference.json"
OUT = HERE / "fast_nonlinear_build_r3" / "two_level.json"
KEYS = ("theta", "theta_1um", "height")


def values(res) -> dict:
    return {"theta": res.theta, "theta_1um": res.angle_at(1e-6), "height": res.height}


def main():
    ref = json.loads(REF.read_text())["scenes"]
    out = json.loads(OUT.read_text()) if OUT.exists() else {}
    for name, d in ref.items():
        if name not in out:
            sc = Scene(**d["scene"])
            r = {f"r{n}": values(fem.solve(sc, refinement=n, mesh="narrow")) for n in (2, 3)}
            out[name] = {**r, "r4": d["reference"], "r3_reference_run": d["parent"]}
            OUT.write_text(json.dumps(out, indent=1))
    print("scene          qty        |r3-r2|     |r2-r4|   K needed   rho   1/(1-rho)   r3 vs ref-run r3")
    for name, o in out.items():
        for k in KEYS:
            d32, d24, d34 = abs(o["r3"][k] - o["r2"][k]), abs(o["r2"][k] - o["r4"][k]), abs(o["r3"][k] - o["r4"][k])
            rho = d34 / d32 if d32 else float("nan")
            k_needed = d24 / d32 if d32 else float("nan")
            geometric = 1 / (1 - rho) if rho < 1 else float("inf")
            print(f"{name:14s} {k:9s} {d32:10.3e} {d24:10.3e} {k_needed:8.2f} {rho:6.2f} {geometric:9.2f}   "
                  f"{abs(o['r3'][k] - o['r3_reference_run'][k]):.1e}")


if __name__ == "__main__":
    main()
