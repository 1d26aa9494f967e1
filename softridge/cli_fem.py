"""``softridge fem``: the full nonlinear FEM from the command line; the "fem" model of ``theta`` and ``invert``.

* ``softridge fem`` -- one solve (scene from the shared flags / TOML, ``--stretch``, ``--refinement``,
  ``--geometry axi|plane``, ``--tip sliding|material``), a progress line per continuation step on stderr,
  a table (or ``--json``) of the tip angle, the angles at the observation distances ``--delta`` (default
  1 um), the face angles, the height, the kink force, the Eshelby force (EDI) with its spread over the
  domains, the residuals of BCTL1/BCTL2, the global vertical balance, mesh and timing data; ``--plot
  FILE.png`` draws the ridge near the tip against the incremental profile and the shear stress (Fig. 3A).
  A FEM that does not converge prints ONE stderr line with its residual-history summary, exit code 2.
* ``softridge theta --model fem`` / ``softridge invert --model fem`` -- registered here: the opt-in theta
  column ``fem`` and the angle model ``fem`` of :mod:`softridge.inverse` (the tip angle at the default
  refinement, or ``$SOFTRIDGE_FEM_REFINEMENT``; solves are cached per scene within a process).

Imported by every ``softridge`` invocation (end of ``softridge/cli.py``): the FEM (scipy.sparse, numba)
and matplotlib are imported inside the functions only.
"""

from __future__ import annotations

import functools
import json as _json
import math
import os
from pathlib import Path
from typing import Annotated, List, Optional

import typer

from .cli import (
    ContactAngleOpt, GammaLOpt, GammaSOpt, JsonOpt, MuOpt, OutputColumn, PlotOpt, RadiusOpt, SceneFileOpt,
    ThicknessOpt, VolumeOpt, app, build_scene, cli_errors, describe_scene, emit, register_theta_column,
    variadic_command,
)
from .inverse import register_angle_model
from .units import parse_quantity

__all__ = ["fem_command", "fem_opening_angle", "convergence_summary", "REFINEMENT_ENV"]

REFINEMENT_ENV = "SOFTRIDGE_FEM_REFINEMENT"


def convergence_summary(exc) -> str:
    """One line from a FemConvergenceError: attempts, last converged load, last residuals."""
    hist = getattr(exc, "history", []) or []
    conv = [h["load_fraction"] for h in hist if h.get("reason") == "converged"]
    last = hist[-1] if hist else {}
    res = last.get("residuals", [])
    tail = ", ".join(f"{v:.2e}" for v in res[-4:])
    return (f"FEM did not converge: {' '.join(str(exc).split())}; {len(hist)} Newton attempts, last converged "
            f"load fraction {max(conv) if conv else 0.0:.4g}; last attempt (load {last.get('load_fraction', 0.0):.4g}) "
            f"residuals [{tail}]")


def _default_refinement() -> int | None:
    text = os.environ.get(REFINEMENT_ENV)
    if text is None:
        return None
    try:
        return int(text)
    except ValueError:
        raise ValueError(f"${REFINEMENT_ENV} must be an integer, got {text!r}") from None


@functools.lru_cache(maxsize=256)
def _cached_theta(scene, refinement):
    from . import fem

    opts = {} if refinement is None else {"refinement": refinement}
    try:
        return fem.solve(scene, **opts).theta
    except fem.FemConvergenceError as exc:
        raise ValueError(convergence_summary(exc)) from None


def fem_opening_angle(scene) -> float:
    """FEM tip opening angle (rad) of ``scene`` (default refinement or ``$SOFTRIDGE_FEM_REFINEMENT``).

    A non-converged FEM raises ValueError with its residual summary (so the CLI prints one line).
    """
    if scene.half_space:
        raise ValueError("fem: thickness must be finite, got inf")
    return _cached_theta(scene, _default_refinement())


register_theta_column("fem", fem_opening_angle, label="fem", default=False,
                      description="full nonlinear FEM, tip angle (slow: one solve per stretch)")
register_angle_model("fem", "softridge.cli_fem:fem_opening_angle", uses_scene=True, default=False,
                     description="full nonlinear FEM, tip angle", replace=True)


def _result_rows(result, deltas, balances):
    deg = math.degrees
    rows = [("theta_tip", "theta at the tip (scale h_min)", deg(result.theta), "deg")]
    for d in deltas:
        rows.append((f"theta_{d * 1e6:g}um", f"theta at delta = {d * 1e6:g} um", deg(result.angle_at(d)), "deg"))
    rows += [
        ("theta_minus", "face angle theta- (wet side)", deg(result.theta_minus), "deg"),
        ("theta_plus", "face angle theta+ (dry side)", deg(result.theta_plus), "deg"),
        ("height", "ridge height zeta(tip) - zeta(L)", result.height * 1e6, "um"),
        ("kink_force", "kink force gamma_s (cos th+ - cos th-)", result.kink_force * 1e3, "mN/m"),
    ]
    if balances is not None:
        b1, b2 = balances["bctl1"], balances["bctl2"]
        rows += [
            ("eshelby_r", "Eshelby force f^E_r (EDI mean)", b2["eshelby_r"] * 1e3, "mN/m"),
            ("eshelby_r_spread", "  spread over domains", b2["eshelby_r_spread"] * 1e3, "mN/m"),
            ("eshelby_z", "Eshelby force f^E_z (EDI mean)", b1["eshelby_z"] * 1e3, "mN/m"),
            ("eshelby_z_spread", "  spread over domains", b1["eshelby_z_spread"] * 1e3, "mN/m"),
            ("eshelbyfinal", "eq. eshelbyfinal with FEM theta, height", balances["eshelbyfinal"] * 1e3, "mN/m"),
            ("bctl2_residual", "BCTL2 residual", b2["residual"] * 1e3, "mN/m"),
            ("bctl1_residual", "BCTL1 residual", b1["residual"] * 1e3, "mN/m"),
            ("bctl1_residual_without_eshelby", "BCTL1 residual without f^E_z", b1["residual_without_eshelby"] * 1e3,
             "mN/m"),
            ("global_z_residual", "global vertical balance / ring force", balances["global_z"]["residual_rel"], ""),
        ]
    rows += [
        ("ndofs", "unknowns", result.ndofs, ""),
        ("h_min", "smallest edge", result.h_min * 1e9, "nm"),
        ("tip_tie", "tip u_r tied to its neighbours (1 = yes)", int(result.tip_tie), ""),
        ("min_angle", "smallest triangle angle", result.min_angle_deg, "deg"),
        ("steps", "continuation steps", len(result.steps), ""),
        ("newton_iterations", "Newton iterations", sum(s["iterations"] for s in result.steps), ""),
        ("time", "wall time", result.timings.get("total", float("nan")), "s"),
    ]
    return rows


