"""From a measured opening angle to the solid surface energy gamma_s, by each model.

Xu et al. measured theta = 91.2 deg for glycerol (gamma_l = 41 mN/m) on an unstretched soft silicone;
Masurel et al. (2019) infer gamma_s = 24 mN/m from it.  Each registered angle model gives its own
gamma_s (the FEM too: ``models=("fem",)``, seconds per solve).

Run:  python examples/invert_angle.py
"""

import math

import softridge


def main(theta_deg=91.2, gamma_l=41e-3, stretch=1.0, models=("linear", "neumann", "approx")):
    """Print and return ``{model: gamma_s (N/m)}``."""
    out = {}
    for model in models:
        out[model] = softridge.surface_energy_from_angle(math.radians(theta_deg), gamma_l, stretch=stretch,
                                                         model=model)
        print(f"{model:>8}: gamma_s = {out[model] * 1e3:.3f} mN/m")
    return out


if __name__ == "__main__":
    main()
