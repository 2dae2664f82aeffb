"""The maximum of a sampled smooth curve near its largest sample: Brent's method started
on the three samples around it (:func:`refine_maximum`), and the three samples found by
walking uphill from a guess in equal steps (:func:`bracket_maximum`).

A frequency sweep has already evaluated the curve at its grid; the largest sample and its
two neighbours bracket the peak.  Brent's minimiser (R. P. Brent, *Algorithms for
Minimization without Derivatives*, 1973, ch. 5: parabolic interpolation through the three
best points, a golden-section step whenever the parabola's step is not accepted) is started
here on those three points with their known values: its first step is the parabola through
them.  :func:`scipy.optimize.minimize_scalar` (``"bounded"``) would start with two
golden-section points instead and re-derive the bracket, which costs each sweep three to
four more solves of its model.  The stopping test is that of SciPy's bounded search (the
bracket's half-width within ``2 (sqrt(eps) |x| + xtol / 3)`` of the best point).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["bracket_maximum", "refine_maximum"]

_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))
_SQRT_EPS = math.sqrt(float(np.finfo(float).eps))


def refine_maximum(fun: Callable[[float], float], x: Sequence[float] | NDArray[np.float64],
                   y: Sequence[float] | NDArray[np.float64], i: int, xtol: float,
                   max_evaluations: int = 100
                   ) -> tuple[float, float, int]:
    """The maximum of ``fun`` between ``x[i - 1]`` and ``x[i + 1]``, to ``xtol``.

    Parameters
    ----------
    fun : callable
        ``fun(x) -> float``, the curve (smooth near its peak).
    x : (k,) float
        Increasing abscissae of the samples.
    y : (k,) float
        ``fun(x)`` at them (not evaluated again).
    i : int
        Index of the largest sample, ``0 < i < k - 1``.
    xtol : float
        Absolute tolerance on the abscissa of the maximum (> 0): it ends with the maximum
        bracketed within ``2 xtol / 3 + 2 sqrt(eps) |x_max|`` of ``x_max``.
    max_evaluations : int
        Evaluations of ``fun`` before giving up.

    Returns
    -------
    x_max, y_max : float
        The best point found and ``fun`` there.
    evaluations : int
        Calls of ``fun``.

    Raises
    ------
    ValueError
        ``i`` not interior, the samples not bracketing a maximum at ``i``, a non-positive
        ``xtol``, or no convergence within ``max_evaluations``.
    """
    if not 0 < i < len(x) - 1:
        raise ValueError(f"the largest sample ({i}) must have a neighbour on each side")
    if not xtol > 0:
        raise ValueError(f"xtol = {xtol!r} must be > 0")
    a, b = float(x[i - 1]), float(x[i + 1])
    xb, fx = float(x[i]), -float(y[i])  # minimise -fun
    fa, fb = -float(y[i - 1]), -float(y[i + 1])
    if not (a < xb < b and fx <= fa and fx <= fb):
        raise ValueError("the samples do not bracket a maximum at the largest one")
    # w: the second-best point, v: the one before it (the parabola's other two points)
    (w, fw), (v, fv) = sorted(((a, fa), (b, fb)), key=lambda pf: pf[1])
    d = e = b - a  # the last two steps: large enough that the first parabolas are accepted
    for evaluations in range(max_evaluations + 1):
        m = 0.5 * (a + b)
        tol = _SQRT_EPS * abs(xb) + xtol / 3.0
        t2 = 2.0 * tol
        if abs(xb - m) <= t2 - 0.5 * (b - a):
            return xb, -fx, evaluations
        if evaluations == max_evaluations:
            break
        golden = True
        if abs(e) > tol:  # the parabola through (x, w, v)
            r = (xb - w) * (fx - fv)
            q = (xb - v) * (fx - fw)
            p = (xb - v) * q - (xb - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            previous, e = e, d
            if abs(p) < abs(0.5 * q * previous) and q * (a - xb) < p < q * (b - xb):
                d = p / q
                u = xb + d
                if u - a < t2 or b - u < t2:  # not too close to the bracket's ends
                    d = tol if xb < m else -tol
                golden = False
        if golden:
            e = (b - xb) if xb < m else (a - xb)
            d = _GOLDEN * e
        u = xb + (d if abs(d) >= tol else math.copysign(tol, d))
        fu = -float(fun(u))
        if fu <= fx:
            if u < xb:
                b = xb
            else:
                a = xb
            v, fv, w, fw, xb, fx = w, fw, xb, fx, u, fu
        else:
            if u < xb:
                a = u
            else:
                b = u
            if fu <= fw or w == xb:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v in (xb, w):
                v, fv = u, fu
    raise ValueError(f"no maximum to {xtol:g} within {max_evaluations} evaluations")


def bracket_maximum(fun: Callable[[float], float], x0: float, step: float,
                    max_steps: int = 10, y0: float | None = None
                    ) -> tuple[list[float], list[float], int]:
    """Three points ``x[0] < x[1] < x[2]``, ``step`` apart, with ``fun(x[1])`` the largest.

    ``fun`` is evaluated at ``x0`` (unless ``y0`` gives its value there), ``x0 - step``
    and ``x0 + step``, then one step at a time on the side where it rises (each point
    next to one already evaluated, for a caller that starts each evaluation from its
    neighbour's solution), until it falls.

    Returns
    -------
    x, y : list of 3 float
        The points and ``fun`` there (for :func:`refine_maximum` with ``i = 1``).
    evaluations : int
        Calls of ``fun``.

    Raises
    ------
    ValueError
        A non-positive ``step``, or no maximum within ``max_steps`` steps of ``x0``.
    """
    if not step > 0:
        raise ValueError(f"step = {step!r} must be > 0")
    ys = {0: float(fun(x0)) if y0 is None else float(y0)}
    ys[-1], ys[1] = float(fun(x0 - step)), float(fun(x0 + step))
    k = 0
    while not (ys[k] >= ys[k - 1] and ys[k] >= ys[k + 1]):
        # uphill (then it stays uphill: the point left behind is lower)
        k += 1 if ys[k + 1] > ys[k] else -1
        if abs(k) >= max_steps:
            raise ValueError(f"no maximum within {max_steps} steps of {step:g} from {x0:g}")
        far = k + (1 if k > 0 else -1)
        ys[far] = float(fun(x0 + far * step))
    return ([x0 + (k + j) * step for j in (-1, 0, 1)], [ys[k + j] for j in (-1, 0, 1)],
            len(ys) - (y0 is not None))
