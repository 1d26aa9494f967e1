"""Direct FEM values or FEM - incremental corrections: which tabulated quantity interpolates best?

For a build directory (``softridge tables build --out DIR``), tabulates on the same nodes (those with u > 0: the
incremental profile of the plane-limit nodes, rho = 1e4 H, costs minutes) either the FEM's
values themselves (what ``softridge.fast_nonlinear`` ships: phi = (pi - theta)/(2 asin q), height mu/gamma_l)
or the corrections to the incremental theory of the same scene (theta_FEM(delta) - theta_inc(delta), with the
incremental chord angles on ``softridge.incremental.profile`` at the same Euclidean distances; height
h_FEM / h_inc), interpolates both the same way (cubic splines, ``softridge._fast_nonlinear.table``) and
prints the largest |prediction - FEM| over the held-out FEM solves.  The correction route needs the
incremental profile at prediction time (Numba, ~1 ms per scene at 17 distances plus the root finds): the
point is to know what it would buy.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/fast_nonlinear_representation.py DIR [--partial]
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C
from softridge._fast_nonlinear.table import Table

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fast_nonlinear_study import incremental_angles  # noqa: E402  (the chord-angle definition, one copy)


RTOL = 1e-6  # the plane-limit nodes (rho = 1e4 H) are stiff scenes for the quadrature (C ~ 3e5)


def incremental(scene, deltas):
    """Chord angles (rad) of the incremental profile at Euclidean distances ``deltas`` (m) from the tip, and
    its height (the definition of FemResult.angle_at on the incremental surface; fast_nonlinear_study.py)."""
    angles, height = incremental_angles(scene, deltas, rtol=RTOL)
    return np.array(angles), float(height)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=Path)
    ap.add_argument("--partial", action="store_true")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "t.npz"
        print(f"# table: {B.assemble(a.dir, target=target, partial=a.partial)}")
        with np.load(target) as f:
            data = {k: f[k] for k in f.files}
    # the incremental profile of the plane-limit nodes (rho = 1e4 H) costs minutes per scene: compare both
    # representations on the sub-table u >= the smallest positive u node (and the held-out scenes there)
    keep = [m for m, u in enumerate(data["u_nodes"]) if u > 0]
    u_min = float(data["u_nodes"][keep[0]])
    for k in ("phi", "phi_err", "hn", "hn_err", "solved", "filled"):
        data[k] = data[k][:, :, :, keep]
    data["u_nodes"] = data["u_nodes"][keep]
    sel = data["ho_points"][:, 3] >= u_min
    for k in ("ho_points", "ho_phi", "ho_phi_err", "ho_hn", "ho_hn_err"):
        data[k] = data[k][sel]
    print(f"# sub-table u in [{u_min}, 1] (rho/H <= {1 / u_min:g} / y_max): {int(sel.sum())} held-out scenes")
    ls = 30e-3 / (2 * 1e3)
    deltas = ls * 10.0 ** np.asarray(C.DELTA_EXPONENTS)
    qn, ln, hn_, un = (list(data[k]) for k in ("q_nodes", "lam_nodes", "h_nodes", "u_nodes"))
    nd = len(deltas)
    # corrections at the nodes (in phi units: (theta_inc - theta_FEM)/(2 asin q) = phi_FEM - phi_inc)
    corr = np.array(data["phi"][..., 1:], copy=True)
    ratio = np.array(data["hn"], copy=True)
    import itertools
    for i, j, k, m in itertools.product(range(len(qn)), range(len(ln)), range(len(hn_)), range(len(un))):
        s = C.scene_of(qn[i], ln[j], hn_[k], un[m])
        inc, h_inc = incremental(s, deltas)
        dn = C.neumann_deflection(qn[i])
        corr[i, j, k, m] = data["phi"][i, j, k, m, 1:] - (math.pi - inc) / dn
        ratio[i, j, k, m] = data["hn"][i, j, k, m] / (h_inc * s.shear_modulus / s.gamma_l)
    direct = Table(data)
    cdata = dict(data)
    cdata["phi"] = np.concatenate([data["phi"][..., :1], corr], axis=-1)
    cdata["hn"] = ratio
    ctab = Table(cdata)
    rows = []
    for p, phi, hn in zip(data["ho_points"], data["ho_phi"], data["ho_hn"]):
        s = C.scene_of(*p)
        inc, h_inc = incremental(s, deltas)
        dn = C.neumann_deflection(p[0])
        fem = math.pi - dn * phi[1:]
        vd = direct.values_at(*p)
        vc = ctab.values_at(*p)
        pred_d = math.pi - dn * vd[1:1 + nd]
        pred_c = inc - dn * vc[1:1 + nd]
        h_fem = hn
        rows.append((p, np.degrees(np.abs(pred_d - fem)).max(), np.degrees(np.abs(pred_c - fem)).max(),
                     abs(vd[-1] - h_fem) / h_fem,
                     abs(vc[-1] * h_inc * s.shear_modulus / s.gamma_l - h_fem) / h_fem))
    print("# held-out: q lam H/l_s u | worst angle_at over delta [deg]: direct, correction | height [%]: direct, "
          "correction (h_FEM/h_inc tabulated)")
    for p, ad, ac, hd, hc in rows:
        print(f"  {p[0]:.3f} {p[1]:.3f} {p[2]:6.2f} {p[3]:.2f} | {ad:7.3f} {ac:7.3f} | {100 * hd:7.3f} {100 * hc:7.3f}")
    r = np.array([x[1:] for x in rows])
    print(f"# worst over {len(rows)} held-out: angle direct {r[:, 0].max():.3f} deg, correction {r[:, 1].max():.3f} "
          f"deg; height direct {100 * r[:, 2].max():.3f} %, correction {100 * r[:, 3].max():.3f} %")


if __name__ == "__main__":
    main()
