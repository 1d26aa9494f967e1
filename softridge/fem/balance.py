"""Residuals of the tip force balances (BCTL2), (BCTL1) and the global vertical balance of a FEM state.

Per unit length of contact line (N/m), with the FEM's face angles theta-, theta+ and the Eshelby force
f^E of :mod:`softridge.fem.eshelby` (mean over the EDI domains):

    BCTL2 (horizontal, configurational):
        R2 = -gamma_l cos(alpha) - gamma_s (cos theta- - cos theta+) - f^E_r
    BCTL1 (vertical):
        R1 = gamma_l sin(alpha) - gamma_s (sin theta- + sin theta+) - f^E_z - T_tip

T_tip is the discrete counterpart of the paper's last term Int_{-eps}^{eps} e_z . P F' n' dr (the part of
the line load carried by the bulk as a concentrated traction at the tip): the vertical bulk (elastic +
pressure) nodal force on the tip node divided by 2 pi rho (axisymmetric) or 1 (plane).  For a
log-singular corner it tends to zero under refinement.  ``R1_without_eshelby`` (f^E_z left out) is also
returned: it is the discrete vertical equilibrium of the tip node up to the O(h_min) curvature part of
the discrete surface force, so comparing R1 and R1_without_eshelby says whether the computed f^E_z is
needed to balance the tip.

Note on the default ``tip="sliding"`` model: the kink force gamma_s (cos theta+ - cos theta-) is withheld
from the material, so the material is loaded at the tip only by the ring force; R2 then equals the kink
force minus f^E_r, i.e. BCTL2 holds only if the field's Eshelby force equals the kink force.

With two solid surfaces or a surface law (``softridge.surface_law``), gamma_s cos/sin theta-+ are the
tip surface stresses Upsilon-+ of ``FemResult.tip_surface`` instead.

The ring force is applied as a dead load on the prestretched contact line, 2 pi rho' gamma_l (rho' the tip's
r'), while the surface forces act on the current one, 2 pi r_c (r_c = rho' + u_r at the tip).  Per unit current
length the applied vertical ring force is therefore gamma_l sin(alpha) rho' / r_c, and R1 (which takes
gamma_l sin(alpha) per unit current length, as the paper's BCTL1) carries the term gamma_l sin(alpha)
(1 - rho' / r_c) of the load model on top of the tip's own imbalance: 1e-4 gamma_l on the paper's scene, but
-15 % of gamma_l for rho = 20 um on H = 80 um at gamma_l/2gamma_s = 0.3, where the contact line has moved
inward by 13 %.  ``residual_applied`` (f^E_z left out, every term per unit current length with the ring force as
applied) separates the two: it is the discrete tip equilibrium up to O(h_min).

The global vertical balance is the core's ``FemResult.force_balance`` (base reaction + applied loads).
"""

from __future__ import annotations

import math

import numpy as np

from .eshelby import EshelbyForce, element_fields, result_eshelby_force
from .geometry import kinematics
from .element import TRI_QUAD

__all__ = ["tip_bulk_force", "tip_balances"]


def tip_bulk_force(mesh, u, p, mu, lam, *, plane=False) -> np.ndarray:
    """Bulk (elastic + pressure) internal nodal force on the tip node, (r, z), N (axi) or N/m (plane).

    The gradient of Int L dmu with respect to the tip node's displacement, over its elements (7-point
    rule, as the core's assembly).
    """
    elems = np.nonzero(np.any(mesh.triangles == mesh.tip, axis=1))[0]
    xi, wq = TRI_QUAD
    f = element_fields(mesh, u, p, elems, xi, mu, lam, plane=plane)
    a = np.argmax(f["tri"] == mesh.tip, axis=1)  # local index of the tip node in each element
    ar = np.arange(len(elems))
    Na = f["N"][:, a].T  # (ne, nq)
    dNa = f["dNdx"][ar, :, a, :]  # (ne, nq, 2)
    meas = wq[None, :] * f["det"][:, None] * kinematics("plane" if plane else "axi").measure(f["X"][..., 0])
    Pp = f["d"]["dW"][..., :4].reshape(f["A"].shape)
    force = np.einsum("eq,eqij,eqj->i", meas, Pp, dNa)
    if not plane:
        force[0] += np.sum(meas * f["d"]["dW"][..., 4] * Na / f["X"][..., 0])
    return force


