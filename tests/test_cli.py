"""The command line: exit codes, one-line errors, files written (or not)."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import ezdxf
import numpy as np
import pytest

import flexure
from flexure.cli import main


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_init_show_round_trip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "my.toml"
    code, out, _ = run(["init", str(f)], capsys)
    assert code == 0 and f.exists()
    assert flexure.load_design(f) == flexure.bhushan_tomlin()
    code, _, err = run(["init", str(f)], capsys)  # refuses to overwrite
    assert code == 2 and "exists" in err and len(err.strip().splitlines()) == 1
    code, out, _ = run(["show", str(f), "--json"], capsys)
    data = json.loads(out)
    assert code == 0 and data["derived"]["n_beams_total"] == 16  # 2 branches x 8 beams
    assert data["design"] == flexure.design_to_dict(flexure.bhushan_tomlin())
    assert data["material"]["E_Pa"] == flexure.steel_301().youngs_modulus
    # footprint of 2 x 8 beams + pads (layout in flexure/design/_layout.py): 5.2 mm x 1.2 mm
    assert data["derived"]["footprint_m"] == pytest.approx([5.2e-3, 1.2e-3], rel=1e-9)


def test_show_text(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["show", "--preset", "torsion-bar"], capsys)
    assert code == 0 and "leaf pivot" in out and "fatigue" in out


@pytest.mark.parametrize("args, needle", [
    (["show", "--preset", "nope"], "not a known preset"),
    (["show", "--bogus"], "unrecognized arguments"),
    (["export", "--preset", "bhushan-tomlin", "--out", "{tmp}/o", "--kerf", "5 s"], "--kerf"),
    (["report", "--angle", "60 kg", "--out", "{tmp}/r"], "--angle"),
    (["report", "--temper", "extra-hard", "--out", "{tmp}/r"], "temper"),
    (["show", "{tmp}/missing.toml"], "No such file"),
])
def test_user_errors_exit_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                          args: list[str], needle: str) -> None:
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    code, _, err = run(args, capsys)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err
    assert "Traceback" not in err
    assert not (tmp_path / "o").exists() and not (tmp_path / "r").exists()


def test_bad_design_file_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bad.toml"
    f.write_text('[pivot]\ntype = "serpentine"\ngap = "0.01 mm"\n')
    out = tmp_path / "out"
    code, _, err = run(["export", str(f), "--out", str(out)], capsys)
    assert code == 2 and "gap" in err
    assert not out.exists()


def test_unwritable_output_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, _, err = run(["export", "--out", str(blocker / "sub"), "--dxf"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_export_dxf_only(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, _ = run(["export", "--preset", "bhushan-tomlin", "--out", str(tmp_path), "--dxf"],
                       capsys)
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pivot.dxf"]
    doc = ezdxf.readfile(tmp_path / "pivot.dxf")
    assert doc.header["$INSUNITS"] == 4
    assert all(e.dxf.layer == "CUT" and e.closed for e in doc.modelspace())


def test_solver_failure_exits_1(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                capsys: pytest.CaptureFixture[str]) -> None:
    def fail(*args: object, **kwargs: object) -> None:
        raise flexure.ConvergenceError("Newton stalled at 41 deg", last_converged=0.68)

    monkeypatch.setattr(flexure, "report", fail)
    code, _, err = run(["report", "--out", str(tmp_path / "r")], capsys)
    assert code == 1 and "did not converge" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_an_interrupt_inside_a_compiled_call_exits_130(monkeypatch: pytest.MonkeyPatch,
                                                       tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    # Ctrl-C raised inside a callback of a Numba call reaches Python as SystemError
    # ("returned a result with an exception set"), the KeyboardInterrupt its cause: the
    # same exit as any Ctrl-C (130, one line, no folder); another SystemError propagates.
    def interrupted(*args: object, **kwargs: object) -> None:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError("CPUDispatcher(<function f>) returned a result with an "
                              "exception set") from exc

    monkeypatch.setattr(flexure, "report", interrupted)
    code, _, err = run(["report", "--out", str(tmp_path / "r")], capsys)
    assert code == 130 and err.strip() == "flexure: error: interrupted"
    assert not (tmp_path / "r").exists()

    def broken(*args: object, **kwargs: object) -> None:
        raise SystemError("something else")

    monkeypatch.setattr(flexure, "report", broken)
    with pytest.raises(SystemError, match="something else"):
        run(["report", "--out", str(tmp_path / "r")], capsys)


def _without_versions(report_json: bytes) -> bytes:
    """The report's bytes with the "versions" block (the last key) cut off."""
    cut = report_json.rindex(b'"versions"')
    return report_json[:cut]


