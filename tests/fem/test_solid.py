"""Verification of the quadratic solid (TetP2 / HexS2), linear and geometrically nonlinear."""

from __future__ import annotations

import meshio
import numpy as np
import pytest
import skfem as fe

from flexure.fem import (
    ConvergenceError,
    IsotropicMaterial,
    ModelError,
    NonlinearOptions,
    RigidRotation,
    SolidModel,
    rotation_matrix,
    solve_solid,
    solve_solid_nonlinear,
    write_solid_result,
)

MAT = IsotropicMaterial(193e9, 0.3)
T38 = 38e-6


def beta_sv(a: float, b: float) -> float:
    """Saint-Venant beta for a rectangle a x b (a >= b), Timoshenko & Goodier §109."""
    n = np.arange(1, 80, 2)
    return (1 - (192 / np.pi**5) * (b / a) * np.sum(np.tanh(n * np.pi * a / (2 * b)) / n**5)) / 3


def alpha_sv(a: float, b: float) -> float:
    """tau_max = T / (alpha a b^2), Timoshenko & Goodier §109."""
    n = np.arange(1, 80, 2)
    s = np.sum(1 / (n**2 * np.cosh(n * np.pi * a / (2 * b))))
    return beta_sv(a, b) / (1 - (8 / np.pi**2) * s)


def _seg(x0: float, x1: float, h: float) -> np.ndarray:
    return np.linspace(x0, x1, max(1, int(np.ceil((x1 - x0) / h - 1e-9))) + 1)


def strip_mesh(L: float, b: float, t: float, ny: int, nz: int, hex_: bool = False,
               hx: float | None = None):
    """Strip along x, width b (y), thickness t (z, mid-plane z = 0); pads of length b/2:
    clamped tag 1 at x < b/2, driven tag 2 at x > L + b/2."""
    p = b / 2
    h = hx or b / ny
    xs = np.unique(np.concatenate([_seg(0, p, h), _seg(p, L + p, h), _seg(L + p, L + 2 * p, h)]))
    cls = fe.MeshHex if hex_ else fe.MeshTet
    m = cls.init_tensor(xs, np.linspace(-b / 2, b / 2, ny + 1), np.linspace(-t / 2, t / 2, nz + 1))
    c = m.p[:, m.t].mean(axis=1)
    tags = np.zeros(m.nelements, dtype=int)
    tags[c[0] < p] = 1
    tags[c[0] > L + p] = 2
    return m, tags


def _k(L, b, t, ny, nz, hex_=False, angle=1e-3):
    m, tags = strip_mesh(L, b, t, ny, nz, hex_)
    r = solve_solid(m, MAT, cell_tags=tags, clamped_regions=[1],
                    driven=RigidRotation(2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), angle))
    return r


def _gj(b, t, ny, nz, hex_=False):
    """GJ from two free lengths, 1/k = L/GJ + c_end: the warping restraint of the clamp
    and drive cancels."""
    Ls = [2 * b + 4 * t, 4 * b + 8 * t]
    ks = [_k(L, b, t, ny, nz, hex_).stiffness for L in Ls]
    return (Ls[1] - Ls[0]) / (1 / ks[1] - 1 / ks[0])


# Saint-Venant series J = beta a b^3 (Timoshenko & Goodier §109), tolerance 3 %
@pytest.mark.parametrize(("ratio", "ny"), [(2.6, 4), (5.0, 6), (20.0, 12)])
def test_strip_torsion_tetp2(ratio: float, ny: int) -> None:
    t = T38
    b = ratio * t
    gj = _gj(b, t, ny, 2)
    assert abs(gj / (MAT.G * beta_sv(b, t) * b * t**3) - 1) < 0.03


def test_strip_torsion_hexs2() -> None:
    t = T38
    b = 2.6 * t
    gj = _gj(b, t, 4, 2, hex_=True)
    assert abs(gj / (MAT.G * beta_sv(b, t) * b * t**3) - 1) < 0.03


