"""Stroke transmission: the linearly driven torsional pendulum of paper eq. (1).

    I θ̈ = −T(θ) − b L_w² θ̇ − b L_w ż cos θ − m_r L cos θ z̈,   z = z_max sin ωt

with ``I = m_r L² + I_extra`` and ``T(θ) = k_t θ`` or a :class:`TorqueCurve`.
The default damping coefficient is the paper's estimate, eq. (2),
``b = 1.5 mN / (L_w ω π/3 + z_max ω)``, evaluated at the natural frequency
``ω_n = √(k_t/I)`` (the paper's drive frequency) and then held fixed -- it is a
property of the wing, so it does not change when the drive frequency is swept
or the mass is retuned.  Everything is SI.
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

__all__ = ["PAPER_PEAK_FORCE", "StrokeMagnitudes", "StrokeParameters", "paper_damping",
           "stroke_magnitudes"]

#: Peak aerodynamic force per wing assumed by the paper for eq. (2): 1.5 mN.
PAPER_PEAK_FORCE = 1.5e-3


def paper_damping(wing_arm: float, z_max: float, angular_frequency: float,
                  peak_force: float = PAPER_PEAK_FORCE, amplitude: float = math.pi / 3) -> float:
    """Damping coefficient b in N·s/m from paper eq. (2).

    ``b = F_peak / (L_w ω A + z_max ω)`` with ``F_peak = 1.5 mN`` and the
    stroke amplitude ``A = π/3`` (60°): the peak wing speed at the centre of
    pressure times b gives the assumed peak aerodynamic force.
    """
    return peak_force / (wing_arm * angular_frequency * amplitude + z_max * angular_frequency)


@dataclass(frozen=True)
class StrokeParameters:
    """Parameters of the stroke transmission, paper eq. (1); defaults are the paper's.

    Attributes
    ----------
    z_max : float
        Actuator (pivot) displacement amplitude in m (paper: 0.8 mm).
    mass : float
        Resonant mass m_r in kg (paper: 2 mg).
    arm : float
        Radius L of the resonant mass in m (paper: 2.5 mm).
    stiffness : float or TorqueCurve
        Torsional spring: k_t in N·m/rad (paper: 20 µN·m/rad) or a nonlinear
        torque-angle curve.
    wing_arm : float
        Radius L_w of the wing's centre of pressure in m (paper: 4.4 mm).
    damping : float or None
        Damping coefficient b in N·s/m; None = paper eq. (2) at ω_n.
    frequency : float or None
        Drive frequency in Hz; None = the natural frequency √(k_t/I)/2π, the
        paper's choice.
    extra_inertia : float
        Rotary inertia in kg·m² added to m_r L² (e.g. the spring's own,
        distributed mass); it adds to I but not to the inertial forcing term.
    """

    z_max: float = 0.8e-3
    mass: float = 2e-6
    arm: float = 2.5e-3
    stiffness: Spring = 20e-6
    wing_arm: float = 4.4e-3
    damping: float | None = None
    frequency: float | None = None
    extra_inertia: float = 0.0

    def __post_init__(self) -> None:
        check_positive(self.z_max, "z_max", "m", allow_zero=True)
        check_positive(self.mass, "mass", "kg")
        check_positive(self.arm, "arm", "m")
        check_spring(self.stiffness)
        check_positive(self.wing_arm, "wing_arm", "m")
        if self.damping is not None:
            check_positive(self.damping, "damping", "N*s/m", allow_zero=True)
        if self.frequency is not None:
            check_frequency(self.frequency, "frequency")
        check_positive(self.extra_inertia, "extra_inertia", "kg*m^2", allow_zero=True)

    @property
    def inertia(self) -> float:
        """Rotary inertia I = m_r L² + I_extra in kg·m²."""
        return self.mass * self.arm**2 + self.extra_inertia

    @property
    def natural_frequency(self) -> float:
        """Small-angle natural frequency √(k_t/I)/2π in Hz."""
        return math.sqrt(small_angle_stiffness(self.stiffness) / self.inertia) / (2.0 * math.pi)

    @property
    def drive_frequency(self) -> float:
        """Drive frequency in Hz (the natural frequency when ``frequency`` is None)."""
        return self.natural_frequency if self.frequency is None else float(self.frequency)

    @property
    def damping_coefficient(self) -> float:
        """b in N·s/m: the given value, or paper eq. (2) at ω_n."""
        if self.damping is not None:
            return float(self.damping)
        omega_n = 2.0 * math.pi * self.natural_frequency
        return paper_damping(self.wing_arm, self.z_max, omega_n)

    def resolved(self) -> StrokeParameters:
        """Copy with b and the drive frequency fixed to numbers (held during sweeps/tuning)."""
        return replace(self, damping=self.damping_coefficient, frequency=self.drive_frequency)

    def with_frequency(self, frequency: float) -> StrokeParameters:
        """Copy driven at ``frequency`` (Hz), with b fixed at its current value."""
        return replace(self, damping=self.damping_coefficient, frequency=frequency)


class StrokeOscillator:
    """Eq. (1) in the phase τ = ωt, as used by the shooting and continuation solvers."""

    kind = "stroke"

    def __init__(self, params: StrokeParameters) -> None:
        self.params = params
        self.inertia = params.inertia
        self.spring = params.stiffness
        self.k0 = small_angle_stiffness(params.stiffness)
        self.b = params.damping_coefficient
        self.c = self.b * params.wing_arm**2          # angular damping b L_w², N·m·s/rad
        self.bl = self.b * params.wing_arm * params.z_max     # b L_w z_max
        self.ml = params.mass * params.arm * params.z_max     # m_r L z_max
        self.max_angle = (params.stiffness.max_angle
                          if isinstance(params.stiffness, TorqueCurve)
                          and not params.stiffness.extrapolate else math.inf)

    def _spring(self, th: float) -> tuple[float, float]:
        if isinstance(self.spring, TorqueCurve):
            return self.spring.torque_and_slope(th)
        return self.spring * th, self.spring

    def partials(self, tau: float, th: float, v: float,
                 omega: float) -> tuple[float, float, float, float]:
        """θ̈ (rad/s²) and its partials ∂/∂θ, ∂/∂θ̇, ∂/∂ω at fixed phase τ."""
        torque, slope = self._spring(th)
        ct, st = math.cos(th), math.sin(th)
        cs, sn = math.cos(tau), math.sin(tau)
        # −b L_w ż cos θ − m_r L cos θ z̈ with ż = z_max ω cos τ, z̈ = −z_max ω² sin τ
        drive = -self.bl * omega * cs + self.ml * omega * omega * sn
        inv = 1.0 / self.inertia
        acc = (-torque - self.c * v + drive * ct) * inv
        a_th = (-slope - drive * st) * inv
        a_v = -self.c * inv
        a_om = (-self.bl * cs + 2.0 * self.ml * omega * sn) * ct * inv
        return acc, a_th, a_v, a_om

    def partials_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                       v: NDArray[np.float64], omega: float) -> tuple[NDArray[np.float64], ...]:
        """Vectorised :meth:`partials`: θ̈, ∂θ̈/∂θ, ∂θ̈/∂θ̇ at arrays τ, θ (rad), θ̇ (rad/s).

        All arrays share one shape (n,); returns three arrays of that shape (s⁻², s⁻², s⁻¹).
        """
        torque, slope = spring_torque_and_slope(self.spring, th)
        ct, st = np.cos(th), np.sin(th)
        drive = -self.bl * omega * np.cos(tau) + self.ml * omega * omega * np.sin(tau)
        inv = 1.0 / self.inertia
        acc = (-torque - self.c * v + drive * ct) * inv
        a_th = (-slope - drive * st) * inv
        a_v = np.full_like(acc, -self.c * inv)
        return acc, a_th, a_v

    def powers_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                     v: NDArray[np.float64], omega: float
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Vectorised :meth:`powers` (W) at arrays τ, θ (rad), θ̇ (rad/s) of one shape."""
        drive = -self.bl * omega * np.cos(tau) + self.ml * omega * omega * np.sin(tau)
        return drive * np.cos(th) * v, self.c * v * v

    def powers(self, tau: float, th: float, v: float, omega: float) -> tuple[float, float]:
        """(input power of the base-excitation torques, power dissipated by b L_w² θ̇) in W."""
        drive = -self.bl * omega * math.cos(tau) + self.ml * omega * omega * math.sin(tau)
        return drive * math.cos(th) * v, self.c * v * v

    def drive(self, tau: float) -> float:
        """Pivot displacement z in m at phase τ."""
        return self.params.z_max * math.sin(tau)

    def linear_guess(self, omega: float) -> tuple[float, float]:
        """Initial state (θ, θ̇) at τ = 0 of the linearised (cos θ ≈ 1) steady state."""
        fh = complex(self.ml * omega**2, -self.bl * omega)
        th = fh / complex(self.k0 - self.inertia * omega**2, self.c * omega)
        return th.imag, (th * 1j * omega).imag


