"""Brent's method started on a sweep's samples (flexure.dynamics._peak_search)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure.dynamics._peak_search import bracket_maximum, refine_maximum


def _amplitude(zeta: float):  # type: ignore[no-untyped-def]
    """|X/X_static| of a damped oscillator against r = omega/omega_n, whose maximum lies at
    r = sqrt(1 - 2 zeta^2) (e.g. S. S. Rao, Mechanical Vibrations, 5th ed., eq. 3.31)."""
    return lambda r: 1.0 / abs(complex(1.0 - r * r, 2.0 * zeta * r))


@pytest.mark.parametrize("zeta", [0.05, 0.1, 0.3])
@pytest.mark.parametrize("xtol", [1e-3, 1e-5])
def test_the_maximum_is_the_closed_forms_to_xtol(zeta: float, xtol: float) -> None:
    """The peak of the resonance curve within the documented bound of the closed form's
    (2 xtol / 3 + 2 sqrt(eps) |x|: the final bracket), starting from a sweep's samples,
    none of which is evaluated again, and in fewer evaluations than SciPy's bounded
    Brent search over the same bracket (the point of starting on the samples)."""
    from scipy.optimize import minimize_scalar

    curve = _amplitude(zeta)
    exact = math.sqrt(1.0 - 2.0 * zeta**2)
    x = exact * np.array([0.9, 0.94, 0.97, 1.0, 1.03, 1.06]) * 1.004  # peak off the grid
    y = [curve(v) for v in x]
    i = int(np.argmax(y))
    calls: list[float] = []

    def fun(r: float) -> float:
        calls.append(r)
        return curve(r)

    xm, ym, n = refine_maximum(fun, x, y, i, xtol)
    assert abs(xm - exact) <= 2.0 * xtol / 3.0 + 2.0 * math.sqrt(np.finfo(float).eps) * xm
    assert ym == curve(xm)
    # no higher than the maximum, no lower than the curve xtol away from it
    assert min(curve(exact - xtol), curve(exact + xtol)) <= ym <= curve(exact) * (1 + 1e-15)
    assert n == len(calls) > 0
    assert not set(calls) & {float(x[i - 1]), float(x[i]), float(x[i + 1])}
    assert all(x[i - 1] < c < x[i + 1] for c in calls)
    cold = minimize_scalar(lambda r: -curve(r), bounds=(x[i - 1], x[i + 1]), method="bounded",
                           options={"xatol": xtol})
    assert n < cold.nfev


def test_a_peak_at_the_largest_sample_itself() -> None:
    """A maximum exactly at the middle sample: found there, within xtol."""
    x, xtol = [-1.0, 0.0, 2.0], 1e-8

    def fun(v: float) -> float:
        return -(v * v)

    xm, ym, _ = refine_maximum(fun, x, [fun(v) for v in x], 1, xtol)
    assert abs(xm) <= xtol and ym <= 0.0


def test_bad_brackets_are_refused() -> None:
    x, y = [0.0, 1.0, 2.0], [0.0, 1.0, 0.5]
    with pytest.raises(ValueError, match="neighbour on each side"):
        refine_maximum(float, x, y, 0, 1e-3)
    with pytest.raises(ValueError, match="do not bracket"):
        refine_maximum(float, x, [0.0, 1.0, 2.0], 1, 1e-3)
    with pytest.raises(ValueError, match="xtol"):
        refine_maximum(float, x, y, 1, 0.0)


@pytest.mark.parametrize("zeta", [0.05, 0.1, 0.3])
@pytest.mark.parametrize("x0", [0.8, 0.97, 1.0, 1.15])
def test_the_bracket_holds_the_closed_forms_maximum(zeta: float, x0: float) -> None:
    """Walking uphill from ``x0`` in equal steps: three points one step apart whose middle
    is the largest and whose ends enclose the closed form's maximum (Rao, eq. 3.31), each
    new point next to one already evaluated, each evaluated once, and the given value at
    ``x0`` not evaluated again; Brent's method from them reaches the maximum to xtol."""
    curve = _amplitude(zeta)
    exact = math.sqrt(1.0 - 2.0 * zeta**2)
    step = 0.02
    calls: list[float] = []

    def fun(r: float) -> float:
        assert not calls or min(abs(r - c) for c in [x0, *calls]) <= step * (1 + 1e-12)
        calls.append(r)
        return curve(r)

    x, y, n = bracket_maximum(fun, x0, step, max_steps=20, y0=curve(x0))
    assert x[0] < exact < x[2]
    assert x[1] - x[0] == pytest.approx(step) and x[2] - x[1] == pytest.approx(step)
    assert y[1] >= y[0] and y[1] >= y[2] and y == [curve(v) for v in x]
    assert n == len(calls) == len(set(calls)) and x0 not in calls
    xm, _, _ = refine_maximum(curve, x, y, 1, 1e-6)
    assert abs(xm - exact) <= 2e-6 / 3 + 2 * math.sqrt(np.finfo(float).eps) * xm


def test_a_bracket_that_walks_too_far_is_refused() -> None:
    with pytest.raises(ValueError, match="no maximum within 3 steps"):
        bracket_maximum(lambda v: v, 0.0, 1.0, max_steps=3)
    with pytest.raises(ValueError, match="step"):
        bracket_maximum(lambda v: v, 0.0, 0.0)
