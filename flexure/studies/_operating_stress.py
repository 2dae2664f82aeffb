"""The fillet stress under the operating loads: the pure-torque study, scaled.

The paper's stress claim is for the pivot in operation ("all the stresses during
operation are well below 0.8 GPa"): the resonant mass and the wing load the output pad
with forces of ~8 mN on top of the stroke's torque.  The fillet stress studies
(:mod:`flexure.models._stress`, :mod:`flexure.models._submodel_study`) solve the pure
torque at the design angle; the beam network under the operating loads
(:func:`flexure.studies.transmission_check`) sees the pad loads but not the fillets.
:func:`operating_stress` puts the two together the way issue 11 (item 3) asks for a
stress resolved only in part: the study's value and band times the beam network's peak
under the operating loads over its peak under the pure torque at the design angle,

    sigma_op = sigma_study * max_t sigma_beam(loads, t) / sigma_beam(torque, design angle),

both beam peaks from the same network (:data:`CHECK_MODEL`), the larger of the
quasi-static and the reduced-dynamics load histories.  This takes the stress
concentration of the fillets (study / beam network) to be the same under the operating
loads as under the pure torque: the design's fillets share one radius, but the pad
loads add in-plane and out-of-plane shear, whose concentration the study did not solve.
"""

from __future__ import annotations

import math
from dataclasses import replace

from flexure.design._pivots import PivotDesign
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions
from flexure.models._stress import StressEstimate
from flexure.studies._transmission import CHECK_MODEL, MountingCheck, TransmissionCheck

__all__ = ["beam_torque_peak", "operating_stress", "operating_stresses"]

#: What the scaled estimate assumes, said wherever it is reported.
ASSUMPTION = ("the fillets' stress concentration (the study's peak over the beam "
              "network's) is taken to be the same under the operating loads as under the "
              "pure torque; the concentration of the pad loads' shear is not solved")


def beam_torque_peak(design: PivotDesign, angle: float) -> float:
    """The beam network's peak von Mises under the pure torque to ``angle``, Pa.

    The network of the operating-load check (:data:`CHECK_MODEL`), nonlinear path,
    output pad turned about the fixed axis: the reference the operating peaks are
    divided by."""
    a = analyze(design, CHECK_MODEL, AnalysisOptions(max_rotation=angle, drift=False,
                                                     n_modes=0))
    return float(a.peak_von_mises)


def _mounting_peak(m: MountingCheck) -> tuple[float, str]:
    """(peak von Mises, Pa, which history) of a mounting: the larger of the quasi-static
    and the reduced dynamics' pad loads."""
    peak, which = m.response.peak_stress, "quasi-static"
    dr = m.dynamic_response
    if dr is not None and dr.peak_stress > peak:
        peak, which = dr.peak_stress, "reduced dynamics"
    return peak, which


def operating_stresses(study: StressEstimate, design: PivotDesign, angle: float,
                       transmission: TransmissionCheck, *,
                       torque_peak: float | None = None) -> tuple[StressEstimate, ...]:
    """``study`` under the operating loads of each mounting of ``transmission``.

    Parameters
    ----------
    study : StressEstimate
        The fillet stress under the pure torque at ``angle`` (its nonlinear scale, if
        any, applied).
    design : PivotDesign
        The design both were computed for.
    angle : float, rad
        The design angle the study solved.
    transmission : TransmissionCheck
        The beam network under the operating loads.
    torque_peak : float, Pa, optional
        :func:`beam_torque_peak` of ``design`` at ``angle``, if already computed.

    Returns
    -------
    tuple of StressEstimate
        One per mounting, in ``transmission``'s order: ``study`` with ``load_scale`` =
        the mounting's beam peak / ``torque_peak`` and ``load_case`` = ``"operating
        loads, <mounting>"``; ``load`` holds both beam peaks, Pa.
    """
    ref = beam_torque_peak(design, angle) if torque_peak is None else torque_peak
    if not (math.isfinite(ref) and ref > 0):
        raise ValueError(f"the beam network's peak under the pure torque is {ref!r} Pa: "
                         "no scale for the operating loads")
    out = []
    for m in transmission.mountings:
        peak, which = _mounting_peak(m)
        ratio = peak / ref
        out.append(replace(
            study, load_scale=ratio, load_case=f"operating loads, {m.mounting}",
            load={"mounting": m.mounting, "history": which,
                  "beam_operating_peak_Pa": peak, "beam_pure_torque_peak_Pa": ref,
                  "pure_torque_angle_deg": math.degrees(angle),
                  "beam_model": f"beam network, {CHECK_MODEL.elements_per_beam} "
                                "elements per beam, nonlinear",
                  "assumption": ASSUMPTION}))
    return tuple(out)


def operating_stress(study: StressEstimate, design: PivotDesign, angle: float,
                     transmission: TransmissionCheck, *,
                     torque_peak: float | None = None) -> StressEstimate:
    """``study`` under the operating loads of the recommended mounting
    (:attr:`TransmissionCheck.recommended`); see :func:`operating_stresses`."""
    best = transmission.recommended.mounting
    names = [m.mounting for m in transmission.mountings]
    return operating_stresses(study, design, angle, transmission,
                              torque_peak=torque_peak)[names.index(best)]
