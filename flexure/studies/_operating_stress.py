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
quasi-static and the reduced-dynamics load histories.  The value takes the stress
concentration of the fillets (study / beam network) to be the same under the operating
loads as under the pure torque.  It is not: the pad loads add in-plane bending and
shear, which the fillets concentrate more.  The linear 3D solid of the whole paper's
pivot against its beam network, under the same rigid pad motions (the worst phase's,
and its rotation alone), concentrates the pad loads' share of the peak 1.25-1.34 x as
much as the torque's, rising as the mesh is refined, and 1.36 x with the report's 3D
submodel levels; on the README tour's +-40 deg design 0.87 x
(``bench/bench_operating_scf.py``, bench/RESULTS.md).  So the
band's upper end takes the pad loads' share -- the beam peak under the loads minus the
beam peak of the pure torque at that phase's angle -- :data:`PAD_LOAD_CONCENTRATION`
times as concentrated; the lower end and the value do not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from flexure.design._pivots import PivotDesign
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.models._stress import StressEstimate
from flexure.studies._transmission import (
    CHECK_MODEL,
    MountingCheck,
    TransmissionCheck,
    transmission_check,
)

if TYPE_CHECKING:
    from flexure.dynamics._resonance import ResonanceOptions
    from flexure.models._operating import OperatingResponse

__all__ = ["PAD_LOAD_CONCENTRATION", "OperatingScale", "PadLoadCase", "beam_torque_curve",
           "governing_history", "operating_load_scale", "operating_stress", "operating_stresses",
           "pad_load_case", "pad_load_factor", "recommended"]

#: The pad loads' share of the peak, concentrated at the fillets this many times as much
#: as the torque's at the band's upper end: above the 1.36 measured on the paper's pivot
#: with the report's 3D submodel levels (1.25-1.34 in the whole solid at coarser meshes),
#: and the 0.87 of the README tour's +-40 deg design (bench/RESULTS.md, "The stress
#: concentration under the operating loads", "The pad loads' concentration with the
#: report's submodel levels").
PAD_LOAD_CONCENTRATION = 1.45

#: What the scaled estimate assumes, said wherever it is reported.
ASSUMPTION = ("the value takes the fillets' stress concentration (the study's peak over "
              "the beam network's) to be the same under the operating loads as under the "
              "pure torque; the band's upper end takes the pad loads' share of the beam "
              f"peak {PAD_LOAD_CONCENTRATION:g} x as concentrated (a 3D calibration, above what "
              "was measured on the paper's pivot and on one other design, bench/RESULTS.md; "
              "not solved for this design)")


