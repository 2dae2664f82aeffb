"""Tuning round trips: target amplitude -> parameter -> independent simulation; retuning."""

from __future__ import annotations

import math

import pytest

from flexure._errors import DesignError
from flexure.dynamics import (
    StrokeParameters,
    retune,
    steady_state,
    transient,
    tune_amplitude,
)


def test_mass_for_target_amplitude_round_trip():
    # tune m_r for ±45° at the paper's 201.3 Hz, then simulate from rest (transient, not
    # the shooting code): the last-period amplitude is the target within 0.1° (the brief).
    p = StrokeParameters()
    res = tune_amplitude(p, math.radians(45.0), "mass")
    assert res.source == "steady_state"
    assert abs(res.frequency - p.natural_frequency) < 1e-9
    assert len(res.candidates) == 2  # below and above the resonant mass
    assert res.candidates[0] < p.mass < res.candidates[1]
    tuned = StrokeParameters(mass=res.value, damping=p.damping_coefficient,
                             frequency=res.frequency)
    tr = transient(tuned, periods=40)
    assert tr.source == "transient"
    assert abs(math.degrees(tr.amplitude_last_period) - 45.0) < 0.1
    assert abs(math.degrees(res.solution.amplitude) - 45.0) < 1e-6


@pytest.mark.parametrize("parameter", ["arm", "stiffness"])
def test_arm_and_stiffness_round_trip(parameter):
    p = StrokeParameters()
    res = tune_amplitude(p, math.radians(50.0), parameter, choose="smallest")
    kwargs = {"arm": res.value} if parameter == "arm" else {"stiffness": res.value}
    tuned = StrokeParameters(damping=p.damping_coefficient, frequency=p.natural_frequency,
                             **kwargs)
    sol = steady_state(tuned)
    assert abs(math.degrees(sol.amplitude) - 50.0) < 1e-6


def test_unreachable_target_is_a_design_error():
    with pytest.raises(DesignError, match="not reached"):
        tune_amplitude(StrokeParameters(), math.radians(120.0), "mass")


def test_retune_from_measured_frequency_closed_form():
    # k_t = I ω_meas² and m_r' = k_t/(ω_target² L²): check by recomputing the natural
    # frequencies of the implied and the retuned set-ups (f = sqrt(k_t/I)/2π).
    built = StrokeParameters(mass=18e-6)
    r = retune(built, 67.0, 70.0)
    implied = StrokeParameters(mass=18e-6, stiffness=r.implied_stiffness)
    assert abs(implied.natural_frequency - 67.0) < 1e-9
    retuned = StrokeParameters(mass=r.mass, stiffness=r.implied_stiffness)
    assert abs(retuned.natural_frequency - 70.0) < 1e-9
    assert abs(r.mass_change - (r.mass - 18e-6)) < 1e-18
    assert r.mass_change < 0  # going up in frequency needs less mass


def test_retune_with_extra_inertia():
    built = StrokeParameters(mass=18e-6, extra_inertia=1e-11)
    r = retune(built, 60.0, 65.0)
    retuned = StrokeParameters(mass=r.mass, stiffness=r.implied_stiffness,
                               extra_inertia=1e-11)
    assert abs(retuned.natural_frequency - 65.0) < 1e-9
