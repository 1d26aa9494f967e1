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
MODEL_NAMES = {"nonlinear": "nonlinear, tip", "neumann": "Neumann", "linear": "linear theory", "approx": "Masurel et al. approx.", "fem": "FEM",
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


def _name(key: str) -> str:
    """Legend name of a series key (``nonlinear_1um``: the fast nonlinear model's angle seen at 1 µm)."""
    if key.startswith("nonlinear_"):
        return f"nonlinear, seen at {key[len('nonlinear_'):].replace('um', ' µm')}"
    return MODEL_NAMES.get(key, key)


def _style(key: str, index: int) -> dict:
    if key == "nonlinear":
        return dict(ls="-", marker="*", color="k")
    if key.startswith("nonlinear_"):
        return dict(ls="-", marker="*", color=f"C{5 + index % 5}")
    return _STYLES.get(key, dict(marker="d"))


def _draw_series(ax, stretches, series, few, errors=None):
    for i, (name, values) in enumerate(series.items()):
        xs = [x for x, v in zip(stretches, values) if v is not None]
        ys = [v for v in values if v is not None]
        if ys:
            style = _style(name, i)
            ax.plot(xs, ys, label=_name(name), ms=5 if few else 3, **style)
            err = (errors or {}).get(name)
            if err is not None:
                pairs = [(x, v, e) for x, v, e in zip(stretches, values, err) if v is not None and e is not None]
                if pairs:
                    ax.fill_between([q[0] for q in pairs], [q[1] - q[2] for q in pairs],
                                    [q[1] + q[2] for q in pairs], color=style.get("color", "k"), alpha=0.2, lw=0)


def plot_theta(path: str | Path, stretches: Sequence[float], series: Mapping[str, Sequence[float | None]], *,
               unit: str = "deg", scene=None, heights: Mapping[str, Sequence[float | None]] | None = None,
               markers: Mapping[str, float] | None = None, title: str | None = None,
               errors: Mapping[str, Sequence[float | None]] | None = None) -> Path:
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
    errors : mapping model key -> stated errors in ``unit``, optional
        Drawn as a band around that series (e.g. the fast nonlinear model's stated error).
    """
    kinds = (["angle"] if series or not heights else []) + (["height"] if heights else [])
    fig, axes = new_figure(figsize=(6.4, 4.4 if len(kinds) == 1 else 6.6), nrows=len(kinds), sharex=True)
    axes = [axes] if len(kinds) == 1 else list(axes)
    few = len(stretches) <= 12
    for a, kind in zip(axes, kinds):
        if kind == "angle":
            _draw_series(a, stretches, series, few, errors)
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
