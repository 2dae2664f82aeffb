"""Geometrically nonlinear statics: co-rotational beams, Newton-Raphson, load/displacement control.

Each step goes from the last converged load factor to the next requested one: the
prescribed motions are set to their exact values at the new factor, a predictor moves the
free DOFs (by default the converged tangent solved with the prescribed increments as
right-hand side, its translations then placed so that every element chord turns by the
finite rotation of the element instead of the linearised one, see
:meth:`Evaluator.place_chords`), and full Newton-Raphson with the consistent tangent follows.
Convergence needs *both*

* ``||W r_free||_2 <= force_tol * max(||W lambda F||_2, ||W reactions||_2)`` (relative
  residual norm; ``W`` multiplies forces by ``L_ref`` so that forces and moments are
  compared in N m; reactions include the reaction moments of prescribed rotations), and
* ``max(|du| / L_ref, |dtheta|) <= disp_tol`` for the Newton correction computed *at*
  the accepted state (an estimate of its remaining error; the correction is not applied),
  with ``L_ref`` the diagonal of the model's bounding box.

When the displacement criterion holds, the force criterion is also met by a residual below
the floating-point floor ``64 eps ||W |K| (|x| + L_ref)||`` (axially stiff beams under small
reactions cannot reach ``force_tol`` otherwise).
A step that fails (``max_iterations``, non-finite values, singular tangent) is halved and
retried from the last converged state; below ``min_step`` a :class:`ConvergenceError` is raised
carrying the last converged load factor. No unconverged state is ever returned.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure.fem._errors import ConvergenceError, ModelError, SingularMatrixError
from flexure.fem._frame._assembly import FreeSolver, System
from flexure.fem._frame._corotational import (
    LocalState,
    _compiled_kernel,
    _plain,
    _read_only,
    corotational,
)
from flexure.fem._frame._model import FrameLoadCase, FrameModel
from flexure.fem._frame._newton_options import FrameNewtonOptions
from flexure.fem._frame._rotations import rotation_matrix, rotation_vector
from flexure.fem._interrupts import interrupts_deferred

__all__ = ["FrameNewtonOptions", "FramePath", "FrameState", "load_compiled",
           "solve_frame_nonlinear"]

_F = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class FrameState:
    """One converged state of a nonlinear path.

    Attributes
    ----------
    load_factor : float
    positions : (n, 3) float, m
        Current nodal positions.
    rotations : (n, 3, 3) float
        Nodal rotation matrices from the reference configuration (``R_s = R_m`` for slaves).
    reactions : (n, 6) float, N and N m
        Reactions at fixed DOFs in global axes (moments conjugate to spatial spins; for a
        prescribed rotation, the moment that holds it). Zero at free DOFs and slaves.
    strain_energy : float, J
    iterations : int
        Newton iterations (residual and tangent evaluations, the converged one included)
        spent reaching this step, over all substeps and failed attempts.
    substeps : int
        Number of increments used (1 unless the step was cut).
    residual : float, N m
        Final weighted free-residual norm ``||W r_free||``.
    tangent : tuple of ((n, 6) float, (nnz,) float) or None
        The dead loads ``F`` (N, N m) and the CSC data of the reduced consistent tangent
        that the solver evaluated at this state (its last Newton evaluation, slave terms
        with ``lambda F``), kept so that :func:`frame_condensed_stiffness` and
        :func:`frame_modes` need not evaluate it again; None if not recorded.
    local : LocalState or None
        The co-rotated frames, local deformations and forces of every element at this
        state, from the same evaluation (reused by :func:`frame_stresses`).
    tangent_factor : tuple of ((n, 6) bool, callable) or None
        The supports of the load case (``fixed``) and ``solve(rhs) -> x`` with the
        factorisation of the free-free block of ``tangent`` on them, kept so that
        :func:`frame_condensed_stiffness` on the same supports need not factorise it
        again (the same order of memory as ``tangent``); None if not recorded. It is
        not pickled.
    """

    load_factor: float
    positions: _F
    rotations: _F
    reactions: _F
    strain_energy: float
    iterations: int
    substeps: int
    residual: float
    tangent: tuple[_F, _F] | None = field(default=None, repr=False)
    local: LocalState | None = field(default=None, repr=False)
    tangent_factor: tuple[NDArray[np.bool_], Callable[[_F], _F]] | None = field(
        default=None, repr=False)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["tangent_factor"] = None  # a closure over LAPACK or SuperLU factors
        return state

    @property
    def rotation_vectors(self) -> _F:
        """(n, 3) float, rad: ``log(R)`` of each node (angle in [0, pi])."""
        return rotation_vector(self.rotations)


@dataclass(frozen=True, eq=False)
class FramePath:
    """Converged path of :func:`solve_frame_nonlinear` (one entry per requested load factor)."""

    steps: tuple[FrameState, ...]

    @property
    def load_factors(self) -> _F:
        """(k,) float."""
        return np.array([s.load_factor for s in self.steps])

    @property
    def positions(self) -> _F:
        """(k, n, 3) float, m."""
        return np.stack([s.positions for s in self.steps])

    @property
    def rotations(self) -> _F:
        """(k, n, 3, 3) float."""
        return np.stack([s.rotations for s in self.steps])

    @property
    def reactions(self) -> _F:
        """(k, n, 6) float, N and N m."""
        return np.stack([s.reactions for s in self.steps])

    @property
    def strain_energy(self) -> _F:
        """(k,) float, J."""
        return np.array([s.strain_energy for s in self.steps])

    @property
    def iterations(self) -> NDArray[np.int64]:
        """(k,) int."""
        return np.array([s.iterations for s in self.steps], dtype=np.int64)

    @property
    def final(self) -> FrameState:
        """The last step."""
        return self.steps[-1]


class _NotConverged(Exception):
    pass


class _ChordSolver:
    """Factorised ``EA/L``-weighted graph Laplacians of the element chords (one per axis).

    Unknowns are the positions of the independent nodes along one global axis, except
    where that translation is fixed (its value is then given); elements inside one rigid
    body are left out. A tiny diagonal term ``mu`` (1e-10 of the largest weight) pulling
    towards the linearised positions keeps parts without fixed translation regular.
    """

    def __init__(self, model: FrameModel, sys: System, ea: _F, fix_t: NDArray[np.bool_]) -> None:
        import scipy.sparse as sp

        ends = sys.node_ind[model.elements]
        keep = ends[:, 0] != ends[:, 1]
        self.i, self.j = model.elements[keep, 0], model.elements[keep, 1]
        k, n = int(keep.sum()), sys.indep.size
        rows = np.r_[np.arange(k), np.arange(k)]
        inc = sp.csr_matrix(
            (np.r_[np.ones(k), -np.ones(k)], (rows, np.r_[ends[keep, 1], ends[keep, 0]])),
            shape=(k, n),
        )
        self.bt_w = (inc.T @ sp.diags((ea / model.lengths)[keep])).tocsr()
        lap = (self.bt_w @ inc).tocoo()
        self.mu = 1e-10 * float(np.max(lap.diagonal(), initial=0.0))
        # The Laplacian with every diagonal entry stored (a node whose chords all lie in
        # one rigid body has none), in CSC order: rows, columns, values.
        row = np.r_[lap.row, np.arange(n)].astype(np.int64)
        col = np.r_[lap.col, np.arange(n)].astype(np.int64)
        key, inv = np.unique(col * n + row, return_inverse=True)
        val = np.bincount(inv, weights=np.r_[lap.data, np.zeros(n)], minlength=key.size)
        row, col = key % n, key // n
        self.lap = sp.csc_matrix((val, row, np.searchsorted(col, np.arange(n + 1))),
                                 shape=(n, n))
        diag = row == col
        self.axes: list[tuple[NDArray[np.bool_], Callable[[_F], _F] | None]] = []
        for c in range(3):
            fr = ~fix_t[:, c]
            solve = None
            if c and np.array_equal(fr, self.axes[-1][0]):
                solve = self.axes[-1][1]  # the same supports: the same matrix
            elif fr.any() and k:
                # L_ff + mu I on the free nodes: FreeSolver's banded LU (SuperLU if wide)
                keep_e = np.flatnonzero(fr[row] & fr[col])
                pos = np.cumsum(fr) - 1
                nf = int(fr.sum())
                indptr = np.r_[0, np.cumsum(np.bincount(pos[col[keep_e]], minlength=nf))]
                sub = (np.arange(keep_e.size), pos[row[keep_e]], indptr, nf, nf)
                solve = FreeSolver(sub).factor(val[keep_e] + self.mu * diag[keep_e])
            self.axes.append((fr, solve))


class Evaluator:
    """Residual and consistent tangent of a model/load case at a configuration."""

    def __init__(self, model: FrameModel, loads: FrameLoadCase) -> None:
        self.model = model
        self.loads = loads
        self.sys = System(model, loads)
        s = self.sys
        p = model.props
        self.k7, self.ea = p["K7"], p["EA"]
        self.shallow = model.local_strain == "shallow_arch"
        nd = s.indep
        fx = loads.fixed[nd]
        self.fix_t = fx[:, :3]
        self.full_rot = np.all(fx[:, 3:], axis=1)
        self.part_rot = np.any(fx[:, 3:], axis=1) & ~self.full_rot
        self.vals = loads.prescribed[nd]
        span = np.ptp(model.nodes, axis=0) if model.n_nodes else np.zeros(3)
        self.l_ref = float(np.linalg.norm(span)) or 1.0
        self._chords: _ChordSolver | None = None
        self._update_args: tuple[NDArray[Any], ...] | None = None  # the compiled apply's
        # No dead load on a slave: the reduced load vector does not depend on the offsets.
        self._fe = None if np.any(loads.forces[s.slaves]) else s.reduce_nodal(
            loads.forces, np.zeros((s.slaves.size, 3)))

    def update_slaves(self, x: _F, rot: _F) -> None:
        s = self.sys
        if s.slaves.size:
            rm = rot[s.slave_master]
            x[s.slaves] = x[s.slave_master] + np.einsum("sij,sj->si", rm, s.r0)
            rot[s.slaves] = rm

    def impose(self, x: _F, rot: _F, lam: float) -> None:
        """Set the prescribed translations and fully prescribed rotations exactly."""
        nd = self.sys.indep
        x0 = self.model.nodes[nd]
        xi = x[nd]
        xi[self.fix_t] = (x0 + lam * self.vals[:, :3])[self.fix_t]
        x[nd] = xi
        if np.any(self.full_rot):
            rot[nd[self.full_rot]] = rotation_matrix(lam * self.vals[self.full_rot, 3:])

    def apply(self, x: _F, rot: _F, delta: _F, lam: float) -> None:
        """Add the increment ``delta`` ((6 n_i,) reduced DOFs, spatial spins) to ``x, rot``
        in place, then set the prescribed motions at ``lam`` and place the slaves."""
        fast = _compiled_update()
        if fast is not None and _writeable_c(x) and _writeable_c(rot):
            if self._update_args is None:
                s = self.sys
                nd = s.indep
                self._update_args = (
                    _read_only(nd, np.int64), _read_only(self.fix_t, np.bool_),
                    _plain(self.model.nodes[nd]), _plain(self.vals),
                    _read_only(self.full_rot, np.bool_), _read_only(s.slaves, np.int64),
                    _read_only(s.slave_master, np.int64), _plain(s.r0),
                )
            fast(x, rot, _plain(np.reshape(delta, (-1, 6))), float(lam), *self._update_args)
            return
        nd = self.sys.indep
        dn = delta.reshape(-1, 6)
        x[nd] += dn[:, :3]
        rot[nd] = rotation_matrix(dn[:, 3:]) @ rot[nd]
        self.impose(x, rot, lam)
        self.update_slaves(x, rot)

    def place_chords(self, x: _F, rot: _F, x0: _F, delta: _F) -> bool:
        """Finite-rotation placement of the translations of a linearised increment.

        ``x, rot`` hold the state reached by applying the increment ``delta`` (reduced
        DOFs, spatial spins) to ``x0``; they are modified in place. The linearised chord
        increment ``dc`` of an element turning by ``w`` (mean of its end spins) stretches
        it by ``|w|^2 |c| / 2`` -- 1.5 % axial strain for 10 deg, axial forces ~1e4 times
        the bending ones on flexure networks, which full Newton corrections overshoot. Each
        chord is given its finite-rotation value ``c + a dc + b w x dc`` (``a = sin|w|/|w|``,
        ``b = (1 - cos|w|)/|w|^2``; ``(R(w) - I) c`` for ``dc = w x c``, exact for a
        rigidly turning element) and the free translations of the independent nodes are
        placed by ``EA/L``-weighted least squares on all chords (one sparse Laplacian solve
        per axis), prescribed translations held and rigid bodies moved as units with their
        masters' rotations (slaves exactly at ``x_m + R_m r0``). Rotations are unchanged;
        nothing is done (and False returned) when a spin exceeds pi, where the
        linearisation means nothing.
        """
        m, s = self.model, self.sys
        ni = s.node_ind
        dn = delta.reshape(-1, 6)
        if not np.all(np.einsum("ki,ki->k", dn[:, 3:], dn[:, 3:]) <= np.pi**2):
            return False
        if self._chords is None:
            # the same model and supports (the phases of an operating check): the same
            # Laplacian factors, kept with the model's other derived arrays
            key = ("chords", self.fix_t.shape, self.fix_t.tobytes())
            cached = m._cache.get(key)
            if cached is None or cached[0] is not self.ea:
                cached = m._cache[key] = (self.ea, _ChordSolver(m, s, self.ea, self.fix_t))
            self._chords = cached[1]
        cs = self._chords
        if cs.i.size == 0:
            return False
        spin = dn[ni, 3:]  # (n, 3): slaves turn with their master
        du = dn[ni, :3].copy()
        if s.slaves.size:  # linearised slave motion, consistent with the linear increment
            du[s.slaves] += np.cross(spin[s.slaves], x0[s.slaves] - x0[s.slave_master])
        i, j = cs.i, cs.j
        dc = du[j] - du[i]
        om = 0.5 * (spin[i] + spin[j])
        t2 = np.einsum("ki,ki->k", om, om)
        small = t2 < 1e-8
        t = np.sqrt(np.where(small, 1.0, t2))
        a = np.where(small, 1.0 - t2 / 6.0, np.sin(t) / t)
        b = np.where(small, 0.5 - t2 / 24.0, (1.0 - np.cos(t)) / (t * t))
        off = x - x[m.master]  # exact rigid offsets, zero at independent nodes
        chord = x0[j] - x0[i] + a[:, None] * dc + b[:, None] * np.cross(om, dc)
        chord -= off[j] - off[i]  # wanted difference of the (master) node positions
        xi = x[s.indep]
        rhs = cs.bt_w @ chord  # (n_i, 3)
        for c, (fr, solve) in enumerate(cs.axes):
            if solve is not None:
                held = np.where(fr, 0.0, xi[:, c])  # L_fp x_p = (L x_held)_f
                xi[fr, c] = solve(rhs[fr, c] - (cs.lap @ held)[fr] + cs.mu * xi[fr, c])
        x[s.indep] = xi
        self.update_slaves(x, rot)
        return True

    def evaluate(
        self, x: _F, rot: _F, lam: float, tangent: bool = True
    ) -> tuple[_F, _F, _F | None, LocalState]:
        """Internal and external forces and the tangent at a configuration.

        Returns ``(f_int (ndof,), f_ext per unit factor (ndof,), K data or None, local)``;
        the tangent includes the rigid-offset terms ``a f^T - (a . f) I`` of the slaves,
        with ``f`` the slave's residual force at factor ``lam``.
        """
        m, s = self.model, self.sys
        el = m.elements
        f, k, loc = corotational(
            x[el[:, 0]], x[el[:, 1]], rot[el], m.frames, m.lengths,
            self.k7, self.ea, self.shallow, tangent,
        )  # fmt: skip
        off = x[s.slaves] - x[s.slave_master]
        fi, data = s.internal(f, k, off, lam * self.loads.forces[s.slaves, :3])
        fe = s.reduce_nodal(self.loads.forces, off) if self._fe is None else self._fe.copy()
        return fi, fe, data, loc


_LOADED: list[bool] = []  # [True] once load_compiled() has run in this process


def load_compiled() -> None:
    """Compile the Newton loop's compiled pieces, or load them from Numba's cache, now
    rather than at first use (processes forked afterwards inherit them): the element
    kernel, the reduction and assembly, the banded LU and solve, the update and the sparse
    products, each with the one signature the solver calls it with, by a two-step path of
    a three-element network with a rigid link.  Ctrl-C is held back meanwhile (an
    interrupt inside Numba's compiler leaves it half done:
    :func:`fem._interrupts.interrupts_deferred`).  Does nothing without Numba, or when it
    has run in this process already."""
    if _LOADED or _compiled_kernel() is None:
        return
    with interrupts_deferred():
        _load_compiled()
    _LOADED.append(True)


def _load_compiled() -> None:
    from flexure.fem._frame._sections import RectangularSection

    nodes = np.array([[0.0, 0.0, 0.0], [1e-3, 0.0, 0.0], [2e-3, 0.0, 0.0], [2e-3, 1e-4, 0.0]])
    model = FrameModel(nodes, np.array([[0, 1], [1, 2], [1, 3]]),
                       RectangularSection(1e-4, 38e-6), 193e9, 72e9,
                       orientation=np.array([0.0, 0.0, 1.0]), rigid_bodies=[[2, 3]])
    loads = FrameLoadCase.create(4, clamped=[0], prescribed={2: [0, 0, 0, 0, 0, 0.1]})
    state = solve_frame_nonlinear(model, loads, n_steps=2).final
    ev = Evaluator(model, loads)
    _, _, data, _ = ev.evaluate(state.positions, state.rotations, 1.0)
    assert data is not None
    ev.sys.abs_product(data, np.ones(ev.sys.ndof))
    n = ev.sys.free_idx.size
    ev.sys.solver.residual(data, np.ones(n), np.ones(n))
    ev.sys.solver.residual(data, np.ones((n, 2)), np.ones((n, 2)))


def _compiled_update() -> Any:
    """:func:`._update_jit.apply_increment` when the compiled element kernel is in use (the
    same switch, :func:`._corotational._compiled_kernel`), else None."""
    if _compiled_kernel() is None:
        return None
    from flexure.fem._frame._update_jit import apply_increment

    return apply_increment


def _writeable_c(a: _F) -> bool:
    return bool(a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable)


def _factors(load_factors: ArrayLike | None, n_steps: int) -> list[float]:
    if load_factors is None:
        if n_steps < 1:
            raise ModelError("n_steps must be >= 1")
        return [float(v) for v in np.linspace(1.0 / n_steps, 1.0, n_steps)]
    out = [float(v) for v in np.atleast_1d(np.asarray(load_factors, dtype=float))]
    if not out or not all(np.isfinite(out)):
        raise ModelError("load_factors must be a non-empty sequence of finite numbers")
    return out


def solve_frame_nonlinear(
    model: FrameModel,
    loads: FrameLoadCase,
    load_factors: Sequence[float] | ArrayLike | None = None,
    *,
    n_steps: int = 10,
    options: FrameNewtonOptions | None = None,
) -> FramePath:
    """Geometrically nonlinear static path (large rotations, co-rotational beams).

    Forces, moments and prescribed motions of ``loads`` are all scaled by the load factor
    (forces are dead loads in global axes; prescribed rotations as documented in
    :class:`FrameLoadCase`).

    Parameters
    ----------
    model : FrameModel
    loads : FrameLoadCase
    load_factors : sequence of float, optional
        Requested load factors, in order (each one is a recorded step). Default
        ``n_steps`` equal steps to 1.
    n_steps : int
        Used when ``load_factors`` is None.
    options : FrameNewtonOptions, optional

    Returns
    -------
    FramePath
        One :class:`FrameState` per requested load factor.

    Raises
    ------
    ModelError
        Singular initial stiffness (a mechanism or missing supports) or bad inputs.
    ConvergenceError
        When a step cannot be completed even with increments of ``min_step``;
        ``last_converged`` holds the last converged load factor (0.0 for the initial,
        undeformed state).
    """
    opt = options or FrameNewtonOptions()
    ev = Evaluator(model, loads)
    s = ev.sys
    x = np.array(model.nodes, dtype=float)
    rot = np.broadcast_to(np.eye(3), (model.n_nodes, 3, 3)).copy()
    fi, fe, kdat, loc = ev.evaluate(x, rot, 0.0)
    assert kdat is not None
    lam = 0.0
    steps: list[FrameState] = []
    cache: dict[str, Any] = {"fi": fi, "fe": fe, "k": kdat, "loc": loc}
    if s.free_idx.size:
        cache["lu"] = s.solver.factor(kdat)  # raises ModelError for a mechanism
    for target in _factors(load_factors, n_steps):
        iters = subs = 0
        inc = target - lam
        res_norm = 0.0
        while lam != target:
            dl = inc if abs(inc) < abs(target - lam) else target - lam
            try:
                xn, rn, new, it, res_norm = _increment(ev, opt, x, rot, lam, lam + dl, cache)
            except _NotConverged as exc:
                iters += int(exc.args[1]) if len(exc.args) > 1 else 0
                inc = 0.5 * dl
                if abs(inc) < opt.min_step:
                    raise ConvergenceError(
                        f"no convergence from load factor {lam:.6g} towards {target:.6g} "
                        f"with increments down to {abs(dl):.3g} ({exc.args[0]})",
                        last_converged=lam,
                    ) from None
                continue
            x, rot, cache = xn, rn, new
            lam = lam + dl if abs(target - lam - dl) > 1e-14 * max(1.0, abs(target)) else target
            iters += it
            subs += 1
            inc = 2.0 * dl if it <= 6 else dl
        reac = cache["fi"] - lam * cache["fe"]
        reac[s.free] = 0.0
        if subs == 0:  # requested factor equal to the current one
            res_norm = float(np.linalg.norm((cache["fi"] - lam * cache["fe"])[s.free]))
        steps.append(
            FrameState(
                load_factor=lam,
                positions=x.copy(),
                rotations=rot.copy(),
                reactions=s.to_nodal(reac),
                strain_energy=float(np.sum(cache["loc"].energy)),
                iterations=iters,
                substeps=subs,
                residual=res_norm,
                tangent=(loads.forces, cache["k"]),
                local=cache["loc"],
                tangent_factor=(loads.fixed, cache["lu"]) if "lu" in cache else None,
            )
        )
    return FramePath(tuple(steps))


def _increment(
    ev: Evaluator,
    opt: FrameNewtonOptions,
    x0: _F,
    rot0: _F,
    lam0: float,
    lam1: float,
    cache: dict[str, Any],
) -> tuple[_F, _F, dict[str, Any], int, float]:
    s = ev.sys
    free = s.free
    x, rot = x0.copy(), rot0.copy()
    dp = (lam1 - lam0) * s.values[s.fixed]
    delta = np.zeros(s.ndof)
    delta[s.fixed] = dp
    prev = cache.get("inc")
    ratio = (lam1 - lam0) / prev[0] if prev is not None else 0.0
    if opt.predictor == "secant" and prev is not None and ratio > 0.0:
        # Rotated secant: the previous increment of each node, turned by that node's own
        # rotation increment (exact for rigid rotation about any fixed axis).
        inc = prev[1].reshape(-1, 6)
        dth = ratio * inc[:, 3:]
        step = np.concatenate(
            [ratio * np.einsum("kij,kj->ki", rotation_matrix(dth), inc[:, :3]), dth], axis=1
        ).ravel()
        delta[free] = step[free]
    elif opt.predictor != "none" and s.free_idx.size:
        data = cache["k"]
        r = cache["fi"] - lam1 * cache["fe"]
        rhs = -(r[free] + s.matrix(data, "fp") @ dp)
        try:
            lu = cache.get("lu") or s.solver.factor(data)  # reuse the converged LU
            delta[free] = lu(rhs)
        except SingularMatrixError as exc:
            raise _NotConverged(f"singular tangent: {exc}", 0) from None
    ev.apply(x, rot, delta, lam1)
    if opt.predictor == "tangent" and s.free_idx.size:
        ev.place_chords(x, rot, x0, delta)
    sc = np.tile([1.0 / ev.l_ref] * 3 + [1.0] * 3, s.ndof // 6)
    w = 1.0 / sc  # forces weighted by L_ref: residual norm in N m, work-conjugate to sc
    wf, scf = w[free], sc[free]
    for it in range(1, opt.max_iterations + 1):
        fi, fe, data, loc = ev.evaluate(x, rot, lam1)
        assert data is not None
        r = fi - lam1 * fe
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(data))):
            raise _NotConverged("non-finite residual", it)
        rf = r[free]
        rn = float(np.linalg.norm(rf * wf))
        react = r * w
        react[free] = 0.0
        ref = max(float(np.linalg.norm(lam1 * fe * w)), float(np.linalg.norm(react)))
        force_ok = rn <= opt.force_tol * ref or rn == 0.0
        if s.free_idx.size:
            try:
                lu = s.solver.factor(data)
                corr = lu(-rf)
            except SingularMatrixError as exc:
                raise _NotConverged(f"singular tangent: {exc}", it) from None
            dmax = float(np.max(np.abs(corr * scf)))
        else:
            corr, dmax = np.zeros(0), 0.0
        # Converged: the Newton correction *from this state* (its error estimate) is below
        # disp_tol and the residual meets force_tol (or the round-off floor).
        if dmax <= opt.disp_tol and (force_ok or rn <= _roundoff_floor(ev, x, data, w)):
            nd = s.indep
            inc = np.concatenate(
                [x[nd] - x0[nd], rotation_vector(rot[nd] @ np.swapaxes(rot0[nd], 1, 2))], axis=1
            ).ravel()
            new = {"fi": fi, "fe": fe, "k": data, "loc": loc, "inc": (lam1 - lam0, inc)}
            if s.free_idx.size:
                new["lu"] = lu
            return x, rot, new, it, rn
        if it == opt.max_iterations:
            break
        last = np.zeros(s.ndof)
        last[free] = corr
        ev.apply(x, rot, last, lam1)
    raise _NotConverged(f"residual {rn:.3e} N m after {opt.max_iterations} iterations", it)


def _roundoff_floor(ev: Evaluator, x: _F, data: _F, w: _F) -> float:
    """Residual norm attainable in floating point: ``64 eps ||W (|K| |x|)||``.

    Element forces are computed from absolute coordinates, so an element of stiffness ``K``
    carries force errors of order ``eps |K| |x|`` (axially stiff beams make this floor
    larger than ``force_tol`` times small reactions).
    """
    s = ev.sys
    xa = np.ones((s.indep.size, 6))
    xa[:, :3] = np.abs(x[s.indep]) + ev.l_ref
    return float(64.0 * np.finfo(float).eps
                 * np.linalg.norm((w * s.abs_product(data, xa.ravel()))[s.free]))
