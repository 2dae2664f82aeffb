r"""Vectorised assembly of vector-valued (3 DOF per node) element matrices.

The global sparsity pattern is built once per mesh at the *node* level (one entry per
coupled node pair) and expanded to 3 x 3 blocks analytically, so the CSR arrays (sorted,
no duplicates) and the CSR slot of every node-pair block are known in advance.  The
linear stiffness is summed element by element straight into the CSR ``data`` array; a
Newton tangent is ``np.add.at(data, perm, Ke)``, done in chunks of elements fused with
the element kernel so that no global element-matrix array is ever formed (on this
machine class fresh large arrays cost more than the arithmetic).  Dirichlet condensation
(all three DOFs of a node fixed or free together) is a precomputed gather of the
free–free slots.

The pattern and the linear stiffness run compiled (:mod:`._assembly_jit`, Numba); the
array versions here (the pairs from one ``argsort`` of the ``nelems * nloc**2`` pair
keys, the stiffness from :func:`svk_element_arrays`) give the same pattern and the same
stiffness to round-off, and run where the switch ``_JIT[:] = [None]`` says so.

Element matrices of elasticity (see :func:`svk_element_arrays`) are batched small matrix
products with the quadrature points folded into the contraction.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from flexure.fem._interrupts import interrupts_deferred

__all__ = ["BlockPattern", "assemble_svk", "elasticity_matrix", "svk_element_arrays"]

# Voigt index pairs (I, J) of the strain vector (11, 22, 33, 23, 13, 12)
_VI = np.array([0, 1, 2, 1, 0, 0])
_VJ = np.array([0, 1, 2, 2, 2, 1])


def elasticity_matrix(lam: float, mu: float) -> np.ndarray:
    """Isotropic 6 x 6 elasticity matrix for engineering shear strains, Pa."""
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[np.arange(3), np.arange(3)] += 2 * mu
    D[np.arange(3, 6), np.arange(3, 6)] = mu
    return D


def _block_csr(nind: np.ndarray, m: np.ndarray, rows: np.ndarray, cols: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR arrays of the scalar matrix whose 3 x 3 blocks are the node pairs
    ``(rows[k], cols[k])`` (sorted by row, then column; ``nind`` the row pointer of the pairs,
    ``m`` pairs per row).  Returns ``(indptr, indices, slots)`` with ``slots[k, i, j]`` the
    CSR position of entry ``(3 rows[k] + i, 3 cols[k] + j)``."""
    nrow = nind.size - 1
    it: type[np.signedinteger] = np.int32 if 9 * int(nind[-1]) < 2**31 - 1 else np.int64
    ij = np.arange(3, dtype=it)
    nr = nind[rows].astype(it)
    base = 9 * nr + 3 * (np.arange(rows.size, dtype=it) - nr)
    stride = (3 * m[rows]).astype(it)
    slots = base[:, None, None] + ij[None, :, None] * stride[:, None, None] + ij[None, None, :]
    indptr = np.empty(3 * nrow + 1, dtype=it)
    indptr[:-1] = (9 * nind[:-1, None] + 3 * m[:, None] * ij).ravel()
    indptr[-1] = 9 * nind[-1]
    indices = np.empty(int(indptr[-1]), dtype=it)
    indices[slots] = 3 * cols.astype(it)[:, None, None] + ij[None, None, :]
    return indptr, indices, slots


_JIT: list[Any] = []  # [the compiled module, or None without Numba], on first use


def _compiled() -> Any:
    """:mod:`._assembly_jit` (the pattern and the linear stiffness compiled), or None
    without Numba or with the switch set to the array versions (``_JIT[:] = [None]``).

    The first call compiles the four functions (or loads them from Numba's cache) with
    the argument types a solid model passes, Ctrl-C held back meanwhile
    (:func:`fem._interrupts.interrupts_deferred`).  A mesh whose CSR indices need 64
    bits compiles them again at its first use, without that guard."""
    if not _JIT:
        mod: Any = None
        try:
            from flexure.fem._continuum import _assembly_jit as mod
        except ImportError:
            pass
        if mod is not None:
            with interrupts_deferred():
                _warm_up(mod)
        _JIT.append(mod)
    return _JIT[0]


