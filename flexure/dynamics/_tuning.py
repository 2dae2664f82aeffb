"""Tuning: the mass, arm or stiffness that gives a target steady-state amplitude,
and retuning a built device from its measured resonant frequency.

Tuning brackets the target amplitude from the harmonic-balance backbone
estimate (the value whose backbone frequency at the target amplitude is the
drive frequency, where the response peaks), the current value and the search
bounds; if none reaches the target it maximises the amplitude over the range
(Brent), stopping at the first orbit that reaches it -- so an unreachable
target is reported after about a dozen steady states, not a scan.  Each
crossing is refined with Brent's root finder on steady-state solves (warm
started from the nearest solved orbit).  b and the drive frequency are
resolved first and held fixed (b is a property of the wing, not of the
resonant mass).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace

from scipy.optimize import brentq, minimize_scalar

from flexure._errors import DesignError
from flexure._progress import Progress, notify, within
from flexure.dynamics._continuation import resonant_frequency
from flexure.dynamics._curve import (
    TorqueCurve,
    equivalent_stiffness,
    scale_spring,
    small_angle_stiffness,
)
from flexure.dynamics._options import IntegrationOptions, check_positive
from flexure.dynamics._results import Parameters, PeriodicSolution
from flexure.dynamics._shooting import Guess, Orbit, find_orbit, orbit_solution, oscillator_for
from flexure.dynamics._stroke import StrokeParameters
from flexure.fem import ConvergenceError

__all__ = ["AmplitudeTuning", "Retuning", "retune", "tune_amplitude"]

TWO_PI = 2.0 * math.pi
TUNABLE = ("mass", "arm", "stiffness")


@dataclass(frozen=True, eq=False)
class AmplitudeTuning:
    """Value of one parameter that gives the target steady-state amplitude.

    Attributes
    ----------
    parameter : str
        ``"mass"`` (kg), ``"arm"`` (m) or ``"stiffness"`` (small-angle k_t,
        N·m/rad; a torque curve is scaled).
    value : float
        The tuned value in SI.
    original_value : float
        The value in the given parameters, SI.
    target_amplitude : float
        Requested max |θ| in rad.
    frequency : float
        Drive frequency in Hz.
    solution : PeriodicSolution
        Steady state at the tuned value (``solution.amplitude`` is the achieved
        amplitude, within the shooting tolerance of the target).
    candidates : tuple of float
        Every crossing found in the search range (SI), ascending.
    source : str
        Always ``"steady_state"``.
    """

    parameter: str
    value: float
    original_value: float
    target_amplitude: float
    frequency: float
    solution: PeriodicSolution
    candidates: tuple[float, ...]
    source: str = "steady_state"


def _value_of(params: Parameters, parameter: str) -> float:
    if parameter == "stiffness":
        return small_angle_stiffness(params.stiffness)
    return float(getattr(params, parameter))


def _with_value(params: Parameters, parameter: str, value: float) -> Parameters:
    if parameter == "stiffness":
        return replace(params, stiffness=scale_spring(params.stiffness,
                                                      value / _value_of(params, "stiffness")))
    if parameter == "mass":
        return replace(params, mass=value)
    return replace(params, arm=value)


def tune_amplitude(params: Parameters, target_amplitude: float, parameter: str = "mass",
                   frequency: float | None = None, options: IntegrationOptions | None = None, *,
                   bounds: tuple[float, float] | None = None, points: int = 33,
                   choose: str = "nearest", progress: Progress | None = None
                   ) -> AmplitudeTuning:
    """Solve for ``parameter`` so that the steady-state amplitude at ``frequency`` is the target.

    Parameters
    ----------
    params : StrokeParameters or PitchParameters
        The set-up (b and, for the stroke model, the drive frequency are fixed
        to their values here before the parameter is varied).
    target_amplitude : float
        max |θ| wanted, rad.
    parameter : {"mass", "arm", "stiffness"}
        What to tune.
    frequency : float, optional
        Drive frequency in Hz; default the set-up's drive frequency.
    options : IntegrationOptions, optional
        Tolerances of the steady-state solves.
    bounds : (float, float), optional
        Search range of the parameter in SI; default 0.25× to 4× its value.
    points : int
        Ignored (kept for compatibility: the search no longer scans a grid).
    choose : {"nearest", "smallest", "largest"}
        Which crossing to return when there are several (amplitude against
        mass rises and falls through resonance, so there are usually two):
        nearest to the current value (on a log scale), or the extreme ones.
    progress : Progress, optional
        Stage ``"tuning the <parameter>"``, counting the steady states solved
        (total None: the search stops when it has its answer).

    Raises
    ------
    DesignError
        Unknown parameter or choice, bad bounds, or the target is not reached
        in the range (the message gives the largest amplitude found).
    fem.ConvergenceError
        The refining solves failed.
    """
    if parameter not in TUNABLE:
        raise DesignError(f"parameter: {parameter!r} is not one of {', '.join(TUNABLE)}",
                          field="parameter")
    if choose not in ("nearest", "smallest", "largest"):
        raise DesignError(f"choose: {choose!r} is not one of nearest, smallest, largest",
                          field="choose")
    target = check_positive(target_amplitude, "target_amplitude", "rad")
    opts = options or IntegrationOptions()
    base = params.resolved()
    if frequency is not None:
        base = base.with_frequency(check_positive(frequency, "frequency", "Hz"))
    f_drive = base.drive_frequency
    omega = TWO_PI * f_drive
    original = _value_of(base, parameter)
    lo, hi = (0.25 * original, 4.0 * original) if bounds is None else bounds
    check_positive(lo, f"{parameter} lower bound", "(SI)")
    if not hi > lo:
        raise DesignError(f"bounds: upper {hi!r} must exceed lower {lo!r}", field="bounds")
    search = _Search(base, parameter, target, omega, opts, progress)
    roots = search.run(math.log(lo), math.log(hi), _backbone_estimate(base, parameter, target,
                                                                       omega), original)
    if not roots:
        best = search.best()
        where = "" if best is None else f" (at {parameter} = {math.exp(best[0]):.6g})"
        raise DesignError(
            f"target_amplitude: {math.degrees(target):.6g} deg is not reached at "
            f"{f_drive:.6g} Hz for {parameter} in [{lo:.6g}, {hi:.6g}] (SI); the largest "
            f"steady-state amplitude found is "
            f"{math.degrees(best[1]) if best else float('nan'):.6g} deg{where} after "
            f"{search.solves} steady states", field="target_amplitude")
    roots.sort(key=lambda r: r[0])
    if choose == "smallest":
        value, warm = roots[0]
    elif choose == "largest":
        value, warm = roots[-1]
    else:
        value, warm = min(roots, key=lambda r: abs(math.log(r[0] / original)))
    tuned = _with_value(base, parameter, value).resolved()
    osc = oscillator_for(tuned)
    sol = orbit_solution(osc, tuned, omega, find_orbit(osc, omega, opts, warm), opts)
    return AmplitudeTuning(parameter, value, original, target, f_drive, sol,
                           tuple(r[0] for r in roots))


def _backbone_estimate(base: Parameters, parameter: str, target: float,
                       omega: float) -> float | None:
    """log of the value whose backbone frequency at the target amplitude is the drive's.

    Harmonic-balance backbone ``k_eq(a) = I ω²`` (:func:`equivalent_stiffness`,
    I = m L² + I_extra; the pitch model's centrifugal softening is left out):
    near it the response to the drive peaks, so it is where the target is
    first looked for.  None when no positive value satisfies it.
    """
    try:
        k_eq = equivalent_stiffness(base.stiffness, target)
    except DesignError:  # the target lies beyond a torque curve's table
        k_eq = small_angle_stiffness(base.stiffness)
    need = k_eq / omega**2 - base.extra_inertia  # m L² wanted
    if parameter == "mass":
        value = need / base.arm**2
    elif parameter == "arm":
        value = math.sqrt(need / base.mass) if need > 0.0 else -1.0
    else:  # k_eq scales with the curve: k₀ · I ω² / k_eq
        value = small_angle_stiffness(base.stiffness) * base.inertia * omega**2 / k_eq
    return math.log(value) if value > 0.0 else None


class _Reached(Exception):
    """The peak search met an amplitude at or above the target (stops the maximisation)."""


class _Search:
    """Steady states along log(parameter), each warm-started from its nearest solved neighbour.

    :meth:`run` evaluates the current value, the backbone estimate and the two
    bounds (where a bound has no orbit, up to four points halfway in); unless
    one of them already reaches the target it maximises the amplitude
    (Brent's method from the best of them), stopping at the first
    orbit that reaches it -- and when the maximum stays below, there is no
    crossing in the range: that is the answer, after a dozen solves.  Every
    sign change of amplitude − target between neighbouring solves is then
    refined with Brent's root finder.
    """

    def __init__(self, base: Parameters, parameter: str, target: float, omega: float,
                 opts: IntegrationOptions, progress: Progress | None) -> None:
        self.base, self.parameter, self.target, self.omega = base, parameter, target, omega
        # a warm-started Newton that needs > 12 iterations has lost the branch (near a fold
        # or resonance): give up on that value early, it only brackets
        self.opts = replace(opts, max_newton=min(opts.max_newton, 12))
        self.progress = progress
        self.stage = f"tuning the {parameter}"
        self.solved: dict[float, tuple[float | None, Orbit | None]] = {}
        self.solves = 0

    def best(self) -> tuple[float, float] | None:
        """(log value, amplitude rad) of the largest amplitude solved so far."""
        found = [(u, a) for u, (a, _) in self.solved.items() if a is not None]
        return max(found, key=lambda e: e[1]) if found else None

    def amplitude(self, u: float, within: tuple[float, float] | None = None) -> float | None:
        """Steady-state max |θ| (rad) at log value u, None if no orbit converges there."""
        if u in self.solved:
            return self.solved[u][0]
        near = [(abs(v - u), o) for v, (_, o) in self.solved.items() if o is not None
                and (within is None or within[0] <= v <= within[1])]
        warm = min(near, key=lambda e: e[0])[1].warm if near else None
        osc = oscillator_for(_with_value(self.base, self.parameter, math.exp(u)))
        try:
            orbit: Orbit | None = find_orbit(osc, self.omega, self.opts, warm, fallback=False)
        except (ConvergenceError, DesignError):  # no orbit here (or one beyond the spring's
            orbit = None                         # table): this value brackets nothing
        self.solves += 1
        notify(self.progress, self.stage, self.solves, None)
        amp = None if orbit is None else orbit.peak()
        self.solved[u] = (amp, orbit)
        return amp

    def _peak(self, ulo: float, uhi: float) -> None:
        """Maximise the amplitude on [ulo, uhi]; raise _Reached as soon as it meets the target."""

        def negative(u: float) -> float:
            amp = self.amplitude(min(max(u, ulo), uhi))
            if amp is not None and amp >= self.target:
                raise _Reached
            return -amp if amp is not None else 0.0

        pts = sorted((u, a) for u, (a, _) in self.solved.items() if a is not None)
        if not pts:
            return
        i = max(range(len(pts)), key=lambda j: pts[j][1])
        if 0 < i < len(pts) - 1:  # interior best: a bracket (a, b, c) with f(b) below both
            minimize_scalar(negative, bracket=(pts[i - 1][0], pts[i][0], pts[i + 1][0]),
                            method="brent", options={"xtol": 1e-6})
        else:  # best at a bound: the maximum lies between it and its neighbour
            j = i + 1 if i == 0 else i - 1
            if 0 <= j < len(pts):
                a, b = sorted((pts[i][0], pts[j][0]))
                minimize_scalar(negative, bounds=(a, b), method="bounded",
                                options={"xatol": 1e-6 * max(1.0, abs(a))})

    def run(self, ulo: float, uhi: float, estimate: float | None,
            original: float) -> list[tuple[float, Guess]]:
        """Every crossing of the target in [ulo, uhi]: (value SI, orbit to warm-start from)."""
        starts = [math.log(original), ulo, uhi]
        if estimate is not None:
            starts.insert(1, estimate)
        for u in starts:
            self.amplitude(min(max(u, ulo), uhi))
        for bound in (ulo, uhi):  # no orbit at a bound: halve the way in from the solved side
            bad = bound
            for _ in range(4):
                if self.solved[bad][0] is not None:
                    break
                inner = [v for v, (a, _) in self.solved.items() if a is not None]
                if not inner:
                    break
                bad = 0.5 * (bad + min(inner, key=lambda v: abs(v - bad)))
                self.amplitude(bad)
        if not any(a is not None and a >= self.target for a, _ in self.solved.values()):
            try:
                self._peak(ulo, uhi)
            except _Reached:
                pass
        pts = sorted((u, a) for u, (a, _) in self.solved.items() if a is not None)
        roots: list[tuple[float, Guess]] = []
        for (u0, a0), (u1, a1) in itertools.pairwise(pts):
            if (a0 - self.target) * (a1 - self.target) > 0.0:
                continue
            root = self._crossing(u0, u1)
            if root is not None:
                roots.append(root)
        return roots

    def _crossing(self, u0: float, u1: float) -> tuple[float, Guess] | None:
        """Refine the crossing bracketed by solves at u0 < u1 (None: a jump between branches)."""

        def mismatch(u: float) -> float:
            amp = self.amplitude(u, (u0, u1))
            if amp is None:
                raise ConvergenceError("no orbit inside the bracket")
            return amp - self.target

        try:
            root = brentq(mismatch, u0, u1, xtol=1e-13, rtol=1e-13, maxiter=60)
            # brentq also "converges" onto a jump between two branches: verify the crossing
            ok = abs(mismatch(root)) <= max(100.0 * self.opts.newton_tol, 1e-9)
        except (ValueError, ConvergenceError):
            return None
        orbit = self.solved[root][1]
        if not ok or orbit is None:
            return None
        return math.exp(root), orbit.warm


@dataclass(frozen=True)
class Retuning:
    """What a measured resonant frequency says about a built stroke transmission.

    Attributes
    ----------
    measured_frequency, target_frequency : float
        Hz.
    implied_stiffness : float
        Small-angle k_t in N·m/rad that puts the resonance at the measured frequency.
    mass : float
        Resonant mass m_r in kg that puts it at the target frequency with that k_t.
    mass_change : float
        ``mass − params.mass`` in kg (positive: add mass).
    method : str
        ``"natural"``: f = √(k_t/I)/2π (small amplitude, light damping);
        ``"peak"``: f = the peak of the model's steady-state response.
    source : str
        ``"closed form"`` or ``"steady_state"``.
    """

    measured_frequency: float
    target_frequency: float
    implied_stiffness: float
    mass: float
    mass_change: float
    method: str
    source: str


def _fixed_point(params: StrokeParameters, parameter: str, wanted: float, exponent: float,
                 options: IntegrationOptions | None, progress: Progress | None = None
                 ) -> StrokeParameters:
    """Iterate value ← value·(f_peak/wanted)^exponent until the response peak is at ``wanted``."""
    current = params
    for i in range(12):
        f_n = current.natural_frequency
        inner = within(progress, f"retune: {parameter} for a peak at {wanted:.6g} Hz, "
                                 f"pass {i + 1}")
        f_peak = resonant_frequency(current, options, f_min=0.85 * f_n, f_max=1.15 * f_n,
                                    step=0.05, progress=inner).frequency
        if abs(f_peak / wanted - 1.0) < 1e-6:  # the peak itself is located to ~1e-7
            return current
        value = _value_of(current, parameter) * (f_peak / wanted) ** exponent
        updated = _with_value(current, parameter, value)
        assert isinstance(updated, StrokeParameters)
        current = updated
    raise ConvergenceError(f"retune: the response peak did not settle at {wanted:.6g} Hz")


def retune(params: StrokeParameters, measured_frequency: float,
           target_frequency: float | None = None, method: str = "natural",
           options: IntegrationOptions | None = None, *,
           progress: Progress | None = None) -> Retuning:
    """Implied k_t of a built device from its measured resonance, and the mass that retunes it.

    Parameters
    ----------
    params : StrokeParameters
        The device as built (its mass, arm, extra inertia; the stiffness only
        matters through its shape when it is a torque curve, or for the
        ``"peak"`` method's damping).
    measured_frequency : float
        Measured resonant frequency in Hz.
    target_frequency : float, optional
        Wanted resonant frequency in Hz; default the set-up's drive frequency.
    method : {"natural", "peak"}
        Closed form ``k_t = I ω²`` and ``m_r = (k_t/ω_target² − I_extra)/L²``,
        or matching the peak of the model's steady-state response (b held
        fixed at the set-up's value).
    options : IntegrationOptions, optional
    progress : Progress, optional
        ``"peak"``: the stages of :func:`resonant_frequency` of each pass, prefixed
        ``"retune: <parameter> for a peak at <f> Hz, pass <i>: "``.
    """
    if method not in ("natural", "peak"):
        raise DesignError(f"method: {method!r} is not one of natural, peak", field="method")
    f_meas = check_positive(measured_frequency, "measured_frequency", "Hz")
    f_target = params.drive_frequency if target_frequency is None else check_positive(
        target_frequency, "target_frequency", "Hz")
    if method == "natural":
        k_t = params.inertia * (TWO_PI * f_meas) ** 2
        mass = (k_t / (TWO_PI * f_target) ** 2 - params.extra_inertia) / params.arm**2
        if mass <= 0.0:
            raise DesignError(
                f"target_frequency: {f_target:.6g} Hz is out of reach: the extra inertia "
                f"alone resonates below it with k_t = {k_t:.6g} N*m/rad", field="target_frequency")
        return Retuning(f_meas, f_target, k_t, mass, mass - params.mass, method, "closed form")
    base = params.resolved()
    k_guess = base.inertia * (TWO_PI * f_meas) ** 2
    spring = base.stiffness
    start = replace(base, stiffness=spring.scaled(k_guess / spring.small_angle_stiffness)
                    if isinstance(spring, TorqueCurve) else k_guess)
    built = _fixed_point(start, "stiffness", f_meas, -2.0, options, progress)  # f ∝ √k
    retuned = _fixed_point(built, "mass", f_target, 2.0, options, progress)     # f ∝ 1/√m
    k_t = small_angle_stiffness(built.stiffness)
    return Retuning(f_meas, f_target, k_t, retuned.mass, retuned.mass - params.mass, method,
                    "steady_state")
