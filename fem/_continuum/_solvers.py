"""Sparse symmetric positive-definite linear solvers with automatic back-end choice.

Back-ends, measured on this machine class (2 cores; see ``bench/bench_solid.py`` and
``/work/shared/reference/fe-performance-notes.md``):

``"cholmod"``
    CHOLMOD supernodal Cholesky, through scikit-sparse when importable (needs Debian's
    ``libsuitesparse-dev``), else through the CHOLMOD bundled in the ``cvxopt`` wheel
    (PyPI, ~20 MB, with its own OpenBLAS).  Neither is installed by default.  Measured on
    the serpentine TetP2 bench (``bench/bench_calculix.py``, 75k free DOF): analysis +
    numeric factorisation + solve 1.2-1.5 s vs 2.8-4.2 s for SuperLU; 130k DOF: 3.8 s vs
    14 s (loaded machine).  The cvxopt matrix and the symbolic analysis are kept across
    Newton iterations (:class:`SPDSolver`), so a new tangent costs only the numeric
    factorisation.
``"superlu"``
    SciPy's SuperLU with the symmetric-mode options (``diag_pivot_thresh=0``,
    ``MMD_AT_PLUS_A`` ordering), always available.  Fast enough below ~1e5 DOF.
    (``COLAMD`` was 1.3-1.8x faster on the thin-sheet solids but 3x slower on plates
    and catastrophic on a bulky 3D block, 273M fill entries: not used.)
``"umfpack"``
    SciPy's ``spsolve`` with ``use_umfpack=True`` if scikit-umfpack is importable.
``"amg"``
    pyamg smoothed-aggregation multigrid as a preconditioner for conjugate gradients,
    with the rigid-body modes as near-null space (when node coordinates are given) and
    a sparse direct coarse solve (``coarse_solver="splu"``, the dense default is slow).
    Iterative: raises :class:`~fem._errors.ConvergenceError` when the relative residual
    ``||b - K x|| / ||b||`` does not reach ``rtol`` within ``maxiter`` iterations.

``"auto"`` chooses CHOLMOD if available, else SuperLU below ``amg_threshold`` DOF, else
AMG-CG if pyamg is installed, else SuperLU.  (AMG-CG with rigid-body modes on the thin
38 um sheets was measured at 15-20 s for 75k DOF, 4x slower than SuperLU, hence the
high threshold.)

All direct solves are done on the symmetrically Jacobi-scaled matrix and followed by up
to 3 steps of iterative refinement towards ``rtol``; the normwise backward error is then
checked against ``direct_rtol``.
"""

from __future__ import annotations

import importlib.util
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from flexure.fem._continuum._cvxopt_ccs import ccs_matrix
from flexure.fem._errors import ConvergenceError, ModelError

__all__ = ["SPDSolver", "SolverOptions", "available_solvers", "rigid_body_modes", "solve_spd"]

SolverName = Literal["auto", "superlu", "umfpack", "cholmod", "amg"]


@dataclass(frozen=True)
class SolverOptions:
    """Options of :func:`solve_spd`.

    Attributes
    ----------
    method : {"auto", "superlu", "umfpack", "cholmod", "amg"}
        Back-end; ``"auto"`` picks as described in the module docstring.
    rtol : float
        Relative residual tolerance ``||b - K x||_2 / ||b||_2`` of the iterative solver (and
        the target of the iterative refinement of SuperLU).
    maxiter : int
        Maximum number of CG iterations (``"amg"``).
    amg_threshold : int
        Number of unknowns above which ``"auto"`` prefers AMG-CG over SuperLU.
    direct_rtol : float
        Largest accepted normwise backward error ``||r|| / (||K|| ||x|| + ||b||)`` of a
        direct solve (after up to 3 steps of iterative refinement); above it the matrix
        is treated as singular.
    """

    method: SolverName = "auto"
    rtol: float = 1e-10
    maxiter: int = 2000
    amg_threshold: int = 180_000
    direct_rtol: float = 1e-9


