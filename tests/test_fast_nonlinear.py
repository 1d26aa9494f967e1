"""``softridge.fast_nonlinear``: the interpolated FEM table against fresh FEM solves, its domain, its data file.

Reference values: ``softridge.fem.solve`` on the same scene (the model's definition: it interpolates solves of
that FEM), with the FEM's own estimated error (``FemResult.error`` / ``angle_error``, parent mesh).  The
check is |fast - FEM| <= the fast model's stated error + the FEM's estimate; in the default suite on
refinement-1 meshes (whose estimate is large enough to cover their own discretisation error), in the slow
test on the table's own refinement.
"""

from __future__ import annotations

import json
import math
import random
import subprocess
import sys

import numpy as np
import pytest

from softridge import fast_nonlinear as F
from softridge.scene import PAPER_SCENE, Scene

MU, GS = 1e3, 30e-3
LS = GS / (2 * MU)


def _scene(q, lam, h_over_ls, rho_over_h, **extra):
    return Scene(shear_modulus=MU, thickness=h_over_ls * LS, gamma_s=GS, gamma_l=2 * q * GS,
                 drop_radius=rho_over_h * h_over_ls * LS, stretch=lam, **extra)


def _random_scenes(n, seed):
    """Scenes drawn uniformly inside DOMAIN (q, lam, log H/l_s, H/rho between 0 and its largest value)."""
    rnd = random.Random(seed)
    d = F.DOMAIN
    out = []
    while len(out) < n:
        q = rnd.uniform(*d["gamma_l/2gamma_s"])
        lam = rnd.uniform(*d["stretch"])
        h = math.exp(rnd.uniform(math.log(d["H/l_s"][0]), math.log(d["H/l_s"][1])))
        y_max = min(1 / d["rho/H"][0], lam ** 2 / d["rho/h"][0], h / d["rho/l_s"][0])
        y = rnd.uniform(0.02, 1.0) * y_max
        s = _scene(q, lam, h, 1 / y)
        F.check_domain(s)
        try:
            F.predict(s)
        except F.OutOfDomain as exc:  # next to a table node the FEM could not solve (said so)
            assert "did not converge" in str(exc)
            continue
        out.append(s)
    return out


def _inside():
    d = F.DOMAIN
    q = 0.5 * sum(d["gamma_l/2gamma_s"])
    lam = d["stretch"][0]
    return _scene(q, lam, 5.0, 10.0)


# ---- the domain -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("change, name", [
    (dict(gamma_l=2 * 0.95 * GS), "gamma_l/2gamma_s"),
    (dict(stretch=0.7), "stretch"),
    (dict(stretch=2.1), "stretch"),
    (dict(thickness=0.5 * LS, drop_radius=20 * LS), "H/l_s"),
    (dict(thickness=25 * LS, drop_radius=1000 * LS), "H/l_s"),
    (dict(thickness=6 * LS, drop_radius=10.5 * LS), "rho/H"),
    (dict(thickness=2 * LS, drop_radius=8 * LS), "rho/l_s"),
    (dict(contact_angle=math.radians(80)), "contact_angle"),
    (dict(shuttleworth=0.5), "shuttleworth"),
])
def test_out_of_domain_names_the_parameter(change, name):
    """Each group just outside DOMAIN raises OutOfDomain (a ValueError) naming it, its value and range."""
    s = _inside().replace(**change)
    with pytest.raises(F.OutOfDomain, match=name.replace("/", "/")) as info:
        F.predict(s)
    assert isinstance(info.value, ValueError)
    assert "outside" in str(info.value)


def test_out_of_domain_prestretched_thickness_and_half_space():
    """rho < 2 h (h = H/lam^2, what the FEM mesh needs) and a half-space are refused."""
    lam = max(F.DOMAIN["stretch"][0], 0.75)
    s = _scene(0.3, lam, 10.0, 2.0 / lam ** 2 * 0.9)
    with pytest.raises(F.OutOfDomain, match=r"rho/(h|H)"):
        F.predict(s)
    with pytest.raises(F.OutOfDomain, match="half-space"):
        F.predict(_inside().replace(thickness=math.inf))


