"""Synthesis: pivot geometries from a stiffness target and a stress limit.

>>> import flexure
>>> result = flexure.synthesize(20e-6, max_stress=0.8e9)     # doctest: +SKIP
>>> result.best.design                                      # doctest: +SKIP

The search, for each design family (:data:`flexure.studies.synthesis._families.FAMILIES`):

1. an outer loop over the integer parameters (``n_beams`` in series,
   ``n_branches`` in parallel): the closed-form ideal pivot of each
   combination (stress limit -> n L, stiffness -> w) screens out the ones
   that cannot work (width below the minimum feature, too stubby, too big)
   and ranks the rest by footprint area;
2. for the best ``n_candidates`` combinations (and at least the best of every
   family), SLSQP over the continuous ``beam_length`` and ``beam_width``
   with the FE beam model (:mod:`flexure.studies.synthesis._search`): smallest
   footprint area with k_t on target and the peak von Mises stress at or
   below the limit along the whole stroke to ``angle``;
3. with ``verify="auto"``, calibration of the best few combinations to the
   plate model (:mod:`flexure.studies.synthesis._calibration`: each that misses in the
   plate model is searched again, first with the beam model for targets scaled
   by its own plate / beam ratios, then with the plate model itself; the plate's
   stress in both is scaled by the design's operating loads' factor under the worst
   phase of the starting design's operating loads, held fixed
   (:func:`flexure.studies._operating_stress.pad_load_factor`); optionally over
   several fillet radii);
4. ranking (footprint area, then stress margin; or margin first) and
   verification of the best ``n_best`` with the plate model (``"auto"``) or
   the beam model with 16 elements per beam (``"beam"``); with ``"auto"``, a
   candidate is *accepted* when it also passes every check the report would make
   (:mod:`flexure.studies.synthesis._acceptance`: k_t at the target angle with the
   nonlinear beam ratio, the fillet stress band's upper bound, that bound under the
   operating loads of ``transmission``, the axis drift, manufacturability).  Where
   none is accepted and the closest failed on its stress only (the fillet stress or
   the stress under the operating loads read over the limit, and the yield and fatigue
   verdicts with them), the calibration runs once more, aiming inside the limit by the
   ratio the acceptance read on it (plus :data:`RETRY_MARGIN`).
   ``"beam"`` and ``"none"`` give feasible candidates only
   (:attr:`SynthesisResult.best_feasible`), never accepted ones.

The stiffness targeted is the **secant** stiffness T(angle) / angle by
default (what the stroke sees at full amplitude), or the small-angle
linear one (``stiffness="linear"``).  The gap, connector, pads, holes and
fillets come from the template designs (the connector length becomes free in
the calibration).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from flexure._errors import DesignError, FlexureError
from flexure._progress import Progress
from flexure._validate import check_choice
from flexure.design._materials import Material, steel_301
from flexure.design._pivots import MIN_FILLET, PivotDesign
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.models._stress import FILLET_MODELS
from flexure.studies._workers import ignore_interrupt, stop_workers
from flexure.studies.sweeps._point import _layout_geometry
from flexure.studies.synthesis._acceptance import DEFAULT_MAX_DRIFT, accept_design
from flexure.studies.synthesis._calibration import (
    CalibrationOptions,
    Key,
    calibrate,
    key_of,
    verify_design,
)
from flexure.studies.synthesis._checks import Acceptance
from flexure.studies.synthesis._families import FAMILIES, Family, family
from flexure.studies.synthesis._results import (
    SynthesisCandidate,
    SynthesisResult,
    SynthesisTarget,
    Verification,
)
from flexure.studies.synthesis._search import ComboProblem, SearchOutcome, probe, search_combo

if TYPE_CHECKING:
    from flexure.dynamics._resonance import ResonanceOptions

__all__ = ["DEFAULT_FAMILIES", "FAMILIES", "CalibrationOptions", "SynthesisCandidate",
           "SynthesisResult", "SynthesisTarget", "Verification", "synthesize"]

DEFAULT_FAMILIES: tuple[str, ...] = ("serpentine", "leaf-across", "leaf-along")
#: The beam model of the search (the linear and nonlinear answers change by
#: < 1e-7 relative from 4 to 8 elements per beam on the paper's pivot).
SEARCH_MODEL = BeamModelOptions(elements_per_beam=4)
DEFAULT_CALIBRATION = CalibrationOptions()
_LENGTH_BOUNDS = (0.05e-3, 30e-3)
_WIDTH_MAX = 3e-3


def _allowable(material: Material, max_stress: float | None, safety: float | None,
               strength: str) -> tuple[float, str]:
    if max_stress is not None and safety is not None:
        raise DesignError("give either max_stress or safety, not both", field="max_stress")
    if max_stress is not None:
        if not (math.isfinite(max_stress) and max_stress > 0):
            raise DesignError(f"max_stress = {max_stress!r} must be > 0 Pa", field="max_stress")
        return max_stress, f"max_stress = {max_stress / 1e6:.6g} MPa"
    sf = 1.0 if safety is None else safety
    if not (math.isfinite(sf) and sf > 0):
        raise DesignError(f"safety = {safety!r} must be > 0", field="safety")
    if strength not in ("fatigue", "yield"):
        raise DesignError(f"strength = {strength!r} must be 'fatigue' or 'yield'",
                          field="strength")
    value, basis = None, strength
    if strength == "fatigue":
        value = material.fatigue_strength
    if value is None:
        value, basis = material.design_yield_strength, "design yield (fatigue unknown)" \
            if strength == "fatigue" else "design yield"
    if value is None:
        raise DesignError(f"the material {material.name!r} has no strength data: give "
                          "max_stress", field="max_stress")
    return value / sf, f"{basis} strength {value / 1e6:.6g} MPa / safety {sf:g}"


def _check_reachable(material: Material, allowable: float) -> None:
    """Raise DesignError (one line) when no design meeting ``allowable`` could be accepted.

    The acceptance requires the report's yield and fatigue verdicts to pass
    (:func:`~flexure.studies.synthesis._acceptance.strength_checks`): a limit above the
    design yield or the fatigue strength, or a material without a fatigue strength,
    would send the search to designs it must then reject."""
    name = material.label
    if material.fatigue_strength is None:
        raise DesignError(
            f"{name} has no fatigue strength, so `flexure report`'s fatigue verdict on any "
            "design is 'unknown' and the acceptance could pass none: choose a temper with "
            "fatigue data (full-hard, 3/4-hard), or verify = 'beam' for a design that is "
            "not accepted", field="temper")
    for what, strength in (("fatigue strength", material.fatigue_strength),
                           ("design yield strength", material.design_yield_strength)):
        if strength is not None and allowable > strength * (1 + 1e-12):
            raise DesignError(
                f"max_stress = {allowable / 1e6:.4g} MPa (the stress limit) is above the "
                f"{what} of {name}, "
                f"{strength / 1e6:.4g} MPa: an accepted design must pass the report's "
                f"yield and fatigue verdicts, so ask at most {strength / 1e6:.4g} MPa (the "
                "default is the fatigue strength, safety 1), or verify = 'beam' for a "
                "design that is not accepted", field="max_stress")


def _smallest_fillet(template: PivotDesign) -> float:
    """Smallest fillet radius the synthesis accepts for ``template``'s cut, m.

    The laser's round spot, ``min_feature`` across, leaves every inner corner it cuts
    rounded to at least its radius, ``min_feature / 2``: a smaller fillet cannot be
    made, and none at all (a sharp corner, 0) has no finite peak stress to verify
    (the elastic stress at a re-entrant corner is singular, so the verification's
    number would be whatever the mesh gives).  At least :data:`MIN_FILLET` (1 um).
    """
    return max(template.min_feature / 2, MIN_FILLET)


def _check_fillets(templates: Sequence[PivotDesign], radii: Sequence[float] | None) -> None:
    """Raise DesignError for a fillet radius the synthesis cannot verify (one line)."""
    for t in templates:
        lo = _smallest_fillet(t)
        limit = (f"min_feature / 2 = {lo * 1e6:.6g} um" if lo > MIN_FILLET
                 else f"{lo * 1e6:.6g} um")
        why = f"is below the smallest the laser cuts, {limit} (a sharp corner has no " \
              "finite peak stress to verify)"
        if t.fillet_radius < lo:
            raise DesignError(f"template {t.kind} pivot: fillet_radius = "
                              f"{t.fillet_radius * 1e6:.6g} um {why}", field="fillet_radius")
        for r in radii or ():
            if r < lo:
                raise DesignError(f"fillet_radii = {r * 1e6:.6g} um {why}", field="fillet_radii")


def _screen(fam: Family, template: PivotDesign, n: int, m: int, target: SynthesisTarget,
            slenderness: float, k_factor: float = 1.0, s_factor: float = 1.0
            ) -> tuple[ComboProblem | None, float, str]:
    """Closed-form start of one combination: (problem or None, estimated area, reason).

    ``k_factor`` and ``s_factor`` are FE / closed-form ratios of stiffness and
    stress measured at an earlier start (1 for the ideal closed form): the
    closed form is solved for stiffness / k_factor and stress / s_factor.
    """
    mat, t = target.material, target.thickness
    length, width = fam.starting_point(mat, t, n, m, target.stiffness / k_factor,
                                       target.allowable_stress / s_factor, target.angle)
    w_min = fam.width_minimum(template)
    if not math.isfinite(width):
        return None, math.inf, "no width gives the stiffness"
    if width < w_min:  # narrowest beam: shorter beams for the stiffness, stress drops
        k_at, _ = fam.closed_form(mat, t, n, m, length, w_min, target.angle)
        length *= k_at * k_factor / target.stiffness
        width = w_min
    if length / width < 0.7 * slenderness:
        return None, math.inf, f"too stubby (L/w = {length / width:.3g} estimated)"
    if not _LENGTH_BOUNDS[0] <= length <= _LENGTH_BOUNDS[1] or width > _WIDTH_MAX:
        return None, math.inf, (f"out of bounds (L = {length * 1e3:.4g} mm, "
                                f"w = {width * 1e3:.4g} mm estimated)")
    try:
        _, fw, fh = _layout_geometry(fam.design(template, length, width, n, m))
    except FlexureError as exc:
        return None, math.inf, f"invalid estimated design: {exc}"
    if target.footprint is not None and (fw > 1.3 * target.footprint[0]
                                         or fh > 1.3 * target.footprint[1]):
        return None, math.inf, (f"too big ({fw * 1e3:.3g} mm x {fh * 1e3:.3g} mm estimated)")
    bounds = ((max(_LENGTH_BOUNDS[0], slenderness * w_min), _LENGTH_BOUNDS[1]),
              (w_min, _WIDTH_MAX))
    return ComboProblem(
        family=fam, template=template, n_beams=n, n_branches=m,
        start=(min(max(length, bounds[0][0]), bounds[0][1]), width), bounds=bounds,
        stiffness=target.stiffness, measure=target.measure,
        allowable_stress=target.allowable_stress, footprint=target.footprint,
        slenderness=slenderness,
        options=AnalysisOptions(max_rotation=target.angle, drift=False, n_modes=0, n_steps=8),
        model=SEARCH_MODEL), fw * fh, ""


def _corrected(p: ComboProblem, target: SynthesisTarget, slenderness: float
               ) -> tuple[ComboProblem | None, float, str]:
    """Probe a combination's start with FE and move the start by the FE / ideal ratios."""
    found = probe(p)
    if isinstance(found, str):
        return None, math.inf, f"FE probe failed: {found}"
    k_fe, s_fe = found
    k_cf, s_cf = p.family.closed_form(target.material, target.thickness, p.n_beams,
                                      p.n_branches, p.start[0], p.start[1], target.angle)
    return _screen(p.family, p.template, p.n_beams, p.n_branches, target, slenderness,
                   k_factor=k_fe / k_cf, s_factor=s_fe / s_cf)


