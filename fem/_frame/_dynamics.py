"""Condensed stiffness and modal analysis of beam networks (linear or about a nonlinear state)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from flexure.fem._errors import ModelError
from flexure.fem._frame._assembly import System
from flexure.fem._frame._corotational import local_state
from flexure.fem._frame._elements import local_mass, to_global
from flexure.fem._frame._linear import global_element_stiffness
from flexure.fem._frame._model import FrameLoadCase, FrameModel, FramePointMass
from flexure.fem._frame._nonlinear import Evaluator, FrameState

__all__ = ["FrameModes", "frame_condensed_stiffness", "frame_modes"]

_F = NDArray[np.float64]


def _tangent_data(sys: System, loads: FrameLoadCase, state: FrameState) -> _F:
    """CSC data of the consistent tangent at ``state`` (the solver's own, if it recorded it)."""
    rec = state.tangent
    if (rec is not None and rec[1].shape == (sys.pattern.nnz,)
            and np.array_equal(rec[0], loads.forces)):
        return rec[1]
    ev = Evaluator(sys.model, loads)
    _, _, data, _ = ev.evaluate(state.positions, state.rotations, state.load_factor)
    assert data is not None
    return data


def _stiffness(
    model: FrameModel, loads: FrameLoadCase, state: FrameState | None
) -> tuple[System, sp.csc_matrix, _F]:
    """Reduced stiffness (linear, or consistent tangent at ``state``) and slave offsets."""
    sys, data, off = _stiffness_data(model, loads, state)
    return sys, sys.matrix(data), off


def _stiffness_data(
    model: FrameModel, loads: FrameLoadCase, state: FrameState | None
) -> tuple[System, _F, _F]:
    """As :func:`_stiffness`, the matrix as the CSC data of the system's pattern."""
    sys = System(model, loads)
    if state is None:
        ke = global_element_stiffness(model).copy()
        sys.transform_elements(ke, None, sys.r0)
        return sys, sys.assemble_matrix(ke), sys.r0
    x = state.positions
    return sys, _tangent_data(sys, loads, state), x[sys.slaves] - x[sys.slave_master]


def frame_condensed_stiffness(
    model: FrameModel,
    loads: FrameLoadCase,
    node: int,
    state: FrameState | None = None,
) -> _F:
    """Stiffness of one node condensed over all other free DOFs (Schur complement).

    ``S = K_rr - K_rf K_ff^{-1} K_fr`` with ``r`` the six DOFs of ``node`` (released from any
    support or prescribed motion it has in ``loads``) and ``f`` the free DOFs of the rest;
    all other supports and prescribed DOFs of ``loads`` are held fixed.

    Parameters
    ----------
    model : FrameModel
    loads : FrameLoadCase
        Supports (its prescribed values and forces only matter for the nonlinear tangent).
    node : int
        An independent node (e.g. the master of a rigid output pad).
    state : FrameState, optional
        Converged nonlinear state; the consistent tangent there (geometric stiffness
        included) is condensed. Default: the linear stiffness.

    Returns
    -------
    (6, 6) float
        In global axes, blocks N/m, N/rad, N m/m, N m/rad (rotations as spatial spins).
        Essentially symmetric at equilibrium (the co-rotational tangent in spins is exactly
        symmetric only at equilibrium).
    """
    if not 0 <= node < model.n_nodes:
        raise ModelError(f"node {node} out of range")
    if model.master[node] != node:
        raise ModelError(f"node {node} is a rigid-link slave; condense at its master")
    fixed = np.array(loads.fixed)
    fixed[node] = True  # the others: free DOFs f; the node's own six are condensed onto
    lc = FrameLoadCase(fixed, np.where(fixed, loads.prescribed, 0.0), loads.forces)
    sys, data, _ = _stiffness_data(model, lc, state)
    k_idx = int(np.flatnonzero(sys.indep == node)[0])
    r = 6 * k_idx + np.arange(6)
    # Rows and columns r of the CSC data, densely (r is six consecutive DOFs).
    pat, r0 = sys.pattern, int(r[0])
    cols = np.zeros((sys.ndof, 6))  # K[:, r]
    seg = slice(int(pat.indptr[r0]), int(pat.indptr[r0 + 6]))
    cols[pat.row[seg], pat.col[seg] - r0] = data[seg]
    in_r = np.flatnonzero((pat.row >= r0) & (pat.row < r0 + 6))
    rows = np.zeros((6, sys.ndof))  # K[r, :]
    rows[pat.row[in_r] - r0, pat.col[in_r]] = data[in_r]
    krr = cols[r]
    if sys.free_idx.size == 0:
        return np.asarray(krr, dtype=float)
    kfr = cols[sys.free_idx]
    krf = rows[:, sys.free_idx]
    # K_ff on the cached pattern of this support set: banded LU (or SuperLU), which
    # raises ModelError when singular; two steps of iterative refinement, as the
    # network's axial-to-bending stiffness ratio (~1e4) costs the direct solve digits
    # that the small difference K_rr - K_rf K_ff^-1 K_fr needs (k_t to ~1e-12, not ~1e-8).
    rec = state.tangent_factor if state is not None else None
    own = state is not None and state.tangent is not None and data is state.tangent[1]
    if rec is not None and own and np.array_equal(rec[0], fixed):
        solve = rec[1]  # the solver's factorisation of this very K_ff
    else:
        solve = sys.solver.factor(data)
    x = solve(kfr)
    for _ in range(2):
        x = x + solve(sys.solver.residual(data, x, kfr))
    return np.asarray(krr - krf @ x, dtype=float)


@dataclass(frozen=True, eq=False)
class FrameModes:
    """Result of :func:`frame_modes`.

    Attributes
    ----------
    frequencies : (k,) float, Hz
    omega : (k,) float, rad/s
    modes : (k, n, 6) float
        Mass-normalised mode shapes (``phi^T M phi = 1``, units m/sqrt(kg), rad/(sqrt(kg) m)),
        slaves included; the sign is fixed so that the largest free DOF is positive.
        The result is the same from run to run (ARPACK starts from a seeded vector).
    """

    frequencies: _F
    omega: _F
    modes: _F


def mass_matrix(
    model: FrameModel,
    sys: System,
    offsets: _F,
    point_masses: Sequence[FramePointMass] = (),
    state: FrameState | None = None,
    rotary_inertia: bool = True,
) -> sp.csc_matrix:
    """Reduced consistent mass matrix plus point masses (rotated to the state if given)."""
    el = model.elements
    if state is None:
        frames = model.frames
        rot = None
    else:
        _, frames, _, _, _ = local_state(
            state.positions[el[:, 0]], state.positions[el[:, 1]], state.rotations[el],
            model.frames, model.lengths,
        )  # fmt: skip
        rot = state.rotations
    p = model.props
    m12 = (
        p["M12"]
        if rotary_inertia
        else local_mass(model.lengths, p["rho"], p["A"], p["Iy"], p["Iz"], p["Ip"], rotary=False)
    )
    me = to_global(m12, frames)
    sys.transform_elements(me, None, offsets)
    diag = np.zeros((sys.indep.size, 6, 6))
    for pm in point_masses:
        if not 0 <= pm.node < model.n_nodes:
            raise ModelError(f"point mass node {pm.node} out of range")
        blk = pm.matrix()
        if rot is not None:
            r = rot[pm.node]
            blk[3:, 3:] = r @ blk[3:, 3:] @ r.T
        j = (
            int(np.flatnonzero(sys.slaves == pm.node)[0])
            if model.master[pm.node] != pm.node
            else -1
        )
        if j >= 0:  # map through the rigid offset: T^T M T
            t = np.eye(6)
            a = offsets[j]
            t[0:3, 3:6] = -np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
            blk = t.T @ blk @ t
        diag[sys.node_ind[pm.node]] += blk
    return sys.matrix(sys.assemble_matrix(me, diag))


def frame_modes(
    model: FrameModel,
    loads: FrameLoadCase,
    n_modes: int = 6,
    *,
    point_masses: Sequence[FramePointMass] = (),
    state: FrameState | None = None,
    shift: float = 0.0,
    dense_limit: int = 600,
    rotary_inertia: bool = True,
) -> FrameModes:
    """Natural frequencies and modes, ``K phi = omega^2 M phi``.

    Parameters
    ----------
    model : FrameModel
        Densities give the consistent mass (Przemieniecki), including rotary and torsional
        inertia.
    loads : FrameLoadCase
        Its fixed DOFs are the supports (held at zero in the vibration).
    n_modes : int
        Number of lowest modes.
    point_masses : sequence of FramePointMass
        Lumped masses and rotary inertias (global axes, reference configuration).
    state : FrameState, optional
        Vibrate about this converged state: tangent stiffness (pre-stress included) and
        mass in the current configuration.
    shift : float, (rad/s)^2
        Spectral shift ``s`` (> 0 allows unsupported structures): modes of
        ``(K + s M)``, ``omega^2 = 1/mu - s``.
    rotary_inertia : bool
        Keep the rotary inertia of bending in the consistent mass (default); False gives
        the Euler-Bernoulli (no rotary inertia) mass, for comparison with classical formulas.
    dense_limit : int
        Dense generalised eigensolver (``scipy.linalg.eigh`` on ``M x = mu (K + s M) x``,
        which allows a singular ``M``) up to this many free DOFs, else ARPACK shift-invert
        (``eigsh`` with ``sigma = -s``).

    Returns
    -------
    FrameModes
    """
    sys, k, off = _stiffness(model, loads, state)
    m = mass_matrix(model, sys, off, point_masses, state, rotary_inertia)
    free = sys.free_idx
    kf = k[free][:, free]
    kf = (0.5 * (kf + kf.T)).tocsc()
    mf = m[free][:, free].tocsc()
    nf = free.size
    n_modes = min(n_modes, nf)
    if n_modes < 1:
        raise ModelError("no free DOFs")
    if nf <= dense_limit or n_modes >= nf - 1:
        kd = kf.toarray() + shift * mf.toarray()
        try:
            mu, vec = sla.eigh(mf.toarray(), kd, subset_by_index=[nf - n_modes, nf - 1])
        except np.linalg.LinAlgError as exc:
            raise ModelError(
                f"stiffness not positive definite (add supports or a shift): {exc}"
            ) from exc
        mu, vec = mu[::-1], vec[:, ::-1]
        w2 = 1.0 / mu - shift
    else:
        # A fixed start vector: ARPACK's default is random, and the modes would
        # change in the last digits from run to run.  A seeded generic vector, not
        # ones(), which is orthogonal to the antisymmetric modes of a mirrored part.
        v0 = np.random.default_rng(0).standard_normal(nf)
        w2, vec = spla.eigsh(kf, k=n_modes, M=mf, sigma=-shift, which="LM", v0=v0)
        order = np.argsort(w2)
        w2, vec = w2[order], vec[:, order]
    norm = np.sqrt(np.einsum("ik,ik->k", vec, mf @ vec))
    # Mass-normalised, with the sign fixed: the largest component is positive.
    big = vec[np.argmax(np.abs(vec), axis=0), np.arange(vec.shape[1])]
    vec = vec * (np.where(big < 0.0, -1.0, 1.0) / norm)
    modes = np.empty((n_modes, model.n_nodes, 6))
    for i in range(n_modes):
        u = np.zeros(sys.ndof)
        u[free] = vec[:, i]
        modes[i] = sys.expand_linear(u) if state is None else _expand_at(sys, u, off)
    omega = np.sqrt(np.maximum(w2, 0.0))
    return FrameModes(frequencies=omega / (2.0 * np.pi), omega=omega, modes=modes)


def _expand_at(sys: System, u: _F, offsets: _F) -> _F:
    """(6 n_i,) reduced increment to (n, 6), slaves by the linearised rigid motion."""
    out = sys.to_nodal(u)
    if sys.slaves.size:
        um = out[sys.slave_master]
        out[sys.slaves, :3] = um[:, :3] + np.cross(um[:, 3:], offsets)
        out[sys.slaves, 3:] = um[:, 3:]
    return out
