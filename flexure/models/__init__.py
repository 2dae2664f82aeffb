"""The finite-element models of a pivot: beam network, plate and solid, one dispatcher.

``analyze(design, model_options, options)`` picks the model by the type of its options;
:func:`convergence` runs a mesh study of the plate or solid model above it;
:func:`pivot_buckling` gives the buckling load factor of a load on the output pad;
:func:`fillet_stress_study` (plate), :func:`solid_stress_study` and
:func:`submodel_stress_study` (3D submodels of the hot fillets) give the peak stress with
its uncertainty band (:class:`StressEstimate`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.geometry._lazy import lazy_exports

#: Module -> the names it exports here (imported on first use).
_EXPORTS = {
    "flexure.models._beam_model": ("BeamModel", "build_beam_model"),
    "flexure.models._buckling": ("PivotBuckling", "pivot_buckling"),
    "flexure.models._continuum": ("write_fields",),
    "flexure.models._convergence": ("MeshConvergence", "convergence"),
    "flexure.models._dispatch": ("analyze",),
    "flexure.models._fields": ("write_pivot_fields",),
    "flexure.models._operating": (
        "OperatingCheckOptions", "OperatingResponse", "operating_response",
        "phase_peak_stress"
    ),
    "flexure.models._options": (
        "AnalysisOptions", "BeamModelOptions", "ContinuumModelOptions", "ModelOptions",
        "PlateModelOptions", "SolidModelOptions"
    ),
    "flexure.models._pad_spring": ("PARASITIC_DOFS", "PadSpring", "pad_spring"),
    "flexure.models._results": ("PivotAnalysis", "StressField", "StrokeCurve"),
    "flexure.models._stress": (
        "StressEstimate", "StressLevel", "fillet_stress_study", "judge_below",
        "solid_stress_study"
    ),
    "flexure.models._submodel": ("PadMotion", "SubmodelResult", "solid_submodel"),
    "flexure.models._submodel_study": (
        "FilletSite", "SubmodelStudyOptions", "submodel_motion_study", "submodel_stress_study"
    ),
}

if TYPE_CHECKING:
    from flexure.models._beam_model import BeamModel, build_beam_model
    from flexure.models._buckling import PivotBuckling, pivot_buckling
    from flexure.models._continuum import write_fields
    from flexure.models._convergence import MeshConvergence, convergence
    from flexure.models._dispatch import analyze
    from flexure.models._fields import write_pivot_fields
    from flexure.models._operating import (
        OperatingCheckOptions,
        OperatingResponse,
        operating_response,
        phase_peak_stress,
    )
    from flexure.models._options import (
        AnalysisOptions,
        BeamModelOptions,
        ContinuumModelOptions,
        ModelOptions,
        PlateModelOptions,
        SolidModelOptions,
    )
    from flexure.models._pad_spring import PARASITIC_DOFS, PadSpring, pad_spring
    from flexure.models._results import PivotAnalysis, StressField, StrokeCurve
    from flexure.models._stress import (
        StressEstimate,
        StressLevel,
        fillet_stress_study,
        judge_below,
        solid_stress_study,
    )
    from flexure.models._submodel import PadMotion, SubmodelResult, solid_submodel
    from flexure.models._submodel_study import (
        FilletSite,
        SubmodelStudyOptions,
        submodel_motion_study,
        submodel_stress_study,
    )
else:
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
