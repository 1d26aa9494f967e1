"""``softridge fem``: one solve of the full nonlinear problem (eq. 1) by the FEM of :mod:`softridge.fem`.

Scene from the shared flags / TOML, ``--stretch``, ``--refinement``, ``--geometry axi|plane``, ``--tip
sliding|material``; a progress line per continuation step on stderr; a table (or ``--json``) of the tip
angle, the angles at the observation distances ``--delta`` (default 1 um), the face angles, the height,
the kink force, the Eshelby force (EDI) with its spread over the domains, the residuals of BCTL1/BCTL2, the
global vertical balance, mesh and timing data.  ``--plot FILE.png`` draws the ridge near the tip against
the incremental profile and the shear stress (Fig. 3A): the fields are computed here and handed to
:func:`softridge.plot_fem.plot_fem`.  A FEM that does not converge prints ONE stderr line with its
residual-history summary, exit code 2.

The FEM (scipy.sparse, numba) and matplotlib are imported inside the functions only.
"""

from __future__ import annotations

import json as _json
import math
from pathlib import Path
from typing import Annotated, List, Optional

import typer

from ..units import parse_quantity
from ._support import (
    ContactAngleOpt, GammaLOpt, GammaSOpt, JsonOpt, MuOpt, OutputColumn, PlotOpt, RadiusOpt, SceneFileOpt,
    ThicknessOpt, VolumeOpt, build_scene, check_plot_path, cli_errors, describe_scene, emit,
)

__all__ = ["fem_command", "shear_stress", "VARIADIC"]

VARIADIC = ("--delta",)


def shear_stress(result) -> tuple[np.ndarray, np.ndarray]:
    """Element-centroid Cauchy shear stress T_rz (Pa) and the current vertex positions (n_vertices, 2).

    T = J^-1 P' A^T with P' = dL/dA the first Piola stress with respect to the prestretched coordinates
    and A = I + grad' u (``softridge.fem.eshelby.element_fields``).
    """
    import numpy as np

    from ..fem.eshelby import element_fields

    s, mesh = result.scene, result.mesh
    plane = getattr(result.options, "geometry", "axi") == "plane"
    f = element_fields(mesh, result.u, result.p, np.arange(mesh.n_elements), np.array([[1 / 3, 1 / 3]]),
                       s.shear_modulus, s.stretch, plane=plane)
    A = f["A"][:, 0]
    Pp = f["d"]["dW"][:, 0, :4].reshape(-1, 2, 2)
    T = np.einsum("eij,ekj->eik", Pp, A) / f["d"]["J"][:, 0, None, None]
    xy = mesh.nodes[: mesh.n_vertices] + result.u[: mesh.n_vertices]
    return T[:, 0, 1], xy


def _incremental_near_tip(result):
    """(r', zeta) of the incremental profile within +-l_s of the tip for the figure.

    None for the plane model (no axisymmetric incremental counterpart); a string (the reason, shown on the
    figure) if the quadrature fails, so that the figure is still written.
    """
    import numpy as np

    s = result.scene
    if getattr(result.options, "geometry", "axi") != "axi":
        return None
    ls = s.elastocapillary_length
    try:
        from ..incremental import profile

        rr = np.linspace(s.drop_radius - ls, s.drop_radius + ls, 201)
        return rr, profile(s, rr).zeta
    except Exception as exc:  # noqa: BLE001 - a figure should still be written
        return f"incremental profile unavailable: {exc}"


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
    check_plot_path(plot)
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

    from .. import fem

    def progress(step, n_steps, t):
        if not quiet:
            typer.echo(f"fem: step {step}/~{n_steps}: gamma_l fraction {t:.4g}", err=True)

    try:
        result = fem.solve(scene, progress=progress, **opts)
    except fem.FemConvergenceError as exc:
        typer.echo(f"error: {fem.convergence_summary(exc)}", err=True)
        raise typer.Exit(code=2) from None
    balances = None
    if eshelby:
        from ..fem.balance import tip_balances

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
        from ..plot_fem import plot_fem

        trz, xy = shear_stress(result)
        plot_fem(Path(plot), result, trz, xy, incremental=_incremental_near_tip(result))
