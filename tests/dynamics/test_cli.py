"""``flexure stroke|pitch|tune`` run in-process through cli.main."""

from __future__ import annotations

import json
import math

import pytest

from flexure import cli


def _run(capsys, argv):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_stroke_json_reports_the_paper_steady_state(capsys):
    code, out, err = _run(capsys, ["stroke", "--json"])
    assert code == 0, err
    data = json.loads(out)
    ss = data["steady_state"]
    assert ss["source"] == "steady_state"
    assert abs(ss["amplitude_deg"] - 60.0) < 0.5  # paper §II-A, Fig. 2
    assert abs(data["natural_frequency_Hz"] - math.sqrt(1.6e6) / (2 * math.pi)) < 1e-9
    assert abs(data["mass_kg"] - 2e-6) < 1e-18
    assert ss["residual_rad"] <= 1e-9


def test_stroke_human_output_uses_engineering_units(capsys):
    code, out, _ = _run(capsys, ["stroke", "--mass", "18mg", "--frequency", "70Hz"])
    assert code == 0
    assert "18 mg" in out and "70.0000 Hz" in out and "deg" in out


def test_stroke_out_writes_pngs(capsys, tmp_path):
    code, out, err = _run(capsys, ["stroke", "--out", str(tmp_path), "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert len(data["plots"]) == 4
    for name in data["plots"]:
        with open(name, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in tmp_path.iterdir() if p.suffix == ".tmp"]
    assert data["response_peak"]["source"] == "steady_state"


def test_pitch_json(capsys):
    code, out, err = _run(capsys, ["pitch", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert data["steady_state"]["source"] == "steady_state"
    assert abs(data["magnitudes"]["aero_torque_N_m"] - 2.5e-6) < 1e-15  # paper §III
    tuning = data["tuning"]
    assert abs(tuning["achieved_amplitude_deg"] - 45.0) < 1e-6
    assert 0 < tuning["mass_kg"] < 4e-6


def test_tune_amplitude_and_measured_frequency(capsys):
    code, out, err = _run(capsys, ["tune", "--target-amplitude", "50deg", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert abs(data["achieved_amplitude_deg"] - 50.0) < 1e-6
    assert "mass_kg" in data and data["frequency_Hz"] > 200
    code, out, err = _run(capsys, ["tune", "--measured-frequency", "67Hz", "--mass", "18mg",
                                   "--target-frequency", "70Hz", "--json"])
    assert code == 0, err
    data = json.loads(out)
    # k_t = m_r L² ω² (independent arithmetic)
    k = 18e-6 * 2.5e-3**2 * (2 * math.pi * 67.0) ** 2
    assert abs(data["implied_stiffness_N_m_per_rad"] - k) < 1e-12 * k
    assert abs(data["mass_kg"] - k / (2.5e-3**2 * (2 * math.pi * 70.0) ** 2)) < 1e-15


@pytest.mark.parametrize("argv", [
    ["stroke", "--mass", "2 parsec"],
    ["stroke", "--z-max", "banana"],
    ["pitch", "--frequency", "70 m"],
    ["tune", "--target-amplitude", "60 kg"],
    ["tune"],
    ["stroke", "--mass", "-2mg"],
])
def test_bad_input_exits_2_with_one_line(capsys, argv):
    code, out, err = _run(capsys, argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1


def test_stroke_as_built_reduced_beside_eq1(capsys):
    # `flexure stroke --model reduced` (issue 12, item 6): the pivot as built beside the
    # ideal hinge.  Its eq. 1 amplitude comes from a separate analysis of the same pivot
    # (4 elements per beam, the natural frequency with its inertia) and must match the
    # command's own eq. 1 steady state (8 elements per beam) within the beam network's
    # mesh difference (< 1e-3); the reduced model's stroke is below eq. 1's on the paper's
    # pivot (its compliance takes part of the drive: +2.2 % by the frame model,
    # bench/RESULTS.md), by less than 10 %.
    code, out, err = _run(capsys, ["stroke", "--pivot-preset", "bhushan-tomlin", "--model",
                                   "reduced", "--json"])
    assert code == 0, err
    data = json.loads(out)
    ab = data["as_built"]
    assert ab["model"] == "reduced" and ab["mounting"] == "drive-normal"
    assert ab["ideal_pivot_stroke_amplitude_deg"] == pytest.approx(
        data["steady_state"]["amplitude_deg"], rel=1e-3)
    assert 0 < ab["ideal_pivot_amplitude_error_pct"] < 10
    assert ab["stroke_amplitude_deg"] == pytest.approx(
        ab["ideal_pivot_stroke_amplitude_deg"] / (1 + ab["ideal_pivot_amplitude_error_pct"]
                                                  / 100), rel=1e-12)
    assert ab["peak_wander_m"] > 0
