"""``softridge theta``: the opening angle theta(stretch) of the ridge by every model, side by side.

The model columns come from the registries of :mod:`softridge.inverse`: every angle model of
:data:`~softridge.inverse.ANGLE_MODELS` (the default ones shown without ``--model``) and every height model
of :data:`~softridge.inverse.HEIGHT_MODELS` (opt-in; ``incremental`` is the column ``height``).  The default
models are closed forms: ``softridge theta`` imports neither numba, scipy nor the FEM (cold start).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Annotated

import typer

from .._sweep.parallel import precompute
from ..inverse import ANGLE_MODELS, HEIGHT_MODELS, AngleModel
from ._support import (
    DEFAULT_STRETCHES, ContactAngleOpt, CsvOpt, FemRefinementOpt, GammaLOpt, GammaSOpt, JsonOpt, ModelOpt, MuOpt,
    OutputColumn, PlotOpt, RadiusOpt, SceneFileOpt, StretchOpt, ThicknessOpt, VolumeOpt, build_scene, check_plot_path,
    cli_errors, describe_scene, emit, model_names, model_table, output_format, parse_refinement, scene_meta,
    stretches_or_default,
)

__all__ = ["theta_command", "theta_columns", "ThetaColumn", "VARIADIC"]

VARIADIC = ("--stretch", "--model")

@dataclass(frozen=True)
class ThetaColumn:
    """A model column of ``softridge theta``: a registered model and how to print it.

    Angle columns (``quantity="angle"``) print in deg, or rad with ``--radians``; length columns print
    ``value * scale`` in ``unit``.  ``default``: shown when ``--model`` is not given.
    """

    name: str
    model: AngleModel
    quantity: str = "angle"
    unit: str = ""
    scale: float = 1.0
    decimals: int = 4
    default: bool = True


def _height_column_name(name: str) -> str:
    return "height" if name == "incremental" else f"height-{name}"


def theta_columns() -> dict[str, ThetaColumn]:
    """The columns of ``softridge theta``, from the registries at call time: angle models, then heights."""
    columns = {name: ThetaColumn(name, m, default=m.default) for name, m in ANGLE_MODELS.items()}
    for name, m in HEIGHT_MODELS.items():
        key = _height_column_name(name)
        columns[key] = ThetaColumn(key, m, quantity="length", unit="um", scale=1e6, default=False)
    return columns


@cli_errors
def theta_command(
    stretch: StretchOpt = None,
    model: ModelOpt = None,
    radians: Annotated[bool, typer.Option("--radians", help="Print angles in radians (default degrees).")] = False,
    fem_refinement: FemRefinementOpt = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    plot: PlotOpt = None,
    scene_file: SceneFileOpt = None,
    gamma_l: GammaLOpt = None,
    gamma_s: GammaSOpt = None,
    mu: MuOpt = None,
    thickness: ThicknessOpt = None,
    radius: RadiusOpt = None,
    volume: VolumeOpt = None,
    contact_angle: ContactAngleOpt = None,
):
    """Opening angle theta(stretch) of the ridge by every model, side by side.

    Without --stretch: the scene file's stretch if it sets one, else 1:1.5:6.  Models: approx (eq. opening
    angle, Peach-Koehler), linear, neumann (n/a where gamma_l > 2 gamma_s unless asked for with --model).
    """
    fmt = output_format(json, csv)
    check_plot_path(plot)
    scene = build_scene(scene_file, gamma_l=gamma_l, gamma_s=gamma_s, mu=mu, thickness=thickness,
                        radius=radius, volume=volume, contact_angle=contact_angle)
    lams = stretches_or_default(stretch, scene_file, scene, DEFAULT_STRETCHES)
    columns = theta_columns()
    names, explicit = model_names(model, columns)
    refinement = parse_refinement(fem_refinement)
    options = {"fem": {"refinement": refinement}} if refinement is not None else {}
    if options and "fem" not in names:
        raise ValueError("--fem-refinement applies to the model fem only (add --model fem)")
    scenes = [scene.replace(stretch=lam) for lam in lams]  # Scene validates each stretch (Biot)
    angle_unit = "rad" if radians else "deg"

    solved = precompute({(n, s): functools.partial(columns[n].model, s, **options.get(n, {}))
                         for n in names if columns[n].model.uses_scene for s in scenes})  # slow solves in parallel

    def display(name, s):
        col = columns[name]
        value = solved[name, s] if (name, s) in solved else float(col.model(s, **options.get(name, {})))
        if col.quantity == "angle":
            return value if radians else math.degrees(value)
        return value * col.scale

    values, notes = model_table(names, explicit, scenes, display, point_label=lambda s: f"{s.stretch:g}")
    rows = [{"stretch": lam, **v} for lam, v in zip(lams, values)]
    out_cols = [OutputColumn("stretch", "stretch", "", 4)]
    for name in names:
        c = columns[name]
        unit = angle_unit if c.quantity == "angle" else c.unit
        decimals = (6 if radians else 4) if c.quantity == "angle" else c.decimals
        out_cols.append(OutputColumn(c.name, c.name, unit, decimals))
    title = f"opening angle theta [{angle_unit}] by model; {describe_scene(scene)}"
    meta = {**scene_meta(scene), "angle_unit": angle_unit}
    emit(out_cols, rows, fmt, title=title, notes=notes, meta=meta)
    if plot is not None:
        from ..plotting import plot_theta

        series = {n: [r[n] for r in rows] for n in names if columns[n].quantity == "angle"}
        plot_theta(plot, lams, series, unit=angle_unit, title=describe_scene(scene))
