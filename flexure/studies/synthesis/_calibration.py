"""Verification of synthesised candidates, and calibration of the search to it.

The search model (the beam network) cannot see what the plate model sees:
the stress concentration at the fillets of the beam roots (x1.5-1.7 on the
peak von Mises of the serpentines) and the compliance of the junctions
(-1..-2 % on k_t).  Scaling the beam model's targets by the plate / beam
ratios and searching again does not converge well: the ratios depend on
the width, the connector and the fillet, and the re-searched design has
others (k_t off by 1-2 % after four passes at the fatigue limit).  So the
best few combinations are finished in the plate model itself
(:func:`polish`): the beam-model optimum is the start of the same SLSQP
search with the plate model's k_t and peak stress and the connector length
free (at the fatigue limit the plate's peak sits in the connectors' fillets,
which the beams' dimensions cannot relieve).  The plate model is linear and
takes ~1-2 s with the fillets refined: 15-40 plate analyses per combination.

Optional fillet radii make the fillet a search variable: every pooled
combination is tried with each radius (the beam model is blind to fillets,
so its search outcome is shared; the plate polish tells them apart).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from flexure import fem
from flexure._errors import FlexureError
from flexure.design._pivots import PivotDesign, SerpentinePivot
from flexure.design._summary import outline
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.models._results import PivotAnalysis
from flexure.studies.synthesis._results import SynthesisTarget, Verification
from flexure.studies.synthesis._search import ComboProblem, SearchOutcome, evaluate, search_combo

__all__ = ["CalibrationOptions", "Key", "calibrate", "verify_design"]

#: (family, n_beams, n_branches, fillet_radius in m): one searched combination.
Key = tuple[str, int, int, float]
VERIFY_MODEL = BeamModelOptions(elements_per_beam=16)
_CONNECTOR_MAX = 1e-3
#: Trust-region factor of the plate search about the beam-model optimum.
TRUST = 2.0


@dataclass(frozen=True)
class CalibrationOptions:
    """Settings of the calibration to the plate model.

    Attributes
    ----------
    combinations : int
        Best combinations (by the search model's ranking) calibrated.
    stiffness_aim : float
        Fraction of the stiffness tolerance the plate search aims within.
    stress_aim : float
        Relative stress kept inside the limit by the plate search (0.15).  The
        acceptance judges the fillet study's upper bound under the design's own
        operating response (its stroke, every phase); the plate search sees the plate
        under the worst phase held from its start, which reads 8-18 % lower on the
        README tour's target (bench/RESULTS.md, session 14): aimed 1 % inside, as
        before, its designs passed or failed the acceptance by the last bits of the
        search's path.
    polish_iterations : int
        SLSQP iterations of the plate search at most.
    max_evaluations : int
        Plate analyses allowed per combination.
    """

    combinations: int = 2
    stiffness_aim: float = 0.25
    stress_aim: float = 0.15
    polish_iterations: int = 20
    max_evaluations: int = 40


def verify_design(design: PivotDesign, target: SynthesisTarget, plate: bool,
                  pad_load: Any = None) -> Verification:
    """Re-analyse ``design``: the plate model (defaults) or the fine beam model.

    Parameters
    ----------
    design : PivotDesign
    target : SynthesisTarget
    plate : bool
        Plate model (``PlateModelOptions()``) if True, else the beam model with
        16 elements per beam; both with 24 rotation steps to the target angle.
    pad_load : PadLoadCase, optional
        Also scale the peak by the design's operating loads' factor under it
        (:func:`flexure.studies._operating_stress.pad_load_factor`).

    Returns
    -------
    Verification
        ``feasible`` False, with the reason in ``note``, if the analysis fails.
    """
    from flexure.models._options import PlateModelOptions

    opts = AnalysisOptions(max_rotation=target.angle, n_steps=24, drift=not plate, n_modes=0)
    model: Any = PlateModelOptions() if plate else VERIFY_MODEL
    label = ("plate (PlateModelOptions defaults, linear; x the beam network's nonlinear "
             "ratios)") if plate else "beam, 16 elements per beam, 24 steps"
    try:
        a = analyze(design, model, opts)
        k_ratio = s_ratio = 1.0
        if plate:  # the linear plate, scaled by the nonlinear beam network's ratios
            b = analyze(design, BeamModelOptions(elements_per_beam=4),
                        AnalysisOptions(max_rotation=target.angle, n_steps=8, drift=False,
                                        n_modes=0))
            k_ratio, s_ratio = nonlinear_ratios(b, target)
        if pad_load is not None:
            from flexure.studies._operating_stress import pad_load_factor

            s_ratio *= pad_load_factor(design, pad_load)
            label += "; x the operating loads' factor"
    except (FlexureError, fem.ConvergenceError, fem.ModelError) as exc:
        return Verification(label, math.nan, math.nan, math.nan, math.nan, False,
                            note=f"verification failed: {exc}")
    k = (a.stiffness_secant if target.measure == "secant" else a.stiffness_linear) * k_ratio
    peak = a.peak_von_mises * s_ratio
    err = k / target.stiffness - 1
    margin = target.allowable_stress / peak - 1
    return Verification(label, k, peak, err, margin,
                        abs(err) <= target.tolerance and margin >= 0, a)


def nonlinear_ratios(beam: PivotAnalysis, target: SynthesisTarget) -> tuple[float, float]:
    """(k_t, stress) ratios, nonlinear / linear, of a beam-network analysis to the
    target angle: the targeted k_t measure over the small-angle k_t, and the peak von
    Mises along the stroke over the linear one at the angle, at least 1 (a linear
    fillet stress is scaled by it, never reduced)."""
    from flexure.models._stress import nonlinear_stress_ratio

    k = beam.stiffness_secant if target.measure == "secant" else beam.stiffness_linear
    s = nonlinear_stress_ratio(beam) if beam.nonlinear else 1.0  # beam run to target.angle
    if s is None or not math.isfinite(s):
        raise FlexureError("the beam network gave no linear stress to scale by")
    return k / beam.stiffness_linear, max(1.0, s)


def band_factor(design: PivotDesign, target: SynthesisTarget) -> float:
    """Upper bound of the plate's fillet study over its default-mesh level (>= 1), the
    margin the calibration keeps below the limit; 1 if the study cannot run."""
    from flexure.models._stress import fillet_stress_study

    try:
        st = fillet_stress_study(design, AnalysisOptions(max_rotation=target.angle,
                                                         drift=False, n_modes=0))
    except (FlexureError, fem.ConvergenceError, fem.ModelError, ValueError):
        return 1.0
    return max(1.0, st.upper / st.levels[1].peak_von_mises)


def pad_load_of(design: PivotDesign, target: SynthesisTarget) -> Any:
    """The operating loads' worst phase of ``design`` in ``target.transmission``
    (:func:`flexure.studies._operating_stress.pad_load_case`), which the plate search and
    its verification hold while they vary the design; None if it cannot be computed
    (the acceptance then fails the design, with the reason)."""
    from flexure.studies._operating_stress import pad_load_case

    try:
        return pad_load_case(design, target.angle, target.transmission)
    except (FlexureError, fem.ConvergenceError, fem.ModelError):
        return None


def key_of(o: SearchOutcome) -> Key:
    """The combination key of a search outcome (its template's fillet radius)."""
    p = o.problem
    return (p.family.name, p.n_beams, p.n_branches, float(p.template.fillet_radius))


def _with_fillet(o: SearchOutcome, radius: float) -> SearchOutcome | None:
    """``o`` with another fillet radius (None if the design does not allow it)."""
    if o.design is None or not isinstance(o.design, SerpentinePivot):
        return None
    try:
        design = replace(o.design, fillet_radius=radius)
        template = replace(o.problem.template, fillet_radius=radius)
        outline(design)
    except FlexureError:
        return None
    (l_b, (w_lo, w_hi)) = o.problem.bounds
    problem = replace(o.problem, template=template,
                      bounds=(l_b, (max(w_lo, 2 * radius), w_hi)))
    return replace(o, problem=problem, design=design, outline_error="")


def _free_connector(p: ComboProblem, design: PivotDesign, c_max: float
                    ) -> tuple[float, float, float] | None:
    """``ComboProblem.connector`` bounds (c0, c_min, c_max) that free ``design``'s
    connector from its length, down to the template's (or the minimum feature);
    None for leaves."""
    if not (isinstance(p.template, SerpentinePivot) and isinstance(design, SerpentinePivot)):
        return None
    c0 = design.connector_length
    c_lo = max(min(p.template.connector_length, c0), p.template.min_feature)
    return (c0, c_lo, max(c0, c_max))


def _recalibrated(o: SearchOutcome, target: SynthesisTarget, factors: tuple[float, float],
                  opts: CalibrationOptions) -> ComboProblem:
    """``o``'s problem for targets scaled by ``factors`` (plate / beam ratios of k_t
    and stress), from its design, the connector length free."""
    p, design = o.problem, o.design
    assert design is not None
    kf, sf = factors
    start = (getattr(design, p.family.length_field), getattr(design, p.family.width_field))
    connector = _free_connector(p, design, _CONNECTOR_MAX)
    (l_lo, l_hi), (w_lo, w_hi) = p.bounds
    bounds = ((min(l_lo, start[0]), max(l_hi, start[0])),
              (min(w_lo, start[1]), max(w_hi, start[1])))
    return replace(p, start=start, bounds=bounds, stiffness=target.stiffness / kf,
                   allowable_stress=target.allowable_stress / sf * (1 - opts.stress_aim),
                   connector=connector, max_evaluations=60)


@dataclass(frozen=True, eq=False)
class Polished:
    """The outcome of :func:`polish`: the design (with its search-model numbers),
    its plate verification, the FE analyses spent and how it went."""

    outcome: SearchOutcome
    verification: Verification
    evaluations: int
    message: str


def polish(o: SearchOutcome, target: SynthesisTarget, opts: CalibrationOptions,
           pad_load: Any = None) -> Polished:
    """Search ``o``'s combination again with the plate model, from ``o``'s design.

    The same problem as the beam-model search (:func:`search_combo`: smallest
    footprint with k_t on target and the peak stress within the limit), now
    with the plate model's k_t and peak von Mises, the connector length free
    (serpentines: the connectors' torsion stress, concentrated at the fillets,
    does not depend on the beams), a trust region of x2 about the start,
    forward-difference gradients of step 5e-2 (the stress row from the p = 16
    norm of :func:`flexure.studies.synthesis._search.smooth_peak`), the stiffness aimed
    within ``stiffness_aim * tolerance`` and the stress ``stress_aim`` inside the
    limit.  An answer still over the limit is scaled up (:func:`_repair`).  The
    plate design found is analysed with the search model again (for its numbers)
    and verified by the plate model.
    """
    from flexure.models._options import PlateModelOptions

    p, d0 = o.problem, o.design
    assert d0 is not None
    start = (getattr(d0, p.family.length_field), getattr(d0, p.family.width_field))
    # A trust region of x / TRUST .. x * TRUST about the start: the plate model's
    # mesh grows with the pivot, and far designs are not what the start promised.
    c0 = getattr(d0, "connector_length", 0.0)
    connector = _free_connector(p, d0, min(_CONNECTOR_MAX, p.connector_ratio * start[1] * TRUST,
                                           c0 * TRUST * TRUST))
    (l_lo, l_hi), (w_lo, w_hi) = p.bounds
    plate_problem = replace(
        p, start=start, connector=connector, model=PlateModelOptions(),
        bounds=((max(l_lo, start[0] / TRUST), min(l_hi, start[0] * TRUST)),
                (max(w_lo, start[1] / TRUST), min(w_hi, start[1] * TRUST))),
        allowable_stress=target.allowable_stress * (1 - opts.stress_aim),
        stiffness=target.stiffness, max_evaluations=opts.max_evaluations,
        max_iterations=opts.polish_iterations, fe_step=5e-2, ftol=1e-4, key_digits=5,
        smooth_stress_power=16.0, pad_load=pad_load)
    found = search_combo(plate_problem, target.tolerance * opts.stiffness_aim)
    message = f"plate search: {found.message}"
    if found.design is None:
        v = verify_design(d0, target, plate=True, pad_load=pad_load)
        return Polished(o, replace(v, note=message), found.evaluations + 1, message)
    design, v, n_repair = _repair(found.design, p, target, opts, pad_load=pad_load)
    if n_repair:
        message += f"; scaled up in {n_repair} step(s) to meet the plate's stress limit"
    try:
        out = evaluate(p, design, message=f"{o.message}; {message}",
                       evaluations=o.evaluations)
    except (FlexureError, fem.ConvergenceError) as exc:
        return Polished(o, replace(v, feasible=False, note=f"search model failed: {exc}"),
                        found.evaluations + n_repair + 1, message)
    return Polished(out, v, found.evaluations + n_repair + 2, message)


def _repair(design: PivotDesign, p: ComboProblem, target: SynthesisTarget,
            opts: CalibrationOptions, steps: int = 4, *, pad_load: Any = None
            ) -> tuple[PivotDesign, Verification, int]:
    """Scale a plate-search answer that misses the stress limit until it meets it.

    The SLSQP answer can end a few per cent over the limit (its stress gradients
    are noisy).  Scaling the beam length, width and connector by ``f`` leaves the
    bending k_t ~ w / L unchanged and divides the beams' bending and the
    connectors' torsion stress by ``f`` (the fillet radius stays, so its
    concentration changes a little); the width then takes the residual k_t
    error (k_t ~ w).  ``f = sigma / sigma_aim``, at most ``steps`` plate analyses.
    Returns (design, its verification, analyses run after the first).
    """
    fam = p.family
    v = verify_design(design, target, plate=True, pad_load=pad_load)
    done = 0
    sigma_aim = target.allowable_stress * (1 - opts.stress_aim)
    while not v.feasible and done < steps and math.isfinite(v.peak_von_mises):
        f = max(1.0, v.peak_von_mises / sigma_aim)
        g = target.stiffness / v.stiffness
        q = p.resolution
        length = math.ceil(getattr(design, fam.length_field) * f / q) * q
        width = round(getattr(design, fam.width_field) * f * g / q) * q
        try:
            nxt = fam.design(design, length, width, p.n_beams, p.n_branches)
            if isinstance(nxt, SerpentinePivot):
                nxt = replace(nxt, connector_length=math.ceil(nxt.connector_length * f / q) * q)
            outline(nxt)
        except FlexureError:
            break
        design, v = nxt, verify_design(nxt, target, plate=True, pad_load=pad_load)
        done += 1
    return design, v, done


@dataclass(frozen=True)
class Calibrated:
    """What the calibration leaves: per key the latest outcome, its factors and
    its verification (of that outcome's design), and the FE analyses spent."""

    outcomes: dict[Key, SearchOutcome]
    factors: dict[Key, tuple[float, float]]
    verifications: dict[Key, Verification]
    evaluations: int


def calibrate(outcomes: Mapping[Key, SearchOutcome], pool: Sequence[Key],
              target: SynthesisTarget, fillet_radii: Sequence[float] | None,
              opts: CalibrationOptions,
              run: Callable[[Callable[..., Any], Sequence[Any], Any], list[Any]],
              ) -> Calibrated:
    """Plate-verify the pooled combinations; polish the ones that miss with the plate model.

    Parameters
    ----------
    outcomes : dict of Key -> SearchOutcome
        Search-model outcomes of all combinations (copied, not changed).
    pool : sequence of Key
        The combinations to calibrate, best first.
    target : SynthesisTarget
    fillet_radii : sequence of float, m, or None
        Radii to try for every pooled serpentine (None: the template's only).
    opts : CalibrationOptions
    run : callable
        ``run(function, items, extra)`` maps ``function(item, extra)`` over
        ``items`` (serially or in worker processes).

    Returns
    -------
    Calibrated
        ``factors``: plate / search-model ratios (k_t, stress) at each pooled
        key's final design (its search-model numbers times these are the plate's).
    """
    latest = dict(outcomes)
    members: list[Key] = []
    for key in pool:
        o = latest[key]
        radii = [key[3]] if fillet_radii is None else list(fillet_radii)
        for r in radii:
            variant = o if r == key[3] else _with_fillet(o, r)
            if variant is None:
                continue
            k = (key[0], key[1], key[2], float(r))
            latest[k] = variant
            if k not in members:
                members.append(k)
    done: list[Polished] = run(_calibrate_one, [latest[k] for k in members], (target, opts))
    factors: dict[Key, tuple[float, float]] = {}
    verified: dict[Key, Verification] = {}
    evaluations = 0
    for k, c in zip(members, done, strict=True):
        latest[k], verified[k] = c.outcome, c.verification
        evaluations += c.evaluations
        v, o = c.verification, c.outcome
        if math.isfinite(v.stiffness) and math.isfinite(v.peak_von_mises):
            factors[k] = (v.stiffness / o.stiffness, v.peak_von_mises / o.peak_von_mises)
    return Calibrated(latest, factors, verified, evaluations)


def _calibrate_one(o: SearchOutcome, extra: tuple[SynthesisTarget, CalibrationOptions]
                   ) -> Polished:
    """Verify ``o`` with the plate model; polish it if it misses."""
    target0, opts = extra
    target = target0
    band, pad = 1.0, None
    if o.design is not None:
        # Aim at the fillet study's upper bound (its ratio to the single plate level the
        # calibration sees, measured at the start) under the operating loads (the start's
        # worst phase, held: every plate evaluation is scaled by its own factor under
        # it); the acceptance checks (._acceptance) judge the final design.
        band, pad = band_factor(o.design, target0), pad_load_of(o.design, target0)
        target = replace(target0, allowable_stress=target0.allowable_stress / band)
    v = (verify_design(o.design, target, plate=True, pad_load=pad)
         if o.design is not None else None)
    if v is None or v.feasible:
        assert v is not None
        return Polished(o, v, 1, "plate-verified as found")
    # One search of the beam model for targets scaled by this design's plate / beam
    # ratios (connector free) brings the start near the plate's optimum: at the
    # fatigue limit the plate's stress is 1.6x the beam model's, too far for the
    # plate search's trust region.
    assert o.design is not None
    factors = (v.stiffness / o.stiffness, v.peak_von_mises / o.peak_von_mises)
    moved = search_combo(_recalibrated(o, target, factors, opts),
                         target.tolerance * opts.stiffness_aim)
    start = moved if moved.design is not None and not moved.outline_error else o
    done = polish(start, target, opts, pad_load=pad)
    spent = done.evaluations + 1 + moved.evaluations
    # The band and the operating loads change with the design: both are measured again at
    # the polished design, which is polished once more if the band grew by more than half
    # the stress aim or if, under its own loads' worst phase, it misses the limit (its
    # stroke, and so its pad loads, differ from the start's).
    d1 = done.outcome.design
    if d1 is not None and done.verification.feasible:
        band1 = band_factor(d1, target0)
        pad1 = pad_load_of(d1, target0) if pad is not None else None
        target1 = replace(target0, allowable_stress=target0.allowable_stress / band1)
        why = []
        if band1 > band * (1 + opts.stress_aim / 2):
            why.append(f"the band {band1:.4g} (was {band:.4g})")
        if pad1 is not None:
            spent += 1
            if not verify_design(d1, target1, plate=True, pad_load=pad1).feasible:
                why.append("its own operating loads")
        if why:
            again = polish(done.outcome, target1, opts,
                           pad_load=pad1 if pad1 is not None else pad)
            spent += again.evaluations
            if again.verification.feasible:
                return replace(again, evaluations=spent,
                               message=again.message + "; polished again for "
                               + " and ".join(why))
    return replace(done, evaluations=spent)