def test_torsion_peak_shear_stress() -> None:
    # tau_max = T / (alpha a b^2) at mid-length of the long sides (Timoshenko & Goodier
    # §109); von Mises there is sqrt(3) tau_max.  Coarse mesh + patch averaging: 6 %.
    t = T38
    b = 2.6 * t
    L = 6 * b
    r = _k(L, b, t, 6, 2)
    tau = r.reaction_torque / (alpha_sv(b, t) * b * t**2)
    x = r.points
    sel = (np.abs(x[:, 0] - (L / 2 + b / 2)) < b / 4) & np.isclose(np.abs(x[:, 2]), t / 2) & (
        np.abs(x[:, 1]) < 1e-12)
    assert sel.any()
    assert abs(r.von_mises[sel].mean() / (np.sqrt(3) * tau) - 1) < 0.06


def test_cantilever_tip_deflection() -> None:
    # Euler–Bernoulli tip deflection P L^3 / (3 E I) (Timoshenko shear adds +0.2 % at
    # L/h = 20), tolerance 1 %
    L, h = 20e-3, 1e-3
    m = fe.MeshTet.init_tensor(np.linspace(0, L, 41), np.linspace(0, h, 3), np.linspace(0, h, 3))
    P = 1.0
    tip = m.facets_satisfying(lambda x: x[0] > L - 1e-12)
    root = m.facets_satisfying(lambda x: x[0] < 1e-12)
    r = solve_solid(m, MAT, clamped_facets=root, tractions=[(tip, (0.0, 0.0, -P / h**2))])
    sel = np.isclose(r.points[:, 0], L)
    w = -r.displacement[sel, 2].mean()
    assert abs(w / (P * L**3 / (3 * MAT.E * h**4 / 12)) - 1) < 0.01
    # equilibrium: total reaction balances the load
    assert np.allclose(r.reactions.sum(axis=0), [0.0, 0.0, P], atol=1e-9 * P)


def test_reaction_torque_invariant_under_rigid_motion() -> None:
    t = T38
    b = 2.6 * t
    m, tags = strip_mesh(3 * b, b, t, 3, 2)
    r0 = solve_solid(m, MAT, cell_tags=tags, clamped_regions=[1],
                     driven=RigidRotation(2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 1e-3))
    Q = rotation_matrix(np.array([1.0, 2.0, -0.5]) / np.sqrt(5.25), 0.7)
    c = np.array([1e-3, -2e-3, 5e-4])
    m2 = fe.MeshTet(Q @ m.p + c[:, None], m.t)
    r1 = solve_solid(m2, MAT, cell_tags=tags, clamped_regions=[1],
                     driven=RigidRotation(2, tuple(c), tuple(Q @ [1.0, 0.0, 0.0]), 1e-3))
    assert abs(r1.reaction_torque / r0.reaction_torque - 1) < 1e-9
    assert np.allclose(np.sort(r1.von_mises), np.sort(r0.von_mises), rtol=1e-6,
                       atol=1e-9 * r0.von_mises.max())
    # the axis point may be anywhere on the axis
    r2 = solve_solid(m2, MAT, cell_tags=tags, clamped_regions=[1],
                     driven=RigidRotation(2, tuple(c + 3e-4 * (Q @ [1.0, 0, 0])),
                                          tuple(Q @ [1.0, 0.0, 0.0]), 1e-3))
    assert abs(r2.reaction_torque / r0.reaction_torque - 1) < 1e-9


def test_nonlinear_small_angle_equals_linear() -> None:
    t = T38
    b = 2.6 * t
    m, tags = strip_mesh(3 * b, b, t, 3, 2)
    model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1],
                       driven=RigidRotation(2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 1e-5))
    k_lin = solve_solid(model).stiffness
    rn = solve_solid_nonlinear(model)
    assert rn.angles[-1] == 1e-5
    # geometric stiffening is O(theta^2) ~ 1e-10 here
    assert abs(rn.torques[-1] / 1e-5 / k_lin - 1) < 1e-7


