"""Linear statics: closed-form cantilever cases (Euler-Bernoulli and Timoshenko beam theory)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure.fem import (
    FrameLoadCase,
    FrameModel,
    GeneralSection,
    ModelError,
    RectangularSection,
    solve_frame,
)
from tests.fem.test_frame_helpers import SEC, E, G, L, cantilever, random_rotation


def _j_series(a: float, b: float) -> float:
    """Saint-Venant J of a rectangle, T&G §109 series summed directly (independent of fem)."""
    a, b = max(a, b), min(a, b)
    s = math.fsum(math.tanh(n * math.pi * a / (2 * b)) / n**5 for n in range(1, 20001, 2))
    return (1.0 - 192.0 / math.pi**5 * b / a * s) / 3.0 * a * b**3


@pytest.mark.parametrize("rotated", [False, True])
def test_cantilever_tip_closed_forms(rotated: bool) -> None:
    # Tip extension PL/EA, bending PL^3/(3EI) in both planes, twist TL/(GJ), exact for the
    # cubic beam element (Przemieniecki §5.6): relative error <= 1e-8 (round-off ~1e-12).
    q = random_rotation(np.random.default_rng(3)) if rotated else np.eye(3)
    c = np.array([0.3, -0.2, 0.1]) if rotated else np.zeros(3)
    model = cantilever(8, q=q, c=c)
    p, t = 2e-3, 3e-7
    f_local = np.array([p, p, p, t, 0.0, 0.0])
    f = np.r_[q @ f_local[:3], q @ f_local[3:]]
    res = solve_frame(model, FrameLoadCase.create(model.n_nodes, clamped=[0], forces={8: f}))
    u = res.displacements[8]
    ul, rl = q.T @ u[:3], q.T @ u[3:]
    b, h = SEC.width, SEC.thickness
    area, iy, iz = b * h, b * h**3 / 12, h * b**3 / 12
    j = _j_series(b, h)
    assert ul[0] == pytest.approx(p * L / (E * area), rel=1e-8)
    assert ul[1] == pytest.approx(p * L**3 / (3 * E * iz), rel=1e-8)  # in-plane (width) bending
    assert ul[2] == pytest.approx(p * L**3 / (3 * E * iy), rel=1e-8)  # out-of-plane bending
    assert rl[0] == pytest.approx(t * L / (G * j), rel=1e-8)
    # reactions balance the load, and U = F.u / 2 (Clapeyron)
    assert np.allclose(res.reactions[0, :3], -f[:3], rtol=1e-10, atol=1e-16)
    assert res.strain_energy == pytest.approx(0.5 * f @ u, rel=1e-10)


def test_timoshenko_option() -> None:
    # Timoshenko cantilever: tip deflection P L^3/(3 E I) + P L/(kappa G A), exact for the
    # shear-flexible element with Phi = 12 E I/(kappa G A L^2) (Przemieniecki eq. 5.115).
    sec = RectangularSection(1e-4, 2e-4)  # stubby so that shear matters
    model = cantilever(5, length=4e-4, section=sec, shear_deformation=True)
    p = 1e-3
    res = solve_frame(model, FrameLoadCase.create(6, clamped=[0], forces={5: [0, 0, p, 0, 0, 0]}))
    ka = sec.shear_coefficient * sec.area
    ref = p * 4e-4**3 / (3 * E * sec.Iy) + p * 4e-4 / (G * ka)
    assert res.displacements[5, 2] == pytest.approx(ref, rel=1e-10)


def test_prescribed_displacement_and_rotation() -> None:
    # Propped/guided cases: tip deflection d prescribed -> reaction 3EId/L^3; tip rotation t
    # prescribed (translations free) -> reaction moment E I t / L (pure bending).
    model = cantilever(6)
    iy = SEC.Iy
    d = 1e-6
    res = solve_frame(
        model,
        FrameLoadCase.create(7, clamped=[0], prescribed={6: [np.nan, np.nan, d] + [np.nan] * 3}),
    )
    assert res.reactions[6, 2] == pytest.approx(3 * E * iy * d / L**3, rel=1e-9)
    assert res.displacements[6, 2] == d
    th = 1e-3
    res = solve_frame(
        model, FrameLoadCase.create(7, clamped=[0], prescribed={6: [np.nan] * 4 + [th, np.nan]})
    )
    # positive ry bends w negative: moment reaction +E I th / L about y
    assert res.reactions[6, 4] == pytest.approx(E * iy * th / L, rel=1e-9)
    assert res.displacements[6, 2] == pytest.approx(-th * L / 2, rel=1e-9)
    assert res.strain_energy == pytest.approx(0.5 * E * iy * th**2 / L, rel=1e-9)


def test_general_section_and_errors() -> None:
    sec = GeneralSection(area=1e-8, Iy=2e-20, Iz=3e-20, J=1e-20)
    nodes = np.array([[0, 0, 0], [0, 0, L]], dtype=float)  # along z: default orientation x
    model = FrameModel(nodes, np.array([[0, 1]]), sec, E, G)
    res = solve_frame(
        model, FrameLoadCase.create(2, clamped=[0], forces={1: [0, 0, 1e-3, 0, 0, 0]})
    )
    assert res.displacements[1, 2] == pytest.approx(1e-3 * L / (E * 1e-8), rel=1e-12)
    with pytest.raises(ModelError):  # unsupported: singular
        solve_frame(model, FrameLoadCase.create(2, forces={1: [1, 0, 0, 0, 0, 0]}))
    with pytest.raises(ModelError):
        FrameModel(nodes, np.array([[0, 0]]), sec, E, G)
    with pytest.raises(ModelError):
        FrameModel(nodes, np.array([[0, 1]]), sec, E, G, orientation=(0, 0, 1))
    with pytest.raises(ModelError):
        FrameModel(nodes, np.array([[0, 2]]), sec, E, G)
    with pytest.raises(ModelError):
        solve_frame(model, FrameLoadCase.create(3))


def test_200_elements_tip_deflection() -> None:
    # Cantilever tip load: w = P L^3 / (3 E I) (Euler-Bernoulli, exact for cubic elements).
    # (Its speed is measured in bench/bench_frame.py.)
    model = cantilever(200)
    lc = FrameLoadCase.create(201, clamped=[0], forces={200: [0, 1e-3, 1e-3, 0, 0, 0]})
    res = solve_frame(model, lc)
    assert res.displacements[200, 2] == pytest.approx(1e-3 * L**3 / (3 * E * SEC.Iy), rel=1e-7)


def test_mechanisms_are_reported() -> None:
    # A free-floating beam and a beam with an unconnected node: both singular.
    from flexure.fem import solve_frame_nonlinear

    model = cantilever(3)
    with pytest.raises(ModelError):
        solve_frame(model, FrameLoadCase.create(4, fixed={0: [0, 1, 2]}))  # rotations free
    with pytest.raises(ModelError):
        solve_frame_nonlinear(model, FrameLoadCase.create(4, fixed={0: [0, 1, 2, 3, 4]}))
    nodes = np.vstack([model.nodes, [[5 * L, 0, 0]]])
    loose = FrameModel(nodes, model.elements, SEC, E, G)
    with pytest.raises(ModelError):
        solve_frame(loose, FrameLoadCase.create(5, clamped=[0]))
