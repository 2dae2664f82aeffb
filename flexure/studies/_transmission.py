"""The transmission as built: the pivot under its operating loads, per mounting (issue 12).

For a periodic stroke solution of the paper's eq. (1) (``resonance(...).solution``), and
for each mounting of the drive (:data:`flexure.dynamics.MOUNTINGS`):

1. the force and moment the resonant mass and the wing put on the output pad over one
   period (:func:`flexure.dynamics.operating_loads`);
2. the co-rotational beam network at each phase under those loads with the stroke
   rotation prescribed (:func:`flexure.models.operating_response`): the orbit of the axis,
   the peak von Mises stress with the parasitic loads, k_t under load;
3. the linear buckling factor of the pad load (:func:`flexure.models.pivot_buckling`,
   eigenvalue estimate about the turned pivot) at the phases of peak stress and of peak
   force, the lower one reported.

The loads follow the ideal-hinge stroke (one-way coupling, quasi-static): the pivot's own
inertia and the feedback of the wander on the stroke are not in it.  The stresses are the
beam network's (beam centre lines, no fillet concentration).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from flexure import fem
from flexure._errors import DesignError
from flexure._progress import Progress, notify
from flexure.design._pivots import PivotDesign
from flexure.dynamics._loads import MOUNTINGS, OperatingLoads, operating_loads
from flexure.dynamics._reduced import ReducedStroke, reduced_pad_response, reduced_stroke
from flexure.dynamics._reduced_peak import ReducedResonance, reduced_resonance
from flexure.dynamics._results import PeriodicSolution
from flexure.dynamics._stroke import StrokeParameters
from flexure.models._buckling import pivot_buckling
from flexure.models._operating import (
    OperatingCheckOptions,
    OperatingResponse,
    operating_response,
    phase_peak_stress,
)
from flexure.models._options import BeamModelOptions
from flexure.models._pad_spring import pad_spring

__all__ = ["MountingCheck", "TransmissionCheck", "transmission_check"]

#: The beam network of the check: the figures agree with 8 and 16 elements per beam to
#: the printed digits (bench/RESULTS.md, "operating loads").
CHECK_MODEL = BeamModelOptions(elements_per_beam=4)
#: 16 phases, each solved in one increment to its angle (Newton halves an increment that
#: does not converge): the same figures as 15-degree increments to 2e-9 relative, ~20 %
#: faster (bench/RESULTS.md, "A default `flexure report`, stage by stage").
CHECK_OPTIONS = OperatingCheckOptions(phases=16, unloaded=False, max_step=math.radians(60.0))


@dataclass(frozen=True, eq=False)
class MountingCheck:
    """One mounting of :func:`transmission_check`.

    Attributes
    ----------
    mounting : str
    loads : OperatingLoads
        The pad loads over the period (pivot frame: x axis, y in the sheet, z normal).
    response : OperatingResponse
        The beam network at the sampled phases.
    buckling_load_factor : float or None
        Lowest linear critical factor on the pad load of the checked phases; None when
        the load of no checked phase destabilises the pivot (``buckling_note`` says so).
    buckling_angle : float, rad
        Stroke angle of the phase with that factor (nan if None).
    buckling_note : str
    dynamics : ReducedStroke or None
        The reduced-order dynamics of the transmission as built.
    dynamic_response : OperatingResponse or None
        The beam network under the reduced dynamics' pad loads.
    dynamics_note, peak_note : str
        Why the dynamics or its resonance peak was not computed ("" when it was).
    peak : ReducedResonance or None
        The reduced model's resonance peak (and eq. 1's), searched from
        :attr:`dynamics`'s frequency (:func:`flexure.dynamics.reduced_resonance`).
    refined_peak_stress, refined_dynamic_peak_stress : float or None, Pa
        The worst phase of :attr:`response` (and of :attr:`dynamic_response`) solved
        again with :attr:`refined_elements_per_beam` elements per beam: the
        discretisation check of those beam-network peaks (:meth:`stress_change`).
    refined_elements_per_beam : int
    refined_note : str
        Why a refined peak was not computed ("" when both were).
    """

    mounting: str
    loads: OperatingLoads
    response: OperatingResponse
    buckling_load_factor: float | None
    buckling_angle: float
    buckling_note: str
    dynamics: ReducedStroke | None = None
    dynamic_response: OperatingResponse | None = None
    dynamics_note: str = ""
    peak: ReducedResonance | None = None
    peak_note: str = ""
    refined_peak_stress: float | None = None
    refined_dynamic_peak_stress: float | None = None
    refined_elements_per_beam: int = 0
    refined_note: str = ""

    def stress_change(self, dynamic: bool = False) -> float | None:
        """Relative change of the worst phase's beam-network peak (of the quasi-static or
        the dynamic pad loads) from the check's elements per beam to
        :attr:`refined_elements_per_beam` (None where it was not computed)."""
        r = self.dynamic_response if dynamic else self.response
        ref = self.refined_dynamic_peak_stress if dynamic else self.refined_peak_stress
        if r is None or ref is None:
            return None
        return ref / r.peak_stress - 1.0

    def stress_change_text(self, dynamic: bool = False) -> str:
        """:meth:`stress_change` as printed: ``"+x.xx %"``, ``"< 0.01 %"``, ``"not
        computed"`` (a refined solve failed: :attr:`refined_note`) or ``""`` (no check
        was asked for)."""
        c = self.stress_change(dynamic)
        if c is None:
            return "not computed" if self.refined_note else ""
        return "< 0.01 %" if abs(c) < 5e-5 else f"{c:+.2%}"

    def dynamics_dict(self) -> dict[str, Any] | None:
        """The reduced dynamics' JSON block (None without it)."""
        d = self.dynamics
        if d is None:
            return None
        dr = self.dynamic_response
        return {"model": "reduced (6-DOF pad spring from the beam network, rigid mass, "
                         "harmonic balance)",
                "stroke_amplitude_deg": math.degrees(d.stroke_amplitude),
                "ideal_pivot_stroke_amplitude_deg": math.degrees(d.ideal_pivot_amplitude),
                "frequency_Hz": d.frequency,
                "peak_von_mises_Pa": None if dr is None else dr.peak_stress,
                "peak_von_mises_refined_Pa": self.refined_dynamic_peak_stress,
                "peak_von_mises_discretisation_change": self.stress_change(dynamic=True),
                "peak_wander_m": d.peak_wander,
                "ideal_pivot_amplitude_error_pct": 100.0 * d.ideal_pivot_amplitude_error,
                "resonance_frequency_Hz": None if self.peak is None
                else self.peak.peak_frequency,
                "resonance_amplitude_deg": None if self.peak is None
                else math.degrees(self.peak.peak_amplitude),
                "ideal_pivot_resonance_frequency_Hz": None if self.peak is None
                else self.peak.ideal_peak_frequency,
                "resonance_note": self.peak_note,
                "note": d.note}

    def as_dict(self) -> dict[str, Any]:
        r = self.response
        lw = r.load_wander
        return {
            "mounting": self.mounting,
            "peak_force_N": [float(x) for x in self.loads.peak_force],
            "peak_moment_N_m": [float(x) for x in self.loads.peak_moment],
            "axis_wander_m": {
                "peak": r.peak_wander,
                "loads_share_peak": None if lw is None else float(np.max(lw)),
                "orbit": r.pad_displacement.tolist(),
                "orbit_angle_rad": r.angle.tolist(),
            },
            "peak_von_mises_Pa": r.peak_stress,
            "peak_von_mises_refined_Pa": self.refined_peak_stress,
            "peak_von_mises_discretisation_change": self.stress_change(),
            "refined_elements_per_beam": self.refined_elements_per_beam or None,
            "discretisation_note": self.refined_note,
            "unloaded_peak_von_mises_Pa": (None if r.unloaded_peak_von_mises is None
                                           else float(np.max(r.unloaded_peak_von_mises))),
            "torsional_stiffness_under_load_Nm_per_rad": [
                float(np.min(r.torsional_stiffness)), float(np.max(r.torsional_stiffness))],
            "buckling_load_factor": self.buckling_load_factor,
            "buckling_angle_deg": (None if not math.isfinite(self.buckling_angle)
                                   else math.degrees(self.buckling_angle)),
            "buckling_note": self.buckling_note,
            "stress_model": f"beam network, {r.mesh.get('elements_per_beam')} elements per "
                            "beam, no fillet concentration",
            "dynamics": self.dynamics_dict(),
            "dynamics_note": self.dynamics_note,
        }


