"""The K of the two-level FEM term per observation distance: |FEM(2) - FEM(4)| / |FEM(3) - FEM(2)| on the six paper
scenes, at the tip and at every tabulated delta.

    OMP_NUM_THREADS=1 PYTHONPATH=$PWD nice -n 10 .venv/bin/python benchmarks/fast_nonlinear_k_delta.py

solves each scene of tests/data/fem_reference.json at refinements 2, 3 and 4 (mesh "narrow", the table's meshes),
keeps the tip angle, ``angle_at`` at delta = l_s 10**coords.DELTA_EXPONENTS and the height in
``benchmarks/fast_nonlinear_k_delta.json`` (resumable), and prints per quantity the largest K needed over the
scenes (``validate.K_ANGLE`` = 3 is used for every angle, ``validate.K_HEIGHT`` = 2 for the height).
"""

from __future__ import annotations

import json
from pathlib import Path

from softridge import Scene, fem
from softridge._fast_nonlinear import coords as C

HERE = Path(__file__).resolve().parent
REF = HERE.parent / "tests" / "data" / "fem_reference.json"
OUT = HERE / "fast_nonlinear_k_delta.json"
NAMES = ["tip"] + [f"1e{e:+.2f}" for e in C.DELTA_EXPONENTS] + ["height"]


def values(res, ls) -> list:
    return [res.theta] + [res.angle_at(ls * 10.0 ** e) for e in C.DELTA_EXPONENTS] + [res.height]


def main():
    ref = json.loads(REF.read_text())["scenes"]
    out = json.loads(OUT.read_text()) if OUT.exists() else {}
    for name, d in ref.items():
        sc = Scene(**d["scene"])
        for n in (2, 3, 4):
            key = f"r{n}"
            if key not in out.get(name, {}):
                out.setdefault(name, {})[key] = values(fem.solve(sc, refinement=n, mesh="narrow"),
                                                       sc.elastocapillary_length)
                OUT.write_text(json.dumps(out, indent=1))
                print(f"{name} refinement {n} done", flush=True)
    print("# quantity (delta/l_s) | K needed = |r2 - r4| / |r3 - r2|, per scene | largest | |r3 - r2| largest [deg or %]")
    for k, q in enumerate(NAMES):
        ks, d32 = [], []
        for name, o in out.items():
            a = abs(o["r3"][k] - o["r2"][k])
            ks.append(abs(o["r2"][k] - o["r4"][k]) / a if a else float("nan"))
            d32.append(a / abs(o["r4"][k]) * 100 if q == "height" else a * 57.29577951308232)
        print(f"  {q:9s} | " + " ".join(f"{x:5.2f}" for x in ks) + f" | {max(ks):5.2f} | {max(d32):.4f}")


if __name__ == "__main__":
    main()
