"""Reduced-order stroke model: time per steady state and the figures (issue 12, item 5).

Run: ``python bench/bench_reduced.py [--repeats 10] [--designs bhushan-tomlin bending-leaf]``
(``OPENBLAS_NUM_THREADS=1`` in front runs the dense solves single-threaded: on a loaded
machine OpenBLAS's threads fight over the cores at these sizes).

For each design: the analysis (beam model), the stroke parameters as
:func:`flexure.dynamics.resonance` builds them (paper m_r = 2 mg at L = 2.5 mm,
L_w = 4.4 mm, z_max = 0.8 mm, drive at the natural frequency with the pivot's inertia,
T(θ) of the analysis), the pad spring tabulated once (``pad_spring``, ±75°, 13 angles,
4 elements per beam), then per mounting ``reduced_stroke`` (best / median wall time of
``--repeats`` solves after a warm-up; each solve includes eq. 1's steady state, the
reference) with its amplitude against eq. 1, the peak axis wander, the quasi-static
wander of the same model (parasitic inertia dropped), the orbit's extent, the collocation
points and the Newton iterations; then the beam network under the ROM's dynamic pad
loads (``reduced_pad_response``, 32 phases): peak von Mises stress, wander, k_t.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np

from flexure.design import preset
from flexure.dynamics import (
    MOUNTINGS,
    StrokeParameters,
    reduced_frequency_response,
    reduced_pad_response,
    reduced_stroke,
    torque_curve,
)
from flexure.models import analyze, pad_spring


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--designs", nargs="+", default=["bhushan-tomlin", "bending-leaf"])
    ap.add_argument("--sweep", nargs=3, type=float, metavar=("F0", "F1", "N"),
                    help="also sweep the drive frequency F0..F1 Hz at N points and refine "
                         "the peaks of the ROM and eq. 1 (reduced_frequency_response)")
    args = ap.parse_args()
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', '(unset)')}")
    for name in args.designs:
        design = preset(name)
        analysis = analyze(design)
        params = StrokeParameters(stiffness=torque_curve(analysis),
                                  extra_inertia=analysis.rotary_inertia or 0.0)
        t0 = time.perf_counter()
        spring = pad_spring(design, math.radians(75.0))
        t_table = time.perf_counter() - t0
        print(f"\n{name}: f = {params.drive_frequency:.2f} Hz, k_t = "
              f"{analysis.stiffness_linear:.4g} N m/rad; pad spring table {t_table:.2f} s "
              f"(consistency {spring.consistency():.1e})")
        for mounting in MOUNTINGS:
            reduced_stroke(None, params, mounting, spring=spring)  # warm-up
            times = []
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                r = reduced_stroke(None, params, mounting, spring=spring)
                times.append(time.perf_counter() - t0)
            qs = reduced_stroke(None, params, mounting, spring=spring, quasi_static=True)
            ext = np.ptp(r.orbit, axis=0) * 1e6
            best, median = min(times) * 1e3, statistics.median(times) * 1e3
            print(f"  {mounting:15s} {best:7.1f} / {median:7.1f} ms  amplitude "
                  f"{math.degrees(r.stroke_amplitude):.3f} deg (eq. 1 "
                  f"{math.degrees(r.ideal_pivot_amplitude):.3f}, error "
                  f"{100 * r.ideal_pivot_amplitude_error:+.2f} %)  peak wander "
                  f"{r.peak_wander * 1e6:.1f} um (quasi-static {qs.peak_wander * 1e6:.1f} um, "
                  f"amplitude {math.degrees(qs.stroke_amplitude):.3f} deg)  extent x, y, z "
                  f"{ext[0]:.2f}, {ext[1]:.1f}, {ext[2]:.1f} um  peak tilt "
                  f"{np.max(np.abs(r.tilt)):.1e} rad  n = {r.points}, {r.iterations} it, "
                  f"energy {r.input_work / r.dissipated_work - 1:+.1e}"
                  + (f"\n      note: {r.note}" if r.note else ""))
            t0 = time.perf_counter()
            net = reduced_pad_response(design, r, phases=32)
            print(f"      beam network under the dynamic pad loads (32 phases, "
                  f"{time.perf_counter() - t0:.2f} s): peak von Mises "
                  f"{net.peak_stress / 1e6:.1f} MPa, wander {net.peak_wander * 1e6:.1f} um, "
                  f"k_t {np.min(net.torsional_stiffness):.4g}-"
                  f"{np.max(net.torsional_stiffness):.4g} N m/rad")
            if args.sweep:
                freqs = np.linspace(args.sweep[0], args.sweep[1], int(args.sweep[2]))
                t0 = time.perf_counter()
                fr = reduced_frequency_response(spring, params, freqs, mounting, xtol=0.01)
                print(f"      sweep {freqs[0]:g}-{freqs[-1]:g} Hz x {freqs.size} "
                      f"({time.perf_counter() - t0:.2f} s): ROM peak {fr.peak_frequency:.2f} Hz "
                      f"{math.degrees(fr.peak_amplitude):.3f} deg, eq. 1 peak "
                      f"{fr.ideal_peak_frequency:.2f} Hz "
                      f"{math.degrees(fr.ideal_peak_amplitude):.3f} deg")


if __name__ == "__main__":
    main()
