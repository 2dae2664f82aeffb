"""Lumped dynamics of the paper: stroke transmission (eq. 1-2) and pitch mechanism (eq. 4).

Steady states by shooting with Floquet stability, transients from rest,
frequency responses by pseudo-arclength continuation, tuning; and ``resonance``, which
feeds an analysed pivot's torque curve to eq. 1.  (Plots: :mod:`flexure.visuals`.)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.geometry._lazy import lazy_exports

#: Module -> the names it exports here (imported on first use).
_EXPORTS = {
    "flexure.dynamics._continuation": (
        "FrequencyResponse", "ResonancePeak", "frequency_response", "resonant_frequency"
    ),
    "flexure.dynamics._curve": (
        "Spring", "TorqueCurve", "backbone_frequency", "equivalent_stiffness"
    ),
    "flexure.dynamics._frame_stroke": (
        "FramePeak", "FrameStroke", "FrameStrokeOptions", "frame_peak", "frame_peak_response",
        "frame_stroke", "frame_stroke_response", "parabola_vertex"
    ),
    "flexure.dynamics._loads": (
        "MOUNTINGS", "OperatingLoads", "mounting_directions", "operating_loads", "pad_loads"
    ),
    "flexure.dynamics._options": ("IntegrationOptions",),
    "flexure.dynamics._reduced": (
        "ReducedFrequencyResponse", "ReducedStroke", "reduced_frequency_response",
        "reduced_pad_response", "reduced_stroke"
    ),
    "flexure.dynamics._reduced_peak": ("ReducedResonance", "reduced_resonance"),
    "flexure.dynamics._pitch": ("PitchParameters",),
    "flexure.dynamics._pitch_magnitudes": ("PitchMagnitudes", "pitch_magnitudes"),
    "flexure.dynamics._resonance": ("ResonanceSummary", "resonance", "torque_curve"),
    "flexure.dynamics._resonance_options": ("ResonanceOptions",),
    "flexure.dynamics._results": ("EnergyBalance", "PeriodicSolution", "TransientResult"),
    "flexure.dynamics._shooting": ("steady_state", "transient"),
    "flexure.dynamics._stroke": (
        "StrokeMagnitudes", "StrokeParameters", "paper_damping", "stroke_magnitudes"
    ),
    "flexure.dynamics._tuning": ("AmplitudeTuning", "Retuning", "retune", "tune_amplitude"),
}

if TYPE_CHECKING:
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
    from flexure.dynamics._frame_stroke import (
        FramePeak,
        FrameStroke,
        FrameStrokeOptions,
        frame_peak,
        frame_peak_response,
        frame_stroke,
        frame_stroke_response,
        parabola_vertex,
    )
    from flexure.dynamics._loads import (
        MOUNTINGS,
        OperatingLoads,
        mounting_directions,
        operating_loads,
        pad_loads,
    )
    from flexure.dynamics._options import IntegrationOptions
    from flexure.dynamics._pitch import PitchParameters
    from flexure.dynamics._pitch_magnitudes import PitchMagnitudes, pitch_magnitudes
    from flexure.dynamics._reduced import (
        ReducedFrequencyResponse,
        ReducedStroke,
        reduced_frequency_response,
        reduced_pad_response,
        reduced_stroke,
    )
    from flexure.dynamics._reduced_peak import ReducedResonance, reduced_resonance
    from flexure.dynamics._resonance import ResonanceSummary, resonance, torque_curve
    from flexure.dynamics._resonance_options import ResonanceOptions
    from flexure.dynamics._results import EnergyBalance, PeriodicSolution, TransientResult
    from flexure.dynamics._shooting import steady_state, transient
    from flexure.dynamics._stroke import (
        StrokeMagnitudes,
        StrokeParameters,
        paper_damping,
        stroke_magnitudes,
    )
    from flexure.dynamics._tuning import AmplitudeTuning, Retuning, retune, tune_amplitude
else:
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