def test_report_json_and_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Written under a umask of 027, every file must get the mode a file created by the
    # user gets (0o666 & ~umask = 0o640), not mkstemp's 0o600 or a fixed 0o644.
    mask = os.umask(0o027)
    try:
        code, out, _ = run(["report", "--out", str(tmp_path / "a"), "--json",
                            "--no-operating-loads"], capsys)
    finally:
        os.umask(mask)
    assert code == 0
    data = json.loads(out)
    assert data["model"] == "beam" and data["max_rotation_deg"] == pytest.approx(60)
    files = {p.name: p for p in (tmp_path / "a").iterdir()}
    assert {"report.json", "report.md", "pivot.dxf", "pivot.svg", "torque_angle.png",
            "stress_angle.png", "von_mises.png", "stroke.png"} <= set(files)
    assert {n: oct(stat.S_IMODE(p.stat().st_mode)) for n, p in files.items()} == {
        n: oct(0o640) for n in files}
    assert json.loads((tmp_path / "a" / "report.json").read_text()) == data
    # The same input gives the same report.json, byte for byte apart from the versions
    # block, in two processes with different hash seeds (ARPACK's start vector, set
    # iteration order, ... must not leak into the result).  Both get the same BLAS
    # thread settings: the thread count moves the last digit of a sparse Cholesky
    # solve (the plate's k_t: 1.8571008938344763e-05 on 1 thread, ...767e-05 on 2), and
    # a library run earlier in this process (dask) may have set them in os.environ.
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    for seed, folder in (("1", "b"), ("12345", "c")):
        done = subprocess.run([sys.executable, "-m", "flexure", "report", "--out",
                               str(tmp_path / folder)], capture_output=True, text=True,
                              timeout=600, env={**env, "PYTHONHASHSEED": seed,
                                                "MPLBACKEND": "Agg"})
        assert done.returncode == 0, done.stderr
    first, second = ((tmp_path / d / "report.json").read_bytes() for d in ("b", "c"))
    assert _without_versions(first) == _without_versions(second)


def test_subprocess_entry_points(tmp_path: Path) -> None:
    # The installed console script, `python -m flexure` and `python -m flexure.cli` behave
    # alike: each ends through cli.run (exit status kept, the streams flushed before the
    # interpreter's teardown is skipped: the JSON arrives whole).
    for cmd in (["flexure"], [sys.executable, "-m", "flexure"],
                [sys.executable, "-m", "flexure.cli"]):
        ok = subprocess.run([*cmd, "show", "--preset", "bending-leaf", "--json"],
                            capture_output=True, text=True, timeout=120)
        assert ok.returncode == 0, ok.stderr
        assert json.loads(ok.stdout)["derived"]["n_beams_total"] == 1
        bad = subprocess.run([*cmd, "show", "--preset", "nope"], capture_output=True, text=True,
                             timeout=120)
        assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


