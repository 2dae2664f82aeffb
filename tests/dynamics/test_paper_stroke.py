"""The paper's stroke transmission (§II-A, eq. 1-2, Fig. 2) and the 70 Hz bench test (§III)."""

from __future__ import annotations

import math

from flexure.dynamics import (
    StrokeParameters,
    paper_damping,
    resonant_frequency,
    steady_state,
    stroke_magnitudes,
)
from tests.dynamics._reference import K_T, L_W, M_R, Z_MAX, L, paper_b


def test_defaults_are_the_papers_values():
    p = StrokeParameters()
    assert (p.z_max, p.mass, p.arm, p.stiffness, p.wing_arm) == (Z_MAX, M_R, L, K_T, L_W)


def test_natural_frequency_is_201_hz():
    # paper §II-A: "f ≈ 200 Hz", ω = sqrt(k_t/I_x), I_x = m_r L²; hand value
    # sqrt(20e-6 / (2e-6 * 2.5e-3**2)) = sqrt(1.6e6) rad/s = 201.3168 Hz
    expected = math.sqrt(1.6e6) / (2 * math.pi)
    assert abs(StrokeParameters().natural_frequency - expected) < 1e-9 * expected
    assert abs(expected - 200.0) < 0.01 * 200.0


def test_damping_is_paper_eq2():
    # paper eq. (2) written out independently in conftest
    omega = math.sqrt(K_T / (M_R * L**2))
    b = paper_b(L_W, Z_MAX, omega)
    assert abs(StrokeParameters().damping_coefficient - b) < 1e-14 * b
    assert abs(paper_damping(L_W, Z_MAX, omega) - b) < 1e-14 * b


def test_paper_stroke_amplitude_is_60_deg(paper_stroke):
    # paper §II-A / Fig. 2: ±60° stroke for the quoted values, tolerance 0.5° (the brief).
    # The model gives 59.99°: the paper's claim is reproduced.
    sol = paper_stroke
    assert sol.source == "steady_state"
    assert abs(math.degrees(sol.amplitude) - 60.0) < 0.5
    assert sol.stable


def test_magnitudes_match_paper_estimates():
    # paper §II-A: F_inertial = m_r ω² L ≈ 8 mN, T_inertial ≈ 20 µN·m (1 % tolerance);
    # eq. (2) makes the damping force b (L_w ω π/3 + z_max ω) exactly 1.5 mN.
    mag = stroke_magnitudes(StrokeParameters())
    assert abs(mag.inertial_force - 8e-3) < 0.01 * 8e-3
    assert abs(mag.inertial_torque - 20e-6) < 0.01 * 20e-6
    assert abs(mag.damping_force - 1.5e-3) < 1e-12
    assert abs(mag.damping_torque - 1.5e-3 * L_W) < 1e-15
    assert mag.torque_ratio > 1.0  # paper: inertial torques dominate damping


def test_18mg_resonates_near_the_70hz_bench_experiment():
    # paper §III: with m_r ≈ 18 mg the transmission resonates on a 70 Hz bench.
    # Small-angle: sqrt(20e-6 / (18e-6 * 2.5e-3**2)) / 2π = 67.1 Hz; the computed
    # response peak (b from eq. 2, as in the simulation) lies within 5 % of 70 Hz.
    p = StrokeParameters(mass=18e-6)
    f_n = math.sqrt(K_T / (18e-6 * L**2)) / (2 * math.pi)
    assert abs(p.natural_frequency - f_n) < 1e-9 * f_n
    peak = resonant_frequency(p)
    assert peak.source == "steady_state"
    assert abs(peak.frequency - 70.0) < 0.05 * 70.0
    assert peak.frequency > f_n  # forcing ∝ ω² moves the displacement peak above ω_n


def test_scaled_set_up_keeps_the_amplitude():
    # paper §II-A: "appropriately scaled values of f and m_r work as well": with b from
    # eq. (2) at each set-up's ω_n, eq. (1) scaled by ω_n² is independent of m_r (only
    # z_max, L, L_w and k_t enter the dimensionless form) -> the same amplitude.
    a2 = steady_state(StrokeParameters()).amplitude
    a18 = steady_state(StrokeParameters(mass=18e-6)).amplitude
    assert abs(a18 - a2) < 1e-8
