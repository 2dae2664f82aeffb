"""Passive wing-pitch mechanism of paper eq. (4).

    m l² φ̈ = −T(φ) + b L_w A ω cos(ωt) p + m l² sin φ cos φ (A ω cos ωt)²  [− c_s φ̇]

The wing strokes as ψ = A sin ωt; the second term is the aerodynamic torque of
the wing (force b L_w ψ̇ at offset p), the third the centrifugal torque of the
mass m at radius l.  ``b`` is derived from the paper's condition
``b L_w A ω = 1 mN`` at the nominal drive frequency and then held fixed.
An optional structural damping ``c_s = 2 ζ √(k I)`` is added (the paper has none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from flexure.dynamics._curve import (
    Spring,
    TorqueCurve,
    check_spring,
    small_angle_stiffness,
    spring_torque_and_slope,
)
from flexure.dynamics._options import check_frequency, check_positive

__all__ = ["PitchOscillator", "PitchParameters"]


@dataclass(frozen=True)
class PitchParameters:
    """Parameters of the pitch mechanism, paper eq. (4); defaults are the paper's.

    Attributes
    ----------
    mass : float
        Magnet mass m in kg (paper: 4 mg).
    arm : float
        Radius l of the mass from the pitch axis in m (paper: 5 mm).
    stiffness : float or TorqueCurve
        Pitch spring k in N·m/rad (paper: 20 µN·m/rad) or a torque curve.
    wing_arm : float
        Distance L_w of the wing's centre of pressure from the stroke axis, m (4 mm).
    wing_offset : float
        Distance p of the centre of pressure from the pitch axis, m (2.5 mm).
    stroke_amplitude : float
        Stroke amplitude A in rad (paper: 45°).
    frequency : float
        Drive (stroke) frequency in Hz (paper: 70 Hz).
    aero_force : float
        Peak aerodynamic force b L_w A ω at ``frequency`` in N (paper: 1 mN);
        defines b unless ``damping`` is given.
    damping : float or None
        Wing damping coefficient b in N·s/m; None = derived from ``aero_force``.
    damping_ratio : float
        Structural damping ratio ζ of the pitch spring (default 0, as the paper).
    extra_inertia : float
        Rotary inertia about the pitch axis in kg·m² added to m l² (wing, spring).
    """

    mass: float = 4e-6
    arm: float = 5e-3
    stiffness: Spring = 20e-6
    wing_arm: float = 4e-3
    wing_offset: float = 2.5e-3
    stroke_amplitude: float = math.pi / 4
    frequency: float = 70.0
    aero_force: float = 1e-3
    damping: float | None = None
    damping_ratio: float = 0.0
    extra_inertia: float = 0.0

    def __post_init__(self) -> None:
        check_positive(self.mass, "mass", "kg")
        check_positive(self.arm, "arm", "m")
        check_spring(self.stiffness)
        check_positive(self.wing_arm, "wing_arm", "m")
        check_positive(self.wing_offset, "wing_offset", "m", allow_zero=True)
        check_positive(self.stroke_amplitude, "stroke_amplitude", "rad", allow_zero=True)
        check_frequency(self.frequency, "frequency")
        check_positive(self.aero_force, "aero_force", "N", allow_zero=True)
        if self.damping is not None:
            check_positive(self.damping, "damping", "N*s/m", allow_zero=True)
        check_positive(self.damping_ratio, "damping_ratio", "(dimensionless)", allow_zero=True)
        check_positive(self.extra_inertia, "extra_inertia", "kg*m^2", allow_zero=True)

    @property
    def inertia(self) -> float:
        """m l² + I_extra in kg·m²."""
        return self.mass * self.arm**2 + self.extra_inertia

    @property
    def natural_frequency(self) -> float:
        """√(k/I)/2π in Hz (without the centrifugal softening)."""
        return math.sqrt(small_angle_stiffness(self.stiffness) / self.inertia) / (2.0 * math.pi)

    @property
    def drive_frequency(self) -> float:
        """The stroke frequency in Hz."""
        return float(self.frequency)

    @property
    def damping_coefficient(self) -> float:
        """b in N·s/m: given, or aero_force / (L_w A ω) at ``frequency``."""
        if self.damping is not None:
            return float(self.damping)
        denom = self.wing_arm * self.stroke_amplitude * 2.0 * math.pi * self.frequency
        return self.aero_force / denom if denom > 0 else 0.0

    def resolved(self) -> PitchParameters:
        """Copy with b fixed to a number (held during sweeps and tuning)."""
        return replace(self, damping=self.damping_coefficient)

    def with_frequency(self, frequency: float) -> PitchParameters:
        """Copy driven at ``frequency`` (Hz) with b held at its current value."""
        return replace(self, damping=self.damping_coefficient, frequency=frequency)


class PitchOscillator:
    """Eq. (4) in the phase τ = ωt, as used by the shooting and continuation solvers."""

    kind = "pitch"

    def __init__(self, params: PitchParameters) -> None:
        self.params = params
        self.inertia = params.inertia
        self.spring = params.stiffness
        self.k0 = small_angle_stiffness(params.stiffness)
        self.c = 2.0 * params.damping_ratio * math.sqrt(self.k0 * self.inertia)
        # b L_w A p: aerodynamic torque per unit ω
        self.aero = params.damping_coefficient * params.wing_arm * params.stroke_amplitude \
            * params.wing_offset
        self.amp = params.stroke_amplitude
        self.centri = params.mass * params.arm**2   # m l² of the centrifugal term
        self.max_angle = (params.stiffness.max_angle
                          if isinstance(params.stiffness, TorqueCurve)
                          and not params.stiffness.extrapolate else math.inf)

    def _spring(self, th: float) -> tuple[float, float]:
        if isinstance(self.spring, TorqueCurve):
            return self.spring.torque_and_slope(th)
        return self.spring * th, self.spring

    def partials(self, tau: float, th: float, v: float,
                 omega: float) -> tuple[float, float, float, float]:
        """φ̈ (rad/s²) and its partials ∂/∂φ, ∂/∂φ̇, ∂/∂ω at fixed phase τ."""
        torque, slope = self._spring(th)
        cs = math.cos(tau)
        rate2 = (self.amp * omega * cs) ** 2            # ψ̇²
        sc = math.sin(th) * math.cos(th)
        inv = 1.0 / self.inertia
        acc = (-torque - self.c * v + self.aero * omega * cs + self.centri * sc * rate2) * inv
        a_th = (-slope + self.centri * math.cos(2.0 * th) * rate2) * inv
        a_v = -self.c * inv
        a_om = (self.aero * cs + self.centri * sc * 2.0 * rate2 / omega) * inv
        return acc, a_th, a_v, a_om

    def partials_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                       v: NDArray[np.float64], omega: float) -> tuple[NDArray[np.float64], ...]:
        """Vectorised :meth:`partials`: φ̈, ∂φ̈/∂φ, ∂φ̈/∂φ̇ at arrays τ, φ (rad), φ̇ (rad/s).

        All arrays share one shape (n,); returns three arrays of that shape (s⁻², s⁻², s⁻¹).
        """
        torque, slope = spring_torque_and_slope(self.spring, th)
        cs = np.cos(tau)
        rate2 = (self.amp * omega * cs) ** 2
        sc = np.sin(th) * np.cos(th)
        inv = 1.0 / self.inertia
        acc = (-torque - self.c * v + self.aero * omega * cs + self.centri * sc * rate2) * inv
        a_th = (-slope + self.centri * np.cos(2.0 * th) * rate2) * inv
        a_v = np.full_like(acc, -self.c * inv)
        return acc, a_th, a_v

    def powers_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                     v: NDArray[np.float64], omega: float
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Vectorised :meth:`powers` (W) at arrays τ, φ (rad), φ̇ (rad/s) of one shape."""
        cs = np.cos(tau)
        torque = self.aero * omega * cs + self.centri * np.sin(th) * np.cos(th) \
            * (self.amp * omega * cs) ** 2
        return torque * v, self.c * v * v

    def powers(self, tau: float, th: float, v: float, omega: float) -> tuple[float, float]:
        """(power of the aerodynamic + centrifugal torques, power dissipated by c_s) in W."""
        cs = math.cos(tau)
        torque = self.aero * omega * cs + self.centri * math.sin(th) * math.cos(th) \
            * (self.amp * omega * cs) ** 2
        return torque * v, self.c * v * v

    def drive(self, tau: float) -> float:
        """Stroke angle ψ = A sin τ in rad."""
        return self.amp * math.sin(tau)

    def linear_guess(self, omega: float) -> tuple[float, float]:
        """(φ, φ̇) at τ = 0 of the linearised, averaged equation (parametric term dropped)."""
        k_eff = self.k0 - self.centri * (self.amp * omega) ** 2 / 2.0
        th = complex(0.0, self.aero * omega) / complex(k_eff - self.inertia * omega**2,
                                                       self.c * omega)
        return th.imag, (th * 1j * omega).imag


