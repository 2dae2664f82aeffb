"""Banded LU with partial pivoting and its solve, compiled with Numba.

LAPACK's unblocked ``dgbtf2`` and ``dgbtrs`` (Anderson et al., *LAPACK Users' Guide*, 3rd ed.,
SIAM 1999, §2.4.2 and §5.3.3; the band storage and the row interchanges as there), written
as plain loops.  A beam network's reduced matrix has a half bandwidth of ~10-20 after reverse
Cuthill-McKee: there LAPACK spends most of its time in one BLAS call per column and
operation, and these loops run several times faster (``bench/bench_banded.py``).
:class:`flexure.fem._frame._assembly.FreeSolver` uses them where Numba imports and keeps
SciPy's ``dgbtrf``/``dgbtrs`` otherwise; ``tests/fem/test_banded_jit.py`` holds the two
together.

Storage: LAPACK's band layout for ``kl`` sub- and ``ku`` super-diagonals with room for the
fill-in, ``ldab = 2 kl + ku + 1`` rows, ``A[i, j]`` at ``ab[kl + ku + i - j, j]``; here held
as its transpose ``abt`` of shape ``(n, ldab)`` (C order: the same bytes as LAPACK's
Fortran-ordered ``ab``), so ``A[i, j]`` is ``abt[j, kl + ku + i - j]``.
"""

from __future__ import annotations

import numpy as np
from numba import njit, uint64

__all__ = ["band_factor", "gbtrf", "gbtrs"]


@njit(cache=True, nogil=True, error_model="numpy")
def gbtrf(abt: np.ndarray, kl: int, ku: int, piv: np.ndarray) -> int:  # pragma: no cover
    """LU factorisation of a band matrix in place (``dgbtf2``).

    Parameters
    ----------
    abt : (n, 2 kl + ku + 1) float
        The matrix in transposed band storage (module docstring); overwritten by ``U``
        (rows ``0 .. kl + ku``) and the multipliers of ``L`` (below).
    kl, ku : int
        Sub- and super-diagonals.
    piv : (n,) int
        Output: row ``j`` was interchanged with row ``piv[j]`` (0-based).

    Returns
    -------
    int
        0, or ``j + 1`` for the first zero pivot ``U[j, j]`` (the factorisation is then
        completed, as LAPACK's ``info``).
    """
    n, ld = abt.shape
    f = abt.reshape(n * ld)  # flat: A[i, j] at f[j * ld + kv + i - j]
    kv = ku + kl
    info = 0
    for j in range(ku + 1, min(kv, n)):  # the fill-in above the original band
        for i in range(kv - j, kl):
            abt[j, i] = 0.0
    ju = 0
    xm = np.empty(kl + 1)  # the multipliers of the current column
    # Flat indices as unsigned integers: Numba then emits no negative-index wraparound,
    # and LLVM vectorises the inner loops.
    for j in range(n):
        if j + kv < n:
            for i in range(kl):
                abt[j + kv, i] = 0.0
        km = min(kl, n - 1 - j)
        cj = j * ld + kv  # A[j, j]
        jp = 0
        big = abs(f[uint64(cj)])
        for i in range(1, km + 1):
            v = abs(f[uint64(cj + i)])
            if v > big:
                big, jp = v, i
        piv[j] = j + jp
        if f[uint64(cj + jp)] != 0.0:
            ju = max(ju, min(j + ku + jp, n - 1))
            if jp != 0:  # swap rows j and j + jp in columns j .. ju
                for c in range(j, ju + 1):
                    a = abt[c, kv + j - c]
                    abt[c, kv + j - c] = abt[c, kv + j + jp - c]
                    abt[c, kv + j + jp - c] = a
            if km > 0:
                r = 1.0 / f[uint64(cj)]
                for i in range(1, km + 1):
                    v = f[uint64(cj + i)] * r
                    f[uint64(cj + i)] = v
                    xm[uint64(i)] = v
                for c in range(j + 1, ju + 1):
                    base = c * ld + kv + j - c  # A[j, c]
                    y = f[uint64(base)]
                    if y != 0.0:
                        for i in range(1, km + 1):
                            f[uint64(base + i)] -= xm[uint64(i)] * y
        elif info == 0:
            info = j + 1
    return info


@njit(cache=True, nogil=True, error_model="numpy")
def gbtrs(abt: np.ndarray, kl: int, ku: int, piv: np.ndarray,
          bt: np.ndarray) -> None:  # pragma: no cover - compiled
    """Solve ``A x = b`` in place with the factors of :func:`gbtrf` (``dgbtrs``, no transpose).

    Parameters
    ----------
    abt : (n, 2 kl + ku + 1) float
        The factors.
    kl, ku : int
    piv : (n,) int
    bt : (k, n) float
        The right-hand sides, one per row; overwritten by the solutions.
    """
    nrhs, n = bt.shape
    ld = abt.shape[1]
    f = abt.reshape(n * ld)
    kv = ku + kl
    for c in range(nrhs):
        b = bt[c]
        for j in range(n - 1):  # L: the interchanges and the multipliers
            lm = min(kl, n - 1 - j)
            p = piv[j]
            if p != j:
                a = b[p]
                b[p] = b[j]
                b[j] = a
            t = b[uint64(j)]
            if t != 0.0:
                cj = j * ld + kv
                for i in range(1, lm + 1):
                    b[uint64(j + i)] -= f[uint64(cj + i)] * t
        for j in range(n - 1, -1, -1):  # U, kl + ku super-diagonals
            if b[uint64(j)] != 0.0:
                b[uint64(j)] /= f[uint64(j * ld + kv)]
                t = b[uint64(j)]
                cu = j * ld + kv - j  # U[i, j] at f[cu + i]
                for i in range(max(0, j - kv), j):
                    b[uint64(i)] -= f[uint64(cu + i)] * t


@njit(cache=True, nogil=True, error_model="numpy")
def band_factor(data: np.ndarray, keep: np.ndarray, ab_flat: np.ndarray, n: int, bw: int,
                piv: np.ndarray) -> tuple[np.ndarray, int, float]:  # pragma: no cover
    """Gather a matrix from its CSC data into band storage and factorise it (:func:`gbtrf`).

    Parameters
    ----------
    data : (nnz,) float
        CSC data of the whole matrix.
    keep : (q,) int
        Positions in ``data`` of the entries of the (permuted) band matrix.
    ab_flat : (q,) int
        Their flat positions in the ``(n, 3 bw + 1)`` transposed band storage.
    n, bw : int
        Order and half bandwidth (``kl = ku = bw``).
    piv : (n,) int
        Output: the row interchanges.

    Returns
    -------
    abt : (n, 3 bw + 1) float
        The factors.
    info : int
        As :func:`gbtrf`'s.
    min_ratio : float
        ``min |U[j, j]| / |A[j, j]|`` (NaN if a pivot is not finite): ~eps for a
        singular matrix, O(1) otherwise.
    """
    ld = 3 * bw + 1
    abt = np.zeros((n, ld))
    flat = abt.reshape(n * ld)
    for q in range(keep.shape[0]):
        flat[ab_flat[q]] = data[keep[q]]
    diag = np.empty(n)
    for j in range(n):
        diag[j] = abs(abt[j, 2 * bw])
    info = gbtrf(abt, bw, bw, piv)
    tiny = np.finfo(np.float64).tiny
    worst = np.inf
    for j in range(n):
        u = abs(abt[j, 2 * bw])
        if not np.isfinite(u):
            return abt, info, np.nan
        r = u / max(diag[j], tiny)
        if r < worst:
            worst = r
    return abt, info, worst
