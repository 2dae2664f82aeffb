"""The fillet stress under the operating loads, solved in 3D at the worst phase.

:func:`flexure.studies._operating_stress.operating_stresses` scales the pure-torque
fillet study by the beam network's peaks. Its band's upper end takes the pad loads'
share :data:`~flexure.studies._operating_stress.PAD_LOAD_CONCENTRATION` times as
concentrated, a calibration measured on two designs. :func:`solved_operating_stress`
solves the load case instead, for the design at hand (issue 11, item 3):

1. the worst phase of a mounting: of the quasi-static and the reduced dynamics' load
   histories the one with the larger beam peak, and its phase of the peak
   (:func:`worst_phase`), as the scaled figure takes it;
2. the output pad's motion there in the nonlinear beam network: the stroke's turn
   theta, the displacement d of its reference point and its extra rotation phi;
3. the 3D submodel study with the pad moved rigidly by (d, theta e_x + phi)
   (:func:`flexure.models._submodel_study.submodel_motion_study`): linear, as the
   pure-torque study;
4. the geometric nonlinearity as for the pure torque
   (:func:`flexure.models._stress.with_nonlinear_scale`): the beam network's nonlinear
   peak at that phase over its linear peak under the same rigid pad motion, where the
   two differ by more than 1 %.

Measured on the paper's pivot and the README tour's design, the solved figure is
within the scaled band (bench/RESULTS.md, "The pad loads' concentration with the
report's submodel levels"). It costs about the pure-torque submodel study's time again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from flexure._progress import Progress
from flexure.design._pivots import PivotDesign
from flexure.models._stress import StressEstimate, nonlinear_scale
from flexure.models._submodel import PadMotion
from flexure.studies._operating_stress import governing_history
from flexure.studies._transmission import CHECK_MODEL, CHECK_OPTIONS, MountingCheck

if TYPE_CHECKING:
    from flexure.models._submodel_study import SubmodelStudyOptions

__all__ = ["SOLVED_ASSUMPTION", "WorstPhase", "solved_operating_stress", "worst_phase"]

#: What the solved figure assumes, said wherever it is reported.
SOLVED_ASSUMPTION = (
    "the phase solved is the beam network's worst (its largest peak along the period); "
    "the 3D submodels are linear under the pad's rigid motion there, and the fillets' "
    "geometric nonlinearity is the beam network's: its nonlinear peak at that phase over "
    "its linear peak under the same motion")


@dataclass(frozen=True)
class WorstPhase:
    """The phase of a mounting's operating loads with the largest beam peak.

    Attributes
    ----------
    mounting : str
    history : str
        ``"quasi-static"`` or ``"reduced dynamics"``: the load history it is from.
    theta : float, rad
        The stroke angle of the phase.
    peak_von_mises : float, Pa
        The nonlinear beam network's peak there (:data:`CHECK_MODEL`).
    motion : PadMotion
        The output pad's rigid motion there: the displacement of its reference point
        (m) and its rotation vector theta e_x + phi (rad).
    """

    mounting: str
    history: str
    theta: float
    peak_von_mises: float
    motion: PadMotion


def worst_phase(design: PivotDesign, mounting: MountingCheck) -> WorstPhase:
    """The worst phase of ``mounting`` (of :func:`flexure.studies.transmission_check` on
    ``design``): of its quasi-static and reduced-dynamics histories the one with the
    larger beam peak, as the scaled operating stress takes it."""
    from flexure.models._beam_model import build_beam_model

    r, history = governing_history(mounting)
    i = r.worst_phase
    theta = float(r.angle[i])
    bm = build_beam_model(design, CHECK_MODEL)
    centre = np.asarray(bm.model.nodes[bm.output_node], dtype=float)
    rotation = np.array([theta, 0.0, 0.0]) + np.asarray(r.pad_rotation[i], dtype=float)
    return WorstPhase(mounting.mounting, history, theta, float(r.peak_von_mises[i]),
                      PadMotion(np.asarray(r.pad_displacement[i], dtype=float), rotation,
                                centre))


def _linear_beam_peak(design: PivotDesign, motion: PadMotion) -> float:
    """The linear beam network's (:data:`CHECK_MODEL`) peak von Mises, Pa, with the
    output pad moved rigidly by ``motion`` (all six pad motions prescribed), at the
    stress stations of the nonlinear peak it is divided into."""
    from flexure import fem
    from flexure.models._beam_model import build_beam_model

    bm = build_beam_model(design, CHECK_MODEL)
    out = bm.output_node
    # the beam node is the motion's reference point: its displacement and rotation
    shift = motion.values(np.asarray(bm.model.nodes[out], dtype=float)[None, :])[0]
    loads = bm.clamped_loads(prescribed={out: np.concatenate([shift, motion.rotation])})
    sol = fem.solve_frame(bm.model, loads)
    return float(fem.frame_stresses(bm.model, sol, CHECK_OPTIONS.stress_stations).peak_value)


def solved_operating_stress(design: PivotDesign, mounting: MountingCheck, *,
                            study: SubmodelStudyOptions | None = None, max_dof: int | None = None,
                            scaled: StressEstimate | None = None,
                            progress: Progress | None = None) -> StressEstimate:
    """The fillet stress of ``design`` under the operating loads of ``mounting``, solved
    by the 3D submodel study at its worst phase (see the module's steps).

    Parameters
    ----------
    design : PivotDesign
    mounting : MountingCheck
        A mounting of :func:`flexure.studies.transmission_check` on ``design``.
    study : SubmodelStudyOptions, optional
        The submodel study's levels (its defaults).
    max_dof : int, optional
        The largest model to build.
    scaled : StressEstimate, optional
        The scaled estimate of the same mounting
        (:func:`flexure.studies._operating_stress.operating_stresses`): its band is
        kept in ``load`` beside the solved one, for the reader.
    progress : Progress, optional

    Returns
    -------
    StressEstimate
        The submodel study under the phase's pad motion, ``nonlinear_scale`` the beam
        network's nonlinear / linear ratio there (1 within 1 %), ``load_case``
        ``"operating loads, <mounting>"`` and ``load["method"] == "solved"`` with the
        phase, its motion and the beam peaks.

    Raises
    ------
    DesignError
        No fillets.
    flexure.ResourceError
        A model would not fit.
    fem.ConvergenceError
        The beam network did not converge.
    """
    from flexure.models._submodel_study import submodel_motion_study

    phase = worst_phase(design, mounting)
    est = submodel_motion_study(design, phase.motion, study, max_dof=max_dof,
                                progress=progress)
    linear = _linear_beam_peak(design, phase.motion)
    ratio = phase.peak_von_mises / linear if linear > 0 else math.nan
    load = {"mounting": phase.mounting, "method": "solved", "history": phase.history,
            "operating_peak_angle_deg": math.degrees(phase.theta),
            "pad_displacement_m": [float(v) for v in phase.motion.displacement],
            "pad_rotation_rad": [float(v) for v in phase.motion.rotation],
            "pad_centre_m": [float(v) for v in phase.motion.centre],
            "beam_operating_peak_Pa": phase.peak_von_mises,
            "beam_linear_operating_peak_Pa": linear,
            "nonlinear_ratio": ratio,
            "beam_model": f"beam network, {CHECK_MODEL.elements_per_beam} elements per "
                          "beam",
            "assumption": SOLVED_ASSUMPTION}
    if scaled is not None:
        load["scaled_estimate"] = {"value_Pa": float(scaled.value),
                                   "lower_Pa": float(scaled.lower),
                                   "upper_Pa": float(scaled.upper)}
    return replace(est, nonlinear_scale=nonlinear_scale(ratio),
                   load_case=f"operating loads, {phase.mounting}", load=load)
