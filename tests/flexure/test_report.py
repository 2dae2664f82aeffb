"""The design report: JSON schema (keys, units, types) and consistency with the material."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

import flexure
from flexure.reporting._files import report_json


@pytest.fixture(scope="module")
def paper_report() -> flexure.DesignReport:
    return flexure.report(flexure.bhushan_tomlin())


SCHEMA: dict[str, type | tuple[type, ...]] = {
    "design": dict, "derived": dict, "material": dict, "model": str,
    "max_rotation_deg": float, "stiffness_linear_Nm_per_rad": float,
    "stiffness_secant_Nm_per_rad": float, "torque_at_max_Nm": float,
    "peak_von_mises_Pa": float, "peak_location_m": list, "yield_safety_factor": float,
    "fatigue_safety_factor": float, "axis_drift_m": float,
    "parasitic_stiffness_ratios": dict, "modes_Hz": list, "resonance": dict, "versions": dict,
    "paper_comparison": list, "curve": dict,
}


def test_json_schema(paper_report: flexure.DesignReport) -> None:
    data = json.loads(report_json(paper_report))
    for key, kind in SCHEMA.items():
        assert isinstance(data[key], kind), key
    assert set(data["material"]) >= {"name", "temper", "E_Pa", "nu", "yield_Pa", "fatigue_Pa"}
    assert len(data["peak_location_m"]) == 3
    assert set(data["resonance"]) >= {"frequency_Hz", "stroke_amplitude_deg", "steady_state",
                                      "resonant_mass_kg"}
    assert data["resonance"]["steady_state"] is True
    assert set(data["versions"]) >= {"flexure", "numpy", "scipy", "scikit-fem", "manifold3d"}
    assert all(isinstance(f, float) for f in data["modes_Hz"])
    # every numeric top-level key names its unit (or is dimensionless by name)
    for key, value in data.items():
        if isinstance(value, float):
            assert key.endswith(("_Pa", "_m", "_Nm", "_Nm_per_rad", "_deg", "_Hz", "_kg",
                                 "_kg_m2", "_factor")), key
    # The design block loads back into the same design (unit strings).
    assert flexure.design_from_dict(data["design"]) == paper_report.design


def test_values_consistent_with_material_and_verification(
        paper_report: flexure.DesignReport) -> None:
    a, m = paper_report.analysis, paper_report.design.material
    # Range established by the FE verification (tests/flexure/test_cross_model.py): the
    # converged plate and solid give 18.58-18.59 uN*m/rad; the beam model within 3 %.
    assert a.stiffness_linear == pytest.approx(18.59e-6, rel=0.03)
    assert a.yield_safety_factor == pytest.approx(m.design_yield_strength / a.peak_von_mises)
    assert a.fatigue_safety_factor == pytest.approx(m.fatigue_strength / a.peak_von_mises)
    assert a.peak_von_mises == pytest.approx(max(a.curve.peak_von_mises))
    r = paper_report.resonance
    assert r is not None
    # The stroke resonance sits at sqrt(k_t / I) with I = m_r L^2 + pivot inertia (eq. 1).
    i = r.resonant_mass * 2.5e-3**2 + (a.rotary_inertia or 0)
    assert r.natural_frequency == pytest.approx(math.sqrt(a.stiffness_linear / i) / (2 * math.pi))
    # The pivot's torque curve is nearly linear (T(60)/(k 60 deg) = 1.05): the steady
    # stroke is within 1.5 deg of eq. (1) with a constant spring k_t = k_lin and the same
    # inertia (the paper's own model, solved independently by the dynamics module).
    const = flexure.steady_state(flexure.StrokeParameters(
        stiffness=a.stiffness_linear, extra_inertia=a.rotary_inertia or 0.0))
    assert math.degrees(r.stroke_amplitude) == pytest.approx(math.degrees(const.amplitude),
                                                             abs=1.5)


def test_markdown_states_claims_and_links_pictures(tmp_path: Path,
                                                   paper_report: flexure.DesignReport) -> None:
    files = flexure.write_report(paper_report, tmp_path)
    md = (tmp_path / "report.md").read_text()
    for claim in flexure.reporting._report.PAPER_CLAIMS:
        assert claim.text in md
    for p in files:
        if p.suffix == ".png":
            assert f"]({p.name})" in md


def test_temper_changes_margins_not_stiffness() -> None:
    import dataclasses

    d = flexure.bhushan_tomlin()
    soft = dataclasses.replace(d, material=flexure.steel_301("1/2-hard"))
    opt = flexure.AnalysisOptions(n_modes=0, drift=False)
    a, b = flexure.analyze(d, options=opt), flexure.analyze(soft, options=opt)
    assert a.stiffness_linear == b.stiffness_linear
    assert b.yield_safety_factor == pytest.approx(758e6 / b.peak_von_mises)
    assert b.fatigue_safety_factor is None  # unknown for 1/2 hard: never invented


def test_report_compares_the_three_models(tmp_path: Path) -> None:
    rep = flexure.report(flexure.bhushan_tomlin(), with_resonance=False, compare=True)
    data = json.loads(report_json(rep))
    rows = {r["model"]: r for r in data["model_comparison"]}
    assert set(rows) == {"beam", "plate", "solid"}
    k = {m: r["stiffness_linear_Nm_per_rad"] for m, r in rows.items()}
    # Issue 4: converged beam, plate and solid k_t within 3 % on the paper's pivot.
    assert k["plate"] == pytest.approx(k["beam"], rel=0.03)
    assert k["solid"] == pytest.approx(k["beam"], rel=0.03)
    # The solid's discretisation error is stated, and small for k_t at 2 h0.
    assert abs(rows["solid"]["stiffness_error_estimate"]) < 0.01
    # The continuum models see the fillets: their peak exceeds the beam network's.
    assert rows["solid"]["peak_von_mises_Pa"] > rows["beam"]["peak_von_mises_Pa"]
    files = {p.name for p in flexure.write_report(rep, tmp_path)}
    assert "von_mises_plate.png" in files
    assert "## Beam, plate and solid models" in (tmp_path / "report.md").read_text()


def test_fillet_check_beside_the_beam_model(paper_report: flexure.DesignReport) -> None:
    # The default report adds the plate model's fillet peak to the beam analysis: the
    # beam network sees 0.45 GPa on the paper's pivot, the fillets (plate, r / 4 mesh)
    # 0.78 GPa; the reference is the same plate model run on its own, and the paper's
    # stress claim is judged by the larger peak.
    fc = paper_report.fillet_check
    assert fc is not None and fc.model == "plate"
    alone = flexure.analyze(paper_report.design, flexure.PlateModelOptions(),
                            flexure.AnalysisOptions(drift=False, n_modes=0))
    assert fc.peak_von_mises == pytest.approx(alone.peak_von_mises, rel=1e-9)
    assert fc.peak_von_mises > 1.5 * paper_report.analysis.peak_von_mises
    m = paper_report.design.material
    assert fc.fatigue_safety_factor == pytest.approx(m.fatigue_strength / fc.peak_von_mises)
    stress_row = next(c for c in paper_report.comparisons if "0.8 GPa" in c["claim"])
    assert stress_row["computed"] == pytest.approx(fc.peak_von_mises * 1e-9)
    data = json.loads(report_json(paper_report))
    assert data["fillet_check"]["peak_von_mises_Pa"] == pytest.approx(fc.peak_von_mises)
    assert len(data["fillet_check"]["peak_location_m"]) == 3
    skipped = flexure.report(paper_report.design, with_resonance=False, fillet_check=False)
    assert skipped.fillet_check is None
    assert report_json(skipped).count('"fillet_check": null') == 1
