"""Synthesis from a stiffness target and a stress limit (FE beam model, small search budgets)."""

from __future__ import annotations

import math

import pytest

import flexure
from flexure._synthesis import synthesize
from flexure._synthesis_families import FAMILIES

CHEAP = flexure.AnalysisOptions(drift=False, n_modes=0)


@pytest.fixture(scope="module")
def paper() -> flexure.PivotAnalysis:
    return flexure.analyze(flexure.bhushan_tomlin(), options=CHEAP)


def test_recovers_the_paper_stiffness_under_the_paper_stress_limit(paper, tmp_path) -> None:
    target = paper.stiffness_secant  # 20.13 uN*m/rad at 60 deg
    result = synthesize(target, max_stress=0.8e9, families=("serpentine",), max_beams=10,
                        n_best=1, n_candidates=1, verify="beam")
    best = result.best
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
    written = result.export(tmp_path)
    assert [p.name for p in written] == ["pivot.dxf"] and written[0].stat().st_size > 0


def test_paper_stress_limit_with_eight_beams(paper) -> None:
    # With the paper's own peak stress as the limit and 8 beams per branch, the
    # paper's design is feasible; the optimum keeps k_t and the stress limit and
    # is no larger.  (It is 10 % shorter and narrower: the paper's peak is in the
    # connectors, in torsion, and only depends on k_t there, so the beams can
    # shrink until their own bending stress reaches the same value.)
    result = synthesize(paper.stiffness_secant, max_stress=paper.peak_von_mises,
                        families=("serpentine",), beams=(8,), n_best=1, verify="none")
    best = result.best
    d = best.design
    assert isinstance(d, flexure.SerpentinePivot) and d.n_beams == 8
    assert abs(best.stiffness_error) <= 0.01 and best.peak_von_mises <= paper.peak_von_mises
    assert 0.8e-3 < d.beam_length <= 1.0e-3 and 80e-6 < d.beam_width <= 100e-6
    assert d.beam_length / d.beam_width == pytest.approx(10, rel=0.02)


def test_torsion_bar_family() -> None:
    result = synthesize(20e-6, max_stress=0.8e9, families=("leaf-along",), verify="none")
    best = result.best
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


def test_plate_verified_design_after_calibration() -> None:
    # The plate model sees the fillet stress concentrations the beam model
    # cannot: without calibration the best 8-beam serpentine verifies at
    # k_t -5 % and a stress margin of -24 %.  The calibrated search must return
    # a design that meets both targets in the plate model.
    if getattr(flexure, "PlateModelOptions", None) is None:
        pytest.skip("no plate model")
    target = 20e-6
    result = synthesize(target, angle=math.radians(60), max_stress=0.8e9,
                        families=("serpentine",), max_beams=8, verify="auto")
    best = result.best
    v = best.verification
    assert v is not None and v.model.startswith("plate"), v
    assert abs(v.stiffness_error) <= result.target.tolerance
    assert v.stress_margin >= 0 and v.feasible
    kf, sf = result.calibration
    assert kf != 1.0 and sf > 1.0  # the plate model's stress is higher than the beam's
    d = result.as_dict()
    assert d["calibration"] == {"stiffness_factor": kf, "stress_factor": sf}


def test_no_calibration_without_plate_verification() -> None:
    result = synthesize(20e-6, max_stress=0.8e9, families=("serpentine",), beams=(8,),
                        n_best=1, verify="beam")
    assert result.calibration == (1.0, 1.0)
    assert result.as_dict()["calibration"]["stress_factor"] == 1.0
