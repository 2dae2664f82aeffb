"""Synthesis from a stiffness target and a stress limit (FE beam model, small search budgets)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import flexure
from flexure.models._options import SolidModelOptions
from flexure.studies.synthesis._calibration import CalibrationOptions
from flexure.studies.synthesis._families import FAMILIES
from flexure.studies.synthesis._synthesis import synthesize

CHEAP = flexure.AnalysisOptions(drift=False, n_modes=0)


@pytest.fixture(scope="module")
def paper() -> flexure.PivotAnalysis:
    return flexure.analyze(flexure.bhushan_tomlin(), options=CHEAP)


def test_recovers_the_paper_stiffness_under_the_paper_stress_limit(paper, tmp_path) -> None:
    target = paper.stiffness_secant  # 20.13 uN*m/rad at 60 deg
    result = synthesize(target, max_stress=0.8e9, families=("serpentine",), max_beams=10,
                        n_best=1, n_candidates=1, verify="beam")
    best = result.best_feasible
    # Beam verification is not the report's checks (no fillet stress band): feasible,
    # never accepted (issue 11, item 4).
    assert not best.accepted and best.acceptance is None
    # The brief's bar is 2 %; the search itself holds the default 1 % tolerance.
    assert abs(best.stiffness / target - 1) <= 0.01
    assert best.peak_von_mises <= 0.8e9
    v = best.verification
    assert v is not None and v.feasible and "16 elements" in v.model
    # The finer model agrees with the search model (the beam model is converged
    # in elements per beam: < 1e-6 relative between 4 and 16 elements).
    assert abs(v.stiffness / target - 1) <= 0.02 and v.peak_von_mises <= 0.8e9
    # The paper's pivot meets both targets at 0.49 GPa, so the smallest pivot
    # that meets them cannot be larger than it.
    fw, fh = flexure.summarize(flexure.bhushan_tomlin()).footprint
    assert best.area <= fw * fh
    written = result.export(tmp_path, candidate=best)
    assert [p.name for p in written] == ["pivot.dxf"] and written[0].stat().st_size > 0


def test_paper_stress_limit_with_eight_beams(paper) -> None:
    # With the paper's own peak stress as the limit and 8 beams per branch, the
    # paper's design is feasible; the optimum keeps k_t and the stress limit and
    # is no larger.  (It is 10 % shorter and narrower: the paper's peak is in the
    # connectors, in torsion, and only depends on k_t there, so the beams can
    # shrink until their own bending stress reaches the same value.)
    result = synthesize(paper.stiffness_secant, max_stress=paper.peak_von_mises,
                        families=("serpentine",), beams=(8,), n_best=1, verify="none")
    best = result.best_feasible
    d = best.design
    assert isinstance(d, flexure.SerpentinePivot) and d.n_beams == 8
    assert abs(best.stiffness_error) <= 0.01 and best.peak_von_mises <= paper.peak_von_mises
    # No larger than the paper's: neither longer nor wider beams.
    p = paper.design
    assert d.beam_length <= p.beam_length * (1 + 1e-9)
    assert d.beam_width <= p.beam_width * (1 + 1e-9)


def test_torsion_bar_family() -> None:
    result = synthesize(20e-6, max_stress=0.8e9, families=("leaf-along",), verify="none")
    best = result.best_feasible
    assert best.family == "leaf-along" and best.feasible
    # Closed form for a thin torsion bar (tau = G t theta / L, von Mises sqrt(3) tau):
    # L ~ sqrt(3) G t theta / sigma = 6.4 mm; the FE value lies within 20 %.
    m = flexure.steel_301("full-hard")
    ideal = math.sqrt(3) * m.shear_modulus * 38e-6 * math.radians(60) / 0.8e9
    assert best.design.length == pytest.approx(ideal, rel=0.2)


def test_safety_factor_uses_the_fatigue_strength() -> None:
    # Full-hard 301: fatigue 552 MPa (materials-301.md) / 1.5.
    result = synthesize(20e-6, safety=1.5, families=("leaf-along",), verify="none",
                        footprint=(0.5e-3, 0.5e-3))
    assert result.target.allowable_stress == pytest.approx(552e6 / 1.5)
    assert "fatigue" in result.target.stress_basis
    # Nothing fits in 0.5 mm x 0.5 mm: screened out, best explains it.
    assert not result.feasible and result.screened
    with pytest.raises(flexure.DesignError, match="no design"):
        _ = result.best


def test_bad_targets_raise() -> None:
    with pytest.raises(flexure.DesignError, match="not both"):
        synthesize(20e-6, max_stress=0.8e9, safety=1.5)
    with pytest.raises(flexure.DesignError, match="leaf-along"):
        synthesize(20e-6, families=("zigzag",))
    with pytest.raises(flexure.DesignError, match="stiffness"):
        synthesize(-1.0)
    assert set(FAMILIES) >= {"serpentine", "leaf-across", "leaf-along"}


def test_a_limit_no_accepted_design_can_meet_is_refused_before_any_work() -> None:
    # Accepted means every verdict of `flexure report` passes, yield and fatigue included
    # (issue 11): a limit above full-hard 301's fatigue strength (552 MPa, AZoM via
    # materials-301.md) or design yield (793 MPa, the compressive yield), or a temper
    # without a fatigue strength, would send the search to designs it must reject.
    for kwargs, field, text in (
            ({"max_stress": 0.8e9}, "max_stress", "fatigue strength of AISI 301 stainless "
             "steel (full-hard), 552 MPa"),
            ({"safety": 1.0, "strength": "yield"}, "max_stress", "552 MPa"),
            ({"temper": "1/2-hard"}, "temper", "no fatigue strength")):
        with pytest.raises(flexure.DesignError) as exc:
            synthesize(20e-6, families=("serpentine",), beams=(8,), **kwargs)
        assert exc.value.field == field and text in str(exc.value), str(exc.value)
        assert "\n" not in str(exc.value)
    # The same limits are fine where nothing is accepted (verify "beam" / "none"), and
    # the fatigue strength itself is the default limit.
    from flexure.studies.synthesis._synthesis import _check_reachable

    _check_reachable(flexure.steel_301("full-hard"), 552e6)
    _check_reachable(flexure.steel_301("3/4-hard"), 600e6)


def test_strength_checks_are_the_reports_verdicts() -> None:
    # The report's yield / fatigue "OK" is the governing upper bound strictly below the
    # strength (flexure.models._stress.judge_below); its factor is strength / bound.
    from flexure.studies.synthesis._acceptance import strength_checks

    m = flexure.steel_301("full-hard")  # design yield 793 MPa, fatigue 552 MPa
    by = {c.name: c for c in strength_checks(m, 600e6)}
    assert by["yield safety"].passed and by["yield safety"].value == pytest.approx(793 / 600)
    assert not by["fatigue safety"].passed
    assert by["fatigue safety"].value == pytest.approx(552 / 600)
    assert not any(c.passed for c in strength_checks(m, 793e6))  # at the strength: not OK
    soft = {c.name: c for c in strength_checks(flexure.steel_301("1/2-hard"), 100e6)}
    assert soft["yield safety"].passed
    assert not soft["fatigue safety"].passed and soft["fatigue safety"].value is None


def test_fillet_radii_below_the_laser_spot_radius_raise() -> None:
    # A sharp corner (0) has no finite peak stress to verify, and a round spot of
    # min_feature = 25 um cannot cut a corner tighter than its radius, 12.5 um.  Checked
    # before any FE work, with one line naming the field.
    import dataclasses

    from flexure.studies.synthesis._synthesis import _check_fillets

    for radii in ([0.0], [20e-6, 12e-6]):
        with pytest.raises(flexure.DesignError) as exc:
            synthesize(20e-6, fillet_radii=radii)
        assert exc.value.field == "fillet_radii"
        assert "\n" not in str(exc.value) and "12.5 um" in str(exc.value)
    sharp = dataclasses.replace(flexure.bhushan_tomlin(), fillet_radius=0.0)
    with pytest.raises(flexure.DesignError) as exc:
        synthesize(20e-6, templates={"serpentine": sharp}, families=("serpentine",))
    assert exc.value.field == "fillet_radius" and "\n" not in str(exc.value)
    # the limit follows the template's min_feature; the paper's 20 um fillet at 25 um
    # features (and the README's --fillets 20um,35um) pass, as does exactly 12.5 um
    paper = flexure.bhushan_tomlin()
    _check_fillets([paper], [20e-6, 35e-6, 12.5e-6])
    coarse = dataclasses.replace(paper, min_feature=50e-6)
    with pytest.raises(flexure.DesignError, match="min_feature / 2 = 25 um"):
        _check_fillets([coarse], None)  # its own 20 um fillet
    with pytest.raises(flexure.DesignError, match="fillet_radii = 24 um"):
        _check_fillets([dataclasses.replace(coarse, fillet_radius=30e-6)], [30e-6, 24e-6])


# ~200 s; the README's synthesize line runs the same calibrated synthesis through the CLI,
# checked against the same independent models by
# tests/test_examples_and_readme.py::test_readme_synthesized_design_meets_its_targets.
@pytest.mark.slow
def test_plate_verified_design_after_calibration() -> None:
    # The plate model sees the fillet stress concentrations the beam model cannot:
    # the beam-model optimum of the 8-beam serpentine verifies in the plate model
    # at k_t -1 % and a stress margin of -29 % (1.4 GPa for the 0.8 GPa limit, the
    # fillets refined to r / 4).  The contract: the accepted design meets both targets
    # in the plate model, its own verification, and models that took no part in the
    # search agree.  (How the search gets there -- its calibration factors, the number
    # of passes -- moves with every numpy / scipy / triangle release and is not tested.)
    # Accepted means every verdict of the report passes, fatigue included: under the
    # paper's transmission (+-60 deg) no serpentine of this template gets below full-hard
    # 301's fatigue strength (README), so the target is a +-40 deg stroke (actuator
    # amplitude 0.55 mm) at the default limit, that fatigue strength.
    target, angle = 20e-6, math.radians(40)
    transmission = flexure.ResonanceOptions(z_max=0.55e-3)
    result = synthesize(target, angle=angle, families=("serpentine",), beams=(8,), n_best=1,
                        calibration=CalibrationOptions(combinations=1),
                        transmission=transmission)
    limit = result.target.allowable_stress
    assert limit == pytest.approx(552e6)  # materials-301.md, full hard
    best = result.best
    v = best.verification
    assert v is not None and v.model.startswith("plate"), v
    assert abs(v.stiffness / target - 1) <= result.target.tolerance
    assert v.peak_von_mises <= limit
    assert v.stress_margin >= 0 and v.feasible and best.accepted
    # Re-analysed through the public API in the plate model (a new mesh and solve),
    # the design meets the same targets.
    again = flexure.analyze(best.design, flexure.PlateModelOptions(),
                            flexure.AnalysisOptions(max_rotation=angle, drift=False,
                                                    n_modes=0))
    assert abs(again.stiffness_linear / target - 1) <= result.target.tolerance
    assert again.peak_von_mises <= limit
    # An independent model: the linear quadratic-tet solid (h = 50 um, 2 layers), which
    # agrees with the plate on k_t to 0.5 % on the presets (test_cross_model.py), gives
    # the target within the synthesis tolerance plus that model difference.
    solid = flexure.analyze(best.design, SolidModelOptions(nonlinear=False, mesh_size=50e-6),
                            flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=2))
    assert abs(solid.stiffness_linear / target - 1) <= result.target.tolerance + 0.005
    # The reason for the plate verification: the beam network, blind to the fillets,
    # reads the same design's peak stress far lower (0.45 vs 0.78 GPa on the paper's
    # pivot, README), so its stress could not have been trusted.
    beam = flexure.analyze(best.design, options=flexure.AnalysisOptions(
        max_rotation=angle, drift=False, n_modes=0))
    assert beam.peak_von_mises < v.peak_von_mises / 1.2
    kf, sf = result.calibration
    d = result.as_dict()
    assert d["calibration"] == {"stiffness_factor": kf, "stress_factor": sf}
    assert d["best"] == 0 and d["candidates"][0]["accepted"] is True
    # Accepted means the report's own checks pass (issue 11, item 4): its governing
    # stress band (the plate's fillet refinement study) is below the limit, and the
    # report's nonlinear beam network gives the secant k_t at 60 deg within the
    # tolerance plus the plate / beam difference on the paper's pivot (0.6 %,
    # test_cross_model.py) and an axis drift within the default 50 um.
    from flexure.models._stress import judge_below

    rep = flexure.report(best.design, options=flexure.AnalysisOptions(max_rotation=angle),
                         resonance_options=transmission)
    assert rep.stress is not None and judge_below(rep.stress, limit) == "below"
    assert rep.operating_stress is not None  # the operating loads are a load case of it
    assert judge_below(rep.operating_stress, limit) == "below"
    # ... and the report's yield and fatigue verdicts, on its governing figure, are OK.
    doc = rep.as_dict()
    assert doc["yield_verdict"] == "below" and doc["fatigue_verdict"] == "below"
    assert rep.analysis.axis_drift is not None and rep.analysis.axis_drift <= 50e-6
    # (The report's own k_t is its beam network's, which reads these wide-beamed designs
    # 3-7 % stiff: it cannot see the junctions' compliance, which the plate and the solid
    # above do.  The k_t checks independent of the search are the solid's.)
    acc = best.acceptance
    assert acc is not None and acc.passed
    assert {c.name for c in acc.checks} == {"manufacturable", "stiffness", "fillet stress",
                                           "stress under the operating loads", "axis drift",
                                           "yield safety", "fatigue safety"}


def test_acceptance_rejects_a_leaf_the_linear_plate_passes() -> None:
    # Issue 11's case: `synthesize --families leaf-across` offered this leaf (k_t on
    # target in the linear plate), which `flexure report` then found at 3.3x the torque
    # at 60 deg, 1.4 GPa and 6 mm of axis drift.  A leaf across the axis bends and
    # stretches: the report's nonlinear beam network (a model that took no part in
    # the acceptance's plate study) reads its secant k_t far off the target, and the
    # acceptance checks must reject it on stiffness, stress and drift.
    from flexure.studies.synthesis._acceptance import accept_design
    from flexure.studies.synthesis._results import SynthesisTarget

    leaf = flexure.LeafPivot(length=8.3501e-3, width=189.2e-6, orientation="across")
    target = SynthesisTarget(20e-6, "secant", math.radians(60), 0.552e9, "fatigue", 38e-6,
                             leaf.material, None, 0.01)
    linear_plate = flexure.analyze(leaf, flexure.PlateModelOptions(), CHEAP)
    assert abs(linear_plate.stiffness_linear / 20e-6 - 1) < 0.05  # what fooled the old check
    beam = flexure.analyze(leaf, options=flexure.AnalysisOptions(n_modes=0))
    assert beam.stiffness_secant > 2 * 20e-6  # strongly stiffening at 60 deg
    acc = accept_design(leaf, target)
    failed = {c.name for c in acc.failed}
    # The stress under the operating loads is the fillet stress's bound scaled by at
    # least 1, so it fails with it.
    # The report's yield and fatigue verdicts fail with them (1.4 GPa against full-hard
    # 301's 793 MPa design yield and 552 MPa fatigue strength, materials-301.md).
    assert not acc.passed and failed == {"stiffness", "fillet stress", "axis drift",
                                         "stress under the operating loads",
                                         "yield safety", "fatigue safety"}
    stiff = next(c for c in acc.checks if c.name == "stiffness")
    assert stiff.value == pytest.approx(beam.stiffness_secant, rel=0.05)


def test_verification_failure_is_not_a_design() -> None:
    # Without calibration (no combination calibrated) the beam-model optimum goes to
    # the plate verification as it is and fails there (stress margin ~ -29 %): the
    # result must not offer it as the best design.
    # The default limit, full-hard 301's fatigue strength (552 MPa), for the +-40 deg
    # stroke of test_plate_verified_design_after_calibration.
    result = synthesize(20e-6, angle=math.radians(40), families=("serpentine",), beams=(8,),
                        n_best=1, calibration=CalibrationOptions(combinations=0),
                        transmission=flexure.ResonanceOptions(z_max=0.55e-3))
    c = result.candidates[0]
    assert c.feasible and c.verification is not None and not c.verification.feasible
    assert not c.accepted and not result.accepted
    with pytest.raises(flexure.DesignError, match="in the verification"):
        _ = result.best
    assert result.as_dict()["best"] is None


def test_fillet_variants_share_the_search_and_skip_invalid_radii() -> None:
    from flexure.studies.synthesis._calibration import _with_fillet
    from flexure.studies.synthesis._search import SearchOutcome

    result = synthesize(20e-6, max_stress=0.8e9, families=("serpentine",), beams=(8,),
                        n_best=1, verify="none")
    c = result.best_feasible
    # A stand-in outcome of that design (problem fields are what _with_fillet uses).
    from flexure.studies.synthesis._families import family
    from flexure.studies.synthesis._synthesis import _screen

    fam = family("serpentine")
    problem, _, _ = _screen(fam, fam.template(None, c.design.material, 38e-6), 8, 2,
                            result.target, 4.0)
    assert problem is not None
    o = SearchOutcome(problem, c.design, stiffness=c.stiffness, peak_von_mises=c.peak_von_mises,
                      footprint=c.footprint)
    w, gap = c.design.beam_width, c.design.gap
    r = 0.45 * w  # allowed: below w / 2 (the beam) and gap / 2 (the slot)
    assert r < gap / 2
    wider = _with_fillet(o, r)
    assert wider is not None and wider.design.fillet_radius == r
    assert wider.problem.template.fillet_radius == r
    assert wider.problem.bounds[1][0] >= 2 * r  # w >= 2 r
    assert wider.stiffness == o.stiffness  # the beam model is blind to fillets
    assert _with_fillet(o, 0.51 * w) is None  # more than the beam allows
    assert _with_fillet(o, 50e-6) is None  # = gap / 2: the slot would close


def test_no_calibration_without_plate_verification() -> None:
    result = synthesize(20e-6, max_stress=0.8e9, families=("serpentine",), beams=(8,),
                        n_best=1, verify="beam")
    assert result.calibration == (1.0, 1.0)
    assert result.as_dict()["calibration"]["stress_factor"] == 1.0


def test_smooth_peak_is_an_area_weighted_p_norm() -> None:
    # Closed form on two unit right triangles (a unit square) with nodal values:
    # node areas are (sum of adjacent triangle areas) / 3.
    from types import SimpleNamespace

    from flexure.studies.synthesis._search import smooth_peak

    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    tri = np.array([[0, 1, 2], [0, 2, 3]])
    field = SimpleNamespace(points=pts, triangles=tri, values=np.full(4, 3.0))
    a = SimpleNamespace(stress_field=field, peak_von_mises=3.0)
    assert smooth_peak(a, 16) == pytest.approx(3.0, rel=1e-14)  # a constant field
    vals = np.array([1.0, 2.0, 4.0, 1.0])
    a = SimpleNamespace(stress_field=SimpleNamespace(points=pts, triangles=tri, values=vals),
                        peak_von_mises=4.0)
    areas = np.array([2, 1, 2, 1]) * 0.5 / 3  # nodes 0 and 2 touch both triangles
    for p in (2.0, 16.0):
        expect = (areas @ vals**p / areas.sum()) ** (1 / p)
        assert smooth_peak(a, p) == pytest.approx(expect, rel=1e-12)
    assert smooth_peak(a, 2) < smooth_peak(a, 16) < 4.0


def test_the_re_aim_reads_the_closest_candidates_stress_overrun() -> None:
    """synthesize's one re-aimed calibration starts from the closest rejected candidate
    whose failed checks are all stress checks: its larger stress reading over the
    allowable; none where the closest failed something else, or nothing was over."""
    from types import SimpleNamespace

    from flexure.studies.synthesis._checks import Acceptance, AcceptanceCheck
    from flexure.studies.synthesis._synthesis import _stress_overrun

    def cand(*checks: tuple[str, bool, float | None]) -> SimpleNamespace:
        return SimpleNamespace(acceptance=Acceptance(tuple(
            AcceptanceCheck(n, ok, v, "limit", "source") for n, ok, v in checks)))

    stress = cand(("stiffness", True, 20e-6), ("fillet stress", True, 500e6),
                  ("stress under the operating loads", False, 559e6),
                  ("fatigue safety", False, 0.987))
    assert _stress_overrun([stress], 552e6) == pytest.approx(559 / 552)
    drift = cand(("axis drift", False, 80e-6), ("fillet stress", False, 600e6))
    assert _stress_overrun([drift, stress], 552e6) is None  # the closest: not a stress
    unchecked = SimpleNamespace(acceptance=None)
    assert _stress_overrun([unchecked, stress], 552e6) == pytest.approx(559 / 552)
    assert _stress_overrun([cand(("stiffness", False, 25e-6))], 552e6) is None
