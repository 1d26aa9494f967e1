"""The dimensionless groups of the tabulated scenes and the table's coordinates (pure Python, no numpy).

At alpha = pi/2, gamma_sl = gamma_s and no Shuttleworth effect, the FEM's angles theta(delta) at fixed
delta/l_s and its height / l_s (l_s = gamma_s / 2 mu) depend on four groups only: q = gamma_l / (2 gamma_s),
the stretch lam, H/l_s and rho/H.  The table's axes:

- ``q`` (nodes :data:`Q_NODES`),
- ``lam`` (nodes :data:`LAM_NODES`),
- ``x = l_s / H`` (nodes from :data:`H_NODES`),
- ``u = (H / rho) / y_max(lam, H/l_s)`` in [0, 1], where y_max is the largest H/rho of the domain at that
  stretch and thickness (:func:`y_max`): u = 0 is the straight contact line (rho -> infinity, solved with
  the plane-strain FEM), u = 1 the smallest drop the domain serves.

The values tabulated are ``phi(delta) = (pi - theta(delta)) / (2 asin q)`` (1 at the tip for Neumann's
angle pi - 2 asin q, finite as q -> 0) and ``height / (4 q l_s) = height mu / gamma_l`` (finite as q -> 0).
"""

from __future__ import annotations

import math

__all__ = ["Q_NODES", "LAM_NODES", "H_NODES", "U_NODES", "DELTA_EXPONENTS", "Q_MAX", "LAM_RANGE", "H_RANGE",
           "Q_SPLIT", "ADDED_LAM_NODES", "ADDED_H_NODES", "STAGE3_PLANES", "RHO_OVER_LS_MIN", "RHO_OVER_H_MIN", "RHO_OVER_PRESTRETCHED_H_MIN", "groups", "y_max", "scene_of",
           "PLANE_RHO_OVER_H", "KINK_ZONE", "in_kink_zone"]

Q_MAX = 0.9
LAM_RANGE = (0.75, 2.0)
H_RANGE = (1.0, 20.0)                 # H / l_s
RHO_OVER_H_MIN = 2.0
RHO_OVER_PRESTRETCHED_H_MIN = 2.0     # rho >= 2 h, h = H / lam^2: what the FEM mesh needs
RHO_OVER_LS_MIN = 10.0                # the FEM does not converge on smaller drops at q = 0.8 (rho/l_s <= 5)

Q_NODES = (0.05, 0.3, 0.5, 0.65, 0.8, 0.9)
Q_SPLIT = 0.8
"""The q nodes above it (near Neumann's limit) are built last and enter the interpolation only above it."""
LAM_NODES = (0.75, 1.0, 1.25, 1.5, 2.0)
H_NODES = (1.0, 2.5, 7.0, 20.0)       # H / l_s
U_NODES = (0.0, 0.5, 1.0)
ADDED_LAM_NODES = (1.75,)
"""Stretch nodes of the build's second stage (each a full plane of q, H/l_s, u nodes)."""
ADDED_H_NODES = (1.6,)
"""H/l_s nodes of the build's second stage (each a full plane of q, lam, u nodes)."""
STAGE3_PLANES = (("u", 0.75), ("u", 0.25), ("H", 5.0), ("H", 12.0), ("lam", 0.875))
"""Nodes of the build's third stage, in build order, each a full plane over the nodes of the other axes
(those of the earlier stages and the earlier planes of this list).  The u nodes halve the drop-size spacing;
H/l_s = 5 puts the kinks of :func:`y_max` on nodes (in H at H/l_s = 5 for lam >= 1, and in lam at lam = 1 for
H/l_s >= 5); 12 halves the log spacing 7-20; lam = 0.875 halves the spacing next to the compressed end, where
the height changes fastest (benchmarks/fast_nonlinear_denser.py measures what each plane adds)."""
DELTA_EXPONENTS = tuple(-4.0 + 0.25 * k for k in range(17))  # delta / l_s = 10**e, from h_min to l_s

KINK_ZONE = {"stretch": (0.75, 1.0), "H/l_s": (2.5, 5.0)}
"""Where the drop-size scale :func:`y_max` kinks between table nodes: for lam < 1 at H/l_s = 5 lam^2, inside the
H/l_s cell (2.5, 5) of every stretch node below 1 (the interpolation does not see the kink there; the stated error
has its own bound inside, measured on held-out scenes drawn there)."""


def in_kink_zone(lam: float, h_over_ls: float) -> bool:
    """Whether (lam, H/l_s) is inside :data:`KINK_ZONE` (open: lam < 1, 2.5 < H/l_s < 5)."""
    (l0, l1), (h0, h1) = KINK_ZONE["stretch"], KINK_ZONE["H/l_s"]
    return l0 <= lam < l1 and h0 < h_over_ls < h1


PLANE_RHO_OVER_H = 1e4
"""A build point with rho / H at least this is the u = 0 face: solved with the plane-strain FEM."""


def y_max(lam: float, h_over_ls: float) -> float:
    """The largest H/rho of the domain: min(1/2, lam^2/2 (rho >= 2 h), (H/l_s)/10 (rho >= 10 l_s))."""
    return min(1.0 / RHO_OVER_H_MIN, lam * lam / RHO_OVER_PRESTRETCHED_H_MIN, h_over_ls / RHO_OVER_LS_MIN)


def groups(scene) -> dict:
    """q, lam, H/l_s, rho/H, rho/l_s of a scene."""
    ls = scene.gamma_s / (2.0 * scene.shear_modulus)
    return {"q": scene.gamma_l / (2.0 * scene.gamma_s), "lam": scene.stretch, "H/l_s": scene.thickness / ls,
            "rho/H": scene.drop_radius / scene.thickness, "rho/l_s": scene.drop_radius / ls}


def scene_of(q: float, lam: float, h_over_ls: float, u: float, *, shear_modulus: float = 1e3,
             gamma_s: float = 30e-3):
    """The scene at table coordinates (q, lam, H/l_s, u) with the given material (u = 0: rho/H =
    :data:`PLANE_RHO_OVER_H`)."""
    from ..scene import Scene

    ls = gamma_s / (2.0 * shear_modulus)
    H = h_over_ls * ls
    rho_over_h = PLANE_RHO_OVER_H if u <= 0.0 else 1.0 / (u * y_max(lam, h_over_ls))
    rho = rho_over_h * H
    rho_fem = RHO_OVER_PRESTRETCHED_H_MIN * H / lam ** 2  # the FEM's smallest drop: rounding must not go below
    if rho < rho_fem * (1.0 + 1e-12):
        rho = rho_fem * (1.0 + 1e-12) if rho > rho_fem * (1.0 - 1e-9) else rho
    return Scene(shear_modulus=shear_modulus, thickness=H, gamma_s=gamma_s, gamma_l=2.0 * q * gamma_s,
                 drop_radius=rho, stretch=lam)


def to_unit(lam: float, h_over_ls: float, rho_over_h: float) -> float:
    """The u coordinate of a scene (0 for rho/H >= PLANE_RHO_OVER_H)."""
    if rho_over_h >= PLANE_RHO_OVER_H:
        return 0.0
    return (1.0 / rho_over_h) / y_max(lam, h_over_ls)


def neumann_deflection(q: float) -> float:
    """2 asin q: pi minus Neumann's tip angle at alpha = pi/2, gamma_sl = gamma_s (rad)."""
    return 2.0 * math.asin(q)
