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

import math
from pathlib import Path
from typing import Annotated, List, Optional

import typer

from ._support import (
    one_stretch,
    JsonOpt, OutputColumn, PlotOpt, QuietOpt, Report, build_scene, check_plot_path, cli_errors, describe_scene,
    emit, json_text, parse_positive_int, read_quantity, scene_options,
)

__all__ = ["fem_command", "shear_stress", "VARIADIC", "SUMMARY"]

VARIADIC = ("--delta",)
SUMMARY = "Full nonlinear FEM: tip angle, theta(delta), height, Eshelby force and balances."


def shear_stress(result) -> "tuple[np.ndarray, np.ndarray]":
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


def _delta_key(delta: float) -> str:
    """Result key of theta at the observation distance ``delta`` (m): ``theta_1um``, ``theta_0.5um``."""
    return f"theta_{delta * 1e6:g}um"


def _result_rows(result, deltas, balances):
    """(key, label, value, unit) of every reported quantity, in the units of the table and JSON."""
    deg = math.degrees
    rows = [("theta_tip", "theta at the tip (scale h_min)", deg(result.theta), "deg")]
    for d in deltas:
        rows.append((_delta_key(d), f"theta at delta = {d * 1e6:g} um", deg(result.angle_at(d)), "deg"))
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
        ("tip_tie", "tip u_r tied to its neighbours", bool(result.tip_tie), ""),
        ("min_angle", "smallest triangle angle", result.min_angle_deg, "deg"),
        ("steps", "continuation steps", len(result.steps), ""),
        ("newton_iterations", "Newton iterations", sum(s["iterations"] for s in result.steps), ""),
        ("time", "wall time", result.timings.get("total", float("nan")), "s"),
    ]
    return rows


GEOMETRIES = ("axi", "plane")
TIP_MODELS = ("sliding", "material")  # softridge.fem.TIP_MODELS (not imported here: cold start; a test compares)
DEFAULT_REFINEMENT = 3  # softridge.fem.DEFAULT_REFINEMENT (not imported here: cold start; a test compares them)


@scene_options()
@cli_errors
def fem_command(
    scene_flags: dict,
    stretch: Annotated[Optional[str], typer.Option(
        "--stretch", metavar="LAM", help="Equibiaxial prestretch lam (one value).  [default: the scene's, 1]")] = None,
    refinement: Annotated[Optional[str], typer.Option(
        "--refinement", metavar="1..6", help=f"Mesh level.  [default: {DEFAULT_REFINEMENT}]")] = None,
    h_min: Annotated[Optional[str], typer.Option(
        "--h-min", metavar="LENGTH", help="Smallest element at the tip, finest level.  [default: l_s / 3e4]")] = None,
    far_gap: Annotated[Optional[str], typer.Option(
        "--far-gap", metavar="LENGTH", help="Distance L - rho from the contact line to the outer edge.  "
                                            "[default: 40 times the prestretched thickness]")] = None,
    geometry: Annotated[str, typer.Option(
        "--geometry", metavar="|".join(GEOMETRIES), help="axi: the axisymmetric drop; plane: the local "
                                                         "plane-strain model of a straight contact line.",
        show_default=True)] = "axi",
    tip: Annotated[str, typer.Option(
        "--tip", metavar="|".join(TIP_MODELS), help="Tip model: sliding (the ring's horizontal force is withheld, "
                                                    "eq. BCTL2) or material (applied to the material point).",
        show_default=True)] = "sliding",
    delta: Annotated[Optional[List[str]], typer.Option(
        "--delta", metavar="LENGTH...", help="Observation distance(s) for theta(delta).  [default: 1um]")] = None,
    eshelby: Annotated[bool, typer.Option("--eshelby/--no-eshelby", help="Eshelby force and tip balances.",
                                          show_default=True)] = True,
    quiet: QuietOpt = False,
    json: JsonOpt = False,
    plot: PlotOpt = None,
):
    """Solve the full nonlinear problem (eq. 1) by FEM and report theta, theta(delta), the height and the forces.

    Progress (steps, load fraction, elapsed time, ETA) is shown on stderr when it is a terminal (-q: off).
    --plot FILE.png draws the ridge near the tip against the incremental profile, the shear stress
    (Fig. 3A), theta(delta) and the vertical force balance at the tip with the Eshelby force.
    """
    check_plot_path(plot)
    if geometry not in GEOMETRIES:
        raise ValueError(f"--geometry must be one of {', '.join(GEOMETRIES)}, got {geometry!r}")
    if tip not in TIP_MODELS:
        raise ValueError(f"--tip must be one of {', '.join(TIP_MODELS)}, got {tip!r}")
    level = parse_positive_int(refinement, "--refinement")
    if level is not None and level > 6:
        raise ValueError(f"--refinement must be between 1 and 6, got {level}")
    lam = one_stretch(stretch, "--stretch: fem solves one stretch, got {text!r} (run it once per stretch, or "
                               "'softridge theta --model fem --stretch {text}')")
    scene = build_scene(**scene_flags, stretch=lam)
    if scene.half_space:
        raise ValueError("--thickness must be finite for the FEM, got inf")
    deltas = [read_quantity(d, "length", "--delta") for p in (delta or ["1um"]) for d in p.replace(",", " ").split()]
    for d in deltas:
        if not (math.isfinite(d) and d > 0):
            raise ValueError(f"--delta must be > 0, got {d!r}")
    opts = {"geometry": geometry, "tip": tip}
    if level is not None:
        opts["refinement"] = level
    if h_min is not None:
        opts["h_min"] = read_quantity(h_min, "length", "--h-min")
    if far_gap is not None:
        opts["far_gap"] = read_quantity(far_gap, "length", "--far-gap")

    from .. import fem
    from . import _progress

    try:
        with _progress.FemProgress("fem", _progress.enabled(quiet)) as bar:
            result = fem.solve(scene, progress=bar, **opts)
    except fem.FemConvergenceError as exc:
        typer.echo(f"error: {fem.convergence_summary(exc)}", err=True)
        raise typer.Exit(code=2) from None
    balances = None
    if eshelby:
        from ..fem.balance import tip_balances

        balances = tip_balances(result)
    rows = _result_rows(result, deltas, balances)
    title = (f"FEM ({result.options.geometry}, tip={result.options.tip}, refinement {result.options.refinement}); "
             f"{describe_scene(scene, stretch=True)}")
    notes = ["theta_tip is the angle between the P2 tangents at the tip (scale h_min); theta at delta is between "
             "chords to the surface points at that distance (current configuration)."] + list(result.notes)
    if json:
        details = {"options": dict(vars(result.options)), "newton_history": result.newton_history,
                   "timings": result.timings}
        if balances is not None:
            details["balances"] = balances
        typer.echo(json_text("fem", scene, [{key: value for key, _, value, _ in rows}],
                             {key: unit or "1" for key, _, _, unit in rows}, title=title, notes=notes,
                             parameters={"delta": ([d * 1e6 for d in deltas], "um")}, details=details), nl=False)
    else:
        cols = [OutputColumn("label", "quantity"), OutputColumn("value", "value", "", 6), OutputColumn("unit", "unit")]
        table = [{"label": label, "value": f"{v:.7g}" if isinstance(v, float) else
                  ("yes" if v else "no") if isinstance(v, bool) else str(v), "unit": unit} for _, label, v, unit in rows]
        emit(Report("fem", scene, cols, table, title=title, notes=notes))
    if plot is not None:
        from ..plot_fem import plot_fem

        trz, xy = shear_stress(result)
        plot_fem(Path(plot), result, trz, xy, incremental=_incremental_near_tip(result),
                 theta_delta=_theta_of_delta(result), references=_reference_angles(scene),
                 balance=_vertical_balance(result, balances))


