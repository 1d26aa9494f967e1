"""Small drops on thick layers (rho < 2 h): the compressed mesh of ``softridge.fem.mesh`` and its solves."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from softridge.fem import solve
from softridge.fem.mesh import AXIS, SMALL_DROP_ZONE, TOP, build_mesh
from softridge.scene import PAPER_SCENE

sys.path.insert(0, str(Path(__file__).parent))
from small_load import zero_load_response  # noqa: E402

RHO, H = 20e-6, 80e-6  # rho = h / 4 at lam = 1
H_MIN = 1.5e-9


def test_small_drop_mesh_is_valid_and_square_near_the_contact_line():
    """rho = h/4: every triangle positive, the area exactly L h, the axis nodes at r' = 0 and tagged AXIS,
    the tip at (rho, h); within min(h, rho/2) of the tip (and on the dry side) the mesh is the one of a
    large drop shifted, node for node.  Reference: the rings of the mesh built at rho = 2 h (the
    large-drop construction, no compression), shifted."""
    L = RHO + 40 * H
    m = build_mesh(RHO, H, L, refinement=1, h_min=H_MIN)
    v = m.nodes[m.triangles[:, :3]]
    area = 0.5 * ((v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1]) - (v[:, 2, 0] - v[:, 0, 0]) * (v[:, 1, 1] - v[:, 0, 1]))
    assert area.min() > 0 and area.sum() == pytest.approx(L * H, rel=1e-12)
    assert np.array_equal(m.nodes[m.tip], [RHO, H]) and m.length == L and m.drop_radius == RHO
    axis = (m.tags & AXIS) != 0
    assert np.all(m.nodes[axis, 0] == 0.0) and np.all(m.nodes[~axis, 0] > 0.0)
    assert (m.tags[m.tip] & TOP) and m.nodes[m.top_edges[0, 0], 0] == 0.0
    rho_b = 2 * H  # the large-drop construction (no compression) at the smallest rho it serves
    big = build_mesh(rho_b, H, rho_b + 40 * H, refinement=1, h_min=H_MIN)
    vb = big.nodes[: big.n_vertices]
    k = int(np.sum(np.max(np.abs(vb - [rho_b, H]), axis=1) <= H * (1 + 1e-12)))  # the ring vertices come first
    d0 = SMALL_DROP_ZONE * RHO
    near = m.nodes[:k, 0] >= RHO - d0
    assert near.sum() > k / 2
    assert np.allclose(m.nodes[:k][near], vb[:k][near] - [rho_b - RHO, 0.0], rtol=0, atol=1e-18)
    assert np.all(m.nodes[:k][~near, 0] < RHO - d0)


def test_too_small_a_drop_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="too small for the FEM mesh"):
        build_mesh(1e-8, H, 40 * H, refinement=1, h_min=H_MIN)


@pytest.mark.parametrize("thickness, tol_tip, tol_max", [(80e-6, 5e-3, 2.5e-2), (400e-6, 0.1, 0.16)])
def test_small_load_small_drop_matches_incremental_solution(thickness, tol_tip, tol_max):
    """rho = 20 um at lam = 1 on H = 80 um (rho/H = 0.25) and on H = 400 um (0.05, a half-space-like
    layer): FEM zeta/gamma_l extrapolated to zero load against eq. (solution) (softridge.incremental.profile,
    the reference), refinement 1.  Measured: at rho/H = 0.25 the tip within 0.25 %, the profile within 1.4 %
    of the peak (largest near the axis, where the mesh is compressed); at rho/H = 0.05 the tip within 7.2 %,
    the profile within 12 % (refinement 2: 3.1 % and 1.3 %; benchmarks/README.md, "small drops")."""
    from softridge.incremental import profile

    base = PAPER_SCENE.replace(drop_radius=RHO, thickness=thickness)
    z0, res = zero_load_response(base, 1)
    ref = profile(base, res.r, rtol=1e-8).zeta / base.gamma_l
    peak = np.max(np.abs(ref))
    tip = np.argmin(np.abs(res.r - RHO))
    assert abs(z0[tip] / ref[tip] - 1) <= tol_tip
    assert np.max(np.abs(z0 - ref)) <= tol_max * peak


@pytest.fixture(scope="module")
def across():
    """Solves at rho = 1.99 h (compressed mesh), 2 h and 2.01 h (the large-drop mesh), refinement 1."""
    return [solve(PAPER_SCENE.replace(drop_radius=f * H, thickness=H, gamma_l=2 * PAPER_SCENE.gamma_s * 0.5),
                  refinement=1) for f in (1.99, 2.0, 2.01)]


def test_values_are_continuous_at_two_thicknesses(across):
    """The compressed mesh (rho < 2 h) continues the large-drop one: the value at 2 h is the mean of those
    at 1.99 h and 2.01 h to within 1 % of its discretisation-error estimate (reference: the large-drop mesh
    at 2 h and 2.01 h; measured at gamma_l/2gamma_s = 0.8: 5e-4 deg in theta, 3e-4 deg in theta(1 um),
    5e-5 um in the height, against estimates of 1.7 deg, 0.057 deg and 0.025 um)."""
    lo, mid, hi = across
    for q in ("theta", "height"):
        assert abs(0.5 * (getattr(lo, q) + getattr(hi, q)) - getattr(mid, q)) <= 0.01 * mid.error[q]
    assert abs(0.5 * (lo.angle_at(1e-6) + hi.angle_at(1e-6)) - mid.angle_at(1e-6)) <= 0.01 * mid.error["theta_1um"]


def test_small_drop_force_balance(across):
    """Global vertical balance (base reaction + drop loads) at solver tolerance on the compressed mesh."""
    fb = across[0].force_balance
    assert abs(fb["residual_z"]) <= 1e-8 * fb["scale"]
    assert math.isfinite(across[0].tip_balances()["bctl1"]["residual"])
