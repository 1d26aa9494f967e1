"""The paper's scene: opening angle theta(lambda) by every closed-form model, and the incremental height.

Masurel et al., PRL 122, 248004 (2019), Fig. 2E-F: a 5 uL drop (gamma_l/2gamma_s = 0.8) on an 80 um
layer (mu = 1 kPa), the layer prestretched equibiaxially by lambda.  Prints, per stretch, the linear
angle, Neumann's, the paper's approximate formula (eq. opening angle, which ends where Upsilon -> 0)
and the incremental ridge height (eq. solution).

Run:  python examples/theta_vs_stretch.py
"""

import math

import softridge
from softridge import PAPER_SCENE


def main(stretches=(1.0, 1.1, 1.2, 1.3, 1.4, 1.5), scene=PAPER_SCENE, height=True):
    """Print and return ``{lam: {"linear": rad, "neumann": rad, "approx": rad, "height": m}}``."""
    rows = {}
    print(f"{'lambda':>7} {'linear':>8} {'Neumann':>8} {'approx':>8} {'height':>9}   (deg, deg, deg, um)")
    for lam in stretches:
        s = scene.replace(stretch=lam)
        row = {"linear": softridge.linear_angle(s), "neumann": softridge.neumann_angle(s),
               "approx": softridge.opening_angle(s)}
        if height:
            row["height"] = softridge.ridge_height(s)
        rows[lam] = row
        h = f"{row['height'] * 1e6:9.4f}" if height else ""
        print(f"{lam:7.3f} {math.degrees(row['linear']):8.3f} {math.degrees(row['neumann']):8.3f} "
              f"{math.degrees(row['approx']):8.3f} {h}")
    return rows


if __name__ == "__main__":
    main()
