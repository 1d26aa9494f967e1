"""``softridge profile``: the incremental ridge profile zeta(r') of eq. (solution) from the command line.

numba, the profile quadrature and matplotlib are imported inside the command only.
"""

import math
from typing import Annotated, Optional

import typer

from ..units import parse_quantity
from ._support import (
    one_stretch,
    CsvOpt, JsonOpt, OutputColumn, PlotOpt, QuietOpt, Report, build_scene, check_plot_path, check_thickness,
    cli_errors, describe_scene, emit, output_format, scene_options,
)

__all__ = ["parse_range", "parse_points", "profile_command", "DEFAULT_RANGE", "VARIADIC", "SUMMARY"]

VARIADIC = ()
SUMMARY = "Incremental ridge profile zeta(r') with its error estimate (the paper's eq. 'solution')."
DEFAULT_RANGE = "0:3"
SUMMARY_ROWS = 12


def parse_range(text: str, rho: float) -> tuple[float, float]:
    """``A:B`` -> (r_min, r_max) in m.  Bare numbers are in units of rho; with units (``1.2mm:1.5mm``) lengths.

    Both ends must be of the same kind (both bare or both with a length unit); 0 <= A < B.
    """
    parts = str(text).split(":")
    if len(parts) != 2 or not all(p.strip() for p in parts):
        raise ValueError(f"--range must be A:B (in units of rho, e.g. 0:3, or lengths, e.g. 1.2mm:1.5mm), "
                         f"got {text!r}")
    values, bare = [], []
    for part in parts:
        part = part.strip()
        try:
            values.append(float(part))
            bare.append(True)
        except ValueError:
            values.append(parse_quantity(part, "length", "--range"))
            bare.append(False)
    if bare[0] != bare[1]:
        raise ValueError(f"--range: give both ends in units of rho or both with a length unit, got {text!r}")
    lo, hi = (v * rho for v in values) if bare[0] else values
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"--range must be finite, got {text!r}")
    if lo < 0.0:
        raise ValueError(f"--range: r' must be >= 0, got {text!r}")
    if not hi > lo:
        raise ValueError(f"--range: need A < B, got {text!r}")
    return lo, hi


def parse_points(text: str) -> int:
    """``--points`` as an integer >= 2."""
    try:
        n = int(str(text))
    except ValueError:
        raise ValueError(f"--points must be an integer >= 2, got {text!r}") from None
    if n < 2:
        raise ValueError(f"--points must be >= 2, got {n}")
    if n > 10_000_000:
        raise ValueError(f"--points must be <= 10000000, got {n}")
    return n


def _parse_rtol(text: str) -> float:
    from ..incremental import RTOL_MAX, RTOL_MIN

    try:
        value = float(str(text))
    except ValueError:
        raise ValueError(f"--rtol must be a number in [{RTOL_MIN:g}, {RTOL_MAX:g}], got {text!r}") from None
    if not (RTOL_MIN <= value <= RTOL_MAX):
        raise ValueError(f"--rtol must be in [{RTOL_MIN:g}, {RTOL_MAX:g}], got {text!r}")
    return value


def _run_profile(scene, r, rtol, half_space):
    """softridge.incremental.profile, with its RuntimeError (not resolved) turned into a ValueError."""
    from ..incremental import profile

    try:
        return profile(scene, r, rtol=rtol, half_space=half_space)
    except RuntimeError as exc:
        raise ValueError(f"{exc} (a larger --rtol may resolve it)") from None


def _summary(res) -> tuple[dict, dict]:
    """(summary values, their units) of a ProfileResult, in the units of the table."""
    values = {
        "height": res.height * 1e6,
        "height_error": res.height_error * 1e6,
        "slope_inner": res.slope_inner,
        "slope_outer": res.slope_outer,
        "slope_error": res.slope_error,
        "theta": math.degrees(res.theta),
        "theta_expected": math.degrees(res.theta_expected),
        "max_error": res.max_error * 1e6,
        "rtol": res.rtol,
        "half_space": bool(res.half_space),
        "neglected": list(res.neglected),
    }
    units = {"height": "um", "height_error": "um", "slope_inner": "1", "slope_outer": "1", "slope_error": "1",
             "theta": "deg", "theta_expected": "deg", "max_error": "um", "rtol": "1"}
    return values, units