def _stage(progress: Progress | None, stage: str) -> Callable[[int, int], None] | None:
    """``progress`` as ``(done, total)`` of one stage of the synthesis."""
    if progress is None:
        return None
    outer = progress

    def count(done: int, total: int) -> None:
        outer(f"synthesis: {stage}", done, total)

    return count


def _map(function: Callable[..., Any], items: Sequence[Any], jobs: int,
         progress: Callable[[int, int], None] | None, *args: Any) -> list[Any]:
    """``[function(item, *args) for item in items]``, in worker processes if jobs > 1;
    ``progress(done, len(items))`` before the first and after each item."""
    out: list[Any] = []
    if progress is not None:
        progress(0, len(items))
    if jobs > 1 and len(items) > 1:
        with cf.ProcessPoolExecutor(max_workers=min(jobs, len(items)),
                                    initializer=ignore_interrupt) as pool:
            futures = [pool.submit(function, item, *args) for item in items]
            try:
                for fut in futures:
                    out.append(fut.result())
                    if progress is not None:
                        progress(len(out), len(items))
            except KeyboardInterrupt:  # a task can take minutes: do not wait for it
                stop_workers(pool)
                raise
        return out
    for item in items:
        out.append(function(item, *args))
        if progress is not None:
            progress(len(out), len(items))
    return out