@dataclass(frozen=True, eq=False)
class TransmissionCheck:
    """:func:`transmission_check`'s result: one :class:`MountingCheck` per mounting."""

    mountings: tuple[MountingCheck, ...]

    @property
    def recommended(self) -> MountingCheck:
        """The mounting with the smaller peak axis wander (then the lower stress)."""
        return min(self.mountings,
                   key=lambda m: (round(m.response.peak_wander, 9), m.response.peak_stress))

    def recommendation(self) -> str:
        """One sentence recommending the mounting, with the figures that decide it."""
        best = self.recommended
        others = [m for m in self.mountings if m is not best]
        text = (f"Mount the drive {best.mounting.replace('drive-', '')} to the sheet "
                f"({best.mounting}): the axis wanders {best.response.peak_wander * 1e6:.3g} um")
        if others:
            o = others[0]
            text += (f" against {o.response.peak_wander * 1e6:.3g} um {o.mounting}")
        return text + "."

    def as_dict(self) -> dict[str, Any]:
        return {"recommended_mounting": self.recommended.mounting,
                "mountings": [m.as_dict() for m in self.mountings],
                "note": "quasi-static: loads from the ideal-hinge stroke of eq. 1, the "
                        "beam network at each phase; stresses without fillet concentration"}


def _buckling(design: PivotDesign, response: OperatingResponse, loads: OperatingLoads
              ) -> tuple[float | None, float, str]:
    """Lowest linear buckling factor over the peak-stress and peak-force phases."""
    phases = {response.worst_phase,
              int(np.argmax(np.linalg.norm(response.force, axis=1)))}
    best: tuple[float, float] | None = None
    notes = []
    for i in sorted(phases):
        force, moment = response.force[i], response.moment[i].copy()
        moment[0] = 0.0  # taken by the prescribed stroke rotation
        try:
            b = pivot_buckling(design, force, moment, float(response.angle[i]),
                               model_options=CHECK_MODEL, n_modes=1)
        except fem.ModelError as exc:  # no positive critical factor: that load is stable
            notes.append(f"at {math.degrees(response.angle[i]):.3g} deg: {exc}")
            continue
        if best is None or b.load_factor < best[0]:
            best = (b.load_factor, float(response.angle[i]))
    if best is None:
        return None, math.nan, "; ".join(notes)
    note = (f"linear eigenvalue estimate about the turned pivot, lowest of the phases of "
            f"peak stress and peak force ({len(phases)} checked)")
    return best[0], best[1], note


