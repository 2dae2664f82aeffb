"""Stress recovery for rectangular sections against beam theory (Timoshenko & Goodier §109)."""

from __future__ import annotations

import numpy as np
import pytest

from flexure.fem import (
    FRAME_SECTION_POINTS,
    FrameLoadCase,
    FrameNewtonOptions,
    ModelError,
    frame_stresses,
    solve_frame,
    solve_frame_nonlinear,
)
from tests.fem.test_frame_helpers import SEC, E, L, cantilever, zigzag

NAMES = [p[0] for p in FRAME_SECTION_POINTS]
B, H = SEC.width, SEC.thickness


def _solve(forces: list[float], n: int = 8):  # type: ignore[no-untyped-def]
    model = cantilever(n)
    res = solve_frame(model, FrameLoadCase.create(n + 1, clamped=[0], forces={n: forces}))
    return model, res


def test_bending_peak_at_root_corner() -> None:
    # Tip force P (+z): root moment P L, sigma = -P L (h/2)/Iy at the +z corners (an upward
    # loaded cantilever curves concave up: compression on top at the root), zero at the tip;
    # von Mises = |sigma| at the corners.
    p = 1e-4
    model, res = _solve([0, 0, p, 0, 0, 0])
    st = frame_stresses(model, res, n_points=3)
    s_ref = p * L * (H / 2) / SEC.Iy
    assert st.peak_value == pytest.approx(s_ref, rel=1e-9)
    assert st.peak_element == 0 and st.peak_xi == 0.0 and st.peak_distance == 0.0
    assert st.peak_point.startswith("corner")
    assert st.sigma[0, 0, NAMES.index("corner +y+z")] == pytest.approx(-s_ref, rel=1e-9)
    assert st.sigma[0, 0, NAMES.index("corner +y-z")] == pytest.approx(s_ref, rel=1e-9)
    assert abs(st.peak_position[0]) < 1e-15 and abs(abs(st.peak_position[2]) - H / 2) < 1e-15
    assert abs(abs(st.peak_position[1]) - B / 2) < 1e-15
    # linear moment along the beam: mid-element station of element 3 at x = 3.5 L/8
    assert st.sigma[3, 1, 0] == pytest.approx(-s_ref * (1 - 3.5 / 8), rel=1e-9)
    assert np.allclose(st.sigma[-1, -1], 0.0, atol=1e-9 * s_ref)
    assert st.element_max[0] == st.peak_value


def test_torsion_shear_points() -> None:
    # Saint-Venant: tau = T/(alpha a b^2) at mid long sides (here z = +-h/2, as b > h),
    # T/(alpha_short a b^2) at mid short sides, 0 at corners; von Mises sqrt(3) tau_max.
    t = 1e-7
    model, res = _solve([0, 0, 0, t, 0, 0])
    st = frame_stresses(model, res)
    tl, ts = SEC.torsion_shear_stress(t)
    tau = np.linalg.norm(st.tau[2, 0], axis=-1)
    assert tau[NAMES.index("mid side +z")] == pytest.approx(tl, rel=1e-9)
    assert tau[NAMES.index("mid side -y")] == pytest.approx(ts, rel=1e-9)
    assert np.all(tau[:4] == 0.0)
    assert st.peak_value == pytest.approx(np.sqrt(3) * tl, rel=1e-9)
    assert st.peak_point in ("mid side +z", "mid side -z")


def test_axial_plus_bending_and_transverse_shear() -> None:
    n_ax, p = 1e-2, 2e-5
    model, res = _solve([n_ax, p, 0, 0, 0, 0])
    st = frame_stresses(model, res, transverse_shear=True)
    # in-plane bending about z: sigma = N/A - Mz y/Iz, |Mz| = p L at the root
    s_ref = n_ax / SEC.area + p * L * (B / 2) / SEC.Iz
    assert st.peak_value == pytest.approx(s_ref, rel=1e-9)
    # Jourawski: tau_xy = 1.5 V/A on the neutral axis (mid side z = +-h/2 for shear along y)
    tau_xy = st.tau[4, 0, NAMES.index("mid side +z"), 0]
    assert abs(tau_xy) == pytest.approx(1.5 * p / SEC.area, rel=1e-9)


def test_nonlinear_pure_bending_stress_is_uniform() -> None:
    # Half circle under end moment M: every section carries M exactly, sigma = M (h/2)/Iy,
    # N = 0 (equilibrium): compare with 1e-7 (the solver tolerance, tightened here).
    n = 16
    model = cantilever(n)
    m = np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(n + 1, clamped=[0], forces={n: [0, 0, 0, 0, -m, 0]})
    res = solve_frame_nonlinear(model, lc, n_steps=4, options=FrameNewtonOptions(force_tol=1e-11))
    st = frame_stresses(model, res.final, n_points=3)
    s_ref = m * (H / 2) / SEC.Iy
    assert np.allclose(st.element_max, s_ref, rtol=1e-7)
    assert np.allclose(st.resultants[:, :, 0], 0.0, atol=1e-7 * m / H)
    assert np.allclose(np.abs(st.resultants[:, :, 4]), m, rtol=1e-7)
    # peak point lies on the rolled-up beam: distance h/2 (and b/2) off the centre line
    x = st.peak_position
    radius = L / np.pi
    centre = np.array([0.0, 0.0, radius])
    assert abs(np.linalg.norm((x - centre)[[0, 2]]) - radius) <= H / 2 + 1e-9


def test_nonlinear_small_load_matches_linear() -> None:
    model, master, clamped = zigzag()
    theta = 1e-5
    lc = FrameLoadCase.create(
        model.n_nodes, clamped=clamped, prescribed={master: [0, 0, 0, theta, 0, 0]}
    )
    lin = frame_stresses(model, solve_frame(model, lc))
    nl = frame_stresses(
        model,
        solve_frame_nonlinear(model, lc, [1.0], options=FrameNewtonOptions(force_tol=1e-12)).final,
    )
    assert nl.peak_value == pytest.approx(lin.peak_value, rel=1e-4)  # O(theta) nonlinearity
    # The peak sits on the same element, or on one the symmetry makes equally stressed
    # (a tie broken by round-off).
    assert lin.element_max[nl.peak_element] == pytest.approx(lin.peak_value, rel=1e-4)


def test_needs_rectangular_sections() -> None:
    from flexure.fem import FrameModel, GeneralSection

    model = FrameModel(
        np.array([[0, 0, 0], [L, 0, 0.0]]), np.array([[0, 1]]), GeneralSection(1, 1, 1, 1), E, E
    )
    res = solve_frame(model, FrameLoadCase.create(2, clamped=[0]))
    with pytest.raises(ModelError):
        frame_stresses(model, res)
