"""Nonlinear torque-angle curve of a pivot, usable wherever a constant k_t is.

A finite-element analysis of a compliant pivot gives the restoring torque at
a set of rotation angles.  :class:`TorqueCurve` extends it as an odd function
to negative angles (the pivot is symmetric), interpolates it with a smooth
monotone spline (quintic, else cubic, else PCHIP; see the class), and either refuses to
evaluate outside the tabulated range or -- if asked -- extrapolates linearly
with the end tangent.  :func:`equivalent_stiffness` is the one-term
harmonic-balance (describing-function) stiffness used for backbone curves.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import PchipInterpolator, PPoly, make_interp_spline

from flexure._errors import DesignError

__all__ = ["Spring", "TorqueCurve", "backbone_frequency", "equivalent_stiffness"]


@dataclass(frozen=True, eq=False)
class TorqueCurve:
    """Restoring torque T(θ) of a pivot, tabulated for θ >= 0.

    Parameters
    ----------
    angles : array_like, shape (n,)
        Rotation angles in rad, strictly increasing, >= 0.  If the first angle
        is not 0 the origin (0 rad, 0 N·m) is added.
    torques : array_like, shape (n,)
        Restoring torque in N·m at each angle, strictly increasing (a
        monotone spring); 0 at 0 rad.
    extrapolate : bool
        False (default): evaluating at ``|θ| > angles[-1]`` raises
        :class:`DesignError`.  True: beyond the table the torque continues
        linearly with the tangent at the last point (documented, not silent).

    Notes
    -----
    The torque for negative angles is ``T(-θ) = -T(θ)``.  The odd-extended
    table is interpolated by the smoothest of: an interpolating quintic
    spline (C⁴), a cubic spline (C²) -- each accepted only if its slope is
    positive everywhere (checked at 16 points per interval) -- or the
    shape-preserving PCHIP cubic (monotone but only C¹).  Smoothness matters:
    a jump in a low derivative of T at every knot forces the high-order
    integrator to tiny steps (PCHIP makes integrations ~15× slower).  The
    chosen one is named by :attr:`interpolation`.  Splines of a table that
    is exactly linear reproduce it exactly.
    """

    angles: NDArray[np.float64]
    torques: NDArray[np.float64]
    extrapolate: bool = False
    interpolation: str = field(init=False, default="")
    _knots: tuple[float, ...] = field(init=False, repr=False)
    _coef: tuple[tuple[float, ...], ...] = field(init=False, repr=False)
    _knot_array: NDArray[np.float64] = field(init=False, repr=False)
    _coef_array: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        a = np.array(self.angles, dtype=float).ravel()
        t = np.array(self.torques, dtype=float).ravel()
        if a.shape != t.shape or a.size < 2:
            raise DesignError(
                f"torque curve: angles {a.shape} and torques {t.shape} must be 1-D arrays "
                "of the same length >= 2",
                field="torque_curve",
            )
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(t))):
            raise DesignError("torque curve: angles and torques must be finite",
                              field="torque_curve")
        if a[0] < 0.0:
            raise DesignError(
                f"torque curve: angles must be >= 0 rad (odd extension gives negative angles), "
                f"got {a[0]!r}",
                field="torque_curve.angles",
            )
        if a[0] > 0.0:
            a = np.concatenate(([0.0], a))
            t = np.concatenate(([0.0], t))
        elif t[0] != 0.0:
            raise DesignError(
                f"torque curve: torque at 0 rad must be 0 N·m for an odd curve, got {t[0]!r}",
                field="torque_curve.torques",
            )
        if np.any(np.diff(a) <= 0.0):
            raise DesignError("torque curve: angles must be strictly increasing",
                              field="torque_curve.angles")
        if np.any(np.diff(t) <= 0.0):
            raise DesignError(
                "torque curve: torques must be strictly increasing with angle (monotone spring)",
                field="torque_curve.torques",
            )
        a.setflags(write=False)
        t.setflags(write=False)
        object.__setattr__(self, "angles", a)
        object.__setattr__(self, "torques", t)
        full_a = np.concatenate((-a[:0:-1], a))
        full_t = np.concatenate((-t[:0:-1], t))
        pp, name = _monotone_interpolant(full_a, full_t)
        c = pp.c.copy()
        c[-1, pp.x[:-1] == 0.0] = 0.0  # an odd curve passes exactly through the origin
        coef = tuple(tuple(float(v) for v in c[:, i]) for i in range(c.shape[1]))
        object.__setattr__(self, "interpolation", name)
        object.__setattr__(self, "_knots", tuple(float(v) for v in pp.x))
        object.__setattr__(self, "_coef", coef)
        knot_array = np.array(self._knots)
        coef_array = np.array(coef).T.copy()  # (order + 1, pieces), highest power first
        knot_array.setflags(write=False)
        coef_array.setflags(write=False)
        object.__setattr__(self, "_knot_array", knot_array)
        object.__setattr__(self, "_coef_array", coef_array)

    # -- construction helpers -------------------------------------------------
    @classmethod
    def linear(cls, stiffness: float, max_angle: float, n: int = 9) -> TorqueCurve:
        """Exactly linear curve ``T = stiffness·θ`` on ``[0, max_angle]`` (n points)."""
        angles = np.linspace(0.0, max_angle, n)
        return cls(angles, stiffness * angles)

    @classmethod
    def from_function(cls, torque: Callable[[NDArray[np.float64]], Any], max_angle: float,
                      n: int = 41,
                      *, extrapolate: bool = False) -> TorqueCurve:
        """Tabulate a callable ``torque(angles (n,) rad) -> (n,) N·m`` on ``[0, max_angle]``."""
        angles = np.linspace(0.0, max_angle, n)
        values = np.asarray(torque(angles), dtype=np.float64)
        return cls(angles, values, extrapolate=extrapolate)

    def scaled(self, factor: float) -> TorqueCurve:
        """The same curve with every torque multiplied by ``factor`` (> 0)."""
        if not (math.isfinite(factor) and factor > 0.0):
            raise DesignError(f"torque curve scale: {factor!r} must be > 0", field="stiffness")
        return TorqueCurve(self.angles, self.torques * factor, self.extrapolate)

    # -- evaluation ------------------------------------------------------------
    @property
    def max_angle(self) -> float:
        """Largest tabulated angle in rad."""
        return float(self.angles[-1])

    @property
    def small_angle_stiffness(self) -> float:
        """Slope dT/dθ at θ = 0 in N·m/rad."""
        return self.torque_and_slope(0.0)[1]

    def torque_and_slope(self, theta: float) -> tuple[float, float]:
        """Return ``(T(θ) in N·m, dT/dθ in N·m/rad)`` at the scalar angle θ (rad)."""
        if theta < 0.0:  # exactly odd: T(−θ) = −T(θ), slope even
            torque, slope = self.torque_and_slope(-theta)
            return -torque, slope
        knots = self._knots
        hi = knots[-1]
        if theta > hi:
            if not self.extrapolate:
                raise DesignError(
                    f"torque curve: angle {math.degrees(theta):.6g} deg is outside the tabulated "
                    f"range ±{math.degrees(hi):.6g} deg; extend the finite-element analysis or "
                    "use TorqueCurve(..., extrapolate=True)",
                    field="stiffness",
                )
            t_end, k_end = self.torque_and_slope(hi)
            return t_end + k_end * (theta - hi), k_end
        i = min(max(bisect_right(knots, theta) - 1, 0), len(self._coef) - 1)
        coef = self._coef[i]
        dx = theta - knots[i]
        value, slope = 0.0, 0.0
        for c in coef:  # Horner for the value and its derivative
            slope = slope * dx + value
            value = value * dx + c
        return value, slope

    def torque_and_slope_array(self, theta: NDArray[np.float64]
                               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Vectorised :meth:`torque_and_slope`: ``(T in N·m, dT/dθ in N·m/rad)`` at angles θ.

        ``theta`` is any-shaped, in rad; both outputs have its shape.  The same
        piecewise polynomial, odd extension and end rule as the scalar method
        (same Horner arithmetic, so the values agree to rounding).
        """
        th = np.asarray(theta, dtype=float)
        x = np.abs(th)
        knots, coef = self._knot_array, self._coef_array
        hi = knots[-1]
        beyond = x > hi
        if np.any(beyond) and not self.extrapolate:
            worst = float(np.max(x))
            raise DesignError(
                f"torque curve: angle {math.degrees(worst):.6g} deg is outside the tabulated "
                f"range ±{math.degrees(hi):.6g} deg; extend the finite-element analysis or "
                "use TorqueCurve(..., extrapolate=True)",
                field="stiffness",
            )
        xin = np.minimum(x, hi)
        i = np.clip(np.searchsorted(knots, xin, side="right") - 1, 0, coef.shape[1] - 1)
        dx = xin - knots[i]
        value = np.zeros_like(xin)
        slope = np.zeros_like(xin)
        for row in coef:  # Horner for the value and its derivative
            slope = slope * dx + value
            value = value * dx + row[i]
        if np.any(beyond):
            value = np.where(beyond, value + slope * (x - hi), value)
        return np.copysign(value, th) * (th != 0.0), slope

    def torque(self, theta: NDArray[np.float64] | float) -> NDArray[np.float64]:
        """Restoring torque in N·m at angles θ (rad), any shape."""
        return self.torque_and_slope_array(np.asarray(theta, dtype=float))[0]

    def slope(self, theta: NDArray[np.float64] | float) -> NDArray[np.float64]:
        """Tangent stiffness dT/dθ in N·m/rad at angles θ (rad), any shape."""
        return self.torque_and_slope_array(np.asarray(theta, dtype=float))[1]


