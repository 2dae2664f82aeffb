"""Energy consistency: reaction work equals strain energy along large-rotation paths.

The co-rotational element is hyperelastic (internal forces are the exact gradient of the
element energy, Battini & Pacoste 2002), so for a rotation prescribed about a fixed axis
``a`` the work ``W(lambda) = int M(lambda) . a theta dlambda`` of the reaction moment equals
the strain energy ``U(lambda)`` at every step.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import simpson

from flexure.fem import FrameLoadCase, FrameNewtonOptions, solve_frame_nonlinear
from tests.fem.test_frame_helpers import SEC, E, L, cantilever, rotation_case, zigzag

OPT = FrameNewtonOptions(force_tol=1e-11, disp_tol=1e-11)


def test_reaction_work_equals_strain_energy() -> None:
    model, master, clamped = zigzag(n_per_beam=3)
    axis = np.array([1.0, 0.0, 0.0])
    theta = np.pi / 3
    n = 48
    lam = np.arange(n + 1) / n
    res = solve_frame_nonlinear(
        model, rotation_case(model, master, clamped, theta * axis), lam, options=OPT
    )
    u = res.strain_energy
    m = res.reactions[:, master, 3:] @ axis  # reaction moment about the axis, N m
    dw = m * theta  # dW/dlambda
    assert u[0] == 0.0 and m[0] == 0.0
    # Simpson on the fine path vs on every other point: Richardson estimate of the
    # quadrature error is |S_h - S_2h|/15; both must be far below the 1e-6 tolerance.
    for k in range(8, n + 1, 8):
        w_h = simpson(dw[: k + 1], x=lam[: k + 1])
        w_2h = simpson(dw[: k + 1 : 2], x=lam[: k + 1 : 2])
        assert abs(w_h - w_2h) / 15 < 1e-7 * u[k]
        assert w_h == pytest.approx(u[k], rel=1e-6)
    # dU/dlambda by central differences, O(h^2) ~ (1/48)^2 relative: 1e-3 tolerance
    dudl = (u[2:] - u[:-2]) / (2.0 / n)
    assert np.allclose(dudl, dw[1:-1], rtol=1e-3, atol=1e-3 * dw.max())
    # the secant stiffness changes along the path (geometric nonlinearity is active)
    k_sec = m[1:] / (theta * lam[1:])
    assert abs(k_sec[-1] / k_sec[0] - 1.0) > 1e-3


def test_end_moment_energy_closed_form() -> None:
    # Pure bending to a half circle: U = E I theta^2/(2 L) with theta = M L/(E I) (exact);
    # the shallow-arch axial term vanishes at equilibrium (N = 0), so U is exact to ~1e-8.
    model = cantilever(16)
    m_half = np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(17, clamped=[0], forces={16: [0, 0, 0, 0, -m_half, 0]})
    res = solve_frame_nonlinear(model, lc, n_steps=4, options=OPT)
    for step in res.steps:
        th = np.pi * step.load_factor
        assert step.strain_energy == pytest.approx(E * SEC.Iy * th**2 / (2 * L), rel=1e-8)
