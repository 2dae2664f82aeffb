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

from flexure.fem._errors import ConvergenceError, ModelError

__all__ = ["DiscretisationUncertainty", "RichardsonResult", "convergence_study",
           "discretisation_uncertainty", "richardson"]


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

    from scipy.optimize import brentq  # here: SciPy's optimisers take 0.2 s to import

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


#: Roache's factor of safety of the grid convergence index with three or more grids in
#: the asymptotic range (Roache 1998, section 5.6; Celik et al. 2008, J. Fluids Eng.
#: 130:078001, step 5).
GCI_SAFETY_FACTOR = 1.25
#: Roache's factor of safety when the grids do not show the asymptotic range (the value
#: he recommends for two-grid studies and unverified order; Roache 1998, section 5.6).
WIDE_SAFETY_FACTOR = 3.0


@dataclass(frozen=True)
class DiscretisationUncertainty:
    """A converged-value estimate with a grid-convergence uncertainty band.

    Attributes
    ----------
    sizes : ndarray, shape (k,)
        Characteristic mesh sizes, coarsest first (units of the input, e.g. m).
    values : ndarray, shape (k,)
        Result at each size (units of the quantity, e.g. Pa).
    formal_order : float
        The discretisation's formal order of convergence of the quantity in h.
    observed_order : float
        Order observed on the three finest sizes (nan if undefined: oscillating or
        diverging results).
    asymptotic : bool
        True if the three finest results converge monotonically with an observed order
        within ``order_range`` times the formal order.
    estimate : float
        Richardson-extrapolated value if ``asymptotic``, else the finest result.
    uncertainty : float
        Half-width of the band (>= 0): ``GCI_SAFETY_FACTOR * |f_finest - f_extrapolated|``
        (Roache's GCI of the finest grid, in the units of the quantity) if
        ``asymptotic``, else Roache's GCI with ``WIDE_SAFETY_FACTOR`` and the formal
        order, ``3 |e_32| / ((h_2/h_3)^p_formal - 1)`` (``|e_32|`` replaced by the larger
        of the two finest changes when they oscillate).
    safety_factor : float
        The factor used (1.25 or 3).
    note : str
        Why the band is what it is, in words.
    """

    sizes: np.ndarray
    values: np.ndarray
    formal_order: float
    observed_order: float
    asymptotic: bool
    estimate: float
    uncertainty: float
    safety_factor: float
    note: str

    @property
    def lower(self) -> float:
        """Lower end of the band, ``estimate - uncertainty``."""
        return self.estimate - self.uncertainty

    @property
    def upper(self) -> float:
        """Upper end of the band, ``estimate + uncertainty``."""
        return self.estimate + self.uncertainty


