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


def test_the_report_solves_the_operating_loads_in_3d_at_the_worst_phase() -> None:
    # report(fillet_model="solid") on the paper's pivot: the recommended mounting's
    # stress under the operating loads is the 3D submodel study solved at its worst
    # phase, not the pure-torque study scaled (issue 11, item 3).  Reference for each
    # level: the whole branch's solid with its fillets meshed as that level's discs
    # (50 um far field) under the same rigid pad motion, a model that took no part.  The
    # submodel cuts its discs from the same 2D meshes, driven by the default global solid
    # (25 um, 2 layers), so the two agree up to the driver's error on the cut: within the
    # study's 1 % driver allowance (measured +0.54 % and -0.24 % at the two coarser
    # levels; the finest, 2.2 M DOF whole, does not fit on this machine).
    from flexure.models._stress import SUBMODEL_MODEL
    from flexure.reporting._markdown import markdown

    d = flexure.bhushan_tomlin()
    sub = SubmodelStudyOptions(fillet_mesh_size=10e-6, layers=2, mesh_size=50e-6)
    rep = flexure.report(d, fillet_model="solid", submodel=sub)
    t = rep.transmission
    op = rep.operating_stress
    assert t is not None and op is not None
    assert op.model == SUBMODEL_MODEL and op.load_solved
    assert op.load_case == f"operating loads, {t.recommended.mounting}"
    # the other mounting keeps the scaled figure, and says so
    others = [e for e in rep.operating_stresses if e is not op]
    assert others and all(e.load["method"] == "scaled" for e in others)
    # the motion solved is the worst phase of the history with the larger beam peak
    m = t.recommended
    r = m.response
    if m.dynamic_response is not None and m.dynamic_response.peak_stress > r.peak_stress:
        r = m.dynamic_response
    i = r.worst_phase
    ld = op.load
    assert ld["pad_displacement_m"] == pytest.approx(r.pad_displacement[i], abs=1e-12)
    assert ld["beam_operating_peak_Pa"] == pytest.approx(r.peak_stress, rel=1e-12)
    motion = PadMotion(np.array(ld["pad_displacement_m"]), np.array(ld["pad_rotation_rad"]),
                       np.array(ld["pad_centre_m"]))
    assert op.details["global_solid"]["symmetry_copies"] == 2  # its own mirror image
    fillets = op.details["fillets"]
    for k, lv in enumerate(op.levels[:2]):
        g = flexure.SolidModelOptions(mesh_size=50e-6, refine_fillets=True,
                                      fillet_mesh_size=lv.mesh_size, layers=lv.layers,
                                      nonlinear=False)
        _, _, _, whole = motion_global_solid(d, motion, g)
        hottest = max(f["levels"][k]["peak_von_mises_Pa"] for f in fillets)
        print(f"level {k}: whole {whole['peak_von_mises_Pa'] / 1e6:.2f} MPa "
              f"({whole['dof']} DOF), submodel {hottest / 1e6:.2f} MPa")
        assert hottest == pytest.approx(whole["peak_von_mises_Pa"], rel=0.01)
    # the pad loads add to the torque's stress, and the verdicts follow the larger bound
    pure = rep.pure_torque_stress
    assert pure is not None and op.upper > pure.upper and rep.stress is op
    js = rep.as_dict()
    assert js["stress"]["load"]["method"] == "solved"
    assert js["peak_von_mises_upper_Pa"] == op.upper
    text = markdown(rep)
    assert "solved again at the worst phase" in text
    assert "solved by the 3D submodels at the worst phase" in text
