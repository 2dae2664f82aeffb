"""Time a 1,000-design sweep of the paper's pivot with the beam model.

Run: ``python bench/bench_sweep.py [--jobs 2] [--n 1000] [--geometry layout|outline]``.

A Latin hypercube over beam_length 0.6-1.4 mm, beam_width 60-140 um and
n_beams 4-12 around the ``bhushan-tomlin`` preset; each point is the sweep's
default analysis (60 deg in 12 steps, no pure-torque path, no modes).
``--geometry layout`` (default here) takes mass and footprint from the layout
rectangles; ``outline`` builds and checks the exact outline as well (about
0.4 s more per design).  The issue's target: 1,000 designs in under 2
minutes on a 2-core machine with ``--jobs 2``.  Prints designs/s.
"""

from __future__ import annotations

import argparse
import time

import flexure
from flexure._sweep import sweep


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--geometry", default="layout", choices=("layout", "outline"))
    args = ap.parse_args()
    variations = {"beam_length": (0.6e-3, 1.4e-3), "beam_width": (60e-6, 140e-6),
                  "n_beams": (4, 12)}
    t0 = time.perf_counter()
    result = sweep(flexure.bhushan_tomlin(), variations, sample="lhs", n_samples=args.n,
                   seed=1, jobs=args.jobs, geometry=args.geometry)
    dt = time.perf_counter() - t0
    ok = len(result.ok_rows)
    print(f"{args.n} designs ({ok} analysed, {args.n - ok} invalid or not converged) in "
          f"{dt:.1f} s with jobs={args.jobs}, geometry={args.geometry}: "
          f"{args.n / dt:.2f} designs/s")


if __name__ == "__main__":
    main()
