"""``flexure.load_sweep``: a sweep read back from its JSON is the sweep that was written."""

from __future__ import annotations

import json

import numpy as np
import pytest

import flexure

CHEAP = flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=6)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    base = flexure.preset("torsion-bar")
    # One invalid point (width below the minimum feature) to carry a status and reason.
    result = flexure.sweep(base, {"width": [0.01e-3, 0.2e-3], "temper": ["full-hard",
                                                                        "annealed"]},
                           options=CHEAP, geometry="layout")
    path = result.to_json(tmp_path_factory.mktemp("sweep") / "sweep.json")
    return result, path


def test_round_trip_gives_the_same_rows_and_settings(written) -> None:
    result, path = written
    back = flexure.load_sweep(path)
    assert back.base_design == result.base_design
    assert back.variations == result.variations and back.kinds == result.kinds
    assert back.settings == result.settings and back.sample == result.sample
    assert [r.status for r in back.rows] == [r.status for r in result.rows]
    assert [r.error for r in back.rows] == [r.error for r in result.rows]
    assert any(not r.ok for r in back.rows) and any(r.ok for r in back.rows)
    for name in ("stiffness_linear", "peak_von_mises", "torque_at_max", "mass"):
        # JSON keeps doubles exactly (repr round trip); the invalid rows stay NaN.
        np.testing.assert_array_equal(back.column(name), result.column(name))
    np.testing.assert_array_equal(back.column("width"), result.column("width"))
    # The reread sweep writes the same file again.
    assert json.loads(json.dumps(flexure.json_ready(back.to_dict()))) == \
        json.loads(path.read_text())


def test_unknown_keys_and_wrong_files_are_refused(written, tmp_path) -> None:
    _, path = written
    data = json.loads(path.read_text())
    bad = dict(data, settings={**data["settings"], "optoins": {}})
    with pytest.raises(flexure.DesignError, match="optoins"):
        flexure.sweep_from_dict(bad)
    nested = json.loads(path.read_text())
    nested["settings"]["options"]["n_stpes"] = 3
    with pytest.raises(flexure.DesignError, match="n_stpes"):
        flexure.sweep_from_dict(nested)
    with pytest.raises(flexure.DesignError, match="format"):
        flexure.sweep_from_dict({**data, "format": "flexure-report/1"})
    wrong = dict(data, variations={"beam_length_m": [1e-3]})
    with pytest.raises(flexure.DesignError, match="beam_length_m"):
        flexure.sweep_from_dict(wrong)
    broken = tmp_path / "broken.json"
    broken.write_text(path.read_text()[:100])
    with pytest.raises(flexure.DesignError, match="not valid JSON"):
        flexure.load_sweep(broken)


def test_files_from_before_the_stress_columns_named_their_model(written, tmp_path) -> None:
    # Sweep files written before issue 11 had "peak_von_mises_Pa" etc. for the beam
    # network's stress; they still read back into the same rows.
    result, path = written
    data = json.loads(path.read_text())
    for row in data["rows"]:
        for new, old in (("peak_von_mises_beam_Pa", "peak_von_mises_Pa"),
                         ("fatigue_safety_factor_beam", "fatigue_safety_factor")):
            row[old] = row.pop(new)
    old_file = tmp_path / "old.json"
    old_file.write_text(json.dumps(data))
    back = flexure.load_sweep(old_file)
    np.testing.assert_array_equal(back.column("peak_von_mises"),
                                  result.column("peak_von_mises"))
    np.testing.assert_array_equal(back.column("fatigue_safety_factor"),
                                  result.column("fatigue_safety_factor"))


def test_fillet_stress_per_point_and_named_columns(tmp_path) -> None:
    # Issue 11, items 1 and 5: the beam network cannot see the fillets; with
    # fillet_stress each point also gets the plate's fillet study with its band.  On the
    # paper's pivot that is the report's pure-torque figure (the same design judged the
    # same way in a sweep and in a report), well above the beam network's peak (the
    # fillet concentration, ~1.7x in the README), with the safety factors from the
    # band's upper bound.
    paper = flexure.bhushan_tomlin()
    result = flexure.sweep(paper, {"beam_length": [paper.beam_length]},
                           options=CHEAP, geometry="layout", fillet_stress=True)
    row = result.rows[0]
    assert row.ok and row.fillet_peak_von_mises is not None and row.peak_von_mises
    rep = flexure.report(paper, flexure.BeamModelOptions(), CHEAP, with_resonance=False)
    st = rep.pure_torque_stress
    assert st is not None
    lo, up = row.fillet_peak_von_mises_lower, row.fillet_peak_von_mises_upper
    assert lo is not None and up is not None
    assert lo < row.fillet_peak_von_mises <= up
    for got, want in ((lo, st.lower), (row.fillet_peak_von_mises, st.value), (up, st.upper)):
        assert got == pytest.approx(want, rel=1e-9)
    assert row.fillet_peak_von_mises > 1.4 * row.peak_von_mises
    m = paper.material
    assert row.fillet_fatigue_safety_factor == pytest.approx(m.fatigue_strength / up)
    header = result.to_csv(tmp_path / "s.csv").read_text().splitlines()[0].split(",")
    assert {"peak_von_mises_beam_Pa", "peak_von_mises_plate_fillets_Pa",
            "peak_von_mises_plate_fillets_lower_Pa", "peak_von_mises_plate_fillets_upper_Pa",
            "fatigue_safety_factor_plate_fillets"} <= set(header)
    assert "peak_von_mises_Pa" not in header  # every stress column names its model
