"""The physical setup softridge.Scene: validation, derived quantities, constructors.

References: the definitions l_s = gamma_s/(2 mu) and h = H/lam^2 (PHYSICS.md); the spherical-cap volume
computed here by integrating the area of horizontal discs, pi (R^2 - z^2), over the cap height with
scipy.integrate.quad (independent of the closed form in Scene.from_volume); the paper's 5 uL drop with
alpha = pi/2 (a hemisphere) having rho ~ 1.33 mm (paper, Fig. 2); the Biot stretch from mpmath.
"""

from __future__ import annotations

import dataclasses
import math
import re

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from softridge import PAPER_SCENE, Scene
from softridge.incremental import BIOT_STRETCH

VALID = dict(shear_modulus=1e3, thickness=80e-6, gamma_s=30e-3, gamma_l=48e-3, drop_radius=1.33e-3,
             stretch=1.2, contact_angle=1.0)
FIELDS = list(VALID)
POSITIVE = ("shear_modulus", "thickness", "gamma_s", "drop_radius")


def biot_mp():
    with mp.workdps(40):
        return mp.cbrt(mp.findroot(lambda k: k**3 + k**2 + 3 * k - 1, mp.mpf("0.3")))


def names(field):
    return re.compile(rf"^{field}\b")


def cap_volume_quad(rho, alpha):
    """Spherical cap of contact radius rho and contact angle alpha: integrate disc areas over its height."""
    R = rho / math.sin(alpha)
    z0 = R * math.cos(alpha)  # the contact plane, measured from the sphere centre
    v, _ = quad(lambda z: math.pi * (R - z) * (R + z), z0, R, epsabs=0.0, epsrel=1e-13)
    return v


# ---- invalid fields -------------------------------------------------------------------------------------
non_numbers = st.one_of(st.text(max_size=5), st.none(), st.booleans(), st.lists(st.floats(), max_size=2),
                        st.just(1 + 2j), st.dictionaries(st.text(max_size=2), st.integers(), max_size=1))


def invalid_values(field):
    bad = non_numbers | st.just(math.nan) | st.just(-math.inf)
    if field != "thickness":
        bad = bad | st.just(math.inf)
    if field in POSITIVE:
        bad = bad | st.floats(max_value=0.0, allow_nan=False) | st.integers(max_value=0)
    if field == "gamma_l":
        bad = bad | st.floats(max_value=-1e-300, allow_nan=False) | st.integers(max_value=-1)
    if field == "stretch":
        bad = bad | st.floats(max_value=BIOT_STRETCH, allow_nan=False) | st.integers(max_value=0)
    if field == "contact_angle":
        bad = (bad | st.floats(max_value=0.0, allow_nan=False) | st.floats(min_value=math.pi, allow_nan=False)
               | st.sampled_from([0, 4, math.pi]))
    return bad


@settings(max_examples=400, deadline=None)
@given(data=st.data(), field=st.sampled_from(FIELDS))
def test_every_invalid_field_raises_value_error_naming_it(data, field):
    value = data.draw(invalid_values(field), label=field)
    with pytest.raises(ValueError, match=names(field)) as info:
        Scene(**{**VALID, field: value})
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("stretch", [BIOT_STRETCH, 0.6, 0.0, -1.2])
def test_stretch_message_names_the_biot_bound(stretch):
    with pytest.raises(ValueError, match=r"^stretch must be > 0\.66614\d* \(the Biot surface instability"):
        Scene(**{**VALID, "stretch": stretch})


def test_biot_bound_is_the_true_root():
    """The smallest accepted stretch is above the exact Biot root, and the bound is within one ulp of it."""
    root = biot_mp()
    assert abs(mp.mpf(BIOT_STRETCH) - root) <= math.ulp(BIOT_STRETCH)
    assert mp.mpf(float(np.nextafter(BIOT_STRETCH, 2.0))) > root
    Scene(**{**VALID, "stretch": float(np.nextafter(BIOT_STRETCH, 2.0))})


# ---- valid scenes -------------------------------------------------------------------------------------
pos = st.floats(min_value=1e-12, max_value=1e12)
valid_scenes = st.builds(
    Scene, shear_modulus=pos, thickness=pos | st.just(math.inf), gamma_s=pos,
    gamma_l=st.just(0.0) | pos, drop_radius=pos,
    stretch=st.floats(min_value=float(np.nextafter(BIOT_STRETCH, 2.0)), max_value=10.0),
    contact_angle=st.floats(min_value=1e-9, max_value=float(np.nextafter(math.pi, 0.0))))


