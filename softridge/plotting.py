"""Figures for the command line (matplotlib with the Agg backend, imported only when a figure is asked for).

Drawing only: every number on a figure is computed by the caller and passed in.  Labels are mathtext
($\\theta$, $\\lambda$, $\\gamma_\\ell$, µm); model names are the ones a reader knows (:data:`MODEL_NAMES`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping, Sequence

__all__ = ["new_figure", "save_figure", "plot_theta", "scene_label", "MODEL_NAMES"]

# model key -> legend name
MODEL_NAMES = {"neumann": "Neumann", "linear": "linear theory", "approx": "Masurel et al. approx.", "fem": "FEM",
               "height": "incremental theory", "incremental": "incremental theory"}
_STYLES = {"approx": dict(ls="-", marker="o", color="C0"), "linear": dict(ls="--", marker="s", color="C1"),
           "neumann": dict(ls=":", marker="^", color="C2"), "fem": dict(ls="-", marker="D", color="C3"),
           "height": dict(ls="-", marker="o", color="C4")}


def new_figure(figsize=(6.0, 4.2), **kwargs):
    """A (fig, ax) pair on the non-interactive Agg backend (safe on machines without a display)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=figsize, layout="constrained", **kwargs)


def save_figure(fig, path: str | Path, dpi: int = 150) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix) and close it, also when writing fails."""
    import matplotlib.pyplot as plt

    path = Path(path)
    try:
        fig.savefig(path, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def _g(x: float, digits: int = 3) -> str:
    return f"{x:.{digits}g}"


def scene_label(scene, *, stretch: bool = False) -> str:
    """The scene's parameters as a mathtext line: $\\mu$ = 1 kPa, $H$ = 80 µm, $\\gamma_s$ = 30 mN/m, ..."""
    mu = scene.shear_modulus
    mu_text = f"{_g(mu / 1e3)} kPa" if mu >= 100 else f"{_g(mu)} Pa"
    h = r"$\infty$" if scene.half_space else f"{_g(scene.thickness * 1e6)} µm"
    parts = [rf"$\mu$ = {mu_text}", f"$H$ = {h}", rf"$\gamma_s$ = {_g(scene.gamma_s * 1e3)} mN/m",
             rf"$\gamma_\ell$ = {_g(scene.gamma_l * 1e3)} mN/m", rf"$\rho$ = {_g(scene.drop_radius * 1e3)} mm",
             rf"$\alpha$ = {_g(math.degrees(scene.contact_angle))}°"]
    if stretch:
        parts.append(rf"$\lambda$ = {_g(scene.stretch, 4)}")
    return ", ".join(parts)


def _draw_series(ax, stretches, series, few):
    for name, values in series.items():
        xs = [x for x, v in zip(stretches, values) if v is not None]
        ys = [v for v in values if v is not None]
        if ys:
            ax.plot(xs, ys, label=MODEL_NAMES.get(name, name), ms=5 if few else 3,
                    **_STYLES.get(name, dict(marker="d")))


def plot_theta(path: str | Path, stretches: Sequence[float], series: Mapping[str, Sequence[float | None]], *,
               unit: str = "deg", scene=None, heights: Mapping[str, Sequence[float | None]] | None = None,
               markers: Mapping[str, float] | None = None, title: str | None = None) -> Path:
    """Draw theta(lambda) for each model (and, below it, ridge heights if given) and save it to ``path``.

    Parameters
    ----------
    path : str or Path
        Output file; the format follows the suffix.
    stretches : sequence of float
    series : mapping model key -> angles in ``unit`` (same length as ``stretches``; None = no value there)
    unit : {"deg", "rad"}
    scene : softridge.Scene, optional
        For the title (:func:`scene_label`).
    heights : mapping model key -> ridge heights in µm, optional
        Drawn in a second panel with the same lambda axis.
    markers : mapping label -> lambda, optional
        Vertical lines (e.g. the Biot point, the stretch where the apparent tension Upsilon vanishes);
        those outside the plotted range are listed in a note instead.
    title : str, optional
        Overrides the scene title.
    """
    kinds = (["angle"] if series or not heights else []) + (["height"] if heights else [])
    fig, axes = new_figure(figsize=(6.4, 4.4 if len(kinds) == 1 else 6.6), nrows=len(kinds), sharex=True)
    axes = [axes] if len(kinds) == 1 else list(axes)
    few = len(stretches) <= 12
    for a, kind in zip(axes, kinds):
        if kind == "angle":
            _draw_series(a, stretches, series, few)
            a.set_ylabel(r"opening angle $\theta$ " + ("(°)" if unit == "deg" else "(rad)"))
        else:
            _draw_series(a, stretches, heights, few)
            a.set_ylabel(r"ridge height $\zeta(\rho)$ (µm)")
    ax = axes[0]
    axes[-1].set_xlabel(r"prestretch $\lambda$")
    lo, hi = min(stretches), max(stretches)
    pad = 0.04 * (hi - lo) if hi > lo else 0.05
    for a in axes:
        a.set_xlim(lo - pad, hi + pad)
        a.grid(True, alpha=0.3)
    outside = []
    for k, (label, lam) in enumerate((markers or {}).items()):
        if lam is None:
            continue
        if lo - pad <= lam <= hi + pad:
            for i, a in enumerate(axes):
                a.axvline(lam, color="0.3", lw=1.0, ls=[(0, (5, 2)), (0, (1, 1.5)), (0, (6, 2, 1, 2))][k % 3],
                          label=f"{label} ($\\lambda$ = {lam:.3g})" if i == 0 else None)
        else:
            outside.append(rf"{label} at $\lambda$ = {lam:.4g}")
    if outside:
        ax.set_title("; ".join(outside) + " (outside the range)", fontsize=7, color="0.3", loc="left")
    if any(a.get_legend_handles_labels()[0] for a in axes):
        for a in axes:
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=8, loc="best")
    text = title if title is not None else (scene_label(scene) if scene is not None else "")
    if text:
        fig.suptitle(text, fontsize=8)
    return save_figure(fig, path)
