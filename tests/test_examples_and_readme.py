"""Every example script runs, and the README's snippets work as written."""

from __future__ import annotations

import math
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

import flexure

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


@pytest.mark.parametrize("script", ["design_report.py", "export_cut_files.py"])
def test_example_runs(script: str, tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, str(ROOT / "examples" / script), str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=900, cwd=tmp_path)  # a hang guard
    assert done.returncode == 0, done.stderr
    assert any((tmp_path / "o").iterdir())


def test_fillet_stress_3d_example_runs(tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, str(ROOT / "examples" / "fillet_stress_3d.py"),
                           str(tmp_path / "o"), "--quick"], capture_output=True, text=True,
                          timeout=900, cwd=tmp_path)  # a hang guard
    assert done.returncode == 0, done.stderr
    assert "solid submodel" in done.stdout and "against the 3D submodels" in done.stdout
    assert (tmp_path / "o" / "report.json").exists()


def test_readme_python_snippets_run() -> None:
    blocks = _blocks("python")
    assert blocks
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})


def test_readme_design_file_is_valid() -> None:
    (toml,) = _blocks("toml")
    design = flexure.design_from_dict(tomllib.loads(toml))
    assert design == flexure.bhushan_tomlin()


@pytest.fixture(scope="module")
def tour(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[tuple[str, int, str]]]:
    """The README tour's commands (not the install lines), run in order in a scratch
    folder: the folder and (command, exit status, stderr) of each."""
    folder = tmp_path_factory.mktemp("tour")
    runs = []
    for line in _blocks("console")[2].splitlines():
        command = line.split("#", 1)[0].strip()
        if not command:
            continue
        args = shlex.split(command)
        assert args[0] == "flexure"
        done = subprocess.run([sys.executable, "-m", "flexure", *args[1:]], capture_output=True,
                              text=True, timeout=900, cwd=folder)  # a hang guard
        runs.append((command, done.returncode, done.stderr))
    return folder, runs


@pytest.mark.long  # the README's synthesize line takes minutes
def test_readme_cli_tour_runs(tour: tuple[Path, list[tuple[str, int, str]]]) -> None:
    _, runs = tour
    assert runs
    for command, code, stderr in runs:
        assert code == 0, f"{command}: {stderr}"