def test_nonlinear_rotation_to_60_degrees(tmp_path) -> None:
    # Exact 60 deg end; stiffening positive, and odd symmetry T(-theta) = -T(theta)
    # (mirror symmetry of the strip). Trapezoid (Wagner) stiffening is compared in the
    # slow test.
    t = T38
    b = 2.6 * t
    m, tags = strip_mesh(3 * b, b, t, 3, 2)
    th = np.pi / 3
    kw = dict(cell_tags=tags, clamped_regions=[1])
    k_lin = solve_solid(m, MAT, driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), 1e-3), **kw).stiffness
    rp = solve_solid_nonlinear(m, MAT, driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), th), **kw)
    rm = solve_solid_nonlinear(m, MAT, driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), -th), **kw)
    assert rp.angles[-1] == th and rm.angles[-1] == -th
    assert abs(rp.torques[-1] + rm.torques[-1]) < 1e-8 * abs(rp.torques[-1])
    assert rp.torques[-1] > k_lin * th
    # driven nodes lie exactly on the rigidly rotated positions
    R = rotation_matrix(np.array([1.0, 0, 0]), th)
    sel = rp.points[:, 0] > 3 * b + b / 2 + 1e-12
    assert np.allclose(rp.points[sel] + rp.displacement[sel], rp.points[sel] @ R.T, atol=1e-15)
    f = write_solid_result(tmp_path / "nl.vtu", rp)
    back = meshio.read(f)
    assert back.cells[0].type == "tetra10"
    assert np.allclose(back.point_data["displacement"], rp.displacement)


def test_nonlinear_failure_raises() -> None:
    t = T38
    b = 2.6 * t
    m, tags = strip_mesh(2 * b, b, t, 2, 2)
    with pytest.raises(ConvergenceError) as exc:
        solve_solid_nonlinear(
            m, MAT, cell_tags=tags, clamped_regions=[1],
            driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), np.pi / 3),
            nonlinear_options=NonlinearOptions(max_iterations=2, min_step=np.deg2rad(2.0)))
    assert exc.value.last_converged is not None


def _failing_solve(monkeypatch, exc: Exception, call: int) -> None:
    """Make the ``call``-th linear solve of the solid solvers raise ``exc`` (call 1 is the
    nonlinear path's linear predictor, call 2 the first Newton iteration)."""
    import flexure.fem._continuum._solvers as solvers

    orig = solvers.SPDSolver.solve
    calls = {"n": 0}

    def solve(self, K, b, info=None):
        calls["n"] += 1
        if calls["n"] == call:
            raise exc
        return orig(self, K, b, info)

    monkeypatch.setattr(solvers.SPDSolver, "solve", solve)


def _strip_to(angle: float):
    b = 2.6 * T38
    m, tags = strip_mesh(3 * b, b, T38, 3, 2)
    return dict(mesh=m, material=MAT, cell_tags=tags, clamped_regions=[1],
                driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), angle),
                nonlinear_options=NonlinearOptions(initial_step=np.deg2rad(10.0)))


def test_newton_cuts_the_step_on_a_solver_condition(monkeypatch) -> None:
    # A singular / indefinite tangent (the solver's ConvergenceError) in the first Newton
    # iteration halves the increment: the path then starts at 5 deg instead of 10 deg and
    # ends at the same equilibrium (end torque within the Newton tolerance, 1e-8).
    kw = _strip_to(np.deg2rad(20.0))
    plain = solve_solid_nonlinear(**kw)
    assert np.allclose(np.rad2deg(plain.angles), [0, 10, 20], rtol=0, atol=1e-12)
    _failing_solve(monkeypatch, ConvergenceError("CHOLMOD: matrix not positive definite"), 2)
    cut = solve_solid_nonlinear(**kw)
    assert np.rad2deg(cut.angles[1]) == pytest.approx(5.0, abs=1e-12)
    assert cut.angles[-1] == plain.angles[-1]
    assert abs(cut.torques[-1] / plain.torques[-1] - 1) < 1e-8


