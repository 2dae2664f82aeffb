"""``flexure sweep`` / ``flexure synthesize``: files, exit codes (0, 1, 2), the examples."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from flexure import fem
from flexure.cli import main
from flexure.cli._cmd_sweep import parse_vary
from flexure.cli._progress import PROGRESS_LINE

ROOT = Path(__file__).resolve().parents[1]


def test_sweep_writes_files_and_json(tmp_path, capsys) -> None:
    out = tmp_path / "out"
    rc = main(["sweep", "--preset", "bending-leaf", "--vary", "length=1mm:2mm:2",
               "--vary", "temper=full-hard", "--steps", "6", "--geometry", "layout",
               "--out", str(out), "--json"])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    assert [r["length_m"] for r in data["rows"]] == [1e-3, 2e-3]
    # Bending leaf k_t = E w t^3 / (12 L) scales as 1 / L (exact for the beam model).
    k1, k2 = (r["stiffness_linear_Nm_per_rad"] for r in data["rows"])
    assert k1 / k2 == pytest.approx(2.0, rel=1e-3)
    with (out / "sweep.csv").open(newline="") as fh:
        assert len(list(csv.DictReader(fh))) == 2
    assert (out / "sweep.png").stat().st_size > 0 and (out / "sweep.json").exists()


def test_sweep_table(capsys) -> None:
    rc = main(["sweep", "--preset", "torsion-bar", "--vary", "width=0.08mm,0.1mm",
               "--steps", "6", "--geometry", "layout"])
    out = capsys.readouterr().out
    assert rc == 0 and "width (mm)" in out and "2 points, 2 analysed" in out


@pytest.mark.parametrize(("argv", "message"), [
    (["sweep", "--vary", "beam_lenght=1mm,2mm"], "allowed: beam_length"),
    (["sweep", "--vary", "beam_length=1kg"], "not a length"),
    (["sweep", "--vary", "beam_length=1mm:2mm"], "a:b:n"),
    (["sweep", "--vary", "n_beams=4.5"], "not an integer"),
    (["sweep", "--sample", "lhs", "--vary", "beam_length=1mm:2mm"], "n_samples"),
    (["sweep", "--vary", "beam_width=0.01mm"], "minimum feature"),  # every point invalid
    (["synthesize", "--stiffness", "20uN"], "rotational stiffness"),
    (["synthesize", "--stiffness", "20uN*m/rad", "--families", "zigzag"], "zigzag"),
    (["synthesize", "--stiffness", "20uN*m/rad", "--footprint", "6mm"], "WIDTH,HEIGHT"),
])
def test_user_errors_exit_2(argv, message, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_unconverged_sweep_exits_1(monkeypatch, capsys) -> None:
    def no_convergence(*args, **kwargs):
        raise fem.ConvergenceError("test: forced")

    monkeypatch.setattr("flexure.studies.sweeps._point.analyze", no_convergence)
    rc = main(["sweep", "--preset", "torsion-bar", "--vary", "length=2mm", "--geometry",
               "layout"])
    assert rc == 1
    assert "not_converged" in capsys.readouterr().out


def test_synthesize_writes_dxf_and_design(tmp_path, capsys) -> None:
    out = tmp_path / "syn"
    rc = main(["synthesize", "--stiffness", "20uN*m/rad", "--max-stress", "0.8GPa",
               "--families", "leaf-along", "--verify", "none", "--out", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "leaf-along" in text and "pivot.dxf" in text
    assert (out / "pivot.dxf").stat().st_size > 0
    import flexure

    design = flexure.load_design(out / "pivot.toml")
    assert isinstance(design, flexure.LeafPivot) and design.orientation == "along"
    data = json.loads((out / "synthesis.json").read_text())
    assert data["candidates"][0]["feasible"]


def test_synthesize_without_solution_exits_1(capsys) -> None:
    rc = main(["synthesize", "--stiffness", "20uN*m/rad", "--safety", "1.5",
               "--families", "leaf-along", "--footprint", "0.5mm,0.5mm"])
    assert rc == 1 and "no design" in capsys.readouterr().err


def test_synthesize_failed_verification_exits_1_without_cut_files(tmp_path, capsys) -> None:
    # No plate calibration: the beam-model optimum fails its plate verification
    # (see tests/flexure/test_synthesis.py), so nothing is offered to cut, but the
    # record of the search is written.
    out = tmp_path / "syn"
    rc = main(["synthesize", "--stiffness", "20uN*m/rad", "--angle", "40deg", "--z-max", "0.55mm",
               "--families", "serpentine", "--max-beams", "8", "--candidates", "1",
               "--n-best", "1", "--calibrate", "0", "--out", str(out)])
    captured = capsys.readouterr()
    assert rc == 1
    err = [line for line in captured.err.strip().splitlines() if not PROGRESS_LINE.match(line)]
    assert len(err) == 1 and "in the verification" in err[0]
    assert "fails its verification" in captured.out
    assert not (out / "pivot.dxf").exists() and not (out / "pivot.toml").exists()
    data = json.loads((out / "synthesis.json").read_text())
    assert data["best"] is None and data["candidates"][0]["accepted"] is False


def test_synthesize_template_and_fillets_are_parsed(tmp_path, monkeypatch) -> None:
    import flexure

    seen = {}

    def fake(*args, **kwargs):
        seen.update(kwargs)
        raise flexure.DesignError("stop here", field="target")

    monkeypatch.setattr("flexure.cli._cmd_sweep.synthesize", fake)
    template = flexure.save_design(flexure.SerpentinePivot(gap=0.15e-3), tmp_path / "t.toml")
    rc = main(["synthesize", "--stiffness", "20uN*m/rad", "--template", str(template),
               "--fillets", "20um,35um", "--calibrate", "1"])
    assert rc == 2
    assert seen["fillet_radii"] == (pytest.approx(20e-6), pytest.approx(35e-6))
    assert {k for k in seen["templates"]} == {"serpentine", "serpentine-along"}
    assert seen["templates"]["serpentine"].gap == pytest.approx(0.15e-3)
    assert seen["calibration"].combinations == 1
    # the paper's transmission unless told: report's options, the same defaults
    paper = flexure.ResonanceOptions()
    t = seen["transmission"]
    assert (t.z_max, t.resonant_mass, t.arm, t.wing_arm, t.drive_frequency) == (
        pytest.approx(paper.z_max), pytest.approx(paper.resonant_mass),
        pytest.approx(paper.arm), pytest.approx(paper.wing_arm), None)
    rc = main(["synthesize", "--stiffness", "20uN*m/rad", "--z-max", "0.55mm", "--mass", "3mg",
               "--arm", "2mm", "--wing-arm", "5mm", "--drive-frequency", "150Hz"])
    t = seen["transmission"]
    assert rc == 2 and (t.z_max, t.resonant_mass, t.arm, t.wing_arm, t.drive_frequency) == (
        pytest.approx(0.55e-3), pytest.approx(3e-6), pytest.approx(2e-3),
        pytest.approx(5e-3), pytest.approx(150.0))
    assert main(["synthesize", "--stiffness", "20uN*m/rad", "--fillets", "20"]) == 2


def test_report_command_of_a_synthesis_carries_its_transmission() -> None:
    # The line synthesize prints for the report's own check repeats the angle and the
    # transmission options given (and none left at the paper's defaults).
    import argparse

    from flexure.cli._cmd_sweep import _report_flags

    args = argparse.Namespace(angle="40deg", mass="2mg", arm="2.5mm", z_max="0.55mm",
                              wing_arm="4.4mm", drive_frequency=None, fillet_model="plate")
    assert _report_flags(args) == ["--angle", "40deg", "--z-max", "0.55mm"]
    args.drive_frequency = "150 Hz"
    assert _report_flags(args)[-2:] == ["--drive-frequency", "'150 Hz'"]
    # the 3D acceptance is the report's --fillet-model solid
    args.fillet_model = "solid"
    assert _report_flags(args)[2:4] == ["--fillet-model", "solid"]
    # After a design accepted on the plate's estimate, the 3D check of it is offered too.
    from flexure.cli._cmd_sweep import _report_commands

    args.fillet_model, args.drive_frequency, args.out = "plate", None, "my designs"
    own, solid = _report_commands(args)
    assert own == ("the report's own check: flexure report 'my designs/pivot.toml' "
                   "--angle 40deg --z-max 0.55mm")
    assert solid.endswith("flexure report 'my designs/pivot.toml' --angle 40deg --z-max "
                          "0.55mm --fillet-model solid")
    args.fillet_model = "solid"
    assert len(_report_commands(args)) == 1


def test_synthesize_rejects_a_sharp_corner_fillet(capsys) -> None:
    # --fillets 0um used to be "verified" against the stress at a sharp corner: now one
    # line naming the option, exit 2, before any analysis
    assert main(["synthesize", "--stiffness", "20uN*m/rad", "--fillets", "20um,0um"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("flexure: error: --fillets: fillet_radii = 0 um is below")
    assert "\n" not in err


def test_parse_vary_forms() -> None:
    kinds = {"beam_length": "length", "n_beams": "integer", "layout": "choice"}
    assert parse_vary("beam_length=0.6mm:1.4mm:3", kinds, "grid") == (
        "beam_length", [pytest.approx(0.6e-3), pytest.approx(1.0e-3), pytest.approx(1.4e-3)])
    assert parse_vary("n_beams=4:12:3", kinds, "grid") == ("n_beams", [4, 8, 12])
    assert parse_vary("layout=centred,offset", kinds, "grid") == ("layout",
                                                                  ["centred", "offset"])
    assert parse_vary("beam_length=1mm:2mm", kinds, "lhs") == ("beam_length", [1e-3, 2e-3])


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)


def test_subprocess_exit_codes(tmp_path) -> None:
    ok = _run(["-m", "flexure", "sweep", "--preset", "torsion-bar", "--vary", "length=2mm,3mm",
               "--geometry", "layout", "--steps", "6"], ROOT)
    assert ok.returncode == 0, ok.stderr
    bad = _run(["-m", "flexure", "sweep", "--vary", "nope=1"], ROOT)
    assert bad.returncode == 2 and "unknown field 'nope'" in bad.stderr


def test_example_sweep_beam_length(tmp_path) -> None:
    done = _run([str(ROOT / "examples" / "sweep_beam_length.py"), str(tmp_path), "--quick"],
                tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "sweep.csv").exists() and (tmp_path / "sweep.png").exists()
    assert done.stdout.count(" ok") == 4


def test_example_synthesize_pivot(tmp_path) -> None:
    done = _run([str(ROOT / "examples" / "synthesize_pivot.py"), str(tmp_path), "--quick"],
                tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "pivot.dxf").exists() and "best footprint" in done.stdout


def test_ctrl_c_exits_130_with_one_line_and_resumes(tmp_path: Path) -> None:
    # Ctrl-C reaches the whole process group (parent and pool workers): exit 130, one
    # line on stderr (no worker tracebacks), and the cache resumes the sweep.
    import signal
    import time

    out, cache = tmp_path / "o", tmp_path / "cache"
    cmd = [sys.executable, "-m", "flexure", "sweep", "--preset", "bhushan-tomlin", "--vary",
           "beam_length=0.8mm:1.2mm:12", "--jobs", "2", "--cache", str(cache), "--out",
           str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env={**os.environ, "MPLBACKEND": "Agg"})
    def finished() -> list[Path]:  # cache entries, not the dot-named temporary files
        return [p for p in cache.glob("*.json") if not p.name.startswith(".")]

    deadline = time.monotonic() + 120
    while not (cache.is_dir() and finished()):  # points are finishing
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    lines = [line for line in err.strip().splitlines() if not PROGRESS_LINE.match(line)]
    assert lines == ["flexure: error: interrupted"], err
    assert not list(tmp_path.rglob("*.tmp*"))  # nothing half-written
    n_done = len(finished())
    assert 0 < n_done < 12
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=600,
                           env={**os.environ, "MPLBACKEND": "Agg"})
    assert again.returncode == 0, again.stderr
    summary = json.loads((out / "sweep.json").read_text())
    assert summary["n_cached"] >= n_done and len(summary["rows"]) == 12
