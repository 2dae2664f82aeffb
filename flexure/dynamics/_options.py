"""Solver options shared by every dynamics solve, and input checks.

All tolerances are explicit and settable; the defaults are the ones the
verification tests use.  Checks raise :class:`flexure._errors.DesignError`
naming the field, the value and the allowed range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from flexure._errors import DesignError

__all__ = ["MAX_FREQUENCY", "IntegrationOptions", "check_frequency"]


#: Largest drive or natural frequency accepted, Hz: far above any mode the lumped
#: stroke and pitch models describe (flapping wings run at 10^1-10^3 Hz), and low
#: enough that ω² of the steady-state solves stays a finite float.
MAX_FREQUENCY = 1.0e6

#: Steady-state solvers of :class:`IntegrationOptions`.
SOLVERS = ("harmonic_balance", "shooting")


def check_frequency(value: float, field: str) -> float:
    """Return ``float(value)`` or raise DesignError unless it is in (0, MAX_FREQUENCY] Hz."""
    number = check_positive(value, field, "Hz")
    if number > MAX_FREQUENCY:
        raise DesignError(f"{field}: {value!r} Hz is out of range (must be in (0, "
                          f"{MAX_FREQUENCY:.0e}] Hz)", field=field)
    return number


def check_positive(value: float, field: str, unit: str, *, allow_zero: bool = False) -> float:
    """Return ``float(value)`` or raise DesignError if it is not finite and > 0 (>= 0)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise DesignError(f"{field}: expected a number in {unit}, got {value!r}",
                          field=field) from None
    ok = math.isfinite(number) and (number >= 0.0 if allow_zero else number > 0.0)
    if not ok:
        bound = ">= 0" if allow_zero else "> 0"
        raise DesignError(
            f"{field}: {value!r} {unit} is out of range (must be finite and {bound})", field=field
        )
    return number


@dataclass(frozen=True)
class IntegrationOptions:
    """Tolerances of the time integration and of the Newton (shooting) solves.

    Attributes
    ----------
    rtol, atol : float
        Relative and absolute tolerances of :func:`scipy.integrate.solve_ivp`
        on the state (angle in rad, angular rate in rad/s).
    method : str
        ``solve_ivp`` method; an explicit high-order Runge-Kutta (``"DOP853"``)
        suits these smooth non-stiff oscillators.
    newton_tol : float
        Shooting converges when ``max(|Δθ|, |Δθ̇|/ω)`` over one period is below
        this (rad).  It is also the residual bound reported with every
        steady state.
    max_newton : int
        Maximum Newton iterations of one shooting (or harmonic-balance) solve.
    samples : int
        Points per period at which a steady-state orbit is sampled for output.
    solver : str
        How steady states are found.  ``"harmonic_balance"`` (default):
        Fourier collocation with Newton, monodromy by Gauss–Legendre
        collocation (``flexure.dynamics._harmonic``); it falls back to shooting
        where it does not resolve the orbit.  ``"shooting"``: Newton on the
        ``solve_ivp`` period map with the variational equations (the reference;
        frequency-response continuation always shoots).
    """

    rtol: float = 1e-11
    atol: float = 1e-12
    method: str = "DOP853"
    newton_tol: float = 1e-10
    max_newton: int = 25
    samples: int = 256
    solver: str = "harmonic_balance"

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "newton_tol"):
            value = check_positive(getattr(self, name), name, "(dimensionless)")
            if value >= 1e-2:
                raise DesignError(f"{name}: {value!r} is out of range (must be < 1e-2)", field=name)
        if self.method not in ("DOP853", "RK45", "Radau", "LSODA", "BDF", "RK23"):
            raise DesignError(
                f"method: {self.method!r} is not a solve_ivp method "
                "(DOP853, RK45, RK23, Radau, BDF, LSODA)",
                field="method",
            )
        if not (isinstance(self.max_newton, int) and 1 <= self.max_newton <= 1000):
            raise DesignError(f"max_newton: {self.max_newton!r} is out of range (1..1000)",
                              field="max_newton")
        if self.solver not in SOLVERS:
            raise DesignError(f"solver: {self.solver!r} is not one of {', '.join(SOLVERS)}",
                              field="solver")
        if not (isinstance(self.samples, int) and 16 <= self.samples <= 100_000):
            raise DesignError(f"samples: {self.samples!r} is out of range (16..100000)",
                              field="samples")
