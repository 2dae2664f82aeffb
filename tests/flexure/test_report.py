"""The design report: JSON schema (keys, units, types) and consistency with the material."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import flexure
from flexure.reporting._files import report_json


@pytest.fixture(scope="module")
def paper_report() -> flexure.DesignReport:
    return flexure.report(flexure.bhushan_tomlin())


@pytest.fixture(scope="module")
def written_report(paper_report: flexure.DesignReport,
                   tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[Path]]:
    """The paper report's files, written once: (folder, written paths)."""
    folder = tmp_path_factory.mktemp("paper-report")
    return folder, flexure.write_report(paper_report, folder)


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
    assert set(data["resonance"]) >= {"frequency_Hz", "stroke_amplitude_deg",
                                      "residual_rad", "solver", "resonant_mass_kg"}
    assert data["not_computed"] == {}
    assert data["peak_stress_mesh_dependent"] is False and data["peak_stress_note"] is None
    assert set(data["versions"]) >= {"flexure", "numpy", "scipy", "scikit-fem", "manifold3d"}
    assert all(isinstance(f, float) for f in data["modes_Hz"])
    # every numeric top-level key names its unit (or is dimensionless by name)
    for key, value in data.items():
        if isinstance(value, float):
            assert key.endswith(("_Pa", "_m", "_Nm", "_Nm_per_rad", "_deg", "_Hz", "_kg",
                                 "_kg_m2", "_factor")), key
    # The design block loads back into the same design (unit strings).
    assert flexure.design_from_dict(data["design"]) == paper_report.design


def test_failed_drift_path_is_reported_not_computed(monkeypatch: pytest.MonkeyPatch) -> None:
    # The pure-torque path run with one Newton iteration per step and no step cutting
    # below 0.5 (the real solver, made to fail): the stroke is unchanged, the drift is
    # None and the report says "not computed: <reason>" in its JSON and Markdown.
    from flexure.reporting._markdown import markdown

    real = flexure.fem.solve_frame_nonlinear
    calls: list[int] = []

    def drift_fails(model, loads, factors, options=None):
        calls.append(1)
        if len(calls) == 2:  # the beam analysis's second path: the pure torque
            options = flexure.fem.FrameNewtonOptions(max_iterations=1, min_step=0.5)
        return real(model, loads, factors, options=options)

    design = flexure.bhushan_tomlin()
    opt = flexure.AnalysisOptions(n_modes=0)
    ok = flexure.analyze(design, options=opt)
    monkeypatch.setattr(flexure.fem, "solve_frame_nonlinear", drift_fails)
    rep = flexure.report(design, options=opt, with_resonance=False, fillet_check=False)
    assert len(calls) >= 2  # then the beam peak's discretisation levels, which converge
    a = rep.analysis
    assert ok.axis_drift is not None and ok.not_computed == {}
    assert a.axis_drift is None
    assert a.not_computed["axis_drift"].startswith("pure-torque path did not converge: ")
    assert a.torque_at_max == ok.torque_at_max  # the stroke is the same
    assert a.stiffness_pure_torque == ok.stiffness_pure_torque  # a linear solve
    data = json.loads(report_json(rep))
    assert data["axis_drift_m"] is None
    assert data["not_computed"] == {"axis_drift_m": a.not_computed["axis_drift"]}
    row = next(line for line in markdown(rep).splitlines()
               if line.startswith("| axis drift under a pure torque |"))
    reason = a.not_computed["axis_drift"]
    assert row == f"| axis drift under a pure torque | not computed: {reason} |"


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


