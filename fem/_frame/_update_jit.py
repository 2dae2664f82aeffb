"""The update of a beam network's configuration by an increment, compiled with Numba.

:meth:`flexure.fem._frame._nonlinear.Evaluator.apply` in one loop over the nodes: the
independent nodes' translations added and their rotations turned by the exponential map of
their spins (Rodrigues' formula, as :func:`flexure.fem._frame._rotations.rotation_matrix`),
the prescribed motions set exactly at the load factor, and the rigid-link slaves placed at
``x_m + R_m r0`` with their masters' rotations.  The same arithmetic as the array version
(``tests/fem/test_update_jit.py`` holds the two together).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["apply_increment"]


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _rodrigues(t0: float, t1: float, t2: float,
               out: np.ndarray) -> None:  # pragma: no cover - compiled
    """``rotation_matrix`` of one rotation vector (the same branches and operations)."""
    tt = t0 * t0 + t1 * t1 + t2 * t2
    t = math.sqrt(tt)
    if t < 1e-4:
        a = 1.0 - tt / 6.0 + tt * tt / 120.0
        b = 0.5 - tt / 24.0 + tt * tt / 720.0
    else:
        a = math.sin(t) / t
        b = (1.0 - math.cos(t)) / (t * t)
    s = np.empty((3, 3))
    s[0, 0], s[0, 1], s[0, 2] = 0.0, -t2, t1
    s[1, 0], s[1, 1], s[1, 2] = t2, 0.0, -t0
    s[2, 0], s[2, 1], s[2, 2] = -t1, t0, 0.0
    for i in range(3):
        for j in range(3):
            ss = 0.0
            for k in range(3):
                ss += s[i, k] * s[k, j]
            out[i, j] = ((1.0 if i == j else 0.0) + a * s[i, j]) + b * ss


@njit(cache=True, nogil=True, error_model="numpy")
def apply_increment(
    x: np.ndarray,
    rot: np.ndarray,
    delta: np.ndarray,
    lam: float,
    indep: np.ndarray,
    fix_t: np.ndarray,
    x0: np.ndarray,
    vals: np.ndarray,
    full_rot: np.ndarray,
    slaves: np.ndarray,
    slave_master: np.ndarray,
    r0: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Apply an increment of the reduced DOFs to positions and rotations, in place.

    Parameters
    ----------
    x : (n, 3) float, m
    rot : (n, 3, 3) float
    delta : (n_i, 6) float, m and rad
        Translations and spatial spins of the independent nodes.
    lam : float
        Load factor of the prescribed motions.
    indep : (n_i,) int
    fix_t : (n_i, 3) bool
        Prescribed translations.
    x0 : (n_i, 3) float, m
        Reference positions of the independent nodes.
    vals : (n_i, 6) float
        Prescribed values per unit load factor.
    full_rot : (n_i,) bool
        Nodes with all three rotations prescribed.
    slaves, slave_master : (s,) int
    r0 : (s, 3) float, m
        Reference master-to-slave offsets.
    """
    ni = indep.shape[0]
    rm = np.empty((3, 3))
    for q in range(ni):
        nd = indep[q]
        for c in range(3):
            x[nd, c] += delta[q, c]
        _rodrigues(delta[q, 3], delta[q, 4], delta[q, 5], rm)
        old = rot[nd].copy()
        for i in range(3):
            for j in range(3):
                acc = 0.0
                for k in range(3):
                    acc += rm[i, k] * old[k, j]
                rot[nd, i, j] = acc
        for c in range(3):
            if fix_t[q, c]:
                x[nd, c] = x0[q, c] + lam * vals[q, c]
        if full_rot[q]:
            _rodrigues(lam * vals[q, 3], lam * vals[q, 4], lam * vals[q, 5], rm)
            for i in range(3):
                for j in range(3):
                    rot[nd, i, j] = rm[i, j]
    for q in range(slaves.shape[0]):
        s, mst = slaves[q], slave_master[q]
        for i in range(3):
            acc = 0.0
            for k in range(3):
                acc += rot[mst, i, k] * r0[q, k]
            x[s, i] = x[mst, i] + acc
            for j in range(3):
                rot[s, i, j] = rot[mst, i, j]
