"""Magnitudes of the pitch mechanism's torques (paper section III), optionally on a steady state."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flexure.dynamics._pitch import PitchParameters
from flexure.dynamics._results import PeriodicSolution

__all__ = ["PitchMagnitudes", "pitch_magnitudes"]


@dataclass(frozen=True)
class PitchMagnitudes:
    """Torque magnitudes of paper §III for the pitch mechanism, in N·m.

    Attributes
    ----------
    aero_torque : float
        Peak aerodynamic torque b L_w A ω p (paper: 2.5 µN·m).
    inertial_torque_bound : float
        Largest possible centrifugal torque m l² (Aω)²/2 (sin φ cos φ ≤ 1/2).
    inertial_torque_at_amplitude : float
        m l² (Aω)² |sin a cos a| at the pitch amplitude a (at mid-stroke).
    inertial_torque_without_cos : float
        m l² (Aω)² sin a -- the estimate without the cos φ lever factor, which
        reproduces the paper's "8 µN·m" at a = 45°.
    orbit_peak_inertial_torque : float or None
        max over a steady-state orbit of |m l² sin φ cos φ ψ̇²| (None without a solution).
    amplitude : float
        Pitch amplitude a in rad used (45° unless a solution is given).
    source : str
        ``"paper estimate"`` or ``"steady_state"``.
    """

    aero_torque: float
    inertial_torque_bound: float
    inertial_torque_at_amplitude: float
    inertial_torque_without_cos: float
    orbit_peak_inertial_torque: float | None
    amplitude: float
    source: str


def pitch_magnitudes(params: PitchParameters,
                     solution: PeriodicSolution | None = None) -> PitchMagnitudes:
    """Magnitudes of paper §III; with a steady-state ``solution`` its amplitude is used."""
    omega = 2.0 * math.pi * params.frequency
    rate = params.stroke_amplitude * omega
    aero = params.damping_coefficient * params.wing_arm * rate * params.wing_offset
    ml2 = params.mass * params.arm**2
    a = math.pi / 4 if solution is None else solution.amplitude
    orbit_peak = None
    if solution is not None:
        psi_dot = rate * np.cos(omega * solution.time)
        orbit_peak = float(np.max(np.abs(ml2 * np.sin(solution.angle) * np.cos(solution.angle)
                                         * psi_dot**2)))
    return PitchMagnitudes(
        aero_torque=aero,
        inertial_torque_bound=ml2 * rate**2 / 2.0,
        inertial_torque_at_amplitude=ml2 * rate**2 * abs(math.sin(a) * math.cos(a)),
        inertial_torque_without_cos=ml2 * rate**2 * math.sin(a),
        orbit_peak_inertial_torque=orbit_peak,
        amplitude=a,
        source="paper estimate" if solution is None else "steady_state",
    )

