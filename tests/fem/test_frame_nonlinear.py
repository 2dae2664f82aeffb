"""Geometrically nonlinear statics: exact large-rotation solutions, controls, step cutting."""

from __future__ import annotations

import numpy as np
import pytest

from flexure.fem import (
    ConvergenceError,
    FrameLoadCase,
    FrameNewtonOptions,
    matrix_to_rotvec,
    rotvec_to_matrix,
    solve_frame_nonlinear,
)
from flexure.fem._frame._nonlinear import Evaluator
from tests.fem.test_frame_helpers import (
    SEC,
    E,
    G,
    L,
    cantilever,
    random_rotation,
    rigid_serpentine,
    rotation_case,
    zigzag,
)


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
    # (Iteration counts of the chord predictor: bench/bench_frame.py.)
    assert all(s.substeps == 1 for s in res.steps)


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
    assert exc.value.last_converged is not None and 0.0 <= exc.value.last_converged < 0.5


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


def test_planar_constraints_and_partial_rotation_prescription() -> None:
    # In-plane end moment with rx, ry fixed at zero everywhere (partial rotation constraints,
    # imposed as zero spin components): same exact circle, rotation stays about z.
    n = 16
    model = cantilever(n)
    m = np.pi * E * SEC.Iz / L
    fixed = {i: [2, 3, 4] for i in range(1, n + 1)}
    lc = FrameLoadCase.create(n + 1, clamped=[0], fixed=fixed, forces={n: [0, 0, 0, 0, 0, m]})
    res = solve_frame_nonlinear(model, lc, n_steps=4)
    assert np.allclose(res.final.positions[n], [0, 2 * L / np.pi, 0], atol=1e-6 * L)
    assert np.allclose(res.final.rotation_vectors[:, :2], 0.0, atol=1e-15)
    # only rz of the tip prescribed (translations and rx, ry free): spin increments about z
    # accumulate exactly for this planar problem.
    lc2 = FrameLoadCase.create(
        n + 1, clamped=[0], fixed=fixed, prescribed={n: [np.nan] * 5 + [np.pi]}
    )
    res2 = solve_frame_nonlinear(model, lc2, n_steps=4)
    assert res2.final.rotation_vectors[n, 2] == pytest.approx(np.pi, rel=1e-12)
    assert res2.final.reactions[n, 5] == pytest.approx(m, rel=1e-6)


def test_unloading_returns_to_reference() -> None:
    # Elastic, path-independent: load to 1 and back to 0 recovers the reference state.
    model = cantilever(8)
    f = 0.02 * E * SEC.Iy / L**2
    lc = FrameLoadCase.create(9, clamped=[0], forces={8: [0, f, 3 * f, 0, 0, 0]})
    res = solve_frame_nonlinear(model, lc, [0.5, 1.0, 0.5, 0.0])
    assert np.allclose(res.steps[0].positions, res.steps[2].positions, rtol=0, atol=1e-14)
    assert np.allclose(res.final.positions, model.nodes, rtol=0, atol=1e-15)
    assert res.final.strain_energy < 1e-12 * res.steps[1].strain_energy


def test_serpentine_pivot_to_60_degrees() -> None:
    # The centred 16-beam serpentine (pivot-layout-notes.md) turned 60 deg about x: each
    # beam bends ~60/8 = 7.5 deg, sigma ~ E t theta/(2 L) = 0.48 GPa, and the stiffness is
    # close to the paper's 20 uNm/rad (peer CalculiX result quoted in the notes). Loose
    # tolerances: the notes give approximate values.
    from flexure.fem import frame_stresses, solve_frame
    from tests.fem.test_frame_helpers import serpentine

    model, master, clamped = serpentine()
    lc = rotation_case(model, master, clamped, np.array([np.pi / 3, 0.0, 0.0]))
    k_lin = solve_frame(model, lc).reactions[master, 3] / (np.pi / 3)
    res = solve_frame_nonlinear(model, lc, n_steps=12)
    m60 = res.final.reactions[master, 3]
    assert 15e-6 < k_lin < 25e-6
    assert m60 / (np.pi / 3) == pytest.approx(k_lin, rel=0.1)
    sigma = frame_stresses(model, res.final).peak_value
    assert sigma == pytest.approx(E * SEC.thickness * np.radians(7.5) / (2 * L), rel=0.1)
    # mirror symmetry x -> -x: the two clamps carry mirrored reactions
    r1, r2 = res.final.reactions[clamped[0]], res.final.reactions[clamped[1]]
    assert np.allclose(r1[[1, 2, 3]], r2[[1, 2, 3]], rtol=1e-6, atol=1e-12)


