"""Pitch mechanism, paper eq. (4) and §III."""

from __future__ import annotations

import math

import numpy as np

from flexure.dynamics import (
    IntegrationOptions,
    PitchParameters,
    pitch_magnitudes,
    steady_state,
    transient,
    tune_amplitude,
)
from tests.dynamics._reference import integrate, linear_closed_form


def eq4_rhs(m, arm, k, aero_torque_per_omega, amp, omega, c=0.0):
    """Paper eq. (4) (+ c φ̇) in real time, written out independently (arm = l)."""
    def f(t, y):
        phi, v = y
        rate = amp * omega * math.cos(omega * t)
        return [v, (-k * phi - c * v + aero_torque_per_omega * omega * math.cos(omega * t)
                    + m * arm * math.sin(phi) * rate**2 * arm * math.cos(phi)) / (m * arm**2)]
    return f


def test_paper_magnitudes():
    # paper §III: b L_w A ω = 1 mN, so the peak aerodynamic torque b L_w A ω p = 2.5 µN·m
    p = PitchParameters()
    omega = 2 * math.pi * 70.0
    b = p.damping_coefficient
    assert abs(b * 4e-3 * (math.pi / 4) * omega - 1e-3) < 1e-15
    mag = pitch_magnitudes(p)
    assert abs(mag.aero_torque - 2.5e-6) < 1e-18
    # paper's "8 µN·m" peak inertial torque: m l² (Aω)² sin 45° = 8.4 µN·m (without the
    # cos φ factor of eq. 4); with it the centrifugal term cannot exceed m l² (Aω)²/2.
    rate2 = (math.pi / 4 * omega) ** 2
    assert abs(mag.inertial_torque_without_cos - 4e-6 * 25e-6 * rate2 * math.sin(math.pi / 4)) \
        < 1e-18
    assert abs(mag.inertial_torque_bound - 4e-6 * 25e-6 * rate2 / 2) < 1e-18
    assert abs(mag.inertial_torque_without_cos - 8e-6) < 0.06 * 8e-6


def test_paper_set_up_steady_state_is_periodic_and_symmetric():
    # the paper's set-up (m = 4 mg, 70 Hz): independent re-integration closes the orbit
    sol = steady_state(PitchParameters())
    p = sol.parameters
    omega = 2 * math.pi * 70.0
    f = eq4_rhs(4e-6, 5e-3, 20e-6, p.damping_coefficient * 4e-3 * (math.pi / 4) * 2.5e-3,
                math.pi / 4, omega)
    end = integrate(f, sol.initial_state, 2 * math.pi / omega).y[:, -1]
    assert abs(end[0] - sol.initial_state[0]) < 1e-9
    assert abs(end[1] - sol.initial_state[1]) / omega < 1e-9
    # undamped eq. (4) is Hamiltonian: det Φ = 1 and the orbit is elliptic (|μ| = 1)
    assert abs(np.linalg.det(sol.monodromy) - 1.0) < 1e-8
    assert sol.stability == "marginal"
    # maximum pitch at mid-stroke (paper Fig. 6): φ extreme where ψ = A sin ωt crosses 0
    assert abs(abs(sol.initial_state[0]) - sol.amplitude) < 1e-9
    assert abs(sol.peak_to_peak - 2 * sol.amplitude) < 1e-9


def test_small_stroke_matches_linear_closed_form():
    # A = 1e-4 rad: the centrifugal term (∝ A²) is ~1e-11 of the spring torque, so
    # eq. (4) + c φ̇ is linear: m l² φ̈ + c φ̇ + k φ = b L_w A ω p cos ωt. 1e-6 relative.
    b = PitchParameters().damping_coefficient
    p = PitchParameters(stroke_amplitude=1e-4, damping=b, damping_ratio=0.05)
    sol = steady_state(p, IntegrationOptions(rtol=1e-12, atol=1e-18, newton_tol=1e-15))
    omega = 2 * math.pi * 70.0
    inertia = 4e-6 * 25e-6
    c = 2 * 0.05 * math.sqrt(20e-6 * inertia)
    amp, phase = linear_closed_form(20e-6, inertia, c, 0.0,
                                    b * 4e-3 * 1e-4 * omega * 2.5e-3, omega)
    assert abs(sol.harmonic_amplitude - amp) < 1e-6 * amp
    assert abs(math.remainder(sol.harmonic_phase - phase, 2 * math.pi)) < 1e-6


def test_damped_transient_converges_to_the_steady_state():
    p = PitchParameters(damping_ratio=0.1)
    sol = steady_state(p)
    assert sol.stable
    tr = transient(p, periods=60)
    assert abs(tr.final_state[0] - sol.initial_state[0]) < 1e-7
    assert abs(tr.amplitude_last_period - sol.amplitude) < 1e-7


def test_mass_for_45_deg_at_70_hz_round_trip():
    # tune m for ±45° at 70 Hz; the independent eq. (4) integration from the tuned
    # orbit's start stays periodic and reaches 45° (0.1°, the brief's tolerance)
    p = PitchParameters()
    res = tune_amplitude(p, math.radians(45.0), "mass")
    sol = res.solution
    omega = 2 * math.pi * 70.0
    f = eq4_rhs(res.value, 5e-3, 20e-6,
                p.damping_coefficient * 4e-3 * (math.pi / 4) * 2.5e-3, math.pi / 4, omega)
    ref = integrate(f, sol.initial_state, 2 * math.pi / omega, dense_output=True)
    phi = ref.sol(np.linspace(0, 2 * math.pi / omega, 4001))[0]
    assert abs(math.degrees(np.max(np.abs(phi))) - 45.0) < 0.1
    assert abs(ref.y[0, -1] - sol.initial_state[0]) < 1e-9