def beam_torque_curve(design: PivotDesign, angle: float
                      ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The beam network's peak von Mises under the pure torque along the path to
    ``angle``: (angles (k,) rad, peaks (k,) Pa).

    The network of the operating-load check (:data:`CHECK_MODEL`), nonlinear path,
    output pad turned about the fixed axis."""
    a = analyze(design, CHECK_MODEL, AnalysisOptions(max_rotation=angle, drift=False,
                                                     n_modes=0))
    return np.asarray(a.curve.angles, dtype=float), np.asarray(a.curve.peak_von_mises,
                                                               dtype=float)


def _torque_share(curve: tuple[NDArray[np.float64], NDArray[np.float64]],
                  theta: float) -> float:
    """The pure torque's beam peak at ``|theta|`` (rad), Pa: interpolated on ``curve``,
    proportional to the angle beyond its end."""
    angles, peaks = curve
    t = abs(theta)
    if t <= angles[-1]:
        return float(np.interp(t, angles, peaks))
    return float(peaks[-1] * t / angles[-1])


@dataclass(frozen=True)
class _Scales:
    """The load scales of one operating peak against the pure torque's curve."""

    ref: float  # the pure torque's beam peak at the design angle, Pa
    share: float  # the pad loads' share of the operating peak, Pa
    scale: float  # operating peak / ref
    scale_upper: float  # with the share PAD_LOAD_CONCENTRATION x as concentrated


def _scales(curve: tuple[NDArray[np.float64], NDArray[np.float64]], peak: float,
            theta: float) -> _Scales:
    """The load scales of a beam peak ``peak`` (Pa) at the stroke angle ``theta`` (rad)
    against the pure torque's ``curve`` (:func:`beam_torque_curve`).

    Raises
    ------
    ValueError
        The pure torque's peak is not a positive number (nothing to scale by)."""
    ref = float(np.max(curve[1]))
    if not (math.isfinite(ref) and ref > 0):
        raise ValueError(f"the beam network's peak under the pure torque is {ref!r} Pa: "
                         "no scale for the operating loads")
    share = max(0.0, peak - _torque_share(curve, theta))
    return _Scales(ref, share, peak / ref,
                   (peak + (PAD_LOAD_CONCENTRATION - 1) * share) / ref)


def governing_history(m: MountingCheck) -> tuple[OperatingResponse, str]:
    """Of a mounting's quasi-static and reduced-dynamics load histories, the one with
    the larger beam peak, and its name (``"quasi-static"`` or ``"reduced dynamics"``)."""
    dr = m.dynamic_response
    if dr is not None and dr.peak_stress > m.response.peak_stress:
        return dr, "reduced dynamics"
    return m.response, "quasi-static"


def _mounting_peak(m: MountingCheck) -> tuple[float, float, str]:
    """(peak von Mises, Pa, its phase's angle, rad, which history) of a mounting: the
    larger of the quasi-static and the reduced dynamics' pad loads."""
    r, which = governing_history(m)
    return r.peak_stress, float(r.angle[r.worst_phase]), which


def operating_stresses(study: StressEstimate, design: PivotDesign, angle: float,
                       transmission: TransmissionCheck, *,
                       torque_curve: tuple[NDArray[np.float64], NDArray[np.float64]] | None
                       = None) -> tuple[StressEstimate, ...]:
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
    torque_curve : ((k,) float, (k,) float), optional
        :func:`beam_torque_curve` of ``design`` to ``angle``, if already computed.

    Returns
    -------
    tuple of StressEstimate
        One per mounting, in ``transmission``'s order: ``study`` with ``load_scale`` =
        the mounting's beam peak over the pure torque's, ``load_scale_upper`` with the
        pad loads' share :data:`PAD_LOAD_CONCENTRATION` x as concentrated, and
        ``load_case`` = ``"operating loads, <mounting>"``; ``load`` holds the beam peaks
        and the pad loads' share, Pa.
    """
    curve = beam_torque_curve(design, angle) if torque_curve is None else torque_curve
    out = []
    for m in transmission.mountings:
        peak, theta, which = _mounting_peak(m)
        sc = _scales(curve, peak, theta)
        out.append(replace(
            study, load_scale=sc.scale, load_scale_upper=sc.scale_upper,
            load_case=f"operating loads, {m.mounting}",
            load={"mounting": m.mounting, "method": "scaled", "history": which,
                  "beam_operating_peak_Pa": peak, "beam_pure_torque_peak_Pa": sc.ref,
                  "pure_torque_angle_deg": math.degrees(angle),
                  "operating_peak_angle_deg": math.degrees(theta),
                  "beam_pad_load_share_Pa": sc.share,
                  "pad_load_concentration_upper": PAD_LOAD_CONCENTRATION,
                  "beam_model": f"beam network, {CHECK_MODEL.elements_per_beam} "
                                "elements per beam, nonlinear",
                  "assumption": ASSUMPTION}))
    return tuple(out)


def recommended(estimates: tuple[StressEstimate, ...], transmission: TransmissionCheck
                ) -> StressEstimate:
    """Of :func:`operating_stresses`' ``estimates``, the recommended mounting's
    (:attr:`TransmissionCheck.recommended`)."""
    best = transmission.recommended.mounting
    return next(e for e in estimates if e.load["mounting"] == best)


def operating_stress(study: StressEstimate, design: PivotDesign, angle: float,
                     transmission: TransmissionCheck, *,
                     torque_curve: tuple[NDArray[np.float64], NDArray[np.float64]] | None
                     = None) -> StressEstimate:
    """``study`` under the operating loads of the recommended mounting
    (:attr:`TransmissionCheck.recommended`); see :func:`operating_stresses`."""
    return recommended(operating_stresses(study, design, angle, transmission,
                                          torque_curve=torque_curve), transmission)


@dataclass(frozen=True)
class OperatingScale:
    """:func:`operating_load_scale`'s answer.

    Attributes
    ----------
    scale : float
        The recommended mounting's beam peak under the operating loads over the beam
        peak under the pure torque at the design angle (the ``load_scale`` of
        :func:`operating_stress`).
    scale_upper : float
        The same with the pad loads' share :data:`PAD_LOAD_CONCENTRATION` x as
        concentrated (its ``load_scale_upper``: what an upper bound is scaled by).
    mounting : str
        The recommended mounting.
    stroke_amplitude : float, rad
        The steady-state stroke of eq. 1 the loads come from.
    transmission : TransmissionCheck or None
        The operating-load check it came from (its mountings' load histories, for a
        3D study of the worst phase, :mod:`flexure.studies._operating_solved`).
    """

    scale: float
    scale_upper: float
    mounting: str
    stroke_amplitude: float
    transmission: TransmissionCheck | None = field(default=None, repr=False, compare=False)


def _check_in_operation(design: PivotDesign, angle: float,
                        resonance_options: ResonanceOptions | None, *, dynamics: bool
                        ) -> tuple[TransmissionCheck, float]:
    """The report's steps to its operating-load check, without its fillet study: the
    default beam network to ``angle``, eq. 1's steady state in the transmission
    ``resonance_options`` (default the paper's; its amplitude target is not searched)
    and :func:`transmission_check`.  Returns the check and the stroke amplitude, rad."""
    from flexure.dynamics._resonance import ResonanceOptions, resonance

    ro = replace(resonance_options or ResonanceOptions(), target_amplitude=None)
    a = analyze(design, BeamModelOptions(), AnalysisOptions(
        max_rotation=angle, resonant_mass=ro.resonant_mass, resonant_arm=ro.arm,
        drift=False, n_modes=0))
    res = resonance(a, ro)
    return (transmission_check(design, res.solution, dynamics=dynamics),
            res.stroke_amplitude)


def operating_load_scale(design: PivotDesign, angle: float,
                         resonance_options: ResonanceOptions | None = None
                         ) -> OperatingScale:
    """The operating loads' stress scale of ``design``, as ``flexure report`` finds it.

    The report's steps to its operating-load check (with the reduced dynamics), and
    the recommended mounting's peak over the pure torque's (:func:`beam_torque_curve`).

    Raises
    ------
    fem.ConvergenceError
        The steady state or a phase of the beam network did not converge.
    """
    t, stroke = _check_in_operation(design, angle, resonance_options, dynamics=True)
    peak, theta, _ = _mounting_peak(t.recommended)
    sc = _scales(beam_torque_curve(design, angle), peak, theta)
    return OperatingScale(sc.scale, sc.scale_upper, t.recommended.mounting, stroke, t)


@dataclass(frozen=True, eq=False)
class PadLoadCase:
    """One phase of a design's operating loads, frozen for a search: the synthesis
    holds the loads of its starting design while it varies the dimensions (the loads
    follow the stroke, which the stiffness target fixes).

    Attributes
    ----------
    angle : float, rad
        The design angle of the pure-torque reference.
    theta : float, rad
        The stroke angle of the phase.
    force, moment : (3,) float, N and N*m
        The pad loads of the phase (pivot frame; ``moment[0]`` is replaced by the
        prescribed rotation).
    mounting : str
    """

    angle: float
    theta: float
    force: NDArray[np.float64]
    moment: NDArray[np.float64]
    mounting: str


def pad_load_case(design: PivotDesign, angle: float,
                  resonance_options: ResonanceOptions | None = None) -> PadLoadCase:
    """The worst phase of ``design``'s recommended mounting under its operating loads:
    the steps of :func:`operating_load_scale`, and of the quasi-static and the reduced
    dynamics' load histories the one with the larger beam peak (as the report's
    operating stress takes), so that :func:`pad_load_factor` of ``design`` under its own
    case is its :attr:`OperatingScale.scale_upper`.

    Raises
    ------
    fem.ConvergenceError
        The steady state or a phase of the beam network did not converge.
    """
    t, _ = _check_in_operation(design, angle, resonance_options, dynamics=True)
    m = t.recommended
    r, _ = governing_history(m)
    i = r.worst_phase
    return PadLoadCase(angle, float(r.angle[i]), r.force[i].copy(), r.moment[i].copy(),
                       m.mounting)


def pad_load_factor(design: PivotDesign, case: PadLoadCase) -> float:
    """The upper-end load scale of ``design`` under the frozen ``case`` (>= 1): its beam
    peak there, the pad loads' share :data:`PAD_LOAD_CONCENTRATION` x as concentrated,
    over its beam peak under the pure torque at ``case.angle`` (as
    :func:`operating_stresses`' ``load_scale_upper`` for that one phase).

    Raises
    ------
    fem.ConvergenceError
        The beam network did not converge under the loads.
    """
    from flexure.models._operating import operating_response
    from flexure.studies._transmission import CHECK_OPTIONS

    resp = operating_response(design, [case.theta], case.force[None, :],
                              case.moment[None, :], options=CHECK_OPTIONS,
                              model_options=CHECK_MODEL)
    sc = _scales(beam_torque_curve(design, case.angle), resp.peak_stress, case.theta)
    return max(1.0, sc.scale_upper)
