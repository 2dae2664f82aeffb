"""The transmission check's resonance peaks: the frequency sweep against the search from
the operating orbit (issue 13).

Run: ``python bench/bench_resonance_peak.py [--repeat 3]``.

On the paper's pivot (beam network, its eq. 1 stroke, the pad spring of the transmission
check), for each mounting: :func:`flexure.dynamics.reduced_frequency_response` on the
grid the report used before (0.9-1.06 x the drive frequency, 6 points, then Brent) and
:func:`flexure.dynamics.reduced_resonance` (brackets walked from the operating orbit in
steps of 1.5 %, then Brent), both to 1e-3 Hz.  Prints the peaks (they agree to xtol),
the reduced-model solves, the best time of ``--repeat`` and the ratio.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import flexure
from flexure.dynamics import (
    _reduced,
    reduced_frequency_response,
    reduced_resonance,
    reduced_stroke,
    resonance,
)
from flexure.models import pad_spring

SWEEP = (0.9, 0.94, 0.97, 1.0, 1.03, 1.06)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    design = flexure.bhushan_tomlin()
    sol = resonance(flexure.analyze(design)).solution
    span = max(math.radians(30.0), 1.3 * float(np.max(np.abs(sol.angle))))
    spring = pad_spring(design, min(span, math.radians(90.0)))
    solves = [0]
    inner = _reduced._reduced_stroke

    def counted(*a, **k):  # type: ignore[no-untyped-def]
        solves[0] += 1
        return inner(*a, **k)

    _reduced._reduced_stroke = counted  # the sweep's solves (the search counts its own)
    f0 = sol.frequency
    print("mounting        method  peak Hz      peak deg     ideal peak Hz  solves  best s")
    for mounting in ("drive-normal", "drive-in-plane"):
        start = reduced_stroke(design, sol.parameters, mounting, spring=spring)
        times = {"sweep": math.inf, "search": math.inf}
        for _ in range(args.repeat):
            solves[0] = 0
            t = time.perf_counter()
            old = reduced_frequency_response(spring, sol.parameters,
                                             [f0 * r for r in SWEEP], mounting)
            times["sweep"] = min(times["sweep"], time.perf_counter() - t)
            n_old = solves[0]
            t = time.perf_counter()
            new = reduced_resonance(spring, sol.parameters, mounting, start=start)
            times["search"] = min(times["search"], time.perf_counter() - t)
        for name, r, n in (("sweep", old, n_old), ("search", new, new.solves)):
            print(f"{mounting:15s} {name:7s} {r.peak_frequency:11.6f}  "
                  f"{math.degrees(r.peak_amplitude):11.8f}  {r.ideal_peak_frequency:13.6f}  "
                  f"{n:6d}  {times[name]:.3f}")
        print(f"{mounting:15s} search / sweep: {times['search'] / times['sweep']:.2f} x")


if __name__ == "__main__":
    main()