@scene_options()
@cli_errors
def profile_command(
    scene_flags: dict,
    points: Annotated[str, typer.Option("--points", metavar="N", help="Number of points r' (uniform over --range).")] = "2000",
    range_: Annotated[str, typer.Option(
        "--range", metavar="A:B", help="A:B, the r' interval: bare numbers in units of rho (default 0:3), or lengths "
                        "with units, e.g. 1.3mm:1.4mm.")] = DEFAULT_RANGE,
    rtol: Annotated[str, typer.Option("--rtol", metavar="RTOL", help="Accuracy relative to max|zeta|, in [1e-12, 1e-2] (incremental.RTOL_MIN, RTOL_MAX).")] = "1e-9",
    half_space: Annotated[bool, typer.Option("--half-space", help="Use the half-space kernel g_inf(lam) "
                                                                  "whatever the thickness.")] = False,
    stretch: Annotated[Optional[str], typer.Option("--stretch", metavar="LAM", help="Equibiaxial prestretch lam (one value; "
                                                                     "default 1 or the scene file's).")] = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    plot: PlotOpt = None,
    quiet: QuietOpt = False,
    window: Annotated[str, typer.Option("--window", metavar="W", help="Half-width of the --plot window in units of l_s.")] = "20",
):
    """Incremental ridge profile zeta(r') of eq. (solution): summary (height, tip slopes, theta) and a table.

    r' is the prestretched radius.  Output units: r' in um, zeta and its error estimate in um (the
    CSV header and JSON say so).  --plot FILE.png draws zeta/(gamma_l/mu) against (r' - rho)/l_s around
    the tip (like the paper's Fig. 2B-C) and, in a panel of its own, the tip at true aspect ratio over a
    width of l_s.
    """
    fmt = output_format(json, csv)
    check_plot_path(plot)
    lam = one_stretch(stretch, "--stretch: profile takes one stretch, got {text!r} (run it once per stretch, or "
                               "use 'softridge theta --model height --stretch {text}' for the height at several)")
    scene = build_scene(**scene_flags, stretch=lam)
    n = parse_points(points)
    lo, hi = parse_range(range_, scene.drop_radius)
    tol = _parse_rtol(rtol)
    half = None
    if plot is not None:
        half = parse_quantity(window, "dimensionless", "--window")
        if not (math.isfinite(half) and half > 0.0):
            raise ValueError(f"--window must be a number > 0 (units of l_s), got {window!r}")
    if not scene.gamma_l > 0.0:
        raise ValueError("--gamma-l must be > 0 (zeta is proportional to gamma_l: the profile is flat)")
    if not half_space:
        check_thickness(scene)

    import numpy as np

    from . import _progress

    r = np.linspace(lo, hi, n)
    with _progress.numba_status("profile: incremental quadrature", _progress.enabled(quiet)):
        res = _run_profile(scene, r, tol, half_space)
    rho = scene.drop_radius
    rows = [{"r": float(ri * 1e6), "r_over_rho": float(ri / rho), "zeta": float(zi * 1e6), "error": float(ei * 1e6)}
            for ri, zi, ei in zip(r, res.zeta, res.error)]
    summary, summary_units = _summary(res)
    columns = [OutputColumn("r", "r'", "um", 4), OutputColumn("r_over_rho", "r'/rho", "", 6),
               OutputColumn("zeta", "zeta", "um", 6), OutputColumn("error", "error", "um", 1)]
    kernel = "half-space g_inf" if res.half_space else "finite thickness"
    title = (f"incremental profile zeta(r'), eq. (solution), {kernel}; {describe_scene(scene, stretch=True)}; "
             f"rtol={tol:g}")
    if fmt == "table":
        lines = [
            f"# {title}",
            f"ridge height d = zeta(rho) - zeta(inf)  {res.height * 1e6:12.6f} um   (+- {res.height_error * 1e6:.1e})",
            f"tip slope inner d zeta/dr'(rho-)       {res.slope_inner:12.6f}",
            f"tip slope outer d zeta/dr'(rho+)       {res.slope_outer:12.6f}   (+- {res.slope_error:.1e})",
            f"opening angle theta (at the tip)       {math.degrees(res.theta):12.6f} deg "
            f"(theory pi - gamma_l sin(alpha)/gamma_s = {math.degrees(res.theta_expected):.6f} deg)",
            f"elastocapillary length l_s             {scene.elastocapillary_length * 1e6:12.6f} um",
            f"points                                  {n} on r' in [{lo * 1e6:.6g}, {hi * 1e6:.6g}] um "
            f"(max error estimate {res.max_error * 1e6:.1e} um)",
        ]
        lines += [f"neglected: {item}" for item in res.neglected]
        typer.echo("\n".join(lines))
        idx = set(np.linspace(0, n - 1, SUMMARY_ROWS).round().astype(int).tolist())
        idx.add(int(np.argmin(np.abs(r - rho))))  # the point nearest the tip
        short = [{**rows[i], "error": f"{rows[i]['error']:.1e}"} for i in sorted(idx)]
        emit(Report("profile", scene, columns, short, title=f"{len(short)} of {n} points (full list: --csv or --json)"))
    else:
        report = Report("profile", scene, columns, rows, title=title, summary=summary, summary_units=summary_units,
                        notes=[f"neglected: {item}" for item in res.neglected],
                        parameters={"points": (n, ""), "r_min": (lo * 1e6, "um"), "r_max": (hi * 1e6, "um"),
                                    "rtol": (tol, ""), "half_space": (bool(half_space), "")})
        emit(report, fmt)
    if plot is not None:
        from ..plot_profile import plot_points, plot_profile

        rp = plot_points(scene, window=half)
        with _progress.numba_status("profile: the figure's points", _progress.enabled(quiet)):
            resp = _run_profile(scene, rp, tol, half_space)
        plot_profile(plot, rp, resp.zeta, scene, height=res.height, theta=res.theta, window=half)
