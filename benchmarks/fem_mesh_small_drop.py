"""Small drops on thick layers (rho < 2 h): the FEM meshes of ``softridge.fem.mesh`` checked four ways.

Usage::

    python benchmarks/fem_mesh_small_drop.py [--parts limit convergence continuity hard]

* ``limit``: rho = 20 um, lam = 1, H = 80, 400, 2000 um (rho/H -> 0): the FEM profile at zero load
  (tests/small_load.py) against the incremental profile (``softridge.incremental.profile``), refinements 1, 2.
* ``convergence``: rho = 20 um, H = 80 um, gamma_l/2gamma_s = 0.3, refinements 1-3: values, estimates,
  unknowns, times, smallest angle, the global vertical balance and the tip balances (``FemResult.tip_balances``).
* ``continuity``: refinement 1, gamma_l/2gamma_s = 0.5, H = 80 um, rho around 2 h (compressed wet side below,
  large-drop mesh from 2 h on) and around h / CLIP_RATIO (clipped rings below, compressed above).
* ``hard``: rho = 20 um, H = 80 um at the paper's gamma_l/2gamma_s = 0.8, refinement 1, max_time 60 s.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from softridge import fem
from softridge.fem.mesh import CLIP_RATIO
from softridge.scene import PAPER_SCENE as P

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from small_load import zero_load_response  # noqa: E402

RHO, H = 20e-6, 80e-6


def _scene(rho=RHO, thickness=H, ratio=0.3):
    return P.replace(drop_radius=rho, thickness=thickness, gamma_l=2 * ratio * P.gamma_s)


def limit():
    from softridge.incremental import profile

    print("| H [um] | rho/H | refinement | dofs | max abs(FEM - incremental) / peak | at r' [um] | tip zeta: FEM / incremental - 1 |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for thickness in (80e-6, 400e-6, 2000e-6):
        base = P.replace(drop_radius=RHO, thickness=thickness)
        for ref in (1, 2):
            z0, res = zero_load_response(base, ref)
            inc = profile(base, res.r, rtol=1e-8).zeta / base.gamma_l
            d = np.abs(z0 - inc)
            tip = np.argmin(np.abs(res.r - RHO))
            print(f"| {thickness * 1e6:g} | {RHO / thickness:.3g} | {ref} | {res.ndofs} | {d.max() / np.abs(inc).max():.2e} | "
                  f"{res.r[np.argmax(d)] * 1e6:.2f} | {z0[tip] / inc[tip] - 1:+.1e} |", flush=True)


def convergence():
    print("| refinement | dofs | time [s] | theta tip [deg] (est.) | theta(1 um) [deg] (est.) | height [um] (est.) | "
          "min angle [deg] | force balance residual / scale | BCTL1 / gamma_l | BCTL2 / gamma_l | J- | notes |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for ref in (1, 2, 3):
        t = time.perf_counter()
        r = fem.solve(_scene(), refinement=ref)
        dt = time.perf_counter() - t
        b = r.tip_balances()
        e = r.error
        print(f"| {ref} | {r.ndofs} | {dt:.1f} | {math.degrees(r.theta):.5f} ({math.degrees(e['theta']):.2g}) | "
              f"{math.degrees(r.angle_at(1e-6)):.5f} ({math.degrees(e['theta_1um']):.2g}) | {r.height * 1e6:.6f} "
              f"({e['height'] * 1e6:.2g}) | {r.min_angle_deg:.1f} | {r.force_balance['residual_z'] / r.force_balance['scale']:.1e} | "
              f"{b['bctl1']['residual_rel']:.3f} | {b['bctl2']['residual_rel']:.3f} | {r.tip_surface['J_minus']:.2f} | "
              f"{'; '.join(r.notes)} |", flush=True)


def continuity():
    print("| rho/h | mesh | theta tip [deg] (est.) | theta(1 um) [deg] (est.) | height [um] (est.) | min angle [deg] |")
    print("|---:|---|---:|---:|---:|---:|")
    for f in (1.99, 2.0, 2.01, 0.653, 0.66, 1 / CLIP_RATIO + 1e-4, 0.673):
        r = fem.solve(_scene(rho=f * H, ratio=0.5), refinement=1)
        mesh = "large drop" if f >= 2 else ("clipped rings" if f * CLIP_RATIO <= 1 else "compressed wet side")
        e = r.error
        print(f"| {f:.4f} | {mesh} | {math.degrees(r.theta):.5f} ({math.degrees(e['theta']):.2g}) | "
              f"{math.degrees(r.angle_at(1e-6)):.5f} ({math.degrees(e['theta_1um']):.2g}) | {r.height * 1e6:.6f} "
              f"({e['height'] * 1e6:.2g}) | {r.min_angle_deg:.1f} |", flush=True)


def hard():
    t = time.perf_counter()
    try:
        r = fem.solve(_scene(ratio=0.8), refinement=1, max_time=60)
        print(f"converged in {time.perf_counter() - t:.1f} s: theta {math.degrees(r.theta):.3f} deg, height "
              f"{r.height * 1e6:.4f} um; {'; '.join(r.notes)}")
    except fem.FemConvergenceError as exc:
        print(f"FemConvergenceError after {time.perf_counter() - t:.1f} s, reason: {exc.reason}")


def main(argv=None):
    parts = {"limit": limit, "convergence": convergence, "continuity": continuity, "hard": hard}
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--parts", nargs="+", choices=list(parts), default=list(parts))
    for name in ap.parse_args(argv).parts:
        print(f"\n### {name}\n", flush=True)
        parts[name]()


if __name__ == "__main__":
    main()