@pytest.mark.long
def test_readme_synthesized_design_meets_its_targets(
        tour: tuple[Path, list[tuple[str, int, str]]]) -> None:
    # The design the README's synthesize line writes to cut (20 uN m/rad at +-40 deg under
    # the operating loads of a 0.55 mm actuator amplitude, below full-hard 301's fatigue
    # strength: under the paper's +-60 deg no design gets there) against models that took
    # no part in its search and calibration, with the tolerances of
    # tests/flexure/test_synthesis.py::test_plate_verified_design_after_calibration (the
    # library path of the same synthesis, run with -m slow):
    import json

    from flexure.models._options import SolidModelOptions

    folder, runs = tour
    line = next(c for c, _, _ in runs if c.startswith("flexure synthesize"))
    assert "--stiffness '20uN*m/rad'" in line and "--angle 40deg" in line
    assert "--z-max 0.55mm" in line and "--max-stress" not in line
    target, angle = 20e-6, 40.0
    result = json.loads((folder / "synth" / "synthesis.json").read_text())
    tol = result["target"]["tolerance"]
    limit = result["target"]["allowable_stress_Pa"]
    assert limit == pytest.approx(552e6)  # the default: the fatigue strength (materials-301.md)
    assert result["target"]["transmission"]["z_max_m"] == pytest.approx(0.55e-3)
    best = result["candidates"][result["best"]]
    assert best["accepted"] is True
    design = flexure.load_design(folder / "synth" / "pivot.toml")
    # - the README says which design that is: its figures, as printed (3 digits), are the
    #   design written, within their rounding;
    said = re.search(r"the synthesis meets: (\d+) beams of ([\d.]+) mm x ([\d.]+) um, "
                     r"([\d.]+) x ([\d.]+) mm", " ".join(README.split()))
    assert said, "the README states the tour's design"
    n, length, width, fx, fy = said.groups()
    assert design.n_beams == int(n)
    for stated, actual in ((length, design.beam_length * 1e3),
                           (width, design.beam_width * 1e6),
                           (fx, best["footprint_m"][0] * 1e3),
                           (fy, best["footprint_m"][1] * 1e3)):
        decimals = len(stated.partition(".")[2])
        assert abs(float(stated) - actual) <= 0.51 * 10.0 ** -decimals, (stated, actual)
    # - the linear quadratic-tet solid (h = 50 um, 2 layers), which agrees with the plate
    #   on k_t to 0.5 % on the presets (tests/flexure/test_cross_model.py): the target
    #   within the tolerance plus that model difference, times the nonlinear beam
    #   network's secant / linear ratio the acceptance uses;
    solid = flexure.analyze(design, SolidModelOptions(nonlinear=False, mesh_size=50e-6),
                            flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=2))
    beam = flexure.analyze(design, options=flexure.AnalysisOptions(
        max_rotation=math.radians(angle), drift=False, n_modes=0))
    secant = solid.stiffness_linear * beam.stiffness_secant / beam.stiffness_linear
    assert abs(secant / target - 1) <= tol + 0.005
    # - the report the tour's next line ran, the way synthesize says to check it: every
    #   verdict on the design passes (issue 11): its governing stress band (the larger of
    #   the pure torque and the operating loads) below the limit, yield and fatigue OK
    #   from the band's upper bound, the drift within the default 50 um (the report's k_t
    #   is its beam network's, which cannot see the junctions' compliance and has read
    #   earlier tour designs 3-7 % stiff; the independent k_t check is the solid's above);
    check = next(c for c, _, _ in runs if c.startswith("flexure report synth/pivot.toml"))
    assert "--angle 40deg" in check and "--z-max 0.55mm" in check
    rep = json.loads((folder / "synth" / "report" / "report.json").read_text())
    assert rep["peak_von_mises_upper_Pa"] < limit
    assert rep["peak_stress_load_case"] is not None
    assert rep["yield_verdict"] == "below" and rep["fatigue_verdict"] == "below"
    assert rep["stress_operating"], "the operating loads were checked"
    assert rep["axis_drift_m"] is not None and rep["axis_drift_m"] <= 50e-6
    #   and of the paper's claims, each agrees or is not applicable to a +-40 deg design
    #   in its own transmission (the torque at 60 deg, the paper's +-60 deg stroke);
    verdicts = {r["claim"]: r["verdict"] for r in rep["paper_comparison"]}
    assert all(v.startswith(("agrees", "not applicable")) for v in verdicts.values()), verdicts
    assert verdicts["stresses below 0.8 GPa"].startswith("agrees")
    #   its k_t claim judged by the plate's k_t where the beam network reads the design
    #   more than 2 % off it (STIFFNESS_MODEL_GAP), else by the network's, and either
    #   sides with the solid above within their 0.5 % on the presets plus the plate's r/4
    #   mesh against the solid's uniform 50 um (1 % in all);
    from flexure.reporting._report import STIFFNESS_MODEL_GAP

    (k_row,) = [r for r in rep["paper_comparison"] if r["claim"].startswith("k_t")]
    gap = abs(rep["fillet_check"]["stiffness_change_from_beam"])
    assert ("the plate's k_t" in k_row["verdict"]) == (gap > STIFFNESS_MODEL_GAP)
    assert k_row["computed"] == pytest.approx(secant * 1e6, rel=0.01)
    # - the reason for the plate: the beam network, blind to the fillets, reads the peak
    #   stress far lower than the fillet study (0.45 vs 0.80 GPa on the paper's pivot).
    assert beam.peak_von_mises < rep["peak_von_mises_Pa"] / 1.2


def test_readme_test_command_is_the_ci_command() -> None:
    ci = (ROOT / ".ci" / "run").read_text()
    install_and_test = _blocks("console")[1].strip()
    test_command = install_and_test.split("&&")[-1].strip()
    assert test_command in ci