def _candidate(o: SearchOutcome, target: SynthesisTarget,
               calibration: tuple[float, float] = (1.0, 1.0),
               verification: Verification | None = None) -> SynthesisCandidate:
    """The candidate of an outcome: numbers against the original targets, but
    ``feasible`` in the search model against the calibrated ones (stiffness /
    calibration[0], stress limit / calibration[1]).  A calibrated candidate's
    factors are its own plate / beam ratios, so this repeats its plate check, held
    to half the stiffness tolerance (the plate search aims within a quarter)."""
    kf, sf = calibration
    p = o.problem
    assert o.design is not None
    mat = target.material
    peak = o.peak_von_mises
    ys, fs = mat.design_yield_strength, mat.fatigue_strength
    fp = o.footprint
    err = o.stiffness / target.stiffness - 1
    tol = target.tolerance if calibration == (1.0, 1.0) else target.tolerance / 2
    ok = abs(o.stiffness * kf / target.stiffness - 1) <= tol \
        and peak * sf <= target.allowable_stress and not o.outline_error
    if target.footprint is not None:
        ok = ok and fp[0] <= target.footprint[0] * (1 + 1e-9) \
            and fp[1] <= target.footprint[1] * (1 + 1e-9)
    return SynthesisCandidate(
        design=o.design, family=p.family.name, n_beams=p.n_beams, n_branches=p.n_branches,
        stiffness=o.stiffness, stiffness_linear=o.stiffness_linear,
        stiffness_secant=o.stiffness_secant, peak_von_mises=peak, stiffness_error=err,
        stress_margin=target.allowable_stress / peak - 1,
        yield_safety_factor=None if ys is None else ys / peak,
        fatigue_safety_factor=None if fs is None else fs / peak,
        footprint=(float(fp[0]), float(fp[1])), area=float(fp[0] * fp[1]), feasible=ok,
        evaluations=o.evaluations,
        message=o.message + (f"; invalid outline: {o.outline_error}" if o.outline_error else ""),
        verification=verification, calibration=calibration)