def _monotone_interpolant(x: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[PPoly, str]:
    """Smoothest interpolant of increasing data whose slope stays positive."""
    for k, name in ((5, "quintic spline"), (3, "cubic spline")):
        if x.size <= k:
            continue
        pp = PPoly.from_spline(make_interp_spline(x, y, k=k))
        # keep only the pieces inside the data range (drop zero-length end pieces)
        frac = np.arange(16) / 16.0
        probe = np.append((x[:-1, None] + np.diff(x)[:, None] * frac).ravel(), x[-1])
        if np.all(pp.derivative()(probe) > 0.0):
            return _trim(pp, x), name
    pchip = PchipInterpolator(x, y)
    return _trim(PPoly(pchip.c, pchip.x), x), "pchip"


def _trim(pp: PPoly, x: NDArray[np.float64]) -> PPoly:
    """Restrict a piecewise polynomial to the breakpoints ``x`` (same pieces, no padding)."""
    keep = [i for i in range(pp.x.size - 1) if pp.x[i + 1] > pp.x[i]]
    knots = np.concatenate([pp.x[keep], [pp.x[keep[-1] + 1]]])
    out = PPoly(pp.c[:, keep], knots, extrapolate=False)
    if not (np.isclose(knots[0], x[0]) and np.isclose(knots[-1], x[-1])):
        raise AssertionError("interpolant breakpoints do not span the data")
    return out


#: A pivot spring: a constant k_t in N·m/rad or a nonlinear :class:`TorqueCurve`.
Spring = float | TorqueCurve


def small_angle_stiffness(spring: Spring) -> float:
    """dT/dθ at θ = 0 (N·m/rad) of a constant or tabulated spring."""
    return spring.small_angle_stiffness if isinstance(spring, TorqueCurve) else float(spring)


def spring_torque_and_slope(spring: Spring, angle: NDArray[np.float64]
                            ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """T(θ) (N·m) and dT/dθ (N·m/rad) of a spring at angles ``angle`` (n,) rad."""
    if isinstance(spring, TorqueCurve):
        return spring.torque_and_slope_array(angle)
    return spring * angle, np.full_like(angle, spring)


def check_spring(spring: object, field: str = "stiffness") -> Spring:
    """Validate a spring argument (positive float or TorqueCurve)."""
    if isinstance(spring, TorqueCurve):
        return spring
    if isinstance(spring, bool) or not isinstance(spring, (int, float)):
        raise DesignError(f"{field}: expected k_t in N·m/rad or a TorqueCurve, got {spring!r}",
                          field=field)
    value = float(spring)
    if not (math.isfinite(value) and value > 0.0):
        raise DesignError(f"{field}: {spring!r} N·m/rad is out of range (must be > 0)", field=field)
    return value


def scale_spring(spring: Spring, factor: float) -> Spring:
    """Multiply a spring's torques (or its k_t) by ``factor``."""
    return spring.scaled(factor) if isinstance(spring, TorqueCurve) else float(spring) * factor


def equivalent_stiffness(spring: Spring, amplitude: float, n: int = 512) -> float:
    """One-term harmonic-balance stiffness of a spring at amplitude ``a`` (rad).

    ``k_eq(a) = (1/(π a)) ∫₀^{2π} T(a cos ψ) cos ψ dψ`` -- the first Fourier
    coefficient of the torque along θ = a cos ψ, divided by a.  For a
    constant spring it is k_t.  Periodic trapezoid rule with ``n`` points.
    """
    if not isinstance(spring, TorqueCurve):
        return float(spring)
    if amplitude <= 0.0:
        return spring.small_angle_stiffness
    psi = np.arange(n) * (2.0 * math.pi / n)
    torque = spring.torque(amplitude * np.cos(psi))
    return float(2.0 * np.mean(torque * np.cos(psi)) / amplitude)


def backbone_frequency(spring: Spring, inertia: float, amplitude: float) -> float:
    """Harmonic-balance backbone: free-oscillation frequency (Hz) at amplitude ``a`` (rad).

    ``f(a) = √(k_eq(a) / I) / 2π`` with ``I`` in kg·m²; the resonance peak of
    a lightly damped forced oscillator lies close to this curve.
    """
    return math.sqrt(equivalent_stiffness(spring, amplitude) / inertia) / (2.0 * math.pi)
