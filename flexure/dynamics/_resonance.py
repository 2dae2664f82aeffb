"""Feed a pivot analysis into the paper's stroke model (eq. 1-2): amplitude, frequency, mass."""

from __future__ import annotations

import math
from dataclasses import dataclass

from flexure._errors import DesignError, FlexureError
from flexure._progress import Progress, notify, within
from flexure.dynamics._curve import TorqueCurve
from flexure.dynamics._resonance_options import ResonanceOptions
from flexure.dynamics._results import PeriodicSolution
from flexure.dynamics._shooting import steady_state
from flexure.dynamics._stroke import StrokeParameters
from flexure.dynamics._tuning import tune_amplitude
from flexure.models._results import PivotAnalysis

__all__ = ["ResonanceOptions", "ResonanceSummary", "resonance", "torque_curve"]


@dataclass(frozen=True, eq=False)
class ResonanceSummary:
    """Steady-state stroke of the pivot in the paper's transmission.

    Always from a converged periodic orbit (shooting): :func:`resonance` raises
    ``fem.ConvergenceError`` otherwise, so no flag says so.

    Attributes
    ----------
    frequency : float, Hz
        Drive frequency.
    natural_frequency : float, Hz
        sqrt(k_t / I) / 2 pi with I = m_r L^2 (+ the pivot's inertia).
    stroke_amplitude : float, rad
        Steady-state max |theta| (periodic orbit found by shooting).
    resonant_mass : float, kg
        m_r used.
    mass_for_target : float or None, kg
        m_r that gives ``target_amplitude`` at the drive frequency.
    target_amplitude : float or None, rad
    extrapolated : bool
        The orbit went beyond the analysed angle, where the torque curve is
        continued with its end tangent.
    stability : str
    solution : PeriodicSolution
    """

    frequency: float
    natural_frequency: float
    stroke_amplitude: float
    resonant_mass: float
    mass_for_target: float | None
    target_amplitude: float | None
    extrapolated: bool
    stability: str
    solution: PeriodicSolution
    note: str = ""


def torque_curve(analysis: PivotAnalysis) -> TorqueCurve:
    """The analysed torque-angle curve as a nonlinear spring (linear beyond its end)."""
    return TorqueCurve(analysis.curve.angles, analysis.curve.torques, extrapolate=True)


def resonance(analysis: PivotAnalysis, options: ResonanceOptions | None = None, *,
              progress: Progress | None = None) -> ResonanceSummary:
    """Steady-state stroke of the pivot's torque curve in the paper's eq. (1).

    Parameters
    ----------
    analysis : PivotAnalysis
    options : ResonanceOptions, optional
    progress : Progress, optional
        Stage ``"stroke model"`` (the steady state), then with a target amplitude
        ``"stroke model: tuning the mass"`` (:func:`tune_amplitude`).

    Raises
    ------
    fem.ConvergenceError
        The shooting solve did not converge.
    """
    opt = options or ResonanceOptions()
    spring = torque_curve(analysis)
    extra = (analysis.rotary_inertia or 0.0) if opt.include_pivot_inertia else 0.0
    mass = opt.resonant_mass
    if opt.drive_frequency is not None:
        omega = 2 * math.pi * opt.drive_frequency
        mass = (analysis.stiffness_linear / omega**2 - extra) / opt.arm**2
        if mass <= 0:
            raise DesignError(
                f"drive_frequency = {opt.drive_frequency:.6g} Hz is above the pivot's own "
                "resonance: no resonant mass can tune it", field="drive_frequency")
    params = StrokeParameters(z_max=opt.z_max, mass=mass, arm=opt.arm, stiffness=spring,
                              wing_arm=opt.wing_arm, frequency=opt.drive_frequency,
                              extra_inertia=extra)
    notify(progress, "stroke model", 0, 1)
    sol = steady_state(params, opt.integration)
    notify(progress, "stroke model", 1, 1)
    target_mass: float | None = None
    note = ""
    if opt.target_amplitude is not None:
        try:
            tuned = tune_amplitude(params, opt.target_amplitude, "mass", options=opt.integration,
                                   progress=within(progress, "stroke model"))
            target_mass = tuned.value
        except FlexureError as exc:  # no crossing in the search range
            note = f"no m_r gives {math.degrees(opt.target_amplitude):.4g} deg: {exc}"
    return ResonanceSummary(
        frequency=params.drive_frequency,
        natural_frequency=params.natural_frequency,
        stroke_amplitude=sol.amplitude,
        resonant_mass=mass,
        mass_for_target=target_mass,
        target_amplitude=opt.target_amplitude,
        extrapolated=bool(sol.amplitude > analysis.max_rotation),
        stability=sol.stability,
        solution=sol,
        note=note,
    )
