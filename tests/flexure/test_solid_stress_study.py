"""The solid model's stress refinement study: fillet elements and layers refined together.

The bending leaf (1 mm x 0.1 mm x 38 um across the axis, 20 um fillets where it meets
its pads), linear, 50 um far-field mesh: small enough for a test, and a fillet radius
comparable to the thickness as on the paper's pivot.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import flexure
from flexure.design._presets import bending_leaf
from flexure.models._stress import judge_below, solid_study_levels
from tests.flexure.test_solid_layers import LIN, fillet_peak

MIDDLE = flexure.SolidModelOptions(mesh_size=50e-6, fillet_mesh_size=10e-6, layers=2,
                                   nonlinear=False)


@pytest.fixture(scope="module")
def study() -> tuple[flexure.PivotAnalysis, object, object]:
    """The report of the middle level with the solid study (its analysis reused)."""
    rep = flexure.report(bending_leaf(), dataclasses.replace(MIDDLE, refine_fillets=True),
                         LIN, with_resonance=False, solid_study=True)
    assert rep.stress is not None and rep.stress_studies == (rep.stress,)
    return rep.analysis, rep.stress, rep


def test_levels_refine_fillets_and_layers_together() -> None:
    d = bending_leaf()
    lv = solid_study_levels(d, dataclasses.replace(MIDDLE, layers=4, layer_grading=3.0))
    assert [m.fillet_mesh_size for m in lv] == pytest.approx([20e-6, 10e-6, 5e-6])
    assert [m.layers for m in lv] == [2, 4, 8]
    assert [m.layer_grading for m in lv] == [1.0, 3.0, 3.0]  # 2 layers cannot be graded
    assert all(m.refine_fillets and m.mesh_size == 50e-6 for m in lv)
    # default: fillet elements r/2, r/4, r/8 with 1, 2, 4 layers
    lv = solid_study_levels(d)
    assert [m.fillet_mesh_size for m in lv] == pytest.approx(
        [d.fillet_radius / 2, d.fillet_radius / 4, d.fillet_radius / 8])
    assert [m.layers for m in lv] == [1, 2, 4]
    for bad in (3, 16):
        with pytest.raises(flexure.DesignError, match="layers"):
            solid_study_levels(d, flexure.SolidModelOptions(layers=bad))
    with pytest.raises(ValueError, match="fillets"):
        solid_study_levels(dataclasses.replace(d, fillet_radius=0.0))


def test_solid_study_band_and_its_levels(study) -> None:
    # Reference for the peak: the nominal surface bending stress of the leaf, 6 M / (b t^2)
    # with M = k_t theta (beam theory, Roark table 8.1): the fillets concentrate it, so
    # every level must lie above it, by a factor below 1.6 (a generous bound for r/d =
    # 0.2, r/t = 0.53; measured 1.20-1.25), at a fillet, on a surface.  The band holds
    # the finest level, and the middle level is the analysis passed in (reused).
    middle, st, rep = study
    d = bending_leaf()
    assert st.model == "solid" and len(st.levels) == 3
    assert [lv.layers for lv in st.levels] == [1, 2, 4]
    assert [lv.mesh_size for lv in st.levels] == pytest.approx([20e-6, 10e-6, 5e-6])
    assert np.all(np.diff([lv.dof for lv in st.levels]) > 0)
    assert st.levels[1].peak_von_mises == middle.peak_von_mises
    nominal = 6 * middle.stiffness_linear * LIN.max_rotation / (d.width * d.thickness**2)
    for lv in st.levels:
        assert 1.0 < lv.peak_von_mises / nominal < 1.6
        # at a fillet (20 um radius) at the root of the leaf: y = +-(L/2 - ...), x = +-b/2
        assert abs(abs(lv.location[0]) - d.width / 2) < d.fillet_radius
        assert abs(lv.location[2]) == pytest.approx(d.thickness / 2)
    assert st.lower <= st.levels[-1].peak_von_mises <= st.upper
    assert st.finest is not None and st.finest.peak_von_mises == st.levels[-1].peak_von_mises
    js = st.as_dict(2e9)
    assert [lv["layers"] for lv in js["levels"]] == [1, 2, 4]
    assert js["yield_verdict"] == judge_below(st, 2e9) == "above"
    # The report judges by it and names the model, the fillet elements and the layers.
    from flexure.reporting._markdown import markdown

    text = markdown(rep)
    assert "solid model, fillet elements 20 (1 layers), 10 (2 layers), 5 (4 layers) um" in text


def test_a_study_that_cannot_fit_is_refused_before_the_analysis(monkeypatch) -> None:
    # The paper's pivot at the default levels (r/8 with 4 layers: ~3.3e6 DOF) against
    # --max-dof 1e6: refused by the estimate, before any mesh is built.
    import flexure.reporting._report as report_module

    def no_analysis(*_a: object, **_k: object) -> None:
        raise AssertionError("analysed before the resource check")

    monkeypatch.setattr(report_module, "analyze", no_analysis)
    with pytest.raises(flexure.ResourceError, match="DOF"):
        flexure.report(flexure.bhushan_tomlin(), flexure.SolidModelOptions(max_dof=10**6),
                       solid_study=True)


@pytest.mark.slow
@pytest.mark.usefixtures("machine_memory")
def test_solid_study_band_holds_the_next_finer_level(study) -> None:
    # Prediction check: the band of levels (20 um, 1 layer), (10, 2), (5, 4) must hold
    # the peak of the next level at the same ratio, fillet elements 2.5 um with 8 layers
    # (measured 4880 MPa in a band of 4751-4918 MPa; the levels are not in the
    # asymptotic range, observed order 0.47, so the band is Roache's GCI with safety
    # factor 3).  ~3 min; test_solid_study_band_and_its_levels covers the same code.
    _, st, _ = study
    finer = fillet_peak(8, 1.0)
    print(f"solid study band {st.lower / 1e6:.1f}-{st.upper / 1e6:.1f} MPa, next level "
          f"{finer / 1e6:.1f} MPa")
    assert st.lower < finer < st.upper


def test_without_the_study_the_solid_report_gives_no_stress_verdict() -> None:
    # One mesh has no uncertainty band, so no verdict; the report says how to get one.
    from flexure.reporting._markdown import markdown

    rep = flexure.report(bending_leaf(), flexure.SolidModelOptions(mesh_size=50e-6,
                                                                  nonlinear=False),
                         LIN, with_resonance=False)
    assert rep.stress is None and rep.stress_studies == ()
    text = markdown(rep)
    assert "**no verdict on the stress**" in text and "--stress-study" in text


def test_submodel_study_matches_the_whole_solid_study(study) -> None:
    # Reference: the whole leaf's solid study above (fillet elements 20 / 10 / 5 um with
    # 1 / 2 / 4 layers, 50 um far field).  The submodel study at the same levels, driven
    # by a coarse global solid (50 um uniform, 1 layer), cuts its discs from the same 2D
    # meshes, so each level is the whole solid's restricted to a disc with the global's
    # displacements on its cut: equal up to the driver's error decaying from the cut
    # (St Venant), within 1 % per level (measured +0.64, -0.24, -0.59 %), and the bands overlap.
    from flexure.models._submodel_study import SubmodelStudyOptions, submodel_stress_study

    _, whole, _ = study
    d = bending_leaf()
    sub = submodel_stress_study(d, LIN, SubmodelStudyOptions(
        fillet_mesh_size=10e-6, layers=2, mesh_size=50e-6))
    assert sub.model == "solid submodel"
    assert [lv.layers for lv in sub.levels] == [1, 2, 4]
    assert [lv.mesh_size for lv in sub.levels] == pytest.approx([20e-6, 10e-6, 5e-6])
    fillets = sub.details["fillets"]
    assert 1 <= len(fillets) <= 3
    for k, lv in enumerate(whole.levels):
        hottest = max(f["levels"][k]["peak_von_mises_Pa"] for f in fillets)
        print(f"level {k}: whole {lv.peak_von_mises / 1e6:.2f} MPa, submodel "
              f"{hottest / 1e6:.2f} MPa ({hottest / lv.peak_von_mises - 1:+.3%})")
        assert hottest == pytest.approx(lv.peak_von_mises, rel=0.01)
        assert max(f["levels"][k]["dof"] for f in fillets) < lv.dof
    print(f"bands: whole {whole.lower / 1e6:.1f}-{whole.upper / 1e6:.1f}, submodel "
          f"{sub.lower / 1e6:.1f}-{sub.upper / 1e6:.1f} MPa")
    assert sub.lower < whole.upper and whole.lower < sub.upper
    # The governing fillet is the one with the largest upper bound.
    assert sub.upper == pytest.approx(max(f["upper_Pa"] for f in fillets), rel=1e-12)


def test_submodel_study_options_are_validated() -> None:
    from flexure.models._submodel_study import SubmodelStudyOptions, submodel_stress_study

    for kwargs, name in (({"layers": 3}, "layers"), ({"layers": 10}, "layers"),
                         ({"screen": 0.9}, "screen"), ({"max_fillets": 0}, "max_fillets"),
                         ({"radius": -1e-6}, "radius"), ({"global_layers": 0}, "global_layers"),
                         ({"layer_grading": 0.5}, "layer_grading"),
                         ({"driver_allowance": 0.5}, "driver_allowance")):
        with pytest.raises(flexure.DesignError) as err:
            SubmodelStudyOptions(**kwargs)
        assert err.value.field == name, kwargs
    with pytest.raises(flexure.DesignError, match="fillets"):
        submodel_stress_study(dataclasses.replace(bending_leaf(), fillet_radius=0.0))


def test_report_with_solid_fillets_is_judged_by_the_submodels() -> None:
    # report(fillet_model="solid"): the 3D submodel study governs every stress verdict
    # (issue 11, item 3), the plate's fillet study beside it is the fast estimate with
    # its bias on this design stated; the JSON and the Markdown say which model and mesh.
    # Reference for the verdicts: the leaf's nominal bending stress at 60 deg, 6 k_t
    # theta / (b t^2) (Roark table 8.1), is above its yield strength before any fillet
    # concentration, so the yield verdict must be "above".
    from flexure.models._submodel_study import SubmodelStudyOptions
    from flexure.reporting._markdown import markdown

    d = bending_leaf()
    rep = flexure.report(d, options=LIN, with_resonance=False, fillet_model="solid",
                         submodel=SubmodelStudyOptions(fillet_mesh_size=10e-6, layers=2,
                                                       mesh_size=50e-6))
    nominal = (6 * rep.analysis.stiffness_linear * LIN.max_rotation
               / (d.width * d.thickness**2))
    assert nominal > d.material.design_yield_strength
    st = rep.stress
    assert st is not None and st.model == "solid submodel"
    assert {e.model for e in rep.stress_studies} == {"plate", "solid submodel"}
    js = rep.as_dict()
    assert js["stress"]["model"] == "solid submodel"
    assert js["peak_von_mises_upper_Pa"] == st.upper and js["yield_verdict"] == "above"
    assert js["stress"]["study"]["global_solid"]["dof"] > 0
    bias = js["plate_bias"]
    assert bias["solid_value_Pa"] == st.value and bias["plate_value_Pa"] > 0
    text = markdown(rep)
    assert "3D solid submodels of the hot fillets, fillet elements" in text
    assert "against the 3D submodels" in text
    with pytest.raises(flexure.DesignError, match="fillet_model"):
        flexure.report(d, options=LIN, with_resonance=False, fillet_model="shell")


def test_synthesis_acceptance_with_the_3d_fillet_check(study) -> None:
    # Issue 11, item 4 with fillet_model="solid": the acceptance adds the 3D submodel
    # study's upper bound (times the beam network's nonlinear stress ratio) once every
    # other check passed.  Reference: its linear band must hold the whole leaf's finest
    # solid level above (fillet elements 5 um, 4 layers), a model that took no part.
    import math

    from flexure.models._submodel_study import SubmodelStudyOptions
    from flexure.studies.synthesis._acceptance import accept_design
    from flexure.studies.synthesis._results import SynthesisTarget

    _, whole, _ = study
    d = bending_leaf()
    sub = SubmodelStudyOptions(fillet_mesh_size=10e-6, layers=2, mesh_size=50e-6)
    # strengths far above any stress here, so that every other check passes
    strong = dataclasses.replace(d.material, yield_strength=1e11, ultimate_strength=1e11,
                                 compressive_yield_strength=1e11, fatigue_strength=1e11)
    target = SynthesisTarget(stiffness=1.0, measure="secant", angle=math.radians(60),
                             allowable_stress=1e11, stress_basis="test",
                             thickness=d.thickness, material=strong, footprint=None,
                             tolerance=0.01)
    plate = accept_design(d, target, max_drift=1.0, submodel=sub)
    assert [c.name for c in plate.checks] == ["manufacturable", "stiffness",
                                              "fillet stress",
                                              "stress under the operating loads",
                                              "yield safety", "fatigue safety",
                                              "axis drift"]
    # a target the design meets (its own k_t at 60 deg), so that the 3D check runs
    target = dataclasses.replace(target, stiffness=plate.stiffness)
    acc = accept_design(d, target, max_drift=1.0, fillet_model="solid", submodel=sub)
    three_d, operating, *strengths = acc.checks[-4:]
    assert three_d.name == "fillet stress (3D)" and three_d.passed and acc.passed
    # the operating loads solved in 3D at their worst phase, as the report solves them
    assert operating.name == "stress under the operating loads (3D)" and operating.passed
    assert "worst phase" in operating.source
    # the report's yield and fatigue verdicts then on the larger 3D figure, which governs
    assert [c.name for c in strengths] == ["yield safety (3D)", "fatigue safety (3D)"]
    assert three_d.value is not None and operating.value is not None
    assert strengths[0].value == pytest.approx(1e11 / max(three_d.value, operating.value))
    assert acc.operating_scale >= 1
    linear_upper = three_d.value / acc.stress_ratio
    assert linear_upper > whole.levels[-1].peak_von_mises
    assert "3D solid submodels" in three_d.source
    # Below the 3D figure the design is refused (here the plate check already refuses:
    # the 3D study runs only once every other check passed).
    low = dataclasses.replace(target, allowable_stress=0.9 * three_d.value)
    refused = accept_design(d, low, max_drift=1.0, fillet_model="solid", submodel=sub)
    assert not refused.passed


def test_submodel_study_refuses_a_level_that_cannot_fit_before_solving(monkeypatch) -> None:
    # Every disc of every level is sized from its 2D mesh before the first is solved: with
    # a limit above the global solid (~12k DOF estimated) and below the finest discs
    # ((V + E)(2 L + 1) x 3 ~ 31k DOF at 5 um with 4 layers), nothing is solved.
    import flexure.models._submodel_study as study_module
    from flexure.models._submodel_study import SubmodelStudyOptions, submodel_stress_study

    def no_solve(*_a: object, **_k: object) -> None:
        raise AssertionError("a disc was solved before every level was checked")

    monkeypatch.setattr(study_module, "solve_disc", no_solve)
    with pytest.raises(flexure.ResourceError, match="solid submodel"):
        submodel_stress_study(bending_leaf(), LIN, SubmodelStudyOptions(
            fillet_mesh_size=10e-6, layers=2, mesh_size=50e-6), max_dof=20_000)
