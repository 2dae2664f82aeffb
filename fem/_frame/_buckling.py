"""Linear (eigenvalue) buckling of beam networks: ``(K + lambda K_G) phi = 0``.

The geometric (initial-stress) stiffness ``K_G`` is the stress-dependent part of the
consistent co-rotational tangent (:func:`~flexure.fem._frame._corotational.corotational`,
Battini & Pacoste 2002), evaluated for the element forces of a reference load: that
tangent is linear in the local forces ``(N, m1, m2)`` at a fixed configuration, so
``K_G(f_ref) = K_T(x, R; f_ref) - K_T(x, R; 0)`` exactly. It contains the axial-force
terms (chord rotation ``N/L (I - r1 r1^T)`` and, with the default shallow-arch local
strain, the ``N L H`` rotation terms: together exactly the consistent beam-column matrix
``N/(30 L) [36, 3L, 4L^2, -L^2]`` of e.g. McGuire, Gallagher & Ziemian, *Matrix Structural
Analysis*, 2nd ed. 2000, §9.2; with ``local_strain="linear"`` only the string part ``N/L``,
which converges more slowly) and the end-moment and torque terms of the frame variation
and of ``T_s^{-1}`` that couple bending and twist (lateral-torsional buckling). There is no
Wagner term (``N I_p / A`` on the twist): torsional and flexural-torsional buckling under
axial force are not represented (for the doubly symmetric rectangles of flexures that
needs ``N ~ G J A / I_p``, far above the flexural critical forces of slender members).

Two reference states:

* **Linear prebuckling** (``state=None``): the base is the undeformed, unstressed model;
  ``K`` is the linear stiffness ``K_0`` and ``f_ref`` the element forces of the linear
  solution under ``loads`` (forces, moments and prescribed motions). Prebuckling
  deformation is neglected, as in the classical critical loads (Timoshenko & Gere,
  *Theory of Elastic Stability*, 2nd ed. 1961).
* **Perturbation about a nonlinear equilibrium** (``state``, ``state_loads``): ``K`` is the
  consistent tangent at the converged state (its own pre-stress included) and ``f_ref``
  the linearised element-force increment ``K_l B_l B_a du`` of the reference increment
  ``du = K_T^{-1} dF`` (the perturbation buckling step of general FE codes): ``lambda`` is
  the factor on the reference *increment* applied on top of the state.

Dead nodal loads carry no load stiffness (forces and moments fixed in global axes). A dead
moment is not conservative under 3D rotations: ``K_G`` is then non-symmetric and the
general eigensolver is used; complex eigenvalues (flutter-type, e.g. a cantilever under a
dead end moment) are not critical factors and are discarded, never symmetrised away.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from flexure.fem._errors import ConvergenceError, ModelError
from flexure.fem._frame._corotational import corotational, local_rates, local_response
from flexure.fem._frame._dynamics import _expand_at
from flexure.fem._frame._model import FrameLoadCase, FrameModel
from flexure.fem._frame._nonlinear import Evaluator, FrameState

__all__ = ["BucklingResult", "frame_buckling"]

_F = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class BucklingResult:
    """Result of :func:`frame_buckling`.

    Attributes
    ----------
    load_factors : (k,) float
        Lowest positive critical factors ``lambda`` on the reference load, ascending.
    modes : (k, n, 6) float, m and rad
        Buckling modes in global axes (translations and rotation components / spatial
        spins), slaves included, scaled so that the largest absolute translation (or, in a
        purely rotational mode, rotation) is 1 and positive.
    element_forces : (m, 7) float, N and N m
        Reference local element forces ``(N, mx1, my1, mz1, mx2, my2, mz2)`` (axial force,
        tension positive, and the local end moments conjugate to the co-rotated local
        rotations) that ``K_G`` was built from.
    """

    load_factors: _F
    modes: _F
    element_forces: _F


def frame_buckling(
    model: FrameModel,
    loads: FrameLoadCase,
    n_modes: int = 4,
    *,
    state: FrameState | None = None,
    state_loads: FrameLoadCase | None = None,
    dense_limit: int = 200,
) -> BucklingResult:
    """Lowest critical load factors and modes of ``(K + lambda K_G(loads)) phi = 0``.

    Parameters
    ----------
    model : FrameModel
    loads : FrameLoadCase
        Supports (held at zero in the modes) and the reference load: nodal forces and
        moments (dead, global axes) and prescribed values of the fixed DOFs.
    n_modes : int
        Number of lowest positive factors wanted (fewer are returned if the problem has
        fewer positive eigenvalues).
    state : FrameState, optional
        A converged state of :func:`solve_frame_nonlinear` under ``state_loads``; the
        reference load is then an increment on top of it (see the module docstring).
        Default: linear prebuckling from the undeformed model.
    state_loads : FrameLoadCase, optional
        The load case ``state`` was solved with (same fixed DOFs as ``loads``); required
        with ``state``.
    dense_limit : int
        Dense generalised eigensolver (``scipy.linalg.eigh`` / ``eig``) up to this many
        free DOFs, else ARPACK (``eigsh`` / ``eigs`` on ``-K_G phi = mu K phi``, largest
        ``mu = 1/lambda``): a few of the lowest factors cost far less than the dense
        solver's whole spectrum (bench/RESULTS.md, "The report's split").

    Returns
    -------
    BucklingResult

    Raises
    ------
    ModelError
        Bad inputs, a base stiffness that is singular or not positive definite (a
        mechanism, or a state already past a critical point), or no positive critical
        factor (the reference load does not destabilise the structure).
    ConvergenceError
        The iterative eigensolver did not converge.
    """
    res = _buckle(model, loads, n_modes, state, state_loads, dense_limit)
    if res is None:
        raise ModelError(_NO_FACTOR)
    return res


_NO_FACTOR = (
    "no positive real critical load factor: the reference load does not cause a static "
    "(divergence) instability (stabilising, or a non-conservative dead moment whose "
    "eigenvalues are complex)"
)


def _buckle(
    model: FrameModel,
    loads: FrameLoadCase,
    n_modes: int,
    state: FrameState | None,
    state_loads: FrameLoadCase | None,
    dense_limit: int,
) -> BucklingResult | None:
    """:func:`frame_buckling`, None when there is no positive real factor."""
    if n_modes < 1:
        raise ModelError(f"n_modes must be >= 1, got {n_modes}")
    if (state is None) != (state_loads is None):
        raise ModelError("state and state_loads must be given together")
    base = loads if state_loads is None else state_loads
    if not np.array_equal(base.fixed, loads.fixed):
        raise ModelError("loads and state_loads must fix the same DOFs")
    ev = Evaluator(model, base)
    sys = ev.sys
    if state is None:
        x = np.array(model.nodes, dtype=float)
        rot = np.broadcast_to(np.eye(3), (model.n_nodes, 3, 3)).copy()
        lam0 = 0.0
    else:
        x, rot, lam0 = state.positions, state.rotations, state.load_factor
        if x.shape != (model.n_nodes, 3) or rot.shape != (model.n_nodes, 3, 3):
            raise ModelError("state does not belong to this model")
    el = model.elements
    x1, x2, re = x[el[:, 0]], x[el[:, 1]], rot[el]
    off = x[sys.slaves] - x[sys.slave_master]
    # Base tangent (the linear stiffness at the undeformed, unstressed state).
    _, _, kdat, loc = ev.evaluate(x, rot, lam0)
    assert kdat is not None
    kb = sys.matrix(kdat)
    free = sys.free_idx
    if free.size == 0:
        raise ModelError("no free DOFs")
    # Reference increment: K du = dF - K_fp dp.
    fe = sys.reduce_nodal(loads.forces, off)
    du = np.zeros(sys.ndof)
    dp = loads.prescribed[sys.indep].ravel()  # the reference's values, not the base's
    du[sys.fixed] = dp[sys.fixed]
    rhs = fe[sys.free] - sys.matrix(kdat, "fp") @ du[sys.fixed]
    du[sys.free] = sys.solver.solve(kdat, rhs)  # ModelError if singular
    dn = _expand_at(sys, du, off)
    due = dn[el].reshape(-1, 12)
    dd = local_rates(x1, x2, re, model.frames, model.lengths, due)
    _, kl, _ = local_response(
        loc.d, model.props["K7"], model.props["EA"], model.lengths, ev.shallow
    )
    fl = (kl @ dd[:, :, None])[..., 0]
    # Geometric stiffness of the elements for the reference forces.
    args = (x1, x2, re, model.frames, model.lengths, model.props["K7"], model.props["EA"])
    _, kg, _ = corotational(*args, ev.shallow, True, local_forces=fl)
    assert kg is not None
    sys.transform_elements(kg, None, off)
    diag = None
    if sys.slaves.size:
        # Increment of the rigid-offset term a f^T - (a . f) I: f is the slave's net force.
        _, kt, _ = corotational(*args, ev.shallow, True)
        assert kt is not None
        dfn = sys.nodal_element_sum((kt @ due[:, :, None])[..., 0])
        fs = dfn[sys.slaves, :3] - loads.forces[sys.slaves, :3]
        blk = off[:, :, None] * fs[:, None, :] - np.einsum("si,si->s", off, fs)[
            :, None, None
        ] * np.eye(3)
        diag = np.zeros((sys.indep.size, 6, 6))
        np.add.at(diag[:, 3:6, 3:6], sys.node_ind[sys.slave_master], blk)
    kg_mat = sys.matrix(sys.assemble_matrix(kg, diag))
    kf = kb[free][:, free]
    kf = (0.5 * (kf + kf.T)).tocsc()
    gf = (-kg_mat[free][:, free]).tocsc()
    asym = abs(gf - gf.T).max() if gf.nnz else 0.0
    scale = abs(gf).max() if gf.nnz else 0.0
    if scale == 0.0:
        raise ModelError("the reference load leaves every element unstressed")
    symmetric = asym <= 1e-10 * scale
    if symmetric:
        gf = (0.5 * (gf + gf.T)).tocsc()
    mu, vec, scale = _eig(kf, gf, n_modes, symmetric, dense_limit)
    # Complex eigenvalues come back as -inf; the scale of round-off is the largest
    # modulus of all of them (real or complex).
    pos = np.flatnonzero(mu > 1e-12 * scale)
    if pos.size == 0:
        return None
    pos = pos[np.argsort(-mu[pos])][:n_modes]
    lam = 1.0 / mu[pos]
    modes = np.empty((pos.size, model.n_nodes, 6))
    for i, j in enumerate(pos):
        u = np.zeros(sys.ndof)
        u[free] = vec[:, j]
        nod = _expand_at(sys, u, off)
        ref = nod[:, :3] if np.any(nod[:, :3]) else nod[:, 3:]
        big = ref.flat[int(np.argmax(np.abs(ref)))]
        modes[i] = nod / big
    return BucklingResult(load_factors=lam, modes=modes, element_forces=fl)


def _spd_solver(kf: sp.csc_matrix) -> Callable[[_F], _F]:
    """``K^{-1}`` of a symmetric matrix checked positive definite (else :class:`ModelError`).

    Dense Cholesky up to 3000 rows; above, a sparse LU with diagonal pivots only
    (``diag_pivot_thresh = 0``, symmetric ordering: ``P K P^T = L U``), positive
    definite iff every pivot is positive (Sylvester's law of inertia on ``L D L^T``).
    """
    nf = kf.shape[0]
    msg = "base stiffness not positive definite (a mechanism, or a state past buckling)"
    if nf <= 3000:
        try:
            cho = sla.cho_factor(kf.toarray())
        except np.linalg.LinAlgError as exc:
            raise ModelError(f"{msg}: {exc}") from exc
        # the factor was checked finite by cho_factor: not scanned again at every solve
        return lambda b: np.asarray(sla.cho_solve(cho, b, check_finite=False), dtype=float)
    try:
        lu = spla.splu(
            kf, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )
    except RuntimeError as exc:
        raise ModelError(f"{msg}: {exc}") from exc
    if not (np.array_equal(lu.perm_r, lu.perm_c) and np.all(lu.U.diagonal() > 0.0)):
        raise ModelError(msg)
    return lambda b: np.asarray(lu.solve(np.asarray(b, dtype=float)), dtype=float)


def _eig(
    kf: sp.csc_matrix, gf: sp.csc_matrix, k: int, symmetric: bool, dense_limit: int
) -> tuple[_F, _F, float]:
    """Largest ``mu`` of ``G phi = mu K phi`` (``K`` symmetric positive definite): the real
    ones (complex ones as -inf), their vectors, and the largest modulus of all found."""
    nf = kf.shape[0]
    solve = _spd_solver(kf)
    if nf <= dense_limit or k >= nf - 1:
        kd, gd = kf.toarray(), gf.toarray()
        if symmetric:
            mu, vec = sla.eigh(gd, kd)
            return mu, vec, float(np.max(np.abs(mu), initial=0.0))
        # K is symmetric positive definite (checked above): the standard eigenproblem of
        # K^-1 G has the same eigenpairs as the pencil, and Hessenberg QR on it is several
        # times faster than the generalised QZ.
        w, v = sla.eig(sla.cho_solve(sla.cho_factor(kd), gd))
        real = np.abs(w.imag) <= 1e-8 * np.maximum(np.abs(w.real), np.finfo(float).tiny)
        return (np.where(real, w.real, -np.inf), np.real(v),
                float(np.max(np.abs(w), initial=0.0)))
    # ARPACK in regular generalised mode (M = K, positive definite): converges to the
    # largest mu = 1/lambda, i.e. the lowest positive critical factors.
    kinv = spla.LinearOperator((nf, nf), matvec=solve)
    v0 = np.random.default_rng(0).standard_normal(nf)
    nev = min(nf - 2, k + 4)
    try:
        if symmetric:
            mu, vec = spla.eigsh(gf, k=nev, M=kf, Minv=kinv, which="LA", v0=v0)
            return np.asarray(mu), np.asarray(vec), float(np.max(np.abs(mu), initial=0.0))
        w, v = spla.eigs(gf, k=nev, M=kf, Minv=kinv, which="LR", v0=v0)
    except (spla.ArpackNoConvergence, spla.ArpackError) as exc:
        raise ConvergenceError(f"buckling eigensolver did not converge: {exc}") from exc
    real = np.abs(w.imag) <= 1e-8 * np.maximum(np.abs(w.real), np.finfo(float).tiny)
    return np.where(real, w.real, -np.inf), np.real(v), float(np.max(np.abs(w), initial=0.0))