def test_out_of_domain_delta():
    """angle_at outside the tabulated distances raises OutOfDomain naming delta."""
    p = F.predict(_inside())
    with pytest.raises(F.OutOfDomain, match="delta"):
        p.angle_at(2 * LS)
    with pytest.raises(F.OutOfDomain, match="delta"):
        p.angle_at(0.5e-4 * LS)
    assert math.isfinite(p.angle_at(LS)) and math.isfinite(p.angle_at(1e-4 * LS))


def test_gamma_sl_other_than_gamma_s_is_refused():
    """gamma_sl != gamma_s happens only off alpha = 90 deg (Young), which is refused first."""
    s = _inside().replace(contact_angle=math.radians(100))
    with pytest.raises(F.OutOfDomain, match="contact_angle"):
        F.predict(s)


# ---- the prediction ---------------------------------------------------------------------------------------
def test_prediction_fields_and_limits():
    """Finite values, positive stated errors; q -> 0 gives the flat layer (theta = pi, no height)."""
    p = F.predict(_inside())
    assert 0 < p.theta < math.pi and p.height > 0
    assert p.error["theta"] > 0 and p.error["height"] > 0
    assert p.angle_error(1e-6) > 0
    flat = F.predict(_inside().replace(gamma_l=0.0))
    assert flat.theta == pytest.approx(math.pi, abs=1e-12) and flat.height == 0.0
    assert F.opening_angle(_inside()) == p.theta
    assert F.opening_angle(_inside(), delta=1e-6) == p.angle_at(1e-6)


def test_scale_invariance():
    """Only the groups matter: the same groups with another material give the same angles, heights x l_s."""
    s = _inside()
    t = Scene(shear_modulus=4 * MU, thickness=s.thickness * 2, gamma_s=GS * 8, gamma_l=s.gamma_l * 8,
              drop_radius=s.drop_radius * 2, stretch=s.stretch)
    a, b = F.predict(s), F.predict(t)
    assert b.theta == pytest.approx(a.theta, abs=1e-12)
    assert b.height == pytest.approx(2 * a.height, rel=1e-12)
    assert b.angle_at(2e-6) == pytest.approx(a.angle_at(1e-6), abs=1e-12)


