"""Lumped dynamics of the paper: stroke transmission (eq. 1-2) and pitch mechanism (eq. 4).

Steady states by shooting with Floquet stability, transients from rest,
frequency responses by pseudo-arclength continuation, tuning and plots.
Private implementation package; public names are re-exported by :mod:`flexure`.
"""

from __future__ import annotations

from flexure._dynamics._continuation import (
    FrequencyResponse,
    ResonancePeak,
    frequency_response,
    resonant_frequency,
)
from flexure._dynamics._curve import (
    Spring,
    TorqueCurve,
    backbone_frequency,
    equivalent_stiffness,
)
from flexure._dynamics._options import IntegrationOptions
from flexure._dynamics._pitch import PitchMagnitudes, PitchParameters, pitch_magnitudes
from flexure._dynamics._plots import (
    plot_frequency_response,
    plot_phase_portrait,
    plot_time_history,
)
from flexure._dynamics._results import EnergyBalance, PeriodicSolution, TransientResult
from flexure._dynamics._shooting import steady_state, transient
from flexure._dynamics._stroke import (
    StrokeMagnitudes,
    StrokeParameters,
    paper_damping,
    stroke_magnitudes,
)
from flexure._dynamics._tuning import AmplitudeTuning, Retuning, retune, tune_amplitude

__all__ = [
    "AmplitudeTuning",
    "EnergyBalance",
    "FrequencyResponse",
    "IntegrationOptions",
    "PeriodicSolution",
    "PitchMagnitudes",
    "PitchParameters",
    "ResonancePeak",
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
    "plot_frequency_response",
    "plot_phase_portrait",
    "plot_time_history",
    "resonant_frequency",
    "retune",
    "steady_state",
    "stroke_magnitudes",
    "transient",
    "tune_amplitude",
]