@dataclass(frozen=True)
class StrokeMagnitudes:
    """Force and torque magnitudes of the paper's design argument (§II-A), SI.

    Attributes
    ----------
    inertial_force : float
        m_r ω² L in N (paper: ≈ 8 mN).
    inertial_torque : float
        m_r ω² L² in N·m (paper: ≈ 20 µN·m).
    damping_force : float
        b (L_w ω A + z_max ω) in N, the peak wing-damping force (1.5 mN by eq. (2)).
    damping_torque : float
        damping_force · L_w in N·m.
    force_ratio, torque_ratio : float
        Inertial over damping.
    amplitude : float
        Stroke amplitude A in rad used for the damping estimate.
    source : str
        ``"paper estimate"`` (A = 60°) or ``"steady_state"`` (A from a solve).
    """

    inertial_force: float
    inertial_torque: float
    damping_force: float
    damping_torque: float
    force_ratio: float
    torque_ratio: float
    amplitude: float
    source: str


def stroke_magnitudes(params: StrokeParameters, amplitude: float | None = None) -> StrokeMagnitudes:
    """Magnitudes of paper §II-A at the drive frequency; ``amplitude`` in rad (default 60°)."""
    omega = 2.0 * math.pi * params.drive_frequency
    a = math.pi / 3 if amplitude is None else float(amplitude)
    f_in = params.mass * omega**2 * params.arm
    t_in = f_in * params.arm
    b = params.damping_coefficient
    f_d = b * (params.wing_arm * omega * a + params.z_max * omega)
    t_d = f_d * params.wing_arm
    return StrokeMagnitudes(
        inertial_force=f_in, inertial_torque=t_in, damping_force=f_d, damping_torque=t_d,
        force_ratio=f_in / f_d if f_d > 0 else math.inf,
        torque_ratio=t_in / t_d if t_d > 0 else math.inf,
        amplitude=a, source="paper estimate" if amplitude is None else "steady_state",
    )