def synthesize(target_stiffness: float, *, angle: float = math.radians(60.0),
               max_stress: float | None = None, safety: float | None = None,
               strength: str = "fatigue", stiffness: str = "secant",
               thickness: float = 38e-6, temper: str = "full-hard",
               material: Material | None = None,
               footprint: tuple[float, float] | None = None,
               families: Sequence[str] = DEFAULT_FAMILIES, max_beams: int = 16,
               beams: Sequence[int] | None = None,
               branches: Sequence[int] = (2,), n_best: int = 5,
               n_candidates: int | None = None, tolerance: float = 0.01,
               rank_by: str = "footprint", slenderness: float = 4.0,
               templates: Mapping[str, PivotDesign] | None = None, verify: str = "auto",
               fillet_radii: Sequence[float] | None = None,
               calibration: CalibrationOptions = DEFAULT_CALIBRATION,
               max_drift: float = DEFAULT_MAX_DRIFT, fillet_model: str = "plate",
               transmission: ResonanceOptions | None = None,
               jobs: int = 1, progress: Progress | None = None,
               ) -> SynthesisResult:
    """Search design families for pivots with a target stiffness that meet a stress limit.

    Parameters
    ----------
    target_stiffness : float, N*m/rad
        k_t to reach (paper: 20e-6).
    angle : float, rad
        Stroke amplitude at which the stress limit (and the secant stiffness)
        applies (default 60 deg).
    max_stress : float, Pa, optional
        Limit on the peak von Mises stress along the stroke.
    safety : float, optional
        Instead of ``max_stress``: the limit is the material's ``strength``
        divided by ``safety``.  With neither, ``safety = 1``.
    strength : {"fatigue", "yield"}
        Strength used with ``safety`` (fatigue falls back to the design yield
        strength where the temper has no fatigue data).
    stiffness : {"secant", "linear"}
        Which k_t to match: T(angle) / angle or the small-angle one.
    thickness : float, m
        Sheet thickness (fixed; default 38 um).
    temper : str
        AISI 301 temper (ignored when ``material`` is given).
    material : Material, optional
    footprint : (float, float), m, optional
        Largest outline width (x) and height (y).
    families : sequence of str
        Families to search (see :data:`flexure.studies.synthesis._families.FAMILIES`).
    max_beams : int
        Largest ``n_beams`` tried for serpentines (1 to max_beams).
    beams : sequence of int, optional
        The ``n_beams`` values to try instead (e.g. ``(8,)``).
    branches : sequence of int
        ``n_branches`` values tried for serpentines.
    n_best : int
        Candidates verified and reported first.
    n_candidates : int, optional
        Integer combinations searched with FE (default ``max(n_best + 3, 6)``;
        the best combination of every family is searched in any case).
    tolerance : float
        Relative tolerance on the stiffness (default 1 %).
    rank_by : {"footprint", "margin"}
        Rank feasible candidates by footprint area (then stress margin), or
        by stress margin (then area).
    slenderness : float
        Smallest beam length / width accepted (beam-model validity).
    templates : dict of str -> PivotDesign, optional
        Per family, the design whose other fields (gap, pads, holes...) are kept.
    verify : {"auto", "beam", "none"}
        ``"auto"``: calibrate the best ``calibration.combinations`` combinations
        to the plate model (:mod:`flexure.studies.synthesis._calibration`) and verify
        the reported candidates with it; ``"beam"``: verify them with the beam
        model at 16 elements per beam (no calibration); ``"none"``.
    fillet_radii : sequence of float, m, optional
        Fillet radii to try for the calibrated serpentines (the beam model is
        blind to fillets; the plate model sees their stress concentration).
        Default: the template's radius only.  Radii the design cannot take
        (>= gap / 2, > beam width / 2) are skipped.  Each, and each template's
        own radius, must be at least the laser spot's radius ``min_feature / 2``
        (and 1 um): a sharp corner has no peak stress to verify.
    calibration : CalibrationOptions
        Combinations, aims and budgets of the calibration to the plate model.
    max_drift : float, m
        Largest axis drift of the nonlinear beam network along the stroke that the
        acceptance checks allow (default 50 um).
    fillet_model : {"plate", "solid"}
        ``"solid"``: the acceptance also requires the 3D submodel study's upper bound
        within the limit (what ``flexure report --fillet-model solid`` judges by;
        minutes per candidate that passes the other checks).
    transmission : ResonanceOptions, optional
        The transmission whose operating loads the acceptance checks the stress under
        (as ``flexure report`` does; default the paper's, ``ResonanceOptions()``).
    jobs : int
        Worker processes for the FE searches.
    progress : Progress, optional
        ``progress(stage, done, total)`` before and after each FE task of each stage:
        ``"synthesis: FE probes"`` (one analysis per combination), ``"synthesis:
        search"`` (the combinations searched), ``"synthesis: plate calibration"``
        (the combinations calibrated) and ``"synthesis: verification"`` (the
        candidates verified); see :mod:`flexure._progress`.

    Returns
    -------
    SynthesisResult

    Raises
    ------
    DesignError
        Bad targets or options (a fillet radius below ``min_feature / 2``
        included).  Finding no feasible (or no verified) design
        is not an error here; :attr:`SynthesisResult.best` raises then.
    """
    if not (math.isfinite(target_stiffness) and target_stiffness > 0):
        raise DesignError(f"target stiffness = {target_stiffness!r} must be > 0 N*m/rad",
                          field="stiffness")
    if not (math.isfinite(angle) and 0 < angle <= math.pi):
        raise DesignError(f"angle = {angle!r} rad must be in (0, 180] deg", field="angle")
    if stiffness not in ("secant", "linear"):
        raise DesignError(f"stiffness = {stiffness!r} must be 'secant' or 'linear'",
                          field="stiffness")
    for name, value, lo in (("max_beams", max_beams, 1), ("n_best", n_best, 1),
                            ("n_candidates", n_candidates, 1), ("jobs", jobs, 1)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int)
                                  or value < lo):
            raise DesignError(f"{name} = {value!r} must be an integer >= {lo}", field=name)
    if rank_by not in ("footprint", "margin"):
        raise DesignError(f"rank_by = {rank_by!r} must be 'footprint' or 'margin'",
                          field="rank_by")
    if verify not in ("auto", "beam", "none"):
        raise DesignError(f"verify = {verify!r} must be 'auto', 'beam' or 'none'",
                          field="verify")
    if fillet_radii is not None:
        fillet_radii = tuple(float(r) for r in fillet_radii)
        if not fillet_radii or not all(math.isfinite(r) and r >= 0 for r in fillet_radii):
            raise DesignError(f"fillet_radii = {fillet_radii!r} must be lengths >= 0 m",
                              field="fillet_radii")
    if not (math.isfinite(max_drift) and max_drift > 0):
        raise DesignError(f"max_drift = {max_drift!r} must be > 0 m", field="max_drift")
    check_choice("fillet_model", fillet_model, FILLET_MODELS)
    if fillet_model == "solid" and verify != "auto":
        raise DesignError(f"fillet_model = 'solid' is a check of the acceptance, which runs "
                          f"with verify = 'auto' only, not {verify!r}", field="fillet_model")
    if not 0 < tolerance < 0.5:
        raise DesignError(f"tolerance = {tolerance!r} must be in (0, 0.5)", field="tolerance")
    if footprint is not None:
        footprint = (float(footprint[0]), float(footprint[1]))
        if not all(math.isfinite(v) and v > 0 for v in footprint):
            raise DesignError(f"footprint = {footprint!r} must be two lengths > 0",
                              field="footprint")
    mat = material if material is not None else steel_301(temper)
    allow, basis = _allowable(mat, max_stress, safety, strength)
    if verify == "auto":
        _check_reachable(mat, allow)
    if transmission is not None:
        from flexure.dynamics._resonance import ResonanceOptions

        if not isinstance(transmission, ResonanceOptions):
            raise DesignError(f"transmission = {transmission!r} must be a ResonanceOptions",
                              field="transmission")
    target = SynthesisTarget(target_stiffness, stiffness, angle, allow, basis, thickness, mat,
                             footprint, tolerance, transmission)
    fams = [family(f) for f in families]
    if not fams:
        raise DesignError("give at least one family", field="families")
    bases = [fam.template((templates or {}).get(fam.name), mat, thickness) for fam in fams]
    _check_fillets(bases, fillet_radii)

    screened: list[tuple[str, int, int, str]] = []
    ideal: list[ComboProblem] = []
    for fam, template in zip(fams, bases, strict=True):
        for n, m in fam.integer_combinations(max_beams, tuple(branches), beams):
            problem, _, reason = _screen(fam, template, n, m, target, slenderness)
            if problem is None:
                screened.append((fam.name, n, m, reason))
            else:
                ideal.append(problem)
    # One FE analysis per surviving combination corrects its closed form
    # (connector compliance, stress concentrations) before ranking.
    viable: list[tuple[float, ComboProblem]] = []
    for p0, (problem, area, reason) in zip(
            ideal, _map(_corrected, ideal, jobs, _stage(progress, "FE probes"), target,
                        slenderness), strict=True):
        if problem is None:
            screened.append((p0.family.name, p0.n_beams, p0.n_branches, reason))
        else:
            viable.append((area, problem))
    viable.sort(key=lambda t: t[0])
    budget = n_candidates if n_candidates is not None else max(n_best + 3, 6)
    chosen = [p for _, p in viable[:budget]]
    for fam in fams:  # the best of every family, too
        best_of = next((p for _, p in viable if p.family == fam), None)
        if best_of is not None and best_of not in chosen:
            chosen.append(best_of)
    for _, p in viable:
        if p not in chosen:
            screened.append((p.family.name, p.n_beams, p.n_branches,
                             "not searched (larger estimated footprint)"))
    if verify == "auto" and chosen:
        # The acceptance judges the stress under the operating loads too: the searches
        # hold the worst phase of the best combination's starting design (the loads
        # follow the stroke, which the stiffness target fixes) and scale each design's
        # stress by its own beam network's response to it.
        from flexure.studies.synthesis._calibration import pad_load_of

        pad = None
        for p0 in chosen:  # the first combination whose starting design builds
            try:
                start = p0.family.design(p0.template, p0.start[0], p0.start[1],
                                         p0.n_beams, p0.n_branches)
            except FlexureError:
                continue
            pad = pad_load_of(start, target)
            if pad is not None:
                break
        if pad is not None:
            chosen = [replace(p, pad_load=pad) for p in chosen]
    outcomes: list[SearchOutcome] = _map(search_combo, chosen, jobs,
                                         _stage(progress, "search"), tolerance)
    n_evaluations = len(ideal) + sum(o.evaluations for o in outcomes)

    for o in outcomes:
        if o.design is None:
            screened.append((o.problem.family.name, o.problem.n_beams, o.problem.n_branches,
                             f"search failed: {o.message}"))
    latest: dict[Key, SearchOutcome] = {key_of(o): o for o in outcomes
                                        if o.design is not None}
    factors: dict[Key, tuple[float, float]] = {}
    verified: dict[Key, Verification] = {}
    if verify == "auto" and latest:
        # Calibration to the plate model (flexure.studies.synthesis._calibration): the
        # best few combinations by the search model, each that misses in the plate
        # model searched again, finally in the plate model itself.
        first = _ranked([_candidate(o, target) for o in latest.values()], rank_by)
        pool = [_key(c) for c in first[:calibration.combinations]]
        on_calibration = _stage(progress, "plate calibration")
        searched = latest

        def calibrated(opts: CalibrationOptions) -> Any:
            return calibrate(searched, pool, target, fillet_radii, opts,
                             lambda f, items, extra: _map(f, items, jobs, on_calibration,
                                                          extra))

        done = calibrated(calibration)
        latest, factors, verified = done.outcomes, done.factors, done.verifications
        n_evaluations += done.evaluations
    def verified_ranking(outcomes: Mapping[Key, SearchOutcome],
                         factors: Mapping[Key, tuple[float, float]],
                         verified: Mapping[Key, Verification]) -> list[SynthesisCandidate]:
        return _rank_and_verify(outcomes, factors, verified, target, rank_by, verify, n_best,
                                jobs, _stage(progress, "verification"), max_drift,
                                fillet_model)

    ranked = verified_ranking(latest, factors, verified)
    best = next((c for c in ranked if c.accepted), None)
    overrun = (None if best is not None or verify != "auto"
               else _stress_overrun(ranked, target.allowable_stress))
    if overrun is not None and latest:
        # Every candidate checked failed only a stress check, the closest reading
        # `overrun` x the allowable: the plate search aims that much further inside
        # (plus RETRY_MARGIN), once.  The search's own measure holds the starting
        # design's worst phase, the acceptance each design's own stroke: their ratio
        # varies from design to design (8-19 % on the README tour's target).
        aim = 1.0 - (1.0 - calibration.stress_aim) * (1.0 - RETRY_MARGIN) / overrun
        again = calibrated(replace(calibration, stress_aim=aim))
        n_evaluations += again.evaluations
        retried = verified_ranking(again.outcomes, again.factors, again.verifications)
        if any(c.accepted for c in retried):
            ranked = retried
            best = next(c for c in ranked if c.accepted)
    return SynthesisResult(target, tuple(ranked), tuple(screened), n_evaluations, rank_by,
                           (1.0, 1.0) if best is None else best.calibration)