@pytest.mark.parametrize("exc", [RuntimeError("a bug"), ModelError("bad data"),
                                 TypeError("bad data"), ValueError("bad data")])
def test_newton_lets_errors_other_than_the_solvers_propagate(monkeypatch, exc) -> None:
    # Only the solver's own conditions (ConvergenceError) cut the step; any other error in
    # a Newton iteration is a bug or bad data and ends the solve as it is.
    _failing_solve(monkeypatch, exc, 2)
    with pytest.raises(type(exc)) as raised:
        solve_solid_nonlinear(**_strip_to(np.deg2rad(20.0)))
    assert raised.value is exc


def test_solid_errors() -> None:
    t = T38
    m, tags = strip_mesh(2 * t, t, t, 1, 2)
    with pytest.raises(ModelError):
        solve_solid(m, MAT)  # no supports
    with pytest.raises(ModelError):
        solve_solid(m, MAT, cell_tags=tags, clamped_regions=[7])  # unknown tag


@pytest.mark.slow
def test_nonlinear_trapezoid_stiffening_long_strip() -> None:
    # Comparison with the leading-order trapezoid (Wagner/Buckley) effect for a strip with
    # axially fixed ends: T = GJ phi' + (E/2) phi'^3 I_4, I_4 = int r^4 dA (fibres at
    # radius r stretched by phi'^2 r^2 / 2).  Clamp warping restraint and the b/t = 10
    # section make this approximate: the FE stiffening must be within 30 % of the formula.
    t = T38
    b = 10 * t
    L = 10 * b
    m, tags = strip_mesh(L, b, t, 10, 2)
    kw = dict(cell_tags=tags, clamped_regions=[1])
    th = np.pi / 3
    k_lin = solve_solid(m, MAT, driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), 1e-3), **kw).stiffness
    rn = solve_solid_nonlinear(m, MAT, driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), th), **kw)
    stiff_fe = rn.torques[-1] / (k_lin * th) - 1
    phi = th / L
    i4 = b * t * (b**4 / 80 + b**2 * t**2 / 72 + t**4 / 80)
    gj = MAT.G * beta_sv(b, t) * b * t**3
    stiff_th = 0.5 * MAT.E * phi**2 * i4 / gj
    assert abs(stiff_fe / stiff_th - 1) < 0.3, (stiff_fe, stiff_th)


def test_nonlinear_modified_newton_same_equilibrium(monkeypatch) -> None:
    # chord steps with a reused factorisation (opt-in) converge to the same equilibrium
    # within the (unchanged) tolerances, with fewer tangent factorisations
    t = T38
    b = 2.6 * t
    m, tags = strip_mesh(3 * b, b, t, 3, 2)
    kw = dict(cell_tags=tags, clamped_regions=[1],
              driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), np.pi / 3))
    full = solve_solid_nonlinear(m, MAT, **kw)
    calls = {"n": 0}
    # the module the solver uses (the top-level ``fem`` package is another copy of it)
    import flexure.fem._continuum._solvers as solvers

    orig = solvers.SPDSolver.solve

    def counting(self, K, b, info=None):
        calls["n"] += 1
        return orig(self, K, b, info)

    monkeypatch.setattr(solvers.SPDSolver, "solve", counting)
    mod = solve_solid_nonlinear(m, MAT, nonlinear_options=NonlinearOptions(reuse_tangent=True),
                                **kw)
    assert mod.angles[-1] == full.angles[-1]
    assert abs(mod.torques[-1] / full.torques[-1] - 1) < 1e-8
    assert np.allclose(mod.displacement, full.displacement, rtol=0,
                       atol=1e-8 * np.abs(full.displacement).max())
    assert 0 < calls["n"] < int(full.iterations.sum())


