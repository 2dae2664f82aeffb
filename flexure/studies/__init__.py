"""Studies over many analyses: sweeps, synthesis and manufacturing-tolerance propagation.
"""

from __future__ import annotations

from flexure.studies._tolerance import (
    ToleranceAnalysis,
    ToleranceEffect,
    perturb,
    tolerance_analysis,
)
from flexure.studies.sweeps import (
    SAMPLES,
    SWEEP_OPTIONS,
    SweepResult,
    SweepRow,
    field_kinds,
    load_sweep,
    sweep,
    sweep_from_dict,
)
from flexure.studies.synthesis import (
    DEFAULT_FAMILIES,
    FAMILIES,
    CalibrationOptions,
    SynthesisCandidate,
    SynthesisResult,
    SynthesisTarget,
    Verification,
    synthesize,
)

__all__ = [
    "DEFAULT_FAMILIES",
    "FAMILIES",
    "SAMPLES",
    "SWEEP_OPTIONS",
    "CalibrationOptions",
    "SweepResult",
    "SweepRow",
    "SynthesisCandidate",
    "SynthesisResult",
    "SynthesisTarget",
    "ToleranceAnalysis",
    "ToleranceEffect",
    "Verification",
    "field_kinds",
    "load_sweep",
    "perturb",
    "sweep",
    "sweep_from_dict",
    "synthesize",
    "tolerance_analysis",
]
