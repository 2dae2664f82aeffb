"""The reduced model's resonance peak, and eq. (1)'s, without a frequency sweep.

:func:`~flexure.dynamics.reduced_frequency_response` sweeps a grid of drive frequencies
and refines the largest sample; where only the peaks are wanted (the transmission check
of a report), :func:`reduced_resonance` finds them from a guess instead: eq. (1)'s peak
first (its steady states cost milliseconds), bracketed by equal steps from the drive
frequency and refined by Brent's method (:mod:`._peak_search`); then the reduced model's,
bracketed the same way from a solved orbit (the operating point's, whose amplitude is
known), else from eq. (1)'s peak (the pad's parasitic compliance lowers it by a few per
cent), each solve starting from the solved orbit nearest in frequency and the last
factorised Jacobian.  Both peaks are those of
:func:`~flexure.dynamics.reduced_frequency_response` to its ``xtol``: the same
searches, started elsewhere (tests/dynamics/test_reduced_internals.py).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from flexure._errors import DesignError
from flexure.dynamics._options import IntegrationOptions
from flexure.dynamics._peak_search import bracket_maximum
from flexure.dynamics._reduced import (
    ReducedStroke,
    _Chord,
    _Orbit,
    _reduced_stroke,
    _refined_peak,
)
from flexure.dynamics._shooting import steady_state
from flexure.dynamics._stroke import StrokeParameters
from flexure.models._pad_spring import PadSpring

__all__ = ["PEAK_STEP", "ReducedResonance", "reduced_resonance"]

#: Bracketing step, as a fraction of the frequency the bracket starts from.
PEAK_STEP = 0.015


@dataclass(frozen=True)
class ReducedResonance:
    """The resonance peaks of the reduced model and of eq. (1) (ideal hinge), SI.

    Attributes
    ----------
    mounting : str
    peak_frequency, peak_amplitude : float, Hz and rad
        Maximum over the drive frequency of the reduced model's stroke amplitude
        (``b`` held, as :meth:`StrokeParameters.with_frequency`).
    ideal_peak_frequency, ideal_peak_amplitude : float, Hz and rad
        The same for eq. (1).
    solves : int
        Reduced-model steady states the search took.
    """

    mounting: str
    peak_frequency: float
    peak_amplitude: float
    ideal_peak_frequency: float
    ideal_peak_amplitude: float
    solves: int


def reduced_resonance(spring: PadSpring, params: StrokeParameters,
                      mounting: str = "drive-normal", *, start: ReducedStroke | None = None,
                      xtol: float = 1e-3, step: float = PEAK_STEP,
                      options: IntegrationOptions | None = None) -> ReducedResonance:
    """The peaks of :func:`~flexure.dynamics.reduced_frequency_response` (module
    docstring), to ``xtol`` Hz.

    Parameters
    ----------
    spring : PadSpring
    params : StrokeParameters
        Their drive frequency is where eq. (1)'s search starts.
    mounting : {"drive-normal", "drive-in-plane"}
    start : ReducedStroke, optional
        A solved orbit of this spring, mounting and ``params`` (e.g. at the operating
        point) for the first solve to start from.
    xtol : float, Hz
    step : float
        Bracketing step over the frequency it starts from (default :data:`PEAK_STEP`);
        at most 10 steps either way.

    Raises
    ------
    DesignError
        Bad inputs, or no peak within 10 steps.
    fem.ConvergenceError
        A steady state failed, or a peak's search did not converge.
    """
    if not isinstance(params, StrokeParameters):
        raise DesignError(f"params must be StrokeParameters, got {params!r}", field="params")
    if isinstance(step, bool) or not isinstance(step, (int, float)) or not 0 < step < 0.1:
        raise DesignError(f"step = {step!r} must be a number in (0, 0.1)", field="step")
    if isinstance(xtol, bool) or not isinstance(xtol, (int, float)) \
            or not 0 < xtol < math.inf:
        raise DesignError(f"xtol = {xtol!r} must be a finite number > 0 Hz", field="xtol")
    opts = options or IntegrationOptions()
    base = params.resolved()

    def eq1(f: float) -> float:
        return steady_state(base.with_frequency(f), opts).amplitude

    solved: dict[float, ReducedStroke | _Orbit] = {}
    if start is not None:
        if not isinstance(start, ReducedStroke):
            raise DesignError(f"start must be a ReducedStroke, got {start!r}", field="start")
        solved[start.frequency] = start
    chord = _Chord()
    solves = [0]

    def rom(f: float) -> float:
        solves[0] += 1
        guess = solved[min(solved, key=lambda g: abs(g - f))] if solved else None
        s = _reduced_stroke(None, base.with_frequency(f), mounting, spring=spring,
                            options=opts, guess=guess, chord=chord,
                            orbit_only=guess is not None)
        solved[f] = s
        return s.stroke_amplitude

    qf, qa = _peak(eq1, base.drive_frequency, step, xtol)
    # from the start's frequency, whose amplitude is known, else from eq. (1)'s peak
    pf, pa = (_peak(rom, qf, step, xtol) if start is None else
              _peak(rom, start.frequency, step, xtol, start.stroke_amplitude))
    return ReducedResonance(mounting=mounting, peak_frequency=pf, peak_amplitude=pa,
                            ideal_peak_frequency=qf, ideal_peak_amplitude=qa,
                            solves=solves[0])


def _peak(fun: Callable[[float], float], f0: float, step: float, xtol: float,
          y0: float | None = None) -> tuple[float, float]:
    try:
        x, y, _ = bracket_maximum(fun, f0, step * f0, y0=y0)
    except ValueError as exc:
        raise DesignError(f"the resonance peak near {f0:.6g} Hz: {exc}") from None
    return _refined_peak(fun, x, y, 1, xtol)