def test_nonlinear_thin_leaf_60_degrees_in_few_increments() -> None:
    # A 1 mm x 0.1 mm x 38 um leaf bent across its thickness by a drive turning about the
    # leaf's middle: with the cylindrical predictor (free nodes continue their last motion
    # about the drive axis) 5 deg increments converge without step cutting, to the same
    # end torque as 1 deg increments within the solver tolerance.
    t = T38
    L, b = 1e-3, 1e-4
    m, tags = strip_mesh(L, b, t, 1, 1, hx=b)
    kw = dict(cell_tags=tags, clamped_regions=[1],
              driven=RigidRotation(2, (b / 2 + L / 2, 0, 0), (0, 1, 0), np.pi / 3))

    def run(step_deg: float):
        s = np.deg2rad(step_deg)
        return solve_solid_nonlinear(
            m, MAT, nonlinear_options=NonlinearOptions(initial_step=s, max_step=s), **kw)

    coarse, fine = run(5.0), run(1.0)
    assert np.allclose(coarse.angles, np.deg2rad(np.arange(0, 61, 5)), rtol=0, atol=1e-14)
    assert len(coarse.angles) - 1 == 12  # no step cutting
    assert abs(coarse.torques[-1] / fine.torques[-1] - 1) < 1e-8
    assert np.allclose(coarse.displacement, fine.displacement, rtol=0,
                       atol=1e-8 * np.abs(fine.displacement).max())


def test_prescribed_boundary_displacement_patch_test() -> None:
    # Patch test (Zienkiewicz & Taylor, The Finite Element Method, vol. 1, ch. 10): a
    # linear displacement u = A x prescribed on the whole boundary of a block has the
    # uniform strain eps = (A + A^T)/2 as its exact solution; TetP2 must reproduce it
    # inside (displacement and Hooke's-law stress to round-off, 1e-9 relative).
    m = fe.MeshTet.init_tensor(np.linspace(0, 1e-4, 4), np.linspace(0, 6e-5, 3),
                               np.linspace(0, 4e-5, 3))
    A = np.array([[1.0, 0.3, -0.2], [0.1, -0.5, 0.4], [0.2, 0.0, 0.7]]) * 1e-3
    probe = SolidModel(m, MAT, clamped_facets=m.boundary_facets())
    nodes = probe.clamped_nodes
    x = probe.points
    r = solve_solid(m, MAT, prescribed=(nodes, x[nodes] @ A.T))
    np.testing.assert_allclose(r.displacement, x @ A.T, rtol=0, atol=1e-9 * np.abs(A).max()
                               * 1e-4)
    eps = 0.5 * (A + A.T)
    lam, mu = MAT.lame
    sig = lam * np.trace(eps) * np.eye(3) + 2 * mu * eps
    voigt = np.array([sig[0, 0], sig[1, 1], sig[2, 2], sig[1, 2], sig[0, 2], sig[0, 1]])
    np.testing.assert_allclose(r.stress, np.tile(voigt, (len(x), 1)), rtol=0,
                               atol=1e-9 * np.abs(voigt).max())
    b = 2.6 * T38
    sm, tags = strip_mesh(3 * b, b, T38, 3, 2)
    mid = int(np.argmin(np.abs(sm.p[0] - 2 * b)))  # a free vertex in the middle
    with pytest.raises(ModelError, match="prescribed"):
        solve_solid_nonlinear(sm, MAT, cell_tags=tags, clamped_regions=[1],
                              driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), 0.1),
                              prescribed=([mid], np.zeros((1, 3))))
    with pytest.raises(ModelError, match="prescribed"):
        SolidModel(m, MAT, prescribed=(nodes, np.zeros((len(nodes) - 1, 3))))
