"""profile (eq. solution) timed side by side: this tree against earlier git revisions, in one run.

Cases (warm, best of --repeat, each revision in its own subprocess, revisions interleaved round by round):
* ``far``: profile(PAPER_SCENE, [1e10]) (one point far beyond the layer's decay length), with a timeout;
* ``paper2000``, ``paper2000-lam1.5``: 2000 points uniformly on r' in [0, 3 rho], rtol 1e-9;
* ``thin2000``: l_s = 10 nm, H = 10 nm, rho = 1 mm (h/rho = 1e-5: the contour mode), 2000 points, rtol 1e-9;
* ``stiff2000``: mu = 1e5 Pa on the paper's layer (C = rho g_inf / l_s = 8.9e3), 2000 points, rtol 1e-9;
* ``largeC2000``: a stiff half-space, C = 6.3e5 (mu = 410 kPa, gamma_s = 2.4 mN/m, rho = 1.5 mm,
  lam = 1.4), 2000 points at rtol 1e-9, and at the first of 1e-9, 3e-9, 1e-8, ... the revision reaches.

A case that raises prints the exception's first words; one that exceeds --timeout prints "> T s".

Usage:  .venv/bin/python benchmarks/profile_side_by_side.py --rev bf55747 --rev 079e088 [--repeat 5]
(2 cores shared with other jobs: quote ratios from one run.)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

WORKER = r"""
import json, math, sys, time
import numpy as np
import softridge
from softridge import PAPER_SCENE, Scene
from softridge.incremental import profile
case, repeat = sys.argv[1], int(sys.argv[2])
LARGE_C = Scene(shear_modulus=4.1e5, thickness=math.inf, gamma_s=2.4e-3, gamma_l=5e-3, drop_radius=1.5e-3,
                stretch=1.4, contact_angle=math.radians(40))
x = np.linspace(0.0, 3.0, 2000)
if case == "far":
    scene, r, rtols = PAPER_SCENE, np.array([1e10]), [1e-9]
elif case == "paper2000":
    scene, r, rtols = PAPER_SCENE, x * PAPER_SCENE.drop_radius, [1e-9]
elif case == "paper2000-lam1.5":
    scene = PAPER_SCENE.replace(stretch=1.5)
    r, rtols = x * scene.drop_radius, [1e-9]
elif case == "thin2000":
    scene = Scene(shear_modulus=1e6, thickness=1e-8, gamma_s=20e-3, gamma_l=48e-3, drop_radius=1e-3, stretch=1.0,
                  contact_angle=math.pi / 2)
    r, rtols = x * scene.drop_radius, [1e-9]
elif case == "stiff2000":
    scene = PAPER_SCENE.replace(shear_modulus=1e5)
    r, rtols = x * scene.drop_radius, [1e-9]
else:
    scene, r, rtols = LARGE_C, x * LARGE_C.drop_radius, [1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 1e-6]
out = {"file": softridge.__file__}
for rtol in rtols:
    try:
        t = time.perf_counter()
        res = profile(scene, r, rtol=rtol)
        first = time.perf_counter() - t
        best = first
        for _ in range(repeat):
            t = time.perf_counter()
            res = profile(scene, r, rtol=rtol)
            best = min(best, time.perf_counter() - t)
        out[f"{rtol:g}"] = {"time": best, "max_error_rel": float(res.max_error / abs(res.height)),
                            "nodes": int(res.metadata["real_nodes"])}
        break
    except (RuntimeError, ValueError) as exc:
        out[f"{rtol:g}"] = {"error": type(exc).__name__ + ": " + str(exc)[:60] + " ... " + str(exc)[-24:]}
print(json.dumps(out))
"""

CASES = ("far", "paper2000", "paper2000-lam1.5", "thin2000", "stiff2000", "largeC2000")


def checkout(rev: str) -> str:
    dest = Path(tempfile.gettempdir()) / f"softridge_rev_{rev}"
    if not (dest / "softridge").is_dir():
        dest.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return str(dest)


def run(path: str, case: str, repeat: int, timeout: float) -> dict:
    env = dict(os.environ, PYTHONPATH=path)
    try:
        out = subprocess.run([sys.executable, "-c", WORKER, case, str(repeat)], env=env, capture_output=True,
                             text=True, timeout=timeout, cwd=tempfile.gettempdir())
    except subprocess.TimeoutExpired:
        return {"timeout": timeout}
    if out.returncode:
        return {"crash": out.stderr.strip().splitlines()[-1][:100]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def fmt(res: dict) -> str:
    if "timeout" in res:
        return f"> {res['timeout']:.0f} s"
    if "crash" in res:
        return res["crash"]
    parts = []
    for key, val in res.items():
        if key == "file":
            continue
        if "error" in val:
            parts.append(f"rtol {key}: {val['error']}")
        else:
            parts.append(f"rtol {key}: {1e3 * val['time']:.1f} ms (err {val['max_error_rel']:.1e}, "
                         f"{val['nodes']} nodes)")
    return "; ".join(parts)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", action="append", default=[], help="git revision to compare (repeatable)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=2, help="interleaved rounds per case (best kept)")
    ap.add_argument("--timeout", type=float, default=60.0, help="per case and revision (s)")
    ap.add_argument("--case", action="append", choices=CASES, help="only these cases (repeatable; default all)")
    args = ap.parse_args(argv)
    cases = args.case or CASES
    trees = {"this tree": str(ROOT)} | {rev: checkout(rev) for rev in args.rev}
    for path in trees.values():  # compile (or load) each tree's Numba cache once
        run(path, "paper2000", 0, 600.0)
    results = {}
    for case in cases:
        for _ in range(args.rounds):
            for name, path in trees.items():
                res = run(path, case, args.repeat, args.timeout)
                old = results.get((case, name))
                if old is None or _best(res) < _best(old):
                    results[(case, name)] = res
    for case in cases:
        print(case)
        for name in trees:
            print(f"  {name:>10}: {fmt(results[(case, name)])}")


def _best(res: dict) -> float:
    times = [v["time"] for k, v in res.items() if k != "file" and isinstance(v, dict) and "time" in v]
    return min(times) if times else float("inf")


if __name__ == "__main__":
    main()
