"""``softridge invert``: the solid surface energy gamma_s that reproduces a measured angle or ridge height.

``--theta``: every angle model of :data:`softridge.inverse.ANGLE_MODELS`
(:func:`softridge.inverse.surface_energy_from_angle`); ``--height``: the incremental ridge height of
eq. (solution) (:func:`softridge.inverse.surface_energy_from_height`).
"""

from __future__ import annotations

import functools
import math
from typing import Annotated, Optional

import typer

from .._sweep.parallel import precompute
from ..inverse import ANGLE_MODELS, surface_energy_from_angle, surface_energy_from_height
from ..units import parse_quantity
from ._support import (
    ContactAngleOpt, CsvOpt, FemRefinementOpt, GammaLOpt, JsonOpt, ModelOpt, MuOpt, OutputColumn, RadiusOpt,
    SceneFileOpt, StretchOpt, ThicknessOpt, VolumeOpt, build_scene, cli_errors, emit, finite_or_str, model_names, model_table,
    output_format, parse_refinement, scene_meta, stretches_or_default,
)

__all__ = ["invert_command", "invert_height", "VARIADIC"]

VARIADIC = ("--stretch", "--model")


@cli_errors
def invert_command(
    theta: Annotated[Optional[str], typer.Option("--theta", metavar="ANGLE", help="Measured opening angle, e.g. 91.2deg (bare number: rad).")] = None,
    height: Annotated[Optional[str], typer.Option(
        "--height", metavar="LENGTH", help="Instead of --theta: measured ridge height zeta(rho), e.g. 3.2um "
                                           "(incremental profile, eq. solution; uses mu, H, rho).")] = None,
    stretch: StretchOpt = None,
    model: ModelOpt = None,
    fem_refinement: FemRefinementOpt = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    scene_file: SceneFileOpt = None,
    gamma_l: GammaLOpt = None,
    mu: MuOpt = None,
    thickness: ThicknessOpt = None,
    radius: RadiusOpt = None,
    volume: VolumeOpt = None,
    contact_angle: ContactAngleOpt = None,
):
    """The solid surface energy gamma_s [mN/m] that each model needs to give the measured angle --theta.

    Without --stretch: the scene file's stretch if it sets one, else 1.  mu, H and rho matter only for
    models that use them (not approx, linear, neumann).
    """
    fmt = output_format(json, csv)
    if (theta is None) == (height is None):
        raise ValueError("give exactly one of --theta (opening angle) and --height (ridge height)")
    refinement = parse_refinement(fem_refinement)
    if height is not None:
        if model:
            raise ValueError("--model applies to --theta only (--height uses the incremental profile)")
        if refinement is not None:
            raise ValueError("--fem-refinement applies to --theta with --model fem only")
        scene = build_scene(scene_file, gamma_l=gamma_l, mu=mu, thickness=thickness, radius=radius, volume=volume,
                            contact_angle=contact_angle)
        invert_height(height, scene, stretches_or_default(stretch, scene_file, scene, ("1",)), fmt)
        return
    theta_rad = parse_quantity(theta, "angle", "--theta")
    if not (math.isfinite(theta_rad) and 0.0 < theta_rad < math.pi):
        raise ValueError(f"--theta must be in (0, 180) deg, got {theta!r}")
    scene = build_scene(scene_file, gamma_l=gamma_l, mu=mu, thickness=thickness, radius=radius, volume=volume,
                        contact_angle=contact_angle)
    if not scene.gamma_l > 0.0:
        raise ValueError("--gamma-l must be > 0 to infer gamma_s from an angle")
    lams = stretches_or_default(stretch, scene_file, scene, ("1",))
    names, explicit = model_names(model, ANGLE_MODELS)
    options = {"fem": {"refinement": refinement}} if refinement is not None else {}
    if options and "fem" not in names:
        raise ValueError("--fem-refinement applies to the model fem only (add --model fem)")
    for lam in lams:
        scene.replace(stretch=lam)  # validate every stretch first (Biot)

    solved = precompute({(n, lam): functools.partial(surface_energy_from_angle, theta_rad, scene.gamma_l, lam,
                                                     scene.contact_angle, model=n, scene=scene, options=options.get(n))
                         for n in names if ANGLE_MODELS[n].uses_scene for lam in lams},
                        angle_models=[ANGLE_MODELS[n] for n in names])  # slow models in parallel

    def compute(name, lam):
        gs = solved[name, lam] if (name, lam) in solved else surface_energy_from_angle(
            theta_rad, scene.gamma_l, lam, scene.contact_angle, model=name, scene=scene, options=options.get(name))
        return gs * 1e3

    values, notes = model_table(names, explicit, lams, compute)
    rows = [{"stretch": lam, **v} for lam, v in zip(lams, values)]
    out_cols = [OutputColumn("stretch", "stretch", "", 4)] + [OutputColumn(n, n, "mN/m", 3) for n in names]
    title = (f"gamma_s [mN/m] reproducing theta = {math.degrees(theta_rad):.6g} deg; "
             f"gamma_l={scene.gamma_l * 1e3:.4g} mN/m, alpha={math.degrees(scene.contact_angle):.4g} deg")
    meta = {**scene_meta(scene), "theta_deg": math.degrees(theta_rad), "unit": "mN/m"}
    meta["scene"].pop("gamma_s")
    emit(out_cols, rows, fmt, title=title, notes=notes, meta=meta)


def invert_height(height_text: str, scene, lams, fmt: str) -> None:
    """``softridge invert --height``: gamma_s (mN/m) per stretch from the incremental ridge height."""
    height = parse_quantity(height_text, "length", "--height")
    if not scene.gamma_l > 0.0:
        raise ValueError("--gamma-l must be > 0 to infer gamma_s from a height")
    scenes = [scene.replace(stretch=lam) for lam in lams]  # validates every stretch (Biot)
    rows = []
    for lam, s in zip(lams, scenes):
        gs = surface_energy_from_height(height, s.gamma_l, s.stretch, s.contact_angle, model="incremental", scene=s)
        rows.append({"stretch": lam, "incremental": gs * 1e3,
                     "theta_linear": math.degrees(math.pi - s.gamma_l * math.sin(s.contact_angle) / gs)})
    columns = [OutputColumn("stretch", "stretch", "", 4), OutputColumn("incremental", "incremental", "mN/m", 3),
               OutputColumn("theta_linear", "theta(linear)", "deg", 3)]
    h = "inf" if scene.half_space else f"{scene.thickness * 1e6:.4g} um"
    title = (f"gamma_s [mN/m] whose incremental ridge height zeta(rho) (eq. solution) is {height * 1e6:.6g} um; "
             f"mu={scene.shear_modulus:.4g} Pa, H={h}, gamma_l={scene.gamma_l * 1e3:.4g} mN/m, "
             f"rho={scene.drop_radius * 1e3:.4g} mm, alpha={math.degrees(scene.contact_angle):.4g} deg")
    meta = {"height_um": height * 1e6, "unit": "mN/m",
            "scene": {k: finite_or_str(getattr(scene, k)) for k in ("shear_modulus", "thickness", "gamma_l",
                                                                    "drop_radius", "contact_angle")}}
    emit(columns, rows, fmt, title=title, meta=meta,
         notes=["theta(linear) = pi - gamma_l sin(alpha)/gamma_s with that gamma_s"] if fmt == "table" else ())
