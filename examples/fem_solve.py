"""One nonlinear FEM solve of the paper's scene: the tip angle, the angle seen at a distance, the height.

The full problem (incompressible neo-Hookean layer, prestretch, gamma_s per current area, the drop's ring
force and Laplace pressure), beside Neumann's angle and the incremental height.  The angle depends on the
scale delta at which it is read (the surface curvature is log-singular at the tip).

Run:  python examples/fem_solve.py            (refinement 1, a coarse mesh; fem.solve defaults to refinement 3)
"""

import math

import softridge
from softridge import PAPER_SCENE


def main(stretch=1.2, refinement=1, deltas=(1e-7, 1e-6, 1e-5), scene=PAPER_SCENE):
    """Print and return the :class:`softridge.fem.FemResult` of one solve."""
    from softridge import fem

    s = scene.replace(stretch=stretch)
    result = fem.solve(s, refinement=refinement)
    print(f"lambda = {stretch}, {result.ndofs} unknowns")
    print(f"theta at the tip       {math.degrees(result.theta):9.4f} deg   (Neumann "
          f"{math.degrees(softridge.neumann_angle(s)):.4f} deg)")
    for d in deltas:
        print(f"theta at {d * 1e6:8.3g} um    {math.degrees(result.angle_at(d)):9.4f} deg")
    print(f"ridge height           {result.height * 1e6:9.4f} um    (incremental "
          f"{softridge.ridge_height(s) * 1e6:.4f} um)")
    return result


if __name__ == "__main__":
    main()