def test_predict_imports_neither_numba_nor_scipy_nor_the_fem():
    """The CLI's cold path: predict loads numpy and the table only."""
    code = ("import sys, softridge.fast_nonlinear as f\n"
            "from softridge.scene import Scene\n"
            f"s = Scene(shear_modulus=1e3, thickness={5 * LS!r}, gamma_s=0.03, gamma_l=0.012, "
            f"drop_radius={50 * LS!r}, stretch={F.DOMAIN['stretch'][0]!r})\n"
            "p = f.predict(s); p.angle_at(1e-6)\n"
            "bad = [m for m in sys.modules if m.split('.')[0] in ('numba', 'scipy') or m.startswith('softridge.fem')]\n"
            "assert not bad, bad\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_table_provenance():
    """The data file says how it was built: version, git revision, FEM options, date, solves, failures,
    the held-out statistics behind the stated error."""
    info = F.table_info()
    for key in ("softridge_version", "git_rev", "fem_options", "date_utc", "training_solved", "failures",
                "stated_error", "domain"):
        assert key in info, key
    assert info["fem_options"]["fem"]["refinement"] >= 2
    json.dumps(info)


# ---- against the FEM ---------------------------------------------------------------------------------------
DELTAS = (1e-4, 1e-3, 0.0667, 0.3, 1.0)  # in l_s (0.0667 l_s = 1 um on the paper's material)


def _compare(scene, refinement):
    from softridge import fem

    p = F.predict(scene)
    r = fem.solve(scene, refinement=refinement)
    ls = scene.elastocapillary_length
    rows = [("theta", p.theta, r.theta, p.error["theta"], r.error["theta"])]
    for d in DELTAS:
        rows.append((f"angle_at({d:g} l_s)", p.angle_at(d * ls), r.angle_at(d * ls), p.angle_error(d * ls),
                     r.angle_error(d * ls)))
    rows.append(("height", p.height, r.height, p.error["height"], r.error["height"]))
    # a FEM solve whose parent mesh did not converge has no estimate (NaN): compare against the stated error
    # alone there (stricter)
    bad = [(n, a, b, e1, e2) for n, a, b, e1, e2 in rows
           if not abs(a - b) <= e1 + (e2 if math.isfinite(e2) else 0.0)]
    return bad


@pytest.mark.parametrize("scene", _random_scenes(3, seed=2026), ids=lambda s: f"q{s.gamma_l / 2 / GS:.2f}")
def test_random_scenes_against_coarse_fem(scene):
    """Three scenes drawn inside DOMAIN (seed 2026): |fast - FEM(refinement 1)| <= stated + FEM estimate."""
    assert _compare(scene, 1) == []


@pytest.mark.slow
@pytest.mark.parametrize("scene", _random_scenes(24, seed=7), ids=lambda s: f"q{s.gamma_l / 2 / GS:.2f}")
def test_random_scenes_against_fem(scene):
    """24 scenes drawn inside DOMAIN (seed 7): |fast - FEM(refinement 2)| <= stated + FEM estimate."""
    assert _compare(scene, 2) == []


def test_paper_scene_inside_or_named():
    """The paper's scene (q = 0.8) is served, or refused with the reason."""
    try:
        p = F.predict(PAPER_SCENE)
    except F.OutOfDomain as exc:
        assert "gamma_l/2gamma_s" in str(exc) or "stretch" in str(exc)
    else:
        assert np.isfinite(p.theta)


def test_scene_next_to_an_unsolved_node_is_refused():
    """A table node where the FEM did not converge (filled by extrapolation) is not served: a scene at it
    raises OutOfDomain saying so."""
    from softridge._fast_nonlinear import coords as C

    holes = F.table_info().get("filled_nodes", [])
    if not holes:
        pytest.skip("every node of the shipped table converged")
    n = holes[0]
    s = C.scene_of(n["q"], n["lam"], n["H/l_s"], min(n["u"], 0.999))
    with pytest.raises(F.OutOfDomain, match="did not converge"):
        F.predict(s)


def test_values_below_q_split_do_not_use_the_nodes_above():
    """At q <= Q_SPLIT the table interpolates on the q nodes up to Q_SPLIT only: changing every value at the
    q nodes above it (where the FEM fails on small drops and its own error is largest) changes nothing
    below, and changes the values above."""
    from softridge._fast_nonlinear import coords as C
    from softridge._fast_nonlinear import table as T

    t = T.load()
    qn = np.asarray(t.data["q_nodes"])
    if not np.any(qn > C.Q_SPLIT):
        pytest.skip("the shipped table has no q node above Q_SPLIT")
    data = dict(t.data)
    for key in ("phi", "hn"):
        v = np.array(data[key])
        v[qn > C.Q_SPLIT] += 0.5
        data[key] = v
    other = T.Table(data, axes=t.axes_spec, height_axes=t.height_axes_spec)
    for q in (0.3, 0.75, C.Q_SPLIT):
        assert np.array_equal(other.values_at(q, 1.3, 5.0, 0.6), t.values_at(q, 1.3, 5.0, 0.6))
    assert not np.allclose(other.values_at(0.85, 1.3, 5.0, 0.6), t.values_at(0.85, 1.3, 5.0, 0.6))


def test_stated_error_is_continuous_in_q_and_covers_each_band():
    """The held-out bound is continuous in q (the paper's q = 0.8 is a band edge: a rounding of gamma_s must
    not switch it) and nowhere below the bound of the scene's own q band (table_info()["stated_error"])."""
    t = F._table()
    st = t.stated
    edges = st["q_edges"]
    for k, e in enumerate(edges[1:-1], start=1):
        below, above = F._stated(t, e * (1 - 1e-12)), F._stated(t, e * (1 + 1e-12))
        assert np.allclose(below[0], above[0], rtol=1e-9) and below[1] == pytest.approx(above[1], rel=1e-9)
    for k in range(len(edges) - 1):
        for q in np.linspace(edges[k], edges[k + 1], 7):
            ang, h = F._stated(t, float(q))
            assert np.all(ang >= np.asarray(st["angle"][k]) - 1e-15) and h >= st["height_rel"][k] - 1e-15


def test_hermite_axis_reproduces_quadratics():
    """The local cubic Hermite axis (3-point slopes) is exact on quadratics, on non-uniform nodes."""
    from softridge._fast_nonlinear.table import axis_weights

    t = np.array([0.05, 0.3, 0.5, 0.65, 0.8, 0.9])
    for x in (0.05, 0.2, 0.42, 0.7, 0.86, 0.9):
        w = axis_weights(t, x, "q", "hermite")
        assert np.dot(w, 1 + 2 * t - 3 * t ** 2) == pytest.approx(1 + 2 * x - 3 * x ** 2, abs=1e-13)


def test_axis_break_allows_a_kink_at_a_node():
    """An axis cut at a break node is exact on a function linear on each side of it with a kink there (what
    the drop-size scale y_max does at lam = 1); the natural spline across the node is not."""
    from softridge._fast_nonlinear.table import axis_weights

    t = np.array([0.75, 0.875, 1.0, 1.25, 1.5, 1.75, 2.0])
    f = lambda x: np.abs(np.log(x))  # noqa: E731  (linear in log lam on each side of lam = 1)
    for x in (0.8, 0.95, 1.0, 1.1, 1.6, 2.0):
        w = axis_weights(t, x, "loglam", "cubic", breaks=(1.0,))
        assert np.dot(w, f(t)) == pytest.approx(f(x), abs=1e-13)
    assert abs(np.dot(axis_weights(t, 1.1, "loglam", "cubic"), f(t)) - f(1.1)) > 1e-3


def test_lam_axis_cut_on_the_thick_lines_only():
    """The lam axis cut at lam = 1 on the lines H/l_s >= 5 only: exact on a function with a kink at lam = 1 on
    those lines (what y_max does there) and smooth (linear in the axis coordinate) on the others."""
    from softridge._fast_nonlinear import table as T

    t = T.load()
    data = dict(t.data)
    c = np.log(np.asarray(data["lam_nodes"]) - T.BIOT_STRETCH)
    c1 = math.log(1.0 - T.BIOT_STRETCH)
    thick = np.asarray(data["h_nodes"]) >= 5.0
    f = np.where(thick[None, :], np.abs(c - c1)[:, None], c[:, None])  # [lam, H]
    shape = data["hn"].shape
    data["hn"] = np.broadcast_to(f[None, :, :, None], shape).copy()
    data["phi"] = np.broadcast_to(f[None, :, :, None, None], data["phi"].shape).copy()
    spec = {"lam": ("loglamb", "cubic", (1.0,), 5.0)}
    cut = T.Table(data, axes=spec, height_axes=spec)
    plain = T.Table(data, axes={"lam": ("loglamb", "cubic")}, height_axes={"lam": ("loglamb", "cubic")})
    for lam in (0.8, 0.95, 1.1, 1.6):
        x = math.log(lam - T.BIOT_STRETCH)
        for h, want in ((7.0, abs(x - c1)), (12.0, abs(x - c1)), (2.5, x), (1.6, x)):
            v = cut.values_at(0.3, lam, h, 0.5)
            assert v[0] == pytest.approx(want, abs=1e-12) and v[-1] == pytest.approx(want, abs=1e-12), (lam, h)
    assert abs(plain.values_at(0.3, 1.1, 7.0, 0.5)[0] - abs(math.log(1.1 - T.BIOT_STRETCH) - c1)) > 1e-3


def test_stated_error_inside_the_kink_zone_takes_its_own_bound():
    """Inside coords.KINK_ZONE the held-out bound is the larger of the q band's and the zone's own (measured on
    the held-out scenes drawn there); outside it, the band's alone."""
    from softridge._fast_nonlinear import coords as C

    t = F._table()
    zone = t.stated.get("kink_zone")
    if not zone:
        pytest.skip("the shipped table has no kink-zone bound")
    for q in (0.2, 0.6, 0.75, 0.85):
        band, zb = F._band_bound(t.stated, q), F._band_bound(zone, q)
        ang, h = F._stated(t, q, 0.85, 3.5)
        assert C.in_kink_zone(0.85, 3.5) and np.allclose(ang, np.maximum(band[0], zb[0])) and h == max(band[1], zb[1])
        ang, h = F._stated(t, q, 1.2, 3.5)
        assert np.allclose(ang, band[0]) and h == band[1]
