"""Agreement of the beam, plate and solid models on the presets.

Measured (E = 193 GPa, nu = 0.3; plate h = 25 um, solid TetP2 h = 50 um, 2 layers,
one of the two mirror branches solved):

* bhushan-tomlin linear k_t: plate 1.859e-5 (h = 12.5 um: 1.857e-5), solid 1.863e-5
  (h = 25 um: 1.860e-5) N m/rad: plate and solid agree to 0.2 %.  The beam network
  first gave 2.013e-5 (8 % stiffer) while it took the blocks where beams and
  connectors overlap as rigid: 1/k_plate - 1/k_beam was the same 4125 rad/(N m) at
  beam lengths 1, 2 and 4 mm, about one gap-length of connector torsion per
  connector.  With the connectors flexible from beam centre line to beam centre line
  (flexure/design/_layout.py) the beam network gives 1.867e-5, within 0.5 % of both.
"""

from __future__ import annotations

import math

import pytest

import flexure
from flexure.design._presets import bending_leaf
from flexure.models._options import PlateModelOptions, SolidModelOptions

LIN = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=2)
NL60 = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=12,
                               max_rotation=math.radians(60.0))


@pytest.fixture(scope="module")
def preset_linear() -> dict[str, float]:
    d = flexure.bhushan_tomlin()
    k = {
        "beam": flexure.analyze(d, options=LIN).stiffness_linear,
        "plate": flexure.analyze(d, PlateModelOptions(mesh_size=25e-6), LIN).stiffness_linear,
        "solid": flexure.analyze(d, SolidModelOptions(mesh_size=50e-6, nonlinear=False),
                                 LIN).stiffness_linear,
    }
    print("bhushan-tomlin k_t [N m/rad]: "
          + ", ".join(f"{m} {v:.5e}" for m, v in k.items()))
    return k


def test_preset_plate_and_solid_agree(preset_linear: dict[str, float]) -> None:
    assert preset_linear["plate"] == pytest.approx(preset_linear["solid"], rel=0.03)
    assert preset_linear["plate"] == pytest.approx(preset_linear["solid"], rel=0.005)


def test_preset_beam_agrees_with_continuum(preset_linear: dict[str, float]) -> None:
    assert preset_linear["beam"] == pytest.approx(preset_linear["solid"], rel=0.03)
    assert preset_linear["beam"] == pytest.approx(preset_linear["plate"], rel=0.03)


def test_bending_leaf_nonlinear_60deg_solid_vs_beam() -> None:
    # measured: solid (h = 50 um, 2 layers) 3.0424e-4, beam 3.0773e-4 N m (-1.1 %);
    # 12 increments of 5 deg since the cylindrical predictor (was 173 increments, ~90 s).
    d = bending_leaf()
    a = flexure.analyze(d, SolidModelOptions(mesh_size=50e-6), NL60)
    b = flexure.analyze(d, options=NL60)
    print(f"bending leaf T(60 deg): solid {a.torque_at_max:.5e}, beam {b.torque_at_max:.5e}")
    assert a.torque_at_max == pytest.approx(b.torque_at_max, rel=0.03)


@pytest.mark.slow  # ~90 s; the nonlinear solid's code is covered by the bending leaf's test above
def test_preset_nonlinear_60deg_solid_vs_beam() -> None:
    # Torque at 60 deg and the nonlinear shape T(60 deg) / (k_lin 60 deg), to 3 %
    # (issue 4).  Measured: solid 1.95092e-5, beam 1.95541e-5 N m (-0.23 %), ~45 s.
    d = flexure.bhushan_tomlin()
    a = flexure.analyze(d, SolidModelOptions(mesh_size=50e-6), NL60)
    b = flexure.analyze(d, options=NL60)
    print(f"bhushan-tomlin T(60 deg): solid {a.torque_at_max:.5e}, beam {b.torque_at_max:.5e}")
    assert a.torque_at_max == pytest.approx(b.torque_at_max, rel=0.03)
    sa = a.stiffness_secant / a.stiffness_linear
    sb = b.stiffness_secant / b.stiffness_linear
    assert sa == pytest.approx(sb, rel=0.03)


def test_compare_models_example_runs(tmp_path: object) -> None:
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "compare_models.py"
    spec = importlib.util.spec_from_file_location("compare_models", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = Path(str(tmp_path))
    res = mod.main("bending-leaf", plate_mesh=50e-6, solid_mesh=50e-6, out_dir=out)
    assert set(res) == {"beam", "plate", "solid"}
    assert (out / "bending-leaf-solid.vtu").exists()
    ks = [a.stiffness_linear for a in res.values()]
    assert max(ks) / min(ks) < 1.03
