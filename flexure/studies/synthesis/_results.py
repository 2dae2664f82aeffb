"""Result types of the synthesis: the target, the candidates, their verification."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from flexure._errors import DesignError
from flexure.design._file import design_to_dict
from flexure.design._materials import Material
from flexure.design._pivots import PivotDesign
from flexure.models._results import PivotAnalysis
from flexure.studies.synthesis._checks import Acceptance

if TYPE_CHECKING:
    from flexure.dynamics._resonance import ResonanceOptions

__all__ = ["SynthesisCandidate", "SynthesisResult", "SynthesisTarget", "Verification"]


@dataclass(frozen=True)
class SynthesisTarget:
    """What the synthesis aims at (SI units).

    Attributes
    ----------
    stiffness : float, N*m/rad
    measure : {"secant", "linear"}
        Secant T(angle) / angle, or the small-angle k_t.
    angle : float, rad
        Stroke angle at which stress (and the secant stiffness) is taken.
    allowable_stress : float, Pa
        Limit on the peak von Mises stress along the stroke.
    stress_basis : str
        Where the limit comes from, in words.
    thickness : float, m
    material : Material
    footprint : (float, float) or None, m
        Largest outline width (x) and height (y).
    tolerance : float
        Relative tolerance on the stiffness.
    transmission : ResonanceOptions or None
        The transmission whose operating loads the stress is checked under (the
        acceptance's "stress under the operating loads", as ``flexure report`` does);
        None: the paper's (``ResonanceOptions()``).
    """

    stiffness: float
    measure: str
    angle: float
    allowable_stress: float
    stress_basis: str
    thickness: float
    material: Material
    footprint: tuple[float, float] | None
    tolerance: float
    transmission: ResonanceOptions | None = None


def _transmission_dict(options: ResonanceOptions | None) -> dict[str, Any]:
    """The transmission of the operating-load check (None: the paper's), JSON-ready."""
    if options is None:
        from flexure.dynamics._resonance import ResonanceOptions

        options = ResonanceOptions()
    return {"z_max_m": options.z_max, "resonant_mass_kg": options.resonant_mass,
            "arm_m": options.arm, "wing_arm_m": options.wing_arm,
            "drive_frequency_Hz": options.drive_frequency}


@dataclass(frozen=True, eq=False)
class Verification:
    """A candidate re-analysed with a finer (or different) model.

    Attributes
    ----------
    model : str
        Which model and discretisation, in words.
    stiffness : float, N*m/rad
        The targeted measure.
    peak_von_mises : float, Pa
    stiffness_error : float
        stiffness / target - 1.
    stress_margin : float
        allowable / peak - 1 (>= 0 meets the limit).
    feasible : bool
        Within the tolerance and the stress limit.
    analysis : PivotAnalysis or None
    note : str
    """

    model: str
    stiffness: float
    peak_von_mises: float
    stiffness_error: float
    stress_margin: float
    feasible: bool
    analysis: PivotAnalysis | None = None
    note: str = ""


@dataclass(frozen=True, eq=False)
class SynthesisCandidate:
    """A geometry found by the search (numbers from the search model, SI).

    Attributes
    ----------
    design : PivotDesign
    family : str
    n_beams, n_branches : int
    stiffness, stiffness_linear, stiffness_secant : float, N*m/rad
    peak_von_mises : float, Pa
    stiffness_error : float
        stiffness / target - 1.
    stress_margin : float
        allowable / peak - 1.
    yield_safety_factor, fatigue_safety_factor : float or None
    footprint : (float, float), m
    area : float, m^2
        Footprint area (bounding box).
    feasible : bool
    evaluations : int
        FE analyses spent on this combination.
    message : str
        Optimiser message.
    verification : Verification or None
        The finer model's check (plate or fine beam), if run.
    acceptance : Acceptance or None
        Every check the report would make (``verify="auto"`` only; see
        :func:`flexure.studies.synthesis._acceptance.accept_design`).
    calibration : (float, float)
        (stiffness, stress) factors the search of this design aimed with:
        plate / beam-model ratios at the combination's previous design ((1, 1):
        not calibrated).  ``feasible`` is judged against the calibrated targets.
    """

    design: PivotDesign
    family: str
    n_beams: int
    n_branches: int
    stiffness: float
    stiffness_linear: float
    stiffness_secant: float
    peak_von_mises: float
    stiffness_error: float
    stress_margin: float
    yield_safety_factor: float | None
    fatigue_safety_factor: float | None
    footprint: tuple[float, float]
    area: float
    feasible: bool
    evaluations: int
    message: str
    verification: Verification | None = None
    calibration: tuple[float, float] = (1.0, 1.0)
    acceptance: Acceptance | None = None

    @property
    def accepted(self) -> bool:
        """Feasible in the search model, in its verification if verified, and passes
        every check of its :attr:`acceptance` (which must have run: a candidate of
        ``verify="beam"`` or ``"none"`` is never accepted, only feasible)."""
        return (self.feasible and (self.verification is None or self.verification.feasible)
                and self.acceptance is not None and self.acceptance.passed)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dict, unit-carrying keys."""
        v = self.verification
        return {
            "family": self.family, "n_beams": self.n_beams, "n_branches": self.n_branches,
            "feasible": self.feasible, "accepted": self.accepted,
            "calibration": {"stiffness_factor": self.calibration[0],
                            "stress_factor": self.calibration[1]},
            "stiffness_Nm_per_rad": self.stiffness,
            "stiffness_linear_Nm_per_rad": self.stiffness_linear,
            "stiffness_secant_Nm_per_rad": self.stiffness_secant,
            "stiffness_error": self.stiffness_error,
            "peak_von_mises_Pa": self.peak_von_mises, "stress_margin": self.stress_margin,
            "yield_safety_factor": self.yield_safety_factor,
            "fatigue_safety_factor": self.fatigue_safety_factor,
            "footprint_m": list(self.footprint), "footprint_area_m2": self.area,
            "evaluations": self.evaluations, "message": self.message,
            "design": design_to_dict(self.design),
            "verification": None if v is None else {
                "model": v.model, "stiffness_Nm_per_rad": v.stiffness,
                "peak_von_mises_Pa": v.peak_von_mises, "stiffness_error": v.stiffness_error,
                "stress_margin": v.stress_margin, "feasible": v.feasible, "note": v.note},
            "acceptance": None if self.acceptance is None else self.acceptance.as_dict(),
        }


@dataclass(frozen=True, eq=False)
class SynthesisResult:
    """Ranked candidates of a synthesis.

    Attributes
    ----------
    target : SynthesisTarget
    candidates : tuple of SynthesisCandidate
        Accepted ones first (ranked), then the others, closest to the targets
        first (by their verification where they have one).
    screened : tuple of (str, int, int, str)
        (family, n_beams, n_branches, reason) of the combinations the closed
        form ruled out or that were not searched.
    n_evaluations : int
        FE analyses in the search (verification not counted).
    rank_by : str
    calibration : (float, float)
        The best candidate's :attr:`SynthesisCandidate.calibration` ((1, 1) if
        none is accepted or no calibration was needed).
    """

    target: SynthesisTarget
    candidates: tuple[SynthesisCandidate, ...]
    screened: tuple[tuple[str, int, int, str], ...]
    n_evaluations: int
    rank_by: str
    calibration: tuple[float, float] = (1.0, 1.0)

    @property
    def feasible(self) -> tuple[SynthesisCandidate, ...]:
        """The candidates that meet the targets in the search model."""
        return tuple(c for c in self.candidates if c.feasible)

    @property
    def accepted(self) -> tuple[SynthesisCandidate, ...]:
        """The candidates that meet the targets in the search model and in their
        verification (if verified)."""
        return tuple(c for c in self.candidates if c.accepted)

    @property
    def best_feasible(self) -> SynthesisCandidate:
        """The best candidate feasible in the search model, accepted or not (the
        result of ``verify="none"`` or ``"beam"``: not checked against the fillet stress
        band, so not a design to cut without ``flexure report``).

        Raises
        ------
        DesignError
            No candidate meets the targets in the search model.
        """
        if self.feasible:
            return self.feasible[0]
        return self.best  # raises, with what came closest

    @property
    def best(self) -> SynthesisCandidate:
        """The best accepted candidate.

        Raises
        ------
        DesignError
            No candidate meets the targets, none that does passes its verification
            and acceptance checks, or none was checked (the message says which).
        """
        if self.accepted:
            return self.accepted[0]
        closest = self.candidates[0] if self.candidates else None
        acc = None if closest is None else closest.acceptance
        if closest is not None and closest.feasible and acc is not None:
            raise DesignError(
                f"no design passes the acceptance checks; closest: {closest.family} "
                f"n_beams={closest.n_beams}: {acc.summary()}", field="target")
        if closest is not None and closest.feasible and acc is None and (
                closest.verification is None or closest.verification.feasible):
            raise DesignError(
                "no design was checked against the fillet stress band and drift (verify="
                "'auto' does; the search's best is SynthesisResult.best_feasible)",
                field="verify")
        if closest is not None and closest.verification is not None \
                and math.isfinite(closest.verification.stiffness):
            v = closest.verification
            raise DesignError(
                f"no design meets the targets in the verification ({v.model}); closest: "
                f"{closest.family} n_beams={closest.n_beams} k_t error "
                f"{v.stiffness_error:+.2%}, stress margin {v.stress_margin:+.2%}"
                + (f" ({v.note})" if v.note else "")
                + " (relax the tolerance or the stress limit, or try larger fillets)",
                field="target")
        hint = "" if closest is None else (
            f"; closest: {closest.family} n_beams={closest.n_beams} k_t error "
            f"{closest.stiffness_error:+.2%}, stress margin {closest.stress_margin:+.2%}")
        raise DesignError("no design of the searched families meets the targets "
                          f"(relax the stress limit, the footprint or add families){hint}",
                          field="target")

    def export(self, out_dir: str | os.PathLike[str], formats: Sequence[str] = ("dxf",),
               name: str = "pivot", candidate: SynthesisCandidate | None = None
               ) -> list[Path]:
        """Write the best accepted design's files with :func:`flexure.export` (DXF by
        default), or ``candidate``'s (e.g. :attr:`best_feasible` of an unverified run)."""
        from flexure.io._export import export

        chosen = self.best if candidate is None else candidate
        return export(chosen.design, out_dir, formats=formats, name=name)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dict of the target and the candidates."""
        t = self.target
        return {
            "target": {
                "stiffness_Nm_per_rad": t.stiffness, "measure": t.measure,
                "angle_rad": t.angle, "allowable_stress_Pa": t.allowable_stress,
                "stress_basis": t.stress_basis, "thickness_m": t.thickness,
                "material": t.material.name, "temper": t.material.temper,
                "footprint_m": None if t.footprint is None else list(t.footprint),
                "tolerance": t.tolerance,
                "transmission": _transmission_dict(t.transmission)},
            "rank_by": self.rank_by,
            "best": None if not self.accepted else self.candidates.index(self.best),
            "calibration": {"stiffness_factor": self.calibration[0],
                            "stress_factor": self.calibration[1]},
            "n_evaluations": self.n_evaluations,
            "candidates": [c.as_dict() for c in self.candidates],
            "screened": [{"family": f, "n_beams": n, "n_branches": m, "reason": r}
                         for f, n, m, r in self.screened],
        }