def available_solvers() -> tuple[str, ...]:
    """Names of the back-ends importable in this environment, e.g. ``("superlu", "amg")``."""
    names = ["superlu"]
    if _has_scikits() and importlib.util.find_spec("scikits.umfpack") is not None:
        names.append("umfpack")
    if _cholmod_provider() is not None:
        names.append("cholmod")
    if importlib.util.find_spec("pyamg") is not None:
        names.append("amg")
    return tuple(names)


def _has_scikits() -> bool:
    return importlib.util.find_spec("scikits") is not None


def _cholmod_provider() -> str | None:
    """``"sksparse"`` (scikit-sparse) or ``"cvxopt"`` (its bundled CHOLMOD), or None."""
    if importlib.util.find_spec("sksparse") is not None:
        return "sksparse"
    if importlib.util.find_spec("cvxopt") is not None:
        return "cvxopt"
    return None


def rigid_body_modes(points: np.ndarray) -> np.ndarray:
    """Rigid-body modes of a node set with 3 (interleaved x, y, z) DOF per node.

    Parameters
    ----------
    points : ndarray, shape (n, 3), float, m
        Node coordinates.

    Returns
    -------
    ndarray, shape (3 n, 6), float
        Columns: translations x, y, z and rotations about x, y, z (about the centroid,
        lengths scaled by the model size so the columns are of order one).
    """
    p = np.asarray(points, dtype=float)
    n = p.shape[0]
    c = p - p.mean(axis=0)
    scale = max(float(np.abs(c).max()), 1e-300)
    c = c / scale
    b = np.zeros((n, 3, 6))
    for i in range(3):
        b[:, i, i] = 1.0
    # rotation about x: (0, -z, y); about y: (z, 0, -x); about z: (-y, x, 0)
    b[:, 1, 3], b[:, 2, 3] = -c[:, 2], c[:, 1]
    b[:, 0, 4], b[:, 2, 4] = c[:, 2], -c[:, 0]
    b[:, 0, 5], b[:, 1, 5] = -c[:, 1], c[:, 0]
    return b.reshape(3 * n, 6)


def _resolve(method: str, n: int, opts: SolverOptions) -> str:
    avail = available_solvers()
    if method == "auto":
        if "cholmod" in avail:
            return "cholmod"
        if n > opts.amg_threshold and "amg" in avail:
            return "amg"
        return "superlu"
    if method not in avail:
        raise ModelError(f"solver {method!r} is not available here (available: {avail})")
    return method


def solve_spd(
    K: sp.spmatrix | sp.sparray,
    b: np.ndarray,
    options: SolverOptions | None = None,
    *,
    near_nullspace: np.ndarray | None = None,
    info: dict | None = None,
) -> np.ndarray:
    """Solve ``K x = b`` for a sparse symmetric positive-definite ``K``.

    Parameters
    ----------
    K : sparse matrix, shape (n, n), float
        Symmetric positive-definite matrix (converted to CSR).
    b : ndarray, shape (n,) or (n, m), float
        Right-hand side(s).
    options : SolverOptions, optional
        Back-end and tolerances.
    near_nullspace : ndarray, shape (n, k), float, optional
        Near-null-space vectors for AMG (e.g. :func:`rigid_body_modes` of the free nodes).
    info : dict, optional
        Filled with ``"method"``, ``"time"`` (s) and, for AMG, ``"iterations"``.

    Returns
    -------
    ndarray, same shape as ``b``, float

    Raises
    ------
    ConvergenceError
        If AMG-CG does not reach ``options.rtol``, or a direct solve has a residual above
        ``options.direct_rtol``, or the matrix is found singular or not positive definite
        (non-positive diagonal, a zero pivot, CHOLMOD's failed factorisation): every
        condition of the matrix's values, which a Newton solver answers by cutting the
        step.
    ModelError
        If the shapes do not match, the matrix contains non-finite values or the
        back-end is unavailable.
    """
    return SPDSolver(options, near_nullspace=near_nullspace).solve(K, b, info=info)


