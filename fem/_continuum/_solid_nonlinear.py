"""Geometrically nonlinear path of the 3D solid: Newton with angle stepping about a drive axis.

Total Lagrangian, Saint Venant-Kirchhoff (the model, tangent and stress:
:mod:`fem._continuum._solid`); each increment starts from a cylindrical predictor
about the drive axis, failing increments are halved, quick ones grown by 1.5; the
factorisation's ordering (CHOLMOD) or AMG hierarchy is kept for the whole path.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from skfem import (
    MeshHex,
    MeshTet,
)

from flexure.fem._continuum._common import (
    IsotropicMaterial,
)
from flexure.fem._continuum._solid import SolidModel, _model, von_mises
from flexure.fem._continuum._solvers import SPDSolver
from flexure.fem._errors import ConvergenceError, ModelError

__all__ = ["NonlinearOptions", "NonlinearSolidResult", "solve_solid_nonlinear"]


@dataclass(frozen=True)
class NonlinearOptions:
    """Newton–Raphson controls of :func:`solve_solid_nonlinear`.

    Attributes
    ----------
    initial_step : float, rad
        First angle increment (clipped to the target).
    max_step : float, rad
        Largest increment.
    min_step : float, rad
        Smallest increment before giving up with ``ConvergenceError``.
    max_iterations : int
        Newton iterations per increment.
    force_tol : float
        Converged when ``||r_free|| <= force_tol * max(||R_reaction||, 1e-30)``.
    displacement_tol : float
        ... and ``||du|| <= displacement_tol * ||u||``.
    growth : float
        Step growth factor after an increment converging in <= 4 Newton iterations
        (tangent factorisations).
    reuse_tangent : bool
        Modified Newton (off by default: every iteration then uses the consistent
        tangent).  On: after an iteration whose residual contracted by at least
        ``reuse_contraction``, the next iterations are chord steps with the last
        factorised tangent as long as each contracts the residual by that factor; a
        chord step that does not reduce the residual is undone and replaced by a full
        Newton step.  Chord steps cost one internal-force evaluation and one
        back-substitution each (no assembly or factorisation), so this pays when the
        factorisation dominates (SuperLU, large meshes).  Convergence criteria are the
        same; ``iterations`` then counts chord steps too; at most ``max_iterations``
        factorisations and ``3 max_iterations`` steps per increment.
    reuse_contraction : float
        Contraction ``||r_k|| / ||r_{k-1}||`` required to take / keep taking chord steps.
    """

    initial_step: float = np.deg2rad(10.0)
    max_step: float = np.deg2rad(15.0)
    min_step: float = np.deg2rad(1e-3)
    max_iterations: int = 20
    force_tol: float = 1e-8
    displacement_tol: float = 1e-8
    growth: float = 1.5
    reuse_tangent: bool = False
    reuse_contraction: float = 0.25


@dataclass(frozen=True)
class NonlinearSolidResult:
    """Geometrically nonlinear rotation path.

    Attributes
    ----------
    angles : ndarray, shape (m,), float, rad
        Converged drive angles, starting at 0 and ending exactly at the target.
    torques : ndarray, shape (m,), float, N·m
        Reaction torque about the drive axis at each angle.
    iterations : ndarray, shape (m,), int
        Newton iterations of each increment (0 for the initial state).
    points, cells, cell_type : see :class:`SolidResult`
    displacement : ndarray, shape (n, 3), float, m
        At the final angle.
    stress : ndarray, shape (n, 6), float, Pa
        Cauchy stress at the final angle ``(xx, yy, zz, yz, xz, xy)``.
    von_mises : ndarray, shape (n,), float, Pa
    ndof : int
    von_mises_path : ndarray, shape (m, n), float, Pa, or None
        Nodal von Mises stress at every angle of ``angles`` (row 0 zero, the last
        row ``von_mises``), if asked for with ``stress_path``.
    """

    angles: np.ndarray
    torques: np.ndarray
    iterations: np.ndarray
    points: np.ndarray
    cells: np.ndarray
    cell_type: str
    displacement: np.ndarray
    stress: np.ndarray
    von_mises: np.ndarray
    ndof: int
    von_mises_path: np.ndarray | None = None


def solve_solid_nonlinear(
    mesh: MeshTet | MeshHex | tuple[np.ndarray, np.ndarray] | SolidModel,
    material: IsotropicMaterial | None = None,
    *,
    nonlinear_options: NonlinearOptions | None = None,
    stress_path: bool = False,
    progress: Callable[[float, int], None] | None = None,
    **kwargs: object,
) -> NonlinearSolidResult:
    """Geometrically nonlinear (total Lagrangian, St Venant–Kirchhoff) rigid rotation.

    The driven region is turned to ``driven.angle`` exactly, in increments, with the exact
    rigid motion ``u = (R(theta) - I)(X - X0)`` of its nodes; the clamped region is fixed.

    Parameters
    ----------
    mesh, material, **kwargs
        As :func:`solve_solid`; ``driven`` is required and tractions are not supported.
    nonlinear_options : NonlinearOptions, optional
    stress_path : bool
        Also recover the nodal von Mises stress at every converged angle
        (:attr:`NonlinearSolidResult.von_mises_path`; one stress recovery per
        increment).
    progress : callable, optional
        ``progress(fraction, iterations)`` after every Newton iteration (tangent
        factorisation) and every converged increment: ``fraction`` is the converged
        share of the path, ``theta / angle`` (0 to 1), ``iterations`` the Newton
        iterations so far (failed increments included).  An exception it raises ends
        the solve.

    Returns
    -------
    NonlinearSolidResult
        Converged path only.

    Raises
    ------
    ConvergenceError
        If an increment fails at ``min_step``; ``last_converged`` is the last converged
        angle (rad).  No unconverged result is ever returned.
    """
    model = _model(mesh, material, kwargs)
    if model.driven is None:
        raise ModelError("solve_solid_nonlinear needs a driven region")
    if np.any(model.f_ext):
        raise ModelError("tractions are not supported by the nonlinear solver")
    if model.prescribed_nodes.size:
        raise ModelError("prescribed displacements are not supported by the nonlinear solver")
    nl = nonlinear_options or NonlinearOptions()
    target = float(model.driven.angle)
    sign = 1.0 if target >= 0 else -1.0
    free = model.free_dofs
    dn3 = (3 * model.driven_nodes[:, None] + np.arange(3)).ravel()
    u = np.zeros(model.ndof)
    u_prev = u
    angles, torques, iters = [0.0], [0.0], [0]
    path: list[np.ndarray] = [np.zeros(len(model.points))] if stress_path else []
    theta = 0.0
    step = min(nl.initial_step, nl.max_step, abs(target))
    solver = SPDSolver(model.options.solver, near_nullspace=model.near_nullspace())
    u_lin: np.ndarray | None = None
    n_iterations = 0

    def tick() -> None:
        nonlocal n_iterations
        n_iterations += 1
        if progress is not None:
            progress(theta / target if target else 1.0, n_iterations)

    while abs(theta) < abs(target) * (1 - 1e-14):
        step = min(step, abs(target) - abs(theta))
        trial = target if abs(abs(theta) + step - abs(target)) < 1e-12 * abs(target) \
            else theta + sign * step
        # predictor: the free nodes continue their last converged motion in cylindrical
        # coordinates about the drive axis (first increment: the linear solution)
        if len(angles) > 1:
            ratio = (trial - theta) / (angles[-1] - angles[-2])
            u_start = _predict(model, u_prev, u, ratio, angles[-1] - angles[-2])
        else:
            if u_lin is None:
                u_lin = _linear_direction(model, solver)
            u_start = _predict(model, u, u, trial, 1.0, du=u_lin)
        ok, u_new, n_it, n_fact, f_int = _newton(model, u_start, trial, dn3, free, nl, solver,
                                                 tick)
        if not ok:
            step *= 0.5
            if step < nl.min_step:
                raise ConvergenceError(
                    f"Newton failed at angle {np.rad2deg(trial):.4g} deg with step below "
                    f"min_step; last converged angle {np.rad2deg(theta):.4g} deg",
                    last_converged=theta,
                )
            continue
        u_prev, u, theta = u, u_new, trial
        R = f_int.copy()
        R[free] = 0.0
        angles.append(theta)
        torques.append(model.torque(R, u))
        iters.append(n_it)
        if stress_path and abs(theta) < abs(target) * (1 - 1e-14):
            path.append(von_mises(model.stress_at_nodes(u, nonlinear=True)))
        if (n_fact if nl.reuse_tangent else n_it) <= 4:
            step = min(step * nl.growth, nl.max_step)
        if progress is not None:
            progress(theta / target, n_iterations)
    stress = model.stress_at_nodes(u, nonlinear=True)
    vm = von_mises(stress)
    if stress_path:
        path.append(vm)
    return NonlinearSolidResult(
        angles=np.array(angles),
        torques=np.array(torques),
        iterations=np.array(iters),
        points=model.points,
        cells=model.output_cells(),
        cell_type=model.cell_type,
        displacement=u.reshape(-1, 3).copy(),
        stress=stress,
        von_mises=vm,
        ndof=model.ndof,
        von_mises_path=np.array(path) if stress_path else None,
    )


def _linear_direction(model: SolidModel, solver: SPDSolver) -> np.ndarray:
    """Linear (small-rotation) displacement per radian of drive angle, shape (3n,)."""
    K = model.linear_stiffness()
    u = np.zeros(model.ndof)
    u.reshape(-1, 3)[model.driven_nodes] = model.prescribed(1.0, linear=True)
    free = model.free_dofs
    u[free] = solver.solve(model.free_block(K), -(K @ u)[free])
    return u


def _predict(model: SolidModel, u0: np.ndarray, u1: np.ndarray, ratio: float,
             dtheta: float, du: np.ndarray | None = None) -> np.ndarray:
    """Predicted displacement (3n,) for the next increment.

    The motion of every free node from ``u0`` to ``u1`` (or the infinitesimal motion
    ``du`` at ``u1``), taken over the drive increment ``dtheta``, is continued by
    ``ratio`` times that motion in cylindrical coordinates about the drive axis: turn
    about the axis, change of radius, axial shift.  A rigidly turning node is thus
    predicted exactly (a Cartesian secant would cut the arc by ``r dtheta^2 / 2``, which
    strains the elements next to the driven region far beyond their bending strain and
    makes Newton diverge on thin leaves).  Nodes turning by more than the drive (those
    near the axis, which mostly translate) are blended linearly into the Cartesian
    secant, which they keep from twice the drive's turn on.
    """
    a, x0 = model.axis, model.axis_point
    fn = model.free_nodes
    X = model.points[fn]
    U1 = u1.reshape(-1, 3)[fn]
    q1 = X + U1 - x0
    z1 = q1 @ a
    q1 -= z1[:, None] * a
    rho1 = np.linalg.norm(q1, axis=1)
    tiny = 1e-9 * max(float(np.max(rho1, initial=0.0)), 1e-300)
    ok = rho1 > tiny
    e1 = np.zeros_like(q1)
    e1[ok] = q1[ok] / rho1[ok, None]
    t1 = np.cross(a, e1)
    if du is None:
        D = U1 - u0.reshape(-1, 3)[fn]  # secant motion of the last increment
        q0 = q1 - D + (D @ a)[:, None] * a
        rho0 = np.linalg.norm(q0, axis=1)
        ok &= rho0 > tiny
        dphi = -np.arctan2(np.einsum("ij,ij->i", q0, t1), np.einsum("ij,ij->i", q0, e1))
        drho = rho1 - rho0
    else:
        D = du.reshape(-1, 3)[fn]
        dphi = np.zeros(len(fn))
        dphi[ok] = np.einsum("ij,ij->i", D[ok], t1[ok]) / rho1[ok]
        drho = np.einsum("ij,ij->i", D, e1)
    dz = D @ a
    # weight of the cylindrical map: 1 up to the drive's turn, 0 from twice it on
    w = np.where(ok, np.clip(2.0 - np.abs(dphi) / abs(dtheta), 0.0, 1.0), 0.0)
    alpha = ratio * dphi
    rho = np.maximum(rho1 + ratio * drho, 0.0)
    qn = rho[:, None] * (np.cos(alpha)[:, None] * e1 + np.sin(alpha)[:, None] * t1)
    Uc = x0 + qn + (z1 + ratio * dz)[:, None] * a - X
    Un = U1 + ratio * D  # Cartesian secant
    Un += w[:, None] * (Uc - Un)
    u = u1.copy()
    u.reshape(-1, 3)[fn] = Un
    return u


def _newton(model: SolidModel, u0: np.ndarray, angle: float, dn3: np.ndarray,
            free: np.ndarray, nl: NonlinearOptions, solver: SPDSolver,
            tick: Callable[[], None] | None = None
            ) -> tuple[bool, np.ndarray, int, int, np.ndarray]:
    """One increment; returns (converged, u, steps, factorisations, f_int).

    ``tick()`` is called after every factorised Newton step."""
    u = u0.copy()
    u[dn3] = model.prescribed(angle, linear=False).ravel()
    prev = float("inf")
    n_fact = 0
    chord_ok = nl.reuse_tangent
    last_chord = False
    u_back = f_back = None
    max_steps = 3 * nl.max_iterations if nl.reuse_tangent else nl.max_iterations
    for it in range(1, max_steps + 1):
        # the first iteration of an increment always needs the tangent; later ones first
        # evaluate the (cheap, ~1/8 of the tangent) internal force alone
        f_int, K = model.internal_force_and_tangent(u, tangent=it == 1)
        r = -f_int[free]
        rn = float(np.linalg.norm(r))
        if last_chord and not rn < prev:
            # the chord step did not reduce the residual: undo it, full Newton from here
            assert u_back is not None and f_back is not None
            u, f_int, chord_ok = u_back, f_back, False
            r = -f_int[free]
            rn = float(np.linalg.norm(r))
        ref = max(float(np.linalg.norm(np.delete(f_int, free))), 1e-30)
        if not np.isfinite(rn) or (it > 3 and rn > 1e3 * prev):
            return False, u0, it, n_fact, f_int
        if K is None and rn <= nl.force_tol * ref:
            # residual converged: check the correction with the last factorisation
            # (a tangent of the previous iterate) instead of factorising a new tangent
            du = solver.resolve(r)
            if du is not None and np.all(np.isfinite(du)):
                unew = u.copy()
                unew[free] += du
                unorm = max(float(np.linalg.norm(unew)), 1e-300)
                if float(np.linalg.norm(du)) <= nl.displacement_tol * unorm:
                    f_int, _ = model.internal_force_and_tangent(unew, tangent=False)
                    return True, unew, it, n_fact, f_int
        if chord_ok and K is None and rn <= nl.reuse_contraction * prev:
            du = solver.resolve(r)  # chord step with the last factorised tangent
            if du is not None and np.all(np.isfinite(du)):
                u_back, f_back = u.copy(), f_int
                u[free] += du
                prev, last_chord = rn, True
                continue
        last_chord = False
        if n_fact >= nl.max_iterations:
            break
        if K is None:
            _, K = model.internal_force_and_tangent(u)
        assert K is not None
        try:
            du = solver.solve(model.free_block(K), r)
        except ConvergenceError:
            # the solver's own conditions (singular or indefinite tangent, residual of
            # the direct solve too large, CG not converged) cut the step; anything else
            # (bad data, a bug) propagates
            return False, u0, it, n_fact, f_int
        n_fact += 1
        if tick is not None:
            tick()
        u[free] += du
        prev = float(rn)
        unorm = max(float(np.linalg.norm(u)), 1e-300)
        if rn <= nl.force_tol * ref and float(np.linalg.norm(du)) <= nl.displacement_tol * unorm:
            f_int, _ = model.internal_force_and_tangent(u, tangent=False)
            return True, u, it, n_fact, f_int
    return False, u0, max_steps, n_fact, np.zeros_like(u)