#: Extra margin of the one re-aimed calibration (:func:`synthesize`): the search aims
#: this much further inside than the overrun the acceptance read on the closest design.
RETRY_MARGIN = 0.02
_STRESS_CHECKS = ("fillet stress", "stress under the operating loads", "yield safety",
                  "fatigue safety")


def _stress_overrun(ranked: Sequence[SynthesisCandidate], allowable: float) -> float | None:
    """The acceptance's stress over the allowable (> 1) on the closest candidate whose
    acceptance failed on the stress checks only (the fillet stress, under the operating
    loads, and the yield and fatigue verdicts on them); None if there is none."""
    for c in ranked:
        acc = c.acceptance
        if acc is None or acc.passed:
            continue
        failed = [k for k in acc.checks if not k.passed]
        if not all(k.name in _STRESS_CHECKS for k in failed):
            return None  # the closest failed something a stress aim does not move
        stress = [k.value for k in acc.checks
                  if k.name in _STRESS_CHECKS[:2] and k.value is not None]
        over = max(stress, default=0.0) / allowable
        return over if over > 1.0 else None
    return None


def _key(c: SynthesisCandidate) -> Key:
    return (c.family, c.n_beams, c.n_branches, float(c.design.fillet_radius))


def _ranked(cands: Sequence[SynthesisCandidate], rank_by: str) -> list[SynthesisCandidate]:
    """Accepted candidates ranked (footprint or margin first), then the rest, closest
    to the targets first."""
    def order(c: SynthesisCandidate) -> tuple[float, float]:
        if rank_by == "footprint":
            return (round(c.area / 1e-9, 3), -c.stress_margin)
        return (-round(c.stress_margin, 4), c.area)

    def pending(c: SynthesisCandidate) -> bool:
        """Feasible, not yet rejected by a check, acceptance not (yet) run."""
        v = c.verification
        return c.feasible and c.acceptance is None and (v is None or v.feasible)

    good = sorted((c for c in cands if c.accepted), key=order)
    good += sorted((c for c in cands if pending(c)), key=order)

    def miss(c: SynthesisCandidate) -> float:
        v = c.verification
        if v is not None and math.isfinite(v.stiffness):
            return abs(v.stiffness_error) + max(0.0, -v.stress_margin)
        return abs(c.stiffness_error) + max(0.0, -c.stress_margin)

    # The rest by how far they miss, in their verification where they have one (a
    # calibrated design that misses by a few per cent in the plate model is closer
    # than a search-model optimum the plate model finds 40 % over the stress limit).
    rest = sorted((c for c in cands if not c.accepted and not pending(c)), key=miss)
    return good + rest


