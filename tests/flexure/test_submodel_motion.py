"""3D submodels under a rigid motion of the output pad (a phase of the operating loads).

The submodel study drives its global solid by the pad's turn about the x axis; under the
operating loads the pad also moves and tilts (``flexure.models._submodel.PadMotion``).
References: the submodel study itself (the pure turn given as a motion is the same
problem) and the whole pivot's solid (the one-branch shortcut of a motion that is its own
mirror image).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flexure
from flexure.design._presets import bending_leaf
from flexure.models._submodel import PadMotion
from flexure.models._submodel_study import (
    SubmodelStudyOptions,
    motion_global_solid,
    submodel_motion_study,
    submodel_stress_study,
)
from tests.flexure.test_solid_layers import LIN


def test_the_pure_turn_given_as_a_pad_motion_is_the_submodel_study() -> None:
    # The same global mesh, the same prescribed pad (every pad node at theta e_x x r,
    # whether the solid's own driven rotation or a prescribed motion) and the same discs:
    # the same levels, to the solver's rounding.
    d = bending_leaf()
    st = SubmodelStudyOptions(fillet_mesh_size=10e-6, layers=2, mesh_size=50e-6)
    turn = submodel_stress_study(d, LIN, st)
    moved = submodel_motion_study(d, PadMotion.turn(LIN.max_rotation), st)
    assert moved.model == turn.model
    assert [lv.peak_von_mises for lv in moved.levels] == pytest.approx(
        [lv.peak_von_mises for lv in turn.levels], rel=1e-9)
    assert moved.upper == pytest.approx(turn.upper, rel=1e-9)
    assert moved.details["global_solid"]["symmetry_copies"] == 1


def test_a_pad_motion_that_is_its_own_mirror_image_solves_one_branch() -> None:
    # The paper's pivot has two branches mirrored by x -> -x, which touch only through
    # the prescribed pads.  A pad motion with no x displacement and no tilt (as the worst
    # phases of its operating loads: d = (0, -50.1, 74.5) um, bench/RESULTS.md) is its own
    # mirror image, so one branch carries the whole pivot's peak.  Reference: the whole
    # pivot solved.  Its +x branch is meshed as the one branch solved alone (the same
    # triangles), so their peaks agree to the solver's rounding; its -x branch, the
    # mirror image meshed on its own, within the 50 um mesh's difference between the two
    # triangulations (measured 0.8 %; 2 % allowed).  A motion along x or a tilt about y is
    # not its own image: the whole pivot is solved, and its branches differ by 5-10 %.
    d = flexure.bhushan_tomlin()
    gopt = SubmodelStudyOptions(global_mesh_size=50e-6, global_layers=1).global_model()
    theta = math.radians(56.1)
    op = PadMotion(np.array([0.0, -50.1e-6, 74.5e-6]), np.array([theta, 0.0, 0.0]),
                   np.zeros(3))
    _, _, _, half = motion_global_solid(d, op, gopt)
    _, xy, vm, whole = motion_global_solid(d, op, gopt, symmetry=False)
    assert (half["symmetry_copies"], whole["symmetry_copies"]) == (2, 1)
    assert 1.9 < whole["dof"] / half["dof"] < 2.1
    plus, minus = vm[xy[:, 0] > 0].max(), vm[xy[:, 0] < 0].max()
    assert half["peak_von_mises_Pa"] == pytest.approx(plus, rel=1e-9)
    assert minus == pytest.approx(plus, rel=0.02)
    for skew in (PadMotion(np.array([20e-6, -50.1e-6, 74.5e-6]), op.rotation, op.centre),
                 PadMotion(op.displacement, np.array([theta, 0.02, 0.0]), op.centre)):
        _, xy, vm, info = motion_global_solid(d, skew, gopt)
        assert info["symmetry_copies"] == 1
        assert abs(vm[xy[:, 0] > 0].max() / vm[xy[:, 0] < 0].max() - 1) > 0.04
    # The pad's displacement loads the fillets more than the turn alone.
    _, _, _, pure = motion_global_solid(d, PadMotion.turn(theta), gopt)
    assert pure["symmetry_copies"] == 2
    assert half["peak_von_mises_Pa"] > 1.1 * pure["peak_von_mises_Pa"]


def test_a_pad_motion_is_validated() -> None:
    with pytest.raises(flexure.DesignError, match="displacement"):
        PadMotion(np.zeros(2), np.zeros(3), np.zeros(3))
    with pytest.raises(flexure.DesignError, match="rotation"):
        PadMotion(np.zeros(3), np.array([np.nan, 0, 0]), np.zeros(3))
    with pytest.raises(flexure.DesignError, match="motion"):
        submodel_motion_study(bending_leaf(), "turn 1 rad")  # type: ignore[arg-type]
