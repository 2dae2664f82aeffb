"""Quadratic-tetrahedron solid model of pivots against closed forms and the beam model.

Closed forms as in test_plate_model.py (Saint-Venant J, Timoshenko & Goodier section
109; k_t = E I / L for the leaf crossing the axis).  Mesh sizes were chosen from
measured convergence (TetP2, 2 layers): bending converges fast (bending leaf
h = 50 um: +0.8 % vs E I / L, h = 25 um: +0.75 %), torsion slowly (2 mm bar,
h = 50 / 25 / 12.5 um: +4.2 / +2.4 / +2.2 % with 2 layers, +2.0 / +1.9 % with 3 / 4
layers at 25 um), because the Saint-Venant stress function needs several P2 elements
across the 100 x 38 um section.
"""

from __future__ import annotations

import math
from pathlib import Path

import meshio
import numpy as np
import pytest

import flexure
from flexure.design._presets import bending_leaf, torsion_bar
from flexure.models._continuum import write_fields
from flexure.models._options import SolidModelOptions
from tests.flexure.test_plate_model import ei, gj

LIN = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=4)


def solid(design: flexure.PivotDesign, h: float, layers: int = 2,
          options: flexure.AnalysisOptions = LIN, **kw: object) -> flexure.PivotAnalysis:
    mo = SolidModelOptions(mesh_size=h, layers=layers, **kw)  # type: ignore[arg-type]
    return flexure.analyze(design, mo, options)


def test_torsion_bar_preset_within_3_percent_of_gj_over_l() -> None:
    # 2 mm bar, h = 25 um, 3 layers: measured +2.0 %.  Of that, the pads restraining
    # warping (fe-performance-notes.md: -0.55 % twist for one clamp of a 1 mm bar,
    # i.e. ~+0.55 % here with two clamps on 2 mm) and the 20 um fillets (~+0.3 %)
    # are physics, the rest discretisation (converging from above).  The slope test
    # removes the ends.
    d = torsion_bar()
    k = solid(d, 25e-6, layers=3, nonlinear=False).stiffness_linear
    ref = gj(d) / d.length
    print(f"torsion bar: solid {k:.5e}, G J / L {ref:.5e} ({k / ref - 1:+.2%})")
    assert k == pytest.approx(ref, rel=0.03)


def test_torsion_slope_removes_end_effects() -> None:
    # G J_eff = (L2 - L1) / (1/k2 - 1/k1): the pads' warping restraint and the fillets
    # add a length-independent stiffening that cancels (bars 0.5 and 1 mm >= 5 widths).
    lengths = (0.5e-3, 1.0e-3)
    ks = [solid(flexure.LeafPivot(length=L, orientation="along", pad_width=0.4e-3,
                                  pad_length=0.3e-3, hole_diameter=0.0),
                25e-6, layers=3, nonlinear=False).stiffness_linear for L in lengths]
    gj_eff = (lengths[1] - lengths[0]) / (1 / ks[1] - 1 / ks[0])
    ref = gj(torsion_bar())
    print(f"solid G J_eff {gj_eff:.5e} vs G J_SV {ref:.5e} ({gj_eff / ref - 1:+.2%})")
    assert gj_eff == pytest.approx(ref, rel=0.015)


def test_bending_leaf_within_3_percent_of_ei_over_l() -> None:
    d = bending_leaf()
    a = solid(d, 50e-6, nonlinear=False)
    ref = ei(d) / d.length
    print(f"bending leaf: solid {a.stiffness_linear:.5e}, E I / L {ref:.5e} "
          f"({a.stiffness_linear / ref - 1:+.2%})")
    assert a.stiffness_linear == pytest.approx(ref, rel=0.03)
    assert a.model == "solid" and a.details["curve"].startswith("linear")
    np.testing.assert_allclose(a.curve.torques, a.stiffness_linear * a.curve.angles)


def test_mirror_branch_symmetry_is_exact() -> None:
    d = flexure.SerpentinePivot(n_beams=2)
    half = solid(d, 50e-6, nonlinear=False)
    full = solid(d, 50e-6, nonlinear=False, symmetry=False)
    print(f"2-beam serpentine solid: half x 2 {half.stiffness_linear:.6e}, "
          f"full {full.stiffness_linear:.6e}")
    assert half.details["mesh"]["symmetry_copies"] == 2
    assert half.stiffness_linear == pytest.approx(full.stiffness_linear, rel=2e-3)
    assert half.peak_von_mises == pytest.approx(full.peak_von_mises, rel=0.05)


def test_nonlinear_path_bending_leaf_small_angle(tmp_path: Path) -> None:
    # Fast cover of the nonlinear code path (60 deg and the preset are slow tests in
    # test_cross_model.py): the bending leaf turned to 5 deg, total-Lagrangian solid vs
    # the co-rotational beam network.  (fem's Newton needs ~0.3 deg first increments
    # on this thin leaf, it halves the 5 deg step itself.)
    d = bending_leaf()
    opt = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=4,
                                  max_rotation=math.radians(5.0))
    a = solid(d, 50e-6, options=opt)
    b = flexure.analyze(d, options=opt)
    c = a.curve
    assert c.angles[-1] == pytest.approx(opt.max_rotation)
    assert np.all(np.diff(c.angles) > 0) and c.torques[0] == 0
    assert c.peak_von_mises[-1] == a.peak_von_mises
    # Stress along the path, against the co-rotational beam network at the same angles
    # (independent model).  Already nonlinear here: the linear solid's 366 MPa at 5 deg
    # is 27 % below both (solid 503.9, beam 504.6 MPa).
    assert c.peak_von_mises[0] == 0 and np.isfinite(c.peak_von_mises).all()
    assert len(c.angles) >= 5 and np.all(np.diff(c.peak_von_mises) > 0)
    beam_path = np.interp(c.angles[1:], b.curve.angles, b.curve.peak_von_mises)
    np.testing.assert_allclose(c.peak_von_mises[1:], beam_path, rtol=0.15)
    assert c.peak_von_mises[-1] == pytest.approx(b.peak_von_mises, rel=0.01)
    assert c.strain_energy[-1] == pytest.approx(np.trapezoid(c.torques, c.angles))
    print(f"bending leaf at 5 deg: solid {a.torque_at_max:.5e}, beam "
          f"{b.torque_at_max:.5e} N m ({a.torque_at_max / b.torque_at_max - 1:+.2%}); "
          f"secant/linear solid {a.stiffness_secant / a.stiffness_linear:.4f}, "
          f"beam {b.stiffness_secant / b.stiffness_linear:.4f}")
    assert a.torque_at_max == pytest.approx(b.torque_at_max, rel=0.03)
    out = write_fields(a, tmp_path / "s.vtu")
    m = meshio.read(out)
    assert m.point_data["von_mises"].max() > 0
