"""Plane-strain local model of the contact line: the axisymmetric problem with the curvature 1/rho dropped.

For rho >> H and rho >> gamma_s / (2 mu) the neighbourhood of the contact line sees a straight line:
work per unit length of contact line on x' in [-L1, L2] around it (prestretched coordinates x' = r' - rho,
z' in [0, h]).  The out-of-plane prestretch is kept: the out-of-plane direction y is neither displaced
nor strained after the prestretch, so

    F = (I + grad' u) F' in (x, z),  F' = diag(lam, lam^-2),  F_yy = lam,  det F = det(I + grad' u),

i.e. the axisymmetric density of :func:`softridge.fem.forms_axi.bulk_density` with the hoop strain
w = u_r/r' replaced by 0 (then F_tt = lam (1 + w) = lam), integrated with dV' = dx' dz' per unit length.
The surface energy is gamma_s times the current length of the top line; the drop acts by the line force
gamma_l (sin(alpha) e_z - cos(alpha) e_x) per unit length on the tip node and the Laplace pressure
2 gamma_l sin(alpha) / rho (the SAME pressure as under the real drop; rho is the scene's radius) on
x' < 0, all dead loads.  Base bonded, u_x = 0 on both ends x' = -L1, L2 (they hold the prestretch).

Implementation: no copy of the core's assembly.  :class:`PlaneAssembler` is the core's
:class:`softridge.fem.assembly.Assembler` with the measure factor 2 pi r' removed from its quadrature
weights, the hoop strain w = u_r/r' and the hoop row of its strain-displacement matrix sent to 0 (its r' at the
quadrature points set to infinity, which both of its bulk backends divide by), the plane surface-energy
form below plugged into its ``surface_terms`` hook and the plane loads as ``f_unit``.  The mesh is the
core's graded mesh with the tip at r' = L1 (so x' = r' - L1); its AXIS end is the clamped x' = -L1 end.
Every number it returns is per unit length of contact line (N/m for forces, kink force included).

Chosen with ``softridge.fem.solve(scene, geometry="plane")``.
"""

from __future__ import annotations

import math

import numpy as np

from .assembly import Assembler
from .forms_axi import LINE_QUAD, line_p2_shape

__all__ = ["surface_energy_terms_plane", "line_and_laplace_loads_plane", "PlaneAssembler"]


def surface_energy_terms_plane(Xe, Ue, gamma_s, *, hessian=True):
    """Surface energy gamma_s Int |dx| (current length) of P2 top edges, per unit length of contact line.

    Same interface as :func:`softridge.fem.forms_axi.surface_energy_terms`: ``Xe, Ue`` (n_edges, 3, 2)
    prestretched positions and displacements (left, right, mid).  Returns E (n_edges,), g (n_edges, 3, 2)
    and, if ``hessian``, K (n_edges, 6, 6) (node-major dofs).
    """
    t, wq = LINE_QUAD
    _, dN = line_p2_shape(t)
    a = np.einsum("qa,eai->eqi", dN, Xe) + np.einsum("qa,eai->eqi", dN, Ue)
    s = np.sqrt((a**2).sum(-1))
    if np.any(s <= 0.0):
        raise FloatingPointError("degenerate surface edge")
    E = gamma_s * (wq * s).sum(-1)
    ahat = a / s[..., None]
    g = gamma_s * np.einsum("q,qa,eqi->eai", wq, dN, ahat)
    if not hessian:
        return E, g, None
    proj = np.eye(2) - np.einsum("eqi,eqj->eqij", ahat, ahat)
    K = gamma_s * np.einsum("q,eq,qa,qb,eqij->eaibj", wq, 1.0 / s, dN, dN, proj)
    return E, g, K.reshape(len(Xe), 6, 6)


def line_and_laplace_loads_plane(mesh, contact_angle, drop_radius, *, laplace_pressure=True):
    """Dead loads per unit gamma_l on the displacement dofs, per unit length of contact line.

    Line force (sin(alpha) e_z - cos(alpha) e_x) on the tip node and the Laplace pressure
    2 sin(alpha) / ``drop_radius`` pushing down on the wet edges (x' < 0), integrated with the P2 edge
    shape functions.
    """
    f = np.zeros(2 * mesh.n_nodes)
    sa, ca = math.sin(contact_angle), math.cos(contact_angle)
    f[2 * mesh.tip] += -ca
    f[2 * mesh.tip + 1] += sa
    if laplace_pressure:
        t, wq = LINE_QUAD
        N, dN = line_p2_shape(t)
        wet = mesh.top_edges[: mesh.tip_edge]
        X = mesh.nodes[wet][..., 0]
        jac = X @ dN.T
        nodal = np.einsum("q,eq,qa->ea", wq, jac, N) * (2.0 * sa / drop_radius)
        np.add.at(f, 2 * wet + 1, -nodal)
    return f


class PlaneAssembler(Assembler):
    """The core's Assembler in plane strain (module docstring); same residual/tangent interface.

    Parameters
    ----------
    mesh, mu, lam, gamma_s, contact_angle, tip, tip_tie, laplace_pressure
        As :class:`softridge.fem.assembly.Assembler`.
    drop_radius : float
        The scene's rho (m), which sets the Laplace pressure 2 gamma_l sin(alpha) / rho.
    """

    geometry = "plane"

    def __init__(self, mesh, mu, lam, gamma_s, contact_angle, *, drop_radius, tip="sliding", tip_tie=False,
                 laplace_pressure=True):
        super().__init__(mesh, mu, lam, gamma_s, contact_angle, tip=tip, tip_tie=tip_tie,
                         laplace_pressure=laplace_pressure)
        self._tie_k /= 2.0 * math.pi * mesh.nodes[mesh.tip, 0]  # per unit length of contact line
        self.wt = self.wt / (2.0 * math.pi * self.rq)  # dV' = dx' dz' per unit length
        # no hoop strain (F_yy = lam): w = u_r / r' -> 0 and the hoop row of B -> 0, in both of the core's
        # bulk backends (numpy: B and _fields; numba kernel: it divides by rq), by r' -> infinity
        self.rq = np.full_like(self.rq, np.inf)
        self.B[:, :, 4, :] = 0.0
        tri = mesh.triangles
        self.p_volume = np.bincount(tri[:, :3].ravel(), weights=np.einsum("eq,qa->ea", self.wt, self.Np).ravel(),
                                    minlength=mesh.n_vertices)
        self.f_unit[: self.n_u] = line_and_laplace_loads_plane(mesh, contact_angle, drop_radius,
                                                               laplace_pressure=laplace_pressure)
        self.surface_terms = surface_energy_terms_plane
