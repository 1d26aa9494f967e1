"""Warm time of ``softridge.fast_nonlinear.predict`` (+ angle_at at a few distances), and its cold import.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/fast_nonlinear_speed.py [--n 5000]

Prints the median over 5 batches of ``--n`` calls (microseconds per call) for: predict alone; predict and
angle_at / angle_error at 3 distances (what ``softridge theta`` needs); and the wall time of a fresh
``python -c "import softridge.fast_nonlinear as f; f.predict(s)"`` (import + table load + first call).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

from softridge import fast_nonlinear as F
from softridge.scene import Scene


def scene():
    d = F.DOMAIN
    lam = min(max(1.2, d["stretch"][0]), d["stretch"][1])
    q = min(0.7, d["gamma_l/2gamma_s"][1])
    return Scene(shear_modulus=1e3, thickness=80e-6, gamma_s=30e-3, gamma_l=2 * q * 30e-3, drop_radius=1.33e-3,
                 stretch=lam)


def per_call(fn, n):
    fn()
    out = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(n):
            fn()
        out.append((time.perf_counter() - t) / n * 1e6)
    return statistics.median(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=5000)
    n = ap.parse_args().n
    s = scene()
    deltas = (0.5e-6, 1e-6, 5e-6)

    def full():
        p = F.predict(s)
        for d in deltas:
            p.angle_at(d)
            p.angle_error(d)

    print(f"# scene: q = {s.gamma_l / 2 / s.gamma_s:.2f}, lam = {s.stretch}, H = 80 um, rho = 1.33 mm (mu = 1 kPa, "
          f"gamma_s = 30 mN/m); median of 5 x {n} calls")
    print(f"predict                                   {per_call(lambda: F.predict(s), n):8.1f} us")
    print(f"predict + angle_at/angle_error at 3 deltas {per_call(full, n):8.1f} us")
    code = ("import softridge.fast_nonlinear as f; from softridge.scene import Scene; "
            f"f.predict(Scene(shear_modulus=1e3, thickness=80e-6, gamma_s=30e-3, gamma_l={s.gamma_l!r}, "
            f"drop_radius=1.33e-3, stretch={s.stretch!r}))")
    cold = []
    for _ in range(3):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        cold.append(time.perf_counter() - t)
    print(f"cold: fresh interpreter, import + table load + one predict: {min(cold) * 1e3:.0f} ms (best of 3)")


if __name__ == "__main__":
    main()