def _rank_and_verify(outcomes: Mapping[Key, SearchOutcome],
                     factors: Mapping[Key, tuple[float, float]],
                     verified: Mapping[Key, Verification], target: SynthesisTarget,
                     rank_by: str, verify: str, n_best: int, jobs: int,
                     progress: Callable[[int, int], None] | None = None,
                     max_drift: float = DEFAULT_MAX_DRIFT, fillet_model: str = "plate"
                     ) -> list[SynthesisCandidate]:
    """Candidates of all outcomes, the best ``n_best`` verified (plate for "auto",
    fine beam for "beam"), ranked by :func:`_ranked`."""
    cands = [_candidate(o, target, factors.get(k, (1.0, 1.0)), verified.get(k))
             for k, o in outcomes.items()]
    if verify == "none":
        return _ranked(cands, rank_by)
    # Verify (and with "auto" run the acceptance checks on) the top until n_best
    # accepted ones are reported or n_best + 3 are checked.
    auto = verify == "auto"
    checked = 0
    while True:
        ranked = _ranked(cands, rank_by)
        todo = [c for c in ranked[:n_best] if c.feasible and (
            c.verification is None
            or (auto and c.verification.feasible and c.acceptance is None))]
        if not todo or checked >= n_best + 3:
            return ranked
        found = _map(_check_candidate, [(c.design, c.verification) for c in todo], jobs,
                     progress, (target, auto, max_drift, fillet_model))
        checked += len(todo)
        by_id = {id(c): replace(c, verification=v, acceptance=a)
                 for c, (v, a) in zip(todo, found, strict=True)}
        cands = [by_id.get(id(c), c) for c in cands]


def _check_candidate(item: tuple[PivotDesign, Verification | None],
                     extra: tuple[SynthesisTarget, bool, float, str]
                     ) -> tuple[Verification, Acceptance | None]:
    """The verification (if not yet run) and, for ``verify="auto"`` and a feasible
    verification, the acceptance checks of one design."""
    design, v = item
    target, auto, max_drift, fillet_model = extra
    if v is None:
        v = verify_design(design, target, plate=auto)
    acc = accept_design(design, target, max_drift=max_drift, fillet_model=fillet_model) \
        if auto and v.feasible else None
    return v, acc
