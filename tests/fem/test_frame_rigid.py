"""Rigid links and rigid bodies: exact kinematics, linear and nonlinear."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexure.fem import (
    FrameLoadCase,
    FrameModel,
    FrameNewtonOptions,
    ModelError,
    rotvec_to_matrix,
    solve_frame,
    solve_frame_nonlinear,
)
from tests.fem.test_frame_helpers import SEC, E, G, L, cantilever


def _with_arm(offset: np.ndarray, n: int = 8) -> FrameModel:
    """Cantilever 0..n along x plus node n+1 rigidly attached to the tip at tip + offset."""
    base = cantilever(n)
    nodes = np.vstack([base.nodes, base.nodes[n] + offset])
    return FrameModel(
        nodes, base.elements, SEC, E, G, orientation=(0, 0, 1), rigid_links=[(n, n + 1)]
    )


def test_force_through_rigid_offset_linear() -> None:
    # Lateral force F (y) at the end of a rigid arm e (z) on a cantilever tip: the arm adds a
    # torque -e F about x, so u_y(arm end) = F L^3/(3 E Iz) + e^2 F L/(G J) (beam theory;
    # exact for the element).
    e, f = 2e-4, 1e-3
    model = _with_arm(np.array([0.0, 0.0, e]))
    res = solve_frame(model, FrameLoadCase.create(10, clamped=[0], forces={9: [0, f, 0, 0, 0, 0]}))
    ref = f * L**3 / (3 * E * SEC.Iz) + e**2 * f * L / (G * SEC.J)
    assert res.displacements[9, 1] == pytest.approx(ref, rel=1e-9)
    assert res.displacements[8, 3] == pytest.approx(-e * f * L / (G * SEC.J), rel=1e-9)
    assert np.allclose(res.displacements[9, 3:], res.displacements[8, 3:], rtol=1e-14)


def test_end_moment_through_rigid_arm_nonlinear() -> None:
    # A moment applied at the far end of a rigid arm is still a pure end moment: the beam
    # rolls into the exact circle and the arm end sits at tip + R_tip r0 (exact kinematics).
    r0 = np.array([1e-4, 2e-4, -1e-4])
    model = _with_arm(r0, n=16)
    m = np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(18, clamped=[0], forces={17: [0, 0, 0, 0, -m, 0]})
    res = solve_frame_nonlinear(model, lc, n_steps=4)
    tip = res.final.positions[16]
    assert np.allclose(tip, [0, 0, 2 * L / np.pi], atol=1e-4 * L)  # verification.md
    r_tip = res.final.rotations[16]
    assert np.allclose(res.final.positions[17], tip + r_tip @ r0, rtol=0, atol=1e-15)
    assert np.array_equal(res.final.rotations[17], r_tip)


@settings(max_examples=6, deadline=None)
@given(
    axis=st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1),
    angle=st.floats(0.1, 2.5),
)
def test_prescribed_master_moves_attached_beam_rigidly(
    axis: tuple[float, ...], angle: float
) -> None:
    # A beam hanging from a rigid link whose master gets a large prescribed rotation (no
    # other support): the whole beam moves rigidly, x = X_m + R (X - X_m), zero strain energy.
    base = cantilever(6)
    nodes = np.vstack([[-3e-4, 1e-4, 2e-4], base.nodes])  # node 0: master, off the beam
    el = base.elements + 1
    model = FrameModel(nodes, el, SEC, E, G, orientation=(0, 0, 1), rigid_links=[(0, 1)])
    theta = angle * np.asarray(axis) / np.linalg.norm(axis)
    lc = FrameLoadCase.create(8, prescribed={0: np.r_[0.0, 0.0, 0.0, theta]})
    res = solve_frame_nonlinear(model, lc, n_steps=2)
    r = rotvec_to_matrix(theta)
    assert np.allclose(res.final.positions, nodes[0] + (nodes - nodes[0]) @ r.T, atol=1e-12 * L)
    assert res.final.strain_energy < 1e-20
    assert np.allclose(res.final.rotations, r, atol=1e-12)


def test_rigid_body_set_and_chains() -> None:
    # Cantilever whose last three nodes are declared one rigid body (master: node 6) under a
    # tip force: identical to the cantilever of length 0.6 L carrying the force at the arm.
    base = cantilever(8)
    model = FrameModel(
        base.nodes, base.elements, SEC, E, G, orientation=(0, 0, 1), rigid_bodies=[[6, 7, 8]]
    )
    f = 1e-4
    res = solve_frame(model, FrameLoadCase.create(9, clamped=[0], forces={8: [0, 0, f, 0, 0, 0]}))
    a, b = 0.75 * L, 0.25 * L  # flexible part, rigid arm
    ei = E * SEC.Iy
    ref = f * a**3 / (3 * ei) + f * b * a**2 / (2 * ei) + (f * a**2 / (2 * ei) + f * b * a / ei) * b
    assert res.displacements[8, 2] == pytest.approx(ref, rel=1e-9)
    # chained links (8 -> 7 -> 6) resolve to the same answer
    chain = FrameModel(
        base.nodes, base.elements, SEC, E, G, orientation=(0, 0, 1), rigid_links=[(6, 7), (7, 8)]
    )
    res2 = solve_frame(chain, FrameLoadCase.create(9, clamped=[0], forces={8: [0, 0, f, 0, 0, 0]}))
    assert np.allclose(res2.displacements, res.displacements, rtol=1e-12, atol=1e-20)
    # nonlinear with the same rigid body: small load gives the linear answer
    nl = solve_frame_nonlinear(
        model,
        FrameLoadCase.create(9, clamped=[0], forces={8: [0, 0, 1e-4 * f, 0, 0, 0]}),
        [1.0],
        options=FrameNewtonOptions(force_tol=1e-12),
    )
    assert nl.final.positions[8, 2] == pytest.approx(1e-4 * ref, rel=1e-6)


def test_rigid_link_errors() -> None:
    base = cantilever(2)
    with pytest.raises(ModelError):
        FrameModel(base.nodes, base.elements, SEC, E, G, rigid_links=[(1, 2), (2, 1)])
    with pytest.raises(ModelError):
        FrameModel(base.nodes, base.elements, SEC, E, G, rigid_links=[(0, 2), (1, 2)])
    model = FrameModel(base.nodes, base.elements, SEC, E, G, rigid_links=[(1, 2)])
    with pytest.raises(ModelError):  # supports on a slave
        solve_frame(model, FrameLoadCase.create(3, clamped=[0, 2]))
