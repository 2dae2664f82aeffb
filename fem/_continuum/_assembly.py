r"""Vectorised assembly of vector-valued (3 DOF per node) element matrices.

The global sparsity pattern is built once per mesh at the *node* level (one entry per
coupled node pair, one ``argsort`` of the ``nelems * nloc**2`` pair keys) and expanded to
3 x 3 blocks analytically, so the CSR arrays (sorted, no duplicates) and the CSR slot of
every node-pair block are known in advance.  Every later assembly (linear stiffness, each
Newton tangent) is one sparse product ``S @ Ke`` (summing the element blocks of each node
pair) and one scatter into the CSR ``data`` array.  Dirichlet condensation (all three
DOFs of a node fixed or free together) is a precomputed gather of the free–free slots.

Element matrices of elasticity are written as ``sum_q w_q B_q^T D B_q`` (Voigt form of
the Green–Lagrange strain variation, engineering shear strains, ``D`` the isotropic /
Saint Venant–Kirchhoff elasticity matrix) plus, for the geometrically nonlinear case, the
initial-stress term ``delta_ij g_a . S g_b``; the quadrature points are folded into the
contraction so each element matrix is one batched matrix product.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["BlockPattern", "elasticity_matrix", "svk_element_arrays"]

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
    ij = np.arange(3)
    k = np.arange(rows.size, dtype=np.int64)
    base = 9 * nind[rows] + 3 * (k - nind[rows])
    stride = 3 * m[rows]
    slots = base[:, None, None] + ij[None, :, None] * stride[:, None, None] + ij[None, None, :]
    indptr = np.empty(3 * nrow + 1, dtype=np.int64)
    indptr[:-1] = (9 * nind[:-1, None] + 3 * m[:, None] * ij).ravel()
    indptr[-1] = 9 * nind[-1]
    indices = np.empty(int(indptr[-1]), dtype=np.int64)
    indices[slots] = 3 * cols[:, None, None] + ij[None, None, :]
    return indptr, indices, slots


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

    Notes
    -----
    Assembly sums the element blocks of each node pair with one sparse matrix product
    ``S @ Ke`` (``S`` the 0/1 matrix from element block to node pair, built from one
    ``argsort`` of the pair keys) and scatters the 3 x 3 sums into their CSR slots.
    """

    def __init__(self, edofs: np.ndarray, nnodes: int, free_nodes: np.ndarray) -> None:
        ed = np.ascontiguousarray(edofs.T, dtype=np.int64)  # (ne, nloc)
        ne, nl = ed.shape
        N = int(nnodes)
        self.n = 3 * N
        self.shape_e = (ne, nl)
        key = (ed[:, :, None] * N + ed[:, None, :]).ravel()
        order = np.argsort(key)
        ks = key[order]
        first = np.empty(ks.size, dtype=bool)
        first[0] = True
        np.not_equal(ks[1:], ks[:-1], out=first[1:])
        starts = np.flatnonzero(first)
        uk = ks[starts]
        npairs = uk.size
        idx_t = np.int32 if 9 * npairs < 2**31 - 1 and key.size < 2**31 - 1 else np.int64
        # S[k, (e, a, b)] = 1 if element block (e, a, b) belongs to node pair k
        self._S = sp.csr_matrix(
            (np.ones(key.size), order.astype(idx_t), np.append(starts, key.size).astype(idx_t)),
            shape=(npairs, key.size))
        r = uk // N
        c = uk - r * N
        nind = np.searchsorted(r, np.arange(N + 1))
        indptr, indices, slots = _block_csr(nind, np.diff(nind), r, c)
        self.nnz = int(indptr[-1])
        self.indptr = indptr.astype(idx_t)
        self.indices = indices.astype(idx_t)
        self._slots = slots.reshape(-1).astype(idx_t)
        # ---- free-free sub-pattern (condensed Dirichlet DOFs) ---------------------------
        free = np.zeros(N, dtype=bool)
        free[np.asarray(free_nodes, dtype=np.int64)] = True
        Nf = int(free.sum())
        newid = np.cumsum(free) - 1
        ff = np.flatnonzero(free[r] & free[c])
        rf = newid[r[ff]]
        find = np.searchsorted(rf, np.arange(Nf + 1))
        fptr, fidx, fslots = _block_csr(find, np.diff(find), rf, newid[c[ff]])
        self.nf = 3 * Nf
        take = np.empty(int(fptr[-1]), dtype=idx_t)
        take[fslots.reshape(-1)] = slots[ff].reshape(-1)
        self.ff_take = take
        self.ff_indptr = fptr.astype(idx_t)
        self.ff_indices = fidx.astype(idx_t)

    def assemble(self, Ke: np.ndarray) -> sp.csr_matrix:
        """Global CSR matrix from element matrices ``Ke`` of shape (ne, nloc, 3, nloc, 3)."""
        ne, nl = self.shape_e
        blocks = np.ascontiguousarray(Ke.transpose(0, 1, 3, 2, 4)).reshape(ne * nl * nl, 9)
        sums = self._S @ blocks  # (npairs, 9)
        data = np.empty(self.nnz)
        data[self._slots] = sums.reshape(-1)
        return self.matrix(data)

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
    """Element internal forces and tangents of (geometrically nonlinear) elasticity.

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
    D = elasticity_matrix(lam, mu)
    eye = np.eye(3)
    fe = None if U is None else np.zeros((ne, nl, 3))
    B = np.empty((ne, nq, 6, nl, 3)) if tangent else None
    Ssum = np.zeros((ne, nl, nl)) if (tangent and U is not None) else None
    for q in range(nq):
        g = G[q]  # (ne, nl, 3)
        w = dx[q]  # (ne,)
        if U is None:
            F = np.broadcast_to(eye, (ne, 3, 3))
        else:
            F = eye + np.einsum("eai,eaJ->eiJ", U, g)
            E = 0.5 * (np.einsum("ekI,ekJ->eIJ", F, F) - eye)
            S = 2 * mu * E
            S[:, [0, 1, 2], [0, 1, 2]] += lam * np.trace(E, axis1=1, axis2=2)[:, None]
            P = F @ S
            assert fe is not None
            fe += np.einsum("eiJ,eaJ->eai", P * w[:, None, None], g)
            if Ssum is not None:
                gS = g @ (S * w[:, None, None])  # (ne, nl, 3)
                Ssum += gS @ np.swapaxes(g, 1, 2)
        if B is not None:
            # dE_IJ / du_ai = sym(F_iI g_aJ); engineering shear rows 2 sym(...)
            FI = F[:, None, :, _VI]  # (ne, 1, i, 6) -> F_iI
            FJ = F[:, None, :, _VJ]
            gI = g[:, :, None, _VI]  # (ne, a, 1, 6) -> g_aI
            gJ = g[:, :, None, _VJ]
            Bq = FI * gJ + FJ * gI  # (ne, a, i, 6)
            Bq[..., :3] *= 0.5
            B[:, q] = np.moveaxis(Bq, 3, 1) * np.sqrt(w)[:, None, None, None]
    Ke = None
    if B is not None:
        Bm = B.reshape(ne, nq * 6, 3 * nl)
        DB = np.einsum("mn,eqnx->eqmx", D, B.reshape(ne, nq, 6, 3 * nl)).reshape(ne, nq * 6, -1)
        Ke = np.matmul(np.swapaxes(Bm, 1, 2), DB).reshape(ne, nl, 3, nl, 3)
        if Ssum is not None:
            for i in range(3):
                Ke[:, :, i, :, i] += Ssum
    return fe, Ke
