"""The two kinematics of the FEM: axisymmetric and plane strain, passed to the one assembler.

A kinematics supplies what differs between the geometries; the assembler (``softridge.fem.assembly``),
the bulk density (``softridge.fem.forms``) and the element (``softridge.fem.element``) are shared.

Axisymmetric (:data:`AXISYMMETRIC`), the physical problem (PHYSICS.md, "The full nonlinear problem"):
coordinates (r', z') in [0, L] x [0, h], hoop strain w = u_r / r', measure dV' = 2 pi r' dr' dz', the
surface energy gamma_s times the current area 2 pi Int r |dx| of the top surface, the ring force
gamma_l (sin(alpha) e_z - cos(alpha) e_r) per unit length on the contact line r' = rho (2 pi rho times it
on the tip node) and the Laplace pressure 2 gamma_l sin(alpha) / rho pushing down on r' < rho.

Plane strain (:data:`PLANE_STRAIN`), the local model of a straight contact line (rho >> h, rho >> l_s):
coordinates (x', z') with x' = r' - rho, per unit length of contact line.  The out-of-plane direction keeps
its prestretch and is not displaced, F_yy = lam, so the bulk density is the axisymmetric one with w = 0,
measure dV' = dx' dz'; the surface energy is gamma_s times the current length of the top line; the line
force gamma_l (sin(alpha) e_z - cos(alpha) e_x) on the tip node and the Laplace pressure of the real drop,
2 gamma_l sin(alpha) / rho, on x' < 0.  The mesh is the axisymmetric one with the tip at r' = L1: its AXIS
end is the clamped x' = -L1 end.

All drop loads are dead loads on the prestretched surface, integrated exactly with the P2 edge shapes.
"""

from __future__ import annotations

import math

import numpy as np

from .element import LINE_QUAD, line_p2_shape

__all__ = ["Kinematics", "AXISYMMETRIC", "PLANE_STRAIN", "KINEMATICS", "kinematics"]


def _edge_tangents(Xe, Ue):
    """dx/dt (n_edges, nq, 2) of P2 edges at the line quadrature points, and its length.

    The prestretched positions ``Xe`` and displacements ``Ue`` (n_edges, 3, 2) are kept apart so that the
    tangent dN.X + dN.U of nm-sized edges near the tip is not computed from differences of the mm-sized
    current coordinates (round-off floor ~1e-10 otherwise).
    """
    _, dN = line_p2_shape(LINE_QUAD[0])
    a = np.einsum("qa,eai->eqi", dN, Xe) + np.einsum("qa,eai->eqi", dN, Ue)
    s = np.sqrt((a**2).sum(-1))
    if np.any(s <= 0.0):
        raise FloatingPointError("degenerate surface edge")
    return a, s


class Kinematics:
    """Interface of a geometry (see the module docstring); the two instances are :data:`AXISYMMETRIC` and
    :data:`PLANE_STRAIN`.

    Attributes
    ----------
    name : str
        "axi" or "plane".
    axisymmetric : bool
        Whether the hoop strain u_r / r' enters (read by the compiled bulk loop).
    """

    name = ""
    axisymmetric = False

    def measure(self, r):
        """Volume (and surface) measure factor at prestretched radius ``r``: dV' = factor dr' dz'."""
        raise NotImplementedError

    def hoop_strain(self, ur, r):
        """w at points of prestretched radius ``r`` with radial displacement ``ur``."""
        raise NotImplementedError

    def hoop_row(self, N, r):
        """Row of the strain-displacement matrix for w: dw/du_r(node a) at the points, (..., n_nodes)."""
        raise NotImplementedError

    def contact_line_length(self, mesh) -> float:
        """Length of the contact line the nodal tip forces are spread over (m; plane: 1, per unit length)."""
        raise NotImplementedError

    def surface_energy_terms(self, Xe, Ue, gamma_s, *, hessian=True):
        """Surface energy of P2 top edges in the current configuration and its derivatives.

        Parameters
        ----------
        Xe, Ue : ndarray (n_edges, 3, 2)
            Prestretched positions and displacements (r, z) of the edge nodes (left, right, mid).
        gamma_s : float
            Solid surface energy per current area, N/m.

        Returns
        -------
        E (n_edges,), g (n_edges, 3, 2) = dE/dx, and if ``hessian`` K (n_edges, 6, 6) (node-major dofs),
        else None.
        """
        raise NotImplementedError

    def dead_loads(self, mesh, contact_angle, drop_radius, *, laplace_pressure=True) -> np.ndarray:
        """Dead-load vector per unit gamma_l on the displacement dofs (node-major, 2 per node): the ring
        (line) force on the tip node and the Laplace pressure 2 sin(alpha) / ``drop_radius`` on the wet
        edges."""
        raise NotImplementedError

    def __repr__(self):
        return f"<{type(self).__name__} kinematics {self.name!r}>"


