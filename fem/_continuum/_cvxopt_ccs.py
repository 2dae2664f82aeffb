"""A cvxopt sparse matrix from compressed-column arrays, in O(nnz).

cvxopt has no Python constructor from CCS arrays: ``cvxopt.spmatrix(V, I, J)`` takes
triplets, and for every triplet scans its whole column for a duplicate
(``triplet2dccs`` in cvxopt's ``src/C/sparse.c``), so it costs the sum of the squared
column counts, a sizeable share of CHOLMOD's own factorisation on the solid's matrices
(``bench/bench_solid_floor.py``; figures in ``bench/RESULTS.md``).

cvxopt's C API (the ``base._C_API`` capsule, ``cvxopt.h``: ``SpMatrix_New`` allocates a
matrix of given size and number of entries) and the documented layout of its matrix
(``spmatrix {PyObject_HEAD; ccs *obj}``, ``ccs {values, colptr, rowind, nrows, ncols,
id}``) let :func:`ccs_matrix` allocate the matrix and copy the three arrays in.  The
layout is checked once per process: a small matrix built this way must equal the one
the triplet constructor builds, else (another cvxopt, another interpreter) every call
falls back to the triplet constructor.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache
from typing import Any

import numpy as np

__all__ = ["ccs_matrix"]

_DOUBLE = 1  # cvxopt's type id of 'd' matrices (cvxopt.h)


class _CCS(ctypes.Structure):
    _fields_ = [("values", ctypes.c_void_p), ("colptr", ctypes.c_void_p),
                ("rowind", ctypes.c_void_p), ("nrows", ctypes.c_ssize_t),
                ("ncols", ctypes.c_ssize_t), ("id", ctypes.c_int)]


def _triplets(n: int, colptr: np.ndarray, rowind: np.ndarray, values: np.ndarray) -> Any:
    import cvxopt

    cols = np.repeat(np.arange(n, dtype=np.int64), np.diff(colptr))
    return cvxopt.spmatrix(cvxopt.matrix(np.asarray(values, dtype=float)),
                           cvxopt.matrix(np.asarray(rowind, dtype=np.int64)),
                           cvxopt.matrix(cols), size=(n, n))


def _direct(n: int, colptr: np.ndarray, rowind: np.ndarray, values: np.ndarray,
            new: Any, offset: int) -> Any:
    nnz = int(colptr[-1])
    A = new(n, n, nnz, _DOUBLE)  # a new reference, owned by the returned object
    address = ctypes.c_void_p.from_address(id(A) + offset).value
    if not address:
        raise RuntimeError("unexpected cvxopt matrix layout")
    ccs = _CCS.from_address(address)
    if (ccs.nrows, ccs.ncols, ccs.id) != (n, n, _DOUBLE):
        raise RuntimeError("unexpected cvxopt matrix layout")
    for dst, src in ((ccs.colptr, np.ascontiguousarray(colptr, dtype=np.intp)),
                     (ccs.rowind, np.ascontiguousarray(rowind, dtype=np.intp)),
                     (ccs.values, np.ascontiguousarray(values, dtype=float))):
        if src.size:
            ctypes.memmove(dst, src.ctypes.data, src.nbytes)
    return A


@lru_cache(maxsize=1)
def _allocator() -> tuple[Any, int] | None:
    """cvxopt's ``SpMatrix_New`` and the offset of a matrix's ``ccs`` pointer, if this
    cvxopt's layout is the one above (checked on a 3 x 3 matrix), else None."""
    try:
        import cvxopt
        from cvxopt import base

        get = ctypes.pythonapi.PyCapsule_GetPointer
        get.restype = ctypes.c_void_p
        get.argtypes = [ctypes.py_object, ctypes.c_char_p]
        api = ctypes.cast(get(base._C_API, b"base_API"), ctypes.POINTER(ctypes.c_void_p))
        new = ctypes.PYFUNCTYPE(ctypes.py_object, ctypes.c_ssize_t, ctypes.c_ssize_t,
                                ctypes.c_ssize_t, ctypes.c_int)(api[4])
        offset = cvxopt.spmatrix.__basicsize__ - ctypes.sizeof(ctypes.c_void_p)
        if offset != object.__basicsize__:
            return None
        colptr = np.array([0, 2, 3, 4])
        rowind = np.array([0, 2, 1, 2])
        values = np.array([4.0, -1.0, 3.0, 5.0])
        got = _direct(3, colptr, rowind, values, new, offset)
        want = _triplets(3, colptr, rowind, values)
        same = (got.size == want.size and got.typecode == want.typecode
                and all(list(a) == list(b) for a, b in zip(got.CCS, want.CCS, strict=True)))
        return (new, offset) if same else None
    except (ImportError, AttributeError, TypeError, ValueError, RuntimeError, OSError):
        return None  # another layout or no C API: the triplet constructor is used


def ccs_matrix(n: int, colptr: np.ndarray, rowind: np.ndarray, values: np.ndarray) -> Any:
    """The n x n cvxopt ``spmatrix`` ('d') with the given compressed columns.

    Parameters
    ----------
    n : int
        Rows and columns.
    colptr : ndarray, shape (n + 1,), int
        Column pointer (``colptr[0] = 0``, non-decreasing).
    rowind : ndarray, shape (nnz,), int
        Row of each entry, increasing within a column, no duplicates, in ``[0, n)``.
    values : ndarray, shape (nnz,), float
        The entries.

    Returns
    -------
    cvxopt.spmatrix
        Entries as given (explicit zeros kept).  Built by copying the arrays into a
        matrix from cvxopt's ``SpMatrix_New``, or, where that layout check failed, by
        the triplet constructor (the same matrix).

    Raises
    ------
    ValueError
        Arrays of inconsistent sizes (their contents are trusted: the caller's CSR
        pattern is canonical).
    """
    colptr = np.asarray(colptr)
    rowind = np.asarray(rowind)
    values = np.asarray(values)
    if colptr.shape != (n + 1,) or colptr[0] != 0 or rowind.shape != values.shape \
            or rowind.shape != (int(colptr[-1]),):
        raise ValueError(f"inconsistent CCS arrays for n = {n}: colptr {colptr.shape}, "
                         f"rowind {rowind.shape}, values {values.shape}")
    alloc = _allocator()
    if alloc is None:
        return _triplets(n, colptr, rowind, values)
    return _direct(n, colptr, rowind, values, *alloc)