def _reference_angles(scene) -> dict:
    """The closed-form opening angles (rad, None where a model has no answer) for the theta(delta) panel."""
    from .. import nonlinear_approx as na

    out = {}
    for name, fn in (("Neumann", na.neumann_angle), ("linear theory", na.linear_angle),
                     ("Masurel et al. approx.", na.opening_angle)):
        try:
            out[name] = fn(scene)
        except ValueError:
            out[name] = None
    return out


def _theta_of_delta(result):
    """(delta [m], theta(delta) [rad]) on a log grid from 3 h_min to 3 l_s, for the figure's theta(delta) panel.

    Distances where the surface has no point at that distance (beyond the mesh) are left out.
    """
    import numpy as np

    ls = result.scene.elastocapillary_length
    grid = np.geomspace(3.0 * result.h_min, 3.0 * ls, 40)
    out = []
    for d in grid:
        try:
            out.append((d, result.angle_at(float(d))))
        except (ValueError, IndexError):
            continue
    return np.array(out).reshape(-1, 2).T


def _vertical_balance(result, balances):
    """The vertical Eshelby force at the tip for the figure (N/m), with its closed forms and the balance.

    ``eshelby``: the FEM's f^E_z (EDI mean) and its spread over the integration domains; ``closed_forms``:
    eq. (eshelbyfinal) with the FEM's theta and height, and with the approximate theta and estimated
    height (Masurel et al.); ``terms``: ring gamma_l sin(alpha), surface gamma_s (sin theta- + sin theta+),
    Eshelby and residual of eq. BCTL1.  None without ``--eshelby``.
    """
    from .. import nonlinear_approx as na

    if balances is None:
        return None
    b1 = balances["bctl1"]
    s = result.scene
    closed = {r"eq. (eshelbyfinal), FEM $\theta$ and $\zeta$": balances["eshelbyfinal"]}
    try:
        closed["Masurel et al. approx."] = na.eshelby_force_z(s, na.opening_angle(s))
    except ValueError:
        pass
    return {"eshelby": (b1["eshelby_z"], b1["eshelby_z_spread"]), "closed_forms": closed,
            "terms": {"ring": b1["ring"], "surface": b1["surface"], "Eshelby": b1["eshelby_z"],
                      "residual": b1["residual"]}}
