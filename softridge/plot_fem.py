"""Figures of a FEM solution (``softridge fem --plot``): the ridge near the tip and the shear stress (Fig. 3A).

Left: the deformed free surface within +-l_s of the tip, at true aspect ratio, against the incremental
profile of eq. (solution) (arrays passed in), both shifted so that their tips coincide (as the paper's
insets of Fig. 2B, C).  Right: the given Cauchy shear stress T_rz near the tip in a 2 l_s x 2 l_s window
(current configuration), like Fig. 3A.  Drawing only: the fields are computed by the caller.

matplotlib (Agg) is imported inside the functions only.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["plot_fem"]


def plot_fem(path, result, shear, vertices, *, incremental=None) -> Path:
    """Write the two-panel figure for a FemResult to ``path`` (PNG); returns the path.

    Parameters
    ----------
    path : str or Path
    result : softridge.fem.FemResult
        Gives the surface (r, r_current, z_current), the mesh, theta and height.
    shear : ndarray (n_elements,)
        Element-centroid Cauchy shear stress T_rz (Pa).
    vertices : ndarray (n_vertices, 2)
        Current vertex positions (mesh frame).
    incremental : (r', zeta) arrays, str or None
        The incremental profile near the tip to superpose; a string is a reason it is missing, written on
        the figure; None draws the FEM alone.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.tri import Triangulation

    from .plotting import save_figure

    s, mesh = result.scene, result.mesh
    ls = s.elastocapillary_length
    i_tip = int(np.argmin(np.abs(result.r - s.drop_radius)))
    tip_c = np.array([result.r_current[i_tip], result.z_current[i_tip]])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.6))

    # ---- surface near the tip, true aspect ratio --------------------------------------------------------
    x = result.r_current - tip_c[0]
    z = result.z_current - tip_c[1]
    sel = np.abs(result.r - s.drop_radius) <= ls
    ax1.plot(x[sel] / ls, z[sel] / ls, "-", color="C0", lw=2, label=f"FEM (tip theta {math.degrees(result.theta):.2f} deg)")
    note = ""
    if isinstance(incremental, str):
        note, incremental = incremental, None
    if incremental is not None:
        rr, zz = (np.asarray(a, dtype=float) for a in incremental)
        z_tip = np.interp(s.drop_radius, rr, zz)
        ax1.plot((rr - s.drop_radius) / ls, (zz - z_tip) / ls, "--", color="C3", lw=1.5,
                 label="incremental, eq. (solution)")
    ax1.set_aspect("equal")
    ax1.set_xlabel("(r - r_tip) / l_s  (current)")
    ax1.set_ylabel("(z - z_tip) / l_s")
    ax1.set_title("ridge near the tip (true aspect ratio, tips superposed)", fontsize=9)
    if np.any(sel):
        ax1.set_ylim(float(np.min(z[sel]) / ls) - 0.35, 0.1)
    ax1.legend(fontsize=7, loc="lower center")
    if note:
        ax1.text(0.02, 0.02, note[:80], transform=ax1.transAxes, fontsize=7)

    # ---- shear stress map, 2 l_s x 2 l_s ------------------------------------------------------------
    trz, xy = shear, vertices
    X = mesh.nodes[mesh.triangles[:, :3]]
    cen = X.mean(axis=1)
    tip_m = mesh.nodes[mesh.tip] + result.u[mesh.tip]  # mesh frame (the plane model's r is shifted)
    win = (np.abs(cen[:, 0] - mesh.nodes[mesh.tip, 0]) <= 1.05 * ls) & (cen[:, 1] >= mesh.thickness - 2.1 * ls)
    tri = Triangulation((xy[:, 0] - tip_m[0]) / ls, (xy[:, 1] - tip_m[1]) / ls, mesh.triangles[:, :3])
    tri.set_mask(~win)
    vmax = float(np.percentile(np.abs(trz[win]), 98)) if np.any(win) else 1.0
    pc = ax2.tripcolor(tri, facecolors=trz, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="flat")
    fig.colorbar(pc, ax=ax2, label="shear stress T_rz [Pa] (98th percentile clip)")
    ax2.set_xlim(-1, 1)
    ax2.set_ylim(-2, max(0.3, float(np.max(z[sel]) / ls) + 0.1) if np.any(sel) else 0.3)
    ax2.set_aspect("equal")
    ax2.set_xlabel("(r - r_tip) / l_s  (current)")
    ax2.set_ylabel("(z - z_tip) / l_s")
    ax2.set_title("Cauchy shear stress near the tip (cf. Fig. 3A)", fontsize=9)
    fig.suptitle(f"FEM: lam={s.stretch:g}, gamma_l/2gamma_s={s.gamma_l / (2 * s.gamma_s):.3g}, "
                 f"l_s={ls * 1e6:.3g} um, height={result.height * 1e6:.4g} um", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path, dpi=130)
