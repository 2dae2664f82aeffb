"""Periodic steady states by shooting (or harmonic balance), Floquet stability, transients.

:func:`steady_state` uses harmonic balance (:mod:`flexure.dynamics._harmonic`)
by default and the shooting below as the reference (``IntegrationOptions(solver=
"shooting")``) and as its fallback.

The equations are integrated in the drive phase τ = ωt over one period
τ ∈ [0, 2π] together with the variational equations Φ' = J Φ (monodromy),
the sensitivity to ω (for continuation in frequency) and two work integrals.
Newton's method on the period map ``P(x₀) − x₀ = 0`` uses ``(Φ − 1)`` as the
Jacobian.  Integration is :func:`scipy.integrate.solve_ivp` with the stated
``rtol``/``atol`` of :class:`IntegrationOptions`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from flexure._errors import DesignError
from flexure.dynamics._harmonic import (
    FourierOrbit,
    UnresolvedOrbit,
    harmonic_balance,
    harmonic_monodromy,
    harmonic_works,
)
from flexure.dynamics._options import IntegrationOptions, check_positive
from flexure.dynamics._pitch import PitchOscillator, PitchParameters
from flexure.dynamics._results import Parameters, PeriodicSolution, TransientResult
from flexure.dynamics._stroke import StrokeOscillator, StrokeParameters
from flexure.fem import ConvergenceError

__all__ = ["steady_state", "transient"]

TWO_PI = 2.0 * math.pi


class Oscillator(Protocol):
    """One-degree-of-freedom periodically driven oscillator in the phase τ = ωt."""

    kind: str
    inertia: float
    max_angle: float

    def partials(self, tau: float, th: float, v: float,
                 omega: float) -> tuple[float, float, float, float]: ...

    def powers(self, tau: float, th: float, v: float, omega: float) -> tuple[float, float]: ...

    def drive(self, tau: float) -> float: ...

    def linear_guess(self, omega: float) -> tuple[float, float]: ...

    def partials_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                       v: NDArray[np.float64], omega: float
                       ) -> tuple[NDArray[np.float64], ...]: ...

    def powers_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                     v: NDArray[np.float64], omega: float
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...


def oscillator_for(params: Parameters) -> Oscillator:
    """The eq. (1) or eq. (4) oscillator of ``params`` (b resolved and fixed)."""
    if isinstance(params, StrokeParameters):
        return StrokeOscillator(params.resolved())
    if isinstance(params, PitchParameters):
        return PitchOscillator(params.resolved())
    raise DesignError(f"parameters: expected StrokeParameters or PitchParameters, got {params!r}",
                      field="parameters")


@dataclass(frozen=True)
class PeriodMap:
    """One-period integration from x₀ at ω: end state, monodromy, ∂/∂ω, works, dense output."""

    end: NDArray[np.float64]          # (2,) rad, rad/s
    monodromy: NDArray[np.float64]    # (2, 2)
    d_omega: NDArray[np.float64]      # (2,) ∂x(T)/∂ω at fixed x₀
    input_work: float                 # J
    dissipated_work: float            # J
    sol: Any                          # OdeSolution in τ over [0, 2π] (or None)


def period_map(osc: Oscillator, x0: NDArray[np.float64], omega: float,
               options: IntegrationOptions, *, dense: bool = True) -> PeriodMap:
    """Integrate state, variational equations, ω-sensitivity and works over one period."""
    inv_w = 1.0 / omega

    def rhs(tau: float, y: NDArray[np.float64]) -> list[float]:
        th, v = y[0], y[1]
        acc, a_th, a_v, a_om = osc.partials(tau, th, v, omega)
        j21, j22 = a_th * inv_w, a_v * inv_w
        p11, p21, p12, p22, s1, s2 = y[2], y[3], y[4], y[5], y[6], y[7]
        p_in, p_d = osc.powers(tau, th, v, omega)
        return [v * inv_w, acc * inv_w,
                p21 * inv_w, j21 * p11 + j22 * p21,
                p22 * inv_w, j21 * p12 + j22 * p22,
                s2 * inv_w - v * inv_w * inv_w,
                j21 * s1 + j22 * s2 + a_om * inv_w - acc * inv_w * inv_w,
                p_in * inv_w, p_d * inv_w]

    y0 = [float(x0[0]), float(x0[1]), 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    # tolerances are on (θ, θ̇); the rate and its sensitivities are ~ω larger, the works ~I ω²
    scale = np.array([1, omega, 1, omega, 1 / omega, 1, 1 / omega, 1, 0, 0], dtype=float)
    scale[8:] = osc.inertia * omega**2
    sol = solve_ivp(rhs, (0.0, TWO_PI), y0, method=options.method, rtol=options.rtol,
                    atol=options.atol * scale, dense_output=dense)
    if sol.status != 0 or not np.all(np.isfinite(sol.y[:, -1])):
        raise ConvergenceError(f"{osc.kind}: time integration over one period failed at "
                               f"{omega / TWO_PI:.6g} Hz ({sol.message})")
    y = sol.y[:, -1]
    return PeriodMap(end=y[:2].copy(), monodromy=np.array([[y[2], y[4]], [y[3], y[5]]]),
                     d_omega=y[6:8].copy(), input_work=float(y[8]), dissipated_work=float(y[9]),
                     sol=sol.sol)


def scaled_residual(r: NDArray[np.float64], omega: float) -> float:
    """max(|Δθ|, |Δθ̇|/ω) in rad."""
    return max(abs(float(r[0])), abs(float(r[1])) / omega)


def initial_guess(osc: Oscillator, omega: float) -> NDArray[np.float64]:
    """Linearised steady state at τ = 0, shrunk into a torque curve's tabulated range."""
    th, v = osc.linear_guess(omega)
    amp = math.hypot(th, v / omega)
    limit = 0.9 * osc.max_angle
    if amp > limit:
        th, v = th * limit / amp, v * limit / amp
    return np.array([th, v])


