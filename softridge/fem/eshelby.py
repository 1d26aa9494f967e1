"""Eshelby (J-integral) force on the contact line, eq. (eshelby), by the equivalent domain integral.

What is computed
----------------
The paper's ``f^E = Int_Gamma (W_e I - F^T P) nu dl`` (eq. eshelby) is evaluated in the PRESTRETCHED
coordinates X' = (r', z') that the FEM uses, where the contact line sits at r' = rho and the balances
(BCTL1), (BCTL2) are written.  With A = I + grad' u (so F = A F', F' = diag(lam, lam^-2) constant and
isochoric, dV0 = dV'), the energy density per prestretched volume is the Lagrangian of eq. (1)

    L(A, w, P) = mu/2 (tr F^T F - 3) - P (det F - 1),   w = u_r / r' (hoop: F_tt = lam (1 + w)),

(``forms.bulk_density``; ``-P(J - 1)`` vanishes at convergence but is kept), its first Piola stress
with respect to X' is P' = dL/dA (= P F'^T of the paper's notation, the stress whose divergence vanishes,
div'(P F') = 0), and the Eshelby tensor and its hoop component are

    Sigma = L I - A^T P'  (2 x 2 in (r, z)),     Sigma_tt = L - (1 + w) dL/dw.

Homogeneous material, no body force: div Sigma = 0 in plane strain; in axisymmetry
d_j (r' Sigma_rj) = Sigma_tt and d_j (r' Sigma_zj) = 0 (the hoop term is the cylindrical divergence).

Equivalent domain integral (EDI)
--------------------------------
Take a weight q(X') = 1 near the tip, 0 outside an L-infinity radius R_q (the mesh's rings are L-inf
half-squares; q is piecewise linear with vertex values q = clip((R_q - d)/(R_q - R_in), 0, 1), d the
L-inf distance of the vertex from the tip, R_in = ``inner_fraction`` R_q; see :func:`weight`).  The divergence theorem on the
support D of q, whose boundary is the outer curve (q = 0), the loaded free face z' = h (outward normal
e_z) and a vanishing loop around the tip (q = 1) gives, per unit length of contact line,

    f^E_k = (1/m_tip) [ - Int_D (Sigma_kj d_j q + delta_kr Sigma_tt q / r') dmu
                        + Int_{top, |r'-rho| < R_q} Sigma_kz q dmu_s ],

with dmu = 2 pi r' dr' dz', dmu_s = 2 pi r' dr', m_tip = 2 pi rho (axisymmetric; per unit prestretched
contact-line length), and dmu = dr' dz', dmu_s = dr', m_tip = 1, no hoop term (plane strain).

The free-face term.  The loads on the faces crossing D are the solid surface tension (liquid-like: its
traction is normal to the current surface, t = gamma_s kappa n times area ratios, with kappa including
the hoop curvature) and the Laplace pressure (normal too).  On z' = h, t = P' e_z, and
Sigma n = L e_z - A^T t:

* r component: L n_r = 0 and (A^T t)_r = (dx/dr') . t.  dx/dr' is TANGENT to the current surface, so
  the surface-tension traction (normal) gives 0 exactly; the Laplace pressure, however, is a DEAD load
  t = -p_L e_z per prestretched area on r' < rho (as applied by the FEM), so it gives
  Sigma_rz = p_L d u_z / d r'.  The r face term is therefore Int_{wet} p_L (d u_z/d r') q dmu_s,
  evaluated exactly from the P2 surface interpolant (using the FE stress instead would only add
  discretisation noise to the zero surface-tension part).
* z component: Sigma_zz = L - (dx/dz') . t is not zero (already in the base state Sigma_zz = W_0 =
  mu/2 (2 lam^2 + lam^-4 - 3)); it is integrated with the FE fields of the element under each top edge
  (6 Gauss points per edge).  Without it the "J_z" of a contour grows like R_q W_0 (path dependent).

The ring force is a point (line) load AT the tip: it lies inside every domain and does not enter the
integral (it is on the left of BCTL1/BCTL2).  The singular elements at the tip carry q = 1 (plateau), so
d_j q = 0 there and only the integrable hoop and face terms see them.

Checks: in the base state (u = 0, P = mu/lam^4) every term cancels exactly (Sigma_rr = Sigma_tt and the
face term cancels -Int Sigma_zz d_z q); under refinement and over R_q (path independence) the values
are compared in ``tests/test_fem_post.py`` and ``benchmarks/fem_accuracy_vs_time.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .element import LINE_QUAD, TRI_QUAD, affine_map, line_p2_shape, p1_shape, p2_shape
from .forms import bulk_density
from .geometry import kinematics

__all__ = ["EshelbyForce", "eshelby_force", "result_eshelby_force", "default_radii", "element_fields", "weight"]


@dataclass(frozen=True)
class EshelbyForce:
    """The Eshelby force on the contact line over several EDI domains.

    Attributes
    ----------
    radii : ndarray (n,)
        Outer L-inf radii R_q of the weight q (m).
    values : ndarray (n, 2)
        f^E = (f_r, f_z) per unit length of contact line for each domain, N/m.
    bulk, hoop, face : ndarray (n, 2)
        The three parts of ``values`` (domain term, hoop term, free-face term), N/m.
    geometry : str
        "axi" or "plane".
    """

    radii: np.ndarray
    values: np.ndarray
    bulk: np.ndarray
    hoop: np.ndarray
    face: np.ndarray
    geometry: str

    @property
    def mean(self) -> np.ndarray:
        """Mean over the domains (r, z), N/m."""
        return self.values.mean(axis=0)

    @property
    def spread(self) -> np.ndarray:
        """max - min over the domains (r, z), N/m: the path-independence error."""
        return self.values.max(axis=0) - self.values.min(axis=0)

    def as_dict(self) -> dict:
        return {"radii": self.radii.tolist(), "f_r": self.values[:, 0].tolist(), "f_z": self.values[:, 1].tolist(),
                "mean": self.mean.tolist(), "spread": self.spread.tolist(), "geometry": self.geometry}


def default_radii(mesh, scene=None, n: int = 4) -> np.ndarray:
    """Domain radii: geometric from ~l_s/10 (or R/50) up to 0.8 R, R = min(h, rho) (the domains fit
    between the axis, the base and the contact line), ``n`` of them (m)."""
    h = min(mesh.thickness, mesh.drop_radius)
    lo = h / 50.0
    if scene is not None:
        lo = min(max(scene.elastocapillary_length / 10.0, 20.0 * float(mesh.ring_radii[0])), 0.8 * h / 8)
    return np.geomspace(lo, 0.8 * h, n)


def weight(mesh, radius, inner_fraction=0.5) -> np.ndarray:
    """Nodal values (all P2 nodes) of the EDI weight q: piecewise linear (P1) over the triangles.

    At the vertices q = clip((R - d)/((1 - inner_fraction) R), 0, 1), d the L-inf distance from the tip;
    each mid-edge node takes the mean of its two vertices, so the P2 interpolant of q is the P1 one (and
    moving the nodes by eps q keeps straight-sided elements straight, as the core's geometry assumes).
    """
    tip = mesh.nodes[mesh.tip]
    nv = mesh.n_vertices
    d = np.max(np.abs(mesh.nodes[:nv] - tip), axis=1)
    q = np.empty(mesh.n_nodes)
    q[:nv] = np.clip((radius - d) / ((1.0 - inner_fraction) * radius), 0.0, 1.0)
    t = mesh.triangles
    for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        q[t[:, 3 + k]] = 0.5 * (q[t[:, i]] + q[t[:, j]])
    return q


def _kin(plane):
    return kinematics("plane" if plane else "axi")


def element_fields(mesh, u, p, elems, xi, mu, lam, *, plane=False, hessian=False):
    """Fields at reference points ``xi`` (nq, 2) of the triangles ``elems``.

    Returns a dict with ``N`` (nq, 6), ``dNdx`` (ne, nq, 6, 2), ``X`` (ne, nq, 2) prestretched points,
    ``A`` (ne, nq, 2, 2), ``w``, ``P``, ``det`` (ne,) twice the triangle area, and the density dict ``d``
    of :func:`forms.bulk_density` (``W``, ``dW``...).  ``plane``: w = 0 (F_33 = lam).
    """
    kin = _kin(plane)
    tri = mesh.triangles[elems]
    N, dN = p2_shape(xi)
    emap = affine_map(mesh.nodes[tri])
    dNdx = emap.gradients(dN)
    Ue = u[tri]
    A = np.einsum("eai,eqaj->eqij", Ue, dNdx) + np.eye(2)
    X = emap.points(N)
    w = kin.hoop_strain(np.einsum("qa,ea->eq", N, Ue[..., 0]), X[..., 0])
    P = p[tri[:, :3]] @ p1_shape(xi).T
    d = bulk_density(A, w, P, mu, lam, hessian=hessian)
    return {"N": N, "dNdx": dNdx, "X": X, "A": A, "w": w, "P": P, "det": emap.det, "d": d, "tri": tri}


def _eshelby_tensor(f):
    """Sigma (ne, nq, 2, 2) and Sigma_tt (ne, nq) from element fields."""
    d, A = f["d"], f["A"]
    L = d["W"]
    Pp = d["dW"][..., :4].reshape(A.shape)  # P'_ij = dL/dA_ij
    S = L[..., None, None] * np.eye(2) - np.einsum("...ik,...ij->...kj", A, Pp)
    Stt = L - (1.0 + f["w"]) * d["dW"][..., 4]
    return S, Stt


def _top_edge_elements(mesh, edges):
    """For top edges (indices into mesh.top_edges): (triangle index, local edge 0..2) holding them."""
    mids = mesh.top_edges[edges, 2]
    loc = np.full(mesh.n_nodes, -1, dtype=np.int64)
    elem = np.full(mesh.n_nodes, -1, dtype=np.int64)
    for k in range(3):
        m = mesh.triangles[:, 3 + k]
        loc[m[np.isin(m, mids)]] = k
        elem[m[np.isin(m, mids)]] = np.nonzero(np.isin(m, mids))[0]
    e, k = elem[mids], loc[mids]
    if np.any(e < 0):
        raise RuntimeError("a top edge has no element")
    return e, k


def _edge_xi(k, t01):
    """Reference points on local edge k (0: v0->v1, 1: v1->v2, 2: v2->v0) at parameters t01 in [0, 1]."""
    if k == 0:
        return np.stack([t01, 0 * t01], axis=1)
    if k == 1:
        return np.stack([1 - t01, t01], axis=1)
    return np.stack([0 * t01, 1 - t01], axis=1)


def eshelby_force(mesh, u, p, mu, lam, radii, *, plane=False, inner_fraction=0.5,
                  laplace_pressure=0.0) -> EshelbyForce:
    """Eshelby force f^E (eq. eshelby) on the contact line by the EDI over each radius in ``radii``.

    Parameters
    ----------
    mesh : softridge.fem.mesh.Mesh
    u : ndarray (n_nodes, 2)
        Displacement from the prestretched state, m.
    p : ndarray (n_vertices,)
        Pressure, Pa.
    mu, lam : float
        Shear modulus (Pa), prestretch.
    radii : sequence of float
        Outer L-inf radii R_q (m), each < min(h, rho, L - rho).
    plane : bool
        Plane-strain model (per unit length, no hoop term) instead of axisymmetric.
    inner_fraction : float
        R_in / R_q of the plateau q = 1.
    laplace_pressure : float
        The dead Laplace pressure p_L on r' < rho (Pa; 0 if not applied): enters the r face term.

    Returns
    -------
    EshelbyForce
    """
    radii = np.atleast_1d(np.asarray(radii, dtype=float))
    lim = min(mesh.thickness, mesh.drop_radius, mesh.length - mesh.drop_radius)
    if np.any(~np.isfinite(radii)) or np.any(radii <= 0) or np.any(radii > lim):
        raise ValueError(f"radii must be in (0, {lim:.3g}] m, got {radii.tolist()!r}")
    if not 0.0 <= inner_fraction < 1.0:
        raise ValueError(f"inner_fraction must be in [0, 1), got {inner_fraction!r}")
    m_tip = _kin(plane).contact_line_length(mesh)
    xi, wq = TRI_QUAD
    tg, wg = LINE_QUAD
    t01, w01 = 0.5 * (tg + 1.0), 0.5 * wg
    rows = {"bulk": [], "hoop": [], "face": []}
    for R in radii:
        qn = weight(mesh, R, inner_fraction)
        elems = np.nonzero(np.any(qn[mesh.triangles] > 0.0, axis=1))[0]
        f = element_fields(mesh, u, p, elems, xi, mu, lam, plane=plane)
        S, Stt = _eshelby_tensor(f)
        Qe = qn[f["tri"]]
        qv = Qe @ f["N"].T
        dq = np.einsum("ea,eqaj->eqj", Qe, f["dNdx"])
        meas = wq[None, :] * f["det"][:, None] * _kin(plane).measure(f["X"][..., 0])
        bulk = -np.einsum("eq,eqkj,eqj->k", meas, S, dq)
        hoop = np.zeros(2)
        if not plane:
            hoop[0] = -np.sum(meas * Stt * qv / f["X"][..., 0])
        # free-face term (z component only, see the module docstring)
        te = mesh.top_edges
        nodes_q = qn[te]
        edges = np.nonzero(np.any(nodes_q > 0.0, axis=1))[0]
        face = np.zeros(2)
        el, loc = _top_edge_elements(mesh, edges)
        for k in range(3):
            sel = loc == k
            if not np.any(sel):
                continue
            fe = element_fields(mesh, u, p, el[sel], _edge_xi(k, t01), mu, lam, plane=plane)
            Sf, _ = _eshelby_tensor(fe)
            qf = qn[fe["tri"]] @ fe["N"].T
            X0 = mesh.nodes[te[edges[sel], 0]]
            X1 = mesh.nodes[te[edges[sel], 1]]
            length = np.linalg.norm(X1 - X0, axis=1)
            ms = w01[None, :] * length[:, None] * _kin(plane).measure(fe["X"][..., 0])
            face[1] += np.sum(ms * Sf[..., 1, 1] * qf)
        if laplace_pressure:
            wet = edges[edges < mesh.tip_edge]
            if len(wet):
                Nl, dNl = line_p2_shape(tg)
                Xw = mesh.nodes[te[wet]][..., 0]  # r' of (left, right, mid)
                uz = u[te[wet], 1]
                jac = Xw @ dNl.T  # dr'/dt
                duz = (uz @ dNl.T) / jac
                qw = qn[te[wet]] @ Nl.T
                rr = Xw @ Nl.T
                ms = wg[None, :] * jac * _kin(plane).measure(rr)
                face[0] += laplace_pressure * np.sum(ms * duz * qw)
        rows["bulk"].append(bulk / m_tip)
        rows["hoop"].append(hoop / m_tip)
        rows["face"].append(face / m_tip)
    bulk, hoop, face = (np.array(rows[k]) for k in ("bulk", "hoop", "face"))
    return EshelbyForce(radii=radii, values=bulk + hoop + face, bulk=bulk, hoop=hoop, face=face,
                        geometry="plane" if plane else "axi")


def result_eshelby_force(result, radii=None, **kw) -> EshelbyForce:
    """:func:`eshelby_force` of a :class:`softridge.fem.FemResult` (default radii: :func:`default_radii`)."""
    scene = result.scene
    plane = getattr(result.options, "geometry", "axi") == "plane"
    if radii is None:
        radii = default_radii(result.mesh, scene)
    pl = 0.0
    if getattr(result.options, "laplace_pressure", True):
        pl = 2.0 * scene.gamma_l * math.sin(scene.contact_angle) / scene.drop_radius
    return eshelby_force(result.mesh, result.u, result.p, scene.shear_modulus, scene.stretch, radii, plane=plane,
                         laplace_pressure=pl, **kw)