@app.command("fem", cls=variadic_command("--delta"))
@cli_errors
def fem_command(
    stretch: Annotated[Optional[str], typer.Option("--stretch", metavar="LAM", help="Equibiaxial prestretch (one value).")] = None,
    refinement: Annotated[Optional[int], typer.Option("--refinement", min=1, max=6, help="Mesh level (default: the FEM's).")] = None,
    h_min: Annotated[Optional[str], typer.Option("--h-min", metavar="LENGTH", help="Smallest element (default 1e-4 l_s).")] = None,
    far_gap: Annotated[Optional[str], typer.Option("--far-gap", metavar="LENGTH", help="L - rho (default 40 h).")] = None,
    geometry: Annotated[str, typer.Option("--geometry", help="axi (default) or plane (local plane-strain model).")] = "axi",
    tip: Annotated[str, typer.Option("--tip", help="Tip model: sliding (default) or material.")] = "sliding",
    delta: Annotated[Optional[List[str]], typer.Option("--delta", metavar="LENGTH...", help="Observation distance(s) for theta(delta), default 1um.")] = None,
    eshelby: Annotated[bool, typer.Option("--eshelby/--no-eshelby", help="Eshelby force and tip balances (default on).")] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress lines on stderr.")] = False,
    json: JsonOpt = False,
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
    """Solve the full nonlinear problem (eq. 1) by FEM and report theta, height, forces and balances."""
    if plot is not None and not plot.resolve().parent.is_dir():
        raise ValueError(f"--plot: directory {plot.resolve().parent} does not exist")
    lam = None if stretch is None else parse_quantity(stretch, "dimensionless", "--stretch")
    scene = build_scene(scene_file, gamma_l=gamma_l, gamma_s=gamma_s, mu=mu, thickness=thickness, radius=radius,
                        volume=volume, contact_angle=contact_angle, stretch=lam)
    if scene.half_space:
        raise ValueError("--thickness must be finite for the FEM, got inf")
    deltas = [parse_quantity(d, "length", "--delta") for p in (delta or ["1um"]) for d in p.replace(",", " ").split()]
    for d in deltas:
        if not (math.isfinite(d) and d > 0):
            raise ValueError(f"--delta must be > 0, got {d!r}")
    opts = {"geometry": geometry, "tip": tip}
    if refinement is not None:
        opts["refinement"] = refinement
    if h_min is not None:
        opts["h_min"] = parse_quantity(h_min, "length", "--h-min")
    if far_gap is not None:
        opts["far_gap"] = parse_quantity(far_gap, "length", "--far-gap")

    from . import fem

    def progress(step, n_steps, t):
        if not quiet:
            typer.echo(f"fem: step {step}/~{n_steps}: gamma_l fraction {t:.4g}", err=True)

    try:
        result = fem.solve(scene, progress=progress, **opts)
    except fem.FemConvergenceError as exc:
        typer.echo(f"error: {convergence_summary(exc)}", err=True)
        raise typer.Exit(code=2) from None
    balances = None
    if eshelby:
        from .fem.balance import tip_balances

        balances = tip_balances(result)
    rows = _result_rows(result, deltas, balances)
    if json:
        doc = {"scene": {k: v for k, v in vars(scene).items()}, "options": dict(vars(result.options)),
               "results": {key: value for key, _, value, _ in rows},
               "units": {key: unit for key, _, _, unit in rows},
               "theta_profile_deg": {f"{d:g}": math.degrees(result.angle_at(d)) for d in deltas},
               "newton_history": result.newton_history, "timings": result.timings, "notes": list(result.notes)}
        if balances is not None:
            doc["balances"] = balances
        typer.echo(_json.dumps(doc, indent=2, default=float))
    else:
        cols = [OutputColumn("label", "quantity"), OutputColumn("value", "value", "", 6), OutputColumn("unit", "unit")]
        emit(cols, [{"label": label, "value": f"{v:.7g}" if isinstance(v, float) else str(v), "unit": unit}
                    for _, label, v, unit in rows], "table",
             title=f"FEM ({result.options.geometry}, tip={result.options.tip}, refinement "
                   f"{result.options.refinement}); {describe_scene(scene, stretch=True)}",
             notes=["theta_tip is the angle between the P2 tangents at the tip (scale h_min); theta at delta "
                    "is between chords to the surface points at that distance (current configuration)."]
             + list(result.notes))
    if plot is not None:
        from .plot_fem import plot_fem

        plot_fem(Path(plot), result)
