"""The fast nonlinear model: the opening angle at the tip and seen at a distance, and the ridge height, each with
its stated error, in about a millisecond; then gamma_s from a measured angle.

``softridge.fast_nonlinear.predict(scene)`` answers for the full nonlinear problem (the FEM's definitions:
``angle_at(delta)`` is the angle between the chords to the deformed surface points at distance delta from
the tip) inside its domain (``fast_nonlinear.DOMAIN``); outside it raises ``OutOfDomain`` naming the
parameter, and ``softridge.fem.solve`` is the fallback.  The same model inverts a measured angle:
Xu et al.'s theta = 91.2 deg (glycerol, gamma_l = 41 mN/m, lambda = 1), read at 1 um from the tip.

Run:  python examples/nonlinear_theta.py
"""

import math

import softridge
from softridge import PAPER_SCENE, fast_nonlinear


def main(stretches=(1.0, 1.5), deltas=(1e-6, 1e-5), scene=PAPER_SCENE, theta_deg=91.2, gamma_l=41e-3, at=1e-6):
    """Print and return ``({lam: Prediction}, gamma_s (N/m) reproducing theta_deg seen at ``at``)``."""
    predictions = {}
    for lam in stretches:
        s = scene.replace(stretch=lam)
        try:
            p = fast_nonlinear.predict(s)
        except fast_nonlinear.OutOfDomain as exc:
            print(f"lambda = {lam}: {exc} (use softridge.fem.solve)")
            continue
        predictions[lam] = p
        print(f"lambda = {lam}: theta at the tip {math.degrees(p.theta):8.3f} +- {math.degrees(p.error['theta']):.3f}"
              f" deg (Neumann {math.degrees(softridge.neumann_angle(s)):.3f}, linear "
              f"{math.degrees(softridge.linear_angle(s)):.3f})")
        for d in deltas:
            print(f"  seen at {d * 1e6:5.3g} um     {math.degrees(p.angle_at(d)):8.3f} +- "
                  f"{math.degrees(p.angle_error(d)):.3f} deg")
        print(f"  ridge height     {p.height * 1e6:8.4f} +- {p.error['height'] * 1e6:.4f} um")
    gamma_s = softridge.surface_energy_from_angle(math.radians(theta_deg), gamma_l, model="nonlinear", scene=scene,
                                                  options={"delta": at})
    print(f"theta = {theta_deg} deg seen at {at * 1e6:g} um with gamma_l = {gamma_l * 1e3:g} mN/m: gamma_s = "
          f"{gamma_s * 1e3:.3f} mN/m")
    return predictions, gamma_s


if __name__ == "__main__":
    main()