def test_report_stroke_is_a_periodic_orbit_of_eq_1(paper_report: flexure.DesignReport) -> None:
    # The report's stroke amplitude is that of a periodic steady state: eq. (1),
    #   I th'' = -T(th) - b L_w^2 th' - b L_w z' cos th - m_r L cos th z'',  z = z_max sin wt,
    # integrated here for one period (SciPy, independently of the shooting code) from the
    # orbit's state at t = 0 comes back to it, and its max |th| is the stated amplitude.
    from scipy.integrate import solve_ivp

    r = paper_report.resonance
    assert r is not None
    p = r.solution.parameters
    inertia = p.mass * p.arm**2 + p.extra_inertia
    w = 2 * math.pi * p.frequency
    b, lw, z0, ml = p.damping, p.wing_arm, p.z_max, p.mass * p.arm

    def rhs(t: float, y: np.ndarray) -> list[float]:
        th, v = y
        zd, zdd = z0 * w * math.cos(w * t), -z0 * w * w * math.sin(w * t)
        torque = float(p.stiffness.torque(th))
        return [v, (-torque - b * lw**2 * v - b * lw * zd * math.cos(th)
                    - ml * math.cos(th) * zdd) / inertia]

    y0 = [float(r.solution.angle[0]), float(r.solution.rate[0])]
    period = 2 * math.pi / w
    sol = solve_ivp(rhs, (0.0, period), y0, method="DOP853", rtol=1e-11, atol=1e-12,
                    dense_output=True)
    assert sol.status == 0
    th_end, v_end = sol.y[:, -1]
    # back to the start within 1e-8 rad (the shooting converged to 1e-10 rad; the rest is
    # the two integrators' tolerances; measured 3e-13 rad)
    assert abs(th_end - y0[0]) < 1e-8 and abs(v_end - y0[1]) / w < 1e-8
    th = sol.sol(np.linspace(0.0, period, 4001))[0]
    assert float(np.max(np.abs(th))) == pytest.approx(r.stroke_amplitude, abs=1e-6)
    # a state off the orbit (from rest) does not come back: the check can fail
    off = solve_ivp(rhs, (0.0, period), [0.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-12)
    assert abs(off.y[0, -1]) > 1e-2


def test_markdown_states_claims_and_links_pictures(
        written_report: tuple[Path, list[Path]]) -> None:
    folder, files = written_report
    md = (folder / "report.md").read_text()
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


def test_report_compares_the_three_models(tmp_path: Path,
                                          paper_report: flexure.DesignReport) -> None:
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
    # The governing stress is the study with the larger upper bound, and the claim row
    # and the JSON block use it (issue 11).
    assert rep.stress is not None and rep.models is not None
    # Considered: the plate's fillet study (its r / 4 level is the comparison's plate
    # analysis, reused) and the solid's.
    assert [e.model for e in rep.stress_studies] == ["plate", "solid"]
    fillet = rep.stress_studies[0]
    assert fillet.levels[1].peak_von_mises == pytest.approx(rep.models.plate.peak_von_mises)
    ups = {e.model: e.upper for e in rep.stress_studies}
    assert rep.stress.model == max(ups, key=lambda k: ups[k])
    assert data["stress"]["upper_Pa"] == pytest.approx(max(ups.values()))
    judged = next(c for c in data["paper_comparison"] if "0.8 GPa" in c["claim"])
    assert judged["computed"] == pytest.approx(rep.stress.value * 1e-9)
    assert judged["verdict"].startswith(
        {"below": "agrees", "above": "differs", "cannot tell": "cannot tell"}[
            _rule(rep.stress.lower, rep.stress.upper, 0.8e9)])
    md_text = flexure.reporting._markdown.markdown(rep)
    assert "exceeds the yield strength" not in md_text  # only the Verdict's rule speaks
    files = {p.name for p in flexure.write_report(rep, tmp_path)}
    assert "von_mises_plate.png" in files
    md = (tmp_path / "report.md").read_text()
    assert "## Beam, plate and solid models" in md and "do not converge" not in md
    # the same tables for a design without fillets say their peak has no converged value
    import dataclasses

    from flexure.reporting._markdown import markdown

    sharp = dataclasses.replace(rep, design=dataclasses.replace(rep.design, fillet_radius=0.0))
    assert "the peak-stress columns do not converge" in markdown(sharp)
    # A later report without the comparison into the same folder: no picture of the
    # earlier analysis is left to be mistaken for this one's; the user's files stay.
    (tmp_path / "notes.txt").write_text("mine")
    again = {p.name for p in flexure.write_report(paper_report, tmp_path)}
    assert {p.name for p in tmp_path.iterdir()} == again | {"notes.txt"}
    assert not (tmp_path / "von_mises_plate.png").exists()


def test_fillet_check_beside_the_beam_model(paper_report: flexure.DesignReport) -> None:
    # The default report adds the plate model's fillet peak to the beam analysis: the
    # beam network sees 0.45 GPa on the paper's pivot, the fillets (plate, r / 4 mesh)
    # 0.78 GPa; the reference is the same plate model run on its own.  That analysis is
    # the middle level of the governing stress study (issue 11), which judges the claim.
    fc = paper_report.fillet_check
    assert fc is not None and fc.model == "plate"
    alone = flexure.analyze(paper_report.design, flexure.PlateModelOptions(),
                            flexure.AnalysisOptions(drift=False, n_modes=0))
    assert fc.peak_von_mises == pytest.approx(alone.peak_von_mises, rel=1e-9)
    assert fc.peak_von_mises > 1.5 * paper_report.analysis.peak_von_mises
    st = paper_report.stress
    assert st is not None and st.model == "plate"
    assert st.levels[1].peak_von_mises == pytest.approx(fc.peak_von_mises, rel=1e-9)
    stress_row = next(c for c in paper_report.comparisons if "0.8 GPa" in c["claim"])
    assert stress_row["computed"] == pytest.approx(st.value * 1e-9)
    data = json.loads(report_json(paper_report))
    assert data["fillet_check"]["peak_von_mises_Pa"] == pytest.approx(fc.peak_von_mises)
    assert len(data["fillet_check"]["peak_location_m"]) == 3
    skipped = flexure.report(paper_report.design, with_resonance=False, fillet_check=False)
    assert skipped.fillet_check is None and skipped.stress is None
    assert report_json(skipped).count('"fillet_check": null') == 1
    # Without a refinement study there is no band, hence no verdict on the stress.
    row = next(c for c in skipped.comparisons if "0.8 GPa" in c["claim"])
    assert row["verdict"].startswith("cannot tell")


def test_stress_block_has_levels_order_and_band(paper_report: flexure.DesignReport) -> None:
    # Issue 11, item 1: the judged stress comes from >= 3 fillet levels in a fixed ratio,
    # its order observed, with a band; the JSON states them (SI, keys with units).
    data = json.loads(report_json(paper_report))["stress"]
    assert data["model"] == "plate" and len(data["levels"]) >= 3
    sizes = [lv["mesh_size_m"] for lv in data["levels"]]
    ratios = np.array(sizes[:-1]) / np.array(sizes[1:])
    np.testing.assert_allclose(ratios, ratios[0], rtol=1e-12)
    assert ratios[0] > 1
    # Recompute the band from the levels with the estimator (tested on manufactured
    # sequences in tests/fem/test_uncertainty.py): the report does not assume an order.
    from flexure.fem._continuum._convergence import discretisation_uncertainty

    peaks = [lv["peak_von_mises_Pa"] for lv in data["levels"]]
    u = discretisation_uncertainty(sizes, peaks, formal_order=1.0,
                                   not_asymptotic="x" if not data["asymptotic"] else "")
    assert data["extrapolated_Pa"] == pytest.approx(u.estimate, rel=1e-12)
    assert data["uncertainty_Pa"] == pytest.approx(u.uncertainty, rel=1e-12)
    # The value and band carry the nonlinear and load-case scales (the operating loads
    # govern on this pivot: test_operating_loads_govern_the_paper_pivot_stress).
    s = data["nonlinear_scale"] * data["load_scale"]
    assert data["upper_Pa"] == pytest.approx(
        (data["extrapolated_Pa"] + data["uncertainty_Pa"]) * data["nonlinear_scale"]
        * data["load_scale_upper"])
    assert data["load_scale_upper"] >= data["load_scale"]
    assert data["lower_Pa"] <= min(peaks[-1], data["extrapolated_Pa"]) * s <= data["upper_Pa"]
    assert data["gci_safety_factor"] == (1.25 if data["asymptotic"] else 3.0)
    assert len(data["location_m"]) == 3
    # Safety factors from the upper bound, the range up to the lower one.
    m = paper_report.design.material
    assert data["yield_safety_factor"] == pytest.approx(m.design_yield_strength
                                                        / data["upper_Pa"])
    assert data["fatigue_safety_factor_range"] == pytest.approx(
        [m.fatigue_strength / data["upper_Pa"], m.fatigue_strength / data["lower_Pa"]])
    # The top-level figures a JSON reader takes are the same governing ones (issue 11,
    # item 2); the beam network's own single-mesh peak is only under model_stress.
    top = json.loads(report_json(paper_report))
    assert top["peak_von_mises_Pa"] == pytest.approx(data["value_Pa"], rel=1e-12)
    assert top["peak_von_mises_upper_Pa"] == pytest.approx(data["upper_Pa"], rel=1e-12)
    assert top["yield_safety_factor"] == pytest.approx(m.design_yield_strength
                                                       / data["upper_Pa"])
    assert top["fatigue_verdict"] == _rule(data["lower_Pa"], data["upper_Pa"],
                                           m.fatigue_strength)
    assert top["peak_stress_source"].startswith("plate refinement study")
    assert top["model_stress"]["model"] == "beam"
    assert top["model_stress"]["peak_von_mises_Pa"] == pytest.approx(
        paper_report.analysis.peak_von_mises)


def _rule(lower: float, upper: float, limit: float) -> str:
    """Issue 11's rule, written out independently of the code under test."""
    return "below" if upper < limit else "above" if lower > limit else "cannot tell"


def test_verdicts_follow_the_band(paper_report: flexure.DesignReport) -> None:
    # Issue 11, item 2: whatever the physics says, the claims table, the JSON, the
    # Markdown Verdict and the CLI summary apply the rule to the same governing band.
    from flexure.reporting._markdown import markdown

    st, m = paper_report.stress, paper_report.design.material
    assert st is not None
    words = {"below": "agrees (below", "above": "differs: above",
             "cannot tell": "cannot tell at this resolution"}
    row = next(c for c in paper_report.comparisons if "0.8 GPa" in c["claim"])
    assert row["verdict"].startswith(words[_rule(st.lower, st.upper, 0.8e9)])
    assert (row["computed_lower"], row["computed_upper"]) == pytest.approx(
        (st.lower * 1e-9, st.upper * 1e-9))
    data = json.loads(report_json(paper_report))["stress"]
    assert data["yield_verdict"] == _rule(st.lower, st.upper, m.design_yield_strength)
    assert data["fatigue_verdict"] == _rule(st.lower, st.upper, m.fatigue_strength)
    md = markdown(paper_report)
    verdict = md.split("## Verdict")[1].split("## The paper's claims")[0]
    ok = {"below": "OK", "above": "NOT OK", "cannot tell": "cannot tell at this resolution"}
    sf_yield = m.design_yield_strength / st.upper
    assert (f"Yield safety factor **{sf_yield:.3g}** from the upper bound" in verdict)
    # A plate-based verdict says it is the plate's estimate, not checked in 3D (item 3).
    qual = (" (plate estimate, not checked in 3D: --fillet-model solid)"
            if st.model == "plate" else "")
    assert f"at the lower): {ok[data['yield_verdict']]}{qual};" in verdict
    if st.model == "plate":  # the paper's 20 um fillets in 38 um steel: r / t = 0.53
        assert "Here the fillet radius is 20 um, 0.53 x the 38 um sheet." in verdict
    assert f"**{st.value / 1e9:.3g} +- " in verdict
    # No number of another design: the old copied "0.82 GPa extrapolated" is gone, and
    # the levels written are this design's.
    assert "0.82 GPa" not in md
    for lv in st.levels:
        assert f"{lv.peak_von_mises / 1e9:.3f}" in verdict
    assert "bias against a 3D solid" in verdict  # the plate's limits are stated


def test_verdict_rule_on_constructed_bands() -> None:
    # judge_below and safety_factor on hand-made bands around a 0.8 GPa limit.
    from flexure.fem._continuum._convergence import DiscretisationUncertainty
    from flexure.models._stress import StressEstimate, judge_below, safety_factor

    def band(value: float, half: float) -> StressEstimate:
        u = DiscretisationUncertainty(np.array([3.0, 2.0, 1.0]), np.zeros(3), 1.0, 1.0, True,
                                      value, half, 1.25, "")
        return StressEstimate("plate", (), u, "")

    assert judge_below(band(0.70e9, 0.05e9), 0.8e9) == "below"      # 0.65-0.75
    assert judge_below(band(0.78e9, 0.03e9), 0.8e9) == "cannot tell"  # 0.75-0.81
    assert judge_below(band(0.82e9, 0.03e9), 0.8e9) == "cannot tell"  # 0.79-0.85
    assert judge_below(band(0.90e9, 0.05e9), 0.8e9) == "above"      # 0.85-0.95
    assert judge_below(None, 0.8e9) == "cannot tell"
    assert safety_factor(band(0.70e9, 0.05e9), 1.5e9) == pytest.approx((2.0, 1.5e9 / 0.65e9))
    assert safety_factor(band(0.70e9, 0.05e9), None) is None


def test_report_writes_the_whole_pivot_field(written_report: tuple[Path, list[Path]],
                                             paper_report: flexure.DesignReport) -> None:
    # fields.vtu: the fillet check's plate field (the judged stress with the default beam
    # model) over the whole pivot at the reported angle, in m, regions named.
    import meshio

    from flexure.design._layout import layout
    from flexure.io._export import mesh_regions

    folder, files = written_report
    assert folder / "fields.vtu" in files
    m = meshio.read(folder / "fields.vtu")
    data = json.loads((folder / "report.json").read_text())
    d = paper_report.design
    # Metres: the bounding box is the design outline's (both branches, all pads).
    bounds = flexure.outline(d).bounds
    np.testing.assert_allclose(m.points[:, :2].min(axis=0), bounds[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(m.points[:, :2].max(axis=0), bounds[1], rtol=0, atol=1e-9)
    assert np.all(m.points[:, 2] == 0)  # the plate's mid-plane
    # Its largest von Mises is the peak of the finest level (r / 8) of the study whose
    # band the report judges the paper's claim by: the governing figure itself when the
    # levels are not in the asymptotic range.
    vm = m.point_data["von_mises_Pa"]
    levels = [lv["peak_von_mises_Pa"] for lv in data["stress"]["levels"]]
    assert vm.max() == pytest.approx(levels[-1], rel=1e-9)
    if not data["stress"]["asymptotic"]:
        assert vm.max() == pytest.approx(data["stress"]["extrapolated_Pa"], rel=1e-9)
    assert np.all(vm >= 0)
    # Regions: an integer tag and one 0/1 array per name; each named array covers the
    # cells inside that pad's own polygon of the layout (independent of the mesh).
    cells = m.cells_dict["triangle"]
    polygons = mesh_regions(layout(d))
    assert set(polygons) == {"output", "base-0", "base-1"}
    names = ["free", *polygons]
    assert {"region", "mirrored_copy", *(f"region_{n}" for n in names)} <= set(m.cell_data)
    flags = {n: m.cell_data[f"region_{n}"][0] for n in names}
    assert np.all(sum(flags.values()) == 1)
    centroid = m.points[cells].mean(axis=1)[:, :2]
    for name, poly in polygons.items():
        inside = centroid[flags[name] == 1]
        assert len(inside) > 0
        assert np.all((inside >= poly.min(axis=0) - 1e-12) & (inside <= poly.max(axis=0) + 1e-12))
    # The output pad turns rigidly about the x axis by the reported angle.  The plate is
    # linear, so rigidly means the small rotation theta a x r = theta (0, -z, y); its
    # nodal deflections are patch averages of the non-conforming (Crouzeix-Raviart)
    # deflection, which at the pad's edge nodes differ from theta y by ~2e-7 of the pad's
    # largest displacement (1.2e-10 m of 0.63 mm): tolerance 1e-6 of it.
    theta = math.radians(data["max_rotation_deg"])
    u = m.point_data["displacement_m"]
    pad = np.unique(cells[flags["output"] == 1])
    p = m.points[pad]
    rigid = theta * np.column_stack([np.zeros(len(p)), -p[:, 2], p[:, 1]])
    tol = 1e-6 * theta * np.abs(p[:, 1]).max()
    np.testing.assert_allclose(u[pad], rigid, rtol=0, atol=tol)
    base = np.unique(cells[(flags["base-0"] == 1) | (flags["base-1"] == 1)])
    assert np.abs(u[base]).max() <= tol
    md = (folder / "report.md").read_text()
    assert "`fields.vtu`" in md and "coordinates in **m**" in md
    assert "`displacement_m` (m" in md and "`von_mises_Pa` (Pa" in md


def test_field_file_mirror_is_continuous(written_report: tuple[Path, list[Path]]) -> None:
    # The paper's pivot solves one branch; its mirror image in x -> -x is the other.
    # The two halves meet on the plane x = 0 (in the output pad) in the same nodes, and
    # the whole field is mirror-symmetric: every node's image is a node with the same
    # von Mises and the mirrored displacement.
    import meshio
    from scipy.spatial import cKDTree

    folder, _ = written_report
    m = meshio.read(folder / "fields.vtu")
    cells, copy = m.cells_dict["triangle"], m.cell_data["mirrored_copy"][0]
    assert 0 < copy.sum() < len(copy)
    on_plane = np.abs(m.points[:, 0]) <= 1e-12
    plane = [set(np.unique(cells[copy == k])) & set(np.flatnonzero(on_plane))
             for k in (0, 1)]
    assert len(plane[0]) > 10 and plane[0] == plane[1] == set(np.flatnonzero(on_plane))
    sign = np.array([-1.0, 1.0, 1.0])
    dist, image = cKDTree(m.points).query(m.points * sign)
    assert dist.max() <= 1e-12
    vm, u = m.point_data["von_mises_Pa"], m.point_data["displacement_m"]
    np.testing.assert_array_equal(vm[image], vm)
    np.testing.assert_allclose(u[image], u * sign, rtol=0, atol=1e-15)


def test_no_field_file_without_a_continuum_model(paper_report: flexure.DesignReport) -> None:
    import dataclasses

    from flexure.reporting._markdown import markdown
    from flexure.reporting._report import field_analysis

    beam_only = dataclasses.replace(paper_report, fillet_check=None, stress=None,
                                    stress_studies=())  # --no-fillet-check
    assert field_analysis(beam_only) is None
    md = markdown(beam_only)
    assert "No result field file" in md and "`fields.vtu`" in md
    source = field_analysis(paper_report)
    assert paper_report.stress is not None
    assert source is not None and source[0] is paper_report.stress.finest


def test_plate_report_studies_around_its_own_fillet_size() -> None:
    # A plate analysis is judged by the fillet study at 2 f, f, f / 2 around its own
    # fillet element size f (here 10 um = r / 2, to keep the test short); the analysis
    # is its middle level, and the claim follows the rule on that band.
    d = flexure.bhushan_tomlin()
    popt = flexure.PlateModelOptions(fillet_mesh_size=10e-6)
    rep = flexure.report(d, popt, with_resonance=False)
    st = rep.stress
    assert st is not None and rep.stress_studies == (st,)
    assert [lv.mesh_size for lv in st.levels] == pytest.approx([20e-6, 10e-6, 5e-6])
    assert st.levels[1].peak_von_mises == pytest.approx(rep.analysis.peak_von_mises,
                                                        rel=1e-12)
    row = next(c for c in rep.comparisons if "0.8 GPa" in c["claim"])
    assert row["verdict"].startswith(
        {"below": "agrees", "above": "differs", "cannot tell": "cannot tell"}[
            _rule(st.lower, st.upper, 0.8e9)])


def test_stress_picture_shows_the_governing_band(paper_report: flexure.DesignReport,
                                                 monkeypatch: pytest.MonkeyPatch,
                                                 tmp_path: Path) -> None:
    # stress_angle.png draws the governing study's band, not only the beam's curve: at
    # the analysed angle the shaded band spans [lower, upper] of the report's stress.
    from matplotlib.collections import PolyCollection

    from flexure.visuals import _report as pictures

    drawn = []
    monkeypatch.setattr(pictures, "save_figure", lambda fig, path: drawn.append(fig) or path)
    pictures.stress_plot(paper_report, tmp_path / "s.png")
    st, pure, op = (paper_report.stress, paper_report.pure_torque_stress,
                    paper_report.operating_stress)
    assert st is not None and pure is not None and op is not None
    ax = drawn[0].axes[0]
    bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(bands) == 1
    xy = bands[0].get_paths()[0].vertices
    at_end = xy[np.isclose(xy[:, 0], math.degrees(paper_report.analysis.max_rotation))]
    assert at_end[:, 1].min() == pytest.approx(pure.lower / 1e9, rel=1e-9)
    assert at_end[:, 1].max() == pytest.approx(pure.upper / 1e9, rel=1e-9)
    # The operating loads' estimate: a point with its band at the stroke amplitude.
    assert paper_report.resonance is not None
    marker = [ln for ln in ax.get_lines() if ln.get_marker() == "D"]
    assert len(marker) == 1
    x, y = marker[0].get_data()
    assert x[0] == pytest.approx(math.degrees(paper_report.resonance.stroke_amplitude))
    assert y[0] == pytest.approx(op.value / 1e9, rel=1e-9)
    assert f"{st.value / 1e9:.3g} GPa" in ax.get_title()


def test_report_labels_the_path_linear_or_nonlinear() -> None:
    # The label follows the analysis options, and the curve behind it: a leaf bent about
    # its mid-point to 30 deg stiffens by ~2.2x (its chord is stretched), which the
    # nonlinear beam and solid paths both show (within 5 % of each other), while the
    # plate and the linear solid give T = k_t theta exactly.
    from flexure.reporting._markdown import markdown

    d = flexure.preset("bending-leaf")
    opt = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=3,
                                  max_rotation=math.radians(30.0))
    cases = [(flexure.BeamModelOptions(), True),
             (flexure.PlateModelOptions(mesh_size=50e-6), False),
             (flexure.SolidModelOptions(nonlinear=False, mesh_size=50e-6, layers=1), False),
             (flexure.SolidModelOptions(nonlinear=True, mesh_size=50e-6, layers=1), True)]
    stiffening = {}
    for model, nonlinear in cases:
        rep = flexure.report(d, model, opt, with_resonance=False, fillet_check=False)
        a = rep.analysis
        assert a.nonlinear is nonlinear
        assert json.loads(report_json(rep))["nonlinear"] is nonlinear
        header = markdown(rep).splitlines()[2]
        assert ("geometrically nonlinear" in header) is nonlinear, header
        assert ("; linear (small rotations" in header) is not nonlinear, header
        gain = a.stiffness_secant / a.stiffness_linear - 1
        if nonlinear:
            stiffening[a.model] = gain
        else:
            assert abs(gain) < 1e-12
    assert stiffening["beam"] > 1.0
    assert stiffening["solid"] == pytest.approx(stiffening["beam"], rel=0.05)


def test_model_comparison_labels_the_reports_own_model() -> None:
    # With --model plate --compare the first row is the report's plate analysis: labelled
    # "plate" and linear, with its own mesh and DOF, not "beam" / nonlinear.
    from flexure.models._convergence import convergence
    from flexure.reporting._report import ModelComparison

    d = flexure.preset("bending-leaf")
    opt = flexure.AnalysisOptions(n_modes=0, drift=False)
    plate = flexure.analyze(d, flexure.PlateModelOptions(mesh_size=50e-6), opt)
    study = convergence(d, flexure.PlateModelOptions(), [100e-6, 70e-6, 50e-6], opt, order=2)
    first = ModelComparison(plate, study, study).rows(plate)[0]
    assert first["model"] == "plate" and first["nonlinear"] is False
    assert first["dof"] == plate.details["mesh"]["dof"] > 0
    assert first["mesh_size_m"] == plate.details["mesh"]["mesh_size_m"]
    assert first["stiffness_linear_Nm_per_rad"] == plate.stiffness_linear


def test_sharp_corners_stress_is_not_verified() -> None:
    # Without fillets the peak stress at the re-entrant corners has no converged value:
    # the report must not judge the paper's stress claim with it, and says why in its
    # JSON and Markdown; the same design with fillets is judged.
    import dataclasses

    from flexure.reporting._markdown import markdown
    from flexure.reporting._report import SHARP_CORNERS_NOTE

    opt = flexure.AnalysisOptions(n_modes=0, drift=False)
    sharp = dataclasses.replace(flexure.bhushan_tomlin(), fillet_radius=0.0)
    rep = flexure.report(sharp, options=opt, with_resonance=False)
    data = json.loads(report_json(rep))
    assert data["peak_stress_mesh_dependent"] is True
    assert data["peak_stress_note"] == SHARP_CORNERS_NOTE
    assert "mesh-dependent" in SHARP_CORNERS_NOTE and "not verified" in SHARP_CORNERS_NOTE
    (row,) = [r for r in data["paper_comparison"] if r["claim"] == "stresses below 0.8 GPa"]
    assert row["verdict"].startswith("not verified: sharp corners")
    assert row["relative_difference"] is None
    md = markdown(rep)
    assert f"**Not verified: {SHARP_CORNERS_NOTE}." in md
    peak_line = next(line for line in md.splitlines() if line.startswith("- Peak von Mises"))
    assert "OK" not in peak_line and "no verdict on the stress" in peak_line
    assert "| stresses below 0.8 GPa |" in md and "agrees" not in row["verdict"]
    # with its 20 um fillets the same pivot's claim is judged, by the fillet study's band
    filleted = flexure.report(flexure.bhushan_tomlin(), options=opt, with_resonance=False)
    (row,) = [r for r in filleted.comparisons if r["claim"] == "stresses below 0.8 GPa"]
    st = filleted.stress
    assert st is not None and row["relative_difference"] is not None
    assert row["verdict"].startswith(
        {"below": "agrees", "above": "differs", "cannot tell": "cannot tell"}[
            _rule(st.lower, st.upper, 0.8e9)])
    assert "Not verified" not in markdown(filleted)


def test_operating_loads_section(paper_report: flexure.DesignReport,
                                 written_report: tuple[Path, list[Path]]) -> None:
    # Issue 12, items 1-2 and 6 on the paper's pivot.  The pad loads against the closed
    # form of the paper's transmission: at mid-stroke (theta = 0) the arm lies along +y,
    # so the in-sheet force there is the centripetal pull m_r L thetadot^2, with thetadot
    # the orbit's peak rate (eq. 1's steady state, ~ omega theta_0): the peak F_y is at
    # least that, and the drive and wing add at most a few per cent in y at theta = 0.
    data = json.loads(report_json(paper_report))
    ops = data["operating_loads"]
    r = paper_report.resonance
    assert r is not None
    rate = float(np.max(np.abs(r.solution.rate)))
    pull = r.resonant_mass * 2.5e-3 * rate ** 2  # ResonanceOptions default arm 2.5 mm
    by = {m["mounting"]: m for m in ops["mountings"]}
    assert set(by) == {"drive-normal", "drive-in-plane"}
    for m in by.values():
        assert pull * 0.999 <= max(abs(m["peak_force_N"][1]), abs(m["peak_force_N"][2])) \
            <= 1.1 * pull
        assert len(m["peak_moment_N_m"]) == 3
        # The moment about the axis is eq. 1's spring torque at the stroke's extremes
        # (no damping or inertia there): T(theta_max) within the curve's range.
        assert m["peak_moment_N_m"][0] == pytest.approx(
            paper_report.analysis.stiffness_secant * r.stroke_amplitude, rel=0.05)
        assert m["axis_wander_m"]["peak"] > 0
        assert m["buckling_load_factor"] is None or m["buckling_load_factor"] > 1
    # The wander of the recommended mounting is the smaller one and the top-level keys
    # are that mounting's.
    best = min(by.values(), key=lambda m: m["axis_wander_m"]["peak"])
    assert ops["recommended_mounting"] == best["mounting"]
    assert data["axis_wander_m"]["mounting"] == best["mounting"]
    assert data["axis_wander_m"]["peak"] == pytest.approx(best["axis_wander_m"]["peak"])
    orbit = np.array(data["axis_wander_m"]["orbit"])
    assert orbit.shape[1] == 3
    assert np.max(np.linalg.norm(orbit, axis=1)) == pytest.approx(data["axis_wander_m"]["peak"])
    assert data["buckling_load_factor"] == best["buckling_load_factor"]
    # The transmission as built (reduced model): its stroke below eq. 1's on this pivot
    # (the frame model's time integration: 2.2 % and 6.6 % over, bench/RESULTS.md), its
    # eq. 1 figure the report's own resonance, and a resonance below eq. 1's (the pivot's
    # compliance softens the transmission: 190.6 vs 196.2 Hz by the frame model).
    dyn = data["dynamics"]
    assert dyn["mounting"] == best["mounting"]
    assert dyn["ideal_pivot_stroke_amplitude_deg"] == pytest.approx(
        data["resonance"]["stroke_amplitude_deg"], rel=1e-6)
    for m in by.values():
        d = m["dynamics"]
        assert 0 < d["ideal_pivot_amplitude_error_pct"] < 10
        assert d["stroke_amplitude_deg"] < d["ideal_pivot_stroke_amplitude_deg"]
        assert d["resonance_frequency_Hz"] < d["ideal_pivot_resonance_frequency_Hz"]
        assert d["peak_von_mises_Pa"] > 0 and d["frequency_Hz"] == pytest.approx(
            data["resonance"]["frequency_Hz"])
    folder, _ = written_report
    md = (folder / "report.md").read_text()
    assert "## Under the operating loads" in md and "Mount the drive" in md
    assert (folder / "axis_orbit.png").stat().st_size > 0


def test_operating_beam_peaks_carry_a_discretisation_change_that_covers_the_converged_one(
        paper_report: flexure.DesignReport, written_report: tuple[Path, list[Path]]) -> None:
    # Issue 11, "no stress without its uncertainty": the beam-centre-line peaks of the
    # operating-loads tables carry the change of their worst phase from 4 to 8 elements
    # per beam.  Against a reference independent of both, the same phase with 32
    # elements per beam (cubic frame elements: the error falls at least as fast as the
    # mesh, so twice the 4 -> 8 change bounds the 4-element error), plus a Newton
    # round-off allowance of 1e-8.
    from dataclasses import replace

    from flexure.studies._transmission import CHECK_MODEL, CHECK_OPTIONS, _worst_phase_peak

    t = paper_report.transmission
    assert t is not None
    fine = replace(CHECK_MODEL, elements_per_beam=32)
    data = json.loads(report_json(paper_report))
    by = {m["mounting"]: m for m in data["operating_loads"]["mountings"]}
    for m in t.mountings:
        for dynamic in (False, True):
            r = m.dynamic_response if dynamic else m.response
            c = m.stress_change(dynamic)
            assert r is not None and c is not None
            ref = _worst_phase_peak(paper_report.design, r, CHECK_OPTIONS, fine)
            assert abs(r.peak_stress / ref - 1.0) <= 2.0 * abs(c) + 1e-8
        j = by[m.mounting]
        assert j["refined_elements_per_beam"] == 8
        assert j["peak_von_mises_discretisation_change"] == pytest.approx(m.stress_change())
        assert j["dynamics"]["peak_von_mises_discretisation_change"] == pytest.approx(
            m.stress_change(dynamic=True))
    md = (written_report[0] / "report.md").read_text()
    assert "discretisation change: the worst phase solved again with 8 elements" in md


def test_a_refined_operating_peak_that_does_not_converge_is_marked_not_computed(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # Issue 11, item 6: a failure is never swallowed.  When the finer network of the
    # discretisation check does not converge, the check's own figures stand and the
    # missing check says "not computed" with the solver's reason, in the result, its JSON
    # and the Markdown cell.
    from flexure import fem
    from flexure.reporting._markdown import _change
    from flexure.studies import _transmission as tr

    def fail(*args: object, **kwargs: object) -> float:
        raise fem.ConvergenceError("no convergence (forced by the test)")

    monkeypatch.setattr(tr, "_worst_phase_peak", fail)
    d = flexure.bhushan_tomlin()
    r = flexure.resonance(flexure.analyze(d))
    t = tr.transmission_check(d, r.solution, mountings=("drive-normal",), dynamics=False)
    m = t.mountings[0]
    assert m.refined_peak_stress is None and m.stress_change() is None
    assert m.refined_note.startswith("not computed: the quasi-static worst phase with 8 "
                                     "elements per beam did not converge")
    assert "forced by the test" in m.refined_note
    assert m.as_dict()["discretisation_note"] == m.refined_note
    assert m.as_dict()["peak_von_mises_discretisation_change"] is None
    assert _change(m) == " (discretisation not computed)"
    assert m.response.peak_stress > 0


def test_operating_loads_govern_the_paper_pivot_stress(
        paper_report: flexure.DesignReport, written_report: tuple[Path, list[Path]]) -> None:
    # The paper's claim is for "the stresses during operation" (Fig. 2 caption): the
    # fillet study under the pure torque, scaled by the beam network's peak under the
    # operating loads over its peak under the pure torque, is a load case of every
    # verdict, and the larger upper bound governs.
    rep = paper_report
    pure, op, t = rep.pure_torque_stress, rep.operating_stress, rep.transmission
    assert pure is not None and op is not None and t is not None
    best = t.recommended
    assert op.load["mounting"] == best.mounting
    peak = max(best.response.peak_stress, best.dynamic_response.peak_stress
               if best.dynamic_response is not None else 0.0)
    # The pure-torque reference against the report's own beam network (8 elements per
    # beam, the check's has 4): the root stresses agree to 0.5 % (bench/RESULTS.md,
    # "operating loads": the figures agree with 8 and 16 elements per beam).
    ref = rep.analysis.peak_von_mises
    assert op.load_scale == pytest.approx(peak / ref, rel=5e-3)
    for end in ("value", "lower"):
        assert getattr(op, end) == pytest.approx(getattr(pure, end) * op.load_scale,
                                                 rel=1e-12)
    # The upper end takes the pad loads' share of the beam peak (its peak less the pure
    # torque's at that phase's angle, here from the report's own curve) 1.45 x as
    # concentrated as the torque's: above the 1.25-1.34 the 3D solid measures on this
    # pivot (bench/bench_operating_scf.py).
    from flexure.studies._operating_stress import PAD_LOAD_CONCENTRATION

    angle = abs(math.radians(op.load["operating_peak_angle_deg"]))
    c = rep.analysis.curve
    share = peak - float(np.interp(angle, c.angles, c.peak_von_mises))
    assert 0 < share < peak
    assert op.load["beam_pad_load_share_Pa"] == pytest.approx(share, rel=2e-2)
    assert op.load_scale_upper == pytest.approx(
        (peak + (PAD_LOAD_CONCENTRATION - 1) * share) / ref, rel=5e-3)
    assert op.upper == pytest.approx(pure.upper * op.load_scale_upper, rel=1e-12)
    # On this pivot the pad loads raise the peak (the in-sheet pull m_r L thetadot^2 of
    # ~7.4 mN: test_operating_loads_section), so the operating case governs.
    assert op.load_scale > 1 and rep.stress is op
    data = json.loads(report_json(rep))
    assert data["peak_stress_load_case"] == f"operating loads, {best.mounting}"
    assert data["stress"]["load_scale"] == pytest.approx(op.load_scale)
    assert data["stress_pure_torque"]["upper_Pa"] == pytest.approx(pure.upper)
    assert {e["load"]["mounting"] for e in data["stress_operating"]} == {
        m.mounting for m in t.mountings}
    m = rep.design.material
    assert data["yield_verdict"] == _rule(op.lower, op.upper, m.design_yield_strength)
    claim = next(c for c in rep.comparisons if c["claim"] == "stresses below 0.8 GPa")
    assert claim["computed_upper"] == pytest.approx(op.upper / 1e9)
    assert f"under the operating loads, {best.mounting}" in claim["verdict"]
    folder, _ = written_report
    md = (folder / "report.md").read_text()
    assert "Load cases (the operating loads govern)" in md
    assert "fillet stress (band)" in md


def test_synthesis_acceptance_checks_the_operating_loads_as_the_report(
        paper_report: flexure.DesignReport) -> None:
    # A synthesised design is accepted only if it passes every check the report makes:
    # its "stress under the operating loads" is the report's operating figure (the same
    # fillet study, beam networks and transmission; the acceptance scales by the
    # nonlinear ratio when above 1, the report only above 1 %, so within 1 %).
    from flexure.studies.synthesis._acceptance import accept_design
    from flexure.studies.synthesis._results import SynthesisTarget

    design = flexure.bhushan_tomlin()
    target = SynthesisTarget(20e-6, "secant", math.radians(60), 0.8e9, "the paper's",
                             38e-6, design.material, None, 0.1)
    acc = accept_design(design, target)
    check = next(c for c in acc.checks if c.name == "stress under the operating loads")
    op = paper_report.operating_stress
    assert op is not None and check.value is not None
    assert check.value == pytest.approx(op.upper, rel=1e-2)
    assert check.passed == bool(check.value <= 0.8e9)
    assert not check.passed  # 1.07 GPa against 0.8: the paper's pivot is not accepted


def test_report_with_a_worker_process_gives_the_same_numbers(
        paper_report: flexure.DesignReport) -> None:
    # jobs=2 runs the plate fillet check in a worker process beside the resonance and the
    # operating loads: the same computations, each process with one BLAS thread instead of
    # two, which changes the order of a few floating-point sums (the last digit, ~1e-16).
    rep = flexure.report(flexure.bhushan_tomlin(), jobs=2)
    a, b = paper_report, rep
    assert a.stress is not None and b.stress is not None
    assert a.pure_torque_stress is not None and b.pure_torque_stress is not None
    assert b.stress.value == pytest.approx(a.stress.value, rel=1e-12)
    assert b.stress.upper == pytest.approx(a.stress.upper, rel=1e-12)
    assert b.stress.load_case == a.stress.load_case
    assert [lv.peak_von_mises for lv in b.pure_torque_stress.levels] == pytest.approx(
        [lv.peak_von_mises for lv in a.pure_torque_stress.levels], rel=1e-12)
    assert b.fillet_check is not None and a.fillet_check is not None
    assert b.fillet_check.stiffness_linear == pytest.approx(a.fillet_check.stiffness_linear,
                                                            rel=1e-12)
    # The summary from the outline the worker built and sent back: the same exact area.
    assert b.summary.outline_area == a.summary.outline_area
    with pytest.raises(flexure.DesignError, match="jobs"):
        flexure.report(flexure.bhushan_tomlin(), jobs=0)


def test_an_outline_sent_back_by_a_worker_is_used_not_built_again(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # remember_outline (issue 13): the report's worker builds the outline for its mesh
    # and sends it back, so that this process does not build it again (~1 s).  An
    # outline remembered for a design is the one outline() returns; the 16 most recent
    # are kept.
    import dataclasses
    import pickle

    from flexure.design import _summary
    from flexure.design._layout import layout

    d = dataclasses.replace(flexure.bhushan_tomlin(), beam_width=98.7e-6)
    sent = pickle.loads(pickle.dumps(_summary._build_outline(d, False, layout(d))))
    _summary.remember_outline(d, sent)

    def built_again(*args: object) -> None:
        raise AssertionError("the outline was built again")

    monkeypatch.setattr(_summary, "_build_outline", built_again)
    assert _summary.outline(d) is sent
    assert flexure.summarize(d).outline_area == sent.area
    for k in range(_summary._OUTLINES_MAX):
        _summary.remember_outline(dataclasses.replace(d, beam_width=(99 + k) * 1e-6), sent)
    with pytest.raises(AssertionError, match="built again"):
        _summary.outline(d)


def test_report_states_the_plate_k_t_beside_the_beam_network(
        paper_report: flexure.DesignReport) -> None:
    # The beam network models the junctions as rigid joints.  On the paper's pivot its k_t
    # is within 2 % of the plate's (0.6 %, test_cross_model.py): stated, no warning.
    import dataclasses

    from flexure.reporting._markdown import markdown

    gap = paper_report.plate_stiffness_gap
    assert gap is not None and abs(gap) < 0.02
    text = markdown(paper_report)
    assert "The fillet check's plate model" in text and "are off by" not in text
    assert json.loads(report_json(paper_report))["fillet_check"][
        "stiffness_change_from_beam"] == pytest.approx(gap)
    # A wide-beamed design the synthesis accepted (+-40 deg, README): beams 217 um wide
    # and connectors 510 um long.  The linear TetP2 solid (50 um, 2 layers), a model
    # independent of both, sides with the plate (within 1.5 %), and the beam network
    # reads > 3 % stiff: the report says its k_t is off.
    wide = dataclasses.replace(flexure.bhushan_tomlin(), beam_length=2.1532e-3,
                               beam_width=217.3e-6, connector_length=510.1e-6)
    rep = flexure.report(wide, with_resonance=False, options=flexure.AnalysisOptions(
        max_rotation=math.radians(40), n_modes=0))
    gap = rep.plate_stiffness_gap
    assert gap is not None and gap < -0.03
    assert rep.fillet_check is not None
    solid = flexure.analyze(wide, flexure.SolidModelOptions(nonlinear=False, mesh_size=50e-6),
                            flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=2))
    assert solid.stiffness_linear == pytest.approx(rep.fillet_check.stiffness_linear,
                                                   rel=0.015)
    assert "are off by about that much for this design" in markdown(rep)


def _worker_dies(*_args: object) -> None:
    import os

    os._exit(3)


def test_a_worker_that_dies_is_an_error_not_a_number(monkeypatch) -> None:
    # A fillet check whose worker process is killed (the OOM killer, a signal) must end the
    # report with one clear error, never a report without its fillet stress.
    import flexure.reporting._report as report_module

    monkeypatch.setattr(report_module, "_plate_fillet_check", _worker_dies)
    with pytest.raises(flexure.FlexureError, match="ended abruptly"):
        flexure.report(flexure.bhushan_tomlin(), with_resonance=False, jobs=2,
                       options=flexure.AnalysisOptions(n_modes=0, drift=False))


def test_frozen_pad_load_case_reproduces_the_operating_scale() -> None:
    # The synthesis scales each design's stress by pad_load_factor under a frozen phase of
    # the operating loads; under the design's own worst phase that factor must be the
    # report's upper load scale (operating_load_scale), which takes the larger of the
    # quasi-static and the reduced-dynamics histories.  Two computations: the transmission
    # check's peak over all phases, and one phase's loads applied again to the network.
    # At +-40 deg (actuator 0.55 mm) the reduced dynamics governs the paper's pivot; when
    # the case held the quasi-static phase only, the factor read 1.35 for the acceptance's
    # 1.73 on a synthesised design.
    from flexure.studies._operating_stress import (
        _check_in_operation,
        operating_load_scale,
        pad_load_case,
        pad_load_factor,
    )

    design, angle = flexure.bhushan_tomlin(), math.radians(40)
    transmission = flexure.ResonanceOptions(z_max=0.55e-3)
    t, _ = _check_in_operation(design, angle, transmission, dynamics=True)
    m = t.recommended
    assert m.dynamic_response is not None
    assert m.dynamic_response.peak_stress > m.response.peak_stress  # the branch under test
    case = pad_load_case(design, angle, transmission)
    op = operating_load_scale(design, angle, transmission)
    assert pad_load_factor(design, case) == pytest.approx(op.scale_upper, rel=1e-6)


def test_beam_network_peak_carries_its_discretisation(
        paper_report: flexure.DesignReport) -> None:
    # The beam network's own peak (not judged by: it cannot see the fillets) still states
    # its discretisation: half and twice the elements per beam, at the angle of its peak
    # (the stroke's end: beam_peak_stress, the same as their own paths' peak).  Cubic
    # Hermite beams give exact nodal moments for end-loaded members in linear theory, and
    # the peak sits at the beams' roots (nodes), so the co-rotational path's peak may only
    # move by its geometric nonlinearity's discretisation: well under 0.1 %.
    levels = dict(paper_report.beam_stress_levels)
    assert sorted(levels) == [4, 8, 16]
    assert levels[8] == paper_report.analysis.peak_von_mises
    change = paper_report.beam_stress_change
    assert change is not None and change < 1e-3
    data = json.loads(report_json(paper_report))["model_stress"]
    assert [lv["elements_per_beam"] for lv in data["levels"]] == [4, 8, 16]
    assert data["discretisation_change"] == pytest.approx(change)


def test_report_without_the_operating_loads_says_so() -> None:
    # Without the stroke model the operating loads are not checked: the pure torque's
    # figure governs and every stress verdict says it covers the pure torque only.
    from flexure.reporting._markdown import markdown
    from flexure.reporting._report import PURE_TORQUE_ONLY

    rep = flexure.report(flexure.bhushan_tomlin(), with_resonance=False)
    assert rep.transmission is None and rep.operating_stresses == ()
    assert rep.stress is rep.pure_torque_stress and rep.stress is not None
    assert rep.stress.load_scale == 1.0
    claim = next(c for c in rep.comparisons if c["claim"] == "stresses below 0.8 GPa")
    assert PURE_TORQUE_ONLY in claim["verdict"]
    assert "The operating loads were not checked" in markdown(rep)


def test_nonlinear_figures_where_the_difference_exceeds_one_percent(
        paper_report: flexure.DesignReport) -> None:
    # Issue 11, item 3.  A leaf across the axis stretches as it turns: at 60 deg its
    # nonlinear beam network is several times stiffer than its small-angle k_t (the
    # stretching term of a clamped strip, independent of the plate study).  The report
    # judges k_t by the secant and scales the linear fillet study by the beam network's
    # nonlinear / linear peak ratio, and says so; on the paper's pivot both differ by
    # less than 1 % and nothing is scaled.
    leaf = flexure.LeafPivot(orientation="across")
    rep = flexure.report(leaf, with_resonance=False)
    a, st = rep.analysis, rep.stress
    assert st is not None and a.stiffness_secant > 1.5 * a.stiffness_linear
    ratio = a.peak_von_mises / (a.details["stress_per_rad_linear_Pa"] * a.max_rotation)
    assert abs(ratio - 1) > 0.01
    assert st.nonlinear_scale == pytest.approx(ratio, rel=1e-12)
    assert st.upper == pytest.approx(st.uncertainty.upper * ratio, rel=1e-12)
    row = next(c for c in rep.comparisons if c["claim"].startswith("k_t"))
    assert row["computed"] == pytest.approx(a.stiffness_secant * 1e6) and "secant" in row["verdict"]
    data = json.loads(report_json(rep))
    assert data["nonlinearity"]["stiffness_claim_uses"] == "secant"
    assert data["stress"]["upper_Pa"] == pytest.approx(st.upper)
    p = paper_report.analysis
    assert abs(p.stiffness_secant / p.stiffness_linear - 1) < 0.01
    assert paper_report.stress is not None and paper_report.stress.nonlinear_scale == 1.0
    paper_row = next(c for c in paper_report.comparisons if c["claim"].startswith("k_t"))
    assert paper_row["computed"] == pytest.approx(p.stiffness_linear * 1e6)


def test_claims_made_at_the_papers_operating_point_are_not_compared_elsewhere() -> None:
    # The paper's torque claim is at 60 deg and its +-60 deg stroke is of its
    # transmission (0.8 mm actuator amplitude).  A design analysed to 40 deg in another
    # transmission is not "differs by -31 %" from them: those rows say not applicable and
    # why, with no relative difference; the stress claim, for the stresses in operation,
    # is still judged by the governing figure and says at which angle.  Reference: the
    # paper's set-up at 60 deg compares every row (the claims' own definition).
    from flexure.dynamics._resonance import ResonanceOptions

    opt = flexure.AnalysisOptions(max_rotation=math.radians(40), drift=False, n_modes=0)
    rep = flexure.report(flexure.bhushan_tomlin(), options=opt,
                         resonance_options=ResonanceOptions(z_max=0.55e-3),
                         operating_loads=False)
    rows = {r["claim"]: r for r in rep.comparisons}
    torque, stroke = rows["60 deg at 20 uN*m"], rows["+-60 deg stroke"]
    assert torque["verdict"].startswith("not applicable: this design is analysed to 40 deg")
    assert torque["computed"] is None and torque["relative_difference"] is None
    assert rep.resonance is not None
    amp = math.degrees(rep.resonance.stroke_amplitude)
    assert stroke["verdict"].startswith("not applicable: not the paper's transmission")
    assert f"+-{amp:.4g} deg" in stroke["verdict"]
    assert stroke["relative_difference"] is None and stroke["computed"] == pytest.approx(amp)
    st = rep.stress
    assert st is not None
    stress = rows["stresses below 0.8 GPa"]
    assert stress["verdict"].startswith(
        {"below": "agrees", "above": "differs", "cannot tell": "cannot tell"}[
            _rule(st.lower, st.upper, 0.8e9)])
    assert "this design at 40 deg" in stress["verdict"]
    assert stress["computed_upper"] == pytest.approx(st.upper / 1e9)
    # the stiffness claim does not depend on the operating point: compared
    assert rows["k_t = 20 uN*m/rad"]["relative_difference"] is not None


def test_claims_use_the_plates_stiffness_where_the_beam_network_is_off() -> None:
    # Wide, short beams (200 um x 1.6 mm): the beam network's rigid joints miss the
    # junctions' compliance and the fillet check's plate reads k_t 7 % off (more than the
    # report's 2 %).  The k_t and torque claims are then judged by the plate's k_t times
    # the network's nonlinear ratio, as the synthesis's acceptance judges them; the stroke,
    # from the network's torque curve, says it is off by about that much.  Reference: the
    # linear quadratic-tet solid (50 um, 2 layers), a model that took no part, which
    # agrees with the plate on k_t to 0.5 % on the presets (tests/flexure/
    # test_cross_model.py); 1.5 % allowed for the plate's r/4 mesh against the solid's.
    import dataclasses

    d = dataclasses.replace(flexure.bhushan_tomlin(), beam_width=200e-6, beam_length=1.6e-3)
    opt = flexure.AnalysisOptions(drift=False, n_modes=0)
    rep = flexure.report(d, options=opt, operating_loads=False)
    gap = rep.plate_stiffness_gap
    assert gap is not None and abs(gap) > 0.02
    a = rep.analysis
    solid = flexure.analyze(d, flexure.SolidModelOptions(nonlinear=False, mesh_size=50e-6),
                            flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=2))
    rows = {r["claim"]: r for r in rep.comparisons}
    k_row, t_row = rows["k_t = 20 uN*m/rad"], rows["60 deg at 20 uN*m"]
    nonlinear = (a.stiffness_secant if "secant" in k_row["verdict"] else a.stiffness_linear)
    k_ref = solid.stiffness_linear * nonlinear / a.stiffness_linear
    assert k_row["computed"] == pytest.approx(k_ref * 1e6, rel=0.015)
    assert t_row["computed"] == pytest.approx(
        solid.stiffness_linear * a.torque_at_max / a.stiffness_linear * 1e6, rel=0.015)
    assert abs(k_row["computed"] / (a.stiffness_linear * 1e6) - 1) > 0.02  # not the network's
    for row in (k_row, t_row):
        assert "the plate's k_t" in row["verdict"]
    stroke = rows["+-60 deg stroke"]["verdict"]
    assert "from the beam network's torque curve" in stroke


def _serial_pictures(monkeypatch: pytest.MonkeyPatch) -> None:
    import flexure.reporting._files as files

    class _NoChild(files._PictureProcess):  # no second process: this one draws them all
        def __init__(self, *_args: object) -> None:
            self.names, self._call = (), None

    monkeypatch.setattr(files, "_PictureProcess", _NoChild)


_TWO_CORES = pytest.mark.skipif(
    not hasattr(__import__("os"), "fork") or len(__import__("os").sched_getaffinity(0)) < 2,
    reason="the second process needs fork and two cores")


@_TWO_CORES
def test_pictures_drawn_in_a_second_process_are_those_drawn_in_this_one(
        paper_report: flexure.DesignReport, written_report: tuple[Path, list[Path]],
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Reference: the same report's files written by this process alone. The forked
    # process's PNGs are byte for byte those (matplotlib's Agg is deterministic), listed
    # in the same order, and report.md links the same pictures.
    import flexure.reporting._files as files

    folder, written = written_report
    assert files._CHILD_PICTURES and all(n in files._PICTURES for n in files._CHILD_PICTURES)
    (tmp_path / "child").mkdir()
    child = files._PictureProcess(paper_report, tmp_path / "child", ("stroke.png",))
    assert child.names == ("stroke.png",)  # the second process is used here
    assert child.result() == {"stroke.png": tmp_path / "child" / "stroke.png"}
    _serial_pictures(monkeypatch)
    serial = flexure.write_report(paper_report, tmp_path)
    assert [p.name for p in written] == [p.name for p in serial]
    for p in serial:
        if p.suffix == ".png":
            assert (folder / p.name).read_bytes() == p.read_bytes(), p.name
    assert (folder / "report.md").read_text() == (tmp_path / "report.md").read_text()


def _fails(*_args: object) -> None:
    raise OSError(28, "No space left on device")


def _dies(*_args: object) -> None:
    import os

    os._exit(5)


@_TWO_CORES
@pytest.mark.parametrize(("draw", "error", "match"), [
    (_fails, OSError, "No space left"), (_dies, flexure.FlexureError, "ended abruptly")])
def test_a_picture_that_fails_in_the_second_process_fails_the_report(  # type: ignore[no-untyped-def]
        paper_report: flexure.DesignReport, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        draw, error, match) -> None:
    # The forked process's error is the report's error (never a report.md without a
    # picture it would link), and report.json, written last, is not written.
    import flexure.reporting._files as files

    monkeypatch.setitem(files._PICTURES, files._CHILD_PICTURES[0], draw)
    with pytest.raises(error, match=match):
        flexure.write_report(paper_report, tmp_path)
    assert not (tmp_path / "report.json").exists()
    assert not (tmp_path / "report.md").exists()


def test_pictures_are_drawn_here_when_no_second_process_can_start(
        paper_report: flexure.DesignReport, written_report: tuple[Path, list[Path]],
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # A fork that fails (no memory or process slot) is no reason to fail the report: this
    # process draws every picture, the same files as the report written with two.
    import multiprocessing.context as mpc

    def no_fork(self: object) -> None:
        raise OSError(12, "Cannot allocate memory")

    monkeypatch.setattr(mpc.ForkProcess, "start", no_fork)
    written = flexure.write_report(paper_report, tmp_path)
    folder, reference = written_report
    assert [p.name for p in written] == [p.name for p in reference]
    assert (tmp_path / "stroke.png").read_bytes() == (folder / "stroke.png").read_bytes()


def test_writing_after_the_preload_imports_no_more_of_matplotlib_or_ezdxf(
        tmp_path: Path) -> None:
    # report() imports the writers' modules while it waits for its worker, so that
    # write_report (here, and in the process it forks to draw) starts drawing at once.
    # A fresh interpreter: preload_writers, then a whole report written in this process.
    import subprocess
    import sys

    code = f"""
import sys
import flexure
import flexure.reporting._files as files
from flexure.reporting._preload import preload_writers
rep = flexure.report(flexure.bhushan_tomlin(), fillet_check=False, jobs=1)
preload_writers()
before = set(sys.modules)
files._CHILD_PICTURES = ()  # every picture drawn in this process
written = flexure.write_report(rep, {str(tmp_path)!r})
assert {{p.name for p in written}} >= {{"torque_angle.png", "stroke.png", "pivot.png",
                                        "pivot.dxf"}}, written
new = sorted(m for m in set(sys.modules) - before if m.split(".")[0] in
             ("matplotlib", "ezdxf"))
print(new)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**__import__("os").environ, "MPLBACKEND": "Agg"}, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_the_idle_task_runs_only_while_the_worker_is_busy() -> None:
    import time

    from flexure.reporting._report import _Background

    calls: list[float] = []
    with _Background(True) as bg:
        bg.submit(time.sleep, 1.0)
        assert bg.result(idle=lambda done: calls.append(done())) is None
    assert calls == [False]
    with _Background(True) as bg:
        bg.submit(abs, -2)
        while not bg._call.done():  # done before it is asked for
            time.sleep(0.01)
        assert bg.result(idle=lambda done: calls.append(2.0)) == 2
    assert calls == [False]


def test_the_worker_starts_before_the_dynamics_are_imported(tmp_path: Path) -> None:
    # The worker's fillet check needs none of the dynamics (SciPy's optimisers and
    # interpolants among their imports) nor the frame solver: report() forks it first,
    # and the CLI builds its ResonanceOptions without importing them.  This process, in
    # turn, imports none of the plate model and its meshing (the worker's).  A fresh
    # interpreter; the forked worker writes which of them it inherited.
    import subprocess
    import sys

    seen = tmp_path / "seen.txt"
    code = f"""
import sys
import flexure
from flexure.reporting import _report
ropt = flexure.ResonanceOptions()
HEAVY = ("flexure.dynamics._resonance", "flexure.studies._transmission", "scipy.interpolate",
         "scipy.optimize", "flexure.fem._frame._nonlinear", "flexure.models._beam")
PLATE = ("flexure.models._plate", "flexure.fem._continuum._plate", "flexure.geometry._mesh2d",
         "skfem", "cvxopt")
before = [m for m in HEAVY if m in sys.modules]
assert not before, before
worker = _report._worker_fillet_check
def noted(design, options):
    with open({str(seen)!r}, "w") as f:
        f.write(repr(sorted(m for m in HEAVY if m in sys.modules)))
    return worker(design, options)
_report._worker_fillet_check = noted
rep = flexure.report(flexure.bhushan_tomlin(), resonance_options=ropt,
                     with_resonance=False, jobs=2)
assert rep.fillet_check is not None
assert "flexure.dynamics._resonance" in sys.modules  # imported here after the fork
assert "flexure.fem._frame._nonlinear" in sys.modules
plate = [m for m in PLATE if m in sys.modules]
assert not plate, plate
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    assert seen.read_text() == "[]"


def _dxf_entities(path: Path) -> str:
    """The ENTITIES section of a DXF file (its header holds the time of the save)."""
    text = path.read_text(encoding="utf-8")
    start = text.index("ENTITIES")
    return text[start:text.index("ENDSEC", start)]


def test_the_worker_renders_the_dxf_so_this_process_needs_no_ezdxf(tmp_path: Path) -> None:
    # The report's worker ends first: it renders pivot.dxf, which write_report then
    # writes without importing ezdxf here.  Reference: the DXF geometry.write_dxf writes
    # of the same outline in this process (the same entities; the header's save time
    # and GUID differ).  A fresh interpreter, with the worker as the CLI runs it.
    import subprocess
    import sys

    from flexure._forked import two_cores

    if not two_cores():
        pytest.skip("the report forks its worker only where there are two cores")
    out_dir = tmp_path / "out"
    code = f"""
import sys
import flexure
rep = flexure.report(flexure.bhushan_tomlin(), jobs=2)
assert rep.fillet_check is not None
flexure.write_report(rep, {str(out_dir)!r}, plots=False)
print(sorted(m for m in sys.modules if m.split(".")[0] == "ezdxf"))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
    from flexure import geometry
    from flexure.design._summary import outline

    ref = geometry.write_dxf(outline(flexure.bhushan_tomlin(), cutting=True),
                             tmp_path / "ref.dxf")
    assert _dxf_entities(out_dir / "pivot.dxf") == _dxf_entities(ref)


def test_the_worker_renders_the_kerf_compensated_outline(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch
                                                         ) -> None:
    # With a kerf the cut file is the laser path, not the designed outline: the worker's
    # rendering is that of the kerf-compensated outline (flexure.export's); one that
    # fails gives None, and write_report renders (and raises) where the files are written.
    from dataclasses import replace

    from flexure import geometry
    from flexure.design._summary import outline
    from flexure.reporting._report import _rendered_cut_file

    d = replace(flexure.bhushan_tomlin(), kerf=20e-6)
    designed = outline(d)
    cut, data = _rendered_cut_file(d, designed) or (None, b"")
    assert cut is not designed and cut is not None
    assert cut.area > designed.area  # material grown by kerf / 2
    (tmp_path / "worker.dxf").write_bytes(data)
    ref = geometry.write_dxf(outline(d, cutting=True), tmp_path / "ref.dxf")
    assert _dxf_entities(tmp_path / "worker.dxf") == _dxf_entities(ref)

    def broken(*args: object, **kwargs: object) -> bytes:
        raise ImportError("no ezdxf")

    monkeypatch.setattr(geometry, "dxf_bytes", broken)
    assert _rendered_cut_file(d, designed) is None


def test_the_preload_stops_when_the_worker_has_ended(monkeypatch: pytest.MonkeyPatch
                                                     ) -> None:
    import sys

    from flexure.reporting import _preload

    names = ("flexure.reporting._markdown", "flexure.reporting._files")
    monkeypatch.setattr(_preload, "CUT_FILE_MODULES", names[:1])
    monkeypatch.setattr(_preload, "PICTURE_MODULES", names[1:])
    for name in names:
        monkeypatch.delitem(sys.modules, name, raising=False)
    asked: list[int] = []

    def stop() -> bool:  # the worker ends while the first module is imported
        asked.append(1)
        return len(asked) > 1

    _preload.preload_writers(stop)
    assert names[0] in sys.modules and names[1] not in sys.modules
    assert len(asked) == 2


def test_without_pictures_the_preload_imports_only_the_cut_files_writer(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # A report whose pictures will not be drawn (--no-plots) imports none of matplotlib
    # while it waits: the import of the first module past the cut files' writer could
    # not be stopped when the worker ends.
    import sys

    from flexure.reporting import _preload

    names = ("flexure.reporting._markdown", "flexure.reporting._files")
    monkeypatch.setattr(_preload, "CUT_FILE_MODULES", names[:1])
    monkeypatch.setattr(_preload, "PICTURE_MODULES", names[1:])
    for name in names:
        monkeypatch.delitem(sys.modules, name, raising=False)
    _preload.preload_writers(lambda: False, pictures=False)
    assert names[0] in sys.modules and names[1] not in sys.modules
    # and where the worker rendered the DXF, not even the cut file's writer
    monkeypatch.delitem(sys.modules, names[0])
    _preload.preload_writers(lambda: False, pictures=False, cut_file=False)
    assert names[0] not in sys.modules


def test_a_writer_that_does_not_import_is_left_to_write_report(
        monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from flexure.reporting import _preload

    monkeypatch.setattr(_preload, "CUT_FILE_MODULES", ("flexure.no_such_module",
                                                       "flexure.reporting._markdown"))
    monkeypatch.delitem(sys.modules, "flexure.reporting._markdown", raising=False)
    _preload.preload_writers()  # the missing one skipped, the next still imported
    assert "flexure.reporting._markdown" in sys.modules
