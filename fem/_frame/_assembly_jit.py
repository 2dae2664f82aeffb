"""The rigid-link reduction and assembly of one residual and tangent, compiled with Numba.

:meth:`flexure.fem._frame._assembly.System.internal` does, in array operations, what
:func:`reduce_assemble` does here in one pass: the element end forces summed onto the nodes,
the slaves' forces moved onto their masters (``T^T f``), the element tangents at slave ends
transformed (``T^T K T``, ``T = [[I, -S(a)], [0, I]]``), the slaves' offset terms
``a f^T - (a . f) I`` added to their masters' rotational blocks, and all of it summed into the
CSC data of the reduced matrix.  The sums run in the same order as NumPy's ``bincount`` and
``add.at`` (``tests/fem/test_assembly_jit.py`` holds the two together).  Compiled once per
machine and kept in Numba's cache (``cache=True``), as the element kernel is.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["csc_matvec", "reduce_assemble"]


@njit(cache=True, nogil=True, error_model="numpy")
def reduce_assemble(
    f: np.ndarray,
    k: np.ndarray,
    elements: np.ndarray,
    indep: np.ndarray,
    slaves: np.ndarray,
    slave_dofs: np.ndarray,
    offsets: np.ndarray,
    dead: np.ndarray,
    slave_elems: np.ndarray,
    slave_pos: np.ndarray,
    master_ind: np.ndarray,
    elem_pos: np.ndarray,
    diag_pos: np.ndarray,
    nnz: int,
    n_nodes: int,
    tangent: bool,
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """Reduced internal forces and tangent data from element forces and tangents.

    Parameters
    ----------
    f : (m, 12) float, N and N m
        Element end forces in global axes.
    k : (m, 12, 12) float
        Element tangents in global axes; transformed in place at slave ends.  Unused
        (any shape) when ``tangent`` is False.
    elements : (m, 2) int
    indep : (n_i,) int
        Independent nodes.
    slaves : (s,) int
    slave_dofs : (6 s,) int
        Reduced DOFs of each slave's master.
    offsets : (s, 3) float, m
        Current master-to-slave offsets.
    dead : (s, 3) float, N
        The dead loads on the slaves at the current load factor.
    slave_elems : (m_s,) int
        Elements with a slave end.
    slave_pos : (n,) int
        Position of each node in ``slaves``, -1 for independent nodes.
    master_ind : (s,) int
        Reduced node index of each slave's master.
    elem_pos, diag_pos : (m, 144), (n_i, 36) int
        Positions of the element and nodal blocks' entries in the CSC data.
    nnz, n_nodes : int
    tangent : bool

    Returns
    -------
    fi : (6 n_i,) float
        Reduced internal forces.
    data : (nnz,) float
        CSC data of the reduced tangent (empty without ``tangent``).
    """
    m = f.shape[0]
    fn = np.zeros((n_nodes, 6))
    for e in range(m):
        for j in range(2):
            nd = elements[e, j]
            for c in range(6):
                fn[nd, c] += f[e, 6 * j + c]
    ni = indep.shape[0]
    fi = np.empty(6 * ni)
    for q in range(ni):
        for c in range(6):
            fi[6 * q + c] = fn[indep[q], c]
    ns = slaves.shape[0]
    if ns:
        moved = np.zeros(6 * ni)
        add = np.empty(6)
        for q in range(ns):
            s = slaves[q]
            fx, fy, fz = fn[s, 0], fn[s, 1], fn[s, 2]
            ax, ay, az = offsets[q, 0], offsets[q, 1], offsets[q, 2]
            add[0], add[1], add[2] = fx, fy, fz
            add[3] = fn[s, 3] + (ay * fz - az * fy)
            add[4] = fn[s, 4] + (az * fx - ax * fz)
            add[5] = fn[s, 5] + (ax * fy - ay * fx)
            for c in range(6):
                moved[slave_dofs[6 * q + c]] += add[c]
        for i in range(6 * ni):
            fi[i] += moved[i]
    if not tangent:
        return fi, np.zeros(0)

    nsk = np.zeros((2, 3, 3))  # -S(a) of both ends
    tmp = np.empty((3, 12))
    for q in range(slave_elems.shape[0]):
        e = slave_elems[q]
        for j in range(2):
            p = slave_pos[elements[e, j]]
            a0 = offsets[p, 0] if p >= 0 else 0.0
            a1 = offsets[p, 1] if p >= 0 else 0.0
            a2 = offsets[p, 2] if p >= 0 else 0.0
            nsk[j, 0, 0], nsk[j, 0, 1], nsk[j, 0, 2] = -0.0, a2, -a1
            nsk[j, 1, 0], nsk[j, 1, 1], nsk[j, 1, 2] = -a2, -0.0, a0
            nsk[j, 2, 0], nsk[j, 2, 1], nsk[j, 2, 2] = a1, -a0, -0.0
        for j in range(2):  # rows r0:r0+3 += N^T K[t0:t0+3]
            t0, r0 = 6 * j, 6 * j + 3
            for i in range(3):
                for c in range(12):
                    acc = 0.0
                    for lq in range(3):
                        acc += nsk[j, lq, i] * k[e, t0 + lq, c]
                    tmp[i, c] = acc
            for i in range(3):
                for c in range(12):
                    k[e, r0 + i, c] += tmp[i, c]
        for j in range(2):  # columns r0:r0+3 += K[:, t0:t0+3] N
            t0, r0 = 6 * j, 6 * j + 3
            for c in range(12):
                for i in range(3):
                    acc = 0.0
                    for lq in range(3):
                        acc += k[e, c, t0 + lq] * nsk[j, lq, i]
                    tmp[i, c] = acc
            for c in range(12):
                for i in range(3):
                    k[e, c, r0 + i] += tmp[i, c]

    data = np.zeros(nnz)
    for e in range(m):
        for r in range(12):
            for c in range(12):
                data[elem_pos[e, 12 * r + c]] += k[e, r, c]
    if ns:
        diag = np.zeros((ni, 3, 3))
        for q in range(ns):
            s = slaves[q]
            f0 = fn[s, 0] - dead[q, 0]
            f1 = fn[s, 1] - dead[q, 1]
            f2 = fn[s, 2] - dead[q, 2]
            a0, a1, a2 = offsets[q, 0], offsets[q, 1], offsets[q, 2]
            dot = a0 * f0 + a1 * f1 + a2 * f2
            mi = master_ind[q]
            diag[mi, 0, 0] += a0 * f0 - dot
            diag[mi, 0, 1] += a0 * f1
            diag[mi, 0, 2] += a0 * f2
            diag[mi, 1, 0] += a1 * f0
            diag[mi, 1, 1] += a1 * f1 - dot
            diag[mi, 1, 2] += a1 * f2
            diag[mi, 2, 0] += a2 * f0
            diag[mi, 2, 1] += a2 * f1
            diag[mi, 2, 2] += a2 * f2 - dot
        for q in range(ni):  # only the rotational 3x3 block of each 6x6 is non-zero
            for i in range(3):
                for c in range(3):
                    data[diag_pos[q, 6 * (3 + i) + 3 + c]] += diag[q, i, c]
    return fi, data


@njit(cache=True, nogil=True, error_model="numpy")
def csc_matvec(data: np.ndarray, sel: np.ndarray, indices: np.ndarray, indptr: np.ndarray,
               x: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """``A @ x`` for a CSC matrix whose entries are picked from a larger matrix's data.

    Parameters
    ----------
    data : (nnz,) float
        CSC data of the larger matrix.
    sel : (q,) int
        Position in ``data`` of each entry of ``A`` (in ``A``'s CSC order).
    indices : (q,) int
        Row of each entry.
    indptr : (n_cols + 1,) int
    x : (n_cols, k) float

    Returns
    -------
    (n_cols, k) float
        ``A`` is square (a free-free block, or the whole matrix).
    """
    ncol, k = x.shape
    y = np.zeros((ncol, k))
    for j in range(ncol):
        for p in range(indptr[j], indptr[j + 1]):
            a = data[sel[p]]
            i = indices[p]
            for c in range(k):
                y[i, c] += a * x[j, c]
    return y
