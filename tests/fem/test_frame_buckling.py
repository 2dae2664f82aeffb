"""Linear buckling of beam networks against classical critical loads.

References: S. P. Timoshenko and J. M. Gere, *Theory of Elastic Stability*, 2nd ed.,
McGraw-Hill 1961: §2.1-2.4 (Euler columns, effective lengths K = 1, 2, 0.5 and the
fixed-pinned root ``tan(kL) = kL``, ``kL = 4.493409``), §2.2 (cantilever carrying a rigid
extension, the load at its end), §6.3 (lateral buckling of a narrow rectangular
cantilever under a tip load at the centroid: ``P_cr = 4.013 sqrt(B C) / L^2``,
``B = E I_weak``, ``C = G J``).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from flexure.fem import (
    FrameLoadCase,
    FrameModel,
    ModelError,
    RectangularSection,
    frame_buckling,
    frame_critical_load,
    frame_modes,
    solve_frame_nonlinear,
)
from tests.fem.test_frame_helpers import SEC, E, G, L, cantilever

#: Weak-axis bending stiffness of SEC (thickness along local z), N m^2.
EI = E * SEC.Iy

#: Supports of each classical column (node 0 at x = 0, node n at x = L; load at node n):
#: (clamped nodes at 0, DOFs fixed at 0, DOFs fixed at n, effective-length factor K).
#: Lateral motion is in z only: uy and rz are fixed everywhere (no in-plane modes).
_COLUMNS = {
    "pinned-pinned": ((0, 1, 2, 3), (1, 2), 1.0),
    "fixed-free": ((0, 1, 2, 3, 4, 5), (), 2.0),
    "fixed-fixed": ((0, 1, 2, 3, 4, 5), (1, 2, 3, 4, 5), 0.5),
    "fixed-pinned": ((0, 1, 2, 3, 4, 5), (1, 2), np.pi / 4.493409),
}


def _column(n: int, case: str) -> tuple[FrameModel, FrameLoadCase]:
    fix0, fixn, _ = _COLUMNS[case]
    fixed = {i: (1, 5) for i in range(n + 1)}  # keep the stiff plane out of the way
    fixed[0] = tuple(set(fix0) | {1, 5})
    fixed[n] = tuple(set(fixn) | {1, 5})
    lc = FrameLoadCase.create(n + 1, fixed=fixed, forces={n: [-1.0, 0, 0, 0, 0, 0]})
    return cantilever(n), lc


def test_element_geometric_stiffness_is_the_consistent_beam_column_matrix() -> None:
    # One element under N = 1 N: the (v1, rz1, v2, rz2) block of K_G is
    # N/(30 L) [[36, 3L, -36, 3L], [3L, 4L^2, -3L, -L^2], ...] (McGuire, Gallagher &
    # Ziemian, Matrix Structural Analysis, 2nd ed., eq. 9.19), also in the x-z plane.
    from flexure.fem._frame._corotational import corotational

    model = cantilever(1)
    ln = float(model.lengths[0])
    rot = np.broadcast_to(np.eye(3), (1, 2, 3, 3)).copy()
    forces = np.zeros((1, 7))
    forces[0, 0] = 1.0
    p = model.props
    x = model.nodes
    _, kg, _ = corotational(
        x[[0]], x[[1]], rot, model.frames, model.lengths, p["K7"], p["EA"], True,
        local_forces=forces,
    )  # fmt: skip
    assert kg is not None
    ref = np.array(
        [
            [36, 3 * ln, -36, 3 * ln],
            [3 * ln, 4 * ln**2, -3 * ln, -(ln**2)],
            [-36, -3 * ln, 36, -3 * ln],
            [3 * ln, -(ln**2), -3 * ln, 4 * ln**2],
        ]
    ) / (30 * ln)
    sign = np.array([1.0, -1.0, 1.0, -1.0])  # w and ry: dw/dx = -ry
    np.testing.assert_allclose(
        kg[0][np.ix_([1, 5, 7, 11], [1, 5, 7, 11])], ref, atol=1e-9 * ref.max()
    )
    xz = kg[0][np.ix_([2, 4, 8, 10], [2, 4, 8, 10])]
    np.testing.assert_allclose(xz, ref * np.outer(sign, sign), atol=1e-9 * ref.max())
    assert np.abs(kg[0][0]).max() < 1e-9 * ref.max()  # nothing on the axial DOF


@pytest.mark.parametrize("case", list(_COLUMNS))
def test_euler_columns_converge(case: str) -> None:
    k_eff = _COLUMNS[case][2]
    p_cr = np.pi**2 * EI / (k_eff * L) ** 2
    errors = []
    for n in (4, 8, 16):
        model, lc = _column(n, case)
        res = frame_buckling(model, lc, n_modes=1)
        errors.append(abs(res.load_factors[0] / p_cr - 1.0))
    # Consistent cubic elements: error O(h^2) or better; 16 elements well below 0.5 %.
    assert errors[2] < 5e-3
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] / errors[2] > 3.5  # at least second order


def test_stubby_timoshenko_column_follows_engesser() -> None:
    # Shear-flexible pinned column, L / t = 8: Engesser's P_E / (1 + P_E / (k G A))
    # (Timoshenko & Gere §2.16), 4 % below Euler. The geometric stiffness is the
    # Euler-Bernoulli one, so the shear-flexible result may differ from Engesser (or
    # Haringx, 1.5e-3 higher) at O((P_E / kGA)^2) = 2e-3: within 1e-3 of Engesser here.
    n, length = 32, 0.3e-3
    model = cantilever(n, length=length, shear_deformation=True)
    fixed = {i: (1, 5) for i in range(n + 1)}
    fixed[0] = (0, 1, 2, 3, 5)
    fixed[n] = (1, 2, 5)
    lc = FrameLoadCase.create(n + 1, fixed=fixed, forces={n: [-1.0, 0, 0, 0, 0, 0]})
    p_e = np.pi**2 * EI / length**2
    engesser = p_e / (1.0 + p_e / (SEC.shear_area_z * G))
    res = frame_buckling(model, lc, n_modes=1)
    assert res.load_factors[0] == pytest.approx(engesser, rel=1e-3)
    assert res.load_factors[0] < 0.97 * p_e


def test_pinned_column_half_sine_mode_and_higher_factors() -> None:
    n = 32
    model, lc = _column(n, "pinned-pinned")
    res = frame_buckling(model, lc, n_modes=3)
    p_cr = np.pi**2 * EI / L**2
    # Higher Euler loads j^2 P_cr (Timoshenko & Gere §2.1), 32 elements: 1e-3 on the third.
    np.testing.assert_allclose(res.load_factors / p_cr, [1.0, 4.0, 9.0], rtol=1e-3)
    x = model.nodes[:, 0]
    for j in (1, 2):
        w = res.modes[j - 1, :, 2]
        ref = np.sin(j * np.pi * x / L)
        corr = abs(w @ ref) / (np.linalg.norm(w) * np.linalg.norm(ref))
        assert corr > 0.999
    assert np.max(np.abs(res.modes[0, :, :3])) == pytest.approx(1.0)


def test_rotated_column_same_critical_load() -> None:
    # A fixed-free column along an arbitrary direction: the load factor is frame-invariant.
    n = 16
    ang = 0.7
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    kx = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    q = np.eye(3) + np.sin(ang) * kx + (1 - np.cos(ang)) * kx @ kx
    model = cantilever(n, q=q, c=np.array([1e-3, -2e-3, 5e-4]))
    f = np.zeros(6)
    f[:3] = -q[:, 0]
    lc = FrameLoadCase.create(n + 1, clamped=[0], forces={n: f})
    res = frame_buckling(model, lc, n_modes=2)
    p_cr = np.pi**2 * EI / (2 * L) ** 2
    assert res.load_factors[0] == pytest.approx(p_cr, rel=1e-4)
    # the weak-axis mode moves along the section's local z
    tip = res.modes[0, n, :3]
    assert abs(tip @ q[:, 2]) > 0.999 * np.linalg.norm(tip)


def test_cantilever_with_rigid_extension() -> None:
    # Column fixed at x = 0, a rigid bar of length a from x = L to L + a, axial dead load at
    # the bar's end: EI v'' = P (delta - v) gives k L tan(k L) = L / a (k^2 = P / EI).
    n = 16
    a = 0.6 * L
    nodes = np.zeros((n + 2, 3))
    nodes[: n + 1, 0] = np.linspace(0.0, L, n + 1)
    nodes[n + 1, 0] = L + a
    el = np.c_[np.arange(n), np.arange(1, n + 1)]
    model = FrameModel(nodes, el, SEC, E, G, orientation=[0.0, 0.0, 1.0], rigid_links=[(n, n + 1)])
    lc = FrameLoadCase.create(n + 2, clamped=[0], forces={n + 1: [-1.0, 0, 0, 0, 0, 0]})
    res = frame_buckling(model, lc, n_modes=1)
    kl = brentq(lambda t: t * np.tan(t) - L / a, 1e-6, np.pi / 2 - 1e-9)
    p_cr = kl**2 * EI / L**2
    assert res.load_factors[0] == pytest.approx(p_cr, rel=1e-4)
    # without the rigid-offset term of the slave the factor would be the plain Euler one
    assert abs(res.load_factors[0] / (np.pi**2 * EI / (4 * L**2)) - 1.0) > 0.2


def _ltb_cantilever(n: int) -> tuple[FrameModel, FrameLoadCase, float]:
    # Narrow rectangle, depth / width = 20: width 0.76 mm along local y (the stiff plane
    # x-y), thickness 38 um along local z. Tip load at the centroid, in -y (stiff plane).
    length = 20e-3
    sec = RectangularSection(20 * 38e-6, 38e-6)
    model = cantilever(n, length=length, section=sec)
    lc = FrameLoadCase.create(n + 1, clamped=[0], forces={n: [0.0, -1.0, 0, 0, 0, 0]})
    p_cr = 4.013 * np.sqrt(E * sec.Iy * G * sec.J) / length**2
    return model, lc, p_cr


def test_lateral_torsional_buckling_of_narrow_cantilever() -> None:
    errors = []
    for n in (8, 16, 32):
        model, lc, p_cr = _ltb_cantilever(n)
        res = frame_buckling(model, lc, n_modes=1)
        errors.append(res.load_factors[0] / p_cr - 1.0)
    # 32 elements within 0.2 % of 4.013 sqrt(B C)/L^2 (the coefficient has 4 digits),
    # converging monotonically from above at second order.
    assert abs(errors[2]) < 2e-3
    assert errors[0] > errors[1] > errors[2]
    assert errors[0] / errors[1] > 3.0
    # The mode is lateral (out of the load plane: z) with twist, no in-plane motion.
    tip = res.modes[0, n]
    assert abs(tip[2]) == pytest.approx(1.0)
    assert abs(tip[3]) > 0.1 / 20e-3  # twist of the same order as w / L
    assert abs(tip[1]) < 1e-6 and abs(tip[0]) < 1e-6


def test_uniform_moment_fork_supported_beam() -> None:
    # Simply supported (fork: uy, uz, twist held at both ends) narrow beam bent by equal
    # and opposite end moments about the strong axis: M_cr = n pi sqrt(B C) / L, n = 1, 2, 3
    # (Timoshenko & Gere §6.2, phi = sin(n pi x / L)).
    length = 20e-3
    sec = RectangularSection(20 * 38e-6, 38e-6)
    m_cr = np.pi / length * np.sqrt(E * sec.Iy * G * sec.J)
    n = 32
    model = cantilever(n, length=length, section=sec)
    lc = FrameLoadCase.create(
        n + 1,
        fixed={0: (0, 1, 2, 3), n: (1, 2, 3)},
        forces={0: [0, 0, 0, 0, 0, -1.0], n: [0, 0, 0, 0, 0, 1.0]},
    )
    res = frame_buckling(model, lc, n_modes=3)
    # 32 elements: 7e-4, 6e-3 and 2e-2 above (second-order convergence, n^2 h^2).
    ratios = res.load_factors / m_cr
    for got, want, tol in zip(ratios, (1.0, 2.0, 3.0), (1.5e-3, 1e-2, 3e-2), strict=True):
        assert got == pytest.approx(want, rel=tol)
    x = model.nodes[:, 0]
    twist = res.modes[0, :, 3]
    ref = np.sin(np.pi * x / length)
    assert abs(twist @ ref) / (np.linalg.norm(twist) * np.linalg.norm(ref)) > 0.999


def test_cantilever_under_dead_end_moment_has_no_static_buckling() -> None:
    # A moment fixed in space at the free end of a cantilever: in the deformed section it
    # has the torque M u' and the lateral moment M phi, so C phi' = M u' and
    # B u'' = -M phi; at the clamp u' = phi = 0 gives phi'(0) = 0 and only phi = 0: no
    # divergence (the non-conservative "axial" moment, cf. H. Ziegler, Principles of
    # Structural Stability, 1968, ch. 4). The non-symmetric K_G has complex eigenvalues
    # only; a symmetrised K_G would report a spurious factor near pi sqrt(B C) / L.
    model, _, _ = _ltb_cantilever(16)
    lc = FrameLoadCase.create(17, clamped=[0], forces={16: [0, 0, 0, 0, 0, 1.0]})
    with pytest.raises(ModelError, match="no positive real critical"):
        frame_buckling(model, lc)


def test_sparse_eigensolver_path() -> None:
    model, lc, p_cr = _ltb_cantilever(32)
    dense = frame_buckling(model, lc, n_modes=2)
    sparse = frame_buckling(model, lc, n_modes=2, dense_limit=10)
    assert sparse.load_factors[0] == pytest.approx(p_cr, rel=2e-3)
    np.testing.assert_allclose(sparse.load_factors, dense.load_factors, rtol=1e-8)


def test_reference_increment_on_a_nonlinear_state() -> None:
    # Pinned column pre-compressed to P0 by the nonlinear solver, then a unit increment
    # on the frozen state. The co-rotational beam measures curvature per reference length
    # (Reissner's extensible, shear-rigid beam: E. Reissner, ZAMP 23 (1972) 795-804), so
    # moment equilibrium of the column shortened by eps0 = P0 / EA reads
    # EI theta'' + P (1 - eps0) theta = 0: the critical total force is P_E / (1 - eps0)
    # (eps0 = 7e-4 at P0 = 0.6 P_E here, a shift the test resolves).
    n = 32
    model, unit = _column(n, "pinned-pinned")
    p_e = np.pi**2 * EI / L**2
    eps_mesh = frame_buckling(model, unit, n_modes=1).load_factors[0] / p_e  # 1 + 1e-7
    for frac in (0.2, 0.6):
        pre = FrameLoadCase(unit.fixed, unit.prescribed, frac * p_e * unit.forces)
        state = solve_frame_nonlinear(model, pre, [1.0]).steps[-1]
        res = frame_buckling(model, unit, n_modes=1, state=state, state_loads=pre)
        eps0 = frac * p_e / (E * SEC.area)
        total = frac * p_e + res.load_factors[0]
        assert total == pytest.approx(eps_mesh * p_e / (1.0 - eps0), rel=2e-6)
    # A straight column compressed beyond P_E is on the unstable branch: refused.
    pre = FrameLoadCase(unit.fixed, unit.prescribed, 1.1 * p_e * unit.forces)
    state = solve_frame_nonlinear(model, pre, [1.0]).steps[-1]
    with pytest.raises(ModelError, match="not positive definite"):
        frame_buckling(model, unit, state=state, state_loads=pre)


def _stable(model: FrameModel, loads: FrameLoadCase) -> bool:
    """Positive-definite consistent tangent at the converged state of ``loads``."""
    state = solve_frame_nonlinear(model, loads, n_steps=8).steps[-1]
    try:
        frame_modes(model, loads, n_modes=1, state=state)
    except ModelError:
        return False
    return True


def test_increment_on_a_prescribed_twist_brackets_the_nonlinear_limit() -> None:
    # Cantilever twisted by 1 rad at its tip (only the tip's rotation about the axis is
    # held), then compressed. Reference: the stability limit of the nonlinear path under
    # the twist and lambda P together (the tangent there loses positive definiteness
    # between 0.999 and 1.001 of the perturbation factor: the prebuckling shortening is
    # 1e-4 of the load's strain). The base load case's prescribed twist must not leak
    # into the reference increment (held at zero in it).
    n = 8
    model = cantilever(n)
    twist = FrameLoadCase.create(
        n + 1, clamped=[0], prescribed={n: [np.nan] * 3 + [1.0, np.nan, np.nan]}
    )
    push = np.zeros((n + 1, 6))
    push[n, 0] = -1.0
    ref = FrameLoadCase(twist.fixed, np.zeros((n + 1, 6)), push)
    state = solve_frame_nonlinear(model, twist, n_steps=8).steps[-1]
    lam = frame_buckling(model, ref, n_modes=1, state=state, state_loads=twist).load_factors[0]
    flat = frame_buckling(model, ref, n_modes=1).load_factors[0]
    assert abs(lam / flat - 1.0) > 0.05  # the twist matters: the check can tell
    for factor, stable in ((0.999, True), (1.001, False)):
        both = FrameLoadCase(twist.fixed, twist.prescribed, factor * lam * push)
        assert _stable(model, both) is stable


def test_nonlinear_critical_load_of_the_extensible_column() -> None:
    # Along the nonlinear path the pinned column shortens before it buckles; for
    # Reissner's beam (see above) P (1 - P / EA) = P_E at the critical point, i.e.
    # P = EA (1 - sqrt(1 - 4 P_E / EA)) / 2, 1.2e-3 above P_E here: resolved with rtol 1e-5.
    n = 32
    model, unit = _column(n, "pinned-pinned")
    p_e = np.pi**2 * EI / L**2
    mesh = frame_buckling(model, unit, n_modes=1).load_factors[0] / p_e  # 1 + 1e-7
    ea = E * SEC.area
    exact = 0.5 * ea * (1.0 - np.sqrt(1.0 - 4.0 * mesh * p_e / ea))
    crit = frame_critical_load(model, unit, rtol=1e-6)
    assert crit.linear_estimate == pytest.approx(mesh * p_e, rel=1e-12)
    assert crit.load_factor / p_e - 1.0 > 1e-3  # the shift is resolved
    assert crit.load_factor == pytest.approx(exact, rel=1e-5)
    assert crit.state.load_factor == pytest.approx(1.0)
    x = model.nodes[:, 0]
    corr = abs(crit.mode[:, 2] @ np.sin(np.pi * x / L)) / (
        np.linalg.norm(crit.mode[:, 2]) * np.linalg.norm(np.sin(np.pi * x / L))
    )
    assert corr > 0.999


def test_positive_definiteness_check_of_large_sparse_stiffness() -> None:
    # Above 3000 DOFs the base stiffness is checked by the pivots of a sparse LU with
    # diagonal pivoting (Sylvester's inertia). 1D Laplacian tridiag(-1, 2, -1) of size
    # 4000: eigenvalues 2 - 2 cos(k pi / (n + 1)); shifted by -s it is indefinite as soon
    # as s exceeds the smallest one.
    import scipy.sparse as sp

    from flexure.fem._frame._buckling import _spd_solver

    n = 4000
    lap = sp.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]).tocsc()
    lam1 = 2 - 2 * np.cos(np.pi / (n + 1))
    solve = _spd_solver((lap - 0.5 * lam1 * sp.identity(n)).tocsc())
    b = np.random.default_rng(1).standard_normal(n)
    x = solve(b)
    assert np.linalg.norm((lap - 0.5 * lam1 * sp.identity(n)) @ x - b) < 1e-8 * np.linalg.norm(b)
    with pytest.raises(ModelError, match="not positive definite"):
        _spd_solver((lap - 1.5 * lam1 * sp.identity(n)).tocsc())


def test_tension_has_no_positive_factor() -> None:
    model, lc = _column(8, "pinned-pinned")
    pull = FrameLoadCase(lc.fixed, lc.prescribed, -np.asarray(lc.forces))
    with pytest.raises(ModelError, match="no positive real critical"):
        frame_buckling(model, pull)
