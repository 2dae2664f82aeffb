"""DOF bookkeeping, rigid-link reduction and vectorised sparse assembly.

Slave nodes are eliminated: each element end attached to a slave node is mapped onto its
master with the 6x6 block ``T = [[I, -S(a)], [0, I]]`` (``a`` the current master-to-slave
offset; ``du_s = du_m + dtheta_m x a``), so element matrices become ``T^T K T`` and are
assembled straight into the reduced (independent-node) numbering. The sparsity pattern
(CSC) is computed once per model and reused: every assembly is a single ``np.bincount``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from flexure.fem._errors import ModelError, SingularMatrixError
from flexure.fem._frame._corotational import _compiled_kernel, _plain, _read_only
from flexure.fem._frame._model import FrameLoadCase, FrameModel
from flexure.fem._frame._rotations import skew

_F = NDArray[np.float64]
_I = NDArray[np.int64]


class _Pattern:
    """CSC pattern of the reduced matrix (element blocks plus nodal 6x6 diagonal blocks)."""

    def __init__(self, elem_dofs: _I, n_ind: int) -> None:
        ndof = 6 * n_ind
        m = elem_dofs.shape[0]
        rows = np.broadcast_to(elem_dofs[:, :, None], (m, 12, 12)).ravel()
        cols = np.broadcast_to(elem_dofs[:, None, :], (m, 12, 12)).ravel()
        nd = 6 * np.arange(n_ind)[:, None] + np.arange(6)[None, :]
        drows = np.broadcast_to(nd[:, :, None], (n_ind, 6, 6)).ravel()
        dcols = np.broadcast_to(nd[:, None, :], (n_ind, 6, 6)).ravel()
        keys = np.concatenate([cols * ndof + rows, dcols * ndof + drows])
        uniq, inv = np.unique(keys, return_inverse=True)
        self.ndof = ndof
        self.nnz = uniq.size
        self.elem_pos = inv[: m * 144].reshape(m, 144)
        self.diag_pos = inv[m * 144 :].reshape(n_ind, 36)
        self.row = (uniq % ndof).astype(np.int64)
        self.col = (uniq // ndof).astype(np.int64)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(self.col, minlength=ndof))])

    def sub(
        self, rmask: NDArray[np.bool_], cmask: NDArray[np.bool_]
    ) -> tuple[_I, _I, _I, int, int]:
        """Entries, row indices and column pointers of the submatrix ``[rmask][:, cmask]``."""
        rpos = np.cumsum(rmask) - 1
        cpos = np.cumsum(cmask) - 1
        keep = np.flatnonzero(rmask[self.row] & cmask[self.col])
        nr, nc = int(rmask.sum()), int(cmask.sum())
        indices = rpos[self.row[keep]]
        indptr = np.concatenate([[0], np.cumsum(np.bincount(cpos[self.col[keep]], minlength=nc))])
        return keep, indices, indptr, nr, nc


def _pattern(model: FrameModel) -> tuple[_Pattern, _I, _I, _I]:
    cache = model._cache
    if "pattern" not in cache:
        master = model.master
        indep = np.flatnonzero(master == np.arange(model.n_nodes))
        ind_index = np.full(model.n_nodes, -1, dtype=np.int64)
        ind_index[indep] = np.arange(indep.size)
        node_ind = ind_index[master]
        elem_dofs = (6 * node_ind[model.elements][:, :, None] + np.arange(6)).reshape(-1, 12)
        cache["pattern"] = (_Pattern(elem_dofs, indep.size), indep, node_ind, elem_dofs)
    out: tuple[_Pattern, _I, _I, _I] = cache["pattern"]
    return out


class System:
    """Reduced DOF system of a model and a load case.

    Attributes
    ----------
    indep : (n_i,) int
        Independent node indices; reduced DOF ``6 k + j`` is DOF ``j`` of ``indep[k]``.
    node_ind : (n,) int
        Reduced node index of every node (its master's for slaves).
    free : (6 n_i,) bool
    """

    def __init__(self, model: FrameModel, loads: FrameLoadCase) -> None:
        n = model.n_nodes
        if loads.fixed.shape != (n, 6):
            raise ModelError(f"load case is for {loads.fixed.shape[0]} nodes, model has {n}")
        self.model = model
        self.pattern, self.indep, self.node_ind, self.elem_dofs = _pattern(model)
        self.slaves = np.flatnonzero(model.master != np.arange(n))
        self.slave_master = model.master[self.slaves]
        if np.any(loads.fixed[self.slaves]):
            bad = self.slaves[np.any(loads.fixed[self.slaves], axis=1)]
            raise ModelError(
                f"slave nodes {bad[:10]} have supports; constrain their master instead"
            )
        self.r0 = model.nodes[self.slaves] - model.nodes[self.slave_master]  # (s, 3)
        # reduced DOFs of each slave's master, (6 s,)
        self._slave_dofs = (6 * self.node_ind[self.slave_master][:, None] + np.arange(6)).ravel()
        fixed = loads.fixed[self.indep].ravel()
        self.fixed = fixed
        self.free = ~fixed
        self.free_idx = np.flatnonzero(self.free)
        self.fixed_idx = np.flatnonzero(fixed)
        self.values = loads.prescribed[self.indep].ravel()
        self.loads = loads
        is_slave = np.zeros(n, dtype=bool)
        is_slave[self.slaves] = True
        ends = is_slave[model.elements]  # (m, 2)
        self.slave_elems = np.flatnonzero(ends.any(axis=1))
        self.slave_ends = ends[self.slave_elems]
        self.slave_pos = np.full(n, -1, dtype=np.int64)
        self.slave_pos[self.slaves] = np.arange(self.slaves.size)
        key = ("sub", fixed.tobytes())
        if key not in model._cache:
            for old in [k for k in model._cache if k[0] in ("sub", "solver")][16:]:
                del model._cache[old]
            model._cache[key] = (
                self.pattern.sub(self.free, self.free),
                self.pattern.sub(self.free, self.fixed),
            )
        self._ff, self._fp = model._cache[key]
        skey = ("solver", fixed.tobytes())
        if skey not in model._cache:
            model._cache[skey] = FreeSolver(self._ff)
        self.solver: FreeSolver = model._cache[skey]
        self._jit_index: tuple[_I, ...] | None = None  # the compiled assembly's index arrays
        self._jit_index2: tuple[_I, ...] = ()
        self._all_ro: tuple[_I, _I, _I] | None = None  # the whole pattern, for abs_product

    @property
    def ndof(self) -> int:
        """Number of reduced DOFs."""
        return self.pattern.ndof

    # -- constraint transforms ---------------------------------------------------------
    def slave_offsets_at(self, offsets_all: _F) -> _F:
        """(m_s, 2, 3) offsets of the slave ends of the elements touching slaves."""
        el = self.model.elements[self.slave_elems]
        out = np.zeros((el.shape[0], 2, 3))
        for j in range(2):
            s = self.slave_pos[el[:, j]]
            has = s >= 0
            out[has, j] = offsets_all[s[has]]
        return out

    def transform_elements(self, k: _F | None, f: _F | None, offsets: _F) -> None:
        """Map element arrays at slave ends onto the masters, in place.

        Parameters
        ----------
        k : (m, 12, 12) float or None
        f : (m, 12) float or None
        offsets : (s, 3) float, m
            Current master-to-slave offsets of all slaves.
        """
        if self.slave_elems.size == 0:
            return
        a = self.slave_offsets_at(offsets)
        idx = self.slave_elems
        # T = I + N, N with the blocks -S(a_1) at (0:3, 3:6) and -S(a_2) at (6:9, 9:12):
        # T^T K T = K + N^T K + (K + N^T K) N, done on those 3-column/3-row blocks only.
        ns = -skew(a)  # (m_s, 2, 3, 3)
        if k is not None:
            kk = k[idx]
            for j, (t0, r0) in enumerate(((0, 3), (6, 9))):  # rows r0:r0+3 += S^T K[t0:t0+3]
                kk[:, r0:r0 + 3] += np.swapaxes(ns[:, j], 1, 2) @ kk[:, t0:t0 + 3]
            for j, (t0, r0) in enumerate(((0, 3), (6, 9))):  # cols r0:r0+3 += K[:, t0:t0+3] S
                kk[:, :, r0:r0 + 3] += kk[:, :, t0:t0 + 3] @ ns[:, j]
            k[idx] = kk
        if f is not None:
            ff = f[idx]
            for j, (t0, r0) in enumerate(((0, 3), (6, 9))):
                ff[:, r0:r0 + 3] += np.einsum("mji,mj->mi", ns[:, j], ff[:, t0:t0 + 3])
            f[idx] = ff

    def reduce_nodal(self, vec: _F, offsets: _F) -> _F:
        """Reduce an (n, 6) nodal force array to the (6 n_i,) reduced vector (``T^T f``)."""
        v = np.asarray(vec, dtype=float)
        out = v[self.indep]  # a copy
        if self.slaves.size:
            fs = v[self.slaves]
            add = fs.copy()
            add[:, 3:] += np.cross(offsets, fs[:, :3])
            # np.bincount: np.add.at (an unbuffered loop) is several times slower
            out += np.bincount(self._slave_dofs, weights=add.ravel(),
                               minlength=out.size).reshape(out.shape)
        return out.ravel()

    def internal(self, f: _F, k: _F | None, offsets: _F, dead: _F) -> tuple[_F, _F | None]:
        """Reduced internal forces and tangent from element end forces and tangents.

        The compiled :func:`._assembly_jit.reduce_assemble` where Numba imports (with the
        compiled element kernel), else the same in array operations.

        Parameters
        ----------
        f : (m, 12) float, N and N m
            Element end forces in global axes.
        k : (m, 12, 12) float or None
            Element tangents in global axes (transformed in place at slave ends), or
            None for the forces alone.
        offsets : (s, 3) float, m
            Current master-to-slave offsets of all slaves.
        dead : (s, 3) float, N
            Dead loads on the slaves at the current load factor (for the offset terms
            ``a f^T - (a . f) I`` of the tangent, ``f`` the slave's residual force).

        Returns
        -------
        fi : (6 n_i,) float
        data : (nnz,) float or None
            CSC data of the reduced tangent, with the slaves' offset terms.
        """
        fast = _compiled_assembly()
        if fast is not None:
            if self._jit_index is None:
                p = self.pattern
                self._jit_index = tuple(_read_only(a, np.int64) for a in (
                    self.model.elements, self.indep, self.slaves, self._slave_dofs))
                self._jit_index2 = tuple(_read_only(a, np.int64) for a in (
                    self.slave_elems, self.slave_pos, self.node_ind[self.slave_master],
                    p.elem_pos, p.diag_pos))
            kk = np.zeros((0, 12, 12)) if k is None else k  # written in place
            if not (kk.flags.c_contiguous and kk.flags.writeable and kk.dtype == np.float64):
                raise ValueError("k must be a writeable C-contiguous float64 array")
            fi, data = fast(
                _plain(f), kk, *self._jit_index, _plain(offsets), _plain(dead),
                *self._jit_index2, self.pattern.nnz, self.model.n_nodes, k is not None,
            )  # fmt: skip
            return fi, (data if k is not None else None)
        fn = self.nodal_element_sum(f)
        fi = self.reduce_nodal(fn, offsets)
        if k is None:
            return fi, None
        self.transform_elements(k, None, offsets)
        if not self.slaves.size:
            return fi, self.assemble_matrix(k)
        fs = fn[self.slaves, :3] - dead
        blk = offsets[:, :, None] * fs[:, None, :] - np.einsum("si,si->s", offsets, fs)[
            :, None, None
        ] * np.eye(3)
        diag = np.zeros((self.indep.size, 6, 6))
        np.add.at(diag[:, 3:6, 3:6], self.node_ind[self.slave_master], blk)
        return fi, self.assemble_matrix(k, diag)

    def assemble_vector(self, fe: _F) -> _F:
        """Sum (m, 12) element vectors into the (6 n_i,) reduced vector."""
        out = np.bincount(self.elem_dofs.ravel(), weights=fe.ravel(), minlength=self.ndof)
        return out.astype(float, copy=False)

    def nodal_element_sum(self, fe: _F) -> _F:
        """Sum (m, 12) element vectors onto all (n, 6) nodes (no reduction)."""
        n = self.model.n_nodes
        idx = (6 * self.model.elements[:, :, None] + np.arange(6)).ravel()
        out = np.bincount(idx, weights=fe.ravel(), minlength=6 * n)
        return out.astype(float, copy=False).reshape(n, 6)

    def assemble_matrix(self, ke: _F, diag: _F | None = None) -> _F:
        """CSC data of the reduced matrix from (m, 12, 12) element and (n_i, 6, 6) nodal blocks."""
        p = self.pattern
        w = ke.reshape(-1)
        pos = p.elem_pos.ravel()
        if diag is not None:
            w = np.concatenate([w, diag.reshape(-1)])
            pos = np.concatenate([pos, p.diag_pos.ravel()])
        return np.bincount(pos, weights=w, minlength=p.nnz).astype(float, copy=False)

    def matrix(self, data: _F, part: str = "full") -> sp.csc_matrix:
        """Sparse reduced matrix (``"full"``), free-free (``"ff"``) or free-fixed (``"fp"``)."""
        p = self.pattern
        if part == "full":
            return sp.csc_matrix((data, p.row, p.indptr), shape=(p.ndof, p.ndof))
        keep, indices, indptr, nr, nc = self._ff if part == "ff" else self._fp
        return sp.csc_matrix((data[keep], indices, indptr), shape=(nr, nc))

    def abs_product(self, data: _F, x: _F) -> _F:
        """``|K| x`` for the reduced matrix of CSC data ``data`` and ``x`` (6 n_i,)."""
        p = self.pattern
        fast = _compiled_matvec()
        if fast is None:
            return np.asarray(self.matrix(np.abs(data)) @ x, dtype=float)
        if self._all_ro is None:
            self._all_ro = (_read_only(np.arange(p.nnz), np.int64),
                            _read_only(p.row, np.int64), _read_only(p.indptr, np.int64))
        return np.asarray(fast(_plain(np.abs(data)), *self._all_ro,
                               _plain(x.reshape(-1, 1))).ravel(), dtype=float)

    def expand_linear(self, u: _F) -> _F:
        """(6 n_i,) reduced vector to (n, 6) nodal array (slaves by linearised rigid motion)."""
        out = np.zeros((self.model.n_nodes, 6))
        out[self.indep] = u.reshape(-1, 6)
        if self.slaves.size:
            um = out[self.slave_master]
            out[self.slaves, :3] = um[:, :3] + np.cross(um[:, 3:], self.r0)
            out[self.slaves, 3:] = um[:, 3:]
        return out

    def to_nodal(self, v: _F) -> _F:
        """(6 n_i,) reduced vector to (n, 6), zero at slaves (reactions)."""
        out = np.zeros((self.model.n_nodes, 6))
        out[self.indep] = v.reshape(-1, 6)
        return out


def _compiled_assembly() -> Any:
    """:func:`._assembly_jit.reduce_assemble` when the compiled element kernel is in use
    (one switch for both: :func:`._corotational._compiled_kernel`), else None."""
    if _compiled_kernel() is None:
        return None
    from flexure.fem._frame._assembly_jit import reduce_assemble

    return reduce_assemble


def _compiled_matvec() -> Any:
    """:func:`._assembly_jit.csc_matvec` when the compiled element kernel is in use (the
    same switch), else None (SciPy's sparse product)."""
    if _compiled_kernel() is None:
        return None
    from flexure.fem._frame._assembly_jit import csc_matvec

    return csc_matvec


def _compiled_banded() -> Any:
    """``(band_factor, gbtrs)`` of :mod:`._banded_jit` when the compiled element kernel is in use
    (the same switch), else None (SciPy's LAPACK)."""
    if _compiled_kernel() is None:
        return None
    from flexure.fem._frame._banded_jit import band_factor, gbtrs

    return band_factor, gbtrs


class FreeSolver:
    """Solver for the free-free block of a fixed sparsity pattern.

    The pattern is reordered once by reverse Cuthill-McKee; if the resulting half
    bandwidth is small (beam networks are chain-like: typically 6-20) every solve is a
    banded LU with partial pivoting (LAPACK's ``dgbtf2``: compiled, :mod:`._banded_jit`,
    where Numba imports, else SciPy's ``dgbtrf``), otherwise SuperLU.
    """

    def __init__(self, sub: tuple[_I, _I, _I, int, int], max_band: int = 80) -> None:
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        keep, indices, indptr, nr, _ = sub
        self.keep, self.indices, self.indptr, self.n = keep, indices, indptr, nr
        cols = np.repeat(np.arange(nr), np.diff(indptr))
        pat = sp.csc_matrix((np.ones(indices.size), indices, indptr), shape=(nr, nr))
        perm = np.asarray(reverse_cuthill_mckee(pat, symmetric_mode=True), dtype=np.int64)
        inv = np.empty(nr, dtype=np.int64)
        inv[perm] = np.arange(nr)
        pr, pc = inv[indices], inv[cols]
        bw = int(np.max(np.abs(pr - pc))) if nr else 0
        self.banded = nr > 0 and bw <= max_band
        self.perm, self.bw = perm, bw
        # Flat positions in the Fortran-ordered (3 bw + 1, n) band storage of LAPACK.
        self.ab_flat = (2 * bw + pr - pc) + (3 * bw + 1) * pc
        # read-only int64 copies: the one type the compiled factorisation is compiled for
        self._keep_ro = _read_only(keep, np.int64)
        self._ab_flat_ro = _read_only(self.ab_flat, np.int64)
        self._sub_ro: tuple[_I, _I] | None = None  # for the compiled matrix-vector product

    def factor(self, data: _F) -> Callable[[_F], _F]:
        """Factorise ``K_ff`` from the full CSC data; returns ``solve(rhs) -> x``.

        ``rhs`` is ``(n_free,)`` or ``(n_free, k)`` (k right-hand sides); ``x`` has its shape.
        """
        if self.n == 0:
            return lambda rhs: np.zeros(np.shape(rhs))
        if not self.banded:
            mat = sp.csc_matrix((data[self.keep], self.indices, self.indptr),
                                shape=(self.n, self.n))
            lu = factorize(mat)
            return lambda rhs: np.asarray(lu.solve(rhs), dtype=float)
        bw, perm, n = self.bw, self.perm, self.n
        singular = "singular stiffness (insufficient supports or a mechanism?)"
        fast = _compiled_banded()
        if fast is not None:
            band_factor, gbtrs = fast
            piv = np.empty(n, dtype=np.int64)
            abt, info, ratio = band_factor(_plain(data), self._keep_ro, self._ab_flat_ro, n,
                                           bw, piv)
            # Pivots relative to the original diagonal (unit-independent): ~eps for a
            # singular matrix (mechanism, unsupported rigid-body motion), O(1) otherwise.
            if info != 0 or not ratio >= 1e-12:
                raise SingularMatrixError(singular)

            def fast_solve(rhs: _F) -> _F:
                xt = np.array(rhs[perm].T, dtype=np.float64, order="C")  # (k, n) or (n,)
                gbtrs(abt, bw, bw, piv, xt.reshape(-1, n))
                if not np.all(np.isfinite(xt)):
                    raise SingularMatrixError(singular)
                res = np.empty_like(xt.T)
                res[perm] = xt.T
                return res

            return fast_solve
        from scipy.linalg.lapack import dgbtrf, dgbtrs

        flat = np.zeros((3 * bw + 1) * n)
        flat[self.ab_flat] = data[self.keep]
        ab = flat.reshape(n, 3 * bw + 1).T  # Fortran order, as LAPACK wants: no copy
        diag = np.abs(ab[2 * bw])
        lub, lpiv, linfo = dgbtrf(ab, bw, bw, overwrite_ab=True)
        lratio = np.abs(lub[2 * bw]) / np.maximum(diag, np.finfo(float).tiny)
        if linfo != 0 or not np.all(np.isfinite(lub[2 * bw])) or np.min(lratio) < 1e-12:
            raise SingularMatrixError(singular)

        def solve(rhs: _F) -> _F:
            x, inf = dgbtrs(lub, bw, bw, rhs[perm], lpiv)
            if inf != 0 or not np.all(np.isfinite(x)):
                raise SingularMatrixError(singular)
            res = np.empty_like(x)
            res[perm] = x
            return res

        return solve

    def residual(self, data: _F, x: _F, b: _F) -> _F:
        """``b - K_ff x`` given the full CSC data of the reduced matrix.

        ``x`` and ``b`` are ``(n_free,)`` or ``(n_free, k)``; the result has their shape.
        """
        fast = _compiled_matvec()
        if fast is None:
            mat = sp.csc_matrix((data[self.keep], self.indices, self.indptr),
                                shape=(self.n, self.n))
            return np.asarray(b - mat @ x, dtype=float)
        if self._sub_ro is None:
            self._sub_ro = (_read_only(self.indices, np.int64), _read_only(self.indptr, np.int64))
        y = fast(_plain(data), self._keep_ro, *self._sub_ro, _plain(np.reshape(x, (self.n, -1))))
        return np.asarray(b - y.reshape(np.shape(x)), dtype=float)

    def solve(self, data: _F, rhs: _F, refine: int = 2) -> _F:
        """Solve ``K_ff x = rhs`` given the full CSC data of the reduced matrix.

        ``refine`` steps of iterative refinement with the same factors: pivot
        networks mix axial stiffnesses ~1e4 times their bending ones, and one
        refinement recovers the digits the direct solve loses to that
        conditioning (k_t reproducible to ~1e-12 instead of ~1e-9).
        """
        solve = self.factor(data)
        x = solve(rhs)
        if self.n:
            for _ in range(refine):
                x = x + solve(self.residual(data, x, rhs))
        return x


def factorize(mat: sp.csc_matrix) -> Any:
    """Sparse LU of a square matrix; raises :class:`ModelError` if singular."""
    import scipy.sparse.linalg as spla

    if mat.shape[0] == 0:
        return None
    try:
        # The tangent is structurally symmetric and nearly symmetric: symmetric-mode
        # ordering with a preference for diagonal pivots is ~1.5x faster than COLAMD.
        return spla.splu(
            mat,
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.01,
            options={"SymmetricMode": True},
        )
    except RuntimeError as exc:  # "Factor is exactly singular"
        raise SingularMatrixError(
            f"singular stiffness (insufficient supports or a mechanism?): {exc}"
        ) from exc
