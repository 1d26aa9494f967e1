"""Figures of a FEM solution (``softridge fem --plot``): the ridge near the tip and the shear stress (Fig. 3A).

Left: the deformed free surface within +-l_s of the tip, at true aspect ratio, against the incremental
profile of eq. (solution) (``softridge.incremental.profile``), both shifted so that their tips coincide
(as the paper's insets of Fig. 2B, C).  Right: the Cauchy shear stress T_rz near the tip in a
2 l_s x 2 l_s window (current configuration), like Fig. 3A.

matplotlib (Agg) is imported inside the functions only.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["shear_stress", "plot_fem"]


def shear_stress(result) -> tuple[np.ndarray, np.ndarray]:
    """Element-centroid Cauchy shear stress T_rz (Pa) and the current vertex positions (n_vertices, 2).

    T = J^-1 P' A^T with P' = dL/dA the first Piola stress with respect to the prestretched coordinates
    and A = I + grad' u (``softridge.fem.eshelby.element_fields``).
    """
    from .fem.eshelby import element_fields

    s, mesh = result.scene, result.mesh
    plane = getattr(result.options, "geometry", "axi") == "plane"
    f = element_fields(mesh, result.u, result.p, np.arange(mesh.n_elements), np.array([[1 / 3, 1 / 3]]),
                       s.shear_modulus, s.stretch, plane=plane)
    A = f["A"][:, 0]
    Pp = f["d"]["dW"][:, 0, :4].reshape(-1, 2, 2)
    T = np.einsum("eij,ekj->eik", Pp, A) / f["d"]["J"][:, 0, None, None]
    xy = mesh.nodes[: mesh.n_vertices] + result.u[: mesh.n_vertices]
    return T[:, 0, 1], xy


def plot_fem(path, result, *, incremental=None) -> Path:
    """Write the two-panel figure for a FemResult to ``path`` (PNG); returns the path.

    ``incremental``: optional (r', zeta) arrays of the incremental profile; by default computed with
    ``softridge.incremental.profile`` on the FEM's surface nodes within +-l_s of the tip (skipped with a
    note on the figure if that fails, e.g. for the plane model).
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
    if incremental is None and getattr(result.options, "geometry", "axi") == "axi":
        try:
            from .incremental import profile

            rr = np.linspace(s.drop_radius - ls, s.drop_radius + ls, 201)
            pr = profile(s, rr)
            incremental = (rr, pr.zeta)
        except Exception as exc:  # noqa: BLE001 - a figure should still be written
            note = f"incremental profile unavailable: {exc}"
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
    trz, xy = shear_stress(result)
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
