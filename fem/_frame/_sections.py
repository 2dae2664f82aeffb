"""Beam cross-sections: solid rectangles (exact Saint-Venant torsion) and general sections.

Local section axes: ``y`` along the *width* and ``z`` along the *thickness* of a rectangle
(for a laser-cut sheet network, local z is the sheet normal). ``Iy`` is the second moment
about local y (bending in the x-z plane, stress ``My z / Iy``); ``Iz`` about local z.

References
----------
S. P. Timoshenko and J. N. Goodier, *Theory of Elasticity*, 3rd ed., McGraw-Hill 1970, §109
(torsion of a rectangular bar, Prandtl stress-function series).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.special import zeta

from flexure.fem._errors import ModelError

__all__ = [
    "GeneralSection",
    "RectangularSection",
    "rectangular_torsion_coefficients",
]

#: Catalan's constant, sum_{k>=0} (-1)^k / (2k+1)^2.
_CATALAN = 0.915965594177219015054603514932384110774
#: sum over odd n of n^-5 = (1 - 2^-5) zeta(5).
_ODD_ZETA5 = (31.0 / 32.0) * float(zeta(5.0))


@lru_cache(maxsize=4096)  # a network's beams share a few sections: each summed once
def rectangular_torsion_coefficients(a: float, b: float) -> tuple[float, float, float]:
    """Saint-Venant torsion coefficients of a solid ``a x b`` rectangle (Timoshenko & Goodier §109).

    With ``a`` the long and ``b`` the short side (swapped if given the other way round),

    * ``J = beta a b^3``, ``beta = (1/3)[1 - (192/pi^5)(b/a) sum_{n odd} tanh(n pi a/(2b))/n^5]``;
    * ``tau_max = T / (alpha a b^2)`` at mid-length of the long sides,
      ``alpha = beta / [1 - (8/pi^2) sum_{n odd} 1/(n^2 cosh(n pi a/(2b)))]``;
    * ``tau_short = T / (alpha_short a b^2)`` at mid-length of the short sides, with
      ``alpha_short = beta / [(8/pi^2) sum_{n odd} (-1)^((n-1)/2) tanh(n pi a/(2b))/n^2]``.

    The last one follows from the same stress function
    ``phi = G theta' [b^2/4 - y^2 - sum (8 b^2/(n pi)^3) (-1)^((n-1)/2) cos(n pi y/b)
    cosh(n pi x/b)/cosh(n pi a/(2b))]`` (x along the long side), ``tau = -d phi/dx`` at
    ``x = a/2, y = 0``. The series are summed as ``sum 1/n^5 - sum (1 - tanh)/n^5`` etc. so
    that every remaining sum converges exponentially; the result is exact to round-off.

    Parameters
    ----------
    a, b : float, m
        Side lengths (any order, both > 0).

    Returns
    -------
    beta, alpha, alpha_short : float
        Dimensionless coefficients.
    """
    if not (a > 0.0 and b > 0.0 and math.isfinite(a) and math.isfinite(b)):
        raise ModelError(f"rectangle sides must be positive and finite, got {a}, {b}")
    a, b = max(a, b), min(a, b)
    r = a / b
    n = np.arange(1.0, 400.0, 2.0)
    x = n * math.pi * r / 2.0
    em2 = np.exp(-2.0 * x)  # underflows harmlessly to 0
    one_minus_tanh = 2.0 * em2 / (1.0 + em2)
    sech = 2.0 * np.exp(-x) / (1.0 + em2)
    sign = np.where(((n - 1.0) / 2.0) % 2.0 == 0.0, 1.0, -1.0)
    s5 = _ODD_ZETA5 - float(np.sum(one_minus_tanh / n**5))
    beta = (1.0 - 192.0 / math.pi**5 / r * s5) / 3.0
    s_long = 1.0 - 8.0 / math.pi**2 * float(np.sum(sech / n**2))
    s_short = 8.0 / math.pi**2 * (_CATALAN - float(np.sum(sign * one_minus_tanh / n**2)))
    return beta, beta / s_long, beta / s_short


@dataclass(frozen=True)
class RectangularSection:
    """Solid rectangular section.

    Parameters
    ----------
    width : float, m
        Side along local y.
    thickness : float, m
        Side along local z.
    shear_coefficient : float
        Timoshenko shear coefficient ``kappa`` (shear area ``kappa A``); 5/6 by default.

    Attributes
    ----------
    area : float, m^2
    Iy : float, m^4
        ``width thickness^3 / 12`` (bending in the local x-z plane).
    Iz : float, m^4
        ``thickness width^3 / 12``.
    J : float, m^4
        Exact Saint-Venant torsion constant ``beta a b^3``.
    polar_inertia : float, m^4
        ``Iy + Iz`` (rotary inertia about the axis in the mass matrix).
    shear_area_y, shear_area_z : float, m^2
    beta, alpha, alpha_short : float
        See :func:`rectangular_torsion_coefficients`.
    """

    width: float
    thickness: float
    shear_coefficient: float = 5.0 / 6.0
    area: float = field(init=False)
    Iy: float = field(init=False)
    Iz: float = field(init=False)
    J: float = field(init=False)
    polar_inertia: float = field(init=False)
    shear_area_y: float = field(init=False)
    shear_area_z: float = field(init=False)
    beta: float = field(init=False)
    alpha: float = field(init=False)
    alpha_short: float = field(init=False)

    def __post_init__(self) -> None:
        b, h = float(self.width), float(self.thickness)
        beta, alpha, alpha_s = rectangular_torsion_coefficients(b, h)
        a_long, b_short = max(b, h), min(b, h)
        values = {
            "area": b * h,
            "Iy": b * h**3 / 12.0,
            "Iz": h * b**3 / 12.0,
            "J": beta * a_long * b_short**3,
            "polar_inertia": b * h * (b * b + h * h) / 12.0,
            "shear_area_y": self.shear_coefficient * b * h,
            "shear_area_z": self.shear_coefficient * b * h,
            "beta": beta,
            "alpha": alpha,
            "alpha_short": alpha_s,
        }
        for k, v in values.items():
            object.__setattr__(self, k, v)

    def torsion_shear_stress(self, torque: float) -> tuple[float, float]:
        """Saint-Venant shear stress at mid-long side and mid-short side.

        Parameters
        ----------
        torque : float, N m

        Returns
        -------
        tau_long, tau_short : float, Pa
            ``T/(alpha a b^2)`` (the maximum) and ``T/(alpha_short a b^2)``; zero at corners.
        """
        a, b = max(self.width, self.thickness), min(self.width, self.thickness)
        return torque / (self.alpha * a * b * b), torque / (self.alpha_short * a * b * b)


@dataclass(frozen=True)
class GeneralSection:
    """Section given by its properties (no stress recovery).

    Parameters
    ----------
    area : float, m^2
    Iy, Iz : float, m^4
        Second moments about local y and z.
    J : float, m^4
        Saint-Venant torsion constant.
    shear_area_y, shear_area_z : float or None, m^2
        Shear areas for the Timoshenko option; ``None`` means rigid in shear.
    polar_inertia : float or None, m^4
        Polar moment for rotary inertia; ``None`` means ``Iy + Iz``.
    """

    area: float
    Iy: float
    Iz: float
    J: float
    shear_area_y: float | None = None
    shear_area_z: float | None = None
    polar_inertia: float | None = None

    def __post_init__(self) -> None:
        for name in ("area", "Iy", "Iz", "J"):
            v = float(getattr(self, name))
            if not (v > 0.0 and math.isfinite(v)):
                raise ModelError(f"section {name} must be positive and finite, got {v}")
