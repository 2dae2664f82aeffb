"""TorqueCurve: interpolation, odd extension, range errors, and its use in place of k_t."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure._errors import DesignError
from flexure.dynamics import (
    StrokeParameters,
    TorqueCurve,
    backbone_frequency,
    equivalent_stiffness,
    resonant_frequency,
    steady_state,
)

K = 20e-6


def _tanh_curve(theta0: float = 0.8, max_angle: float = 2.0) -> TorqueCurve:
    """Softening pivot T = k θ0 tanh(θ/θ0) (small-angle stiffness k)."""
    return TorqueCurve.from_function(lambda a: K * theta0 * np.tanh(a / theta0), max_angle)


def test_interpolates_smooth_data_and_is_odd():
    curve = _tanh_curve()
    th = np.linspace(-2.0, 2.0, 801)
    exact = K * 0.8 * np.tanh(th / 0.8)
    # quintic spline of 41 points (h = 0.05 rad): error O(h⁶) ~ 1e-13 N·m relative to 1.6e-5
    assert curve.interpolation == "quintic spline"
    assert np.max(np.abs(curve.torque(th) - exact)) < 1e-9 * K
    assert np.max(np.abs(curve.slope(th) - K / np.cosh(th / 0.8) ** 2)) < 1e-7 * K
    assert np.all(curve.torque(th) == -curve.torque(-th))
    assert abs(curve.small_angle_stiffness - K) < 1e-7 * K  # slope error as above


def test_monotone_fallback_for_kinked_data():
    # a sharp knee makes the splines overshoot; PCHIP keeps the torque monotone
    curve = TorqueCurve(np.array([0.0, 0.1, 0.2, 1.0]), np.array([0.0, 1.0, 1.01, 1.02]))
    assert curve.interpolation == "pchip"
    assert np.all(np.diff(curve.torque(np.linspace(-1, 1, 2001))) > 0)


def test_outside_range_is_an_error_unless_extrapolation_is_asked():
    curve = TorqueCurve(np.array([0.0, 0.5, 1.0]), K * np.array([0.0, 0.5, 1.0]))
    with pytest.raises(DesignError, match="outside the tabulated range"):
        curve.torque(1.2)
    lin = TorqueCurve(curve.angles, curve.torques, extrapolate=True)
    # documented linear extrapolation with the end tangent (here exactly K)
    assert abs(float(lin.torque(1.5)) - K * 1.5) < 1e-18
    assert abs(float(lin.torque(-1.5)) + K * 1.5) < 1e-18


@pytest.mark.parametrize("angles,torques,match", [
    ([-0.1, 0.0], [-1.0, 0.0], ">= 0"),
    ([0.0, 0.1, 0.2], [0.0, 2.0, 1.0], "increasing"),
    ([0.0, 0.1], [1.0, 2.0], "torque at 0 rad"),
    ([0.0], [0.0], "length >= 2"),
])
def test_invalid_tables_are_rejected(angles, torques, match):
    with pytest.raises(DesignError, match=match):
        TorqueCurve(np.array(angles), np.array(torques))


def test_equivalent_stiffness_of_cubic_softening():
    # harmonic balance: T = kθ − k3 θ³ gives k_eq(a) = k − ¾ k3 a² (exact for this T)
    k3 = 0.2 * K
    curve = TorqueCurve.from_function(lambda a: K * a - k3 * a**3, 1.2, n=61)
    for a in (0.3, 0.7, 1.0):
        assert abs(equivalent_stiffness(curve, a) - (K - 0.75 * k3 * a * a)) < 1e-9 * K


def test_exactly_linear_curve_reproduces_constant_stiffness(paper_stroke):
    curve = TorqueCurve.linear(K, math.radians(90.0))
    sol = steady_state(StrokeParameters(stiffness=curve))
    # the spline of linear data is the line itself: same orbit to solver accuracy
    assert abs(sol.amplitude - paper_stroke.amplitude) < 1e-9
    assert np.max(np.abs(sol.initial_state - paper_stroke.initial_state)
                  / np.array([1.0, 2 * math.pi * sol.frequency])) < 1e-9
    assert abs(sol.dissipated_work - paper_stroke.dissipated_work) < 1e-8 * sol.dissipated_work


def test_softening_curve_lowers_resonance_like_the_backbone():
    # Harmonic-balance backbone: the free frequency at amplitude a is sqrt(k_eq(a)/I).
    # The forced peak of the softening pivot should drop relative to the linear pivot's
    # peak by the backbone ratio f_bb(a_peak)/f_n (1 % tolerance: damping ζ = 0.13 and
    # the cos θ drive terms shift both peaks similarly, not identically).
    lin = resonant_frequency(StrokeParameters(), f_min=180.0, f_max=230.0, step=0.05)
    soft_params = StrokeParameters(stiffness=_tanh_curve())
    soft = resonant_frequency(soft_params, f_min=150.0, f_max=210.0, step=0.05)
    assert soft.frequency < lin.frequency * 0.95
    ratio_bb = backbone_frequency(_tanh_curve(), soft_params.inertia, soft.amplitude) \
        / soft_params.natural_frequency
    assert abs(soft.frequency / lin.frequency - ratio_bb) < 0.01 * ratio_bb
