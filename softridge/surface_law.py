"""Surface laws of the solid: a Shuttleworth (strain-dependent) surface energy, its surface stress, and the
incremental theory with it (numpy only, light at import).

The law
-------
Each solid surface (solid-vapour outside the drop, gamma_SV = ``Scene.gamma_s``; solid-liquid under it,
gamma_SL = ``Scene.gamma_sl``) has an energy per **current** area

    gamma(J) = gamma0 f(J),        f(1) = 1,

with J the surface area stretch from the **unstretched** state (the prestretched flat surface has
J = lam^2) and gamma0 the energy of the unstretched surface.  The energy per unstretched area is
Phi(J) = gamma0 J f(J), so the (isotropic) surface stress and its stretch derivative are

    Upsilon(J) = dPhi/dJ = gamma0 (f + J f'),     dUpsilon/dJ = gamma0 (2 f' + J f'').

The linear Shuttleworth law of ``Scene.shuttleworth`` = k1 >= 0 (:class:`LinearShuttleworth`) is
f = 1 + k1 (J - 1), Upsilon = gamma0 (1 + k1 (2 J - 1)), dUpsilon/dJ = 2 k1 gamma0.  k1 = 0 is the
paper's liquid-like solid (Upsilon = gamma = gamma0 at every stretch).  Other laws: any object with a
method ``factors(J) -> (f, f', f'')`` (arrays of J's shape) and ``f(1) = 1``, passed as
``Scene.shuttleworth`` in place of k1 (the hook; :class:`SurfaceLaw` is the interface).  Young's law
gamma_SV - gamma_SL = gamma_l cos(alpha) is imposed on the gamma0 of the two surfaces.

Where the surface stress enters
-------------------------------
* FEM (``softridge.fem.geometry``, ``softridge.fem.surface``): the surface energy Int gamma(J) dA, J
  computed at every quadrature point of the surface edges; its gradient is Int Upsilon(J) d(dA) and its
  tangent adds dUpsilon/dJ (dJ)^2.  The tip balances use the stresses Upsilon-+ at the tip.
* Neumann's triangle (``softridge.nonlinear_approx.neumann_angle``): the three tensions are the liquid's
  gamma_l and the two solid surface stresses at the prestretched state, Upsilon(lam^2).
* The incremental theory, below.

The incremental theory with a surface law (derivation)
------------------------------------------------------
Linearise about the prestretched flat state (prestretched coordinates x', z', surface z' = h, plane
wave e^{i k x'}; the axisymmetric problem is the same with J0 for the normal and J1 for the radial
components of the Hankel transform).  The surface stress of the base state is uniform,
Upsilon0 = Upsilon(lam^2), and an increment (u_x, zeta) of the surface changes the area stretch by
dJ = lam^2 d u_x / dx' (first order; the normal displacement changes the area only at second order), so
the surface stress becomes Upsilon0 + E_s du_x/dx' with the surface-elastic modulus
E_s = lam^2 dUpsilon/dJ(lam^2) (= 2 k1 gamma0 lam^2 for the linear law).  The surface membrane with
stress Upsilon (isotropic) pushes on the bulk with the traction

    normal:      -Upsilon0 zeta''     ->   -Upsilon0 k^2 zeta_hat            (Laplace term)
    tangential:  d(E_s du_x/dx')/dx'  ->   -E_s k^2 u_x_hat.

(The base-state Upsilon0 has no first-order tangential part because the base surface is flat.)  Write
the bulk compliance of the prestretched layer (surface displacements per unit surface traction) as the
2 x 2 matrix of the incremental elastic problem (``softridge._hankel.surface``; tau = i T, u_x = i v
for the symmetric mode):

    mu k zeta = phi_n q + phi_t T,      mu k v = d_n q + d_t T,
    phi_n = 1/(2 g(hk, lam)),  phi_t = chi(hk, lam) phi_n  (``softridge._hankel.coupling``),
    d_n = phi_t (reciprocity: the incremental problem derives from an energy; checked numerically).

With q_total = q - Upsilon0 k^2 zeta and T_total = -E_s k^2 v, eliminating v gives

    zeta = q / (k (2 mu g_eff + k Upsilon0)),   1/(2 g_eff) = phi_n - phi_t d_n e / (1 + d_t e),  e = E_s k/mu,

i.e. eq. (solution) with gamma_s -> Upsilon0 and g -> g_eff (the same for the Hankel transform of the
axisymmetric problem: zeta ~ J0(kr), u_r ~ J1(kr), div u_r ~ k J0).  Limits that reduce it to today's kernel
1/(2 mu g + s gamma_s): k1 -> 0 (Upsilon0 -> gamma0 and E_s -> 0, so g_eff -> g); and, for any k1, a
vanishing coupling chi = 0 (the incompressible half-space at lam = 1, Cerruti), where only gamma_s ->
Upsilon0 remains.  Elsewhere the surface elasticity stiffens the layer (g_eff > g): on the paper's scene
with k1 = 0.5 leaving it out overestimates the small-load ridge by 1.2 % of the peak at lam = 1 and 9 % at
lam = 1.5 (finite thickness and prestretch couple), while with it the FEM at small load agrees within
0.011 % and 0.055 % (refinement 2; tests/test_surface_law.py).

Implementation: :func:`incremental_scene` (gamma_s -> Upsilon0) for the package's quadrature of
eq. (solution), plus :func:`softridge._hankel.surface.surface_elastic_correction` for the part due to
g_eff - g, which ``softridge.incremental.profile`` and ``ridge_height`` add when E_s != 0.

gamma_SL != gamma_SV (alpha != pi/2): the base state then has a step of surface stress at r' = rho, so
the increment couples different Hankel modes (the kernel is not diagonal); it is not solved here: the
incremental profile keeps gamma_SV on both sides and only the FEM resolves the two surfaces.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["SurfaceLaw", "LinearShuttleworth", "law_of", "surface_stress", "base_surface_stress",
           "surface_modulus", "young_gamma_sl", "incremental_scene", "NEGLECTED_INCREMENTAL"]

NEGLECTED_INCREMENTAL = (
    "accuracy of the surface-elastic part: the E_s correction of a surface law is summed by a plain "
    "quadrature (~1e-6 of the peak, not in the error estimate; softridge._hankel.surface)",)


class SurfaceLaw:
    """Interface of a surface law gamma(J) = gamma0 f(J) (module docstring): subclass and define
    :meth:`factors`.  Instances must be hashable (scenes are cache keys)."""

    #: True only for the constant law (f = 1): lets the FEM keep the constant-gamma forms.
    constant = False

    def factors(self, J):
        """(f, f', f'') at area stretches ``J`` (arrays of J's shape), f(1) = 1."""
        raise NotImplementedError

    def stress_factor(self, J):
        """Upsilon / gamma0 = f + J f' at ``J``."""
        f, df, _ = self.factors(np.asarray(J, dtype=float))
        return f + np.asarray(J) * df

    def stress_slope(self, J):
        """(dUpsilon/dJ) / gamma0 = 2 f' + J f''."""
        _, df, d2f = self.factors(np.asarray(J, dtype=float))
        return 2.0 * df + np.asarray(J) * d2f


