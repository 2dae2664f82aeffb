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
