"""Post-processing of a FEM state: the free surface, angles at the tip, height, forces.

All functions take the mesh and the nodal displacement array ``u`` (n_nodes, 2) (prestretched
coordinates, m) and work on the P2 interpolant of the deformed free surface.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from .element import TRI_QUAD, affine_map, line_p2_shape, p1_shape, p2_shape
from .mesh import BASE, Mesh

__all__ = ["surface", "tip_face_angles", "angle_at", "height", "kink_force", "vertical_force_balance",
           "quadrature_fields"]


def surface(mesh: Mesh, u):
    """Free-surface nodes sorted by r': (r', zeta, current r, current z)."""
    idx = mesh.top_nodes
    X = mesh.nodes[idx]
    return X[:, 0].copy(), u[idx, 1].copy(), X[:, 0] + u[idx, 0], X[:, 1] + u[idx, 1]


def _edge_points(mesh, u, e):
    """Current positions (3, 2) of top edge ``e`` nodes (left, right, mid)."""
    nodes = mesh.top_edges[e]
    return mesh.nodes[nodes] + u[nodes]


def _eval_edge(xe, t):
    N, dN = line_p2_shape(np.atleast_1d(np.asarray(t, dtype=float)))
    return N @ xe, dN @ xe


def tip_face_angles(mesh: Mesh, u):
    """Face angles (theta_minus, theta_plus) at the tip, rad, from the horizontal, positive when the face
    descends away from the tip, taken from the P2 tangents of the two top edges that meet at the tip
    (current configuration).  The opening angle is pi - theta_minus - theta_plus (opening angle of the
    paper, below eq. solution)."""
    xl = _edge_points(mesh, u, mesh.tip_edge - 1)  # tip is its right end (t = +1)
    xr = _edge_points(mesh, u, mesh.tip_edge)  # tip is its left end (t = -1)
    _, dl = _eval_edge(xl, 1.0)
    _, dr = _eval_edge(xr, -1.0)
    tm = -dl[0]  # pointing from the tip toward r' < rho
    tp = dr[0]
    theta_minus = math.atan2(-tm[1], -tm[0])
    theta_plus = math.atan2(-tp[1], tp[0])
    return theta_minus, theta_plus


def _side_point(mesh, u, delta, side):
    """Point of the deformed surface at Euclidean distance ``delta`` from the deformed tip on one side."""
    tipx = mesh.nodes[mesh.tip] + u[mesh.tip]
    if side < 0:
        edges = range(mesh.tip_edge - 1, -1, -1)
        t_from, t_to = 1.0, -1.0
    else:
        edges = range(mesh.tip_edge, len(mesh.top_edges))
        t_from, t_to = -1.0, 1.0
    for e in edges:
        xe = _edge_points(mesh, u, e)

        def dist(t):
            p, _ = _eval_edge(xe, t)
            return float(np.linalg.norm(p[0] - tipx)) - delta

        d_end = dist(t_to)
        if d_end >= 0.0:
            # first crossing on this edge (sample to bracket the first sign change)
            ts = np.linspace(t_from, t_to, 9)
            ds = [dist(tt) for tt in ts]
            for a, b, da, db in zip(ts[:-1], ts[1:], ds[:-1], ds[1:]):
                if da < 0.0 <= db:
                    tt = brentq(dist, a, b, xtol=1e-14, rtol=1e-14) if db > 0 else b
                    return _eval_edge(xe, tt)[0][0]
    raise ValueError(f"delta must be smaller than the distance from the tip to the domain end, got {delta!r}")


def angle_at(mesh: Mesh, u, delta):
    """Opening angle seen at observation distance ``delta`` (m), rad.

    The angle at the deformed tip between the chords to the two deformed surface points at Euclidean
    distance delta from it, one on each side (current configuration; PHYSICS.md, "The scale at which an
    angle is measured").
    """
    delta = float(delta)
    if not (math.isfinite(delta) and delta > 0):
        raise ValueError(f"delta must be finite and > 0, got {delta!r}")
    tipx = mesh.nodes[mesh.tip] + u[mesh.tip]
    a = _side_point(mesh, u, delta, -1) - tipx
    b = _side_point(mesh, u, delta, +1) - tipx
    c = float(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.acos(max(-1.0, min(1.0, c)))


def height(mesh: Mesh, u):
    """Ridge height: zeta at the tip minus zeta at the far edge r' = L (m)."""
    return float(u[mesh.tip, 1] - u[mesh.top_edges[-1, 1], 1])


def kink_force(mesh: Mesh, u, gamma_s, theta_minus, theta_plus):
    """Kink force gamma_s (cos theta+ - cos theta-) per unit length of contact line (N/m, along +e_r) and
    its total 2 pi r_tip times that (N), r_tip the current contact-line radius: the net horizontal pull
    of the two solid surface tensions on the contact line (the gamma_s terms of eq. BCTL2)."""
    per_length = gamma_s * (math.cos(theta_plus) - math.cos(theta_minus))
    r_tip = mesh.nodes[mesh.tip, 0] + u[mesh.tip, 0]
    return per_length, 2.0 * math.pi * r_tip * per_length


def vertical_force_balance(mesh: Mesh, f_int, applied):
    """Global vertical balance: the base reaction (vertical force of the bonded base on the layer = sum of
    the internal vertical nodal forces on the base nodes, N) and the total applied vertical dead load (N).
    At equilibrium reaction + applied = 0 (the internal forces, bulk and surface, are invariant under a
    rigid vertical translation, so they sum to zero over all nodes)."""
    base = np.nonzero(mesh.tags & BASE)[0]
    reaction = float(f_int[2 * base + 1].sum())
    return reaction, float(applied)


def quadrature_fields(mesh: Mesh, u, p, mu, lam):
    """Kinematics and stresses at the bulk quadrature points (for stresses, J-integrals, plots).

    Uses the same degree-5 rule as the assembly.  With A = I + grad' u and F' = diag(lam, lam^-2, lam):

    Returns
    -------
    dict with
        ``x`` (ne, nq, 2): prestretched coordinates (r', z') of the points, m;
        ``dV`` (ne, nq): quadrature weight times 2 pi r' (the measure dV0 = dV' of eq. 1), m^3;
        ``F`` (ne, nq, 3, 3): total deformation gradient F = (I + grad' u) F' in (r, z, theta);
        ``P`` (ne, nq): pressure (P1 interpolant), Pa;
        ``PK1`` (ne, nq, 3, 3): first Piola-Kirchhoff stress mu F - P F^-T (w.r.t. the unstretched
        reference), Pa; the stress acting on prestretched areas is PK1 F'^T (div' (PK1 F'^T) = 0);
        ``cauchy`` (ne, nq, 3, 3): PK1 F^T / det F, Pa;
        ``We`` (ne, nq): mu/2 (tr F^T F - 3), J/m^3;
        ``J`` (ne, nq): det F.
    """
    xi, wq = TRI_QUAD
    N, dNr = p2_shape(xi)
    Np = p1_shape(xi)
    tri = mesh.triangles
    emap = affine_map(mesh.nodes[tri])
    dNdx = emap.gradients(dNr)
    x = emap.points(N)
    Ue = np.asarray(u)[tri]
    G = np.einsum("eai,eqaj->eqij", Ue, dNdx)
    ur = np.einsum("qa,ea->eq", N, Ue[..., 0])
    ne, nq = x.shape[:2]
    F = np.zeros((ne, nq, 3, 3))
    Fp = np.array([lam, lam**-2])
    F[..., :2, :2] = (np.eye(2) + G) * Fp[None, None, None, :]
    F[..., 2, 2] = lam * (1.0 + ur / x[..., 0])
    P = np.asarray(p)[tri[:, :3]] @ Np.T
    Finv_T = np.linalg.inv(F).transpose(0, 1, 3, 2)
    PK1 = mu * F - P[..., None, None] * Finv_T
    Jd = np.linalg.det(F)
    cauchy = np.einsum("eqij,eqkj->eqik", PK1, F) / Jd[..., None, None]
    We = 0.5 * mu * ((F**2).sum(axis=(-1, -2)) - 3.0)
    dV = wq[None, :] * emap.det[:, None] * 2.0 * math.pi * x[..., 0]
    return {"x": x, "dV": dV, "F": F, "P": P, "PK1": PK1, "cauchy": cauchy, "We": We, "J": Jd}