@settings(max_examples=200, deadline=None)
@given(scene=valid_scenes)
def test_valid_scenes_and_derived_quantities(scene):
    assert scene.elastocapillary_length == pytest.approx(scene.gamma_s / (2 * scene.shear_modulus), rel=1e-15)
    if math.isinf(scene.thickness):
        assert scene.half_space and scene.prestretched_thickness == math.inf
    else:
        assert not scene.half_space
        assert scene.prestretched_thickness == pytest.approx(scene.thickness / scene.stretch**2, rel=1e-15)
    assert scene.replace() == scene
    assert all(isinstance(getattr(scene, f), float) for f in FIELDS)


def test_defaults_frozen_and_replace_validates():
    s = Scene(1e3, 80e-6, 0.03, 0.048, 1.3e-3)
    assert s.stretch == 1.0 and s.contact_angle == math.pi / 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.stretch = 2.0
    with pytest.raises(ValueError, match=names("stretch")):
        s.replace(stretch=0.5)
    assert s.replace(stretch=1.5).stretch == 1.5


def test_numpy_scalars_and_ints_are_numbers():
    s = Scene(**{**VALID, "shear_modulus": np.int64(1000), "stretch": np.float32(1.5), "gamma_l": 0})
    assert s.shear_modulus == 1000.0 and s.stretch == 1.5 and s.gamma_l == 0.0
    assert type(s.shear_modulus) is float


# ---- from_volume ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [0.05, 0.5, 1.0, math.pi / 2, 2.0, 3.0])
@pytest.mark.parametrize("volume", [1e-12, 5e-9, 2e-6])
def test_from_volume_matches_integrated_cap(alpha, volume):
    s = Scene.from_volume(volume, contact_angle=alpha, **{k: VALID[k] for k in POSITIVE[:3]}, gamma_l=0.04)
    assert s.contact_angle == alpha
    assert cap_volume_quad(s.drop_radius, alpha) == pytest.approx(volume, rel=1e-12)


def test_paper_drop_radius():
    """5 uL at alpha = pi/2 is a hemisphere: rho = (3 V / 2 pi)^(1/3) ~ 1.3365 mm (paper: ~1.33 mm)."""
    s = Scene.from_volume(5e-9, shear_modulus=1e3, thickness=80e-6, gamma_s=0.03, gamma_l=0.048)
    assert s.drop_radius == pytest.approx(1.33e-3, abs=0.01e-3)
    assert cap_volume_quad(s.drop_radius, math.pi / 2) == pytest.approx(5e-9, rel=1e-12)
    assert PAPER_SCENE.drop_radius == pytest.approx(s.drop_radius, rel=1e-15)
    assert (PAPER_SCENE.shear_modulus, PAPER_SCENE.thickness, PAPER_SCENE.gamma_s, PAPER_SCENE.gamma_l,
            PAPER_SCENE.stretch, PAPER_SCENE.contact_angle) == (1e3, 80e-6, 30e-3, 48e-3, 1.0, math.pi / 2)


@pytest.mark.parametrize("kw,field", [
    (dict(volume=0.0), "volume"), (dict(volume=-1e-9), "volume"), (dict(volume=math.nan), "volume"),
    (dict(volume=math.inf), "volume"), (dict(volume="5uL"), "volume"), (dict(volume=None), "volume"),
    (dict(volume=1e-9, contact_angle=0.0), "contact_angle"),
    (dict(volume=1e-9, contact_angle=math.pi), "contact_angle"),
    (dict(volume=1e-9, contact_angle="90deg"), "contact_angle"),
    (dict(volume=1e-9, stretch=0.6), "stretch"),
])
def test_from_volume_errors(kw, field):
    with pytest.raises(ValueError, match=names(field)):
        Scene.from_volume(**kw, shear_modulus=1e3, thickness=80e-6, gamma_s=0.03, gamma_l=0.048)


# ---- from_mapping / from_toml ---------------------------------------------------------------------------
def _toml_value(v):
    return "inf" if v == math.inf else repr(v)


@pytest.mark.parametrize("table", [False, True])
@pytest.mark.parametrize("thickness", [80e-6, math.inf])
def test_toml_round_trip(tmp_path, table, thickness):
    scene = Scene(**{**VALID, "thickness": thickness, "contact_angle": 2.0 / 3.0})
    lines = (["[scene]"] if table else []) + [f"{k} = {_toml_value(v)}" for k, v in dataclasses.asdict(scene).items()]
    path = tmp_path / "scene.toml"
    path.write_text("\n".join(lines) + "\n")
    assert Scene.from_toml(path) == scene
    assert Scene.from_toml(str(path)) == scene