def _observed_order(h: np.ndarray, e21: float, e32: float) -> float | None:
    """Order p > 0 with ``e21 / e32 = (h1^p - h2^p) / (h2^p - h3^p)``; None if none in
    (0, 50] (the differences shrink too slowly for any positive order, or too fast).

    The right side rises monotonically in p (from ``ln(h1/h2) / ln(h2/h3)`` at p -> 0),
    so the root is bracketed by (1e-6, 50] or there is none; it is found by bisection
    to 1e-12 (47 halvings of a scalar function: this module's one root, where importing
    SciPy's root finders would cost the report's fillet study 0.1 s)."""
    ratio = e21 / e32

    def g(p: float) -> float:
        return float((h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p)) - ratio

    lo, hi = 1e-6, 50.0
    g_lo, g_hi = g(lo), g(hi)
    if g_lo * g_hi > 0:
        return None
    if g_lo == 0.0:
        return lo
    while hi - lo > 1e-12:
        mid = 0.5 * (lo + hi)
        g_mid = g(mid)
        if g_mid == 0.0:
            return mid
        if (g_mid < 0.0) == (g_lo < 0.0):
            lo, g_lo = mid, g_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def discretisation_uncertainty(
    sizes: Sequence[float] | np.ndarray,
    values: Sequence[float] | np.ndarray,
    *,
    formal_order: float,
    order_range: tuple[float, float] = (0.5, 2.0),
    not_asymptotic: str = "",
) -> DiscretisationUncertainty:
    r"""Converged value and uncertainty band of a quantity from three or more meshes.

    The three finest results ``f_1, f_2, f_3`` (sizes ``h_1 > h_2 > h_3``, any ratios)
    decide.  With ``e_21 = f_2 - f_1`` and ``e_32 = f_3 - f_2``:

    * ``e_21 e_32 < 0``: oscillating -- not in the asymptotic range;
    * else the observed order ``p`` solves ``e_21/e_32 = (h_1^p - h_2^p)/(h_2^p - h_3^p)``
      (``ln(e_21/e_32)/ln r`` for a constant ratio ``r``); no positive root (the
      differences do not shrink, e.g. grow at a constant ratio) means diverging, and a
      ``p`` outside ``order_range`` times ``formal_order`` means not yet asymptotic;
    * in the asymptotic range the value is Richardson's
      ``f_3 + e_32 / ((h_2/h_3)^p - 1)`` and the half-width Roache's grid convergence
      index of the finest grid with safety factor 1.25 (three grids, observed order;
      Celik et al. 2008, J. Fluids Eng. 130:078001), in absolute terms
      ``1.25 |e_32| / ((h_2/h_3)^p - 1)``; the band then holds both the finest result
      and the extrapolated value;
    * otherwise (or when the caller knows a reason, ``not_asymptotic``) the value is
      the finest result and the half-width Roache's GCI for an order not verified:
      safety factor 3 with the formal order, ``3 |e_32| / ((h_2/h_3)^p_f - 1)``
      (Roache 1998, section 5.6); when the changes oscillate ``|e_32|`` is replaced
      by ``max(|e_21|, |e_32|)`` so that the oscillation's range is covered.

    Parameters
    ----------
    sizes : array-like, shape (k,), k >= 3
        Mesh sizes (distinct, positive; any order), e.g. m.
    values : array-like, shape (k,)
        The quantity at each size (e.g. Pa).
    formal_order : float
        Formal order of convergence of the quantity in h (> 0), e.g. 1 for stresses of
        linear elements, 2 for quadratic ones.
    order_range : (float, float)
        Observed orders accepted as asymptotic, as multiples of ``formal_order``.
    not_asymptotic : str, optional
        A reason, known to the caller, why the results are not in the asymptotic range
        (e.g. the peak moves between stress concentrations): the wide band is used.

    Returns
    -------
    DiscretisationUncertainty

    Raises
    ------
    ModelError
        Fewer than three results, mismatched lengths, non-positive or repeated sizes,
        or a non-positive formal order.
    """
    h = np.asarray(sizes, dtype=float)
    f = np.asarray(values, dtype=float)
    if h.ndim != 1 or f.shape != h.shape or h.size < 3:
        raise ModelError("need at least three (size, value) pairs of matching length")
    if np.any(h <= 0) or np.unique(h).size != h.size:
        raise ModelError("sizes must be positive and distinct")
    if not formal_order > 0:
        raise ModelError("formal_order must be positive")
    idx = np.argsort(-h)
    h, f = h[idx], f[idx]
    hh, ff = h[-3:], f[-3:]
    e21, e32 = float(ff[1] - ff[0]), float(ff[2] - ff[1])
    p: float | None = None
    reason = ""
    if e21 == 0.0 and e32 == 0.0 and not not_asymptotic:
        return DiscretisationUncertainty(h, f, float(formal_order), float("inf"), True,
                                         float(ff[2]), 0.0, GCI_SAFETY_FACTOR,
                                         "the three finest results are equal")
    if e21 * e32 < 0:
        reason = "oscillating (the two finest changes differ in sign)"
    elif e32 == 0.0:
        reason = "the finest change is zero but the coarser is not"
    else:
        p = _observed_order(hh, e21, e32)
        if p is None:
            # g(p) rises from ln(h1/h2)/ln(h2/h3) at p -> 0: a ratio of changes at or
            # below that limit needs p <= 0 (the changes do not shrink fast enough).
            g0 = float(np.log(hh[0] / hh[1]) / np.log(hh[1] / hh[2]))
            reason = ("diverging (the changes do not shrink under refinement: no "
                      "positive order)" if e21 / e32 <= g0 else "observed order above 50")
        elif not order_range[0] * formal_order <= p <= order_range[1] * formal_order:
            reason = (f"observed order {p:.3g} outside {order_range[0]:g}-"
                      f"{order_range[1]:g} times the formal order {formal_order:g}")
    if not_asymptotic:
        reason = not_asymptotic + (f"; also {reason}" if reason else "")
    if reason:
        change = max(abs(e21), abs(e32)) if e21 * e32 < 0 else abs(e32)
        u = WIDE_SAFETY_FACTOR * change / ((hh[1] / hh[2]) ** formal_order - 1.0)
        return DiscretisationUncertainty(
            h, f, float(formal_order), float("nan") if p is None else p, False,
            float(ff[2]), u, WIDE_SAFETY_FACTOR,
            f"not in the asymptotic range: {reason}; finest result with Roache's GCI "
            f"for an unverified order (safety factor {WIDE_SAFETY_FACTOR:g}, formal "
            f"order {formal_order:g})")
    assert p is not None
    fac = (hh[1] / hh[2]) ** p - 1.0
    value = float(ff[2] + e32 / fac)
    u = GCI_SAFETY_FACTOR * abs(e32) / fac
    return DiscretisationUncertainty(
        h, f, float(formal_order), p, True, value, float(u), GCI_SAFETY_FACTOR,
        f"asymptotic: observed order {p:.3g} (formal {formal_order:g}); Richardson "
        f"extrapolation with Roache's GCI (safety factor {GCI_SAFETY_FACTOR:g})")
