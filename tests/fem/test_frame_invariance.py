"""Objectivity: a rigidly moved network has the same stiffness and stresses, linear and nonlinear.

Reference: the model itself in its original placement (frame indifference of the continuum
problem; a correct co-rotational element inherits it exactly, Crisfield 1997 §17.1).
Tolerance 1e-10 relative: the solutions differ only by round-off, amplified by the
condition number of the axially stiff beams (~1e8) times eps ~ 2e-16... in practice <1e-12.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexure.fem import FrameNewtonOptions, frame_stresses, solve_frame, solve_frame_nonlinear
from tests.fem.test_frame_helpers import random_rotation, rotation_case, zigzag

AXIS = np.array([1.0, 0.0, 0.0])
TIGHT = FrameNewtonOptions(force_tol=1e-12, disp_tol=1e-12)


def _linear(q: np.ndarray, c: np.ndarray) -> tuple[float, float, np.ndarray]:
    model, master, clamped = zigzag(q, c)
    theta = 1e-3 * (q @ AXIS)
    res = solve_frame(model, rotation_case(model, master, clamped, theta))
    k = (q @ AXIS) @ res.reactions[master, 3:] / 1e-3
    peak = frame_stresses(model, res).peak_value
    return float(k), float(peak), res.displacements


def _nonlinear(q: np.ndarray, c: np.ndarray) -> tuple[float, float, np.ndarray, float]:
    model, master, clamped = zigzag(q, c)
    theta = np.pi / 3 * (q @ AXIS)
    res = solve_frame_nonlinear(
        model, rotation_case(model, master, clamped, theta), n_steps=4, options=TIGHT
    )
    m = (q @ AXIS) @ res.final.reactions[master, 3:]
    st_ = frame_stresses(model, res.final)
    return float(m), float(st_.peak_value), res.final.positions, float(res.final.strain_energy)


@pytest.fixture(scope="module")
def reference_nonlinear() -> tuple[float, float, np.ndarray, float]:
    return _nonlinear(np.eye(3), np.zeros(3))


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), shift=st.floats(-0.05, 0.05))
def test_linear_invariance(seed: int, shift: float) -> None:
    k0, s0, u0 = _linear(np.eye(3), np.zeros(3))
    q = random_rotation(np.random.default_rng(seed))
    k1, s1, u1 = _linear(q, np.array([shift, -2 * shift, 0.5]))
    assert k1 == pytest.approx(k0, rel=1e-10)
    assert s1 == pytest.approx(s0, rel=1e-10)
    assert np.allclose(u1[:, :3], u0[:, :3] @ q.T, rtol=0, atol=1e-10 * np.abs(u0[:, :3]).max())


@settings(max_examples=3, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_nonlinear_invariance(
    seed: int, reference_nonlinear: tuple[float, float, np.ndarray, float]
) -> None:
    m0, s0, x0, u0 = reference_nonlinear
    q = random_rotation(np.random.default_rng(seed))
    c = np.array([0.01, 0.02, -0.03])
    m1, s1, x1, u1 = _nonlinear(q, c)
    assert m1 == pytest.approx(m0, rel=1e-10)
    assert s1 == pytest.approx(s0, rel=1e-10)
    assert u1 == pytest.approx(u0, rel=1e-10)
    assert np.allclose(x1, x0 @ q.T + c, rtol=0, atol=1e-10 * 1e-3)