def shoot(osc: Oscillator, omega: float, options: IntegrationOptions,
          guess: NDArray[np.float64] | None = None) -> tuple[NDArray[np.float64], PeriodMap, int]:
    """Newton on the period map; return (x₀, period map at x₀, iterations) or raise."""
    x = initial_guess(osc, omega) if guess is None else np.asarray(guess, dtype=float).copy()
    res = math.inf
    for it in range(options.max_newton + 1):
        pm = period_map(osc, x, omega, options)
        r = pm.end - x
        res = scaled_residual(r, omega)
        if res <= options.newton_tol:
            return x, pm, it
        if it == options.max_newton:
            break
        try:
            delta = np.linalg.solve(pm.monodromy - np.eye(2), -r)
        except np.linalg.LinAlgError:
            break
        step = max(abs(delta[0]), abs(delta[1]) / omega)
        if step > 0.5:  # damp large Newton steps (0.5 rad)
            delta *= 0.5 / step
        x = x + delta
    raise ConvergenceError(
        f"{osc.kind}: shooting did not converge at {omega / TWO_PI:.6g} Hz after "
        f"{options.max_newton} Newton iterations (residual {res:.3g} rad, "
        f"tolerance {options.newton_tol:.3g} rad)")


def _extreme(sol: Any, taus: NDArray[Any], values: NDArray[Any],
             k: int) -> float:
    """Refine the sampled extremum at index k: root of θ̇(τ) between its neighbours."""
    n = taus.size
    h = TWO_PI / n

    def rate(tau: float) -> float:
        return float(sol(tau % TWO_PI)[1])

    a, b = taus[k] - h, taus[k] + h
    ra, rb = rate(a), rate(b)
    if ra * rb >= 0.0:
        return float(values[k])
    tau = brentq(rate, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps)
    return float(sol(tau % TWO_PI)[0])


def orbit_peak(sol: Any, n: int = 64) -> float:
    """max |θ| (rad) of the periodic orbit given by a dense output ``sol`` on [0, 2π]."""
    taus = np.arange(n) * (TWO_PI / n)
    th = sol(taus)[0]
    k = int(np.argmax(np.abs(th)))
    return abs(_extreme(sol, taus, th, k))


def build_solution(osc: Oscillator, params: Parameters, omega: float, x0: NDArray[np.float64],
                   pm: PeriodMap, iterations: int, options: IntegrationOptions) -> PeriodicSolution:
    """Sample the converged (shooting) orbit and assemble a :class:`PeriodicSolution`."""
    return assemble_solution(osc, params, omega, x0, pm.sol, pm.monodromy,
                             (pm.input_work, pm.dissipated_work),
                             scaled_residual(pm.end - x0, omega), iterations, options, "shooting")


