"""Geometrically nonlinear statics: exact large-rotation solutions, controls, step cutting."""

from __future__ import annotations

import numpy as np
import pytest

from fem import (
    ConvergenceError,
    FrameLoadCase,
    FrameNewtonOptions,
    matrix_to_rotvec,
    rotvec_to_matrix,
    solve_frame_nonlinear,
)
from fem._frame.nonlinear import Evaluator
from tests.fem.test_frame_helpers import SEC, E, G, L, cantilever, rotation_case, zigzag


def _circle_tip(theta: float) -> np.ndarray:
    """Exact tip of a cantilever under end moment (verification.md): bending about -y."""
    return np.array([L * np.sin(theta) / theta, 0.0, L * (1 - np.cos(theta)) / theta])


@pytest.mark.parametrize("n_el", [16, 32])
def test_end_moment_rolls_into_circle(n_el: int) -> None:
    # Cantilever under end moment M: theta = M L/(E I), tip at (L sin t/t, L(1-cos t)/t);
    # M = 2 pi E I/L closes a full circle (verification.md). Target 1e-4 of L with <= 32
    # elements (the shallow-arch local strain gives ~1e-7).
    model = cantilever(n_el)
    m_full = 2 * np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(n_el + 1, clamped=[0], forces={n_el: [0, 0, 0, 0, -m_full, 0]})
    res = solve_frame_nonlinear(model, lc, np.arange(1, 17) / 16)
    for step in res.steps:
        th = 2 * np.pi * step.load_factor
        if step.load_factor in (0.25, 0.5, 1.0):
            err = np.max(np.abs(step.positions[n_el] - _circle_tip(th))) / L
            assert err < 1e-4, (th, err)
        # tip rotation equals theta about -y exactly (moment equilibrium of each element)
        r_ex = rotvec_to_matrix(np.array([0.0, -th, 0.0]))
        assert np.allclose(step.rotations[n_el], r_ex, atol=1e-8)
    assert np.max(np.abs(res.final.positions[n_el])) < 1e-9 * L  # back at the root
    assert np.all(res.iterations <= 10)


def test_linear_local_strain_error_is_second_order() -> None:
    # Without the shallow-arch strain the chord error is theta_e^2/24 per element
    # (tip at theta = pi: about 2.6e-4 L for 32 elements), which the default removes.
    model = cantilever(32, local_strain="linear")
    m_half = np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(33, clamped=[0], forces={32: [0, 0, 0, 0, -m_half, 0]})
    res = solve_frame_nonlinear(model, lc, n_steps=8)
    err = np.linalg.norm(res.final.positions[32] - _circle_tip(np.pi)) / L
    th_e = np.pi / 32
    assert err == pytest.approx(2 / np.pi * th_e**2 / 24, rel=0.05)


def test_torsion_to_three_pi() -> None:
    # Straight bar twisted by a torque to 3 pi: phi = T L/(G J) exactly (St-Venant torsion
    # is linear in the co-rotated frames and the twist axis stays fixed); tol 1e-8.
    n = 12
    model = cantilever(n)
    t = 3 * np.pi * G * SEC.J / L
    lc = FrameLoadCase.create(n + 1, clamped=[0], forces={n: [0, 0, 0, t, 0, 0]})
    res = solve_frame_nonlinear(model, lc, n_steps=6)
    r = res.final.rotations[n]
    phi = np.arctan2(r[2, 1], r[1, 1]) % (2 * np.pi) + 2 * np.pi  # 3 pi = pi + 2 pi
    assert phi == pytest.approx(3 * np.pi, rel=1e-8)
    assert np.allclose(res.final.positions, model.nodes, atol=1e-12 * L)
    # intermediate: each node twists linearly along the bar
    rv = res.steps[0].rotation_vectors  # 0.5 pi
    assert np.allclose(rv[:, 0], 0.5 * np.pi * model.nodes[:, 0] / L, rtol=1e-8, atol=1e-12)


