r"""Vectorised assembly of vector-valued (3 DOF per node) element matrices.

The global sparsity pattern is built once per mesh at the *node* level (one entry per
coupled node pair, ``np.unique`` of ``nelems * nloc**2`` keys) and expanded to 3 x 3
blocks analytically, so the CSR arrays (sorted, no duplicates) and a map ``perm`` from
every element-matrix entry to its slot in the CSR ``data`` array are known in advance.
Every later assembly (linear stiffness, each Newton tangent) is a single
``np.bincount(perm, weights=Ke, minlength=nnz)``.  Dirichlet condensation (all three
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
        CSR arrays of the full (3 nnodes)^2 matrix, sorted column indices.
    perm : ndarray, shape (ne * (3 nloc)^2,), intp
        Slot in ``data`` of entry ``(e, a, i, b, j)`` (C order) of the element matrices.
    """

    def __init__(self, edofs: np.ndarray, nnodes: int, free_nodes: np.ndarray) -> None:
        ed = np.ascontiguousarray(edofs.T, dtype=np.int64)  # (ne, nloc)
        ne, nl = ed.shape
        N = int(nnodes)
        self.n = 3 * N
        key = (ed[:, :, None] * N + ed[:, None, :]).ravel()
        uk, inv = np.unique(key, return_inverse=True)
        r = uk // N
        c = uk - r * N
        nind = np.zeros(N + 1, dtype=np.int64)
        np.cumsum(np.bincount(r, minlength=N), out=nind[1:])
        m = np.diff(nind)  # node pairs per node row
        kk = np.arange(uk.size, dtype=np.int64)
        base = 9 * nind[r] + 3 * (kk - nind[r])  # slot of (k, i=0, j=0)
        stride = 3 * m[r]  # slot offset per dof-row i
        indptr = np.empty(3 * N + 1, dtype=np.int64)
        indptr[:-1] = (9 * nind[:-1, None] + 3 * m[:, None] * np.arange(3)).ravel()
        indptr[-1] = 9 * nind[-1]
        self.nnz = int(indptr[-1])
        ij = np.arange(3)
        slots = (base[:, None, None] + ij[None, :, None] * stride[:, None, None]
                 + ij[None, None, :])  # (npairs, i, j)
        indices = np.empty(self.nnz, dtype=np.int64)
        indices[slots.ravel()] = np.broadcast_to(3 * c[:, None, None] + ij[None, None, :],
                                                 slots.shape).ravel()
        idx_t = np.int32 if self.nnz < 2**31 - 1 and self.n < 2**31 - 1 else np.int64
        self.indptr = indptr.astype(idx_t)
        self.indices = indices.astype(idx_t)
        inv = inv.reshape(ne, nl, nl)
        bk = base[inv]  # (ne, a, b)
        sk = stride[inv]
        self.perm = (bk[:, :, None, :, None] + ij[None, None, :, None, None] * sk[:, :, None, :, None]
                     + ij[None, None, None, None, :]).ravel()
        # ---- free-free sub-pattern (condensed Dirichlet DOFs) ---------------------------
        free = np.zeros(N, dtype=bool)
        free[np.asarray(free_nodes, dtype=np.int64)] = True
        newid = np.full(N, -1, dtype=np.int64)
        newid[free] = np.arange(int(free.sum()))
        ff = np.flatnonzero(free[r] & free[c])
        rf, cf = newid[r[ff]], newid[c[ff]]
        Nf = int(free.sum())
        self.nf = 3 * Nf
        find = np.zeros(Nf + 1, dtype=np.int64)
        np.cumsum(np.bincount(rf, minlength=Nf), out=find[1:])
        mf = np.diff(find)
        kf = np.arange(ff.size, dtype=np.int64)
        nbase = 9 * find[rf] + 3 * (kf - find[rf])
        nstride = 3 * mf[rf]
        fptr = np.empty(3 * Nf + 1, dtype=np.int64)
        fptr[:-1] = (9 * find[:-1, None] + 3 * mf[:, None] * np.arange(3)).ravel()
        fptr[-1] = 9 * find[-1]
        nnz_f = int(fptr[-1])
        nslots = (nbase[:, None, None] + ij[None, :, None] * nstride[:, None, None]
                  + ij[None, None, :]).ravel()
        oslots = (base[ff, None, None] + ij[None, :, None] * stride[ff, None, None]
                  + ij[None, None, :]).ravel()
        self.ff_take = np.empty(nnz_f, dtype=np.int64)
        self.ff_take[nslots] = oslots
        fidx = np.empty(nnz_f, dtype=np.int64)
        fidx[nslots] = np.broadcast_to(3 * cf[:, None, None] + ij[None, None, :],
                                       (ff.size, 3, 3)).ravel()
        self.ff_indptr = fptr.astype(idx_t)
        self.ff_indices = fidx.astype(idx_t)

    def assemble(self, Ke: np.ndarray) -> sp.csr_matrix:
        """Global CSR matrix from element matrices ``Ke`` of shape (ne, nloc, 3, nloc, 3)."""
        data = np.bincount(self.perm, weights=Ke.ravel(), minlength=self.nnz)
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
