"""Lumped dynamics (issue 13): steady states of paper eq. 1 and eq. 4, tuning, resonance().

Run ``python bench/bench_dynamics.py [--no-resonance]`` from the worktree (with
``PYTHONPATH=.``).  Every figure is the wall time of one solve, best and median of
repeats, for the reference shooting path (``IntegrationOptions(solver="shooting")``:
solve_ivp DOP853 + variational equations, Newton on the period map) and the default
harmonic-balance path.  Tuning and resonance() use the bracketing search either way.

To time the code before this change (grid-scan tuning, shooting only), run the same
file against that code: ``PYTHONPATH=/path/to/old/checkout python bench/bench_dynamics.py``;
it then times the one path there is, labelled "before".
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

from flexure.dynamics import (
    IntegrationOptions,
    PitchParameters,
    ResonanceOptions,
    StrokeParameters,
    TorqueCurve,
    resonance,
    steady_state,
    tune_amplitude,
)


def _time(fn: Callable[[], Any], repeats: int) -> tuple[float, float]:
    """(best, median) wall time in ms of ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return min(times), statistics.median(times)


def _unreachable(params: StrokeParameters, options: IntegrationOptions | None) -> None:
    try:
        tune_amplitude(params, math.radians(120.0), "mass", options=options)
    except Exception as exc:  # the point: how long until it says "not reached"
        if "not reached" not in str(exc):
            raise


def main(with_resonance: bool = True) -> None:
    """Print per-solve wall times of both paths (or of the old code's one path)."""
    has_solver = hasattr(IntegrationOptions(), "solver")
    paths: list[tuple[str, IntegrationOptions | None]] = (
        [("shooting", IntegrationOptions(solver="shooting")), ("harmonic balance", None)]
        if has_solver else [("before", None)])
    stiff = TorqueCurve.from_function(lambda a: 20e-6 * (a + 2.0 * a**3), 1.5, n=61)
    cases: list[tuple[str, Callable[[IntegrationOptions | None], Any], int]] = [
        ("steady state eq.1 (paper)", lambda o: steady_state(StrokeParameters(), o), 10),
        ("steady state eq.4 (paper)", lambda o: steady_state(PitchParameters(), o), 10),
        ("steady state eq.1 stiffening",
         lambda o: steady_state(StrokeParameters(stiffness=stiff), o), 10),
        ("tune m_r for 45 deg (eq.1)",
         lambda o: tune_amplitude(StrokeParameters(), math.radians(45.0), "mass", options=o), 3),
        ("tune m_r, 120 deg unreachable", lambda o: _unreachable(StrokeParameters(), o), 3),
    ]
    if with_resonance:
        import flexure

        analysis = flexure.analyze(flexure.bhushan_tomlin())
        cases.append(("resonance() default design",
                      lambda o: resonance(analysis, ResonanceOptions() if o is None
                                          else ResonanceOptions(integration=o)), 3))
    print(f"{'solve':32s} " + " ".join(f"{name + ' best/median [ms]':>34s}"
                                       for name, _ in paths))
    for label, fn, repeats in cases:
        cells = []
        for _, opts in paths:
            fn(opts)  # warm-up (imports, caches)
            best, median = _time(lambda fn=fn, opts=opts: fn(opts), repeats)
            cells.append(f"{best:16.1f} / {median:15.1f}")
        print(f"{label:32s} " + " ".join(f"{c:>34s}" for c in cells))


if __name__ == "__main__":
    main("--no-resonance" not in sys.argv)
