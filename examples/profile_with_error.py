"""The incremental ridge profile zeta(r') of eq. (solution) with its per-point error estimate.

Masurel et al. (2019), Fig. 2B-C: the profile of the paper's scene, unstretched and at lambda = 1.5.
Every value comes with an estimate of its own quadrature error (``result.error``).

Run:  python examples/profile_with_error.py
"""

import numpy as np

import softridge
from softridge import PAPER_SCENE


def main(stretch=1.5, r_over_rho=np.linspace(0.0, 2.0, 9), rtol=1e-9, scene=PAPER_SCENE):
    """Print and return the :class:`softridge.incremental.ProfileResult` at the radii ``r_over_rho * rho``."""
    s = scene.replace(stretch=stretch)
    r = np.asarray(r_over_rho, dtype=float) * s.drop_radius
    result = softridge.profile(s, r, rtol=rtol)
    print(f"lambda = {stretch}: ridge height {result.height * 1e6:.6f} um, "
          f"opening angle of the tip slopes {np.degrees(result.theta):.3f} deg")
    print(f"{'r/rho':>7} {'zeta [um]':>13} {'error [um]':>11}")
    for ri, zi, ei in zip(r / s.drop_radius, result.zeta, result.error):
        print(f"{ri:7.3f} {zi * 1e6:13.8f} {ei * 1e6:11.2e}")
    return result


if __name__ == "__main__":
    main()