def assemble_solution(osc: Oscillator, params: Parameters, omega: float,
                      x0: NDArray[np.float64], sol: Any, monodromy: NDArray[np.float64],
                      works: tuple[float, float], residual: float, iterations: int,
                      options: IntegrationOptions, solver: str) -> PeriodicSolution:
    """Sample a converged orbit (dense output ``sol`` on [0, 2π]) into a PeriodicSolution."""
    n = options.samples
    taus = np.arange(n) * (TWO_PI / n)
    if isinstance(sol, FourierOrbit):  # by FFT
        y = sol.grid(n, 1)
        y[1] *= omega
    else:
        y = sol(taus)
    th, v = y[0].copy(), y[1].copy()
    hi = _extreme(sol, taus, th, int(np.argmax(th)))
    lo = _extreme(sol, taus, th, int(np.argmin(th)))
    coef = 2.0 * np.mean(th * np.exp(-1j * taus))
    phase = math.remainder(float(np.angle(coef)) + math.pi / 2.0, TWO_PI)
    mult = np.linalg.eigvals(monodromy).astype(complex)
    mmax = float(np.max(np.abs(mult)))
    stability = "unstable" if mmax > 1 + 1e-6 else "stable" if mmax < 1 - 1e-6 else "marginal"
    return PeriodicSolution(
        model=osc.kind, parameters=params, frequency=omega / TWO_PI,
        initial_state=np.array(x0, dtype=float),
        time=np.asarray(taus / omega, dtype=np.float64), angle=th, rate=v,
        drive=np.array([osc.drive(t) for t in taus]), amplitude=max(hi, -lo),
        peak_to_peak=hi - lo, harmonic_amplitude=float(abs(coef)), harmonic_phase=phase,
        residual=residual, iterations=iterations,
        monodromy=np.array(monodromy, dtype=float), multipliers=mult, stability=stability,
        input_work=works[0], dissipated_work=works[1],
        rtol=options.rtol, atol=options.atol, solver=solver)


@dataclass(frozen=True, eq=False)
class Orbit:
    """A converged periodic orbit from either solver, before it is sampled for output.

    ``x0`` (θ rad, θ̇ rad/s at τ = 0), ``sol`` the dense output on [0, 2π]
    (``sol(τ)`` → (θ, θ̇)), ``warm`` what to pass as the guess of a nearby solve.
    """

    x0: NDArray[np.float64]
    sol: Any
    iterations: int
    residual: float
    solver: str
    period_map: PeriodMap | None = None
    fourier: FourierOrbit | None = None

    @property
    def warm(self) -> FourierOrbit | NDArray[np.float64]:
        """The best guess for a nearby solve: the Fourier orbit, else the start state."""
        return self.fourier if self.fourier is not None else self.x0

    def peak(self) -> float:
        """max |θ| (rad) of the orbit."""
        return orbit_peak(self.sol)


Guess = FourierOrbit | NDArray[np.float64] | None


def find_orbit(osc: Oscillator, omega: float, options: IntegrationOptions,
               guess: Guess = None, *, fallback: bool = True) -> Orbit:
    """Periodic orbit at ω (rad/s) by ``options.solver``; raise ConvergenceError otherwise.

    Harmonic balance starts from ``guess`` (a Fourier orbit, or the
    one-harmonic orbit through a start state, default the linearised
    solution) and falls back to shooting when it fails -- with ``fallback``
    False only when it failed to resolve the orbit, not when its Newton
    diverged (a search probe: shooting from the same guess rarely does
    better, at ~100× the cost).  Shooting starts from the guess's state at τ = 0.
    """
    if guess is None:
        state = initial_guess(osc, omega)
    elif isinstance(guess, FourierOrbit):
        state = guess(0.0)
    else:
        state = np.asarray(guess, dtype=float)
    if options.solver == "harmonic_balance":
        start = guess if isinstance(guess, FourierOrbit) else FourierOrbit.from_state(state, omega)
        try:
            hb = harmonic_balance(osc, omega, options, start)
        except UnresolvedOrbit:
            pass  # the reference path below decides
        except ConvergenceError:
            if not fallback:
                raise
        else:
            orbit = hb.orbit
            return Orbit(x0=orbit(0.0), sol=orbit, iterations=hb.iterations,
                         residual=hb.residual, solver="harmonic_balance", fourier=orbit)
    x0, pm, it = shoot(osc, omega, options, state)
    return Orbit(x0=x0, sol=pm.sol, iterations=it, residual=scaled_residual(pm.end - x0, omega),
                 solver="shooting", period_map=pm)


