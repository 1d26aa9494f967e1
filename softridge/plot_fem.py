"""The figure of a FEM solution (``softridge fem --plot``): four panels, drawing only.

(a) the deformed free surface within +-l_s of the tip, at true aspect ratio, against the incremental profile
of eq. (solution), both shifted so that their tips coincide (as the insets of the paper's Fig. 2B, C);
(b) the Cauchy shear stress T_rz near the tip in a 2 l_s x 2 l_s window (current configuration), like
Fig. 3A; (c) the opening angle theta(delta) seen at observation distance delta from the tip, with the tip
angle and the closed forms; (d) the vertical Eshelby force at the tip against its closed forms, with the
terms of the vertical balance (eq. BCTL1).  Every field is computed by the caller (``softridge.commands.fem``) and passed in.

matplotlib (Agg) is imported inside the function only.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["plot_fem"]


def plot_fem(path, result, shear, vertices, *, incremental=None, theta_delta=None, references=None,
             balance=None) -> Path:
    """Write the figure for a FemResult to ``path``; returns the path.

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
        The incremental profile near the tip to superpose; a string is the reason it is missing, written
        on the figure; None draws the FEM alone.
    theta_delta : (delta [m], theta [rad]) arrays, optional
        theta(delta) for panel (c).
    references : mapping legend name -> angle (rad), optional
        Horizontal reference lines in panel (c) (e.g. "Neumann", "linear theory").
    balance : dict, optional
        For panel (d), in N/m: ``{"eshelby": (FEM f^E_z, its spread), "closed_forms": {label: f^E_z},
        "terms": {label: value}}`` (the terms of the vertical balance, printed in the panel's title).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.tri import Triangulation

    from .plotting import MODEL_NAMES, save_figure, scene_label

    s, mesh = result.scene, result.mesh
    ls = s.elastocapillary_length
    i_tip = int(np.argmin(np.abs(result.r - s.drop_radius)))
    tip_c = np.array([result.r_current[i_tip], result.z_current[i_tip]])
    fig, axes = plt.subplots(2, 2, figsize=(11.0, 9.0), layout="constrained")
    (ax1, ax2), (ax3, ax4) = axes
    xlab = r"$(r - r_\mathrm{tip})\,/\,\ell_s$"
    ylab = r"$(z - z_\mathrm{tip})\,/\,\ell_s$"

    # ---- (a) surface near the tip, true aspect ratio ----------------------------------------------------
    x = result.r_current - tip_c[0]
    z = result.z_current - tip_c[1]
    sel = np.abs(result.r - s.drop_radius) <= ls
    ax1.plot(x[sel] / ls, z[sel] / ls, "-", color="C3", lw=2,
             label=rf"FEM, tip $\theta$ = {math.degrees(result.theta):.2f}°")
    note = ""
    if isinstance(incremental, str):
        note, incremental = incremental, None
    if incremental is not None:
        rr, zz = (np.asarray(a, dtype=float) for a in incremental)
        z_tip = np.interp(s.drop_radius, rr, zz)
        ax1.plot((rr - s.drop_radius) / ls, (zz - z_tip) / ls, "--", color="C0", lw=1.5,
                 label=MODEL_NAMES["incremental"])
    ax1.set_aspect("equal")
    ax1.set_xlabel(xlab)
    ax1.set_ylabel(ylab)
    ax1.set_title("(a) ridge near the tip (true aspect ratio, tips superposed)", fontsize=9, loc="left")
    if np.any(sel):
        ax1.set_ylim(float(np.min(z[sel]) / ls) - 0.35, 0.1)
    ax1.legend(fontsize=8, loc="lower center")
    if note:
        ax1.text(0.02, 0.02, note[:80], transform=ax1.transAxes, fontsize=7)

    # ---- (b) shear stress map, 2 l_s x 2 l_s ----------------------------------------------------------
    trz, xy = shear, vertices
    X = mesh.nodes[mesh.triangles[:, :3]]
    cen = X.mean(axis=1)
    tip_m = mesh.nodes[mesh.tip] + result.u[mesh.tip]  # mesh frame (the plane model's r is shifted)
    win = (np.abs(cen[:, 0] - mesh.nodes[mesh.tip, 0]) <= 1.05 * ls) & (cen[:, 1] >= mesh.thickness - 2.1 * ls)
    tri = Triangulation((xy[:, 0] - tip_m[0]) / ls, (xy[:, 1] - tip_m[1]) / ls, mesh.triangles[:, :3])
    tri.set_mask(~win)
    vmax = float(np.percentile(np.abs(trz[win]), 98)) if np.any(win) else 1.0
    pc = ax2.tripcolor(tri, facecolors=trz, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="flat")
    fig.colorbar(pc, ax=ax2, label=r"shear stress $T_{rz}$ (Pa), clipped at the 98th percentile")
    ax2.set_xlim(-1, 1)
    ax2.set_ylim(-2, max(0.3, float(np.max(z[sel]) / ls) + 0.1) if np.any(sel) else 0.3)
    ax2.set_aspect("equal")
    ax2.set_xlabel(xlab)
    ax2.set_ylabel(ylab)
    ax2.set_title("(b) Cauchy shear stress near the tip (cf. Fig. 3A)", fontsize=9, loc="left")

    # ---- (c) theta(delta) ---------------------------------------------------------------------------
    if theta_delta is not None and len(theta_delta[0]):
        d, th = (np.asarray(a, dtype=float) for a in theta_delta)
        ax3.semilogx(d / ls, np.degrees(th), "-o", color="C3", ms=3, label=r"FEM, $\theta(\delta)$")
    ax3.axhline(math.degrees(result.theta), color="C3", lw=0.8, ls=(0, (1, 1)),
                label=rf"FEM tip angle ({math.degrees(result.theta):.2f}°)")
    styles = {"Neumann": ":", "linear theory": "--", "Masurel et al. approx.": "-."}
    for k, (name, angle) in enumerate((references or {}).items()):
        if angle is not None:
            ax3.axhline(math.degrees(angle), color=f"C{k}", lw=1.2, ls=styles.get(name, "-"),
                        label=f"{name} ({math.degrees(angle):.2f}°)")
    ax3.set_xlabel(r"observation distance $\delta\,/\,\ell_s$")
    ax3.set_ylabel(r"opening angle $\theta$ (°)")
    ax3.set_title(r"(c) angle seen at distance $\delta$ from the tip", fontsize=9, loc="left")
    ax3.grid(True, which="both", alpha=0.25)
    ax3.legend(fontsize=8, loc="best")

    # ---- (d) the Eshelby force: FEM against the closed forms; the vertical balance in the title --------------
    if balance:
        fem_value, spread = balance["eshelby"]
        names = [r"FEM (domain integral)"] + list(balance.get("closed_forms", {}))
        values = [fem_value * 1e3] + [v * 1e3 for v in balance.get("closed_forms", {}).values()]
        bars = ax4.bar(range(len(values)), values, color=["C3", "C0", "C2", "C1"][: len(values)])
        ax4.errorbar([0], [values[0]], yerr=[spread * 1e3], fmt="none", ecolor="k", capsize=5)
        for bar, v in zip(bars, values):
            ax4.annotate(f"{v:.3g}", (bar.get_x() + bar.get_width() / 2, v), xytext=(0, 3 if v >= 0 else -3),
                         textcoords="offset points", ha="center", va="bottom" if v >= 0 else "top", fontsize=8)
        ax4.set_xticks(range(len(values)), [n.replace(", ", ",\n") for n in names], fontsize=8)
        ax4.axhline(0.0, color="k", lw=0.6)
        ax4.set_ylabel(r"Eshelby force $f^E_z$ (mN/m)")
        terms = balance.get("terms", {})
        text = ", ".join(f"{k} {v * 1e3:.4g}" for k, v in terms.items())
        ax4.set_title(r"(d) vertical Eshelby force at the tip; error bar: spread over the domains" +
                      (f"\nbalance (eq. BCTL1, mN/m): {text}" if text else ""), fontsize=9, loc="left")
        ax4.grid(True, axis="y", alpha=0.25)
        ax4.margins(y=0.2)
    else:
        ax4.text(0.5, 0.5, "no Eshelby force (--no-eshelby)", ha="center", va="center", transform=ax4.transAxes)
        ax4.set_axis_off()
    ratio = s.gamma_l / (2 * s.gamma_s)
    fig.suptitle(f"FEM ({result.options.geometry}, tip {result.options.tip}): {scene_label(s, stretch=True)}\n"
                 rf"$\gamma_\ell/2\gamma_s$ = {ratio:.3g}, $\ell_s$ = {ls * 1e6:.3g} µm, "
                 rf"height $\zeta$ = {result.height * 1e6:.4g} µm", fontsize=9)
    return save_figure(fig, path, dpi=130)
