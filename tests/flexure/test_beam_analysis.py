"""Beam-network analysis of pivots against closed forms, published layout data and invariances."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import simpson
from scipy.spatial.transform import Rotation

import flexure
from flexure import AnalysisOptions, BeamModelOptions, LeafPivot, fem

FAST = AnalysisOptions(n_modes=0, drift=False)


def _rect_J(a: float, b: float) -> float:
    # Saint-Venant series, Timoshenko & Goodier sec. 109 (verification.md), written out here
    # independently of fem's implementation.
    n = np.arange(1, 200, 2)
    beta = (1 - 192 / np.pi**5 * (b / a) * np.sum(np.tanh(n * np.pi * a / (2 * b)) / n**5)) / 3
    return float(beta * a * b**3)


def test_torsion_bar_is_GJ_over_L() -> None:
    d = flexure.preset("torsion-bar")
    m = d.material
    r = flexure.analyze(d, options=FAST)
    exact = m.shear_modulus * _rect_J(d.width, d.thickness) / d.length
    # Exact for the element (uniform torsion): 1e-8 relative.
    assert r.stiffness_linear == pytest.approx(exact, rel=1e-8)


def test_bending_leaf_about_its_mid_point_is_EI_over_L() -> None:
    # A cantilever whose free end turns by theta about an axis at L/2 (end deflection
    # theta L / 2) carries M = 4EI/L theta - 6EI/L^2 theta L/2 = EI/L theta and no shear
    # force (slope-deflection equations): k_t = E I / L exactly.
    d = flexure.preset("bending-leaf")
    m = d.material
    r = flexure.analyze(d, options=FAST)
    exact = m.youngs_modulus * d.width * d.thickness**3 / 12 / d.length
    assert r.stiffness_linear == pytest.approx(exact, rel=1e-8)


def test_serpentine_with_rigid_connectors_is_beams_in_series() -> None:
    # Every beam's mid-point on the axis (centred layout) and rigid connectors: each beam
    # is bent by a pure moment and turns 1/n of the stroke, so k_t = m E I / (n L).
    d = flexure.bhushan_tomlin()
    r = flexure.analyze(d, BeamModelOptions(rigid_connectors=True), FAST)
    ei = d.material.youngs_modulus * d.beam_width * d.thickness**3 / 12
    assert r.stiffness_linear == pytest.approx(d.n_branches * ei / (d.n_beams * d.beam_length),
                                               rel=1e-8)


def test_paper_pivot_matches_paper_and_layout_notes() -> None:
    d = flexure.bhushan_tomlin()
    r = flexure.analyze(d, options=FAST)
    # Paper (Bhushan & Tomlin, sec. II-B): k_t ~ 20 uN*m/rad, 60 deg at ~20 uN*m (they
    # round 60 deg to 1 rad); pivot-layout-notes.md: CalculiX gives "close to 20".
    assert r.stiffness_linear == pytest.approx(20e-6, rel=0.10)
    assert r.torque_at_max == pytest.approx(20e-6, rel=0.10)
    # The peak is in the connectors, twisted by the branch torque T/2: von Mises
    # sqrt(3) tau_max with tau_max = T / (alpha a b^2) (Timoshenko & Goodier sec. 109,
    # alpha from the series for a = connector extent, b = t); 2 % for the stress
    # concentration-free beam model.
    a_, b_ = d.connector_length, d.thickness
    n = np.arange(1, 200, 2)
    lam = n * np.pi * a_ / (2 * b_)
    beta = (1 - 192 / np.pi**5 * (b_ / a_) * np.sum(np.tanh(lam) / n**5)) / 3
    sech = 2 * np.exp(-lam) / (1 + np.exp(-2 * lam))  # 1 / cosh without overflow
    alpha = beta / (1 - 8 / np.pi**2 * np.sum(sech / n**2))
    tau = (r.torque_at_max / 2) / (alpha * a_ * b_**2)
    assert r.peak_von_mises == pytest.approx(math.sqrt(3) * tau, rel=0.02)
    # The beams bend less than E t theta / (2 L) at 60/8 deg = 0.48 GPa
    # (pivot-layout-notes.md) because the connectors take part of the rotation.
    sigma = d.material.youngs_modulus * d.thickness * math.radians(7.5) / (2 * d.beam_length)
    beams = r.stress_field.values[flexure.build_beam_model(d).beam_elements]
    assert 0.7 * sigma < beams.max() < sigma
    assert r.peak_von_mises < 0.8e9


def test_offset_layout_is_about_2_6_times_stiffer() -> None:
    # pivot-layout-notes.md (CalculiX hex20, converged to 0.1 %): the offset layout
    # (beams at 0.2-1.2 mm, mirrored y -> -y) is "about 2.6 times stiffer".
    centred = flexure.analyze(flexure.bhushan_tomlin(), options=FAST).stiffness_linear
    offset = flexure.analyze(flexure.preset("bhushan-tomlin-offset"), options=FAST)
    assert offset.stiffness_linear / centred == pytest.approx(2.6, rel=0.1)


def test_single_centred_beam_layouts_differ_by_five() -> None:
    # pivot-layout-notes.md: "For a single centred beam (n = 1) the two layouts differ by a
    # factor of 5" (beam turning about its mid-point vs. about a point L/2 + 0.2 mm away).
    base = dataclasses.replace(flexure.bhushan_tomlin(), n_beams=1)
    k_c = flexure.analyze(base, options=FAST).stiffness_linear
    k_o = flexure.analyze(dataclasses.replace(base, layout="offset"), options=FAST)
    assert k_o.stiffness_linear / k_c == pytest.approx(5.0, rel=0.15)


def test_convergence_with_elements_per_beam() -> None:
    # Linear k_t is exact for any number of Hermite elements (end-loaded beams); the
    # nonlinear torque at 60 deg converges at second order in the element size
    # (co-rotational discretisation of the rotation field).  Reported, then checked.
    d = flexure.bhushan_tomlin()
    ns = [2, 4, 8, 16]
    # Newton tolerances well below the finest difference (8 -> 16 elements: ~7e-10 of T),
    # so that the observed order is the discretisation's, not the solver's noise.
    tight = dataclasses.replace(FAST, newton=fem.FrameNewtonOptions(force_tol=1e-12,
                                                                    disp_tol=1e-12))
    res = [flexure.analyze(d, BeamModelOptions(elements_per_beam=n), tight) for n in ns]
    k = np.array([r.stiffness_linear for r in res])
    t = np.array([r.torque_at_max for r in res])
    print("\nelements/beam   k_t (uN*m/rad)     T(60 deg) (uN*m)")
    for n, ki, ti in zip(ns, k, t, strict=True):
        print(f"{n:8d}   {ki * 1e6:.12f}   {ti * 1e6:.12f}")
    assert np.ptp(k) / k[0] < 1e-9
    diffs = np.abs(np.diff(t))
    orders = np.log2(diffs[:-1] / diffs[1:])
    print("observed orders of T(60 deg):", orders)
    assert np.all(orders > 1.5)
    # Richardson extrapolation: 8 elements (the default) is within 1e-6 of the limit.
    limit = t[-1] + (t[-1] - t[-2]) / 3
    assert abs(t[2] / limit - 1) < 1e-6


def test_energy_equals_work_of_the_prescribed_rotation() -> None:
    # W = integral of T dtheta (Simpson on 24 steps) equals the strain energy at the end
    # (conservative elastic system); Simpson's error here is far below 1e-6.
    r = flexure.analyze(flexure.bhushan_tomlin(), options=dataclasses.replace(FAST, n_steps=24))
    c = r.curve
    work = simpson(c.torques, x=c.angles)
    assert work == pytest.approx(c.strain_energy[-1], rel=1e-6)


def test_rigid_motion_invariance_of_pivot_model() -> None:
    d = flexure.bhushan_tomlin()
    bm = flexure.build_beam_model(d)
    m = bm.model
    q = Rotation.from_rotvec([0.3, -1.1, 0.7]).as_matrix()
    # A translation of the order of the part size: a shift of metres would cost digits of
    # coordinate precision (1e-16 x 2 m on 0.1 mm elements), not test the formulation.
    shift = np.array([1.2e-3, -4e-3, 2.0e-3])
    moved = fem.FrameModel(nodes=m.nodes @ q.T + shift, elements=m.elements,
                           sections=m.sections, E=m.E, G=m.G, rho=m.rho,
                           orientation=m.orientation @ q.T,
                           rigid_bodies=[list(b) for b in _bodies(m)])
    theta = math.radians(60)
    out = []
    for model, axis in ((m, bm.axis_direction), (moved, q @ bm.axis_direction)):
        loads = fem.FrameLoadCase.create(model.n_nodes, clamped=bm.base_nodes.tolist(),
                                         prescribed={bm.output_node: [0, 0, 0, *(theta * axis)]})
        lin = fem.solve_frame(model, loads)
        path = fem.solve_frame_nonlinear(model, loads, n_steps=6)
        out.append((lin.reactions[bm.output_node, 3:] @ axis,
                    path.reactions[-1, bm.output_node, 3:] @ axis,
                    fem.frame_stresses(model, path.steps[-1]).peak_value))
    # Nonlinear torque and peak stress: 1e-10.  The linear reaction is a sum of axial-force
    # moments ~1e5 times larger than k_t that cancel (EA/L vs. E I/L^3 over 0.1 mm
    # elements), so its round-off floor is ~1e-10-1e-9 even after iterative refinement.
    np.testing.assert_allclose(out[1][1:], out[0][1:], rtol=1e-10)
    np.testing.assert_allclose(out[1][0], out[0][0], rtol=2e-9)


def _bodies(m: fem.FrameModel) -> list[list[int]]:
    groups: dict[int, list[int]] = {}
    for node, master in enumerate(m.master):
        if master != node:
            groups.setdefault(int(master), [int(master)]).append(node)
    return list(groups.values())


def test_modes_with_a_heavy_resonant_mass_match_the_condensed_pad_model() -> None:
    # With m_r much heavier than the spring, the lowest modes are those of the rigid mass
    # on the pad's condensed 6x6 stiffness (Guyan reduction exact in that limit).
    d = flexure.bhushan_tomlin()
    mass, arm = 2e-3, 2.5e-3
    r = flexure.analyze(d, options=AnalysisOptions(n_modes=3, drift=False, resonant_mass=mass,
                                                   resonant_arm=arm))
    k6 = r.pad_stiffness
    assert k6 is not None
    rvec = np.array([0.0, arm, 0.0])  # mass at L from the axis in the sheet (z x axis)
    skew = np.array([[0, -rvec[2], rvec[1]], [rvec[2], 0, -rvec[0]], [-rvec[1], rvec[0], 0]])
    m6 = np.zeros((6, 6))
    m6[:3, :3] = mass * np.eye(3)
    m6[:3, 3:] = -mass * skew
    m6[3:, :3] = mass * skew
    m6[3:, 3:] = -mass * skew @ skew
    from scipy.linalg import eigh

    # M is singular (a point mass has no rotary inertia): solve M x = mu K x, w^2 = 1/mu.
    mu = eigh(m6, 0.5 * (k6 + k6.T), eigvals_only=True)[::-1]
    f_ref = np.sqrt(1 / mu[:3]) / (2 * np.pi)
    np.testing.assert_allclose(r.modes_hz[:3], f_ref, rtol=2e-3)


def test_leaf_margins_follow_material() -> None:
    d = LeafPivot(orientation="along")
    r = flexure.analyze(d, options=FAST)
    m = d.material
    assert r.yield_safety_factor == pytest.approx(m.design_yield_strength / r.peak_von_mises)
    assert r.fatigue_safety_factor == pytest.approx(m.fatigue_strength / r.peak_von_mises)
    soft = dataclasses.replace(d, material=flexure.steel_301("annealed"))
    assert flexure.analyze(soft, options=FAST).fatigue_safety_factor is None


@pytest.mark.parametrize("elements", [4, 16])
def test_beam_peak_stress_is_the_paths_peak(elements: int) -> None:
    """One increment to the stroke's end (the report's beam discretisation levels) reaches
    the equilibrium that analyze_beam's 12-step path reaches: the same peak von Mises to
    1e-9 (measured 1e-13), on the paper's pivot, whose peak lies at the end of its path."""
    from flexure.models import BeamModelOptions
    from flexure.models._beam import beam_peak_stress

    design = flexure.bhushan_tomlin()
    model = BeamModelOptions(elements_per_beam=elements)
    options = flexure.AnalysisOptions(drift=False, n_modes=0)
    path = flexure.analyze(design, model, options)
    assert int(np.argmax(path.curve.peak_von_mises)) == options.n_steps
    peak = beam_peak_stress(design, options.max_rotation, model, options)
    assert peak == pytest.approx(path.peak_von_mises, rel=1e-9, abs=0.0)
    half = beam_peak_stress(design, 0.5 * options.max_rotation, model, options)
    assert half == pytest.approx(path.curve.peak_von_mises[options.n_steps // 2], rel=1e-9,
                                 abs=0.0)
    with pytest.raises(flexure.DesignError, match="angle"):
        beam_peak_stress(design, math.nan, model, options)


def test_beam_peak_stress_falls_back_to_the_analysis_path(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Where the one tight increment does not converge, beam_peak_stress solves the
    analysis's own n_steps path instead, and still gives its peak (to 1e-9)."""
    from flexure.models import BeamModelOptions, _beam

    design = flexure.bhushan_tomlin()
    model = BeamModelOptions(elements_per_beam=4)
    options = flexure.AnalysisOptions(drift=False, n_modes=0)
    path = flexure.analyze(design, model, options)
    solve = fem.solve_frame_nonlinear
    increments: list[int] = []

    def one_increment_fails(m, loads, factors, **kwargs):  # type: ignore[no-untyped-def]
        increments.append(len(factors))
        if len(factors) == 1:
            raise fem.ConvergenceError("the tight increment, refused here")
        return solve(m, loads, factors, **kwargs)

    monkeypatch.setattr(_beam.fem, "solve_frame_nonlinear", one_increment_fails)
    peak = _beam.beam_peak_stress(design, options.max_rotation, model, options)
    assert increments == [1, options.n_steps]
    assert peak == pytest.approx(path.peak_von_mises, rel=1e-9, abs=0.0)
