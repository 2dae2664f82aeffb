r"""Mesh-convergence study: Richardson extrapolation with observed order.

Model ``f(h) = f_inf + C h^p`` fitted exactly to the three finest results ``(h_1 > h_2 >
h_3)`` (Roache, *Verification and Validation in Computational Science and Engineering*,
1998, §5; the generalised Richardson extrapolation for non-constant refinement ratio).
The order ``p`` solves ``(f_1 - f_2)/(f_2 - f_3) = (h_1^p - h_2^p)/(h_2^p - h_3^p)``
(closed form ``ln(...)/ln(r)`` for a constant ratio ``r``); then
``f_inf = f_3 + (f_3 - f_2)/((h_2/h_3)^p - 1)``.  With two results an assumed order is
required.  The discretisation error of the finest result is ``f_3 - f_inf`` and its
relative value ``(f_3 - f_inf)/f_inf``; the grid convergence index
``GCI = 1.25 |f_3 - f_2| / |f_3| / ((h_2/h_3)^p - 1)`` is returned as a bound.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from flexure.fem._errors import ConvergenceError, ModelError

__all__ = ["RichardsonResult", "convergence_study", "richardson"]


@dataclass(frozen=True)
class RichardsonResult:
    """Richardson estimate (arrays have one entry per quantity, e.g. (k_t, peak stress)).

    Attributes
    ----------
    value : ndarray, shape (m,)
        Extrapolated converged value (units of the inputs).
    order : ndarray, shape (m,)
        Observed (or assumed) order of convergence ``p``.
    error : ndarray, shape (m,)
        Discretisation error of the finest result, ``f_finest - value``.
    relative_error : ndarray, shape (m,)
        ``error / value``.
    gci : ndarray, shape (m,)
        Grid convergence index of the finest result (safety factor 1.25), relative.
    monotone : ndarray, shape (m,), bool
        False if the three finest results oscillate (then ``order`` is not meaningful).
    sizes : ndarray, shape (k,), characteristic sizes used (descending)
    values : ndarray, shape (k, m), results at those sizes
    """

    value: np.ndarray
    order: np.ndarray
    error: np.ndarray
    relative_error: np.ndarray
    gci: np.ndarray
    monotone: np.ndarray
    sizes: np.ndarray
    values: np.ndarray


def _order(h: np.ndarray, f: np.ndarray) -> float:
    d1, d2 = f[0] - f[1], f[1] - f[2]
    ratio = d1 / d2
    r21, r32 = h[0] / h[1], h[1] / h[2]
    if np.isclose(r21, r32, rtol=1e-9):
        return float(np.log(ratio) / np.log(r32))

    def g(p: float) -> float:
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio

    return float(brentq(g, 1e-3, 20.0))


def richardson(
    sizes: Sequence[float] | np.ndarray,
    values: Sequence[float] | Sequence[Sequence[float]] | np.ndarray,
    *,
    order: float | None = None,
) -> RichardsonResult:
    """Richardson extrapolation of results at successive refinements.

    Parameters
    ----------
    sizes : array-like, shape (k,), float
        Characteristic mesh sizes (any order, all distinct and positive), m.
    values : array-like, shape (k,) or (k, m), float
        Results (one column per quantity).
    order : float, optional
        Assumed order; required when ``k == 2``; with ``k >= 3`` the observed order of
        the three finest results is used unless given.

    Returns
    -------
    RichardsonResult

    Raises
    ------
    ModelError
        Fewer than two results, or non-positive / repeated sizes.
    ConvergenceError
        The observed order cannot be determined (e.g. oscillatory results) and no
        ``order`` was given.
    """
    h = np.asarray(sizes, dtype=float)
    f = np.asarray(values, dtype=float)
    if f.ndim == 1:
        f = f[:, None]
    if h.ndim != 1 or f.shape[0] != h.size or h.size < 2:
        raise ModelError("need at least two (size, value) pairs of matching length")
    if np.any(h <= 0) or np.unique(h).size != h.size:
        raise ModelError("sizes must be positive and distinct")
    idx = np.argsort(-h)
    h, f = h[idx], f[idx]
    if h.size == 2 and order is None:
        raise ModelError("two results need an assumed order")
    m = f.shape[1]
    val, ordr, gci = np.empty(m), np.empty(m), np.empty(m)
    mono = np.ones(m, dtype=bool)
    for j in range(m):
        fj = f[:, j]
        if order is not None:
            p = float(order)
            if h.size >= 3:
                d1, d2 = fj[-3] - fj[-2], fj[-2] - fj[-1]
                mono[j] = d1 * d2 > 0
        else:
            hh, ff = h[-3:], fj[-3:]
            d1, d2 = ff[0] - ff[1], ff[1] - ff[2]
            mono[j] = d1 * d2 > 0
            if not mono[j] or d2 == 0:
                if d2 == 0 and d1 == 0:
                    p = np.inf
                else:
                    raise ConvergenceError(
                        "non-monotone results: observed order undefined (give `order`)")
            else:
                try:
                    p = _order(hh, ff)
                except ValueError as exc:
                    raise ConvergenceError("observed order not in (0, 20)") from exc
        r = h[-2] / h[-1]
        fac = r**p - 1.0 if np.isfinite(p) else np.inf
        val[j] = fj[-1] + (fj[-1] - fj[-2]) / fac
        ordr[j] = p
        gci[j] = 1.25 * abs(fj[-1] - fj[-2]) / max(abs(fj[-1]), 1e-300) / fac
    err = f[-1] - val
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = err / val
    return RichardsonResult(value=val, order=ordr, error=err, relative_error=rel, gci=gci,
                            monotone=mono, sizes=h, values=f)


def convergence_study(
    solve: Callable[[float], float | Sequence[float]],
    sizes: Sequence[float],
    *,
    order: float | None = None,
) -> RichardsonResult:
    """Evaluate ``solve(h)`` at each mesh size and extrapolate (see :func:`richardson`).

    Parameters
    ----------
    solve : callable
        Mesh size (m) -> value or tuple of values, e.g. ``(k_t, peak_stress)``.
    sizes : sequence of float, m
        At least three sizes for an observed order (e.g. ``h, h/2, h/4``).
    order : float, optional
    """
    vals = [np.atleast_1d(np.asarray(solve(float(h)), dtype=float)) for h in sizes]
    return richardson(sizes, np.stack(vals), order=order)
