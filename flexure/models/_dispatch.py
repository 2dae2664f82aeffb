"""One entry point for the three models: ``analyze(design, model_options)``.

Each model is imported when it is first asked for: a process that runs only the beam
network (the report's main half) does not import the meshing and the plate, and one that
runs only the plate (the report's worker) does not import the frame solver."""

from __future__ import annotations

from flexure._progress import Progress
from flexure.design._pivots import PivotDesign
from flexure.models._options import (
    AnalysisOptions,
    BeamModelOptions,
    ContinuumModelOptions,
    ModelOptions,
    PlateModelOptions,
    SolidModelOptions,
)
from flexure.models._results import PivotAnalysis

__all__ = ["analyze"]


def analyze(design: PivotDesign, model: ModelOptions | None = None,
            options: AnalysisOptions | None = None, *,
            progress: Progress | None = None) -> PivotAnalysis:
    """Analyse a pivot: stiffness, torque-angle curve, peak stress, margins, drift, modes.

    Parameters
    ----------
    design : SerpentinePivot or LeafPivot
    model : BeamModelOptions, PlateModelOptions or SolidModelOptions, optional
        Which model and its discretisation (default: the beam network with
        8 elements per beam); the plate and solid models compute no drift or
        modes.
    options : AnalysisOptions, optional
        Angle, steps, resonant mass and what to compute.
    progress : Progress, optional
        ``progress(stage, done, total)`` at each step of the analysis (stages
        ``"beam model"``, ``"plate model"``, ``"solid model"`` and the solid's
        ``"solid model: nonlinear path, % of <angle> deg"``; see :mod:`flexure._progress`).

    Returns
    -------
    PivotAnalysis

    Examples
    --------
    >>> import flexure
    >>> result = flexure.analyze(flexure.bhushan_tomlin())
    >>> 15e-6 < result.stiffness_linear < 25e-6
    True
    """
    chosen = model or BeamModelOptions()
    if isinstance(chosen, ContinuumModelOptions):  # before any work or progress line
        from flexure.models._resources import check_model_resources

        check_model_resources(design, chosen)
    if isinstance(chosen, BeamModelOptions):
        from flexure.models._beam import analyze_beam

        return analyze_beam(design, options, chosen, progress=progress)
    if isinstance(chosen, PlateModelOptions):
        from flexure.models._plate import analyze_plate

        return analyze_plate(design, options, chosen, progress=progress)
    if isinstance(chosen, SolidModelOptions):
        from flexure.models._solid import analyze_solid

        return analyze_solid(design, options, chosen, progress=progress)
    raise TypeError(f"unknown model options {chosen!r}")