def _worst_phase_peak(design: PivotDesign, r: OperatingResponse,
                      options: OperatingCheckOptions, model: BeamModelOptions) -> float:
    """Peak von Mises, Pa, of the worst phase of ``r`` solved again with ``model``."""
    i = r.worst_phase
    return phase_peak_stress(design, float(r.angle[i]), r.force[i], r.moment[i],
                             options=options, model_options=model)


def _refined_peak(design: PivotDesign, r: OperatingResponse, options: OperatingCheckOptions,
                  model: BeamModelOptions, which: str, notes: list[str]) -> float | None:
    """:func:`_worst_phase_peak`, or None with the reason appended to ``notes`` when the
    finer network does not converge (the check's own figures stand; only their
    discretisation check is missing, and says so)."""
    try:
        return _worst_phase_peak(design, r, options, model)
    except fem.ConvergenceError as exc:
        notes.append(f"not computed: the {which} worst phase with {model.elements_per_beam} "
                     f"elements per beam did not converge ({exc})")
        return None


def transmission_check(design: PivotDesign, solution: PeriodicSolution, *,
                       mountings: Sequence[str] = MOUNTINGS,
                       options: OperatingCheckOptions = CHECK_OPTIONS,
                       model_options: BeamModelOptions = CHECK_MODEL,
                       dynamics: bool = True,
                       progress: Progress | None = None) -> TransmissionCheck:
    """The pivot under the operating loads of ``solution`` in each mounting.

    Parameters
    ----------
    design : PivotDesign
        The pivot whose torque curve ``solution`` was computed with.
    solution : PeriodicSolution
        A stroke steady state of eq. (1).
    mountings : sequence of str
        Of :data:`flexure.dynamics.MOUNTINGS`.
    options : OperatingCheckOptions
        Phases sampled (16 by default) and the unloaded reference solve.
    model_options : BeamModelOptions
    dynamics : bool
        Also the reduced-order dynamics of the transmission as built
        (:func:`flexure.dynamics.reduced_stroke`: the pivot as a 6-DOF spring at the pad,
        tabulated from the beam network, carrying the rigid mass): its stroke amplitude
        against eq. 1's ideal hinge, the axis orbit, and the beam network's peak stress
        under its dynamic pad loads.  A reduced model that does not converge is reported
        as not computed, with the reason.
    progress : Progress, optional
        Stage ``"operating loads: <mounting>"`` counting phases, and ``"buckling"``.

    Returns
    -------
    TransmissionCheck

    Raises
    ------
    fem.ConvergenceError
        A phase of the beam network did not converge.
    """
    out = []
    spring = None
    spring_note = ""
    if dynamics:
        notify(progress, "pad spring", 0, None)
        amp = max(math.radians(30.0), 1.3 * float(np.max(np.abs(solution.angle))))
        try:
            spring = pad_spring(design, min(amp, math.radians(90.0)))
        except fem.ConvergenceError as exc:
            spring_note = f"not computed: the pad spring's path did not converge ({exc})"
    for mounting in mountings:
        loads = operating_loads(solution, mounting)

        def phase(stage: str, done: int, total: int | None, _m: str = mounting) -> None:
            notify(progress, f"operating loads: {_m}", done, total)

        resp = operating_response(design, loads.angle, loads.force, loads.moment,
                                  time=loads.time, options=options,
                                  model_options=model_options,
                                  progress=None if progress is None else phase)
        notify(progress, "buckling", 0, None)
        factor, angle, note = _buckling(design, resp, loads)
        dyn, dyn_resp, dyn_note = None, None, spring_note
        if spring is not None:
            notify(progress, f"reduced dynamics: {mounting}", 0, None)
            params = solution.parameters
            assert isinstance(params, StrokeParameters)
            try:
                dyn = reduced_stroke(design, params, mounting, spring=spring)
                dyn_resp = reduced_pad_response(design, dyn, phases=options.phases or 16,
                                                model_options=model_options,
                                                max_step=options.max_step)
            except (fem.ConvergenceError, DesignError) as exc:
                dyn, dyn_resp = None, None
                dyn_note = f"not computed: {exc}"
        peak, peak_note = None, ""
        if dyn is not None and spring is not None:
            notify(progress, f"reduced dynamics: {mounting}, resonance", 0, None)
            try:
                assert isinstance(solution.parameters, StrokeParameters)
                peak = reduced_resonance(spring, solution.parameters, mounting, start=dyn)
            except (fem.ConvergenceError, DesignError) as exc:
                peak_note = f"not computed: {exc}"
        fine = replace(model_options, elements_per_beam=2 * model_options.elements_per_beam)
        notes: list[str] = []
        refined = _refined_peak(design, resp, options, fine, "quasi-static", notes)
        refined_dyn = (None if dyn_resp is None else
                       _refined_peak(design, dyn_resp, options, fine, "dynamic", notes))
        out.append(MountingCheck(
            mounting, loads, resp, factor, angle, note, dyn, dyn_resp, dyn_note, peak,
            peak_note, refined_peak_stress=refined, refined_dynamic_peak_stress=refined_dyn,
            refined_elements_per_beam=fine.elements_per_beam, refined_note="; ".join(notes)))
    return TransmissionCheck(tuple(out))
