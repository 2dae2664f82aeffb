"""Implicit transient dynamics of co-rotational frames: generalized-alpha with Newton per step.

Scheme
------
The generalized-alpha method of J. Chung and G. M. Hulbert (J. Appl. Mech. 60 (1993)
371-375) in the form of M. Arnold and O. Bruls (Multibody Syst. Dyn. 18 (2007) 185-202,
eqs. 9-11), which satisfies the equations of motion *at the time points*,

    f_int(q_{n+1}) + M q''_{n+1} + f_damp(v_{n+1}) = f_ext(t_{n+1}),

with an auxiliary ("pseudo") acceleration ``a``:

    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1},
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1},
    (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) q''_{n+1} + alpha_f q''_n,

``alpha_m = (2 rho - 1)/(rho + 1)``, ``alpha_f = rho/(rho + 1)``,
``gamma = 1/2 - alpha_m + alpha_f``, ``beta = (1 - alpha_m + alpha_f)^2 / 4`` for the
spectral radius at infinity ``rho`` (Chung & Hulbert eqs. 25-27): second-order accurate,
unconditionally stable for linear problems, high frequencies damped for ``rho < 1``.

Rotations (Lie-group form of O. Bruls and A. Cardona, J. Comput. Nonlinear Dyn. 5 (2010)
031002, simplified): every node carries its spatial angular velocity and acceleration as
3-vectors; the rotational "increment" ``q_{n+1} - q_n`` above is the spatial incremental
rotation vector ``log(R_{n+1} R_n^T)`` (so ``R_{n+1} = exp(h w_n + ...) R_n``, which
matches ``R(t + h)`` to O(h^3)).

Kinematics of every node, slaves included
-----------------------------------------
Positions and rotations come from the co-rotational state (slaves exactly at
``x_m + R_m r0``); the Newmark relations above are applied to *each node's own* position
history, so the acceleration of a point mass on a rigid arm contains its centripetal part
``-|w|^2 r`` exactly to the order of the scheme (a linearised slave map would lose it).

Inertia and damping
-------------------
* Beams: the consistent mass (``rho`` of the model, Przemieniecki) in the *current* element
  frames times the nodal accelerations; its convective (gyroscopic) terms are left out
  (constant-mass co-rotational approximation, M. A. Crisfield, Int. J. Numer. Meth. Eng. 30
  (1990) 1173-1180 discusses the same choice; error O(element angular rate^2), negligible
  for thin flexures whose own inertia is small).
* :class:`FramePointMass`: ``m x''`` and, for a rotary inertia ``J0`` (reference axes),
  ``J q''_rot + w x (J w)`` with ``J = R J0 R^T`` (Euler's equations in spatial form).
* :class:`FrameDashpot`: a linear dashpot from a node to the ground (fixed space),
  ``F = -c (v . n) n`` along a unit direction ``n`` (fixed in space, or turning with the
  node, ``n = R n0``), or ``F = -c v`` (isotropic).

Newton per step
---------------
Unknowns are the reduced DOFs (independent nodes: translations and spatial spins, as in the
static solver). The iteration matrix is ``K_t + c_m M + c_v C`` with
``c_m = (1 - alpha_m) / ((1 - alpha_f) beta h^2)``, ``c_v = gamma / (beta h)``, ``K_t`` the
consistent co-rotational tangent including the rigid-offset terms of the slaves' total
(elastic, inertial, damping, external) force, ``M`` and ``C`` mapped onto the masters
(``T^T M T``). It omits the derivatives of the mass and dashpot directions with respect to
rotation, so Newton converges linearly at a fast rate instead of quadratically; the
acceptance test does not depend on the matrix. A step is accepted when both

* ``||W r_free|| <= force_tol * max(||W f_int||, ||W f_inertia||, ||W f_ext||)`` (or the
  floating-point floor of the static solver), and
* the Newton correction computed *at* the accepted state is below ``disp_tol``
  (translations relative to the model size ``L_ref``, rotations in rad);

``W`` weights forces by ``L_ref``. A step that fails after ``max_iterations`` is retried
as two half steps (recursively, ``max_cuts`` deep; the recorded steps stay on the fixed
grid ``t0 + k h``); then :class:`ConvergenceError` is raised: no unconverged step is ever
taken.

Start
-----
At rest in the reference configuration at ``t = t0``; the prescribed DOFs move with
``values * g(t)`` and start with velocity ``values * g'(t0)``; initial accelerations are
zero for the free DOFs (a start transient, damped like any other).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure.fem._errors import ConvergenceError, ModelError, SingularMatrixError
from flexure.fem._frame._corotational import local_state
from flexure.fem._frame._elements import to_global
from flexure.fem._frame._model import FrameLoadCase, FrameModel, FramePointMass
from flexure.fem._frame._nonlinear import Evaluator, FrameState, _roundoff_floor
from flexure.fem._frame._rotations import rotation_matrix, rotation_vector, skew

__all__ = ["FrameDashpot", "FrameTransient", "TransientOptions", "generalized_alpha",
           "sine_history"]

_F = NDArray[np.float64]
History = Callable[[float], tuple[float, float, float]]


def generalized_alpha(spectral_radius: float) -> tuple[float, float, float, float]:
    """``(alpha_m, alpha_f, gamma, beta)`` of Chung & Hulbert (1993), eqs. 25-27."""
    r = float(spectral_radius)
    if not 0.0 <= r <= 1.0:
        raise ModelError(f"spectral_radius must be in [0, 1], got {r}")
    am = (2.0 * r - 1.0) / (r + 1.0)
    af = r / (r + 1.0)
    gamma = 0.5 - am + af
    beta = 0.25 * (1.0 - am + af) ** 2
    return am, af, gamma, beta


@dataclass(frozen=True)
class FrameDashpot:
    """Linear dashpot from a node to the ground (fixed space).

    Parameters
    ----------
    node : int
    coefficient : float, N s/m
    direction : (3,) float, optional
        Line of action (normalised here); None: isotropic, ``F = -c v``.
    body_fixed : bool
        The direction turns with the node (``n = R n0``, e.g. the normal of a wing carried
        by the node); False: fixed in space.
    """

    node: int
    coefficient: float
    direction: Sequence[float] | _F | None = None
    body_fixed: bool = True

    def __post_init__(self) -> None:
        if not (math.isfinite(self.coefficient) and self.coefficient >= 0.0):
            raise ModelError(f"dashpot coefficient must be >= 0, got {self.coefficient}")
        if self.direction is not None:
            d = np.asarray(self.direction, dtype=float)
            if d.shape != (3,) or not np.linalg.norm(d) > 0.0:
                raise ModelError("dashpot direction must be a non-zero (3,) vector")


@dataclass(frozen=True)
class TransientOptions:
    """Settings of :class:`FrameTransient`.

    Parameters
    ----------
    time_step : float, s
        Fixed step h.
    spectral_radius : float
        rho_inf in [0, 1] of the generalized-alpha method (1: no numerical damping;
        default 0.9).
    force_tol, disp_tol : float
        Acceptance tolerances (module docstring).
    max_iterations : int
        Newton iterations per step before the step is cut.
    max_cuts : int
        A failed step is retried as two half steps, at most this many halvings deep
        (0: no cutting), before :class:`ConvergenceError`.
    """

    time_step: float
    spectral_radius: float = 0.9
    force_tol: float = 1e-8
    disp_tol: float = 1e-10
    max_iterations: int = 40
    max_cuts: int = 4

    def __post_init__(self) -> None:
        if not (math.isfinite(self.time_step) and self.time_step > 0.0):
            raise ModelError(f"time_step must be positive, got {self.time_step}")
        generalized_alpha(self.spectral_radius)
        if self.max_iterations < 1:
            raise ModelError("max_iterations must be >= 1")
        if not 0 <= self.max_cuts <= 20:
            raise ModelError("max_cuts must be in [0, 20]")


def _constant(t: float) -> tuple[float, float, float]:
    return 1.0, 0.0, 0.0


def sine_history(amplitude: float, omega: float, phase: float = 0.0) -> History:
    """``g(t) = amplitude sin(omega t + phase)`` with its first two derivatives."""

    def g(t: float) -> tuple[float, float, float]:
        s, c = math.sin(omega * t + phase), math.cos(omega * t + phase)
        return amplitude * s, amplitude * omega * c, -amplitude * omega**2 * s

    return g


class FrameTransient:
    """Time integrator of a co-rotational frame (module docstring); holds the current state.

    Parameters
    ----------
    model : FrameModel
    loads : FrameLoadCase
        Supports; prescribed values are scaled by ``motion`` (``values * g(t)``: translations
        exactly, fully prescribed rotations as ``exp(g theta)``), forces by ``force_history``.
    options : TransientOptions
    motion : callable t -> (g, g', g''), optional
        Time history of the prescribed motions (default constant 1). ``g(t0)`` must be 0
        where values are non-zero (start in the reference configuration).
    force_history : callable t -> float, optional
        Scale of ``loads.forces`` (default 1).
    point_masses : sequence of FramePointMass
    dashpots : sequence of FrameDashpot
    t0 : float, s
    initial_velocity : (n, 6) float, optional, m/s and rad/s
        Velocities of all nodes at ``t0`` (e.g. the whole structure moving with its
        supports, which avoids the strain of a velocity jump at the supports). Default: the
        prescribed velocities ``values * g'(t0)`` at the supports (carried rigidly by their
        rigid bodies), rest elsewhere. Slaves are set from their masters either way.

    Attributes
    ----------
    time : float, s
    positions : (n, 3) float, m
    rotations : (n, 3, 3) float
    velocities : (n, 6) float, m/s and rad/s (spatial angular velocity)
    accelerations : (n, 6) float, m/s^2 and rad/s^2
    reactions : (n, 6) float, N and N m
        Support forces at fixed DOFs (independent nodes; elastic, inertial and damping),
        zero elsewhere.
    iterations : int
        Newton iterations of the last step (with its cut substeps and failed attempts).
    """

    def __init__(self, model: FrameModel, loads: FrameLoadCase, options: TransientOptions, *,
                 motion: History | None = None, force_history: Callable[[float], float] | None
                 = None, point_masses: Sequence[FramePointMass] = (),
                 dashpots: Sequence[FrameDashpot] = (), t0: float = 0.0,
                 initial_velocity: ArrayLike | None = None) -> None:
        n = model.n_nodes
        for pm in point_masses:
            if not 0 <= pm.node < n or not (math.isfinite(pm.mass) and pm.mass >= 0.0):
                raise ModelError(f"bad point mass on node {pm.node} (mass {pm.mass})")
        for dp in dashpots:
            if not 0 <= dp.node < n:
                raise ModelError(f"dashpot node {dp.node} out of range")
        self.model, self.options = model, options
        self.motion = motion or _constant
        self.force_history = force_history or (lambda t: 1.0)
        self.forces = np.array(loads.forces)
        self.ev = Evaluator(model, FrameLoadCase(loads.fixed, loads.prescribed, np.zeros((n, 6))))
        s = self.ev.sys
        self.sys = s
        self.am, self.af, self.gamma, self.beta = generalized_alpha(options.spectral_radius)
        self.masses = list(point_masses)
        self.dashpots = list(dashpots)
        self._pm_nodes = np.array([p.node for p in point_masses], dtype=np.int64)
        self._pm_m = np.array([float(p.mass) for p in point_masses])
        self._pm_j = np.array([p.matrix()[3:, 3:] for p in point_masses]).reshape(-1, 3, 3)
        self._dp_nodes = np.array([d.node for d in dashpots], dtype=np.int64)
        self._dp_c = np.array([float(d.coefficient) for d in dashpots])
        self._dp_n0 = np.array([np.zeros(3) if d.direction is None else
                                np.asarray(d.direction, float) / np.linalg.norm(d.direction)
                                for d in dashpots]).reshape(-1, 3)
        self._dp_iso = np.array([d.direction is None for d in dashpots], dtype=bool)
        self._dp_body = np.array([d.body_fixed for d in dashpots], dtype=bool)
        p = model.props
        self._m12 = p["M12"]
        self._has_beam_mass = bool(np.any(p["rho"] > 0.0))
        g, gd, _ = self.motion(t0)
        if g != 0.0 and np.any(loads.prescribed != 0.0):
            raise ModelError(f"motion g(t0) = {g} must be 0 (start in the reference state)")
        self.time = float(t0)
        self.positions = np.array(model.nodes, dtype=float)
        self.rotations = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
        # Rigid velocity field of every node from its master's (prescribed) velocity.
        vm = np.zeros((n, 6))
        vm[s.indep] = (gd * s.values * s.fixed).reshape(-1, 6)
        if initial_velocity is not None:
            v_init = np.asarray(initial_velocity, dtype=float)
            if v_init.shape != (n, 6) or not np.all(np.isfinite(v_init)):
                raise ModelError(f"initial_velocity must be a finite ({n}, 6) array")
            vm[s.indep] = np.where(s.fixed.reshape(-1, 6), vm[s.indep], v_init[s.indep])
        vm = vm[model.master]
        vel = vm.copy()
        vel[:, :3] += np.cross(vm[:, 3:], self.positions - self.positions[model.master])
        self.velocities = vel
        self.accelerations = np.zeros((n, 6))
        self._pseudo = np.zeros((n, 6))
        self.reactions = np.zeros((n, 6))
        self.iterations = 0
        self.steps = 0
        self._sc = np.tile([1.0 / self.ev.l_ref] * 3 + [1.0] * 3, s.ndof // 6)

    # -- kinematics -----------------------------------------------------------------
    def _kinematics(self, x: _F, rot: _F, h: float) -> tuple[_F, _F]:
        """Velocities and accelerations (n, 6) of all nodes at the trial state."""
        b, g = self.beta, self.gamma
        dq = np.empty_like(self.velocities)
        dq[:, :3] = x - self.positions
        dq[:, 3:] = rotation_vector(rot @ np.swapaxes(self.rotations, 1, 2))
        a0, v0 = self._pseudo, self.velocities
        a1 = (dq - h * v0 - h * h * (0.5 - b) * a0) / (b * h * h)
        v1 = v0 + h * (1.0 - g) * a0 + h * g * a1
        acc = ((1.0 - self.am) * a1 + self.am * a0 - self.af * self.accelerations) / (
            1.0 - self.af)
        self._trial_pseudo = a1
        return v1, acc

    def _dashpot_dirs(self, rot: _F) -> _F:
        n = self._dp_n0.copy()
        body = self._dp_body & ~self._dp_iso
        if np.any(body):
            n[body] = np.einsum("kij,kj->ki", rot[self._dp_nodes[body]], n[body])
        return n

    def _extra_forces(self, x: _F, rot: _F, vel: _F, acc: _F) -> tuple[_F, _F, _F]:
        """Nodal (n, 6) inertial and damping forces and the element mass matrices (m,12,12)."""
        m = self.model
        el = m.elements
        f_in = np.zeros((m.n_nodes, 6))
        me = np.zeros((0, 12, 12))
        if self._has_beam_mass:
            _, frames, _, _, _ = local_state(x[el[:, 0]], x[el[:, 1]], rot[el], m.frames,
                                             m.lengths)
            me = to_global(self._m12, frames)
            fe = np.einsum("mij,mj->mi", me, acc[el].reshape(-1, 12))
            f_in += self.sys.nodal_element_sum(fe)
        if self._pm_nodes.size:
            nd = self._pm_nodes
            r = rot[nd]
            js = r @ self._pm_j @ np.swapaxes(r, 1, 2)
            w = vel[nd, 3:]
            tq = np.einsum("kij,kj->ki", js, acc[nd, 3:]) + np.cross(
                w, np.einsum("kij,kj->ki", js, w))
            np.add.at(f_in, nd, np.concatenate([self._pm_m[:, None] * acc[nd, :3], tq], 1))
        f_d = np.zeros((m.n_nodes, 6))
        if self._dp_nodes.size:
            nd = self._dp_nodes
            v = vel[nd, :3]
            dirs = self._dashpot_dirs(rot)
            along = np.einsum("ki,ki->k", v, dirs)[:, None] * dirs
            fd = self._dp_c[:, None] * np.where(self._dp_iso[:, None], v, along)
            np.add.at(f_d[:, :3], nd, fd)
        return f_in, f_d, me

    def _nodal_blocks(self, rot: _F, offsets: _F, cm: float, cv: float) -> _F:
        """(n_i, 6, 6) reduced nodal blocks of ``cm M_point + cv C`` (``T^T B T`` at slaves)."""
        s, m = self.sys, self.model
        diag = np.zeros((s.indep.size, 6, 6))
        blocks: list[tuple[int, _F]] = []
        for k, nd in enumerate(self._pm_nodes):
            blk = np.zeros((6, 6))
            blk[:3, :3] = cm * self._pm_m[k] * np.eye(3)
            r = rot[nd]
            blk[3:, 3:] = cm * r @ self._pm_j[k] @ r.T
            blocks.append((int(nd), blk))
        if self._dp_nodes.size:
            dirs = self._dashpot_dirs(rot)
            for k, nd in enumerate(self._dp_nodes):
                blk = np.zeros((6, 6))
                blk[:3, :3] = cv * self._dp_c[k] * (
                    np.eye(3) if self._dp_iso[k] else np.outer(dirs[k], dirs[k]))
                blocks.append((int(nd), blk))
        for nd, blk in blocks:
            if m.master[nd] != nd:
                j = int(np.flatnonzero(s.slaves == nd)[0])
                t = np.eye(6)
                t[0:3, 3:6] = -skew(offsets[j])
                blk = t.T @ blk @ t
            diag[s.node_ind[nd]] += blk
        return diag

    # -- one step ---------------------------------------------------------------------
    def step(self) -> None:
        """Advance one time step ``time_step``.

        A step whose Newton iteration fails is retried as two half steps, recursively down
        to ``time_step / 2**max_cuts`` (the scheme stays consistent with variable steps);
        then :class:`ConvergenceError` is raised with the state unchanged.
        """
        saved = self._snapshot()
        try:
            its = self._advance_by(self.options.time_step, self.options.max_cuts)
        except ConvergenceError:
            self._restore(saved)
            raise
        self.iterations = its
        self.steps += 1

    def _snapshot(self) -> tuple[object, ...]:
        return (self.time, self.positions, self.rotations, self.velocities,
                self.accelerations, self._pseudo, self.reactions, self.iterations)

    def _restore(self, saved: tuple[object, ...]) -> None:
        (self.time, self.positions, self.rotations, self.velocities, self.accelerations,
         self._pseudo, self.reactions, self.iterations) = saved  # type: ignore[assignment]

    def _advance_by(self, h: float, cuts: int) -> int:
        """Advance by h (cutting on failure); returns the Newton iterations spent."""
        try:
            return self._step(h)
        except ConvergenceError:
            if cuts <= 0:
                raise
            first = self._advance_by(0.5 * h, cuts - 1)
            return self.options.max_iterations + first + self._advance_by(0.5 * h, cuts - 1)

    def _step(self, h: float) -> int:
        opt, s, ev, m = self.options, self.sys, self.ev, self.model
        t1 = self.time + h
        g1 = self.motion(t1)[0]
        fext = self.forces * self.force_history(t1)
        # Predictor: q''_{n+1} = 0 (Arnold & Bruls 2007).
        a1 = (self.af * self.accelerations - self.am * self._pseudo) / (1.0 - self.am)
        dq = h * self.velocities + h * h * ((0.5 - self.beta) * self._pseudo + self.beta * a1)
        x, rot = self.positions.copy(), self.rotations.copy()
        nd = s.indep
        x[nd] += dq[nd, :3]
        rot[nd] = rotation_matrix(dq[nd, 3:]) @ rot[nd]
        ev.impose(x, rot, g1)
        ev.update_slaves(x, rot)
        cm = (1.0 - self.am) / ((1.0 - self.af) * self.beta * h * h)
        cv = self.gamma / (self.beta * h)
        w = 1.0 / self._sc
        free = s.free
        wf, scf = w[free], self._sc[free]
        rn = math.inf
        for it in range(1, opt.max_iterations + 1):
            vel, acc = self._kinematics(x, rot, h)
            f_in, f_d, me = self._extra_forces(x, rot, vel, acc)
            fi, _, kdat, _ = ev.evaluate(x, rot, g1)
            assert kdat is not None
            off = x[s.slaves] - x[s.slave_master]
            extra = f_in + f_d - fext
            fr = s.reduce_nodal(extra, off)
            r = fi + fr
            if not (np.all(np.isfinite(r)) and np.all(np.isfinite(kdat))):
                raise ConvergenceError(f"non-finite residual at t = {t1:.6g} s")
            # Rigid-offset terms of the slaves' inertial/damping/external forces.
            diag = self._nodal_blocks(rot, off, cm, cv)
            if s.slaves.size:
                fs = extra[s.slaves, :3]
                blk = off[:, :, None] * fs[:, None, :] - np.einsum("si,si->s", off, fs)[
                    :, None, None] * np.eye(3)
                np.add.at(diag[:, 3:6, 3:6], s.node_ind[s.slave_master], blk)
            if me.shape[0]:
                mk = cm * me
                s.transform_elements(mk, None, off)
            else:
                mk = np.zeros((m.n_elements, 12, 12))
            data = kdat + s.assemble_matrix(mk, diag)
            rf = r[free]
            rn = float(np.linalg.norm(rf * wf))
            ref = max(float(np.linalg.norm(fi * w)), float(np.linalg.norm(
                s.reduce_nodal(f_in, off) * w)), float(np.linalg.norm(
                    s.reduce_nodal(fext, off) * w)))
            if s.free_idx.size:
                try:
                    corr = s.solver.factor(data)(-rf)
                except SingularMatrixError as exc:
                    raise ConvergenceError(
                        f"singular iteration matrix at t = {t1:.6g} s: {exc}") from None
                dmax = float(np.max(np.abs(corr * scf)))
            else:
                corr, dmax = np.zeros(0), 0.0
            force_ok = rn <= opt.force_tol * ref or rn == 0.0
            if dmax <= opt.disp_tol and (force_ok or rn <= _roundoff_floor(ev, x, kdat, w)):
                react = r.copy()
                react[free] = 0.0
                self.reactions = s.to_nodal(react)
                self.positions, self.rotations = x, rot
                self.velocities, self.accelerations = vel, acc
                self._pseudo = self._trial_pseudo
                self.time = t1
                return it
            full = np.zeros(s.ndof)
            full[free] = corr
            ev.apply(x, rot, full, g1)
        raise ConvergenceError(
            f"time step to t = {t1:.6g} s (h = {h:.3g} s) did not converge: residual "
            f"{rn:.3e} N m after {opt.max_iterations} iterations")

    def advance(self, n_steps: int, record: Callable[[FrameTransient], None] | None = None
                ) -> None:
        """Take ``n_steps`` steps, calling ``record(self)`` after each."""
        for _ in range(int(n_steps)):
            self.step()
            if record is not None:
                record(self)

    # -- outputs ----------------------------------------------------------------------
    def state(self) -> FrameState:
        """The current state as a :class:`FrameState` (``load_factor`` = g(t); for stresses)."""
        return FrameState(load_factor=self.motion(self.time)[0], positions=self.positions.copy(),
                          rotations=self.rotations.copy(), reactions=self.reactions.copy(),
                          strain_energy=math.nan, iterations=self.iterations, substeps=1,
                          residual=0.0)

    def support_power(self) -> float:
        """Power the supports feed in, W: ``sum(reactions * v)`` over the fixed DOFs."""
        s = self.sys
        g = self.motion(self.time)[1]
        v = np.zeros((self.model.n_nodes, 6))
        v[s.indep] = (g * s.values * s.fixed).reshape(-1, 6)
        return float(np.sum(self.reactions * v))

    def dissipated_power(self) -> float:
        """Power taken by the dashpots, W: ``sum c (v . n)^2`` (or ``c |v|^2``)."""
        if not self._dp_nodes.size:
            return 0.0
        v = self.velocities[self._dp_nodes, :3]
        dirs = self._dashpot_dirs(self.rotations)
        vn = np.einsum("ki,ki->k", v, dirs)
        return float(np.sum(self._dp_c * np.where(self._dp_iso, np.sum(v * v, 1), vn * vn)))

    def kinetic_energy(self) -> float:
        """Kinetic energy of the point masses and the beams' consistent mass, J."""
        vel = self.velocities
        e = 0.0
        if self._pm_nodes.size:
            nd = self._pm_nodes
            js = self.rotations[nd] @ self._pm_j @ np.swapaxes(self.rotations[nd], 1, 2)
            e += 0.5 * float(np.sum(self._pm_m * np.sum(vel[nd, :3] ** 2, 1)))
            e += 0.5 * float(np.einsum("ki,kij,kj->", vel[nd, 3:], js, vel[nd, 3:]))
        if self._has_beam_mass:
            m = self.model
            el = m.elements
            _, frames, _, _, _ = local_state(self.positions[el[:, 0]], self.positions[el[:, 1]],
                                             self.rotations[el], m.frames, m.lengths)
            me = to_global(self._m12, frames)
            ve = vel[el].reshape(-1, 12)
            e += 0.5 * float(np.einsum("mi,mij,mj->", ve, me, ve))
        return e