@pytest.mark.slow
def test_end_moment_convergence_orders() -> None:
    # Mesh convergence at theta = pi: the linear local strain converges as h^2 (chord error
    # theta_e^2/24 per element), the shallow-arch strain as h^4 (observed orders 2 and 4
    # within 0.15).
    m_half = np.pi * E * SEC.Iy / L
    errs: dict[str, list[float]] = {"linear": [], "shallow_arch": []}
    ns = [8, 16, 32, 64]
    for strain, out in errs.items():
        for n in ns:
            model = cantilever(n, local_strain=strain)
            lc = FrameLoadCase.create(n + 1, clamped=[0], forces={n: [0, 0, 0, 0, -m_half, 0]})
            tight = FrameNewtonOptions(force_tol=1e-13, disp_tol=1e-13)
            res = solve_frame_nonlinear(model, lc, n_steps=8, options=tight)
            out.append(float(np.linalg.norm(res.final.positions[n] - _circle_tip(np.pi))) / L)
    for strain, order in (("linear", 2.0), ("shallow_arch", 4.0)):
        rates = np.log2(np.array(errs[strain][:-1]) / np.array(errs[strain][1:]))
        assert np.all(np.abs(rates - order) < 0.15), (strain, rates)


def test_timoshenko_small_load_matches_linear() -> None:
    # The co-rotational element reuses the (Timoshenko) local stiffness: for a small load the
    # nonlinear tip deflection equals P L^3/(3EI) + P L/(kappa G A) to O(load).
    from flexure.fem import RectangularSection, solve_frame

    sec = RectangularSection(1e-4, 2e-4)
    model = cantilever(5, length=4e-4, section=sec, shear_deformation=True)
    p = 1e-6
    lc = FrameLoadCase.create(6, clamped=[0], forces={5: [0, 0, p, 0, 0, 0]})
    lin = solve_frame(model, lc).displacements[5, 2]
    nl = solve_frame_nonlinear(model, lc, [1.0], options=FrameNewtonOptions(force_tol=1e-12))
    assert nl.final.positions[5, 2] == pytest.approx(lin, rel=1e-6)
    ref = p * 4e-4**3 / (3 * E * sec.Iy) + p * 4e-4 / (G * sec.shear_coefficient * sec.area)
    assert lin == pytest.approx(ref, rel=1e-10)


def test_rigid_serpentine_in_one_to_six_steps() -> None:
    # The paper's pivot layout: axially stiff beams (EA/L ~ 1e4 x the bending terms) between
    # rigid connector pads, the output pad reaching the beams through 0.63 mm arms. The
    # linearised tangent predictor stretched every member turned by w by |w|^2/2, and Newton
    # from there diverged at 20-60 deg steps (265 iterations in 8 substeps for one 60 deg
    # step, 240 for 2 steps, 111 for 3). With the finite-rotation chord predictor every
    # increment converges at once and the end reaction is the same within the tolerances
    # (force_tol = disp_tol = 1e-9: observed spread ~4e-10).
    model, master, clamped = rigid_serpentine()
    lc = rotation_case(model, master, clamped, np.array([np.pi / 3, 0.0, 0.0]))
    paths = {n: solve_frame_nonlinear(model, lc, n_steps=n) for n in (1, 2, 6)}
    ref = paths[6].final
    for n, path in paths.items():
        assert all(s.substeps == 1 for s in path.steps), n
        assert path.final.reactions[master, 3] == pytest.approx(ref.reactions[master, 3], rel=1e-8)
        assert np.allclose(path.final.positions, ref.positions, rtol=0, atol=1e-9 * L)
        assert np.array_equal(path.final.rotations[master], rotvec_to_matrix([np.pi / 3, 0, 0]))
    assert 15e-6 < ref.reactions[master, 3] / (np.pi / 3) < 25e-6  # ~20 uNm/rad


