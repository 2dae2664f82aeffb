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
