"""The paper's pivot under its operating loads, per mounting (issue 12, items 1-2).

Run: ``python bench/bench_operating_loads.py [--phases 32] [--meshes 4 8 16]``.

Pivot: ``bhushan-tomlin`` (beam network).  Stroke: :func:`flexure.dynamics.resonance`
with its defaults (m_r = 2 mg at L = 2.5 mm, L_w = 4.4 mm, z_max = 0.8 mm, drive at the
natural frequency with the pivot's own inertia, the pivot's torque curve T(θ) in eq. 1).
For each mounting it prints the peak pad loads (``operating_loads``) and, for each beam
mesh, the quasi-static check (``operating_response``): peak axis wander (total and the
loads' share), peak von Mises stress with and without the loads, the range of the torsional
tangent stiffness under load, and the wall / CPU time of the check.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from flexure.design import preset
from flexure.dynamics import MOUNTINGS, operating_loads, resonance
from flexure.models import (
    BeamModelOptions,
    OperatingCheckOptions,
    analyze,
    operating_response,
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--phases", type=int, default=32)
    ap.add_argument("--meshes", type=int, nargs="+", default=[4, 8, 16])
    args = ap.parse_args()
    design = preset("bhushan-tomlin")
    analysis = analyze(design)
    summary = resonance(analysis)
    sol = summary.solution
    print(f"stroke: {sol.frequency:.2f} Hz, amplitude {math.degrees(sol.amplitude):.2f} deg, "
          f"m_r {summary.resonant_mass * 1e6:.3g} mg, k_t {analysis.stiffness_linear:.4g} N m/rad")
    opt = OperatingCheckOptions(phases=args.phases)
    for mounting in MOUNTINGS:
        loads = operating_loads(sol, mounting)
        pf, pm = loads.peak_force * 1e3, loads.peak_moment * 1e6
        print(f"\n{mounting}: peak |F| {loads.peak_force_magnitude * 1e3:.3f} mN, "
              f"peak F (x, y, z) = ({pf[0]:.3f}, {pf[1]:.3f}, {pf[2]:.3f}) mN, "
              f"peak M (x, y, z) = ({pm[0]:.3f}, {pm[1]:.3f}, {pm[2]:.3f}) uN m")
        for epb in args.meshes:
            w0, c0 = time.perf_counter(), time.process_time()
            res = operating_response(design, loads.angle, loads.force, loads.moment,
                                     time=loads.time, options=opt,
                                     model_options=BeamModelOptions(elements_per_beam=epb))
            wall, cpu = time.perf_counter() - w0, time.process_time() - c0
            lw = res.load_wander
            assert lw is not None and res.unloaded_peak_von_mises is not None
            orbit = np.ptp(res.pad_displacement, axis=0) * 1e6
            dt = np.max(np.abs(res.axis_torque - res.moment[:, 0]))
            print(f"  {epb:2d} el/beam, {res.index.size} phases: "
                  f"wander {res.peak_wander * 1e6:.2f} um"
                  f" (loads' share {np.max(lw) * 1e6:.2f} um; orbit extent x, y, z = "
                  f"{orbit[0]:.2f}, {orbit[1]:.2f}, {orbit[2]:.2f} um), "
                  f"peak stress {res.peak_stress / 1e6:.1f} MPa "
                  f"(unloaded {np.max(res.unloaded_peak_von_mises) / 1e6:.1f} MPa), "
                  f"k_t under load {res.torsional_stiffness.min():.4g}.."
                  f"{res.torsional_stiffness.max():.4g} N m/rad, "
                  f"|T_frame - T(theta)| max {dt:.3g} N m; {wall:.2f} s wall, {cpu:.2f} s CPU")


if __name__ == "__main__":
    main()
