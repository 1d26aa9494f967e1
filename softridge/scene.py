"""The physical setup: a drop on a prestretched, incompressible neo-Hookean layer bonded to a rigid base.

All fields are SI.  Validation happens at construction, with one-line messages that name the field and
the bound it broke.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .material import BIOT_STRETCH, LAM_MAX
from .units import parse_quantity

__all__ = ["Scene", "PAPER_SCENE", "FIELD_KINDS"]

# field -> kind of quantity (see softridge.units); also the keys accepted in a scene TOML file
FIELD_KINDS = {
    "shear_modulus": "modulus",
    "thickness": "length",
    "gamma_s": "tension",
    "gamma_l": "tension",
    "drop_radius": "length",
    "stretch": "dimensionless",
    "contact_angle": "angle",
    "gamma_sl": "tension",
    "shuttleworth": "dimensionless",
}
_OPTIONAL = ("gamma_sl",)  # None: derived (Young's value)


@dataclass(frozen=True)
class Scene:
    """A drop on a prestretched soft layer (paper, Fig. 1).

    Parameters
    ----------
    shear_modulus : float
        mu, Pa.
    thickness : float
        H, unstretched layer thickness, m (``math.inf`` for a half-space).
    gamma_s : float
        Solid surface energy per current area, N/m (no Shuttleworth effect).
    gamma_l : float
        Liquid surface tension, N/m.
    drop_radius : float
        rho, contact-line radius in the prestretched state, m.
    stretch : float
        Equibiaxial prestretch lam, strictly above the Biot stretch 0.66614... and <= LAM_MAX = 1e6 (the
        largest stretch at which the appendix kernel g is evaluated).
    contact_angle : float
        Macroscopic contact angle alpha of the drop, rad, in (0, pi).
    gamma_sl : float or None
        Solid-liquid surface energy under the drop (r' < rho), N/m; ``gamma_s`` is then the solid-vapour
        gamma_SV outside it.  Default (None): Young's value gamma_SV - gamma_l cos(alpha) (equal to gamma_s
        at alpha = pi/2), stored in the field; an explicit value inconsistent with Young's law (relative
        mismatch > 1e-9) is a ValueError.  Both are the energies gamma0 of the unstretched surfaces.
    shuttleworth : float or softridge.surface_law.SurfaceLaw
        k1 >= 0 of the linear Shuttleworth law of both solid surfaces, gamma(J) = gamma0 (1 + k1 (J - 1))
        per current area, J the area stretch from the unstretched state (``softridge.surface_law``);
        0 (default): constant gamma.  The hook for another law: a ``SurfaceLaw`` instance instead of k1
        (Python only, not a TOML value).
    """

    shear_modulus: float
    thickness: float
    gamma_s: float
    gamma_l: float
    drop_radius: float
    stretch: float = 1.0
    contact_angle: float = math.pi / 2
    gamma_sl: float | None = None
    shuttleworth: float = 0.0

    def __post_init__(self):
        for name in FIELD_KINDS:
            value = getattr(self, name)
            if (name in _OPTIONAL and value is None) or (name == "shuttleworth" and _is_law(value)):
                continue
            if isinstance(value, bool) or not isinstance(value, numbers.Real):  # numpy scalars are Real
                raise ValueError(f"{name} must be a real number, got {value!r}")
            value = float(value)
            object.__setattr__(self, name, value)
            if math.isnan(value) or (math.isinf(value) and name != "thickness"):
                raise ValueError(f"{name} must be finite, got {value!r}")
        for name in ("shear_modulus", "thickness", "gamma_s", "drop_radius"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        if not self.gamma_l >= 0.0:
            raise ValueError(f"gamma_l must be >= 0, got {self.gamma_l!r}")
        if not self.stretch > BIOT_STRETCH:
            raise ValueError(f"stretch must be > {BIOT_STRETCH:.6f} (the Biot surface instability of the "
                             f"compressed layer), got {self.stretch!r}")
        if not self.stretch <= LAM_MAX:
            raise ValueError(f"stretch must be <= {LAM_MAX:g} (the largest the kernel g(x, lam) serves), "
                             f"got {self.stretch!r}")
        if not 0.0 < self.contact_angle < math.pi:
            raise ValueError(f"contact_angle must be in (0, pi) rad, got {self.contact_angle!r}")
        self._validate_surfaces()

    def _validate_surfaces(self):
        """gamma_sl against Young's law, the Shuttleworth coefficient and the surface-law hook."""
        from .surface_law import young_gamma_sl

        if not _is_law(self.shuttleworth) and not self.shuttleworth >= 0.0:
            raise ValueError(f"shuttleworth must be >= 0 (or a softridge.surface_law.SurfaceLaw), got "
                             f"{self.shuttleworth!r}")
        young = young_gamma_sl(self.gamma_s, self.gamma_l, self.contact_angle)
        given = self.gamma_sl is not None
        object.__setattr__(self, "_gamma_sl_given", given)
        if given:
            scale = max(abs(self.gamma_s), abs(self.gamma_l), abs(young))
            if abs(self.gamma_sl - young) > 1e-9 * scale:
                raise ValueError(
                    f"gamma_sl = {1e3 * self.gamma_sl:.6g} mN/m is inconsistent with Young's law gamma_sv - gamma_sl "
                    f"= gamma_l cos(alpha) for gamma_sv = {1e3 * self.gamma_s:.6g} mN/m, gamma_l = "
                    f"{1e3 * self.gamma_l:.6g} mN/m, alpha = {math.degrees(self.contact_angle):.6g} deg "
                    f"(Young's gamma_sl = {1e3 * young:.6g} mN/m)")
        else:
            object.__setattr__(self, "gamma_sl", young)

    # ---- derived quantities -------------------------------------------------------------------------
    @property
    def elastocapillary_length(self) -> float:
        """l_s = gamma_s / (2 mu), m."""
        return self.gamma_s / (2.0 * self.shear_modulus)

    @property
    def prestretched_thickness(self) -> float:
        """h = H / lam^2, m (inf for a half-space)."""
        return self.thickness / self.stretch**2

    @property
    def half_space(self) -> bool:
        return math.isinf(self.thickness)

    def replace(self, **changes) -> "Scene":
        """A copy with some fields changed (validated again); a gamma_sl that was Young's default is derived
        again from the new fields."""
        if "gamma_sl" not in changes and not getattr(self, "_gamma_sl_given", True):
            changes["gamma_sl"] = None
        return dataclasses.replace(self, **changes)

    # ---- constructors -------------------------------------------------------------------------------
    @classmethod
    def from_volume(cls, volume: float, *, contact_angle: float = math.pi / 2, **fields) -> "Scene":
        """Scene whose contact-line radius is that of a spherical cap of ``volume`` (m^3) and angle alpha.

        V = (pi/3) R^3 (1 - cos a)^2 (2 + cos a) with sphere radius R = rho / sin a.
        """
        for name, value in (("volume", volume), ("contact_angle", contact_angle)):
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"{name} must be a real number, got {value!r}")
        if not (math.isfinite(volume) and volume > 0.0):
            raise ValueError(f"volume must be finite and > 0, got {volume!r}")
        if not 0.0 < contact_angle < math.pi:
            raise ValueError(f"contact_angle must be in (0, pi) rad, got {contact_angle!r}")
        c = math.cos(contact_angle)
        sphere_radius = (3.0 * volume / (math.pi * (1.0 - c) ** 2 * (2.0 + c))) ** (1.0 / 3.0)
        return cls(drop_radius=sphere_radius * math.sin(contact_angle), contact_angle=contact_angle, **fields)

    @classmethod
    def from_mapping(cls, values: dict, *, base: "Scene | None" = None) -> "Scene":
        """Scene from a mapping of field names to numbers (SI) or strings with units.

        ``volume`` may replace ``drop_radius``.  Fields missing from ``values`` come from ``base``.
        """
        values = dict(values)
        unknown = set(values) - set(FIELD_KINDS) - {"volume"}
        if unknown:
            raise ValueError(f"unknown scene field(s): {', '.join(sorted(unknown))} "
                             f"(known: {', '.join(FIELD_KINDS)}, volume)")
        parsed = {k: parse_quantity(v, FIELD_KINDS[k], k) for k, v in values.items() if k != "volume"}
        merged = {**(dataclasses.asdict(base) if base is not None else {}), **parsed}
        if base is not None and not getattr(base, "_gamma_sl_given", True) and "gamma_sl" not in parsed:
            merged["gamma_sl"] = None
        if "volume" in values:
            if "drop_radius" in values:
                raise ValueError("give either drop_radius or volume, not both")
            merged.pop("drop_radius", None)
            volume = parse_quantity(values["volume"], "volume", "volume")
            return cls.from_volume(volume, **merged)
        missing = [k for k in ("shear_modulus", "thickness", "gamma_s", "gamma_l", "drop_radius")
                   if k not in merged]
        if missing:
            raise ValueError(f"scene is missing field(s): {', '.join(missing)}")
        return cls(**merged)

    @classmethod
    def from_toml(cls, path: str | Path, *, base: "Scene | None" = None) -> "Scene":
        """Scene from a TOML file: either top-level keys or a ``[scene]`` table, values with units.

        Example::

            shear_modulus = "1kPa"
            thickness = "80um"
            gamma_s = "30mN/m"
            gamma_l = "48mN/m"
            volume = "5uL"        # or drop_radius = "1.33mm"
            stretch = 1.2
            shuttleworth = 0.5    # optional: k1 of the surface law
            gamma_sl = "30mN/m"   # optional: checked against Young's law
        """
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text())
        except FileNotFoundError:
            raise ValueError(f"scene file not found: {path}") from None
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"scene file {path} is not valid TOML: {exc}") from None
        return cls.from_mapping(data.get("scene", data), base=base)


def _is_law(value) -> bool:
    from .surface_law import SurfaceLaw

    return isinstance(value, SurfaceLaw)


# The scene of the paper's Fig. 2 B-C: H = 80 um, 5 uL drop (rho ~ 1.33 mm), alpha = pi/2, mu = 1 kPa,
# gamma_s = 30 mN/m, gamma_l/(2 gamma_s) = 0.8.
PAPER_SCENE = Scene.from_volume(5e-9, shear_modulus=1e3, thickness=80e-6, gamma_s=30e-3, gamma_l=48e-3)
