"""Stiffness-vs-geometry sweeps: grid, random or Latin-hypercube points, cached, in parallel.
"""

from __future__ import annotations

from flexure.studies.sweeps._load import load_sweep, sweep_from_dict
from flexure.studies.sweeps._space import SAMPLES, field_kinds
from flexure.studies.sweeps._sweep import SWEEP_OPTIONS, SweepResult, SweepRow, sweep

__all__ = [
    "SAMPLES",
    "SWEEP_OPTIONS",
    "SweepResult",
    "SweepRow",
    "field_kinds",
    "load_sweep",
    "sweep",
    "sweep_from_dict",
]
