"""Quasi-static beam-network check under operating loads (flexure.models.operating_response).

References: (1) the pure-torque path of the same frame model solved under load control
(an independent path: the moment applied, not the rotation prescribed); (2) the linear
condensed 6x6 stiffness of the output pad from ``analyze_beam`` (the analysis' parasitic
stiffness), whose inverse times a small load is the linear wander; (3) the closed-form
Euler-Bernoulli cantilever with a rigid tip extension a (Roark's Formulas for Stress and
Strain, table 8.1 case 1a, plus the rigid-arm transfer): deflection at the load point
F (L³/3 + a L² + a² L) / (E I), slope F (L²/2 + a L) / (E I), axial F L / (E A).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import flexure
from flexure import DesignError, fem
from flexure.design import preset
from flexure.models import (
    OperatingCheckOptions,
    analyze,
    build_beam_model,
    operating_response,
)

NO_UNLOADED = OperatingCheckOptions(unloaded=False, phases=None)


@pytest.fixture(scope="module")
def paper_pivot():
    return preset("bhushan-tomlin")


@pytest.fixture(scope="module")
def paper_analysis(paper_pivot):
    return analyze(paper_pivot)


def test_zero_load_reproduces_pure_torque_path(paper_pivot):
    """Rotation prescribed, no parasitic load = the torque-only path of the same network:
    same torque to 1e-7 and same axis drift to 1e-6 (measured 9e-10 and 1e-9)."""
    bm = build_beam_model(paper_pivot)
    m, out = bm.model, bm.output_node
    torque = 1.5e-5  # N m, about 46 deg
    path = fem.solve_frame_nonlinear(
        m, bm.clamped_loads(forces={out: [0, 0, 0, torque, 0, 0]}), n_steps=8)
    r = path.final.rotations[out]
    angle = math.atan2(r[2, 1], r[1, 1])
    drift = path.final.positions[out] - m.nodes[out]
    zero = np.zeros((1, 3))
    res = operating_response(paper_pivot, [angle], zero, zero, options=NO_UNLOADED)
    assert res.axis_torque[0] == pytest.approx(torque, rel=1e-7)
    assert np.linalg.norm(res.pad_displacement[0] - drift) <= 1e-6 * np.linalg.norm(drift)
    assert abs(res.angle_error[0]) < 1e-12


def test_loaded_state_is_the_load_controlled_state(paper_pivot):
    """Operating-size loads (5 mN each way, pad moved ~90 um) at 40 deg: applying the
    moment that held the rotation as a load instead (pure load control, all six pad DOFs
    free) reaches the same state: angle to 1e-9 rad, pad position to 1e-8 of the wander
    (measured 6e-12 rad and 3e-12)."""
    theta = math.radians(40.0)
    force = np.array([0.0, 5e-3, -5e-3])
    res = operating_response(paper_pivot, [theta], force[None], np.zeros((1, 3)),
                             options=NO_UNLOADED)
    bm = build_beam_model(paper_pivot)
    m, out = bm.model, bm.output_node
    path = fem.solve_frame_nonlinear(
        m, bm.clamped_loads(forces={out: [*force, res.axis_torque[0], 0.0, 0.0]}), n_steps=8)
    r = path.final.rotations[out]
    assert abs(math.atan2(r[2, 1], r[1, 1]) - theta) < 1e-9
    u = path.final.positions[out] - m.nodes[out]
    assert np.linalg.norm(u) > 50e-6  # large: 2.5 % off the linear tangent compliance there
    assert np.linalg.norm(res.pad_displacement[0] - u) <= 1e-8 * np.linalg.norm(u)


def test_zero_load_stiffness_is_the_analysis_stiffness(paper_pivot, paper_analysis):
    """At theta = 0 and no load the condensed tangent is the linear one of analyze_beam:
    fixed-axis k_t and pure-torque k_t to 1e-8."""
    a = paper_analysis
    zero = np.zeros((1, 3))
    res = operating_response(paper_pivot, [0.0], zero, zero, options=NO_UNLOADED)
    assert res.torsional_stiffness_fixed[0] == pytest.approx(a.stiffness_linear, rel=1e-8)
    assert res.torsional_stiffness[0] == pytest.approx(a.stiffness_pure_torque, rel=1e-8)
    np.testing.assert_allclose(res.pad_displacement, 0.0, atol=1e-15)


def test_zero_load_torque_curve_is_the_fixed_axis_curve(paper_pivot, paper_analysis):
    """The analysis' torque curve (pad fully guided, axis fixed) against the free pad at the
    same angles: freeing the five other DOFs can only lower the torque, and by less than the
    linear gap 1 - k_pure/k_lin (8e-5) times 2.5 (measured <= 7.9e-5)."""
    a = paper_analysis
    zero = np.zeros((a.curve.angles.size, 3))
    res = operating_response(paper_pivot, a.curve.angles, zero, zero, options=NO_UNLOADED)
    gap = 1.0 - a.stiffness_pure_torque / a.stiffness_linear
    rel = (a.curve.torques[1:] - res.axis_torque[1:]) / a.curve.torques[1:]
    assert np.all(rel > 0.0)
    assert np.all(rel < 2.5 * gap)


def test_load_increment_at_30_deg_is_the_tangent_compliance(paper_pivot, paper_analysis):
    """At 30 deg, a small load moves the pad (against the unloaded state) by the analysis'
    tangent pad compliance there, to 2e-3 (measured 3.2e-4: the analysis' state has the
    axis held, ours lets it drift by ~1 um)."""
    a = paper_analysis
    i = int(np.argmin(np.abs(a.curve.angles - math.radians(30.0))))
    force = np.array([2e-5, -3e-5, 1e-5])
    moment = np.array([0.0, 1e-8, -2e-8])
    res = operating_response(paper_pivot, [a.curve.angles[i]], force[None], moment[None],
                             options=OperatingCheckOptions(phases=None, unloaded=True))
    assert res.unloaded_displacement is not None
    k = a.curve.pad_stiffness[i]
    free = [0, 1, 2, 4, 5]
    u = np.linalg.solve(k[np.ix_(free, free)], np.concatenate([force, moment[1:]]))
    du = res.pad_displacement[0] - res.unloaded_displacement[0]
    assert np.linalg.norm(du - u[:3]) <= 2e-3 * np.linalg.norm(u[:3])


def test_small_load_wander_is_the_linear_compliance(paper_pivot, paper_analysis):
    """Small pad loads at theta = 0: the five free pad DOFs move by K_ff^-1 f, K the
    analysis' linear condensed pad stiffness, to 1e-3 of |u| (measured 3e-5: geometric
    nonlinearity of loads moving the pad ~0.2 um)."""
    a = paper_analysis
    k0 = a.pad_stiffness  # axes (axis = x, in-plane normal = y, sheet normal = z)
    force = np.array([2e-5, -3e-5, 1e-5])
    moment = np.array([0.0, 1e-8, -2e-8])
    res = operating_response(paper_pivot, [0.0], force[None], moment[None],
                             options=NO_UNLOADED)
    free = [0, 1, 2, 4, 5]
    u = np.linalg.solve(k0[np.ix_(free, free)], np.concatenate([force, moment[1:]]))
    du = res.pad_displacement[0] - u[:3]
    assert np.linalg.norm(du) <= 1e-3 * np.linalg.norm(u[:3])
    dr = res.pad_rotation[0, 1:] - u[3:]
    assert np.linalg.norm(dr) <= 1e-3 * np.linalg.norm(u[3:])


def test_torsion_bar_is_a_cantilever():
    """Torsion-bar leaf along the axis, tip extension a = pad_length/2 to the pad reference:
    closed-form cantilever deflections (bending to 1e-6, axial to 1e-3: its 1e-8 m is near
    the solver's displacement tolerance)."""
    d = preset("torsion-bar")
    e = d.material.youngs_modulus
    length, w, t, a = d.length, d.width, d.thickness, d.pad_length / 2
    i_out, i_in = w * t**3 / 12, t * w**3 / 12
    g = length**3 / 3 + a * length**2 + a**2 * length
    forces = np.array([[5e-3, 0.0, 0.0], [0.0, 2e-6, 0.0], [0.0, 0.0, 1e-6]])
    res = operating_response(d, np.zeros(3), forces, np.zeros((3, 3)), options=NO_UNLOADED)
    u = res.pad_displacement
    assert u[0, 0] == pytest.approx(forces[0, 0] * length / (e * w * t), rel=1e-3)
    assert u[1, 1] == pytest.approx(forces[1, 1] * g / (e * i_in), rel=1e-6)
    assert u[2, 2] == pytest.approx(forces[2, 2] * g / (e * i_out), rel=1e-6)
    slope = (length**2 / 2 + a * length) / e
    assert res.pad_rotation[1, 2] == pytest.approx(forces[1, 1] * slope / i_in, rel=1e-6)
    assert res.pad_rotation[2, 1] == pytest.approx(-forces[2, 2] * slope / i_out, rel=1e-6)


def test_phase_selection_and_validation(paper_pivot):
    n = 8
    angle = np.linspace(-0.5, 0.5, n)
    zero = np.zeros((n, 3))
    res = operating_response(paper_pivot, angle, zero, zero,
                             options=OperatingCheckOptions(phases=4, unloaded=True))
    np.testing.assert_array_equal(res.index, [0, 2, 4, 6])
    assert res.unloaded_displacement is not None
    np.testing.assert_allclose(res.pad_displacement, res.unloaded_displacement, atol=1e-18)
    # Unloaded: the stress grows with |theta|, so the worst phase is the largest rotation.
    assert abs(res.worst_load()[2]) == pytest.approx(np.max(np.abs(res.angle)))
    with pytest.raises(DesignError) as exc:
        OperatingCheckOptions(max_step=0.0)
    assert exc.value.field == "max_step"
    with pytest.raises(DesignError) as exc:
        operating_response(paper_pivot, angle, zero[:3], zero)
    assert exc.value.field == "angle"


def _reference_table(design, angles):  # type: ignore[no-untyped-def]
    """The pad spring's table solved the long way: 15-degree increments to tolerances
    1e-13, the converged reference of the table's one-increment solves."""
    from flexure.models._operating import OperatingCheckOptions, operating_response
    from flexure.models._options import BeamModelOptions

    zero = np.zeros((len(angles), 3))
    tight = fem.FrameNewtonOptions(force_tol=1e-13, disp_tol=1e-13)
    r = operating_response(design, angles, zero, zero,
                           options=OperatingCheckOptions(phases=None, unloaded=False,
                                                         newton=tight),
                           model_options=BeamModelOptions(elements_per_beam=4))
    return r.axis_torque, np.concatenate([r.pad_displacement, r.pad_rotation[:, 1:]], axis=1)


def test_the_pad_spring_table_is_the_converged_path() -> None:
    """pad_spring solves each angle in one increment to tighter tolerances: its torque and
    drift (axis wander and tilts, a small quantity that the default tolerances from one
    increment leave 1e-6 of its largest value off) agree with the path solved in 15-degree
    increments to 1e-13 within 1e-9 of their largest values (measured 7e-12 and 9e-11 on
    the paper's pivot at 90 deg)."""
    from flexure.models import pad_spring

    design = flexure.bhushan_tomlin()
    spring = pad_spring(design, math.radians(90.0))
    torque, drift = _reference_table(design, spring.angles)
    assert np.max(np.abs(spring.torque - torque)) <= 1e-9 * np.max(np.abs(torque))
    assert np.max(np.abs(spring.drift - drift)) <= 1e-9 * np.max(np.abs(drift))


def test_the_pad_spring_falls_back_to_increments(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where the one-increment solves do not converge (here: one Newton iteration
    allowed, no step small enough), the table is solved in 15-degree increments at the
    default tolerances instead, and still agrees with the converged path (within 1e-6 of
    the drift's largest value)."""
    from flexure.models import _pad_spring

    starved = replace(_pad_spring._TABLE_OPTIONS,
                      newton=fem.FrameNewtonOptions(force_tol=1e-12, disp_tol=1e-12,
                                                    max_iterations=1, min_step=0.5))
    monkeypatch.setattr(_pad_spring, "_TABLE_OPTIONS", starved)
    steps: list[float] = []
    solve = _pad_spring.operating_response

    def recorded(*args, **kwargs):  # type: ignore[no-untyped-def]
        steps.append(kwargs["options"].max_step)
        return solve(*args, **kwargs)

    monkeypatch.setattr(_pad_spring, "operating_response", recorded)
    design = flexure.bhushan_tomlin()
    spring = _pad_spring.pad_spring(design, math.radians(40.0), points=5)
    assert steps == [math.pi / 2, math.radians(15.0)]
    torque, drift = _reference_table(design, spring.angles)
    assert np.max(np.abs(spring.drift - drift)) <= 1e-6 * np.max(np.abs(drift))
    assert np.max(np.abs(spring.torque - torque)) <= 1e-9 * np.max(np.abs(torque))
