"""Figures for the CLI (matplotlib with the Agg backend, imported only when a figure is asked for)."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

__all__ = ["new_figure", "save_figure", "plot_theta"]


def new_figure(figsize=(6.0, 4.2)):
    """A (fig, ax) pair on the non-interactive Agg backend (safe on machines without a display)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=figsize, layout="constrained")


def save_figure(fig, path: str | Path, dpi: int = 150) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix) and close it, also when writing fails."""
    import matplotlib.pyplot as plt

    path = Path(path)
    try:
        fig.savefig(path, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def plot_theta(path: str | Path, stretches: Sequence[float], series: Mapping[str, Sequence[float | None]], *,
               unit: str = "deg", title: str = "") -> Path:
    """Draw theta(stretch) for each model in ``series`` (None = no value there) and save it to ``path``.

    Parameters
    ----------
    path : str or Path
        Output file; the format follows the suffix (PNG expected).
    stretches : sequence of float
    series : mapping model name -> angles in ``unit`` (same length as ``stretches``)
    unit : {"deg", "rad"}
    title : str
        Small title (for example the scene's parameters).
    """
    fig, ax = new_figure()
    styles = {"approx": dict(ls="-", marker="o"), "linear": dict(ls="--", marker="s"),
              "neumann": dict(ls=":", marker="^")}
    for name, values in series.items():
        xs = [x for x, v in zip(stretches, values) if v is not None]
        ys = [v for v in values if v is not None]
        if not ys:
            continue
        ax.plot(xs, ys, label=name, ms=3 if len(xs) > 12 else 5, **styles.get(name, dict(marker="d")))
    ax.set_xlabel(r"prestretch $\lambda$")
    ax.set_ylabel(rf"opening angle $\theta$ [{unit}]")
    if title:
        import textwrap

        ax.set_title(textwrap.fill(title, 80), fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return save_figure(fig, path)

