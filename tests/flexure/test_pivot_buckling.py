"""Buckling load factor of a pivot's output-pad load against closed forms and the nonlinear path.

The torsion bar (``LeafPivot(orientation="along")``) is a column clamped in its base pad
whose free end carries the rigid output pad; the pad's reference node (where the load
acts) is ``a = pad_length / 2`` beyond the bar's end on its axis, and only the pad's
rotation about the axis is held. An axial dead load there is the cantilever with a rigid
extension: ``EI v'' = P (delta - v)``, ``v = delta (1 - cos kx)``, ``delta = v(L) + a v'(L)``
give ``k L tan(k L) = L / a`` (``k^2 = P / EI``; Timoshenko & Gere, *Theory of Elastic
Stability*, 2nd ed. 1961, §2.2), in each bending plane.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import flexure
from flexure import DesignError, LeafPivot, fem
from flexure.models import pivot_buckling


def _extension_roots(length: float, arm: float) -> tuple[float, float]:
    """First two roots of k L tan(k L) = L / a."""
    f = lambda t: t * np.tan(t) - length / arm  # noqa: E731
    return brentq(f, 1e-9, np.pi / 2 - 1e-12), brentq(f, np.pi + 1e-9, 1.5 * np.pi - 1e-12)


def test_torsion_bar_under_axial_pad_force_is_a_column_with_rigid_extension() -> None:
    d = LeafPivot(orientation="along")
    e = d.material.youngs_modulus
    ei_weak = e * d.width * d.thickness**3 / 12  # out of the sheet
    ei_strong = e * d.thickness * d.width**3 / 12  # in the sheet
    k1, k2 = _extension_roots(d.length, d.pad_length / 2)
    expected = sorted(
        [k1**2 * ei_weak, k2**2 * ei_weak, k1**2 * ei_strong]
    )  # first two weak-plane modes and the first in-plane one
    res = pivot_buckling(d, [-1.0, 0, 0], [0, 0, 0], n_modes=3)
    # 8 cubic elements per beam: 1e-6 on the first two, 1e-4 on the weak plane's second
    # mode (a wavelength of about one bar length).
    got = res.load_factors * d.length**2
    assert got[0] == pytest.approx(expected[0], rel=1e-5)
    assert got[1] == pytest.approx(expected[1], rel=1e-5)
    assert got[2] == pytest.approx(expected[2], rel=3e-4)
    # the first mode is out of the sheet (z), the pad's x force balanced by the bar
    tip = res.modes[0, res.beam_model.output_node]
    assert abs(tip[2]) == pytest.approx(1.0) and abs(tip[1]) < 1e-8
    # A tension does not buckle it.
    with pytest.raises(fem.ModelError, match="no positive real critical"):
        pivot_buckling(d, [1.0, 0, 0], [0, 0, 0])


def test_nonlinear_factor_of_the_flat_torsion_bar() -> None:
    # The nonlinear path differs from the eigenvalue estimate only by the bar's
    # shortening before buckling (P / EA = 6e-5): the closed form within 2e-4.
    d = LeafPivot(orientation="along")
    ei_weak = d.material.youngs_modulus * d.width * d.thickness**3 / 12
    k1, _ = _extension_roots(d.length, d.pad_length / 2)
    res = pivot_buckling(d, [-1.0, 0, 0], [0, 0, 0], method="nonlinear", rtol=1e-5)
    assert res.load_factor == pytest.approx(k1**2 * ei_weak / d.length**2, rel=2e-4)
    assert res.linear_estimate == pytest.approx(k1**2 * ei_weak / d.length**2, rel=1e-5)
    # Just below the critical factor the bar is straight, in uniform compression P / A.
    assert res.critical_peak_von_mises == pytest.approx(
        res.load_factor / (d.width * d.thickness), rel=1e-4
    )


def test_turned_torsion_bar_linear_factor_matches_the_nonlinear_path() -> None:
    # Turned by 1 rad (the bar twisted, its torque held by the pad), the axial load's
    # factor drops (a pre-twisted, pre-torqued column: no closed form); the independent
    # reference is the nonlinear path under the turn and lambda P together, whose
    # consistent tangent loses positive definiteness at the critical factor. The load
    # deforms the bar before buckling only by its shortening, so both agree within 1e-3.
    d = LeafPivot(orientation="along")
    angle = 1.0
    lin = pivot_buckling(d, [-1.0, 0, 0], [0, 0, 0], angle=angle, n_modes=1)
    flat = pivot_buckling(d, [-1.0, 0, 0], [0, 0, 0], n_modes=1)
    assert lin.load_factor < 0.95 * flat.load_factor  # the turn matters
    nonlinear = pivot_buckling(d, [-1.0, 0, 0], [0, 0, 0], angle=angle, method="nonlinear")
    assert nonlinear.load_factor == pytest.approx(lin.load_factor, rel=1e-3)
    # Loads given in the pad's turned frame: an axial force is the same in both.
    pad = pivot_buckling(d, [-1.0, 0, 0], [0, 0, 0], angle=angle, frame="pad", n_modes=1)
    assert pad.load_factor == pytest.approx(lin.load_factor, rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"pad_force_N": [1.0, 0.0]}, "pad_force_N"),
        ({"pad_moment_N_m": [0.0, math.nan, 0.0]}, "pad_moment_N_m"),
        ({"angle": 7.0}, "angle"),
        ({"frame": "world"}, "frame"),
        ({"method": "exact"}, "method"),
        ({"n_modes": 0}, "n_modes"),
        ({"rtol": 0.5}, "rtol"),
    ],
)
def test_bad_arguments_name_their_field(kwargs: dict[str, object], field: str) -> None:
    args: dict[str, object] = {"pad_force_N": [-1.0, 0, 0], "pad_moment_N_m": [0, 0, 0]}
    args.update(kwargs)
    with pytest.raises(DesignError) as err:
        pivot_buckling(LeafPivot(orientation="along"), **args)  # type: ignore[arg-type]
    assert err.value.field == field


def test_buckling_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    # examples/buckling_margin.py: the 4.013 cantilever within 0.2 % (32 elements), and the
    # paper's pivot's linear factor, which scales inversely with the load (the eigenvalue
    # problem is linear in it): 10 mN in the same direction gives pull / 10 mN times it.
    import runpy
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "buckling_margin.py"
    ns = runpy.run_path(str(path), run_name="example")
    assert abs(ns["ltb_error"]()) < 2e-3
    lin, _ = ns["pivot_margin"](nonlinear=False)
    out = capsys.readouterr().out
    assert "cantilever LTB" in out and "linear buckling factor" in out
    pull = 2e-6 * 2.5e-3 * (2 * math.pi * 200.0 * math.radians(60.0)) ** 2
    ten = pivot_buckling(flexure.bhushan_tomlin(), [0, 1e-2, 0], [0, 0, 0], n_modes=1)
    assert lin == pytest.approx(ten.load_factor * 1e-2 / pull, rel=1e-9)


def test_dense_and_sparse_paths_agree_where_some_eigenvalues_are_complex() -> None:
    # The paper's pivot at the stroke's extreme (-56 deg) under that phase's pad force
    # (centripetal pull and drive reaction, ~7 mN): the dead load makes the problem
    # non-symmetric and some eigenvalues complex.  The 4-elements-per-beam network is
    # solved densely, the 8- and 16-element ones by ARPACK; the lowest real factor
    # must converge with the mesh (within 0.2 % from 4 to 16 elements) -- the dense
    # path once lost every real factor to the complex ones' -inf in its scale.
    from flexure.models import BeamModelOptions

    force, angle = [0.0, -0.00599538, -0.00421691], -0.9795210370395003
    f = [flexure.pivot_buckling(flexure.bhushan_tomlin(), force, [0.0, 0.0, 0.0], angle,
                                n_modes=1,
                                model_options=BeamModelOptions(elements_per_beam=n)
                                ).load_factor for n in (4, 16)]
    assert f[0] == pytest.approx(f[1], rel=2e-3)
