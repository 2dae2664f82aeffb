"""Sweeps: same numbers as single analyses, resume from the cache, invalid points, sampling, files.

Cheap settings throughout (no pure-torque path, no modes; ~0.2 s per point);
the leaf presets are used where the design family does not matter.
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

import flexure
from flexure import fem
from flexure.studies.sweeps._space import make_points, normalize_variations
from flexure.studies.sweeps._sweep import SWEEP_OPTIONS, sweep

CHEAP = flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=6)


def test_parallel_sweep_matches_single_analyses() -> None:
    base = flexure.bhushan_tomlin()
    lengths, beams = [0.8e-3, 1.0e-3, 1.2e-3], [4, 8]
    result = sweep(base, {"beam_length": lengths, "n_beams": beams}, options=CHEAP,
                   geometry="layout", jobs=2)
    assert len(result.rows) == 6 and result.n_computed == 6
    # Grid order: last field fastest, whatever order the workers finished in.
    expected = [(L, n) for L in lengths for n in beams]
    assert [(r.values["beam_length"], r.values["n_beams"]) for r in result.rows] == expected
    for row, (L, n) in zip(result.rows, expected, strict=True):
        assert row.ok, row.error
        a = flexure.analyze(flexure.SerpentinePivot(beam_length=L, n_beams=n), options=CHEAP)
        # Same code and inputs in the worker processes: equal to round-off in the
        # sparse solves (1e-12 relative leaves room for a different BLAS thread count).
        for got, want in ((row.stiffness_linear, a.stiffness_linear),
                          (row.stiffness_secant, a.stiffness_secant),
                          (row.torque_at_max, a.torque_at_max),
                          (row.peak_von_mises, a.peak_von_mises),
                          (row.fatigue_safety_factor, a.fatigue_safety_factor)):
            assert got == pytest.approx(want, rel=1e-12)
    # The paper's point: k_t ~ 20 uN*m/rad, below 0.8 GPa (paper, Table 1).
    paper = result.rows[3]
    # Within 3 % of the converged plate/solid k_t (tests/flexure/test_cross_model.py).
    assert paper.stiffness_linear == pytest.approx(18.59e-6, rel=0.03)
    assert paper.peak_von_mises < 0.8e9
    # Layout mass and footprint vs the exact outline: no fillets, area within 0.2 %.
    summary = flexure.summarize(base)
    assert paper.mass == pytest.approx(summary.mass, rel=2e-3)
    assert (paper.footprint_width, paper.footprint_height) == pytest.approx(
        tuple(summary.footprint), rel=1e-12)


def test_interrupted_sweep_resumes_without_recomputing(tmp_path) -> None:
    base = flexure.preset("bending-leaf")
    variations = {"length": [0.8e-3, 1.0e-3, 1.2e-3, 1.4e-3]}
    seen: list[int] = []

    def stop_after_two(stage: str, done: int, total: int | None) -> None:
        seen.append(done)
        if done == 2:
            raise KeyboardInterrupt  # what Ctrl-C does half-way through

    with pytest.raises(KeyboardInterrupt):
        sweep(base, variations, options=CHEAP, cache_dir=tmp_path, progress=stop_after_two)
    assert len(list(tmp_path.glob("*.json"))) == 2
    resumed = sweep(base, variations, options=CHEAP, cache_dir=tmp_path)
    assert (resumed.n_cached, resumed.n_computed) == (2, 2)
    again = sweep(base, variations, options=CHEAP, cache_dir=tmp_path)
    assert (again.n_cached, again.n_computed) == (4, 0)
    fresh = sweep(base, variations, options=CHEAP)
    assert resumed.rows == fresh.rows == again.rows
    # Other options are other points: the key includes the settings.
    other = sweep(base, variations, options=CHEAP.__class__(drift=False, n_modes=0, n_steps=4),
                  cache_dir=tmp_path)
    assert other.n_cached == 0


def test_invalid_and_unconverged_points_are_recorded() -> None:
    base = flexure.bhushan_tomlin()
    result = sweep(base, {"beam_width": [0.01e-3, 0.1e-3], "hole_diameter": [0.3e-3, 0.7e-3]},
                   options=CHEAP, geometry="layout")
    status = [r.status for r in result.rows]
    assert status == ["invalid", "invalid", "ok", "invalid"]
    assert "beam_width" in result.rows[0].error and "minimum feature" in result.rows[0].error
    assert "hole_diameter" in result.rows[3].error
    assert result.rows[0].stiffness_linear is None and result.rows[2].stiffness_linear > 0
    # A Newton solver allowed 2 iterations and no step cutting cannot reach 60 deg.
    strict = flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=6,
                                     newton=fem.FrameNewtonOptions(max_iterations=2,
                                                                   min_step=0.5))
    failed = sweep(flexure.preset("bending-leaf"), {"length": [1e-3]}, options=strict)
    assert failed.rows[0].status == "not_converged"
    assert failed.rows[0].error.startswith("analysis:")
    assert failed.rows[0].mass is not None  # the geometry stage had finished


def test_unknown_field_and_bad_specs_raise() -> None:
    base = flexure.bhushan_tomlin()
    with pytest.raises(flexure.DesignError, match=r"'beam_lenght'.*allowed: beam_length"):
        sweep(base, {"beam_lenght": [1e-3]})
    with pytest.raises(flexure.DesignError, match="low, high"):
        normalize_variations(base, {"beam_length": [1e-3, 1.1e-3, 1.2e-3]}, "lhs")
    with pytest.raises(flexure.DesignError, match="n_samples"):
        sweep(base, {"beam_length": [1e-3, 2e-3]}, sample="lhs")
    with pytest.raises(flexure.DesignError, match="integer"):
        normalize_variations(base, {"n_beams": [4.5]}, "grid")
    with pytest.raises(flexure.DesignError, match="temper"):
        normalize_variations(base, {"temper": ["spring"]}, "grid")


def test_grid_and_latin_hypercube_samples() -> None:
    base = flexure.bhushan_tomlin()
    grid = make_points(base, normalize_variations(
        base, {"beam_length": [1e-3, 2e-3, 3e-3], "n_beams": [4, 8],
               "orientation": ["across", "along"]}, "grid"), "grid", None, 0)
    assert len(grid) == 12 and grid[1] == {"beam_length": 1e-3, "n_beams": 4,
                                           "orientation": "along"}
    spec = normalize_variations(base, {"beam_length": [0.6e-3, 1.4e-3], "n_beams": [4, 12],
                                       "temper": ["full-hard", "3/4-hard"]}, "lhs")
    pts = make_points(base, spec, "lhs", 20, seed=3)
    assert len(pts) == 20
    lengths = np.array([p["beam_length"] for p in pts])
    assert np.all((lengths >= 0.6e-3) & (lengths <= 1.4e-3))
    # Latin hypercube: exactly one sample in each of the 20 equal strata.
    strata = np.floor((lengths - 0.6e-3) / 0.8e-3 * 20).astype(int)
    assert sorted(strata) == list(range(20))
    assert all(isinstance(p["n_beams"], int) and 4 <= p["n_beams"] <= 12 for p in pts)
    assert {p["temper"] for p in pts} == {"full-hard", "3/4-hard"}
    assert pts == make_points(base, spec, "lhs", 20, seed=3)  # reproducible
    assert pts != make_points(base, spec, "lhs", 20, seed=4)
    rnd = make_points(base, spec, "random", 7, seed=0)
    assert len(rnd) == 7 and all(0.6e-3 <= p["beam_length"] <= 1.4e-3 for p in rnd)


def test_csv_json_and_plot_files(tmp_path) -> None:
    base = flexure.preset("torsion-bar")
    result = sweep(base, {"length": [2e-3, 3e-3], "temper": ["full-hard", "annealed"]},
                   options=CHEAP, geometry="layout")
    csv_path = result.to_csv(tmp_path / "out" / "sweep.csv")
    with csv_path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    header = list(rows[0])
    for name in ("length_m", "temper", "stiffness_linear_Nm_per_rad", "peak_von_mises_beam_Pa",
                 "torque_at_max_Nm", "mass_kg", "footprint_width_m", "status", "error"):
        assert name in header
    assert len(rows) == 4 and float(rows[2]["length_m"]) == 3e-3
    # Full precision in the file: the float read back is the float computed.
    assert float(rows[0]["stiffness_linear_Nm_per_rad"]) == result.rows[0].stiffness_linear
    # Annealed 301 has no fatigue data: the column is empty, not invented.
    assert rows[1]["temper"] == "annealed" and rows[1]["fatigue_safety_factor_beam"] == ""
    # Torsion bar k_t = G J / L within the beam model's Saint-Venant J (0.5 %).
    from flexure.design._summary import rectangle_torsion_constant

    m = base.material
    kt = m.shear_modulus * rectangle_torsion_constant(base.width, base.thickness) / 2e-3
    assert result.rows[0].stiffness_linear == pytest.approx(kt, rel=5e-3)
    data = json.loads(result.to_json(tmp_path / "sweep.json").read_text())
    assert data["n_points"] == 4 and data["columns"] == list(result.columns)
    assert data["rows"][0]["design"]["pivot"]["length"] == "2 mm"
    png = result.plot(tmp_path / "sweep.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*.tmp"))  # atomic writes leave no temporaries


def test_dask_scheduler_gives_the_same_rows() -> None:
    distributed = pytest.importorskip(
        "dask.distributed", reason="dask[distributed] not installed (extra 'distributed')")
    base = flexure.preset("bending-leaf")
    variations = {"length": [0.9e-3, 1.1e-3]}
    local = sweep(base, variations, options=CHEAP, geometry="layout")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = sweep(base, variations, options=CHEAP, geometry="layout",
                       scheduler=cluster.scheduler_address)
    assert remote.rows == local.rows


def test_resonance_columns() -> None:
    res = flexure.ResonanceOptions(target_amplitude=None)
    result = sweep(flexure.bhushan_tomlin(), {"n_beams": [8]}, options=SWEEP_OPTIONS,
                   geometry="layout", resonance=res)
    row = result.rows[0]
    assert row.ok, row.error
    # The paper's set-up (2 mg at 2.5 mm, k_t ~ 20 uN*m/rad): about 200 Hz, ~60 deg stroke.
    assert 180 < row.stroke_frequency < 220
    assert math.radians(50) < row.stroke_amplitude < math.radians(70)
    assert row.resonant_mass == pytest.approx(2e-6)
