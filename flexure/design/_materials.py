"""Isotropic materials and the AISI 301 stainless-steel tempers.

Data and sources: ``shared/reference/materials-301.md`` — AK Steel 301 product
data; ASTM A666 minimum properties; AZoM ArticleID=6807; MakeItFrom (AISI 301,
3/4 hard); EN 10151 spring strip.  Strengths are ASTM A666 minimums where the
standard gives one, typical values otherwise; fatigue strengths exist only for
the 3/4- and full-hard tempers and are ``None`` (unknown) for the others.

The elastic constants are the mill-sheet nominal E = 193 GPa with ν = 0.3, so
that G = E / (2 (1 + ν)) = 74.2 GPa keeps the material isotropic (one data
sheet quotes G = 77 GPa with ν = 0.28; cold-rolled strip is reported at
179-185 GPa, EN 10151).  Reports state the values used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from flexure._errors import DesignError

__all__ = ["STEEL_301", "Material", "Temper", "steel_301"]


def _positive(name: str, value: object, unit: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value <= 0:
        raise DesignError(f"{name} = {value!r} must be a finite number > 0 {unit}", field=name)


@dataclass(frozen=True)
class Material:
    """A linear-elastic isotropic material with strength data.

    Parameters
    ----------
    name : str
        Human-readable name, e.g. ``"AISI 301 stainless steel"``.
    youngs_modulus : float, Pa
    poissons_ratio : float, -
        In (-1, 0.5).
    density : float, kg/m^3
    yield_strength : float or None, Pa
        0.2 % offset tensile yield strength.
    ultimate_strength : float or None, Pa
    fatigue_strength : float or None, Pa
        Endurance (fully reversed) strength; ``None`` when unknown — never
        invented.
    compressive_yield_strength : float or None, Pa
        Given where it is lower than the tensile value (full-hard 301).
    temper : str or None
        Temper label (``"full-hard"``) for the steel presets.
    source : str
        Where the numbers come from.
    """

    name: str
    youngs_modulus: float
    poissons_ratio: float
    density: float
    yield_strength: float | None = None
    ultimate_strength: float | None = None
    fatigue_strength: float | None = None
    compressive_yield_strength: float | None = None
    temper: str | None = None
    source: str = "user defined"
    shear_modulus: float = field(init=False)

    def __post_init__(self) -> None:
        _positive("material.youngs_modulus", self.youngs_modulus, "Pa")
        _positive("material.density", self.density, "kg/m^3")
        nu = self.poissons_ratio
        if not (isinstance(nu, (int, float)) and math.isfinite(nu) and -1.0 < nu < 0.5):
            raise DesignError(
                f"material.poissons_ratio = {nu!r} is outside the allowed range (-1, 0.5)",
                field="material.poissons_ratio",
            )
        for name in ("yield_strength", "ultimate_strength", "fatigue_strength",
                     "compressive_yield_strength"):
            value = getattr(self, name)
            if value is not None:
                _positive(f"material.{name}", value, "Pa")
        object.__setattr__(
            self, "shear_modulus", self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))
        )

    def as_dict(self) -> dict[str, object]:
        """JSON-ready dict (SI, each key named with its unit)."""
        return {
            "name": self.name, "temper": self.temper, "E_Pa": self.youngs_modulus,
            "nu": self.poissons_ratio, "G_Pa": self.shear_modulus,
            "density_kg_per_m3": self.density, "yield_Pa": self.yield_strength,
            "compressive_yield_Pa": self.compressive_yield_strength,
            "design_yield_Pa": self.design_yield_strength,
            "ultimate_Pa": self.ultimate_strength, "fatigue_Pa": self.fatigue_strength,
            "source": self.source,
        }

    @property
    def label(self) -> str:
        """The name with the temper, if any: ``"AISI 301 stainless steel (full-hard)"``."""
        return self.name + (f" ({self.temper})" if self.temper else "")

    @property
    def design_yield_strength(self) -> float | None:
        """Yield strength used against von Mises stress, Pa.

        The lower of the tensile and compressive yield strengths: a bent
        flexure sees both signs of stress.
        """
        values = [v for v in (self.yield_strength, self.compressive_yield_strength) if v]
        return min(values) if values else None


class Temper(str, Enum):
    """Cold-work tempers of AISI 301 (ASTM A666)."""

    ANNEALED = "annealed"
    QUARTER_HARD = "1/4-hard"
    HALF_HARD = "1/2-hard"
    THREE_QUARTER_HARD = "3/4-hard"
    FULL_HARD = "full-hard"


_E_301 = 193e9
_NU_301 = 0.3
_RHO_301 = 7880.0
_SOURCES = (
    "AK Steel 301 product data; ASTM A666 minimums; E = 193 GPa nominal, nu = 0.3, "
    "rho = 7.88 g/cm^3 (mill data sheets)"
)


def _steel(temper: Temper, uts: float, ys: float, fatigue: float | None,
           extra: str, compressive: float | None = None) -> Material:
    return Material(
        name="AISI 301 stainless steel",
        youngs_modulus=_E_301,
        poissons_ratio=_NU_301,
        density=_RHO_301,
        yield_strength=ys,
        ultimate_strength=uts,
        fatigue_strength=fatigue,
        compressive_yield_strength=compressive,
        temper=temper.value,
        source=f"{_SOURCES}; {extra}",
    )


#: The five tempers of AISI 301, by :class:`Temper`.
STEEL_301: dict[Temper, Material] = {
    Temper.ANNEALED: _steel(Temper.ANNEALED, 827e6, 310e6, None,
                            "UTS and yield typical (AK Steel); fatigue unknown"),
    Temper.QUARTER_HARD: _steel(Temper.QUARTER_HARD, 860e6, 515e6, None,
                                "ASTM A666 minimums; fatigue unknown"),
    Temper.HALF_HARD: _steel(Temper.HALF_HARD, 1034e6, 758e6, None,
                             "ASTM A666 minimums; fatigue unknown"),
    Temper.THREE_QUARTER_HARD: _steel(Temper.THREE_QUARTER_HARD, 1205e6, 930e6, 600e6,
                                      "ASTM A666 minimums (typical UTS 1350, YS 1060 MPa); "
                                      "fatigue ~600 MPa (MakeItFrom)"),
    Temper.FULL_HARD: _steel(Temper.FULL_HARD, 1275e6, 965e6, 552e6,
                             "ASTM A666 minimums; compressive yield 793 MPa; "
                             "fatigue ~552 MPa (AZoM ArticleID=6807, test conditions not given)",
                             compressive=793e6),
}


def steel_301(temper: Temper | str = Temper.FULL_HARD) -> Material:
    """Return AISI 301 stainless steel in the given temper.

    Parameters
    ----------
    temper : Temper or str
        ``"annealed"``, ``"1/4-hard"``, ``"1/2-hard"``, ``"3/4-hard"`` or
        ``"full-hard"`` (default).

    Raises
    ------
    DesignError
        Unknown temper.
    """
    try:
        key = Temper(temper)
    except ValueError:
        allowed = ", ".join(t.value for t in Temper)
        raise DesignError(
            f"material.temper = {temper!r} is not a temper of AISI 301 (allowed: {allowed})",
            field="material.temper",
        ) from None
    return STEEL_301[key]

