"""The solid's sparsity pattern and linear stiffness, compiled with Numba.

:class:`flexure.fem._continuum._assembly.BlockPattern` builds, in array operations, what
these functions build in a few passes over the elements: the coupled node pairs (one
``argsort`` of every element's ``nloc^2`` pair keys there; a node-to-element list and a
marker array here), the CSR arrays of the scalar matrix and of its free-free block, and
the linear-elasticity stiffness summed into the CSR data (there, element matrices in
chunks and ``np.add.at``).  The arrays are the same, integer for integer; the stiffness
agrees to round-off, its sums running in another order (``tests/fem/test_solid_assembly.py``
holds the two together).  Compiled once per machine and kept in Numba's cache
(``cache=True``), as the beam network's kernels are.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["expand_pattern", "free_count", "linear_elasticity", "node_pairs"]


@njit(cache=True, nogil=True)
def node_pairs(ed: np.ndarray, nnodes: int, pair: np.ndarray, nind: np.ndarray,
               buf: np.ndarray) -> int:  # pragma: no cover - compiled
    """Coupled node pairs of a mesh, and each element's pairs.

    Returns only a count and fills arrays the caller allocated: a compiled function
    that returns arrays calls back into Python to build them, where a pending Ctrl-C
    would be raised inside Numba (a SystemError instead of a KeyboardInterrupt).

    Parameters
    ----------
    ed : (ne, nloc) int
        Global node of each local node of each element.
    nnodes : int
    pair : (ne, nloc, nloc) int, written
        ``pair[e, a, b]``: the position in ``cols`` of the pair ``(ed[e, a], ed[e, b])``.
    nind : (nnodes + 1,) int64, written
        Row pointer of the pairs: row ``r``'s neighbours are ``cols[nind[r]:nind[r + 1]]``.
    buf : (ne nloc^2,) int64, written
        ``cols = buf[:npairs]``: the neighbour nodes, increasing within a row.

    Returns
    -------
    npairs : int
    """
    ne, nl = ed.shape
    eptr = np.zeros(nnodes + 1, np.int64)
    for e in range(ne):
        for a in range(nl):
            eptr[ed[e, a] + 1] += 1
    for r in range(nnodes):
        eptr[r + 1] += eptr[r]
    slot = np.empty(eptr[nnodes], np.int64)  # e * nloc + a of each node's elements
    fill = eptr[:-1].copy()
    for e in range(ne):
        for a in range(nl):
            r = ed[e, a]
            slot[fill[r]] = e * nl + a
            fill[r] += 1
    # one pass: each row's neighbours, unique (a marker), sorted, appended to ``buf`` (as
    # long as every element-node pair: an upper bound of the pairs)
    mark = np.full(nnodes, -1, np.int64)
    nind[0] = 0
    where = np.empty(nnodes, np.int64)  # position of a neighbour in the current row
    p = 0
    for r in range(nnodes):
        for t in range(eptr[r], eptr[r + 1]):
            e = slot[t] // nl
            for b in range(nl):
                s = ed[e, b]
                if mark[s] != r:
                    mark[s] = r
                    buf[p] = s
                    p += 1
        nind[r + 1] = p
        row = buf[nind[r]:p]
        row.sort()
        for k in range(row.size):
            where[row[k]] = nind[r] + k
        for t in range(eptr[r], eptr[r + 1]):
            e = slot[t] // nl
            a = slot[t] - e * nl
            for b in range(nl):
                pair[e, a, b] = where[ed[e, b]]
    return p


@njit(cache=True, nogil=True)
def free_count(nind: np.ndarray, cols: np.ndarray, free: np.ndarray
               ) -> int:  # pragma: no cover - compiled
    """Entries of the free-free block: 9 per pair of free nodes."""
    c = 0
    for r in range(nind.size - 1):
        if free[r]:
            for k in range(nind[r], nind[r + 1]):
                if free[cols[k]]:
                    c += 9
    return c


@njit(cache=True, nogil=True)
def expand_pattern(
    nind: np.ndarray, cols: np.ndarray, free: np.ndarray, newnode: np.ndarray,
    indptr: np.ndarray, indices: np.ndarray, ff_indptr: np.ndarray, ff_indices: np.ndarray,
    ff_take: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """CSR arrays of the scalar matrix of 3 x 3 node blocks and of its free-free block.

    Parameters
    ----------
    nind, cols : see :func:`node_pairs`
    free : (nnodes,) bool
        Nodes whose three DOFs are unknowns.
    newnode : (nnodes,) int
        Rank of each free node among the free nodes.
    indptr : (3 nnodes + 1,) int, written
    indices : (9 npairs,) int, written
        The scalar matrix: row ``3 r + i`` holds, for each neighbour ``c`` of ``r`` in
        order, the columns ``3 c + j``; so entry ``(r, k-th pair, i, j)`` sits at
        ``9 nind[r] + 3 m i + 3 k + j`` with ``m`` the row's pairs.
    ff_indptr : (3 nfree + 1,) int, written
    ff_indices : (nff,) int, written
    ff_take : (nff,) int, written
        The free-free block's CSR arrays and the position of each of its entries in the
        scalar matrix's data.
    """
    nn = nind.size - 1
    q = 0
    row = 0
    ff_indptr[0] = 0
    for r in range(nn):
        m = nind[r + 1] - nind[r]
        base = 9 * nind[r]
        for i in range(3):
            start = base + 3 * m * i
            indptr[3 * r + i] = start
            for k in range(m):
                c = cols[nind[r] + k]
                for j in range(3):
                    indices[start + 3 * k + j] = 3 * c + j
            if free[r]:
                for k in range(m):
                    c = cols[nind[r] + k]
                    if free[c]:
                        for j in range(3):
                            ff_take[q] = start + 3 * k + j
                            ff_indices[q] = 3 * newnode[c] + j
                            q += 1
                row += 1
                ff_indptr[row] = q
    indptr[3 * nn] = 9 * nind[nn]


@njit(cache=True, nogil=True)
def linear_elasticity(
    G: np.ndarray, dx: np.ndarray, lam: float, mu: float, ed: np.ndarray,
    pair: np.ndarray, nind: np.ndarray, data: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Sum the linear-elasticity element stiffnesses into the scalar CSR data.

    ``K_aibj = sum_q w_q [lam g_ai g_bj + mu g_aj g_bi + mu delta_ij g_a . g_b]`` (the
    linear case of :func:`._assembly.svk_element_arrays`), computed for ``b >= a`` and
    written to both blocks ``(a, b)`` and ``(b, a)`` (``K_bjai = K_aibj``).

    Parameters
    ----------
    G : (nq, ne, nloc, 3) float, 1/m
        Physical shape-function gradients at the quadrature points.
    dx : (nq, ne) float, m^3
        Quadrature weights times Jacobians.
    lam, mu : float, Pa
        Lamé parameters.
    ed, pair, nind : see :func:`node_pairs`
    data : (9 npairs,) float, N/m, added to
        The scalar matrix's CSR data (layout of :func:`expand_pattern`).
    """
    nq, ne, nl, _ = G.shape
    gw = np.empty((nl, nq, 3))  # sqrt(w_q) g_a at the quadrature points
    for e in range(ne):
        for q in range(nq):
            s = np.sqrt(dx[q, e])
            for a in range(nl):
                for i in range(3):
                    gw[a, q, i] = G[q, e, a, i] * s
        for a in range(nl):
            ra = ed[e, a]
            sta = 3 * (nind[ra + 1] - nind[ra])
            for b in range(a, nl):
                # c_ij = sum_q g_ai g_bj: K_aibj = lam c_ij + mu c_ji + mu (c_00 + c_11 + c_22) d_ij
                c00 = c01 = c02 = c10 = c11 = c12 = c20 = c21 = c22 = 0.0
                for q in range(nq):
                    x0, x1, x2 = gw[a, q, 0], gw[a, q, 1], gw[a, q, 2]
                    y0, y1, y2 = gw[b, q, 0], gw[b, q, 1], gw[b, q, 2]
                    c00 += x0 * y0
                    c01 += x0 * y1
                    c02 += x0 * y2
                    c10 += x1 * y0
                    c11 += x1 * y1
                    c12 += x1 * y2
                    c20 += x2 * y0
                    c21 += x2 * y1
                    c22 += x2 * y2
                d = mu * (c00 + c11 + c22)
                k00 = (lam + mu) * c00 + d
                k11 = (lam + mu) * c11 + d
                k22 = (lam + mu) * c22 + d
                k01 = lam * c01 + mu * c10
                k10 = lam * c10 + mu * c01
                k02 = lam * c02 + mu * c20
                k20 = lam * c20 + mu * c02
                k12 = lam * c12 + mu * c21
                k21 = lam * c21 + mu * c12
                pab = pair[e, a, b]
                _add_block(data, 9 * nind[ra] + 3 * (pab - nind[ra]), sta,
                           k00, k01, k02, k10, k11, k12, k20, k21, k22)
                if b != a:  # block (b, a): K_bjai = K_aibj, the transpose
                    rb = ed[e, b]
                    pba = pair[e, b, a]
                    _add_block(data, 9 * nind[rb] + 3 * (pba - nind[rb]),
                               3 * (nind[rb + 1] - nind[rb]),
                               k00, k10, k20, k01, k11, k21, k02, k12, k22)


@njit(cache=True, nogil=True, inline="always")
def _add_block(data: np.ndarray, s0: int, stride: int, k00: float, k01: float, k02: float,
               k10: float, k11: float, k12: float, k20: float, k21: float, k22: float
               ) -> None:  # pragma: no cover - compiled
    """Add a 3 x 3 block whose row ``i`` starts at ``s0 + i stride`` in the CSR data."""
    data[s0] += k00
    data[s0 + 1] += k01
    data[s0 + 2] += k02
    data[s0 + stride] += k10
    data[s0 + stride + 1] += k11
    data[s0 + stride + 2] += k12
    data[s0 + 2 * stride] += k20
    data[s0 + 2 * stride + 1] += k21
    data[s0 + 2 * stride + 2] += k22