def _warm_up(jit: Any) -> None:
    """Call each compiled function once, on one tetrahedron's four nodes, with the
    types :class:`BlockPattern` and :func:`assemble_svk` pass (32-bit CSR indices)."""
    ed = np.arange(4, dtype=np.int64)[None, :]
    pair = np.empty((1, 4, 4), dtype=np.int64)
    nind = np.empty(5, dtype=np.int64)
    buf = np.empty(16, dtype=np.int64)
    cols = buf[:int(jit.node_pairs(ed, 4, pair, nind, buf))].copy()
    free = np.ones(4, dtype=bool)
    nff = int(jit.free_count(nind, cols, free))
    i32 = np.int32
    jit.expand_pattern(nind, cols, free, np.cumsum(free) - 1, np.empty(13, dtype=i32),
                       np.empty(9 * cols.size, dtype=i32), np.empty(13, dtype=i32),
                       np.empty(nff, dtype=i32), np.empty(nff, dtype=i32))
    jit.linear_elasticity(np.zeros((1, 1, 4, 3)), np.ones((1, 1)), 1.0, 1.0, ed, pair, nind,
                          np.zeros(9 * cols.size))


class BlockPattern:
    """CSR pattern of a matrix with 3 x 3 node blocks assembled from element blocks.

    Parameters
    ----------
    edofs : ndarray, shape (nloc, ne), int
        Global node index of each local node of each element.
    nnodes : int
    free_nodes : ndarray, shape (nfree,), int, sorted
        Nodes whose three DOFs are unknowns (the others are prescribed).

    Attributes
    ----------
    indptr, indices : ndarray
        CSR arrays of the full (3 nnodes)^2 matrix, sorted column indices, no duplicates.
    ff_indptr, ff_indices, ff_take : ndarray
        CSR arrays of the free–free block and the positions in the full ``data`` of its
        entries.
    ed : ndarray, shape (ne, nloc), int64
        ``edofs`` transposed.
    nind : ndarray, shape (nnodes + 1,), int
        Row pointer of the coupled node pairs (row ``r`` of the scalar matrix's node
        blocks holds ``nind[r + 1] - nind[r]`` of them).
    pair : ndarray, shape (ne, nloc, nloc), int
        Node pair (position among all pairs, row by row) of element block ``(e, a, b)``.
    perm : ndarray, shape (ne, (3 nloc)^2), int
        CSR slot of element-matrix entry ``(e, a, i, b, j)``; assembly is
        ``np.add.at(data, perm, Ke)`` (chunks of elements: the slots of neighbouring
        elements are close, which keeps the scatter in cache).  Built on first use (the
        compiled linear stiffness does not need it).
    """

    def __init__(self, edofs: np.ndarray, nnodes: int, free_nodes: np.ndarray) -> None:
        ed = np.ascontiguousarray(edofs.T, dtype=np.int64)  # (ne, nloc)
        ne, nl = ed.shape
        N = int(nnodes)
        self.n = 3 * N
        self.shape_e = (ne, nl)
        self.ed = ed
        self._perm: np.ndarray | None = None
        free = np.zeros(N, dtype=bool)
        free[np.asarray(free_nodes, dtype=np.int64)] = True
        self.nf = 3 * int(free.sum())
        jit = _compiled()
        if jit is not None:
            self._compiled_pattern(jit, ed, N, free)
        else:
            self._array_pattern(ed, N, free)

    def _compiled_pattern(self, jit: Any, ed: np.ndarray, N: int, free: np.ndarray) -> None:
        ne, nl = ed.shape
        self.pair = np.empty((ne, nl, nl), dtype=np.int64)
        self.nind = np.empty(N + 1, dtype=np.int64)
        buf = np.empty(ne * nl * nl, dtype=np.int64)
        npairs = int(jit.node_pairs(ed, N, self.pair, self.nind, buf))
        cols = buf[:npairs].copy()
        del buf
        idx_t = np.int32 if 9 * npairs < 2**31 - 1 else np.int64
        self.nnz = 9 * npairs
        nff = int(jit.free_count(self.nind, cols, free))
        newnode = np.cumsum(free) - 1
        self.indptr = np.empty(self.n + 1, dtype=idx_t)
        self.indices = np.empty(self.nnz, dtype=idx_t)
        self.ff_indptr = np.empty(self.nf + 1, dtype=idx_t)
        self.ff_indices = np.empty(nff, dtype=idx_t)
        self.ff_take = np.empty(nff, dtype=idx_t)
        jit.expand_pattern(self.nind, cols, free, newnode, self.indptr, self.indices,
                           self.ff_indptr, self.ff_indices, self.ff_take)

    def _array_pattern(self, ed: np.ndarray, N: int, free: np.ndarray) -> None:
        ne, nl = ed.shape
        key = (ed[:, :, None] * N + ed[:, None, :]).ravel()
        order = np.argsort(key)
        ks = key[order]
        first = np.empty(ks.size, dtype=bool)
        first[0] = True
        np.not_equal(ks[1:], ks[:-1], out=first[1:])
        starts = np.flatnonzero(first)
        uk = ks[starts]
        npairs = uk.size
        idx_t = np.int32 if 9 * npairs < 2**31 - 1 else np.int64
        inv = np.empty(key.size, dtype=idx_t)  # node pair of element block (e, a, b)
        inv[order] = (np.cumsum(first) - 1).astype(idx_t)
        self.pair = inv.reshape(ne, nl, nl)
        r = uk // N
        c = uk - r * N
        nind = np.searchsorted(r, np.arange(N + 1))
        self.nind = nind
        m = np.diff(nind)
        indptr, indices, _ = _block_csr(nind, m, r, c)
        self.nnz = int(indptr[-1])
        self.indptr = indptr.astype(idx_t, copy=False)
        self.indices = indices.astype(idx_t, copy=False)
        # ---- free-free sub-pattern (condensed Dirichlet DOFs) ---------------------------
        # deleting rows and columns keeps the CSR order: the free-free entries are the
        # slots whose row and column are both free, in increasing order
        freed = np.repeat(free, 3)
        newdof = (np.cumsum(freed) - 1).astype(idx_t)
        rowfree = np.repeat(freed, np.diff(indptr))
        keep = rowfree & freed[self.indices]
        self.ff_take = np.flatnonzero(keep).astype(idx_t)
        # kept entries per row (reduceat needs non-empty rows: a node in no element has none)
        starts = indptr[:-1].astype(np.int64)
        if self.nnz and np.all(np.diff(indptr) > 0):
            per_row = np.add.reduceat(keep, starts, dtype=np.int64)
        else:
            cs = np.concatenate([[0], np.cumsum(keep, dtype=np.int64)])
            per_row = cs[indptr[1:]] - cs[starts]
        self.ff_indptr = np.append(0, np.cumsum(per_row[freed])).astype(idx_t)
        self.ff_indices = newdof[self.indices[self.ff_take]]

    @property
    def perm(self) -> np.ndarray:
        if self._perm is None:
            # CSR slot of element-matrix entry (e, a, i, b, j): the pair p of (a, b) in row
            # r = ed[e, a] starts its block at 9 nind[r] + 3 (p - nind[r]) (see _block_csr),
            # and each of its rows i is 3 m[r] further
            ed, ne, nl = self.ed, *self.shape_e
            idx_t = self.indices.dtype
            nr = self.nind[ed][:, :, None]
            base = (3 * self.pair + 6 * nr).astype(idx_t)  # (ne, nl, nl)
            stride = (3 * (self.nind[ed + 1][:, :, None] - nr)).astype(idx_t)
            perm = np.empty((ne, nl, 3, nl, 3), dtype=idx_t)
            for i in range(3):
                for j in range(3):
                    np.add(base, i * stride + j, out=perm[:, :, i, :, j])
            self._perm = perm.reshape(ne, -1)
        return self._perm

    def assemble(self, Ke: np.ndarray) -> sp.csr_matrix:
        """Global CSR matrix from element matrices ``Ke`` of shape (ne, nloc, 3, nloc, 3)."""
        data = np.zeros(self.nnz)
        self.add(data, slice(None), Ke)
        return self.matrix(data)

    def add(self, data: np.ndarray, elements: slice, Ke: np.ndarray) -> None:
        """Add the element matrices ``Ke`` of ``elements`` into the CSR ``data`` (in place)."""
        np.add.at(data, self.perm[elements].reshape(-1), Ke.reshape(-1))

    def matrix(self, data: np.ndarray) -> sp.csr_matrix:
        """CSR matrix on this pattern with the given ``data`` (no copy of the pattern)."""
        K = sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))
        K.has_sorted_indices = True
        K.has_canonical_format = True
        return K

    def free_block(self, K: sp.csr_matrix) -> sp.csr_matrix:
        """``K[free][:, free]`` of a matrix assembled on this pattern."""
        Kf = sp.csr_matrix((K.data[self.ff_take], self.ff_indices, self.ff_indptr),
                           shape=(self.nf, self.nf))
        Kf.has_sorted_indices = True
        Kf.has_canonical_format = True
        return Kf


