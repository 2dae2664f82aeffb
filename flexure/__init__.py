"""flexure: design, solve and verify planar compliant pivots.

The domain layer and public face of the project: materials, pivot designs,
design files, the analysis pipeline (design -> geometry -> FE models ->
results), the lumped stroke and pitch dynamics, sweeps and synthesis.
SI units everywhere (m, N, Pa, kg, rad, s); unit strings only at the edges.

>>> import flexure
>>> design = flexure.bhushan_tomlin()
>>> design.n_beams_total
16
"""

from __future__ import annotations

from fem import ConvergenceError
from flexure import _dynamics
from flexure._analysis import AnalysisOptions
from flexure._analyze import ModelOptions, analyze
from flexure._beam_model import BeamModel, BeamModelOptions, build_beam_model
from flexure._continuum_common import MeshConvergence, convergence, write_fields
from flexure._designfile import design_from_dict, design_to_dict, load_design, save_design
from flexure._designs import LeafPivot, PivotDesign, SerpentinePivot
from flexure._dynamics import *  # noqa: F403
from flexure._errors import DesignError, FlexureError, UnitError
from flexure._export import EXPORT_FORMATS, export, pivot_meshes
from flexure._io import atomic_write_text, json_ready
from flexure._layout import Layout, layout
from flexure._materials import STEEL_301, Material, Temper, steel_301
from flexure._network import BeamNetwork, BodyRole, RigidBody, Segment, SegmentRole
from flexure._outline import DesignSummary, outline, summarize
from flexure._plate_model import PlateModelOptions
from flexure._presets import PRESETS, bhushan_tomlin, preset
from flexure._report import DesignReport, ModelComparison, compare_models, report, versions
from flexure._report_files import write_report
from flexure._resonance import ResonanceOptions, ResonanceSummary, resonance, torque_curve
from flexure._results import PivotAnalysis, StrokeCurve
from flexure._solid_model import SolidModelOptions
from flexure._sweep import SWEEP_OPTIONS, SweepResult, SweepRow, sweep
from flexure._sweep_load import load_sweep, sweep_from_dict
from flexure._sweep_space import SAMPLES, field_kinds
from flexure._synthesis import (
    DEFAULT_FAMILIES,
    FAMILIES,
    CalibrationOptions,
    SynthesisCandidate,
    SynthesisResult,
    SynthesisTarget,
    Verification,
    synthesize,
)
from flexure._tolerance import ToleranceAnalysis, ToleranceEffect, perturb, tolerance_analysis
from flexure._units import format_quantity, parse_quantity, to_unit
from flexure._version import __version__

__all__ = [
    "EXPORT_FORMATS",
    "ModelComparison",
    "compare_models",
    "MeshConvergence",
    "convergence",
    "write_fields",
    "ModelOptions",
    "PlateModelOptions",
    "SolidModelOptions",
    "FAMILIES",
    "SWEEP_OPTIONS",
    "SweepResult",
    "SweepRow",
    "CalibrationOptions",
    "SynthesisCandidate",
    "SynthesisResult",
    "SynthesisTarget",
    "Verification",
    "sweep",
    "synthesize",
    "ToleranceAnalysis",
    "ToleranceEffect",
    "perturb",
    "tolerance_analysis",
    "DesignReport",
    "report",
    "versions",
    "write_report",
    "ResonanceOptions",
    "ResonanceSummary",
    "resonance",
    "torque_curve",
    "AnalysisOptions",
    "BeamModel",
    "BeamModelOptions",
    "PivotAnalysis",
    "StrokeCurve",
    "analyze",
    "build_beam_model",
    "PRESETS",
    "DesignSummary",
    "export",
    "outline",
    "pivot_meshes",
    "summarize",
    "STEEL_301",
    "BeamNetwork",
    "BodyRole",
    "ConvergenceError",
    "DesignError",
    "FlexureError",
    "Layout",
    "LeafPivot",
    "Material",
    "PivotDesign",
    "RigidBody",
    "Segment",
    "SegmentRole",
    "SerpentinePivot",
    "Temper",
    "UnitError",
    "__version__",
    "bhushan_tomlin",
    "design_from_dict",
    "design_to_dict",
    "format_quantity",
    "layout",
    "load_design",
    "parse_quantity",
    "preset",
    "save_design",
    "steel_301",
    "to_unit",
    "DEFAULT_FAMILIES",
    "SAMPLES",
    "atomic_write_text",
    "field_kinds",
    "json_ready",
    "load_sweep",
    "sweep_from_dict",
    *_dynamics.__all__,
]