def test_displacement_control_reaches_prescribed_rotation_exactly() -> None:
    model, master, clamped = zigzag()
    theta = np.array([np.pi / 3, 0.0, 0.0])
    res = solve_frame_nonlinear(model, rotation_case(model, master, clamped, theta), n_steps=6)
    assert np.array_equal(res.final.rotations[master], rotvec_to_matrix(theta))
    assert np.allclose(matrix_to_rotvec(res.final.rotations[master]), theta, rtol=1e-14)
    assert np.array_equal(res.final.positions[master], model.nodes[master])
    # slave of the pad follows exactly
    r0 = model.nodes[1] - model.nodes[0]
    assert np.allclose(res.final.positions[1], rotvec_to_matrix(theta) @ r0, rtol=0, atol=1e-18)
    assert res.final.reactions[master, 3] > 0.0
    assert np.all(res.final.reactions[5:-1] == 0.0)  # free nodes carry no reactions


def test_requested_factors_and_step_cutting() -> None:
    model = cantilever(16)
    m_full = 2 * np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(17, clamped=[0], forces={16: [0, 0, 0, 0, -m_full, 0]})
    opt = FrameNewtonOptions(max_iterations=8)
    res = solve_frame_nonlinear(model, lc, [0.0, 1.0], options=opt)  # one huge step: cut
    assert list(res.load_factors) == [0.0, 1.0]
    assert res.steps[1].substeps > 1
    assert np.max(np.abs(res.final.positions[16])) < 1e-9 * L
    with pytest.raises(ConvergenceError) as exc:
        solve_frame_nonlinear(
            model, lc, [0.5, 1.0], options=FrameNewtonOptions(max_iterations=2, min_step=0.05)
        )
    assert exc.value.last_converged is None or exc.value.last_converged < 1.0


def test_consistent_tangent_with_rigid_links_and_slave_loads() -> None:
    # The assembled tangent equals the finite-difference derivative of the residual with
    # respect to free spins/translations (rigid-offset terms and slave dead loads included).
    model, _, clamped = zigzag(n_per_beam=2)
    forces = {1: [1e-3, -2e-3, 3e-3, 1e-7, 0, 0], 4: [0, 0, 1e-3, 0, 2e-7, 0]}
    lc = FrameLoadCase.create(model.n_nodes, clamped=clamped, forces=forces)
    res = solve_frame_nonlinear(model, lc, [0.5])
    ev = Evaluator(model, lc)
    rng = np.random.default_rng(4)
    x = res.final.positions + 1e-6 * rng.normal(size=res.final.positions.shape)
    rot = rotvec_to_matrix(0.05 * rng.normal(size=(model.n_nodes, 3))) @ res.final.rotations
    ev.update_slaves(x, rot)
    lam = 0.7
    _, _, data, _ = ev.evaluate(x, rot, lam)
    assert data is not None
    k = ev.sys.matrix(data).toarray()
    h = 1e-7
    kfd = np.zeros_like(k)
    sc = np.tile([L] * 3 + [1.0] * 3, ev.sys.ndof // 6)
    for j in range(ev.sys.ndof):
        out = []
        for s in (1.0, -1.0):
            xx, rr = x.copy(), rot.copy()
            d = np.zeros(ev.sys.ndof)
            d[j] = s * h * sc[j]
            dn = d.reshape(-1, 6)
            nd = ev.sys.indep
            xx[nd] += dn[:, :3]
            rr[nd] = rotvec_to_matrix(dn[:, 3:]) @ rr[nd]
            ev.update_slaves(xx, rr)
            a, b, _, _ = ev.evaluate(xx, rr, lam, tangent=False)
            out.append(a - lam * b)
        kfd[:, j] = (out[0] - out[1]) / (2 * h * sc[j])
    w = np.outer(sc, sc)  # compare in consistent units
    assert np.max(np.abs((k - kfd) * w)) <= 1e-6 * np.max(np.abs(k * w))