def svk_element_arrays(
    G: np.ndarray, dx: np.ndarray, lam: float, mu: float, U: np.ndarray | None,
    tangent: bool = True,
) -> tuple[np.ndarray | None, np.ndarray | None]:
    r"""Element internal forces and tangents of (geometrically nonlinear) elasticity.

    With ``v_ai = (F g_a)_i`` (``g_a`` the reference gradient of shape function ``a``) the
    Saint Venant–Kirchhoff tangent is

    .. math:: K_{aibj} = \sum_q w_q [\lambda v_{ai} v_{bj} + \mu v_{aj} v_{bi}
              + \mu (F F^T)_{ij}\, g_a\cdot g_b + \delta_{ij}\, g_a\cdot S g_b],

    evaluated as one batched product ``V^T V`` (``V`` stacks ``sqrt(w_q) v`` over the
    quadrature points), its ``i <-> j`` transpose, one product ``(mu F F^T)_q^T (w g g^T)_q``
    summed over ``q`` and the initial-stress blocks.  Linear elasticity is ``F = I``,
    ``S = 0``.

    Parameters
    ----------
    G : ndarray, shape (nq, ne, nloc, 3)
        Physical gradients of the scalar shape functions at the quadrature points, 1/m.
    dx : ndarray, shape (nq, ne)
        Quadrature weights times Jacobians, m^3.
    lam, mu : float
        Lamé parameters, Pa.
    U : ndarray, shape (ne, nloc, 3), or None
        Element nodal displacements, m.  None: linear elasticity (``F = I``, ``S = 0``),
        only the stiffness is returned.
    tangent : bool
        Whether to compute the element tangents.

    Returns
    -------
    fe : ndarray, shape (ne, nloc, 3), N, or None (linear)
        Total-Lagrangian internal force ``int P : grad(N_a) dV``, ``P = F S``.
    Ke : ndarray, shape (ne, nloc, 3, nloc, 3), N/m, or None
        Consistent (symmetric) tangent / linear stiffness.
    """
    nq, ne, nl, _ = G.shape
    eye = np.eye(3)
    fe = None if U is None else np.zeros((ne, nl, 3))
    nt = ne if tangent else 0  # tangent work arrays are empty without tangent
    V = np.empty((nt, nq, nl, 3))  # sqrt(w) F g_a
    GG = np.zeros((nt, nl, nl)) if U is None else np.empty((nt, nq, nl * nl))
    FF = np.empty((nt, nq, 9))  # mu F F^T
    Ssum = np.zeros((nt, nl, nl))
    sw = np.sqrt(dx)
    Ut = None if U is None else np.swapaxes(U, 1, 2)  # (ne, 3, nl)
    for q in range(nq):
        g = G[q]  # (ne, nl, 3)
        w = dx[q][:, None, None]
        gw = g * sw[q][:, None, None]
        gwt = np.swapaxes(gw, 1, 2)
        if Ut is None:
            if tangent:
                V[:, q] = gw
                GG += gw @ gwt
            continue
        F = eye + Ut @ g  # F_iJ = delta_iJ + sum_a U_ai g_aJ
        E = 0.5 * (np.swapaxes(F, 1, 2) @ F - eye)
        S = 2 * mu * E
        S[:, [0, 1, 2], [0, 1, 2]] += lam * np.trace(E, axis1=1, axis2=2)[:, None]
        assert fe is not None
        fe += g @ np.swapaxes(F @ (S * w), 1, 2)  # sum_J w P_iJ g_aJ
        if tangent:
            Ft = np.swapaxes(F, 1, 2)
            V[:, q] = gw @ Ft
            GG[:, q] = (gw @ gwt).reshape(ne, -1)
            FF[:, q] = (mu * (F @ Ft)).reshape(ne, 9)
            Ssum += gw @ S @ gwt
    if not tangent:
        return fe, None
    Vm = V.reshape(ne, nq, 3 * nl)
    VV = (np.swapaxes(Vm, 1, 2) @ Vm).reshape(ne, nl, 3, nl, 3)
    Ke = lam * VV
    Ke += mu * VV.transpose(0, 1, 4, 3, 2)
    if U is None:
        GG *= mu
        for i in range(3):
            Ke[:, :, i, :, i] += GG
    else:
        M = (np.swapaxes(FF, 1, 2) @ GG).reshape(ne, 3, 3, nl, nl)  # (e, i, j, a, b)
        Ke += M.transpose(0, 3, 1, 4, 2)
        for i in range(3):
            Ke[:, :, i, :, i] += Ssum
    return fe, Ke