def test_toml_with_units_and_volume(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('shear_modulus = "1kPa"\nthickness = "80um"\ngamma_s = "30mN/m"\n'
                    'gamma_l = "48 mN/m"\nvolume = "5uL"\nstretch = 1.2\ncontact_angle = "90deg"\n')
    s = Scene.from_toml(path)
    assert (s.shear_modulus, s.thickness, s.gamma_s, s.gamma_l, s.stretch) == \
        pytest.approx((1e3, 80e-6, 0.03, 0.048, 1.2), rel=1e-15)
    assert s.contact_angle == pytest.approx(math.pi / 2, rel=1e-15)
    assert cap_volume_quad(s.drop_radius, s.contact_angle) == pytest.approx(5e-9, rel=1e-12)
    # a [scene] table with a base scene filling the rest
    path.write_text('[scene]\nstretch = 1.4\ngamma_l = "21mN/m"\n')
    s2 = Scene.from_toml(path, base=PAPER_SCENE)
    assert s2 == PAPER_SCENE.replace(stretch=1.4, gamma_l=s2.gamma_l)
    assert s2.gamma_l == pytest.approx(0.021, rel=1e-15)
    # volume replaces the base's drop radius
    path.write_text('volume = "2uL"\n')
    s3 = Scene.from_toml(path, base=PAPER_SCENE)
    assert cap_volume_quad(s3.drop_radius, math.pi / 2) == pytest.approx(2e-9, rel=1e-12)


@pytest.mark.parametrize("text,pattern", [
    ('shear_modulus = 1e3\nthickness = 1e-4\ngamma_s = 0.03\ngamma_l = 0.04\ndrop_radius = 1e-3\ncolour = 1\n',
     r"unknown scene field\(s\): colour"),
    ('[scene]\nshear_modulus = 1e3\nthickness = 1e-4\ngamma_s = 0.03\ngamma_l = 0.04\nradius = 1e-3\n',
     r"unknown scene field\(s\): radius"),
    ('shear_modulus = 1e3\nthickness = 1e-4\ngamma_s = 0.03\n', r"missing field\(s\): gamma_l, drop_radius"),
    ('shear_modulus = 1e3\nthickness = 1e-4\ngamma_s = 0.03\ngamma_l = 0.04\ndrop_radius = 1e-3\nvolume = 1e-9\n',
     r"either drop_radius or volume"),
    ('shear_modulus = "1kPa"\nthickness = "80mN/m"\ngamma_s = 0.03\ngamma_l = 0.04\ndrop_radius = 1e-3\n',
     r"^thickness: unknown unit"),
    ('shear_modulus = 1e3\nthickness = 1e-4\ngamma_s = 0.03\ngamma_l = 0.04\ndrop_radius = 1e-3\nstretch = true\n',
     r"^stretch"),
    ('shear_modulus = 1e3\nthickness = 1e-4\ngamma_s = -0.03\ngamma_l = 0.04\ndrop_radius = 1e-3\n',
     r"^gamma_s must be > 0"),
    ('shear_modulus = 1e3\nthickness = [1]\ngamma_s = 0.03\ngamma_l = 0.04\ndrop_radius = 1e-3\n', r"^thickness"),
    ('shear_modulus = = 1e3\n', r"is not valid TOML"),
    ('[scene\n', r"is not valid TOML"),
])
def test_toml_errors(tmp_path, text, pattern):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=pattern) as info:
        Scene.from_toml(path)
    assert "Traceback" not in str(info.value)


def test_toml_missing_file(tmp_path):
    with pytest.raises(ValueError, match=r"scene file not found"):
        Scene.from_toml(tmp_path / "nope.toml")


def test_from_mapping_parses_units_and_rejects_unknown():
    s = Scene.from_mapping({"shear_modulus": "1kPa", "thickness": "inf", "gamma_s": "30mN/m",
                            "gamma_l": 0.048, "drop_radius": "1.33mm"})
    assert s.half_space and s.drop_radius == pytest.approx(1.33e-3, rel=1e-15)
    with pytest.raises(ValueError, match="unknown scene field"):
        Scene.from_mapping({"mu": 1.0})
