"""The paper's pivot in the transmission as built: frame dynamics vs eq. 1 (issue 12, item 4).

Run: ``python bench/bench_frame_stroke.py [--steps 50 100 200] [--meshes 4 8]
[--mountings drive-normal drive-in-plane] [--peak 0.94 0.97 1.0 1.03]``.

Pivot ``bhushan-tomlin``, its beam network (``elements_per_beam`` from ``--meshes``), in
the paper's set-up (:class:`flexure.dynamics.ResonanceOptions` defaults: m_r = 2 mg at
L = 2.5 mm, L_w = 4.4 mm, z_max = 0.8 mm, driven at sqrt(k_t / I) with the pivot's
inertia, b from eq. 2), integrated by :func:`flexure.dynamics.frame_stroke` until the
amplitude changes by < 1e-4 between cycles. For each mounting, mesh and step it prints the
stroke amplitude, eq. 1's with the same pivot's T(theta), the relative error of the
ideal-pivot assumption, the peak axis wander (relative to the moving base) and von Mises
stress, the energy balance over the last cycle, cycles to steady state, mean Newton
iterations per step and wall time per cycle (the beam analysis and eq. 1 excluded).
With ``--peak`` it also sweeps the drive frequency over those ratios (first mounting, mesh
and step; m_r and b held) and prints the frame's frequency of peak response beside eq. 1's
(:func:`flexure.dynamics.frame_peak`).
"""

from __future__ import annotations

import argparse
import math
import time

from flexure.design import preset
from flexure.dynamics import FrameStrokeOptions, frame_peak, frame_stroke
from flexure.models import BeamModelOptions


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, nargs="+", default=[50, 100, 200])
    ap.add_argument("--meshes", type=int, nargs="+", default=[4])
    ap.add_argument("--mountings", nargs="+", default=["drive-normal", "drive-in-plane"])
    ap.add_argument("--peak", type=float, nargs="*", default=None)
    ap.add_argument("--no-runs", action="store_true", help="only the --peak sweep")
    args = ap.parse_args()
    design = preset("bhushan-tomlin")
    print("mounting        el/beam steps  cycles  amp_deg  eq1_deg  ideal_err_%  "
          "wander_um  vm_MPa  W_in/W_d-1  newton  s/cycle  total_s")
    for mounting in [] if args.no_runs else args.mountings:
        for mesh in args.meshes:
            for steps in args.steps:
                t0 = time.perf_counter()
                r = frame_stroke(design, mounting, FrameStrokeOptions(steps_per_cycle=steps),
                                 model_options=BeamModelOptions(elements_per_beam=mesh))
                total = time.perf_counter() - t0
                assert r.ideal_amplitude is not None and r.ideal_amplitude_error is not None
                vm = math.nan if r.peak_von_mises is None else r.peak_von_mises / 1e6
                print(f"{mounting:15s} {mesh:7d} {steps:5d} {r.cycles:7d} "
                      f"{math.degrees(r.stroke_amplitude):8.3f} "
                      f"{math.degrees(r.ideal_amplitude):8.3f} "
                      f"{100 * r.ideal_amplitude_error:11.3f} {1e6 * r.peak_wander:10.2f} "
                      f"{vm:7.1f} {r.input_work / r.dissipated_work - 1:11.2e} "
                      f"{r.newton_iterations:7.2f} {r.wall_time / r.cycles:8.2f} "
                      f"{total:8.1f}", flush=True)

    if args.peak:
        t0 = time.perf_counter()
        pk = frame_peak(design, args.mountings[0], args.peak,
                        FrameStrokeOptions(steps_per_cycle=args.steps[0]),
                        model_options=BeamModelOptions(elements_per_beam=args.meshes[0]))
        amps = ", ".join(f"{fi:.2f} Hz: {math.degrees(a):.3f} deg"
                         for fi, a in zip(pk.frequencies, pk.amplitudes, strict=True))
        assert pk.ideal_frequency is not None and pk.ideal_amplitude is not None
        print(f"peak sweep ({args.mountings[0]}, {args.meshes[0]} el/beam, {args.steps[0]} "
              f"steps): {amps}")
        print(f"frame peak {pk.peak_frequency:.2f} Hz, {math.degrees(pk.peak_amplitude):.3f} "
              f"deg; eq. 1 peak {pk.ideal_frequency:.2f} Hz, "
              f"{math.degrees(pk.ideal_amplitude):.3f} deg; "
              f"{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
