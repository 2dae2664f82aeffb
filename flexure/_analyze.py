"""One entry point for the three models: ``analyze(design, model_options)``."""

from __future__ import annotations

from flexure._analysis import AnalysisOptions, analyze_beam
from flexure._beam_model import BeamModelOptions
from flexure._designs import PivotDesign
from flexure._plate_model import PlateModelOptions, analyze_plate
from flexure._results import PivotAnalysis
from flexure._solid_model import SolidModelOptions, analyze_solid

__all__ = ["ModelOptions", "analyze"]

#: The model is chosen by the type of its options.
ModelOptions = BeamModelOptions | PlateModelOptions | SolidModelOptions


def analyze(design: PivotDesign, model: ModelOptions | None = None,
            options: AnalysisOptions | None = None) -> PivotAnalysis:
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
    if isinstance(chosen, BeamModelOptions):
        return analyze_beam(design, options, chosen)
    if isinstance(chosen, PlateModelOptions):
        return analyze_plate(design, options, chosen)
    if isinstance(chosen, SolidModelOptions):
        return analyze_solid(design, options, chosen)
    raise TypeError(f"unknown model options {chosen!r}")
