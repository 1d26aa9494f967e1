"""Small drops on thick layers (rho < 2 h): the compressed mesh of ``softridge.fem.mesh`` and its solves."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from softridge.fem import solve
from softridge.fem.mesh import AXIS, CLIP_RATIO, SMALL_DROP_ZONE, TOP, build_mesh
from softridge.scene import PAPER_SCENE

sys.path.insert(0, str(Path(__file__).parent))
from small_load import zero_load_response  # noqa: E402

RHO, H = 20e-6, 80e-6  # rho = h / 4 at lam = 1
H_MIN = 1.5e-9


def _area(m):
    v = m.nodes[m.triangles[:, :3]]
    return 0.5 * ((v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1]) - (v[:, 2, 0] - v[:, 0, 0]) * (v[:, 1, 1] - v[:, 0, 1]))


def _ring_vertices(m, radius):
    """Vertices within L-inf distance ``radius`` of the tip (the rings: numbered first)."""
    v = m.nodes[: m.n_vertices]
    k = int(np.sum(np.max(np.abs(v - m.nodes[m.tip]), axis=1) <= radius * (1 + 1e-12)))
    return v[:k]


@pytest.mark.parametrize("rho_h, min_angle", [(0.25, 15.0), (0.01, 15.0), (1.0, 5.0), (1.5, 5.0)])
def test_small_drop_mesh_is_valid(rho_h, min_angle):
    """rho = rho_h h (clipped rings for rho <= h/1.5, the compressed wet side above): every triangle
    positive, the area exactly L h, the axis nodes at r' = 0 and tagged AXIS, the free surface from the
    axis to r' = L, the tip at (rho, h).  Compressed: within rho/2 of the tip the rings of the large-drop
    mesh (reference: the mesh built at rho = 2 h, the large-drop construction, shifted), node for node.
    Clipped: the rings within rho are whole half-squares, the one of radius rho touching the axis."""
    rho, h = rho_h * H, H
    L = rho + 40 * h
    m = build_mesh(rho, h, L, refinement=1, h_min=H_MIN)
    area = _area(m)
    assert area.min() > 0 and area.sum() == pytest.approx(L * h, rel=1e-12)
    assert m.min_angle_deg > min_angle
    assert np.array_equal(m.nodes[m.tip], [rho, h]) and m.length == L and m.drop_radius == rho
    axis = (m.tags & AXIS) != 0
    assert np.all(m.nodes[axis, 0] == 0.0) and np.all(m.nodes[~axis, 0] > 0.0)
    assert (m.tags[m.tip] & TOP) and m.nodes[m.top_edges[0, 0], 0] == 0.0
    assert m.nodes[m.top_edges[-1, 1], 0] == pytest.approx(L, rel=1e-15)
    if rho * CLIP_RATIO > h:  # compressed: the rings within rho/2 are the large-drop ones
        big = build_mesh(2 * h, h, 42 * h, refinement=1, h_min=H_MIN)
        d0 = SMALL_DROP_ZONE * rho
        near, ref = _ring_vertices(m, d0), _ring_vertices(big, d0)
        assert len(near) == len(ref) > 20
        assert np.allclose(near, ref - [2 * h - rho, 0.0], rtol=0, atol=1e-18)
    else:  # clipped: one ring of radius rho has its left side on the axis, the rings within are whole
        inner = _ring_vertices(m, rho)
        assert np.sum(inner[:, 0] == 0.0) >= 3 and np.all(inner[:, 1] >= h - rho)


def test_too_small_a_drop_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="too small for the FEM mesh"):
        build_mesh(3e-9, H, 40 * H, refinement=1, h_min=H_MIN)


@pytest.mark.parametrize("thickness", [80e-6, 400e-6, 2000e-6])
def test_small_load_small_drop_matches_incremental_solution(thickness):
    """rho = 20 um at lam = 1 on H = 80, 400, 2000 um (rho/H = 0.25, 0.05, 0.01: toward a half-space):
    FEM zeta/gamma_l extrapolated to zero load against eq. (solution) (softridge.incremental.profile, the
    reference), refinement 1.  Measured: the tip within 1e-4, the profile within 6e-4 of the peak
    (refinement 2: 3e-6 and 6e-5; benchmarks/README.md, "small drops")."""
    from softridge.incremental import profile

    base = PAPER_SCENE.replace(drop_radius=RHO, thickness=thickness)
    z0, res = zero_load_response(base, 1)
    ref = profile(base, res.r, rtol=1e-8).zeta / base.gamma_l
    peak = np.max(np.abs(ref))
    tip = np.argmin(np.abs(res.r - RHO))
    assert abs(z0[tip] / ref[tip] - 1) <= 3e-4
    assert np.max(np.abs(z0 - ref)) <= 1.5e-3 * peak
    fb = res.force_balance  # global vertical balance on the clipped mesh, at the Newton tolerance
    assert abs(fb["residual_z"]) <= 1e-9 * 2 * math.pi * RHO * base.gamma_s


def _solve(rho_h):
    return solve(PAPER_SCENE.replace(drop_radius=rho_h * H, thickness=H, gamma_l=2 * PAPER_SCENE.gamma_s * 0.5),
                 refinement=1)


def _values(r):
    return {"theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height}


@pytest.fixture(scope="module")
def at_two_h():
    """Solves at rho = 1.99 h (compressed wet side), 2 h and 2.01 h (the large-drop mesh), refinement 1."""
    return [_solve(f) for f in (1.99, 2.0, 2.01)]


def test_values_are_continuous_at_two_thicknesses(at_two_h):
    """The compressed mesh (rho < 2 h) continues the large-drop one: the value at 2 h is the mean of those
    at 1.99 h and 2.01 h to within 1 % of its discretisation-error estimate (reference: the large-drop mesh
    at 2 h and 2.01 h; measured at gamma_l/2gamma_s = 0.5: 6e-5 deg in theta, 5e-5 deg in theta(1 um), 5e-5
    um in the height, against estimates of 0.2 deg, 0.026 deg and 0.016 um)."""
    lo, mid, hi = (_values(r) for r in at_two_h)
    for q in lo:
        assert abs(0.5 * (lo[q] + hi[q]) - mid[q]) <= 0.01 * at_two_h[1].error[q]


def test_clipped_and_compressed_meshes_agree_at_the_switch():
    """rho = h/1.5 is where the clipped rings take over from the compressed wet side: the compressed-mesh
    value at 0.673 h and the clipped-mesh values at 0.653 h and 0.66 h, extrapolated linearly to 0.673 h,
    agree within the compressed solve's own error estimate (reference: the clipped mesh; measured: 0.006 um
    in height against an estimate of 0.0098 um)."""
    lo2, lo, hi = (_solve(f) for f in (0.653, 0.66, 0.673))
    v2, v1, v0 = _values(lo2), _values(lo), _values(hi)
    for q in v0:
        extrapolated = v1[q] + (v1[q] - v2[q]) * (0.673 - 0.66) / (0.66 - 0.653)
        assert abs(v0[q] - extrapolated) <= hi.error[q]


def test_small_drop_force_balance(at_two_h):
    """Global vertical balance (base reaction + drop loads) at solver tolerance on the compressed mesh, and
    the tip balances evaluate (their Eshelby domains fit between the axis and the contact line)."""
    fb = at_two_h[0].force_balance
    assert abs(fb["residual_z"]) <= 1e-8 * fb["scale"]
    assert math.isfinite(at_two_h[0].tip_balances()["bctl1"]["residual"])