class SPDSolver:
    """:func:`solve_spd` with reuse across matrices of one sparsity pattern (Newton).

    The fill-reducing ordering and symbolic analysis (CHOLMOD) or the multigrid hierarchy
    (AMG, used as preconditioner of later matrices while CG still converges within
    ``maxiter``; rebuilt otherwise) are kept between calls of :meth:`solve` for matrices
    with the same pattern.  Private helper of the solid solver; the checks and errors
    are those of :func:`solve_spd`.
    """

    def __init__(self, options: SolverOptions | None = None, *,
                 near_nullspace: np.ndarray | None = None) -> None:
        self.opts = options or SolverOptions()
        self.B = near_nullspace
        self._pattern: tuple[np.ndarray, np.ndarray] | None = None
        self._sym: object = None  # CHOLMOD symbolic factor
        self._upper: np.ndarray | None = None  # CSR slots of the upper triangle
        self._rows: np.ndarray | None = None
        self._A: object = None  # cvxopt lower-triangular matrix on the pattern
        self._urows: np.ndarray = np.zeros(0, dtype=np.int64)  # its (column, row) indices
        self._ucols: np.ndarray = np.zeros(0, dtype=np.int64)
        self._ucolptr: np.ndarray = np.zeros(1, dtype=np.int64)  # its column pointer
        self._ml: object = None  # AMG hierarchy
        self._amg_iters = 0  # CG iterations with the fresh hierarchy
        self._last: Callable[[np.ndarray], np.ndarray] | None = None  # last direct factor

    def _same_pattern(self, K: sp.csr_matrix) -> bool:
        if self._pattern is None:
            return False
        ip, ix = self._pattern
        return ((ip is K.indptr and ix is K.indices)
                or (ip.shape == K.indptr.shape and ix.shape == K.indices.shape
                    and np.array_equal(ip, K.indptr) and np.array_equal(ix, K.indices)))

    def solve(self, K: sp.spmatrix | sp.sparray, b: np.ndarray,
              info: dict | None = None) -> np.ndarray:
        """Solve ``K x = b`` (see :func:`solve_spd`)."""
        opts = self.opts
        K = K if isinstance(K, sp.csr_matrix) else sp.csr_matrix(K)
        b = np.asarray(b, dtype=float)
        n = K.shape[0]
        if K.shape != (n, n) or b.shape[0] != n:
            raise ModelError(f"incompatible shapes K {K.shape}, b {b.shape}")
        if n == 0:
            return np.zeros_like(b)
        if not K.has_canonical_format:
            K = K.copy()
            K.sum_duplicates()
        if not np.all(np.isfinite(K.data)):
            raise ModelError("matrix contains non-finite entries")
        method = _resolve(opts.method, n, opts)
        t0 = time.perf_counter()
        self._last = None
        if not self._same_pattern(K):
            self._pattern = (K.indptr, K.indices)
            self._sym = self._upper = self._rows = self._A = self._ml = None
        bnorm = np.linalg.norm(b, axis=0)
        it = None
        if method == "amg":
            x, it = self._amg(K, b)
        else:
            x = self._direct(method, K, b, bnorm)
        r = b - K @ x
        rel = np.max(np.linalg.norm(r, axis=0) / np.where(bnorm > 0, bnorm, 1.0))
        if method != "amg":
            # normwise backward error ||r|| / (||K|| ||x|| + ||b||) (inf-norms)
            knorm = float(np.max(np.add.reduceat(np.abs(K.data), K.indptr[:-1]))
                          if K.nnz else 0.0)
            berr = np.max(np.abs(r)) / (knorm * np.max(np.abs(x)) + np.max(np.abs(b)) + 1e-300)
            if not np.isfinite(berr) or berr > opts.direct_rtol:
                raise ConvergenceError(
                    f"direct solve ({method}) backward error {berr:.3e} exceeds "
                    f"{opts.direct_rtol:.1e}: "
                    "matrix numerically singular (insufficient supports?)"
                )
        if info is not None:
            info.update(method=method, time=time.perf_counter() - t0, iterations=it,
                        residual=rel)
        return x

    def resolve(self, b: np.ndarray) -> np.ndarray | None:
        """Solve with the factorisation of the last matrix passed to :meth:`solve` (direct
        back-ends, one right-hand side), without refinement; None if there is none.

        Used for the final convergence check of a Newton increment, where the residual
        is already below tolerance and a new factorisation is not worth its cost."""
        if self._last is None:
            return None
        return self._last(np.asarray(b, dtype=float))

    # ---------------------------------------------------------------------------------
    def _direct(self, method: str, K: sp.csr_matrix, b: np.ndarray, bnorm: np.ndarray
                ) -> np.ndarray:
        opts = self.opts
        if method == "umfpack":
            return np.asarray(spla.spsolve(K.tocsc(), b, use_umfpack=True))
        d = K.diagonal()
        if np.any(d <= 0):
            # a property of the matrix's values (a free unknown without stiffness, or a
            # Newton tangent that lost definiteness), like CHOLMOD's "not positive
            # definite" below: a numerical condition, not an inconsistent model
            raise ConvergenceError(
                f"matrix not positive definite: {int(np.sum(d <= 0))} non-positive "
                "diagonal entries")
        sc = 1.0 / np.sqrt(d)  # symmetric Jacobi scaling (mixed w / theta units)
        if self._rows is None:
            self._rows = np.repeat(np.arange(K.shape[0], dtype=K.indices.dtype),
                                   np.diff(K.indptr))
        scb = sc if b.ndim == 1 else sc[:, None]
        if method == "superlu":
            Ks = sp.csr_matrix((K.data * sc[self._rows] * sc[K.indices], K.indices, K.indptr),
                               shape=K.shape)
            try:
                lu0 = spla.splu(
                    Ks.tocsc(),
                    permc_spec="MMD_AT_PLUS_A",
                    diag_pivot_thresh=0.0,
                    options={"SymmetricMode": True},
                )
            except RuntimeError as exc:  # SuperLU's only failure: "Factor is exactly singular"
                raise ConvergenceError(f"SuperLU: matrix singular ({exc})") from exc
            inner = lu0.solve
        else:
            inner = self._cholmod(K, sc)

        def solve(r: np.ndarray) -> np.ndarray:
            return scb * inner(scb * r)

        if b.ndim == 1:
            self._last = solve
        x = solve(b)
        for _ in range(3):  # iterative refinement for ill-conditioned (thin-plate) systems
            r = b - K @ x
            if np.max(np.linalg.norm(r, axis=0) / np.where(bnorm > 0, bnorm, 1.0)) <= opts.rtol:
                break
            x = x + solve(r)
        return x

    def _cholmod(self, K: sp.csr_matrix, sc: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        """Factor ``diag(sc) K diag(sc)`` with CHOLMOD; returns a solve function."""
        assert self._rows is not None
        if _cholmod_provider() == "sksparse":
            from sksparse.cholmod import CholmodNotPositiveDefiniteError, analyze

            A = sp.csr_matrix((K.data * sc[self._rows] * sc[K.indices], K.indices, K.indptr),
                              shape=K.shape).tocsc()
            if self._sym is None:
                self._sym = analyze(A)
            try:
                fac = self._sym.cholesky(A)  # type: ignore[attr-defined]
            except CholmodNotPositiveDefiniteError as exc:
                raise ConvergenceError(f"CHOLMOD: matrix not positive definite ({exc})") from exc
            return lambda r: np.asarray(fac(r))
        import cvxopt
        import cvxopt.cholmod as cc

        n = K.shape[0]
        if self._upper is None:
            self._upper = np.flatnonzero(K.indices >= self._rows)
            self._urows = self._rows[self._upper]
            self._ucols = K.indices[self._upper]
            self._ucolptr = np.concatenate([[0], np.cumsum(np.bincount(self._urows,
                                                                       minlength=n))])
        vals = K.data[self._upper] * sc[self._urows] * sc[self._ucols]
        if self._A is None:
            # lower triangle in CSC = upper triangle of the symmetric CSR matrix (column j
            # of the one is row j of the other, in the same order); later values of the
            # same pattern are set in place
            self._A = ccs_matrix(n, self._ucolptr, self._ucols, vals)
        else:
            self._A.V = cvxopt.matrix(vals)  # type: ignore[attr-defined]
        A = self._A
        if self._sym is None:
            self._sym = cc.symbolic(A, uplo="L")
        F = self._sym
        try:
            cc.numeric(A, F)
        except ArithmeticError as exc:
            self._sym = None
            raise ConvergenceError(f"CHOLMOD: matrix not positive definite ({exc})") from exc

        def solve(r: np.ndarray) -> np.ndarray:
            B = cvxopt.matrix(np.asfortranarray(r, dtype=float))
            cc.solve(F, B)
            return np.array(B).reshape(r.shape)

        return solve

    def _amg(self, K: sp.csr_matrix, b: np.ndarray) -> tuple[np.ndarray, int]:
        if self._ml is not None:
            # a hierarchy of a previous matrix (Newton) is accepted while CG needs at
            # most twice the iterations it needed when fresh
            cap = min(self.opts.maxiter, max(20, 2 * self._amg_iters))
            try:
                return _amg_cg(K, b, self.opts, self._ml, maxiter=cap)
            except ConvergenceError:
                pass  # stale hierarchy: rebuild below
        self._ml = _amg_hierarchy(K, self.B)
        x, it = _amg_cg(K, b, self.opts, self._ml)
        self._amg_iters = it // max(1, b.reshape(b.shape[0], -1).shape[1])
        return x, it


def _amg_hierarchy(K: sp.csr_matrix, B: np.ndarray | None) -> object:
    import pyamg

    return pyamg.smoothed_aggregation_solver(
        K,
        B=B,
        symmetry="symmetric",
        strength=("symmetric", {"theta": 0.0}),
        smooth=("jacobi", {"omega": 4.0 / 3.0}),
        max_coarse=500,
        coarse_solver="splu",
    )


def _amg_cg(
    K: sp.csr_matrix, b: np.ndarray, opts: SolverOptions, ml: object,
    maxiter: int | None = None,
) -> tuple[np.ndarray, int]:
    maxiter = opts.maxiter if maxiter is None else maxiter
    M = ml.aspreconditioner(cycle="V")  # type: ignore[attr-defined]
    cols = b.reshape(b.shape[0], -1)
    xs = np.zeros_like(cols)
    total = 0
    for j in range(cols.shape[1]):
        rhs = cols[:, j]
        if not np.any(rhs):
            continue
        count = [0]

        def cb(_xk: np.ndarray, count: list[int] = count) -> None:
            count[0] += 1

        xj, flag = spla.cg(K, rhs, rtol=opts.rtol, atol=0.0, maxiter=maxiter, M=M,
                           callback=cb)
        rel = np.linalg.norm(rhs - K @ xj) / np.linalg.norm(rhs)
        if flag != 0 or rel > opts.rtol * 1.0001:
            raise ConvergenceError(
                f"AMG-CG did not converge: relative residual {rel:.3e} > rtol {opts.rtol:.1e} "
                f"after {count[0]} iterations"
            )
        xs[:, j] = xj
        total += count[0]
    return xs.reshape(b.shape), total
