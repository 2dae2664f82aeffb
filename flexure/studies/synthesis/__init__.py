"""Synthesis: a pivot from a stiffness target and a stress limit (beam search, plate verification).
"""

from __future__ import annotations

from flexure.studies.synthesis._synthesis import (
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
    "CalibrationOptions",
    "SynthesisCandidate",
    "SynthesisResult",
    "SynthesisTarget",
    "Verification",
    "synthesize",
]