def orbit_solution(osc: Oscillator, params: Parameters, omega: float, orbit: Orbit,
                   options: IntegrationOptions) -> PeriodicSolution:
    """The :class:`PeriodicSolution` of a converged orbit (monodromy and works computed here)."""
    if orbit.period_map is not None:
        return build_solution(osc, params, omega, orbit.x0, orbit.period_map, orbit.iterations,
                              options)
    assert orbit.fourier is not None
    monodromy = harmonic_monodromy(osc, orbit.fourier)
    works = harmonic_works(osc, orbit.fourier)
    return assemble_solution(osc, params, omega, orbit.x0, orbit.sol, monodromy, works,
                             orbit.residual, orbit.iterations, options, orbit.solver)


def steady_state(params: Parameters, options: IntegrationOptions | None = None,
                 initial_state: NDArray[np.float64] | None = None) -> PeriodicSolution:
    """Periodic steady state of eq. (1) or eq. (4) at the drive frequency.

    By harmonic balance (default) or shooting, as ``options.solver`` says;
    harmonic balance falls back to shooting where it does not converge.

    Parameters
    ----------
    params : StrokeParameters or PitchParameters
        The set-up; the drive frequency is ``params.drive_frequency``.
    options : IntegrationOptions, optional
        Integration and Newton tolerances.
    initial_state : ndarray, shape (2,), optional
        Guess of (θ rad, θ̇ rad/s) at t = 0; default the linearised solution
        (harmonic balance starts from the one-harmonic orbit through it).

    Returns
    -------
    PeriodicSolution
        Converged orbit (``source == "steady_state"``, ``solver`` naming the
        method used) with its residual and Floquet multipliers.

    Raises
    ------
    fem.ConvergenceError
        Newton or the time integration failed; no number is returned.
    """
    opts = options or IntegrationOptions()
    resolved = params.resolved()
    osc = oscillator_for(resolved)
    omega = TWO_PI * resolved.drive_frequency
    orbit = find_orbit(osc, omega, opts, initial_state)
    return orbit_solution(osc, resolved, omega, orbit, opts)


def transient(params: Parameters, periods: int = 40, options: IntegrationOptions | None = None,
              samples_per_period: int = 64) -> TransientResult:
    """Simulate eq. (1) or eq. (4) from rest (θ = θ̇ = 0 at t = 0) for ``periods`` periods.

    Returns
    -------
    TransientResult
        Time histories sampled ``samples_per_period`` times per period
        (arrays of shape (periods·samples_per_period + 1,)); the amplitude
        over the last period is labelled ``source == "transient"``.
    """
    opts = options or IntegrationOptions()
    if not (isinstance(periods, int) and 1 <= periods <= 100_000):
        raise DesignError(f"periods: {periods!r} is out of range (1..100000)", field="periods")
    check_positive(samples_per_period, "samples_per_period", "(count)")
    resolved = params.resolved()
    osc = oscillator_for(resolved)
    omega = TWO_PI * resolved.drive_frequency
    inv_w = 1.0 / omega

    def rhs(tau: float, y: NDArray[np.float64]) -> list[float]:
        acc = osc.partials(tau, y[0], y[1], omega)[0]
        return [y[1] * inv_w, acc * inv_w]

    t_end = TWO_PI * periods
    taus = np.linspace(0.0, t_end, periods * samples_per_period + 1)
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], method=opts.method, rtol=opts.rtol,
                    atol=opts.atol * np.array([1.0, omega]), t_eval=taus, dense_output=True)
    if sol.status != 0 or not np.all(np.isfinite(sol.y)):
        raise ConvergenceError(f"{osc.kind}: transient integration failed ({sol.message})")
    last = np.linspace(t_end - TWO_PI, t_end, 4 * samples_per_period + 1)
    th_last = sol.sol(last)[0]
    k = int(np.argmax(np.abs(th_last[:-1])))

    def shifted(tau: float) -> NDArray[np.float64]:
        return np.asarray(sol.sol(min(max(tau, 0.0), t_end)))

    def local(tau: float) -> NDArray[np.float64]:  # maps [0, 2π) of the last period
        return shifted(t_end - TWO_PI + tau)

    amp = abs(_extreme(local, last[:-1] - (t_end - TWO_PI), th_last[:-1], k))
    return TransientResult(
        model=osc.kind, parameters=resolved, frequency=omega / TWO_PI, time=taus / omega,
        angle=sol.y[0].copy(), rate=sol.y[1].copy(),
        drive=np.array([osc.drive(t) for t in taus]), periods=periods,
        amplitude_last_period=amp, final_state=sol.y[:, -1].copy(),
        rtol=opts.rtol, atol=opts.atol)