class Axisymmetric(Kinematics):
    """Axisymmetric kinematics: hoop strain u_r / r', measure 2 pi r'."""

    name = "axi"
    axisymmetric = True

    def measure(self, r):
        return 2.0 * math.pi * r

    def hoop_strain(self, ur, r):
        return ur / r

    def hoop_row(self, N, r):
        return N / r

    def contact_line_length(self, mesh) -> float:
        return 2.0 * math.pi * mesh.nodes[mesh.tip, 0]

    def surface_energy_terms(self, Xe, Ue, gamma_s, *, hessian=True):
        """2 pi gamma_s Int r |dx| (current area); see :meth:`Kinematics.surface_energy_terms`."""
        t, wq = LINE_QUAD
        N, dN = line_p2_shape(t)
        a, s = _edge_tangents(Xe, Ue)
        xe = Xe + Ue
        r = np.einsum("qa,ea->eq", N, xe[..., 0])
        k = 2.0 * math.pi * gamma_s
        E = k * (wq * r * s).sum(-1)
        ahat = a / s[..., None]
        g = k * (np.einsum("q,eq,qa,i->eai", wq, s, N, np.array([1.0, 0.0]))
                 + np.einsum("q,eq,qa,eqi->eai", wq, r, dN, ahat))
        if not hessian:
            return E, g, None
        ne = len(xe)
        K = np.zeros((ne, 3, 2, 3, 2))
        # d/dx_b of [s N_a e_r + r N'_a ahat]
        # s term: N_a e_r (x) N'_b ahat ; r term: N'_a ahat (x) N_b e_r + r N'_a N'_b (I - ahat ahat)/s
        er_ahat = np.einsum("q,qa,qb,eqj->eabj", wq, N, dN, ahat)  # (ne, 3, 3, 2): i = r component
        K[:, :, 0, :, :] += er_ahat
        K[:, :, :, :, 0] += np.einsum("q,qa,qb,eqi->eaib", wq, dN, N, ahat)
        proj = np.eye(2) - np.einsum("eqi,eqj->eqij", ahat, ahat)
        K += np.einsum("q,eq,qa,qb,eqij->eaibj", wq, r / s, dN, dN, proj)
        return E, g, k * K.reshape(ne, 6, 6)

    def dead_loads(self, mesh, contact_angle, drop_radius, *, laplace_pressure=True) -> np.ndarray:
        """Ring force 2 pi rho (sin(alpha) e_z - cos(alpha) e_r) on the tip node (rho its r') and the Laplace
        pressure 2 sin(alpha) / ``drop_radius`` on r' < rho with the 2 pi r' weight."""
        f = np.zeros(2 * mesh.n_nodes)
        rho = mesh.nodes[mesh.tip, 0]
        sa, ca = math.sin(contact_angle), math.cos(contact_angle)
        f[2 * mesh.tip] += 2 * math.pi * rho * (-ca)
        f[2 * mesh.tip + 1] += 2 * math.pi * rho * sa
        if laplace_pressure:
            t, wq = LINE_QUAD
            N, dN = line_p2_shape(t)
            wet = mesh.top_edges[: mesh.tip_edge]
            X = mesh.nodes[wet][..., 0]  # r' of (left, right, mid)
            rq = X @ N.T
            jac = X @ dN.T
            nodal = np.einsum("q,eq,eq,qa->ea", wq, rq, jac, N) * 2 * math.pi * (2 * sa / drop_radius)
            np.add.at(f, 2 * wet + 1, -nodal)
        return f


class PlaneStrain(Kinematics):
    """Plane-strain kinematics with F_yy = lam: no hoop strain, measure 1 (per unit length)."""

    name = "plane"
    axisymmetric = False

    def measure(self, r):
        return np.ones_like(r)

    def hoop_strain(self, ur, r):
        return np.zeros(np.broadcast(ur, r).shape)

    def hoop_row(self, N, r):
        return np.zeros(np.broadcast(N, r).shape)

    def contact_line_length(self, mesh) -> float:
        return 1.0

    def surface_energy_terms(self, Xe, Ue, gamma_s, *, hessian=True):
        """gamma_s Int |dx| (current length); see :meth:`Kinematics.surface_energy_terms`."""
        t, wq = LINE_QUAD
        _, dN = line_p2_shape(t)
        a, s = _edge_tangents(Xe, Ue)
        E = gamma_s * (wq * s).sum(-1)
        ahat = a / s[..., None]
        g = gamma_s * np.einsum("q,qa,eqi->eai", wq, dN, ahat)
        if not hessian:
            return E, g, None
        proj = np.eye(2) - np.einsum("eqi,eqj->eqij", ahat, ahat)
        K = gamma_s * np.einsum("q,eq,qa,qb,eqij->eaibj", wq, 1.0 / s, dN, dN, proj)
        return E, g, K.reshape(len(Xe), 6, 6)

    def dead_loads(self, mesh, contact_angle, drop_radius, *, laplace_pressure=True) -> np.ndarray:
        """Line force (sin(alpha) e_z - cos(alpha) e_x) on the tip node and the Laplace pressure
        2 sin(alpha) / ``drop_radius`` on the wet edges (x' < 0)."""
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


AXISYMMETRIC = Axisymmetric()
PLANE_STRAIN = PlaneStrain()
KINEMATICS = {k.name: k for k in (AXISYMMETRIC, PLANE_STRAIN)}
"""name ("axi", "plane") -> Kinematics."""


def kinematics(geometry) -> Kinematics:
    """The :class:`Kinematics` named ``geometry`` ("axi" or "plane"), or ``geometry`` itself if it is one."""
    if isinstance(geometry, Kinematics):
        return geometry
    try:
        return KINEMATICS[geometry]
    except (KeyError, TypeError):
        raise ValueError(f"geometry must be 'axi' or 'plane', got {geometry!r}") from None
