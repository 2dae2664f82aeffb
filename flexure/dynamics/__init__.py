"""Lumped dynamics of the paper: stroke transmission (eq. 1-2) and pitch mechanism (eq. 4).

Steady states by shooting with Floquet stability, transients from rest,
frequency responses by pseudo-arclength continuation, tuning; and ``resonance``, which
feeds an analysed pivot's torque curve to eq. 1.  (Plots: :mod:`flexure.visuals`.)
"""

from __future__ import annotations

from flexure.dynamics._continuation import (
    FrequencyResponse,
    ResonancePeak,
    frequency_response,
    resonant_frequency,
)
from flexure.dynamics._curve import (
    Spring,
    TorqueCurve,
    backbone_frequency,
    equivalent_stiffness,
)
from flexure.dynamics._options import IntegrationOptions
from flexure.dynamics._pitch import PitchParameters
from flexure.dynamics._pitch_magnitudes import PitchMagnitudes, pitch_magnitudes
from flexure.dynamics._resonance import ResonanceOptions, ResonanceSummary, resonance, torque_curve
from flexure.dynamics._results import EnergyBalance, PeriodicSolution, TransientResult
from flexure.dynamics._shooting import steady_state, transient
from flexure.dynamics._stroke import (
    StrokeMagnitudes,
    StrokeParameters,
    paper_damping,
    stroke_magnitudes,
)
from flexure.dynamics._tuning import AmplitudeTuning, Retuning, retune, tune_amplitude

__all__ = [
    "AmplitudeTuning",
    "EnergyBalance",
    "FrequencyResponse",
    "IntegrationOptions",
    "PeriodicSolution",
    "PitchMagnitudes",
    "PitchParameters",
    "ResonanceOptions",
    "ResonancePeak",
    "ResonanceSummary",
    "Retuning",
    "Spring",
    "StrokeMagnitudes",
    "StrokeParameters",
    "TorqueCurve",
    "TransientResult",
    "backbone_frequency",
    "equivalent_stiffness",
    "frequency_response",
    "paper_damping",
    "pitch_magnitudes",
    "resonance",
    "resonant_frequency",
    "retune",
    "steady_state",
    "stroke_magnitudes",
    "torque_curve",
    "transient",
    "tune_amplitude",
]