def tip_balances(result, eshelby: EshelbyForce | None = None) -> dict:
    """Terms and residuals of BCTL2 and BCTL1 (N/m) and the global vertical balance of a FemResult.

    Returns a dict with ``bctl2`` and ``bctl1`` (each: the terms, ``residual``, ``residual_rel`` =
    residual / gamma_l; ``bctl1`` also ``contact_line_stretch`` r_c / rho', ``ring_applied`` and
    ``residual_applied``, per unit current length with the ring force as applied, module docstring),
    ``eshelby`` (:meth:`EshelbyForce.as_dict`), ``eshelbyfinal`` (the paper's -2 mu (pi - theta)(lam^2 -
    lam^-4) zeta(R) with the FEM theta and height) and ``global_z``
    (reaction, applied, residual relative to 2 pi rho gamma_l sin(alpha)).
    """
    from .. import nonlinear_approx as na

    s = result.scene
    plane = getattr(result.options, "geometry", "axi") == "plane"
    if eshelby is None:
        eshelby = result_eshelby_force(result)
    fr, fz = (float(v) for v in eshelby.mean)
    gl, gs, al = s.gamma_l, s.gamma_s, s.contact_angle
    tm, tp = result.theta_minus, result.theta_plus
    m_tip = kinematics("plane" if plane else "axi").contact_line_length(result.mesh)
    fb = tip_bulk_force(result.mesh, result.u, result.p, s.shear_modulus, s.stretch, plane=plane) / m_tip
    ts = getattr(result, "tip_surface", None) or {}
    gm, gp = ts.get("stress_minus", gs), ts.get("stress_plus", gs)  # surface stresses at the tip (surface law)
    if gm == gs and gp == gs:
        ring_r, surf_r = -gl * math.cos(al), gs * (math.cos(tm) - math.cos(tp))
        r2 = ring_r - surf_r - fr
        ring_z, surf_z = gl * math.sin(al), gs * (math.sin(tm) + math.sin(tp))
    else:
        ring_r, surf_r = -gl * math.cos(al), gm * math.cos(tm) - gp * math.cos(tp)
        r2 = ring_r - surf_r - fr
        ring_z, surf_z = gl * math.sin(al), gm * math.sin(tm) + gp * math.sin(tp)
    r1_no = ring_z - surf_z - float(fb[1])
    # rho' / r_c: prestretched over current contact-line length (1 for the plane model)
    to_current = 1.0 if plane else float(result.mesh.nodes[result.mesh.tip, 0]
                                         / (result.mesh.nodes[result.mesh.tip, 0] + result.u[result.mesh.tip, 0]))
    fb_scale = result.force_balance.get("scale") or 1.0
    return {
        "bctl2": {"ring": ring_r, "surface": surf_r, "eshelby_r": fr, "eshelby_r_spread": float(eshelby.spread[0]),
                  "kink_force": -surf_r, "residual": r2, "residual_rel": r2 / gl if gl else r2,
                  "tip_bulk_r": float(fb[0])},
        "bctl1": {"ring": ring_z, "surface": surf_z, "eshelby_z": fz, "eshelby_z_spread": float(eshelby.spread[1]),
                  "tip_bulk_z": float(fb[1]), "residual": r1_no - fz, "residual_rel": (r1_no - fz) / gl if gl else 0.0,
                  "residual_without_eshelby": r1_no, "contact_line_stretch": 1.0 / to_current,
                  "ring_applied": ring_z * to_current,
                  "residual_applied": (ring_z - float(fb[1])) * to_current - surf_z},
        "eshelby": eshelby.as_dict(),
        "eshelbyfinal": na.eshelby_force_z(s, result.theta, result.height),
        "global_z": {**result.force_balance, "residual_rel": result.force_balance["residual_z"] / fb_scale},
    }
