"""Result records of the dynamics solvers (frozen; SI; every number labelled by its source).

``source`` is ``"steady_state"`` for numbers from a converged periodic orbit
(shooting) and ``"transient"`` for numbers read off a time simulation from rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexure.dynamics._pitch import PitchParameters
from flexure.dynamics._stroke import StrokeParameters

__all__ = ["EnergyBalance", "Parameters", "PeriodicSolution", "TransientResult"]

#: Parameters of either model.
Parameters = StrokeParameters | PitchParameters


@dataclass(frozen=True)
class EnergyBalance:
    """Work balance over one steady-state period (J).

    ``input_work`` is ∮ Q_drive θ̇ dt, the work of the drive torques of the
    equation of motion (eq. 1: −b L_w ż cos θ − m_r L cos θ z̈; eq. 4: the
    aerodynamic and centrifugal torques); ``dissipated_work`` is ∮ c θ̇² dt
    (eq. 1: c = b L_w²; eq. 4: c = c_s).  The spring and inertia store no net
    energy over a period, so the two are equal on a periodic orbit.
    """

    input_work: float
    dissipated_work: float
    relative_error: float
    source: str = "steady_state"


@dataclass(frozen=True, eq=False)
class PeriodicSolution:
    """Periodic steady state found by harmonic balance or shooting (Newton either way).

    Attributes
    ----------
    model : str
        ``"stroke"`` (eq. 1) or ``"pitch"`` (eq. 4).
    parameters : StrokeParameters or PitchParameters
        Resolved parameters (b and the drive frequency as numbers).
    frequency : float
        Drive frequency in Hz.
    initial_state : ndarray, shape (2,)
        (θ in rad, θ̇ in rad/s) at t = 0, the phase where the drive is
        z = z_max sin ωt (stroke) or ψ = A sin ωt (pitch).
    time : ndarray, shape (n,)
        Sample times over one period in s, ``[0, T)``.
    angle, rate : ndarray, shape (n,)
        θ (rad) and θ̇ (rad/s) at ``time``.
    drive : ndarray, shape (n,)
        z (m, stroke) or ψ (rad, pitch) at ``time``.
    amplitude : float
        max |θ| over the orbit in rad (the "±" stroke or pitch angle).
    peak_to_peak : float
        max θ − min θ in rad.
    harmonic_amplitude, harmonic_phase : float
        First harmonic θ₁ = a₁ sin(ωt + phase), a₁ in rad, phase in rad.
    residual : float
        max(|Δθ| rad, |Δθ̇|/ω) of the period map at the solution (rad).
    iterations : int
        Newton iterations used.
    monodromy : ndarray, shape (2, 2)
        Jacobian of the period map (state transition over one period).
    multipliers : ndarray, shape (2,), complex
        Floquet multipliers (eigenvalues of the monodromy).
    stability : str
        ``"stable"`` (all |μ| < 1), ``"unstable"`` (some |μ| > 1) or
        ``"marginal"`` (|μ| = 1 within 1e-6, e.g. the undamped pitch model).
    input_work, dissipated_work : float
        Work per period in J, see :class:`EnergyBalance`.
    rtol, atol : float
        Integration tolerances of the shooting (used when ``solver`` is
        ``"shooting"``).
    source : str
        Always ``"steady_state"``.
    solver : str
        ``"harmonic_balance"`` (Fourier collocation; ``residual`` is then the
        last Newton correction or the spectral tail, whichever is larger) or
        ``"shooting"`` (``residual`` from the period map).
    """

    model: str
    parameters: Parameters
    frequency: float
    initial_state: NDArray[np.float64]
    time: NDArray[np.float64]
    angle: NDArray[np.float64]
    rate: NDArray[np.float64]
    drive: NDArray[np.float64]
    amplitude: float
    peak_to_peak: float
    harmonic_amplitude: float
    harmonic_phase: float
    residual: float
    iterations: int
    monodromy: NDArray[np.float64]
    multipliers: NDArray[np.complex128]
    stability: str
    input_work: float
    dissipated_work: float
    rtol: float
    atol: float
    source: str = "steady_state"
    solver: str = "shooting"

    @property
    def stable(self) -> bool:
        """True if every Floquet multiplier lies strictly inside the unit circle."""
        return self.stability == "stable"

    @property
    def period(self) -> float:
        """Drive period in s."""
        return 1.0 / self.frequency

    def energy_balance(self) -> EnergyBalance:
        """Input and dissipated work over the period and their relative mismatch.

        The mismatch is divided by the dissipated work; without dissipation
        (undamped pitch model) by the peak kinetic energy ½ I max θ̇² instead.
        """
        scale = abs(self.dissipated_work)
        if scale == 0.0:
            scale = 0.5 * self.parameters.inertia * float(np.max(self.rate**2))
        err = abs(self.input_work - self.dissipated_work) / scale if scale > 0 else 0.0
        return EnergyBalance(self.input_work, self.dissipated_work, err)


@dataclass(frozen=True, eq=False)
class TransientResult:
    """Time simulation from rest (θ = θ̇ = 0 at t = 0).

    Attributes
    ----------
    model : str
        ``"stroke"`` or ``"pitch"``.
    parameters : StrokeParameters or PitchParameters
        Resolved parameters.
    frequency : float
        Drive frequency in Hz.
    time : ndarray, shape (n,)
        Sample times in s from 0 to ``periods``/f.
    angle, rate : ndarray, shape (n,)
        θ (rad), θ̇ (rad/s).
    drive : ndarray, shape (n,)
        z (m) or ψ (rad).
    periods : int
        Number of drive periods simulated.
    amplitude_last_period : float
        max |θ| over the last period in rad (a transient number, not a steady state).
    final_state : ndarray, shape (2,)
        (θ rad, θ̇ rad/s) at the end, i.e. at drive phase 0.
    rtol, atol : float
        Integration tolerances used.
    source : str
        Always ``"transient"``.
    """

    model: str
    parameters: Parameters
    frequency: float
    time: NDArray[np.float64]
    angle: NDArray[np.float64]
    rate: NDArray[np.float64]
    drive: NDArray[np.float64]
    periods: int
    amplitude_last_period: float
    final_state: NDArray[np.float64]
    rtol: float
    atol: float
    source: str = "transient"
