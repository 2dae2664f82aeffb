"""flexure: design, solve and verify planar compliant pivots.

The public face of the project.  Its subpackages follow the data flow:

* :mod:`flexure.design` -- material, pivot designs, presets, design files, layout, outline;
* :mod:`flexure.models` -- the beam, plate and solid analyses (``analyze``) and mesh studies;
* :mod:`flexure.dynamics` -- the lumped stroke (eq. 1-2) and pitch (eq. 4) models;
* :mod:`flexure.studies` -- sweeps, synthesis, tolerance propagation;
* :mod:`flexure.reporting` -- the design report;
* :mod:`flexure.io` -- exports and file writing; :mod:`flexure.visuals` -- pictures;

beside the generic layers :mod:`flexure.geometry` (outlines, meshes, cut files) and
:mod:`flexure.fem` (solvers), which know nothing of pivots, and :mod:`flexure.cli`, the
``flexure`` command.  Every public name is also here, at the top, imported on first use:
``import flexure`` loads none of numpy, scipy, pint, matplotlib, trimesh ... (a preset needs
none of them either).  SI units everywhere (m, N, Pa, kg, rad, s); unit strings only at the
edges.

>>> import flexure
>>> design = flexure.bhushan_tomlin()
>>> design.n_beams_total
16
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.geometry._lazy import lazy_exports

#: Subpackages, attributes of the package on first use.
_SUBPACKAGES = ("cli", "design", "dynamics", "fem", "geometry", "io", "models", "reporting",
                "studies", "visuals")

#: Module -> the names it exports here (imported on first use).
_EXPORTS = {
    "flexure._errors": ("DesignError", "FlexureError", "ResourceError", "UnitError"),
    "flexure._progress": ("Progress",),
    "flexure._units": ("format_quantity", "parse_quantity", "to_unit"),
    "flexure._version": ("__version__",),
    "flexure.design": (
        "PRESETS", "STEEL_301", "BeamNetwork", "BodyRole", "DesignSummary", "Layout", "LeafPivot",
        "Material", "PivotDesign", "RigidBody", "Segment", "SegmentRole", "SerpentinePivot",
        "Temper", "bhushan_tomlin", "design_from_dict", "design_to_dict", "layout", "load_design",
        "outline", "preset", "save_design", "steel_301", "summarize"
    ),
    "flexure.dynamics": (
        "AmplitudeTuning", "EnergyBalance", "FrequencyResponse", "IntegrationOptions",
        "PeriodicSolution", "PitchMagnitudes", "PitchParameters", "ResonanceOptions",
        "ResonancePeak", "ResonanceSummary", "Retuning", "Spring", "StrokeMagnitudes",
        "StrokeParameters", "TorqueCurve", "TransientResult", "backbone_frequency",
        "equivalent_stiffness", "frequency_response", "paper_damping", "pitch_magnitudes",
        "resonance", "resonant_frequency", "retune", "steady_state", "stroke_magnitudes",
        "torque_curve", "transient", "tune_amplitude"
    ),
    "flexure.fem": ("ConvergenceError",),
    "flexure.io": ("EXPORT_FORMATS", "atomic_write_text", "export", "json_ready", "pivot_meshes"),
    "flexure.models": (
        "AnalysisOptions", "BeamModel", "BeamModelOptions", "ContinuumModelOptions",
        "MeshConvergence", "ModelOptions", "PivotAnalysis", "PivotBuckling", "PlateModelOptions",
        "SolidModelOptions", "StrokeCurve", "analyze", "build_beam_model", "convergence",
        "pivot_buckling", "write_fields", "write_pivot_fields"
    ),
    "flexure.reporting": (
        "DesignReport", "ModelComparison", "compare_models", "report", "versions", "write_report"
    ),
    "flexure.studies": (
        "DEFAULT_FAMILIES", "FAMILIES", "SAMPLES", "SWEEP_OPTIONS", "CalibrationOptions",
        "SweepResult", "SweepRow", "SynthesisCandidate", "SynthesisResult", "SynthesisTarget",
        "ToleranceAnalysis", "ToleranceEffect", "Verification", "field_kinds", "load_sweep",
        "perturb", "sweep", "sweep_from_dict", "synthesize", "tolerance_analysis"
    ),
    # Pictures: matplotlib is imported by the first of these.
    "flexure.visuals": (
        "plot_frequency_response", "plot_phase_portrait", "plot_sweep", "plot_time_history"
    ),
}

if TYPE_CHECKING:
    from flexure._errors import DesignError, FlexureError, ResourceError, UnitError
    from flexure._progress import Progress
    from flexure._units import format_quantity, parse_quantity, to_unit
    from flexure._version import __version__
    from flexure.design import (
        PRESETS,
        STEEL_301,
        BeamNetwork,
        BodyRole,
        DesignSummary,
        Layout,
        LeafPivot,
        Material,
        PivotDesign,
        RigidBody,
        Segment,
        SegmentRole,
        SerpentinePivot,
        Temper,
        bhushan_tomlin,
        design_from_dict,
        design_to_dict,
        layout,
        load_design,
        outline,
        preset,
        save_design,
        steel_301,
        summarize,
    )
    from flexure.dynamics import (
        AmplitudeTuning,
        EnergyBalance,
        FrequencyResponse,
        IntegrationOptions,
        PeriodicSolution,
        PitchMagnitudes,
        PitchParameters,
        ResonanceOptions,
        ResonancePeak,
        ResonanceSummary,
        Retuning,
        Spring,
        StrokeMagnitudes,
        StrokeParameters,
        TorqueCurve,
        TransientResult,
        backbone_frequency,
        equivalent_stiffness,
        frequency_response,
        paper_damping,
        pitch_magnitudes,
        resonance,
        resonant_frequency,
        retune,
        steady_state,
        stroke_magnitudes,
        torque_curve,
        transient,
        tune_amplitude,
    )
    from flexure.fem import ConvergenceError
    from flexure.io import EXPORT_FORMATS, atomic_write_text, export, json_ready, pivot_meshes
    from flexure.models import (
        AnalysisOptions,
        BeamModel,
        BeamModelOptions,
        ContinuumModelOptions,
        MeshConvergence,
        ModelOptions,
        PivotAnalysis,
        PivotBuckling,
        PlateModelOptions,
        SolidModelOptions,
        StrokeCurve,
        analyze,
        build_beam_model,
        convergence,
        pivot_buckling,
        write_fields,
        write_pivot_fields,
    )
    from flexure.reporting import (
        DesignReport,
        ModelComparison,
        compare_models,
        report,
        versions,
        write_report,
    )
    from flexure.studies import (
        DEFAULT_FAMILIES,
        FAMILIES,
        SAMPLES,
        SWEEP_OPTIONS,
        CalibrationOptions,
        SweepResult,
        SweepRow,
        SynthesisCandidate,
        SynthesisResult,
        SynthesisTarget,
        ToleranceAnalysis,
        ToleranceEffect,
        Verification,
        field_kinds,
        load_sweep,
        perturb,
        sweep,
        sweep_from_dict,
        synthesize,
        tolerance_analysis,
    )
    from flexure.visuals import (
        plot_frequency_response,
        plot_phase_portrait,
        plot_sweep,
        plot_time_history,
    )
else:
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS, submodules=_SUBPACKAGES)
