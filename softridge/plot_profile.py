"""The ridge-profile figure of ``softridge profile --plot`` (like Fig. 2 B-C of the paper).

Left: zeta / (gamma_l / mu) against (r' - rho) / l_s over a window around the contact line (default
+-20 l_s), l_s = gamma_s / (2 mu).  Right, in its own panel (so that it hides no data): the tip region over
a total width of l_s at TRUE aspect ratio (both axes divided by l_s, equal scales), with the height
measured from the tip.

matplotlib (Agg) is imported only inside the functions.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["plot_points", "plot_profile"]


def plot_points(scene, window: float = 20.0, inset_width: float = 1.0, n_main: int = 801,
                n_inset: int = 241) -> np.ndarray:
    """Sorted r' (m) for the figure: uniform over rho +- window l_s, denser over the tip panel, rho exactly.

    Points below r' = 0 are dropped (a window wider than rho / l_s starts at the axis).
    """
    rho, ls = scene.drop_radius, scene.elastocapillary_length
    main = rho + ls * np.linspace(-window, window, n_main)
    inset = rho + ls * np.linspace(-0.6 * inset_width, 0.6 * inset_width, n_inset)
    r = np.unique(np.concatenate([main, inset, [rho]]))
    return r[r >= 0.0]


def plot_profile(path: str | Path, r, zeta, scene, *, height: float | None = None, theta: float | None = None,
                 window: float = 20.0, inset_width: float = 1.0, title: str = "") -> Path:
    """Draw the incremental ridge profile and save it to ``path`` (format from the suffix, PNG expected).

    Parameters
    ----------
    path : str or Path
    r, zeta : array_like
        r' (m, prestretched coordinates) and zeta(r') (m), e.g. from ``softridge.incremental.profile`` on
        :func:`plot_points`; must include r' = rho for the tip panel's origin.
    scene : softridge.Scene
        Gives rho, l_s = gamma_s / (2 mu) and the height scale gamma_l / mu.
    height, theta : float, optional
        Ridge height (m) and opening angle (rad) to print in the legend.
    window : float
        Half-width of the main axes in units of l_s.
    inset_width : float
        Total width of the tip panel in units of l_s (the paper uses 1).
    title : str
    """
    from .plotting import MODEL_NAMES, new_figure, save_figure, scene_label

    r = np.asarray(r, float)
    zeta = np.asarray(zeta, float)
    rho, ls = scene.drop_radius, scene.elastocapillary_length
    scale = scene.gamma_l / scene.shear_modulus if scene.gamma_l > 0 else 1.0
    x = (r - rho) / ls
    tip = int(np.argmin(np.abs(r - rho)))

    fig, (ax, ins) = new_figure(figsize=(9.0, 4.2), ncols=2, gridspec_kw={"width_ratios": [2.3, 1.0]})
    sel = np.abs(x) <= window
    label = MODEL_NAMES["incremental"] + ", eq. (solution)"
    facts = []
    if height is not None:
        facts.append(rf"$\zeta(\rho) - \zeta(\infty)$ = {height * 1e6:.4g} µm")
    if theta is not None:
        facts.append(rf"$\theta$ = {math.degrees(theta):.4g}°")
    if facts:
        label += "\n" + ", ".join(facts)
    ax.plot(x[sel], zeta[sel] / scale, color="C0", lw=1.6, label=label)
    ax.axvline(0.0, color="0.6", lw=0.6, ls=":")
    ax.set_xlim(-window, window)
    ax.set_xlabel(r"$(r' - \rho)\,/\,\ell_s$")
    ax.set_ylabel(r"$\zeta\,/\,(\gamma_\ell/\mu)$")
    ax.grid(True, alpha=0.25)
    ax.legend(loc="upper left", fontsize=8, frameon=False)
    ratio = scene.gamma_l / (2 * scene.gamma_s)
    ax.set_title(rf"$\ell_s$ = {ls * 1e6:.3g} µm, $\gamma_\ell/2\gamma_s$ = {ratio:.3g}", fontsize=9, loc="left")
    fig.suptitle(title or scene_label(scene, stretch=True), fontsize=8)

    # the tip over a total width inset_width l_s, at true aspect ratio, in its own panel (hides no data)
    half = 0.5 * inset_width
    isel = np.abs(x) <= half * 1.001
    yi = (zeta[isel] - zeta[tip]) / ls
    ins.plot(x[isel], yi, color="C0", lw=1.4)
    ins.plot([0.0], [0.0], "o", color="C3", ms=3)
    lo, hi = (float(yi.min()), float(yi.max())) if yi.size else (-half, half)
    pad = 0.08 * max(hi - lo, 0.05 * inset_width)
    ins.set_xlim(-half, half)
    ins.set_ylim(lo - pad, hi + pad)
    ins.set_aspect("equal", adjustable="box")  # true aspect ratio: the box takes the data's shape
    ins.set_xlabel(r"$(r'-\rho)\,/\,\ell_s$")
    ins.set_ylabel(r"$(\zeta-\zeta(\rho))\,/\,\ell_s$")
    ins.set_title("tip, true aspect ratio", fontsize=9)
    ins.grid(True, alpha=0.25)
    return save_figure(fig, path)
