"""Modal analysis against Euler-Bernoulli closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from flexure.fem import (
    FrameLoadCase,
    FramePointMass,
    frame_modes,
    solve_frame_nonlinear,
)
from tests.fem.test_frame_helpers import RHO, SEC, E, L, cantilever


def _f1(ei: float) -> float:
    """First cantilever frequency, (1.875104^2 / 2 pi) sqrt(E I/(rho A L^4)) (verification.md)."""
    return 1.875104**2 / (2 * np.pi) * np.sqrt(ei / (RHO * SEC.area * L**4))


def test_cantilever_first_frequencies() -> None:
    model = cantilever(20)
    lc = FrameLoadCase.create(21, clamped=[0])
    f_out, f_in = _f1(E * SEC.Iy), _f1(E * SEC.Iz)
    # Default consistent mass includes rotary inertia (Rayleigh beam): lower by
    # ~(r/L)^2-order, 2.8e-4 here; within the 0.5 % asked for.
    full = frame_modes(model, lc, n_modes=1)
    assert full.frequencies[0] == pytest.approx(f_out, rel=5e-3)
    assert full.frequencies[0] < f_out
    # Euler-Bernoulli mass: 20 cubic elements converge to ~1e-7 (1.875104 has 7 digits)
    res = frame_modes(model, lc, n_modes=4, rotary_inertia=False)
    assert res.frequencies[0] == pytest.approx(f_out, rel=1e-6)
    assert f_in in [pytest.approx(f, rel=1e-5) for f in res.frequencies]
    # second out-of-plane bending mode: beta_2 L = 4.694091
    f2 = (4.694091 / 1.875104) ** 2 * f_out
    assert f2 in [pytest.approx(f, rel=1e-4) for f in res.frequencies]
    # mass normalisation and mode shape (tip moves out of plane)
    assert abs(res.modes[0, 20, 2]) > 10 * abs(res.modes[0, 20, 1])


def test_dense_and_sparse_paths_agree() -> None:
    model = cantilever(30)
    lc = FrameLoadCase.create(31, clamped=[0])
    d = frame_modes(model, lc, n_modes=5)
    s = frame_modes(model, lc, n_modes=5, dense_limit=10)
    assert np.allclose(d.frequencies, s.frequencies, rtol=1e-9)
    # The ARPACK path is repeatable bit for bit (seeded start vector) and both paths
    # fix the sign of each mode the same way (largest component positive): the shapes
    # agree.  The cantilever's two bending planes have equal frequencies only for a
    # square section; SEC is not square, so every mode is simple and its shape unique.
    again = frame_modes(model, lc, n_modes=5, dense_limit=10)
    assert np.array_equal(s.frequencies, again.frequencies)
    assert np.array_equal(s.modes, again.modes)
    assert np.allclose(d.modes, s.modes, rtol=1e-6, atol=1e-6 * np.abs(d.modes).max())


def test_tip_mass_exact_and_rayleigh() -> None:
    # Cantilever with tip mass M_t = mu m_beam: exact frequency equation (Euler-Bernoulli)
    # 1 + cos(bL) cosh(bL) + mu bL (cos(bL) sinh(bL) - sin(bL) cosh(bL)) = 0 (e.g. Blevins,
    # Formulas for Natural Frequency and Mode Shape, table 8-8), and Rayleigh's estimate
    # f = (1/2 pi) sqrt(3 E I / (L^3 (M_t + 33/140 m_beam))).
    mu = 2.0
    m_beam = RHO * SEC.area * L
    model = cantilever(20)
    res = frame_modes(
        model,
        FrameLoadCase.create(21, clamped=[0]),
        n_modes=1,
        point_masses=[FramePointMass(20, mu * m_beam, inertia=(0.0, 0.0, 0.0))],
        rotary_inertia=False,  # the closed form is Euler-Bernoulli
    )

    def eq(bl: float) -> float:
        c, s, ch, sh = np.cos(bl), np.sin(bl), np.cosh(bl), np.sinh(bl)
        return 1 + c * ch + mu * bl * (c * sh - s * ch)

    bl = brentq(eq, 0.3, 1.875104)
    ei = E * SEC.Iy
    f_exact = bl**2 / (2 * np.pi) * np.sqrt(ei / (RHO * SEC.area * L**4))
    f_rayleigh = np.sqrt(3 * ei / (L**3 * (mu * m_beam + 33 / 140 * m_beam))) / (2 * np.pi)
    assert res.frequencies[0] == pytest.approx(f_exact, rel=1e-6)
    assert res.frequencies[0] == pytest.approx(f_rayleigh, rel=5e-3)  # Rayleigh is an upper bound
    assert res.frequencies[0] <= f_rayleigh


def test_massless_beam_tip_mass_and_rotary_inertia() -> None:
    # rho = 0: only the point mass; f = sqrt(3 E I/(L^3 M))/(2 pi) exactly (singular M).
    model = cantilever(4, rho=0.0)
    mass = 1e-6
    res = frame_modes(
        model,
        FrameLoadCase.create(5, clamped=[0]),
        n_modes=1,
        point_masses=[FramePointMass(4, mass)],
    )
    assert res.frequencies[0] == pytest.approx(
        np.sqrt(3 * E * SEC.Iy / (L**3 * mass)) / (2 * np.pi), rel=1e-10
    )
    # torsion with a rotary inertia J_r about x: f = sqrt(G J/(L J_r))/(2 pi)
    from tests.fem.test_frame_helpers import G

    jr = 1e-14
    lc = FrameLoadCase.create(5, clamped=[0], fixed={4: [0, 1, 2, 4, 5]})
    res = frame_modes(
        model, lc, n_modes=1, point_masses=[FramePointMass(4, 0.0, np.diag([jr, 0, 0]))]
    )
    assert res.frequencies[0] == pytest.approx(
        np.sqrt(G * SEC.J / (L * jr)) / (2 * np.pi), rel=1e-10
    )


def test_prestressed_state_modes() -> None:
    # About the undeformed state (load factor 0) the tangent modes equal the linear ones.
    model = cantilever(10)
    lc = FrameLoadCase.create(11, clamped=[0], forces={10: [1e-3, 0, 0, 0, 0, 0]})
    st0 = solve_frame_nonlinear(model, lc, [0.0]).final
    lin = frame_modes(model, lc, n_modes=3)
    pre = frame_modes(model, lc, n_modes=3, state=st0)
    assert np.allclose(lin.frequencies, pre.frequencies, rtol=1e-10)
    # axial tension stiffens bending: frequencies rise
    st1 = solve_frame_nonlinear(model, lc, [1.0]).final
    assert frame_modes(model, lc, n_modes=1, state=st1).frequencies[0] > lin.frequencies[0]


def test_point_masses_on_rigid_arm_slaves() -> None:
    # Massless cantilever with a rigid cross arm at the tip carrying masses m at +-r (local
    # y): torsion sees the rotary inertia 2 m r^2 (f = sqrt(G J/(L 2 m r^2))/2 pi) and
    # out-of-plane bending the mass 2 m (f = sqrt(3 E Iy/(2 m L^3))/2 pi), exactly (beam
    # theory, decoupled by symmetry).
    from flexure.fem import FrameModel
    from tests.fem.test_frame_helpers import G

    base = cantilever(4, rho=0.0)
    r, mass = 3e-4, 1e-7
    nodes = np.vstack([base.nodes, base.nodes[4] + [0, r, 0], base.nodes[4] - [0, r, 0]])
    model = FrameModel(
        nodes, base.elements, SEC, E, G, rho=0.0, orientation=(0, 0, 1), rigid_bodies=[[4, 5, 6]]
    )
    res = frame_modes(
        model,
        FrameLoadCase.create(7, clamped=[0]),
        n_modes=4,
        point_masses=[FramePointMass(5, mass), FramePointMass(6, mass)],
    )
    f_t = np.sqrt(G * SEC.J / (L * 2 * mass * r**2)) / (2 * np.pi)
    f_b = np.sqrt(3 * E * SEC.Iy / (2 * mass * L**3)) / (2 * np.pi)
    assert f_t in [pytest.approx(f, rel=1e-9) for f in res.frequencies]
    assert f_b in [pytest.approx(f, rel=1e-9) for f in res.frequencies]
