"""Condensed (6x6) nodal stiffness: closed forms and consistency with nonlinear paths."""

from __future__ import annotations

import numpy as np
import pytest

from flexure.fem import (
    FrameLoadCase,
    FrameNewtonOptions,
    ModelError,
    frame_condensed_stiffness,
    solve_frame_nonlinear,
)
from tests.fem.test_frame_helpers import SEC, E, G, L, cantilever, rotation_case, zigzag


def test_cantilever_tip_stiffness() -> None:
    # Inverse of the cantilever tip flexibility (beam theory): EA/L, 12EI/L^3, 4EI/L,
    # 6EI/L^2 couplings, GJ/L; tolerance 1e-9 (exact for cubic elements).
    model = cantilever(7)
    lc = FrameLoadCase.create(8, clamped=[0], forces={7: [0, 0, 1, 0, 0, 0]})
    s = frame_condensed_stiffness(model, lc, 7)
    ei_y, ei_z = E * SEC.Iy, E * SEC.Iz
    assert s[0, 0] == pytest.approx(E * SEC.area / L, rel=1e-9)
    assert s[1, 1] == pytest.approx(12 * ei_z / L**3, rel=1e-9)
    assert s[2, 2] == pytest.approx(12 * ei_y / L**3, rel=1e-9)
    assert s[3, 3] == pytest.approx(G * SEC.J / L, rel=1e-9)
    assert s[4, 4] == pytest.approx(4 * ei_y / L, rel=1e-9)
    assert s[5, 5] == pytest.approx(4 * ei_z / L, rel=1e-9)
    assert s[2, 4] == pytest.approx(6 * ei_y / L**2, rel=1e-9)
    assert s[1, 5] == pytest.approx(-6 * ei_z / L**2, rel=1e-9)
    assert np.allclose(s, s.T, rtol=0, atol=1e-12 * np.abs(s).max())
    # the node's own support is released for condensation; others stay
    s2 = frame_condensed_stiffness(model, FrameLoadCase.create(8, clamped=[0, 7]), 7)
    assert np.allclose(s2, s, rtol=1e-12)


def test_nonlinear_state_matches_path_derivative() -> None:
    # S[3,3] at a state on a rotation path equals dM_x/dtheta along the path (all other DOFs
    # of the master held): central differences with h = 0.5 deg, error O(h^2) ~ 1e-5.
    model, master, clamped = zigzag()
    theta = np.pi / 6
    h = np.radians(0.5)
    lc = rotation_case(model, master, clamped, np.array([1.0, 0.0, 0.0]))
    res = solve_frame_nonlinear(
        model,
        lc,
        [theta - h, theta, theta + h],
        options=FrameNewtonOptions(force_tol=1e-12, disp_tol=1e-12),
    )
    m = res.reactions[:, master, 3]
    s = frame_condensed_stiffness(model, lc, master, res.steps[1])
    assert s[3, 3] == pytest.approx((m[2] - m[0]) / (2 * h), rel=1e-4)
    # at the undeformed state the tangent equals the linear stiffness
    st0 = solve_frame_nonlinear(model, lc, [0.0]).final
    s0 = frame_condensed_stiffness(model, lc, master, st0)
    s_lin = frame_condensed_stiffness(model, lc, master)
    assert np.allclose(s0, s_lin, rtol=1e-9, atol=1e-9 * np.abs(s_lin).max())


def test_errors() -> None:
    model, _, clamped = zigzag()
    lc = FrameLoadCase.create(model.n_nodes, clamped=clamped)
    with pytest.raises(ModelError):
        frame_condensed_stiffness(model, lc, 1)  # a slave
    with pytest.raises(ModelError):
        frame_condensed_stiffness(model, lc, 10_000)
