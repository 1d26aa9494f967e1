"""Is the lam = 0.75 height mesh-dependent or path-dependent?  Cross-mesh Newton on the paper's scene.

Usage::

    python benchmarks/fem_uniqueness.py [--lam 0.75] [--ratio 0.8] [--refinement 2]

Two meshes of the same level that differ only in the column cap of the structured blocks (default 1.5 and
3 row heights, ``softridge.fem.mesh.build_mesh``) give different heights at lam = 0.75.  Each solution is
transferred to the other mesh (``softridge.fem.estimate.transfer``) and Newton is run there at the full
load.  If Newton lands on the other mesh's own solution, each mesh has one (locally unique) equilibrium and
the difference is a discretisation effect; if it stays near the transferred state, the same mesh carries two
equilibria (path dependence).  Also prints zeta along the surface (prestretched r', in units of the
prestretched thickness h from the contact line) for both meshes: where they differ is where the mesh
matters.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math

import numpy as np

import softridge.fem.solution as sol
from softridge.fem.assembly import Assembler
from softridge.fem.estimate import transfer
from softridge.fem.mesh import build_mesh
from softridge.fem.post import height
from softridge.fem.solver import CAUTIOUS, NewtonOptions, continuation
from softridge.scene import PAPER_SCENE as P


def solve_on(scene, refinement, **mesh_kw):
    sol.build_mesh = functools.partial(build_mesh, **mesh_kw)
    try:
        return sol.solve(scene, refinement=refinement, error_estimate=False)
    finally:
        sol.build_mesh = build_mesh


def newton_on(scene, src, dst):
    """Newton at the full load on ``dst``'s mesh from ``src``'s solution; (height, iterations)."""
    asm = Assembler(dst.mesh, scene.shear_modulus, scene.stretch, scene.gamma_s, scene.contact_angle,
                    drop_radius=scene.drop_radius, tip_tie=dst.tip_tie)
    x0 = transfer(src.mesh, src.u, src.p, dst.mesh)
    x0[asm.fixed] = 0.0
    opts = NewtonOptions() if dst.tip_tie else dataclasses.replace(NewtonOptions(), **CAUTIOUS)
    x, _, steps = continuation(asm, scene.gamma_l, opts, f_ref=2 * math.pi * scene.drop_radius * scene.gamma_s,
                               x0=x0, t0=1.0)
    return height(dst.mesh, x[: asm.n_u].reshape(-1, 2)), sum(s["iterations"] for s in steps)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lam", type=float, default=0.75)
    ap.add_argument("--ratio", type=float, default=0.8)
    ap.add_argument("--refinement", type=int, default=2)
    ap.add_argument("--caps", type=float, nargs=2, default=[1.5, 3.0])
    args = ap.parse_args(argv)
    s = P.replace(stretch=args.lam, gamma_l=2 * args.ratio * P.gamma_s)
    h = s.prestretched_thickness
    a, b = (solve_on(s, args.refinement, column_cap=c) for c in args.caps)
    print(f"# lam = {args.lam}, gamma_l/2gamma_s = {args.ratio}, refinement {args.refinement}, h = {h * 1e6:.2f} um")
    print(f"mesh A (column cap {args.caps[0]}): height {a.height * 1e6:.6f} um; mesh B (cap {args.caps[1]}): "
          f"{b.height * 1e6:.6f} um")
    for src, dst, label in ((a, b, "A's solution, Newton on mesh B"), (b, a, "B's solution, Newton on mesh A")):
        hh, it = newton_on(s, src, dst)
        print(f"{label}: height {hh * 1e6:.6f} um after {it} Newton iterations (start {src.height * 1e6:.6f} um, "
              f"mesh's own solution {dst.height * 1e6:.6f} um)")
    print("| (r' - rho)/h | zeta A [um] | zeta B [um] |")
    print("|---:|---:|---:|")
    rho = s.drop_radius
    for d in (-rho / h, -5, -2, -1, -0.3, 0, 0.3, 1, 2, 5, 10, 20, 39.99):
        x = rho + d * h
        print(f"| {d:+.2f} | {np.interp(x, a.r, a.zeta) * 1e6:+.5f} | {np.interp(x, b.r, b.zeta) * 1e6:+.5f} |")


if __name__ == "__main__":
    main()
