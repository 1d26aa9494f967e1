"""Surface elasticity in the incremental theory: the layer's 2 x 2 surface compliance and the correction of
eq. (solution) for a surface law (derivation in :mod:`softridge.surface_law`).

The prestretched layer's surface response to a plane-wave load (tau = i T tangential, q normal), with the
tangential displacement u_x = i v, is (same 4x4 incremental system as :mod:`softridge._hankel.coupling`)

    mu k zeta = phi_n q + phi_t T,      mu k v = d_n q + d_t T,

phi_n = 1/(2 g(hk, lam)), phi_t = chi phi_n, d_n = phi_t (reciprocity, checked numerically), d_t > 0.  The
surface stress Upsilon0 + E_s du_x/dx' adds q_s = -Upsilon0 k^2 zeta and T_s = -E_s k^2 v; eliminating v,

    zeta = q / (k (2 mu g_eff + k Upsilon0)),
    1 / (2 g_eff) = phi_n - phi_t d_n e / (1 + d_t e),     e = E_s k / mu,

so eq. (solution) holds with gamma_s -> Upsilon0 and g -> g_eff (the same in the Hankel transform of the
axisymmetric problem, zeta ~ J0, u_r ~ J1).  E_s = 0 gives g_eff = g, today's kernel.

:func:`surface_elastic_correction` adds the part of zeta due to g_eff - g to the profile computed with
Upsilon0 (``softridge.incremental.profile`` of ``softridge.surface_law.incremental_scene``): with
u = s rho, k(u) = 1/(u + G(u)), G = (2 mu rho / Upsilon0) g, the difference
dk = 1/(u + G_eff) - 1/(u + G) decays like u^-2 (g_eff and g tend to different half-space constants), so
the correction -(gamma_l sin(alpha) rho / Upsilon0) Int_0^inf J0(u x) J2(u) dk(u) du converges absolutely
(integrand ~ u^-3).  It is summed with 8-point Gauss-Legendre panels of a quarter period pi/(2 (1 + x_max)) up to
U_MAX = 3000, and the leading tail beyond it (dk ~ -dG/u^2 times the beat part of Hankel's expansions of
J0(ux) J2(u)) is added in closed form with the cosine integral (measured: U_MAX 3000 against 12000 changes
the profile by < 1e-6 of the peak on the paper's scene, lam = 1.5, k1 = 0.5: 7e-7 on the axis); the
layer terms come from the 4x4 solve for 1e-3 <= hk <= 40/min(1, lam^3) and take their half-space values
beyond (exponentially close); below hk = 1e-3 dk is neglected (both kernels ~ (hk)^3 there).  Accuracy
~1e-6 of the peak (``CORRECTION_RTOL`` = 1e-5 of the height is what ``softridge.incremental.profile`` adds to its
error estimate for a scene with a surface law): a validation tool, not the fast quadrature of the package.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["layer_compliance", "g_effective", "surface_elastic_correction"]

U_MAX = 3000.0
CORRECTION_RTOL = 1e-5
"""Error bound of the correction relative to the ridge height, added to ``profile``'s error estimate: ten times
the largest change measured when U_MAX is quadrupled (7e-7 of the peak; module docstring)."""
_X_THIN = 1e-3


def layer_compliance(x, lam):
    """(phi_n, phi_t, d_n, d_t) of the prestretched layer at x = h k (module docstring), arrays."""
    from .coupling import layer_solution

    xm = np.atleast_1d(np.asarray(x, dtype=float))
    top, dtop, c = layer_solution(xm, float(lam))
    phi_n = np.einsum("nj,nj->n", top, c[:, :, 0])
    phi_t = np.einsum("nj,nj->n", top, c[:, :, 1])
    d_n = np.einsum("nj,nj->n", dtop, c[:, :, 0])
    d_t = np.einsum("nj,nj->n", dtop, c[:, :, 1])
    return phi_n, phi_t, d_n, d_t


def g_effective(x, lam, e):
    """g_eff(x, lam) with the surface-elastic parameter e = E_s k / mu (arrays broadcast), module docstring;
    x clipped to [1e-3, 40/min(1, lam^3)] (see the module docstring)."""
    xa = np.clip(np.asarray(x, dtype=float), _X_THIN, 40.0 / min(1.0, lam**3))
    pn, pt, dn, dt = layer_compliance(xa.ravel(), lam)
    e = np.broadcast_to(np.asarray(e, dtype=float), xa.shape).ravel()
    phi = pn - pt * dn * e / (1.0 + dt * e)
    return (0.5 / phi).reshape(xa.shape), (0.5 / pn).reshape(xa.shape)


def surface_elastic_correction(scene, r, half_space=False):
    """zeta_Es(r') - zeta_0(r') (m): the part of the incremental profile due to the surface elasticity E_s of
    the scene's surface law (module docstring), at prestretched radii ``r`` (m).  Zero for k1 = 0.
    ``half_space``: the half-space kernel whatever the thickness (as ``softridge.incremental.profile``)."""
    from scipy.special import jv, sici

    from ..surface_law import base_surface_stress, surface_modulus

    r = np.atleast_1d(np.asarray(r, dtype=float))
    es = surface_modulus(scene)
    if es == 0.0:
        return np.zeros_like(r)
    ups0 = base_surface_stress(scene)
    mu, lam, rho = scene.shear_modulus, scene.stretch, scene.drop_radius
    h = scene.prestretched_thickness
    x = r / rho
    xmax = max(1.0, float(x.max()))
    n_per = 8
    gx, gw = np.polynomial.legendre.leggauss(n_per)
    width = 0.5 * math.pi / (1.0 + xmax)  # a quarter period of the fastest beat
    edges = np.arange(0.0, U_MAX + width, width)
    a, b = edges[:-1], edges[1:]
    u = (0.5 * (b - a)[:, None] * gx[None, :] + 0.5 * (a + b)[:, None]).ravel()
    w = (0.5 * (b - a)[:, None] * gw[None, :]).ravel()
    s = u / rho
    xh = h * s if not (half_space or scene.half_space) else np.full_like(s, 1e9)
    g_eff, g0 = g_effective(xh, lam, es * s / mu)
    fac = 2.0 * mu * rho / ups0
    dk = 1.0 / (u + fac * g_eff) - 1.0 / (u + fac * g0)
    dk[xh < _X_THIN] = 0.0
    f = w * jv(2, u) * dk
    out = np.empty_like(x)
    for i0 in range(0, x.size, 64):
        xs = x[i0:i0 + 64]
        out[i0:i0 + 64] = jv(0, np.outer(xs, u)) @ f
    # tail beyond U_MAX: dk ~ -D/u^2 (D = G_eff - G of the half-space) times the beat part
    # -cos((x - 1) u)/(pi u sqrt(x)) of J0(ux) J2(u) (Hankel's expansions), in closed form with Ci
    dD = fac * float(np.subtract(*g_effective(1e9, lam, es * U_MAX / (mu * rho))))
    a = np.abs(x - 1.0) * U_MAX
    ci = np.where(a > 0, sici(np.maximum(a, 1e-300))[1], 0.0)
    tail_int = (0.5 * np.cos(a) - 0.5 * a * np.sin(a) + 0.5 * a * a * ci) / U_MAX**2
    out += np.where(x > 0, dD * tail_int / (math.pi * np.sqrt(np.maximum(x, 1e-300))), 0.0)
    pref = scene.gamma_l * math.sin(scene.contact_angle) * rho / ups0
    return -pref * out
