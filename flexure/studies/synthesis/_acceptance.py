"""Acceptance of a synthesised candidate: every check the report would make on it.

The search and its calibration aim with the beam network and the linear plate; a
candidate is *accepted* only when the checks of :func:`accept_design` pass
(issue 11, item 4):

* **stiffness at the target angle** -- the linear plate's k_t (its finest fillet
  level) times the nonlinear/linear ratio of the beam network's k_t at the target
  angle (secant T(angle) / angle, which is also the torque check, or the small-angle
  one), within the tolerance.  The plate sees the junctions' compliance, the beam
  network the geometric nonlinearity; a strongly stiffening family (leaves across
  the axis) fails here even when its linear plate k_t is on target;
* **fillet stress with its upper bound** -- the plate's fillet refinement study
  (:func:`flexure.models.fillet_stress_study`: r/2, r/4, r/8, observed order and
  Roache's band), its upper bound scaled by the beam network's nonlinear / linear
  peak-stress ratio at the target angle (at least 1: the fillets are resolved only
  linearly), at or below the allowable stress;
* **stress under the operating loads** -- that upper bound times the beam network's
  peak under the operating loads of the transmission (``target.transmission``, default
  the paper's) over its peak under the pure torque
  (:func:`flexure.studies._operating_stress.operating_load_scale`, the report's load
  case "operating loads"), at or below the allowable stress;
* **yield safety** and **fatigue safety** -- the report's yield and fatigue verdicts:
  the governing upper bound (the larger of the two above) below the material's design
  yield strength and its fatigue strength.  A material without a fatigue strength
  fails (the report's verdict would be "unknown", not OK);
* **axis drift** of the nonlinear beam network along the stroke, at most
  ``max_drift``;
* **manufacturable** -- the outline builds, and the fillets are at least the laser
  spot's radius ``min_feature / 2`` (sharp corners have no finite stress);
* with ``fillet_model="solid"`` (what ``flexure report --fillet-model solid`` judges
  by), once every check above passed: **fillet stress (3D)** -- the upper bound of the
  3D submodel study of the hot fillets
  (:func:`flexure.models._submodel_study.submodel_stress_study`), scaled like the
  plate's, at or below the allowable stress; **stress under the operating loads (3D)**
  -- the same study solved at the recommended mounting's worst phase under the operating
  loads (:func:`flexure.studies._operating_solved.solved_operating_stress`, as the report
  then solves it), its upper bound times the beam network's nonlinear / linear ratio
  there (at least 1), at or below the allowable stress; and the yield and fatigue
  verdicts on the larger of the two (**yield safety (3D)**, **fatigue safety (3D)**), the
  figure the report then governs by.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

from flexure import fem
from flexure._errors import FlexureError
from flexure.design._materials import Material
from flexure.design._pivots import MIN_FILLET, PivotDesign
from flexure.design._summary import outline
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.models._stress import fillet_stress_study
from flexure.studies.synthesis._calibration import nonlinear_ratios
from flexure.studies.synthesis._checks import Acceptance, AcceptanceCheck
from flexure.studies.synthesis._results import SynthesisTarget

if TYPE_CHECKING:
    from flexure.models._submodel_study import SubmodelStudyOptions
    from flexure.studies._operating_stress import OperatingScale

__all__ = ["DEFAULT_MAX_DRIFT", "accept_design", "strength_checks"]

#: Largest axis drift along the stroke accepted by default, m (a few per cent of the
#: paper's 2.5 mm arm; the paper's pivot drifts ~4 um at 60 deg).
DEFAULT_MAX_DRIFT = 50e-6
#: The nonlinear beam network of the acceptance (the report's default model, finer).
ACCEPT_BEAM = BeamModelOptions(elements_per_beam=16)
_ERRORS = (FlexureError, fem.ConvergenceError, fem.ModelError)


def _manufacturable(design: PivotDesign) -> AcceptanceCheck:
    smallest = max(design.min_feature / 2, MIN_FILLET)
    limit = f"outline builds, fillets >= {smallest * 1e6:.3g} um (laser spot radius)"
    try:
        outline(design)
    except FlexureError as exc:
        return AcceptanceCheck("manufacturable", False, None, f"{limit}: {exc}", "outline")
    ok = design.fillet_radius >= smallest * (1 - 1e-12)
    return AcceptanceCheck("manufacturable", ok, None,
                           limit if ok else f"{limit}: fillet_radius = "
                           f"{design.fillet_radius * 1e6:.3g} um", "outline")


def accept_design(design: PivotDesign, target: SynthesisTarget, *,
                  max_drift: float = DEFAULT_MAX_DRIFT, fillet_model: str = "plate",
                  submodel: SubmodelStudyOptions | None = None) -> Acceptance:
    """Run every check the report would make on ``design`` against ``target``.

    Parameters
    ----------
    design : PivotDesign
    target : SynthesisTarget
    max_drift : float, m
        Largest axis drift along the stroke accepted.
    fillet_model : {"plate", "solid"}
        ``"solid"``: also the 3D submodel study's upper bound (minutes per design), run
        only when every other check passed.
    submodel : SubmodelStudyOptions, optional
        Its levels (defaults of :class:`~flexure.models._submodel_study.SubmodelStudyOptions`).

    Returns
    -------
    Acceptance
        A check that could not be computed (an analysis that failed) is a failed
        check whose ``limit`` gives the reason; nothing is passed on a missing figure.
    """
    checks = [_manufacturable(design)]
    if not checks[0].passed:
        return Acceptance(tuple(checks))
    angle = target.angle
    beam_label = (f"beam network (nonlinear, {ACCEPT_BEAM.elements_per_beam} elements "
                  "per beam, 24 steps)")
    try:
        beam = analyze(design, ACCEPT_BEAM, AnalysisOptions(
            max_rotation=angle, n_steps=24, drift=True, n_modes=0))
    except _ERRORS as exc:
        checks.append(AcceptanceCheck("stiffness", False, None,
                                      f"nonlinear beam network failed: {exc}", beam_label))
        return Acceptance(tuple(checks))
    try:
        st = fillet_stress_study(design, AnalysisOptions(max_rotation=angle, drift=False,
                                                         n_modes=0))
    except (*_ERRORS, ValueError) as exc:
        checks.append(AcceptanceCheck("fillet stress", False, None,
                                      f"fillet stress study failed: {exc}", "plate"))
        return Acceptance(tuple(checks))
    plate = st.finest
    assert plate is not None
    try:
        k_ratio, scale = nonlinear_ratios(beam, target)
    except FlexureError as exc:
        checks.append(AcceptanceCheck("stiffness", False, None, str(exc), beam_label))
        return Acceptance(tuple(checks), stress=st)
    k = plate.stiffness_linear * k_ratio
    err = k / target.stiffness - 1
    fine = st.levels[-1].mesh_size
    k_source = (f"linear plate (fillet elements {fine * 1e6:.3g} um) x {beam_label} "
                f"{target.measure}/linear ratio {k_ratio:.4g}")
    checks.append(AcceptanceCheck(
        "stiffness", abs(err) <= target.tolerance, k,
        f"{target.measure} k_t {k * 1e6:.5g} uN*m/rad, {err:+.2%} of the target "
        f"(tolerance {target.tolerance:.2%})", k_source))
    upper = st.upper * scale
    checks.append(AcceptanceCheck(
        "fillet stress", bool(upper <= target.allowable_stress), upper,
        f"upper bound {upper / 1e6:.4g} MPa vs allowable {target.allowable_stress / 1e6:.4g}"
        f" MPa", f"plate fillet study ({len(st.levels)} levels, band "
        f"{st.lower / 1e6:.4g}-{st.upper / 1e6:.4g} MPa) x beam-network nonlinear/linear "
        f"stress ratio {scale:.4g} (at least 1)"))
    op_check, op = _operating_check(design, target, upper)
    op_scale = math.nan if op is None else max(1.0, op.scale_upper)
    checks.append(op_check)
    # the governing upper bound: the operating loads' (scaled by at least 1), if computed
    checks.extend(strength_checks(target.material, upper if op_check.value is None
                                  else op_check.value))
    drift = beam.axis_drift
    if drift is None or not math.isfinite(drift):
        reason = beam.not_computed.get("axis_drift", "not computed")
        checks.append(AcceptanceCheck("axis drift", False, None,
                                      f"not computed: {reason}", beam_label))
        drift = math.nan
    else:
        checks.append(AcceptanceCheck(
            "axis drift", drift <= max_drift, drift,
            f"{drift * 1e6:.4g} um vs at most {max_drift * 1e6:.4g} um", beam_label))
    torque = plate.stiffness_linear * beam.stiffness_secant / beam.stiffness_linear * angle
    if fillet_model == "solid" and all(c.passed for c in checks):
        # The 3D studies under both load cases, as the report judges them.
        solid = _solid_checks(design, target, scale, op, submodel)
        checks.extend(solid)
        if all(c.value is not None for c in solid) and len(solid) == 2:
            # the larger 3D figure governs, as in the report
            governing = max(float(c.value) for c in solid if c.value is not None)
            checks.extend(replace(c, name=f"{c.name} (3D)", source=f"3D: {c.source}")
                          for c in strength_checks(target.material, governing))
    return Acceptance(tuple(checks), stiffness=k, torque=torque, stress_upper=upper,
                      stress_ratio=scale, stress=st, axis_drift=drift,
                      operating_scale=op_scale)


def strength_checks(material: Material, governing: float) -> list[AcceptanceCheck]:
    """The report's yield and fatigue verdicts on the governing upper bound ``governing``
    (Pa): each passes only when the bound is below the strength (``flexure report``'s
    "OK"); an unknown strength fails, its verdict being "unknown".  ``value`` is the
    safety factor, strength / bound."""
    out = []
    name = material.label
    for check, strength, what in (
            ("yield safety", material.design_yield_strength, "design yield strength"),
            ("fatigue safety", material.fatigue_strength, "fatigue strength")):
        if strength is None:
            out.append(AcceptanceCheck(
                check, False, None, f"{name} has no {what}: the report's verdict on it "
                "is 'unknown'", "material data"))
            continue
        ok = bool(governing < strength)
        out.append(AcceptanceCheck(
            check, ok, strength / governing,
            f"safety factor {strength / governing:.3g} (needs > 1): the governing upper "
            f"bound {governing / 1e6:.4g} MPa vs the {what} {strength / 1e6:.4g} MPa",
            f"the larger upper bound of the fillet stress and the stress under the "
            f"operating loads; {name}"))
    return out


def _operating_check(design: PivotDesign, target: SynthesisTarget, upper: float
                     ) -> tuple[AcceptanceCheck, OperatingScale | None]:
    """The pure-torque upper bound ``upper`` under the operating loads of
    ``target.transmission``, against the allowable stress; and the load scale found
    (None if not computed)."""
    from flexure.studies._operating_stress import (
        PAD_LOAD_CONCENTRATION,
        operating_load_scale,
    )

    name = "stress under the operating loads"
    try:
        op = operating_load_scale(design, target.angle, target.transmission)
    except _ERRORS as exc:
        return AcceptanceCheck(name, False, None, f"not computed: {exc}",
                               "beam network under the operating loads"), None
    scale = max(1.0, op.scale_upper)
    value = upper * scale
    return AcceptanceCheck(
        name, bool(value <= target.allowable_stress), value,
        f"upper bound {value / 1e6:.4g} MPa vs allowable "
        f"{target.allowable_stress / 1e6:.4g} MPa",
        f"the fillet stress's upper bound x {op.scale_upper:.4g}: the beam network's peak "
        f"under the operating loads ({op.mounting}, stroke "
        f"+-{math.degrees(op.stroke_amplitude):.4g} deg), its pad loads' share "
        f"{PAD_LOAD_CONCENTRATION:g} x as concentrated, over its peak under the pure torque "
        "(at least 1: the pure torque is a load case too)"), op


def _solid_checks(design: PivotDesign, target: SynthesisTarget, scale: float,
                  op: OperatingScale | None, submodel: SubmodelStudyOptions | None
                  ) -> list[AcceptanceCheck]:
    """The 3D submodel study's upper bound x ``scale`` under the pure torque, and the
    same study solved at the worst phase of the operating loads ``op`` (its nonlinear
    ratio at least 1), against the allowable stress."""
    from flexure.models._submodel_study import submodel_stress_study
    from flexure.studies._operating_solved import solved_operating_stress

    try:
        st3 = submodel_stress_study(design, AnalysisOptions(
            max_rotation=target.angle, drift=False, n_modes=0), submodel)
    except _ERRORS as exc:
        return [AcceptanceCheck("fillet stress (3D)", False, None,
                                f"3D submodel study failed: {exc}", "solid submodel")]
    allowable = target.allowable_stress
    upper = st3.upper * scale
    out = [AcceptanceCheck(
        "fillet stress (3D)", bool(upper <= allowable), upper,
        f"upper bound {upper / 1e6:.4g} MPa vs allowable {allowable / 1e6:.4g} MPa",
        f"3D solid submodels of {len(st3.details.get('fillets', []))} hot fillets "
        f"({len(st3.levels)} levels, band {st3.lower / 1e6:.4g}-{st3.upper / 1e6:.4g} MPa) "
        f"x {scale:.4g}: the beam network's nonlinear/linear stress ratio (at least 1)")]
    name = "stress under the operating loads (3D)"
    if op is None or op.transmission is None:
        return [*out, AcceptanceCheck(name, False, None, "not computed: no operating-load "
                                      "check to take the worst phase from", "solid submodel")]
    try:
        so = solved_operating_stress(design, op.transmission.recommended, study=submodel)
    except _ERRORS as exc:
        return [*out, AcceptanceCheck(name, False, None,
                                      f"3D submodel study failed: {exc}", "solid submodel")]
    ratio = max(1.0, float(so.load["nonlinear_ratio"]))
    linear_upper = so.upper / so.nonlinear_scale
    value = linear_upper * ratio
    ld = so.load
    out.append(AcceptanceCheck(
        name, bool(value <= allowable), value,
        f"upper bound {value / 1e6:.4g} MPa vs allowable {allowable / 1e6:.4g} MPa",
        f"3D solid submodels at the worst phase of {ld['mounting']} ({ld['history']} pad "
        f"loads, {ld['operating_peak_angle_deg']:.4g} deg; linear band "
        f"{so.lower / so.nonlinear_scale / 1e6:.4g}-{linear_upper / 1e6:.4g} MPa) x "
        f"{ratio:.4g}: the beam network's nonlinear/linear ratio under that motion "
        "(at least 1)"))
    return out