class LinearShuttleworth(SurfaceLaw):
    """gamma(J) = gamma0 (1 + k1 (J - 1)), Upsilon = gamma0 (1 + k1 (2 J - 1)) (``Scene.shuttleworth``).

    Parameters
    ----------
    k1 : float
        Dimensionless Shuttleworth coefficient >= 0 (0: constant gamma).
    """

    def __init__(self, k1: float = 0.0):
        k1 = float(k1)
        if not (math.isfinite(k1) and k1 >= 0.0):
            raise ValueError(f"shuttleworth must be finite and >= 0, got {k1!r}")
        self.k1 = k1
        self.constant = k1 == 0.0

    def factors(self, J):
        J = np.asarray(J, dtype=float)
        return 1.0 + self.k1 * (J - 1.0), np.full_like(J, self.k1), np.zeros_like(J)

    def __eq__(self, other):
        return isinstance(other, LinearShuttleworth) and other.k1 == self.k1

    def __hash__(self):
        return hash(("LinearShuttleworth", self.k1))

    def __repr__(self):
        return f"LinearShuttleworth(k1={self.k1!r})"


def law_of(scene) -> SurfaceLaw:
    """The scene's surface law: ``scene.shuttleworth`` if it is a :class:`SurfaceLaw`, else the linear law
    with k1 = ``scene.shuttleworth``."""
    k1 = getattr(scene, "shuttleworth", 0.0)
    return k1 if isinstance(k1, SurfaceLaw) else LinearShuttleworth(k1)


def surface_stress(scene, J, gamma0=None):
    """Surface stress Upsilon(J) (N/m) of the scene's law; ``gamma0`` default ``scene.gamma_s``."""
    g0 = scene.gamma_s if gamma0 is None else gamma0
    law = law_of(scene)
    return g0 if law.constant else g0 * float(law.stress_factor(J))


def base_surface_stress(scene, gamma0=None) -> float:
    """Upsilon0 = Upsilon(lam^2), the surface stress of the prestretched flat surface, N/m
    (gamma0 (1 + k1 (2 lam^2 - 1)) for the linear law)."""
    return surface_stress(scene, scene.stretch**2, gamma0)


def surface_modulus(scene, gamma0=None) -> float:
    """E_s = lam^2 dUpsilon/dJ(lam^2), N/m: the surface-elastic modulus of the incremental theory
    (2 k1 gamma0 lam^2 for the linear law)."""
    g0 = scene.gamma_s if gamma0 is None else gamma0
    law = law_of(scene)
    return 0.0 if law.constant else g0 * scene.stretch**2 * float(law.stress_slope(scene.stretch**2))


def young_gamma_sl(gamma_sv: float, gamma_l: float, contact_angle: float) -> float:
    """Young's gamma_SL = gamma_SV - gamma_l cos(alpha), N/m (cos alpha within 1e-15 of 0 taken as 0, so
    alpha = pi/2 gives gamma_SL = gamma_SV exactly)."""
    c = math.cos(contact_angle)
    if abs(c) < 1e-15:
        c = 0.0
    return gamma_sv - gamma_l * c


def incremental_scene(scene):
    """The scene the incremental kernel of eq. (solution) sees: gamma_s replaced by the base-state surface
    stress Upsilon0 (normal balance; module docstring), constant law.  ``scene`` itself when k1 = 0."""
    law = law_of(scene)
    if law.constant:
        return scene
    return scene.replace(gamma_s=base_surface_stress(scene), shuttleworth=0.0, gamma_sl=None)
