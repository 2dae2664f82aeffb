"""Results of the acceptance checks of a synthesised candidate (:mod:`._acceptance`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from flexure.models._stress import StressEstimate

__all__ = ["Acceptance", "AcceptanceCheck"]


@dataclass(frozen=True)
class AcceptanceCheck:
    """One check of :func:`accept_design`.

    Attributes
    ----------
    name : str
        ``"stiffness"``, ``"fillet stress"``, ``"stress under the operating loads"``,
        ``"fillet stress (3D)"``, ``"stress under the operating loads (3D)"``,
        ``"yield safety"``, ``"fatigue safety"`` (and their ``" (3D)"`` twins),
        ``"axis drift"`` or ``"manufacturable"``.
    passed : bool
    value : float or None
        The checked figure in SI (N*m/rad, Pa, m; a safety factor for the strengths),
        None for a yes/no check.
    limit : str
        The criterion, in words with its numbers.
    source : str
        The model and mesh that produced ``value``.
    """

    name: str
    passed: bool
    value: float | None
    limit: str
    source: str

    def as_dict(self) -> dict[str, Any]:
        unit = {"stiffness": "_Nm_per_rad", "fillet stress": "_Pa",
                "stress under the operating loads": "_Pa",
                "fillet stress (3D)": "_Pa", "stress under the operating loads (3D)": "_Pa",
                "axis drift": "_m"}
        return {"name": self.name, "passed": self.passed,
                f"value{unit.get(self.name, '')}": self.value, "limit": self.limit,
                "source": self.source}


@dataclass(frozen=True, eq=False)
class Acceptance:
    """The checks of one candidate (:func:`accept_design`).

    Attributes
    ----------
    checks : tuple of AcceptanceCheck
    stiffness : float, N*m/rad
        The targeted measure at the target angle (nan if not computed).
    torque : float, N*m
        Torque at the target angle (plate k_t x the beam's secant / linear ratio x angle).
    stress_upper : float, Pa
        Upper bound of the fillet stress, scaled by ``stress_ratio`` (nan if none).
    stress_ratio : float
        Beam network's nonlinear / linear peak stress at the target angle, at least 1.
    stress : StressEstimate or None
        The plate's fillet study.
    axis_drift : float, m
    operating_scale : float
        The operating loads' scale applied to the stress's upper bound, at least 1 (nan
        if not computed).
    """

    checks: tuple[AcceptanceCheck, ...]
    stiffness: float = math.nan
    torque: float = math.nan
    stress_upper: float = math.nan
    stress_ratio: float = math.nan
    stress: StressEstimate | None = None
    axis_drift: float = math.nan
    operating_scale: float = math.nan

    @property
    def passed(self) -> bool:
        """All checks passed (and there are checks)."""
        return bool(self.checks) and all(c.passed for c in self.checks)

    @property
    def failed(self) -> tuple[AcceptanceCheck, ...]:
        return tuple(c for c in self.checks if not c.passed)

    def summary(self) -> str:
        """One line: "accepted" or the failed checks with their figures."""
        if self.passed:
            return "accepted: " + ", ".join(c.name for c in self.checks) + " pass"
        return "rejected: " + "; ".join(f"{c.name} ({c.limit})" for c in self.failed)

    def as_dict(self) -> dict[str, Any]:
        def num(x: float) -> float | None:
            return x if math.isfinite(x) else None

        return {"passed": self.passed, "stiffness_Nm_per_rad": num(self.stiffness),
                "torque_Nm": num(self.torque), "stress_upper_Pa": num(self.stress_upper),
                "nonlinear_stress_ratio": num(self.stress_ratio),
                "operating_loads_scale": num(self.operating_scale),
                "axis_drift_m": num(self.axis_drift),
                "checks": [c.as_dict() for c in self.checks]}
