"""``softridge theta``: the opening angle theta(stretch) of the ridge by every model, side by side.

The model columns come from the registries of :mod:`softridge.inverse`: every angle model of
:data:`~softridge.inverse.ANGLE_MODELS` (the default ones shown without ``--model``) and every height model
of :data:`~softridge.inverse.HEIGHT_MODELS` (opt-in; ``incremental`` is the column ``height``).  The default
models are closed forms: ``softridge theta`` imports neither numba, scipy nor the FEM (cold start).
"""

import contextlib
import functools
import math
from dataclasses import dataclass
from typing import Annotated, List, Optional

import typer

from ..inverse import ANGLE_MODELS, HEIGHT_MODELS, AngleModel
from ._support import (
    precompute_slow,
    CsvOpt, DEFAULT_STRETCHES, FemRefinementOpt, JsonOpt, OutputColumn, PlotOpt, QuietOpt, Report, build_scene,
    check_plot_path, check_thickness, cli_errors, describe_scene, emit, model_names, model_option, model_table,
    output_format, parse_positive_int, scene_options, stretches_or_default,
)

__all__ = ["theta_command", "theta_columns", "ThetaColumn", "VARIADIC", "SUMMARY"]

VARIADIC = ("--stretch", "--model")
SUMMARY = "Opening angle theta(lambda) of the ridge by every model, side by side."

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


ModelOpt = model_option(theta_columns())


@scene_options()
@cli_errors
def theta_command(
    scene_flags: dict,
    stretch: Annotated[Optional[List[str]], typer.Option(
        "--stretch", metavar="LAM... | START:STOP:N",
        help="Equibiaxial prestretch(es): a list '1 1.1 1.2' and/or ranges start:stop:n (n points, both ends).  "
             "[default: the scene file's stretch, else 1:1.5:6]")] = None,
    model: ModelOpt = None,
    radians: Annotated[bool, typer.Option("--radians", help="Print angles in radians (default degrees).")] = False,
    fem_refinement: FemRefinementOpt = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    plot: PlotOpt = None,
    quiet: QuietOpt = False,
):
    """Opening angle theta(stretch) of the ridge by every model, side by side.

    Without --stretch: the scene file's stretch if it sets one, else 1:1.5:6.  Models: approx (eq. opening
    angle, Peach-Koehler), linear, neumann (n/a where gamma_l > 2 gamma_s unless asked for with --model).
    """
    fmt = output_format(json, csv)
    check_plot_path(plot)
    scene = build_scene(**scene_flags)
    lams = stretches_or_default(stretch, scene_flags["scene_file"], scene, DEFAULT_STRETCHES)
    columns = theta_columns()
    names, explicit = model_names(model, columns)
    refinement = parse_positive_int(fem_refinement, "--fem-refinement")
    options = {"fem": {"refinement": refinement}} if refinement is not None else {}
    if options and "fem" not in names:
        raise ValueError("--fem-refinement applies to the model fem only (add --model fem)")
    scenes = [scene.replace(stretch=lam) for lam in lams]  # Scene validates each stretch (Biot)
    angle_unit = "rad" if radians else "deg"

    def display(name, s):
        col = columns[name]
        if col.quantity == "length":
            check_thickness(s)  # refuse at once what the quadrature cannot resolve
        value = solved[name, s] if (name, s) in solved else float(col.model(s, **options.get(name, {})))
        if col.quantity == "angle":
            return value if radians else math.degrees(value)
        return value * col.scale

    slow = [n for n in names if n == "fem" or columns[n].quantity == "length"]
    with _progress(slow, scenes, quiet) as step:
        calls = {(n, s): functools.partial(columns[n].model, s, **options.get(n, {})) for n in names
                 if columns[n].model.uses_scene and columns[n].quantity == "angle" for s in scenes}
        solved, step = precompute_slow(calls, step)  # slow solves (the FEM) on a process pool
        values, reasons, notes = model_table(names, explicit, scenes, display, point_label=lambda s: f"{s.stretch:g}",
                                             progress=step)
    rows = [{"stretch": lam, **v} for lam, v in zip(lams, values)]
    out_cols = [OutputColumn("stretch", "stretch", "", 4)]
    for name in names:
        c = columns[name]
        unit = angle_unit if c.quantity == "angle" else c.unit
        decimals = (6 if radians else 4) if c.quantity == "angle" else c.decimals
        out_cols.append(OutputColumn(c.name, c.name, unit, decimals))
    heights = [n for n in names if columns[n].quantity == "length"]
    angles = [n for n in names if columns[n].quantity == "angle"]
    what = (f"opening angle theta [{angle_unit}]" if angles else "") + (" and " if angles and heights else "") + \
        ("ridge height zeta(rho) [um]" if heights else "")
    title = f"{what} by model; {describe_scene(scene)}"
    report = Report("theta", scene, out_cols, rows, title=title, notes=notes, reasons=reasons, stretch_per_row=True)
    emit(report, fmt)
    if plot is not None:
        from ..plotting import plot_theta

        series = {n: [r[n] for r in rows] for n in angles}
        height_series = {n: [r[n] for r in rows] for n in heights}
        plot_theta(plot, lams, series, unit=angle_unit, scene=scene, heights=height_series,
                   markers=_markers(scene) if angles else None)


def _markers(scene) -> dict:
    """The stretches to mark on theta(lambda): the Biot point and where the apparent tension Upsilon -> 0."""
    from .. import nonlinear_approx as na
    from ..incremental import BIOT_STRETCH

    return {"Biot point": BIOT_STRETCH,
            r"$\Upsilon \to 0$, end of the approx.": na.zero_tension_stretch(scene)}


def _progress(slow, scenes, quiet):
    """A bar over the slow cells (FEM solves, Numba heights) when stderr is a terminal; yields the callback."""
    if not slow:
        return contextlib.nullcontext()
    from ._progress import model_cells

    return model_cells("theta", slow, len(scenes), quiet, compiles=any(n != "fem" for n in slow))