def test_stroke_with_an_analysed_pivot(capsys: pytest.CaptureFixture[str]) -> None:
    # The paper's pivot as the nonlinear spring of eq. (1): its k_t is 7 % below the
    # paper's 20 uN*m/rad and the stroke amplitude ~ k at resonance (b from eq. 2 ~ 1/w),
    # so the stroke lands 3-5 deg below the paper's +-60 deg.
    code, out, _ = run(["stroke", "--pivot-preset", "bhushan-tomlin", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    amp = _find(data, "amplitude_deg")
    assert 54.0 < amp < 58.5
    code, _, err = run(["stroke", "--pivot-preset", "nope"], capsys)
    assert code == 2 and "not a known preset" in err


def _find(data: object, key: str) -> float:
    if isinstance(data, dict):
        if key in data:
            return float(data[key])
        for v in data.values():
            try:
                return _find(v, key)
            except KeyError:
                continue
    raise KeyError(key)


def test_report_tolerance_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["report", "--out", str(tmp_path), "--json", "--tolerance",
                        "thickness=2um", "--no-operating-loads"], capsys)
    assert code == 0
    tol = json.loads(out)["tolerance"]
    # k ~ t^3: sigma_k / k = 3 sigma_t / t (to first order), 3 * 2 / 38 = 15.8 %.
    assert tol["stiffness_std_Nm_per_rad"] / tol["stiffness_Nm_per_rad"] == pytest.approx(
        3 * 2 / 38, rel=0.05)
    code, _, err = run(["report", "--out", str(tmp_path / "x"), "--tolerance", "kerf"], capsys)
    assert code == 2 and "NAME=VALUE" in err


def test_fillet_mesh_options(capsys: pytest.CaptureFixture[str]) -> None:
    import argparse

    from flexure.cli._cmd_analysis import _model_options

    def ns(**kw: object) -> argparse.Namespace:
        base = {"model": "plate", "mesh_size": None, "fillet_mesh_size": None,
                "solid_nonlinear": False, "elements_per_beam": 8, "max_dof": None,
                "layers": None, "layer_grading": None, "stress_study": False}
        return argparse.Namespace(**{**base, **kw})

    assert _model_options(ns()) == flexure.PlateModelOptions()
    assert _model_options(ns(fillet_mesh_size="2.5 um")).fillet_mesh_size == pytest.approx(2.5e-6)
    assert _model_options(ns(fillet_mesh_size="none")).refine_fillets is False
    solid = _model_options(ns(model="solid"))
    assert isinstance(solid, flexure.SolidModelOptions) and solid.refine_fillets is False
    refined = _model_options(ns(model="solid", fillet_mesh_size="5um"))
    assert refined.refine_fillets is True and refined.fillet_mesh_size == pytest.approx(5e-6)
    graded = _model_options(ns(model="solid", layers=6, layer_grading=3.0))
    assert (graded.layers, graded.layer_grading) == (6, 3.0)
    assert (solid.layers, solid.layer_grading) == (2, 1.0)  # the library's defaults
    rc = main(["report", "--model", "plate", "--fillet-mesh-size", "5 kg"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "--fillet-mesh-size" in err[0]


def test_export_writes_the_graded_solid_mesh(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    # The 3D mesh of `flexure export --layers 5 --layer-grading 4` has its nodes on the
    # graded levels (closed form in tests/geometry/test_layers.py) and its fillets
    # refined: smaller elements than the uniform mesh's.
    import meshio

    from flexure import geometry

    base = ["export", "--preset", "bending-leaf", "--mesh", "--layers", "5",
            "--layer-grading", "4", "--mesh-size", "50um"]
    code, _, err = run([*base, "--out", str(tmp_path / "g"), "--fillet-mesh-size", "5um"],
                       capsys)
    assert code == 0, err
    m = meshio.read(tmp_path / "g" / "pivot-3d.vtu")
    d = flexure.preset("bending-leaf")
    levels = geometry.layer_levels(d.thickness, 5, 4.0)
    np.testing.assert_allclose(np.unique(m.points[:, 2]), levels, rtol=0,
                               atol=1e-9 * d.thickness)
    code, _, err = run([*base, "--out", str(tmp_path / "u")], capsys)
    assert code == 0, err
    tri_g = meshio.read(tmp_path / "g" / "pivot-2d.vtu").cells[0].data
    tri_u = meshio.read(tmp_path / "u" / "pivot-2d.vtu").cells[0].data
    assert len(tri_g) > len(tri_u)
