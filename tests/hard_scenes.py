"""Random physical scenes and the check that profile's per-point error estimate bounds its error
(shared by tests/test_hard_cases.py and benchmarks/profile_error_bound.py).

Domain (the physical scenes the incremental profile promises to serve at its default rtol):
mu 10 Pa - 1 MPa, gamma_s 1 - 100 mN/m, gamma_l 1 - 100 mN/m, rho from max(l_s, 1 um) to 1 cm,
H from 0.1 l_s (and 1 um) to 10 mm or a half-space, lam from the Biot point + 1e-3 to 5, alpha 10 - 170 deg.
"""

from __future__ import annotations

import math

import numpy as np

from softridge import Scene
from softridge.incremental import profile
from softridge.material import BIOT_STRETCH

POINTS_X = np.concatenate([np.linspace(0.0, 3.0, 49), [1.0 - 1e-6, 1.0 + 1e-6, 1.0 - 1e-3, 1.0 + 1e-3, 1.028,
                                                       0.999, 1.001, 5.0, 10.0, 100.0]])


def scene_from_unit(u) -> Scene:
    """A scene from 8 numbers in [0, 1] (log-uniform in each range above)."""
    def logu(t, lo, hi):
        return 10.0 ** (math.log10(lo) + t * (math.log10(hi) - math.log10(lo)))

    mu = logu(u[0], 10.0, 1e6)
    gs = logu(u[1], 1e-3, 0.1)
    gl = logu(u[2], 1e-3, 0.1)
    ls = gs / (2.0 * mu)
    rho = logu(u[3], max(ls, 1e-6), 1e-2)
    lam = BIOT_STRETCH + 1e-3 + u[4] * (5.0 - BIOT_STRETCH - 1e-3)
    alpha = math.radians(10.0 + 160.0 * u[5])
    if u[6] < 0.25:
        thick = math.inf
    else:
        thick = logu(u[7], max(0.1 * ls, 1e-6), 1e-2)
    return Scene(shear_modulus=mu, thickness=thick, gamma_s=gs, gamma_l=gl, drop_radius=rho, stretch=lam,
                 contact_angle=alpha)


def bound_ratio(scene: Scene, rtol: float = 1e-9, tight: float = 1e-11, xs=POINTS_X):
    """How well profile's per-point estimate bounds its error, against a tighter run on the same points.

    Returns (ratio, x of the worst point, number of points) with ratio the largest of
    |zeta - zeta_tight| / (error + error_tight) over all points (> 1: the estimates cannot both be
    bounds) and of |zeta - zeta_tight| / (error - error_tight) over the points where the tight run's
    estimate is below a tenth of the other's (> 1: the estimate of the rtol run is not a bound, the tight
    run being the reference), and of |zeta(rho) - height| / (error(rho) + height_error) for both runs
    where the points include r' = rho (the height comes from the tip evaluation on the finest panels, an
    independent set of nodes: it catches an error both runs' real axes share).  A refused scene raises ValueError, an rtol not reachable RuntimeError
    (no reference reachable below rtol: ratio 0 on 0 points)."""
    r = xs * scene.drop_radius
    a = profile(scene, r, rtol=rtol)  # RuntimeError here: rtol not reachable for this scene
    for t in (tight, 10.0 * tight, 0.3 * rtol):  # the tightest reachable reference
        try:
            b = profile(scene, r, rtol=t)
            break
        except RuntimeError:
            continue
    else:
        return 0.0, math.nan, 0
    d = np.abs(a.zeta - b.zeta)
    both = d / np.maximum(a.error + b.error, 1e-300)
    sharp = b.error <= 0.1 * a.error
    ref = np.where(sharp, d / np.maximum(a.error - b.error, 1e-300), 0.0)
    ratio = np.maximum(both, ref)
    for res in (a, b):
        tip = xs == 1.0
        ratio = np.where(tip, np.maximum(ratio, np.abs(res.zeta - res.height)
                                         / np.maximum(res.error + res.height_error, 1e-300)), ratio)
    i = int(np.argmax(ratio))
    return float(ratio[i]), float(xs[i]), int(xs.size)
