"""Time a 1,000-design sweep of the paper's pivot with the beam model.

Run: ``python bench/bench_sweep.py [--jobs 2] [--n 1000] [--geometry layout|outline]
[--scheduler tcp://127.0.0.1:8786] [--kernel compiled|numpy]``.

A Latin hypercube over beam_length 0.6-1.4 mm, beam_width 60-140 um and
n_beams 4-12 around the ``bhushan-tomlin`` preset; each point is the sweep's
default analysis (60 deg in 12 steps, no pure-torque path, no modes) with
4 elements per beam (``--elements 8`` for the library default): on 20 LHS
designs 4 elements agree with 16 to 1e-9 (linear k_t), 1.5e-6 (secant) and
5e-5 (peak stress) relative, for about 2/3 of the cost.
``--geometry layout`` (default here) takes mass and footprint from the layout
rectangles; ``outline`` builds and checks the exact outline as well (about
0.4 s more per design).  The issue's target: 1,000 designs in under 2
minutes on a 2-core machine with ``--jobs 2`` (issue 13: under 30 s).
``--scheduler`` runs the points on a Dask cluster instead (start one with
``dask scheduler`` and ``dask worker tcp://127.0.0.1:8786 --nworkers 2
--nthreads 1``, with this source tree on the workers' PYTHONPATH); the CPU
figure then counts this process only.  Prints designs/s.
"""

from __future__ import annotations

import argparse
import resource
import time

import flexure
from flexure import sweep


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--geometry", default="layout", choices=("layout", "outline"))
    ap.add_argument("--elements", type=int, default=4, help="elements per beam (4)")
    ap.add_argument("--scheduler", default=None, help="Dask scheduler address")
    ap.add_argument("--kernel", default="compiled", choices=("compiled", "numpy"),
                    help="co-rotational kernel: compiled (Numba, the default) or the "
                         "NumPy reference (set before the workers fork; not on Dask)")
    args = ap.parse_args()
    if args.kernel == "numpy":
        from flexure.fem._frame import _corotational

        _corotational._KERNEL[:] = [None]
    variations = {"beam_length": (0.6e-3, 1.4e-3), "beam_width": (60e-6, 140e-6),
                  "n_beams": (4, 12)}
    def cpu() -> float:
        own, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF,
                                                     resource.RUSAGE_CHILDREN))
        return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime

    t0, c0 = time.perf_counter(), cpu()
    result = sweep(flexure.bhushan_tomlin(), variations, sample="lhs", n_samples=args.n,
                   seed=1, jobs=args.jobs, geometry=args.geometry, scheduler=args.scheduler,
                   model=flexure.BeamModelOptions(elements_per_beam=args.elements))
    dt, dc = time.perf_counter() - t0, cpu() - c0
    ok = len(result.ok_rows)
    print(f"{args.n} designs ({ok} analysed, {args.n - ok} invalid or not converged) in "
          f"{dt:.1f} s wall with jobs={args.jobs}, geometry={args.geometry}, "
          f"{args.elements} elements/beam, scheduler={args.scheduler}, "
          f"kernel={args.kernel}: "
          f"{args.n / dt:.2f} designs/s "
          + (f"(this process {dc:.1f} s CPU; the workers' is not counted)" if args.scheduler
             else f"({dc:.1f} s CPU, {dc / args.n * 1e3:.0f} ms CPU per design; "
                  f"{args.n / (dc / args.jobs):.2f} designs/s on {args.jobs} idle cores)"))


if __name__ == "__main__":
    main()
