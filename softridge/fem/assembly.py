"""Assembly of the u-P system into scipy.sparse, for either kinematics (``softridge.fem.geometry``).

One assembler for both geometries: the kinematics supplies the measure, the hoop strain, the surface
energy form and the dead loads; the element (``softridge.fem.element``) and the bulk density
(``softridge.fem.forms``) are shared.  The bulk element loop runs in a compiled kernel
(``softridge.fem._numba_bulk``) or, as the reference, vectorised in numpy.

Unknown vector ``x`` (length ``ndof``): displacement dofs first, node-major (``2*node`` = u_r,
``2*node + 1`` = u_z, m), then one pressure dof per vertex (``2*n_nodes + vertex``, Pa).

The residual is R(x) = f_int(x) - gamma_l * f_unit, where f_int is the gradient of the elastic +
pressure + surface energy (eq. 1) and f_unit the dead-load vector per unit gamma_l.

Tip model ``tip="sliding"`` (default): the surface-energy force on the horizontal dof of the tip node is
removed from the residual (and its row from the tangent, which becomes non-symmetric), and so is the
ring's horizontal component -gamma_l cos(alpha): the contact line transmits no net horizontal force to
the material, because its horizontal balance is configurational (eq. BCTL2: the line slides over the
material; every term of BCTL2 - the ring's -gamma_l cos(alpha), the kink gamma_s (cos theta+ -
cos theta-) and the Eshelby force - belongs to that configurational balance).  A horizontal force on a
single material point would be a point load, log-divergent in the continuum: with nm elements at the
tip it inverts them at a few percent of the load (measured: ``tip="material"`` fails near
gamma_l/2gamma_s = 0.04 on the paper's scene with h_min = 1e-4 l_s; an alpha != pi/2 ring force on a
material node fails at once).  Vertically nothing changes: the ring force acts on the tip node.
``tip="material"``: plain stationarity of eq. (1), kink force and the whole ring force on the tip node.

Tip tie (``tip_tie=True``, sliding tip only): the tip node's horizontal displacement is tied to the
distance-weighted mean of its two surface neighbours' by a stiff penalty (``TIE_STIFFNESS`` gamma_s / h_min
per unit contact-line length; violation ~ 1e-8 h_min).  Without it, the tip node's horizontal position is
held by the elastic stiffness alone (~mu) while the surface terms next to it are ~gamma_s / h_min, 2 l_s /
h_min times stiffer; with prestretch this lets the tip region shear sideways (measured at lam = 1.5,
h_min = 1e-4 l_s: surface stretches 1.54 / 0.12 on the two sides of the tip at gamma_l/2gamma_s = 0.62, then a
stall), which the tie removes.  At lam = 1, gamma_l/2gamma_s = 0.8 the untied model is the robust one (the
tied one stalled near gamma_l/2gamma_s = 0.7 at refinements 1 and 2), so :func:`softridge.fem.solve` starts
untied and ties only on a stall.

The tangent is assembled directly into the CSR matrix of the free dofs (Dirichlet dofs removed), through
a scatter map computed once, in one pass over the element entries (``_numba_bulk.csr_pattern``).
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp

from .element import TRI_QUAD, affine_map, p1_shape, p2_shape
from .forms import bulk_density
from .geometry import kinematics
from .mesh import AXIS, BASE, FAR, Mesh

__all__ = ["Assembler", "TIP_MODELS"]

TIP_MODELS = ("sliding", "material")
TIE_STIFFNESS = 10.0  # tip-tie penalty, in units of gamma_s * (contact-line length) / h_min


def fixed_dofs(mesh: Mesh) -> np.ndarray:
    """Dirichlet mask of the state vector (u_r, u_z per node, then p per vertex): the base clamped, u_r = 0
    on the axis and at the far end."""
    fixed = np.zeros(mesh.n_dofs, dtype=bool)
    base = np.nonzero(mesh.tags & BASE)[0]
    fixed[2 * base] = fixed[2 * base + 1] = True
    fixed[2 * np.nonzero(mesh.tags & (AXIS | FAR))[0]] = True
    return fixed


class Assembler:
    """Residual and consistent tangent of the discrete problem.

    Parameters
    ----------
    mesh : Mesh
    mu, lam, gamma_s, contact_angle : float
        Shear modulus (Pa), prestretch, solid surface energy (N/m), drop contact angle (rad).
    geometry : {"axi", "plane"} or Kinematics
        The kinematics (``softridge.fem.geometry``).  Plane strain: every force is per unit length of
        contact line and the mesh's tip sits at x' = 0.
    drop_radius : float, optional
        rho (m), which sets the Laplace pressure 2 gamma_l sin(alpha) / rho; default the mesh's tip radius
        (axisymmetric), required in plane strain (the scene's rho).
    tip : {"sliding", "material"}
        Tip model, see the module docstring.
    tip_tie : bool
        Tie the sliding tip's horizontal displacement to its surface neighbours (module docstring).
    laplace_pressure : bool
        Apply the Laplace pressure under the drop (True for the physical problem).
    backend : {"numba", "numpy"}
        Bulk element loop: compiled kernel (``_numba_bulk``) or the vectorised numpy reference.
    gamma_sl : float, optional
        Energy gamma0 of the wet surface (r' < rho), N/m; default ``gamma_s`` (which is then that of the dry
        surface r' > rho).
    surface_law : softridge.surface_law.SurfaceLaw, optional
        Law gamma(J) = gamma0 f(J) of both solid surfaces (``softridge.fem.surface``); default constant.
    """

    def __init__(self, mesh: Mesh, mu, lam, gamma_s, contact_angle, *, geometry="axi", drop_radius=None,
                 tip="sliding", tip_tie=False, laplace_pressure=True, backend="numba", gamma_sl=None,
                 surface_law=None):
        if tip not in TIP_MODELS:
            raise ValueError(f"tip must be one of {TIP_MODELS}, got {tip!r}")
        if tip_tie and tip != "sliding":
            raise ValueError("tip_tie applies to the sliding tip only")
        self.kinematics = kin = kinematics(geometry)
        self.geometry = kin.name
        if drop_radius is None:
            if not kin.axisymmetric:
                raise ValueError("drop_radius is required in plane strain (it sets the Laplace pressure)")
            drop_radius = mesh.drop_radius
        self.mesh, self.mu, self.lam, self.gamma_s = mesh, float(mu), float(lam), float(gamma_s)
        self.tip_model = tip
        if backend not in ("numba", "numpy"):
            raise ValueError(f"backend must be 'numba' or 'numpy', got {backend!r}")
        self.backend = backend
        self._Re = self._Ke = None
        nn, nv = mesh.n_nodes, mesh.n_vertices
        self.n_u = 2 * nn
        self.ndof = 2 * nn + nv
        self.p_ref = self.mu / self.lam**4  # base-state pressure P* = mu / lam^4
        tri = mesh.triangles
        ne = len(tri)

        # ---- element geometry (straight-sided triangles: affine map) ----------------------------
        xi, wq = TRI_QUAD
        N, dNr = p2_shape(xi)
        self.N, self.Np = N, p1_shape(xi)
        emap = affine_map(mesh.nodes[tri])
        self.dNdx = emap.gradients(dNr)  # (ne, nq, 6, 2)
        self.rq = emap.points(N)[..., 0]  # r' at quadrature points (> 0)
        self.wt = wq[None, :] * emap.det[:, None] * kin.measure(self.rq)
        if backend == "numpy":  # the B matrices of the vectorised reference (the compiled loop forms its own)
            B = np.zeros((ne, len(wq), 5, 12))
            for i in range(2):
                for j in range(2):
                    B[:, :, 2 * i + j, i::2] = self.dNdx[:, :, :, j]
            B[:, :, 4, 0::2] = kin.hoop_row(N[None, :, :], self.rq[:, :, None])
            self.B = B
            self._Bt = np.ascontiguousarray(B.transpose(0, 1, 3, 2))
        # lumped volume of each pressure node (to normalise the constraint residual)
        self.p_volume = np.bincount(tri[:, :3].ravel(), weights=np.einsum("eq,qa->ea", self.wt, self.Np).ravel(),
                                    minlength=nv)

        # ---- dof maps -------------------------------------------------------------------------
        udofs = (2 * tri[:, :, None] + np.arange(2)).reshape(ne, 12)
        self.edofs = np.concatenate([udofs, 2 * nn + tri[:, :3]], axis=1)  # (ne, 15)
        self.udofs = udofs
        te = mesh.top_edges
        self.sdofs = (2 * te[:, :, None] + np.arange(2)).reshape(len(te), 6)

        fixed = fixed_dofs(mesh)
        self.fixed = fixed
        self.free = np.nonzero(~fixed)[0]
        gidx = -np.ones(self.ndof, dtype=np.int64)
        gidx[self.free] = np.arange(len(self.free))
        self.gidx = gidx
        self.nfree = len(self.free)
        self.tip_rdof = 2 * mesh.tip
        self.tip_tie = bool(tip_tie)
        self._tie_dofs, self._tie_c, self._tie_k = self._tip_tie_terms(mesh, gamma_s, kin) if tip_tie else \
            (np.zeros(0, dtype=np.int64), np.zeros(0), 0.0)

        # ---- sparsity and scatter map -------------------------------------------------------------
        # element dof lists (bulk 15, surface 6, tie), rows and columns in free-dof numbering (-1: dropped)
        td = self._tie_dofs
        ecol = gidx[np.concatenate([self.edofs.ravel(), self.sdofs.ravel(), td])]
        erow = ecol.copy()
        if tip == "sliding":  # surface entries in the tip's horizontal row are dropped for the sliding tip
            s0 = self.edofs.size
            erow[s0: s0 + self.sdofs.size][self.sdofs.ravel() == self.tip_rdof] = -1
        widths = np.repeat([15, 6, len(td)], [ne, len(te), 1 if len(td) else 0])
        eptr = np.concatenate([[0], np.cumsum(widths)]).astype(np.int64)
        from ._numba_bulk import csr_pattern

        indptr, indices, self._slots = csr_pattern(eptr, erow, ecol, self.nfree)
        # slot in the CSR data array of every element entry (bulk 15 x 15, surface 6 x 6, tie), -1 if dropped
        self._n_bulk_entries = ne * 225
        self._indices = indices.astype(np.int32)
        self._indptr = indptr.astype(np.int32)
        self._nnz = len(indices)

        self.f_unit = np.zeros(self.ndof)
        self.f_unit[: self.n_u] = kin.dead_loads(mesh, contact_angle, drop_radius, laplace_pressure=laplace_pressure)
        # horizontal ring force per unit gamma_l (N per N/m); withheld from the material for the sliding tip
        self.ring_r_unit = float(self.f_unit[self.tip_rdof])
        if tip == "sliding":
            self.f_unit[self.tip_rdof] = 0.0
        self.timings = {"assembly": 0.0, "n_assembly": 0}
        self.surface_terms = kin.surface_energy_terms  # (Xe, Ue, gamma_s, hessian) -> E, g, K
        self._gamma_surf = self.gamma_s
        self.gamma_sl = self.gamma_s if gamma_sl is None else float(gamma_sl)
        self.surface_law = surface_law
        if (surface_law is not None and not surface_law.constant) or self.gamma_sl != self.gamma_s:
            from ..surface_law import LinearShuttleworth
            from .surface import surface_law_terms

            law = surface_law if surface_law is not None else LinearShuttleworth(0.0)
            self._gamma_surf = np.where(np.arange(len(te)) < mesh.tip_edge, self.gamma_sl, self.gamma_s)

            def terms(Xe, Ue, gamma0, *, hessian=True):
                return surface_law_terms(Xe, Ue, gamma0, law, self.lam, kin.axisymmetric, hessian=hessian)

            self.surface_terms = terms

    @staticmethod
    def _tip_tie_terms(mesh, gamma_s, kin):
        """Dofs (tip, left, right u_r), weights c (c . u = tie violation) and penalty stiffness (N/m; plane:
        per unit length)."""
        te = mesh.top_edges
        t, a, b = mesh.tip, te[mesh.tip_edge - 1, 0], te[mesh.tip_edge, 1]
        da, db = (abs(mesh.nodes[n, 0] - mesh.nodes[t, 0]) for n in (a, b))
        c = np.array([1.0, -db / (da + db), -da / (da + db)])
        m_tip = kin.contact_line_length(mesh)
        return 2 * np.array([t, a, b]), c, TIE_STIFFNESS * gamma_s * m_tip / min(da, db)

    # ---------------------------------------------------------------------------------------------
    def base_state(self) -> np.ndarray:
        """u = 0, P = mu / lam^4: the prestretched equilibrium without the drop."""
        x = np.zeros(self.ndof)
        x[self.n_u:] = self.p_ref
        return x

    def _fields(self, x):
        u = x[: self.n_u].reshape(-1, 2)
        Ue = u[self.mesh.triangles]  # (ne, 6, 2)
        Pe = x[self.n_u:][self.mesh.triangles[:, :3]]
        G = np.einsum("eai,eqaj->eqij", Ue, self.dNdx)
        A = G + np.eye(2)
        w = self.kinematics.hoop_strain(np.einsum("qa,ea->eq", self.N, Ue[..., 0]), self.rq)
        P = Pe @ self.Np.T
        return u, A, w, P

    def admissible(self, x) -> bool:
        """det A > 0 and 1 + w > 0 (hence det F > 0) at every quadrature point."""
        return self.margin(x) > 0.0

    def margin(self, x) -> float:
        """Admissibility margin min(det A, 1 + w) over all quadrature points (> 0: every det F > 0)."""
        _, A, w, _ = self._fields(x)
        detA = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
        return float(min(detA.min(), (1.0 + w).min()))

    def energy(self, x, load) -> float:
        """Value of the functional of eq. (1) at x, with the drop loads scaled by ``load`` = gamma_l."""
        u, A, w, P = self._fields(x)
        d = bulk_density(A, w, P, self.mu, self.lam, hessian=False)
        te = self.mesh.top_edges
        Es, _, _ = self.surface_terms(self.mesh.nodes[te], u[te], self._gamma_surf, hessian=False)
        return float((self.wt * d["W"]).sum() + Es.sum() - load * self.f_unit @ x)

    def evaluate(self, x, load, *, tangent=True):
        """Residual (full length ``ndof``) and, if ``tangent``, the free-dof tangent (CSR).

        Returns ``R, K, parts`` with ``parts`` = dict of ``f_int`` (full internal-force vector, bulk +
        surface, before the sliding-tip correction), ``f_surf_tip`` (surface force on the tip node,
        (r, z), N) and ``margin`` (:meth:`margin`: the state is admissible iff > 0; R and K are then
        those of the formulas, physically meaningless).
        """
        t0 = time.perf_counter()
        if self.backend == "numba":
            u = x[: self.n_u].reshape(-1, 2)
            Re, Ke, margin = self._bulk_numba(x, tangent)
            R = np.bincount(self.edofs.ravel(), weights=Re.ravel(), minlength=self.ndof)
            d = None
        else:
            u, A, w, P = self._fields(x)
            detA = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
            margin = float(min(detA.min(), (1.0 + w).min()))
            d = bulk_density(A, w, P, self.mu, self.lam, hessian=tangent)
            wt = self.wt
            Ru = np.matmul((d["dW"] * wt[..., None])[:, :, None, :], self.B)[:, :, 0, :].sum(axis=1)
            Rp = np.einsum("eq,eq,qa->ea", wt, d["c"], self.Np)
            R = np.bincount(self.edofs.ravel(), weights=np.concatenate([Ru, Rp], axis=1).ravel(),
                            minlength=self.ndof)
        te = self.mesh.top_edges
        _, gs, Ks = self.surface_terms(self.mesh.nodes[te], u[te], self._gamma_surf, hessian=tangent)
        Rs = np.bincount(self.sdofs.ravel(), weights=gs.reshape(-1), minlength=self.n_u)
        f_surf_tip = Rs[2 * self.mesh.tip: 2 * self.mesh.tip + 2].copy()
        R[: self.n_u] += Rs
        f_int = R.copy()
        if self.tip_model == "sliding":
            R[self.tip_rdof] -= Rs[self.tip_rdof]
        if self.tip_tie:
            R[self._tie_dofs] += self._tie_k * (self._tie_c @ x[self._tie_dofs]) * self._tie_c
        R -= load * self.f_unit
        K = None
        if tangent:
            if d is not None:
                Bt = self._Bt
                HB = np.matmul(d["H"] * wt[..., None, None], self.B)  # (ne, nq, 5, 12)
                Kuu = np.matmul(Bt, HB).sum(axis=1)  # (ne, 12, 12)
                BhP = np.matmul(Bt, (d["hP"] * wt[..., None])[..., None])[..., 0]  # (ne, nq, 12)
                Kup = np.matmul(BhP.transpose(0, 2, 1), self.Np)  # (ne, 12, 3)
                ne = len(Kuu)
                Ke = np.zeros((ne, 15, 15))
                Ke[:, :12, :12] = Kuu
                Ke[:, :12, 12:] = Kup
                Ke[:, 12:, :12] = Kup.transpose(0, 2, 1)
            data = self._scatter(Ke, Ks)
            K = sp.csr_matrix((data, self._indices, self._indptr), shape=(self.nfree, self.nfree))
        self.timings["assembly"] += time.perf_counter() - t0
        self.timings["n_assembly"] += 1
        return R, K, {"f_int": f_int, "f_surf_tip": f_surf_tip, "margin": margin}

    def _scatter(self, Ke, Ks):
        """CSR data of the free-dof tangent from the element tangents (fixed pattern, slots from __init__)."""
        nb = self._n_bulk_entries
        rest = np.concatenate([Ks.ravel(), self._tie_k * np.outer(self._tie_c, self._tie_c).ravel()])
        if self.backend == "numba":
            from ._numba_bulk import scatter_add

            data = np.zeros(self._nnz)
            scatter_add(data, self._slots[:nb], Ke.reshape(-1))
            scatter_add(data, self._slots[nb:], rest)
            return data
        vals = np.concatenate([Ke.ravel(), rest])
        keep = self._slots >= 0
        return np.bincount(self._slots[keep], weights=vals[keep], minlength=self._nnz)

    def _bulk_numba(self, x, tangent):
        from ._numba_bulk import bulk_element_loop

        tri = self.mesh.triangles
        Ue = np.ascontiguousarray(x[: self.n_u].reshape(-1, 2)[tri])
        Pe = np.ascontiguousarray(x[self.n_u:][tri[:, :3]])
        ne = len(tri)
        if self._Re is None:
            self._Re = np.empty((ne, 15))
            self._Ke = np.empty((ne, 15, 15))
        margin = bulk_element_loop(Ue, Pe, self.dNdx, self.N, self.Np, self.rq, self.wt, self.mu, self.lam,
                                   self.kinematics.axisymmetric, tangent, self._Re, self._Ke)
        return self._Re, self._Ke, float(margin)