# entries of the per-chunk quadrature arrays (nq nloc^2 per element): ~1 MB work arrays,
# measured best on this machine class (TetP2: ~330 elements, HexS2: 32 per chunk)
CHUNK_ENTRIES = 2**17


def default_chunk(nq: int, nloc: int) -> int:
    """Elements per kernel call for ``nq`` quadrature points and ``nloc`` nodes."""
    return int(np.clip(CHUNK_ENTRIES // (nq * nloc * nloc), 32, 4096))


def assemble_svk(
    pattern: BlockPattern, G: np.ndarray, dx: np.ndarray, gdofs: np.ndarray, lam: float,
    mu: float, U: np.ndarray | None, tangent: bool = True, chunk: int | None = None,
) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Chunked :func:`svk_element_arrays` + assembly.

    Parameters
    ----------
    pattern : BlockPattern
    G, dx, lam, mu, tangent : see :func:`svk_element_arrays` (all elements)
    gdofs : ndarray, shape (ne, 3 nloc), int
        Global DOF of each element DOF (for the internal force).
    U : ndarray, shape (ne, nloc, 3), or None (linear stiffness)
    chunk : int, optional
        Elements per kernel call (default :func:`default_chunk`).

    Returns
    -------
    f : ndarray, shape (3 nnodes,), N, or None (linear)
    data : ndarray, shape (pattern.nnz,), N/m, or None
        CSR data of the global tangent (``pattern.matrix(data)``).
    """
    nq, ne, nl, _ = G.shape
    jit = _compiled()
    if U is None and tangent and jit is not None:
        lin = np.zeros(pattern.nnz)
        jit.linear_elasticity(np.ascontiguousarray(G, dtype=float),
                              np.ascontiguousarray(dx, dtype=float), float(lam), float(mu),
                              pattern.ed, pattern.pair, pattern.nind, lin)
        return None, lin
    chunk = chunk or default_chunk(nq, nl)
    f = None if U is None else np.zeros(pattern.n)
    data = np.zeros(pattern.nnz) if tangent else None
    for e0 in range(0, ne, chunk):
        sl = slice(e0, min(ne, e0 + chunk))
        fe, Ke = svk_element_arrays(G[:, sl], dx[:, sl], lam, mu,
                                    None if U is None else U[sl], tangent=tangent)
        if f is not None and fe is not None:
            np.add.at(f, gdofs[sl].reshape(-1), fe.reshape(-1))
        if data is not None and Ke is not None:
            pattern.add(data, sl, Ke)
    return f, data