def test_prescribed_rigid_rotation_is_predicted_exactly() -> None:
    # A free beam turned at one end by a prescribed finite rotation (61 deg about a skew axis)
    # moves rigidly: the chord predictor places it exactly, so one step takes 2 iterations
    # (the predicted state and the check of its correction; 41 in 2 substeps before).
    q = random_rotation(np.random.default_rng(1))
    model = cantilever(8, q=q, c=np.array([1e-3, 2e-3, -1e-3]))
    theta = q @ np.array([0.3, -0.5, 0.9])
    lc = FrameLoadCase.create(9, prescribed={0: np.r_[0.0, 0.0, 0.0, theta]})
    res = solve_frame_nonlinear(model, lc, [1.0])
    exact = model.nodes[0] + (model.nodes - model.nodes[0]) @ rotvec_to_matrix(theta).T
    assert np.allclose(res.final.positions, exact, rtol=0, atol=1e-13 * L)
    assert np.allclose(res.final.rotations, rotvec_to_matrix(theta), rtol=0, atol=1e-13)
    assert res.iterations[0] <= 2 and res.final.strain_energy < 1e-20


def test_only_a_singular_tangent_is_a_step_cut(monkeypatch: pytest.MonkeyPatch) -> None:
    # Newton halves the step on a singular tangent (a limit point on the path) and on
    # non-convergence, and nothing else: any other model error during the path reaches
    # the caller as it is, not as a step cut ending in ConvergenceError (issue 11).
    from flexure.fem import ModelError, SingularMatrixError
    from flexure.fem._frame import _assembly

    model = cantilever(8)
    m_full = 2 * np.pi * E * SEC.Iy / L
    lc = FrameLoadCase.create(9, clamped=[0], forces={8: [0, 0, 0, 0, -m_full, 0]})
    calls = {"n": 0}
    cls = _assembly.FreeSolver
    real = cls.factor

    def failing(self: object, data: np.ndarray, error: type[ModelError]) -> object:
        calls["n"] += 1
        if calls["n"] == 3:
            raise error("injected")
        return real(self, data)  # type: ignore[arg-type]

    monkeypatch.setattr(cls, "factor", lambda self, data: failing(self, data, ModelError))
    with pytest.raises(ModelError, match="injected"):
        solve_frame_nonlinear(model, lc, [0.0, 0.25])
    assert calls["n"] == 3  # the patch ran
    calls["n"] = 0
    monkeypatch.setattr(cls, "factor",
                        lambda self, data: failing(self, data, SingularMatrixError))
    res = solve_frame_nonlinear(model, lc, [0.0, 0.25])  # cut, then converged
    assert res.steps[1].substeps > 1 and calls["n"] > 3


def test_a_model_reused_with_other_supports_keeps_each_patterns_chord_factors() -> None:
    # The chord placement's Laplacian factors are kept with the model per support pattern.
    # The same model solved under an end moment, then with the tip also held in z (another
    # pattern), then under the end moment again gives each time the path of a fresh model,
    # bitwise (a cache keyed wrongly would hand the held case the free tip's factors and
    # change its iterates), and the end-moment path is the exact circle (verification.md).
    n = 16
    m = np.pi * E * SEC.Iy / L
    moment = FrameLoadCase.create(n + 1, clamped=[0], forces={n: [0, 0, 0, 0, -m, 0]})
    held = FrameLoadCase.create(n + 1, clamped=[0], fixed={n: [2]},
                                forces={n: [0, 0, 0, 0, -m, 0]})
    model = cantilever(n)
    paths = [(solve_frame_nonlinear(model, lc, n_steps=4),
              solve_frame_nonlinear(cantilever(n), lc, n_steps=4))
             for lc in (moment, held, moment)]
    assert sum(1 for k in model._cache if k[0] == "chords") == 2
    for path, fresh in paths:
        for s, f in zip(path.steps, fresh.steps, strict=True):
            assert np.array_equal(s.positions, f.positions)
            assert np.array_equal(s.rotations, f.rotations)
    tip = paths[2][0].final.positions[n]
    assert np.max(np.abs(tip - _circle_tip(np.pi))) < 1e-4 * L
